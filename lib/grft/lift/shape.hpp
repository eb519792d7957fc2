// Intruder cross-sections (thesis Sec. 4.3-4.6, Fig. 42, 46, 48): closed
// curves of straight segments and circular arcs in the (x, z) plane of the
// motion (x forward, z up), with z = 0 at the depth the user gives as the
// intruder's depth (for the built-in shapes, their vertical mid-point, as
// in the thesis's "vertical mid-point at depth d").
//
// Curves run counter-clockwise, so the outward normal of a piece with unit
// tangent T is (T_z, −T_x). The leading surface is where the outward normal
// has n_x > 0 (it faces the motion); faces with n_x = 0 (flat tops and
// bottoms) and the trailing side carry no stress (Sec. 4.3, Fig. 50). The
// tangent angle of a leading element is α = atan2(n_x, −n_z) ∈ (0, π).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"

namespace grft::lift {

struct Point {
  double x = 0.0;  ///< forward [m]
  double z = 0.0;  ///< up [m], relative to the intruder's reference depth
};

/// A straight segment p0 → p1, or a circular arc of the given centre and
/// radius from angle theta0 to theta1 > theta0 (counter-clockwise; its
/// outward normal is radial, (cos θ, sin θ)).
struct Segment {
  enum class Kind { LINE, ARC };
  Kind kind = Kind::LINE;
  Point p0, p1;
  Point center;
  double radius_m = 0.0;
  double theta0_rad = 0.0, theta1_rad = 0.0;
  double Length() const;
  Point Start() const;
  Point End() const;
};
inline constexpr EnumTable<Segment::Kind, 2> kSegmentKindNames{
    {{{Segment::Kind::LINE, "line"}, {Segment::Kind::ARC, "arc"}}}};
constexpr const auto& EnumNames(Segment::Kind) { return kSegmentKindNames; }

/// The kinds of Shape::FromSpec; wedge and polygon take a parameter after
/// a colon ("wedge:140", "polygon:FILE").
enum class ShapeKind { CYLINDER, SQUARE, HALF_CYLINDER_FLAT_DOWN, HALF_CYLINDER_FLAT_UP, WEDGE, POLYGON };
inline constexpr EnumTable<ShapeKind, 6> kShapeKindNames{
    {{{ShapeKind::CYLINDER, "cylinder"},
      {ShapeKind::SQUARE, "square"},
      {ShapeKind::HALF_CYLINDER_FLAT_DOWN, "half-cylinder-flat-down"},
      {ShapeKind::HALF_CYLINDER_FLAT_UP, "half-cylinder-flat-up"},
      {ShapeKind::WEDGE, "wedge"},
      {ShapeKind::POLYGON, "polygon"}}}};
constexpr const auto& EnumNames(ShapeKind) { return kShapeKindNames; }
/// "cylinder | square | ... | wedge:ANGLE | polygon:FILE" (ANGLE in degrees): the spellings
/// FromSpec accepts, from the table.
std::string ShapeSpecAllowed();

class Shape {
 public:
  /// Circle of diameter d (Fig. 42 "cylinder").
  static Shape Cylinder(double diameter_m);
  /// Square of side s, faces vertical and horizontal (Fig. 42 "square rod").
  static Shape Square(double side_m);
  /// Half-disc of diameter d, flat side down, dome up (Fig. 42's half
  /// cylinder, whose lift is downward); vertical mid-point at z = 0.
  static Shape HalfCylinderFlatDown(double diameter_m);
  /// The same flipped: flat side up, dome down.
  static Shape HalfCylinderFlatUp(double diameter_m);
  /// The robot-head wedges of Fig. 48: height H, flat bottom and top, a
  /// vertical back face and a front (leading) face at tangent angle α
  /// (α < 90°: the face leans forward, looking down; α > 90°: it leans back,
  /// looking up; 90°: a block). mean_length_m is the side-view area / H; it
  /// must exceed (H/2)|cot α| so both flat faces have positive length.
  /// Only the front face leads, so the forces do not depend on it.
  static Shape Wedge(double alpha_rad, double height_m, double mean_length_m);
  /// A thin flat plate of width w at tangent angle α, centred at z = 0: two
  /// coincident faces of opposite normals, one of them leading.
  static Shape Plate(double alpha_rad, double width_m);
  /// A closed polygon (vertices in either order; not repeated at the end).
  /// @throws grft::Error for < 3 vertices, repeated consecutive vertices,
  /// zero area or self-intersection (naming the edges); `source` names it.
  static Shape Polygon(std::vector<Point> vertices, const std::string& source = "polygon");
  /// Reads a polygon from a CSV with columns x_m, z_m (FILE:LINE errors).
  static Shape PolygonFromCsv(const std::filesystem::path& path);

  /// Parses "cylinder", "square", "half-cylinder-flat-down",
  /// "half-cylinder-flat-up", "wedge:ANGLE" (degrees) or "polygon:FILE".
  /// size_m is the diameter / side / height (ignored for polygons, which
  /// must not be given one: pass NaN); wedge_mean_length_m NaN selects
  /// 1.1 × size (the 25°..155° wedges of Fig. 48 all fit).
  /// @throws grft::Error naming the allowed spellings.
  static Shape FromSpec(const std::string& spec, double size_m, double wedge_mean_length_m);

  /// The shape mirrored top-to-bottom (z → −z), still counter-clockwise.
  Shape MirroredTopToBottom() const;

  const std::string& name() const { return name_; }
  const std::vector<Segment>& segments() const { return segments_; }
  double z_min() const;
  double z_max() const;
  double x_min() const;
  double x_max() const;
  /// Signed area (> 0 for counter-clockwise curves; 0 for a plate).
  double Area() const;
  /// Points along the outline (arcs sampled every ~1°), for plots.
  std::vector<Point> Outline() const;

 private:
  std::string name_;
  std::vector<Segment> segments_;
};

}  // namespace grft::lift
