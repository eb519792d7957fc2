// Drag and lift on an intruder from plate elements (thesis Sec. 4.4,
// Fig. 46A): the cross-section's leading surface is cut into flat plate
// elements, each feels the plate traction f(α) of its tangent angle at its
// own depth, and
//
//   F_x = L ∫_lead f_x(α(s), z(s)) ds,   F_z = L ∫_lead f_z(α(s), z(s)) ds,
//
// where every shipped law is linear in depth, so this is the thesis's
// F_z = ∫ f_z(α) (z/d) dA with d the reference depth of the law (dA = L ds).
//
// Quadrature: the leading part of every segment is split where the law is
// not smooth (table knots, α_vp, the ends of the leading surface) and where
// the surface stops leading; each piece is integrated by GSL QAGS to the
// requested tolerance (ADAPTIVE, default), or by a fixed composite
// Gauss-Legendre rule (GAUSS_LEGENDRE, for speed; exponentially convergent
// on each smooth piece). Straight segments have constant α; the fixed rule
// is exact on them for a depth-linear law.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/lift/plate_law.hpp"
#include "grft/lift/shape.hpp"

namespace grft::lift {

enum class QuadratureMethod { ADAPTIVE, GAUSS_LEGENDRE };
inline constexpr EnumTable<QuadratureMethod, 2> kQuadratureMethodNames{
    {{{QuadratureMethod::ADAPTIVE, "adaptive"}, {QuadratureMethod::GAUSS_LEGENDRE, "gauss-legendre"}}}};
constexpr const auto& EnumNames(QuadratureMethod) { return kQuadratureMethodNames; }

struct IntegrationOptions {
  /// Depth below the free surface of the shape's z = 0 (the vertical
  /// mid-point of the built-in shapes) [m], > 0; no part of the shape may be
  /// above the surface.
  double depth_m = std::numeric_limits<double>::quiet_NaN();
  /// Length of the intruder along its axis (perpendicular to the motion)
  /// [m]; forces are per-length integrals times this.
  double length_m = 1.0;
  QuadratureMethod quadrature = QuadratureMethod::ADAPTIVE;
  /// ADAPTIVE: relative tolerance per piece and an absolute floor in N/m.
  double rel_tol = 1e-10;
  double abs_tol_N_m = 1e-10;
  /// GAUSS_LEGENDRE: nodes per panel and equal panels per smooth piece.
  int points_per_panel = 8;
  int panels_per_piece = 1;
  /// The linear depth correction of Sec. 4.4 (each element at its own
  /// depth). Off: every element at depth_m, the uncorrected plate sum (to
  /// show how much of a lift the depth gradient makes).
  bool depth_correction = true;
  /// Split pieces at the law's breakpoints (off only to study convergence).
  bool split_at_breakpoints = true;

  /// The declared schema: `grft lift`'s flags and the record of what a
  /// result used (depth_m has no default: the command requires it).
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("depth_m", depth_m,
            Doc("depth of the shape's vertical mid-point (z = 0) [m]").Range(1e-9, 1000).DefaultDoc("none"));
    a.Visit("length_m", length_m, Doc("intruder length along its axis [m] (1: forces per metre)").Range(1e-9, 1000));
    a.Visit("quadrature", quadrature, Doc("adaptive (GSL QAGS) or a fixed Gauss-Legendre rule"));
    a.Visit("rel_tol", rel_tol, Doc("adaptive quadrature relative tolerance").Range(1e-14, 0.1));
    a.Visit("abs_tol_N_m", abs_tol_N_m, Doc("adaptive quadrature absolute floor [N/m]").Range(0, 1e300));
    a.Visit("points_per_panel", points_per_panel, Doc("Gauss-Legendre nodes per panel").Range(1, 100));
    a.Visit("panels_per_piece", panels_per_piece, Doc("Gauss-Legendre panels per smooth piece").Range(1, 1e6));
    a.Visit("depth_correction", depth_correction, Doc("each element at its own depth (Sec. 4.4)"));
    a.Visit("split_at_breakpoints", split_at_breakpoints, Doc("split pieces at the law's breakpoints"));
  }

  bool IsValid(std::string* error) const;
};

enum class IntegralStatus { NOT_COMPUTED, OK, LAW_INVALID, NOT_CONVERGED };
inline constexpr EnumTable<IntegralStatus, 4> kIntegralStatusNames{
    {{{IntegralStatus::NOT_COMPUTED, "not_computed"},
      {IntegralStatus::OK, "ok"},
      {IntegralStatus::LAW_INVALID, "law_invalid"},
      {IntegralStatus::NOT_CONVERGED, "not_converged"}}}};
constexpr const auto& EnumNames(IntegralStatus) { return kIntegralStatusNames; }

struct ShapeForces {
  IntegralStatus status = IntegralStatus::NOT_COMPUTED;
  std::string message = "IntegrateShape was not called";
  double force_x_N = std::numeric_limits<double>::quiet_NaN();  ///< F_x along +x (< 0 resists)
  double force_z_N = std::numeric_limits<double>::quiet_NaN();  ///< F_z, up
  double drag_N = std::numeric_limits<double>::quiet_NaN();     ///< −F_x
  double lift_N = std::numeric_limits<double>::quiet_NaN();     ///< F_z
  double abs_error_N = 0.0;  ///< quadrature error estimate (ADAPTIVE; 0 for fixed rules)
  double leading_length_m = 0.0;  ///< arc length of the leading surface
  double alpha_min_rad = std::numeric_limits<double>::quiet_NaN();  ///< range of α on it
  double alpha_max_rad = std::numeric_limits<double>::quiet_NaN();
  int evaluations = 0;  ///< plate-law evaluations
  bool IsUsable() const { return status == IntegralStatus::OK; }
  std::string BriefReport() const;
};

/// @throws grft::Error for invalid options or a shape reaching above the
/// free surface (naming --depth-m and the depth needed).
ShapeForces IntegrateShape(const Shape& shape, const PlateLaw& law, const IntegrationOptions& options);

/// A leading-surface element for plots (Fig. 43, 50).
struct SurfaceSample {
  Point p;
  double alpha_rad = 0.0;
  double depth_m = 0.0;
  PlateTraction traction;
};
/// Leading-surface points about `spacing_m` apart with their tractions.
std::vector<SurfaceSample> SampleLeadingSurface(const Shape& shape, const PlateLaw& law,
                                                double depth_m, double spacing_m);

}  // namespace grft::lift
