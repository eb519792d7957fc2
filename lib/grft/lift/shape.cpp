#include "grft/lift/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/table.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

namespace {
Segment Line(Point a, Point b) {
  Segment s;
  s.kind = Segment::Kind::LINE;
  s.p0 = a;
  s.p1 = b;
  return s;
}
Segment Arc(Point c, double r, double t0, double t1) {
  Segment s;
  s.kind = Segment::Kind::ARC;
  s.center = c;
  s.radius_m = r;
  s.theta0_rad = t0;
  s.theta1_rad = t1;
  return s;
}
void RequireSize(double v, const std::string& what) {
  if (!(v > 0 && v <= 100) || !std::isfinite(v))
    throw Error("--size-m = " + FormatNumber(v) + " is outside (0, 100] m (" + what + ")");
}
double Cross(Point a, Point b, Point c) {  // (b − a) × (c − a)
  return (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
}
bool SegmentsIntersect(Point a, Point b, Point c, Point d) {
  const double d1 = Cross(c, d, a), d2 = Cross(c, d, b), d3 = Cross(a, b, c), d4 = Cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](Point p, Point q, Point r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.z, q.z) <= r.z &&
           r.z <= std::max(p.z, q.z);
  };
  if (d1 == 0 && on(c, d, a)) return true;
  if (d2 == 0 && on(c, d, b)) return true;
  if (d3 == 0 && on(a, b, c)) return true;
  if (d4 == 0 && on(a, b, d)) return true;
  return false;
}
}  // namespace

double Segment::Length() const {
  if (kind == Kind::LINE) return std::hypot(p1.x - p0.x, p1.z - p0.z);
  return radius_m * (theta1_rad - theta0_rad);
}
Point Segment::Start() const {
  if (kind == Kind::LINE) return p0;
  return {center.x + radius_m * std::cos(theta0_rad), center.z + radius_m * std::sin(theta0_rad)};
}
Point Segment::End() const {
  if (kind == Kind::LINE) return p1;
  return {center.x + radius_m * std::cos(theta1_rad), center.z + radius_m * std::sin(theta1_rad)};
}

Shape Shape::Cylinder(double d) {
  RequireSize(d, "cylinder diameter");
  Shape s;
  s.name_ = "cylinder";
  s.segments_.push_back(Arc({0, 0}, d / 2, -kPi, kPi));
  return s;
}

Shape Shape::Square(double a) {
  RequireSize(a, "square side");
  Shape s;
  s.name_ = "square";
  const double h = a / 2;
  const Point p[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int i = 0; i < 4; ++i) s.segments_.push_back(Line(p[i], p[(i + 1) % 4]));
  return s;
}

Shape Shape::HalfCylinderFlatDown(double d) {
  RequireSize(d, "half-cylinder diameter");
  const double r = d / 2;
  Shape s;
  s.name_ = "half-cylinder-flat-down";
  // Flat side at z = −r/2, dome to z = +r/2: vertical mid-point at 0.
  s.segments_.push_back(Line({-r, -r / 2}, {r, -r / 2}));
  s.segments_.push_back(Arc({0, -r / 2}, r, 0.0, kPi));
  return s;
}

Shape Shape::HalfCylinderFlatUp(double d) {
  RequireSize(d, "half-cylinder diameter");
  const double r = d / 2;
  Shape s;
  s.name_ = "half-cylinder-flat-up";
  s.segments_.push_back(Arc({0, r / 2}, r, kPi, 2 * kPi));
  s.segments_.push_back(Line({r, r / 2}, {-r, r / 2}));
  return s;
}

Shape Shape::Wedge(double alpha, double H, double mean_length) {
  if (!(alpha > 0 && alpha < kPi))
    throw Error("wedge angle = " + FormatNumber(alpha / kDeg) + " deg is outside (0, 180) deg");
  RequireSize(H, "wedge height");
  const double offset = H / std::tan(alpha);  // x(top of front face) − x(bottom of front face)
  const double need = 0.5 * std::fabs(offset);
  if (!(mean_length > need))
    throw Error("wedge:" + FormatNumber(alpha / kDeg) + " with height " + FormatNumber(H) +
                " m needs a mean length > (H/2)|cot alpha| = " + FormatNumber(need) +
                " m (--wedge-length-m), got " + FormatNumber(mean_length) + " m");
  // Back face at x = 0; bottom length b, top length b + offset, mean b + offset/2.
  const double b = mean_length - 0.5 * offset;
  const double x0 = -mean_length / 2;
  Shape s;
  std::ostringstream os;
  os << "wedge:" << alpha / kDeg;
  s.name_ = os.str();
  const Point bl{x0, -H / 2}, br{x0 + b, -H / 2}, tr{x0 + b + offset, H / 2}, tl{x0, H / 2};
  s.segments_ = {Line(bl, br), Line(br, tr), Line(tr, tl), Line(tl, bl)};
  return s;
}

Shape Shape::Plate(double alpha, double w) {
  if (!(alpha >= 0 && alpha <= kPi))
    throw Error("plate angle = " + FormatNumber(alpha / kDeg) + " deg is outside [0, 180] deg");
  RequireSize(w, "plate width");
  const Point a{-0.5 * w * std::cos(alpha), -0.5 * w * std::sin(alpha)};
  const Point b{0.5 * w * std::cos(alpha), 0.5 * w * std::sin(alpha)};
  Shape s;
  std::ostringstream os;
  os << "plate:" << alpha / kDeg;
  s.name_ = os.str();
  // a → b has outward normal (sin α, −cos α): the leading face.
  s.segments_ = {Line(a, b), Line(b, a)};
  return s;
}

Shape Shape::Polygon(std::vector<Point> v, const std::string& source) {
  const std::size_t n = v.size();
  if (n < 3)
    throw Error(source + ": a polygon needs at least 3 vertices, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    RequireFinite(v[i].x, "x_m", source);
    RequireFinite(v[i].z, "z_m", source);
    const Point& q = v[(i + 1) % n];
    if (v[i].x == q.x && v[i].z == q.z)
      throw Error(source + ": vertices " + std::to_string(i + 1) + " and " +
                  std::to_string((i + 1) % n + 1) +
                  " coincide (list each vertex once, without repeating the first)");
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (SegmentsIntersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        throw Error(source + ": the polygon intersects itself (edge " + std::to_string(i + 1) +
                    " crosses edge " + std::to_string(j + 1) + ")");
    }
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i) area2 += v[i].x * v[(i + 1) % n].z - v[(i + 1) % n].x * v[i].z;
  if (!(std::fabs(area2) > 0)) throw Error(source + ": the polygon has zero area");
  if (area2 < 0) std::reverse(v.begin(), v.end());
  Shape s;
  s.name_ = "polygon:" + source;
  for (std::size_t i = 0; i < n; ++i) s.segments_.push_back(Line(v[i], v[(i + 1) % n]));
  return s;
}

Shape Shape::PolygonFromCsv(const std::filesystem::path& path) {
  const Table t = ReadCsv(path);
  const auto& x = t.Column("x_m");
  const auto& z = t.Column("z_m");
  std::vector<Point> v;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (!(std::fabs(x[i]) <= 100 && std::fabs(z[i]) <= 100))
      throw Error(Located(t.source(), t.LineOfRow(i), "vertex (" + FormatNumber(x[i]) + ", " +
                                                           FormatNumber(z[i]) +
                                                           ") m is outside |x|, |z| <= 100 m"));
    v.push_back({x[i], z[i]});
  }
  return Polygon(std::move(v), path.string());
}

std::string ShapeSpecAllowed() {
  std::string out;
  for (const auto& row : kShapeKindNames.rows) {
    out += (out.empty() ? "" : " | ") + std::string(row.name);
    if (row.value == ShapeKind::WEDGE) out += ":ANGLE";  // degrees, e.g. wedge:30
    if (row.value == ShapeKind::POLYGON) out += ":FILE";
  }
  return out;
}

Shape Shape::FromSpec(const std::string& spec, double size_m, double wedge_mean_length_m) {
  const std::size_t colon = spec.find(':');
  const std::optional<ShapeKind> kind = kShapeKindNames.Find(std::string_view(spec).substr(0, colon));
  const bool has_parameter = kind == ShapeKind::WEDGE || kind == ShapeKind::POLYGON;
  if (!kind || has_parameter != (colon != std::string::npos))
    throw Error("--shape " + spec + ": unknown shape (allowed: " + ShapeSpecAllowed() + ")");
  const std::string arg = has_parameter ? spec.substr(colon + 1) : "";
  if (kind == ShapeKind::POLYGON) {
    if (!std::isnan(size_m))
      throw Error("--size-m does not apply to --shape polygon:FILE (its vertices are in metres)");
    if (arg.empty()) throw Error("--shape polygon:FILE needs a file name");
    return PolygonFromCsv(arg);
  }
  if (std::isnan(size_m)) throw Error("--shape " + spec + " needs --size-m");
  switch (*kind) {
    case ShapeKind::CYLINDER: return Cylinder(size_m);
    case ShapeKind::SQUARE: return Square(size_m);
    case ShapeKind::HALF_CYLINDER_FLAT_DOWN: return HalfCylinderFlatDown(size_m);
    case ShapeKind::HALF_CYLINDER_FLAT_UP: return HalfCylinderFlatUp(size_m);
    default: break;
  }
  char* end = nullptr;
  const double deg = std::strtod(arg.c_str(), &end);
  if (arg.empty() || end != arg.c_str() + arg.size() || !std::isfinite(deg))
    throw Error("--shape " + spec + ": '" + arg + "' is not an angle in degrees (e.g. wedge:140)");
  if (!(deg > 0 && deg < 180))
    throw Error("--shape " + spec + ": wedge angle = " + FormatNumber(deg) +
                " deg is outside (0, 180) deg");
  const double len = std::isnan(wedge_mean_length_m) ? 1.1 * size_m : wedge_mean_length_m;
  return Wedge(deg * kDeg, size_m, len);
}

Shape Shape::MirroredTopToBottom() const {
  Shape m;
  m.name_ = name_ + " (mirrored)";
  for (auto it = segments_.rbegin(); it != segments_.rend(); ++it) {
    const Segment& s = *it;
    if (s.kind == Segment::Kind::LINE) {
      m.segments_.push_back(Line({s.p1.x, -s.p1.z}, {s.p0.x, -s.p0.z}));
    } else {
      m.segments_.push_back(Arc({s.center.x, -s.center.z}, s.radius_m, -s.theta1_rad, -s.theta0_rad));
    }
  }
  return m;
}

double Shape::z_min() const {
  double m = std::numeric_limits<double>::infinity();
  for (const Point& p : Outline()) m = std::min(m, p.z);
  return m;
}
double Shape::z_max() const {
  double m = -std::numeric_limits<double>::infinity();
  for (const Point& p : Outline()) m = std::max(m, p.z);
  return m;
}
double Shape::x_min() const {
  double m = std::numeric_limits<double>::infinity();
  for (const Point& p : Outline()) m = std::min(m, p.x);
  return m;
}
double Shape::x_max() const {
  double m = -std::numeric_limits<double>::infinity();
  for (const Point& p : Outline()) m = std::max(m, p.x);
  return m;
}

double Shape::Area() const {
  // Green's theorem: ½ ∮ (x dz − z dx); exact for lines and arcs.
  double a = 0;
  for (const Segment& s : segments_) {
    if (s.kind == Segment::Kind::LINE) {
      a += 0.5 * (s.p0.x * s.p1.z - s.p1.x * s.p0.z);
    } else {
      const double r = s.radius_m, cx = s.center.x, cz = s.center.z;
      const double t0 = s.theta0_rad, t1 = s.theta1_rad;
      // x = cx + r cos θ, z = cz + r sin θ: x dz − z dx = r² + cx r cos θ + cz r sin θ.
      a += 0.5 * (r * r * (t1 - t0) + cx * r * (std::sin(t1) - std::sin(t0)) +
                  cz * r * (std::cos(t0) - std::cos(t1)));
    }
  }
  return a;
}

std::vector<Point> Shape::Outline() const {
  std::vector<Point> out;
  for (const Segment& s : segments_) {
    if (s.kind == Segment::Kind::LINE) {
      out.push_back(s.p0);
      out.push_back(s.p1);
    } else {
      const int n = std::max(2, static_cast<int>(std::ceil((s.theta1_rad - s.theta0_rad) / kDeg)));
      for (int i = 0; i <= n; ++i) {
        const double t = s.theta0_rad + (s.theta1_rad - s.theta0_rad) * i / n;
        out.push_back({s.center.x + s.radius_m * std::cos(t), s.center.z + s.radius_m * std::sin(t)});
      }
    }
  }
  return out;
}

}  // namespace grft::lift
