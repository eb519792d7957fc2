#include "grft/rft3d/rft3d.hpp"

#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft3d {

namespace {

constexpr double kLeadingTol = 1e-9;  // n·v > 1e-9 |v|: a face edge-on to v is not leading

void RequireFiniteVec(const Vec3& v, const std::string& what) {
  if (!v.allFinite())
    throw Error(what + " (" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " +
                FormatNumber(v.z()) + ") is not finite");
}

void CheckInputs(const Body& body, const Pose& pose, const Twist& twist,
                 const EvaluateOptions& o) {
  if (body.elements.empty()) throw Error("rft3d: the body '" + body.name + "' has no elements");
  if (!pose.rotation.allFinite()) throw Error("rft3d: the pose's rotation is not finite");
  if (!(pose.rotation.transpose() * pose.rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      pose.rotation.determinant() < 0)
    throw Error("rft3d: the pose's rotation matrix is not a rotation (R^T R != I or det < 0)");
  RequireFiniteVec(pose.position_m, "rft3d: position_m");
  RequireFiniteVec(twist.velocity_m_s, "rft3d: velocity_m_s");
  RequireFiniteVec(twist.angular_velocity_rad_s, "rft3d: angular_velocity_rad_s");
  RequireFinite(o.surface_z_m, "rft3d: surface_z_m");
}

// The sum of rft3d.hpp, templated on the stress functor so that the Li law
// is inlined; EvaluateForces and EvaluateForcesLi share this code.
template <class StressFn>
ForceResult Accumulate(const Body& body, StressFn&& stress, const Pose& pose, const Twist& twist,
                       const EvaluateOptions& o) {
  CheckInputs(body, pose, twist, o);
  ForceResult res;
  if (o.keep_elements) res.elements.resize(body.elements.size());
  const Eigen::Matrix3d& R = pose.rotation;
  const Vec3& p = pose.position_m;
  const Vec3& V = twist.velocity_m_s;
  const Vec3& w = twist.angular_velocity_rad_s;
  const bool scale = o.out_of_plane == OutOfPlane::SCALE;
  Vec3 F = Vec3::Zero(), T = Vec3::Zero();
  for (std::size_t i = 0; i < body.elements.size(); ++i) {
    const Element& e = body.elements[i];
    const Vec3 r = R * e.center;
    const Vec3 c = r + p;
    const Vec3 n = R * e.normal;
    const Vec3 v = V + w.cross(r);
    const double depth = o.surface_z_m - c.z();
    ElementForce* ef = o.keep_elements ? &res.elements[i] : nullptr;
    if (ef) {
      ef->center_m = c;
      ef->normal = n;
      ef->velocity_m_s = v;
      ef->depth_m = depth;
    }
    if (!(depth > 0)) continue;
    res.submerged_area_m2 += e.area_m2;
    const double speed = v.norm();
    if (!(n.dot(v) > kLeadingTol * speed)) continue;
    // Characteristic plane: e_h from n's horizontal part (else v's, else +x).
    double hx, hy;
    const double nh = std::sqrt(n.x() * n.x() + n.y() * n.y());  // (hypot is slow; no overflow here)
    if (nh > 1e-12) {
      hx = n.x() / nh;
      hy = n.y() / nh;
    } else {
      const double vh = std::sqrt(v.x() * v.x() + v.y() * v.y());
      if (vh > 1e-12 * speed) {
        hx = v.x() / vh;
        hy = v.y() / vh;
      } else {
        hx = 1.0;
        hy = 0.0;
      }
    }
    const double vh_along = v.x() * hx + v.y() * hy;
    const double sgn = vh_along >= 0 ? 1.0 : -1.0;
    const double rx = sgn * hx, ry = sgn * hy;  // e_r
    const double v_r = sgn * vh_along;           // >= 0
    const double v_z = v.z();
    const double vp = std::sqrt(v_r * v_r + v_z * v_z);
    const double n_r = n.x() * rx + n.y() * ry;
    const double n_z = n.z();
    const double cg = v_r / vp, sg = -v_z / vp;
    double cb, sb;
    if (n_z != 0.0) {
      const double np = std::sqrt(n_r * n_r + n_z * n_z);
      cb = std::fabs(n_z) / np;
      sb = (n_z > 0 ? -n_r : n_r) / np;
    } else {
      cb = 0.0;
      sb = 1.0;
    }
    const PlaneStress s = stress(cb, sb, cg, sg, depth);
    const double k = e.area_m2 * (scale ? vp / speed : 1.0);
    const Vec3 f(k * s.r_Pa * rx, k * s.r_Pa * ry, k * s.z_Pa);
    F += f;
    T += r.cross(f);
    ++res.active_elements;
    res.active_area_m2 += e.area_m2;
    if (ef) {
      ef->active = true;
      ef->beta_rad = std::atan2(sb, cb);
      ef->gamma_rad = std::atan2(sg, cg);
      ef->force_N = f;
    }
  }
  res.force_N = F;
  res.torque_N_m = T;
  return res;
}

}  // namespace

Eigen::Matrix3d Pose::FromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

ForceResult EvaluateForces(const Body& body, const ElementLaw& law, const Pose& pose,
                           const Twist& twist, const EvaluateOptions& options) {
  if (const auto* li = dynamic_cast<const LiElementLaw*>(&law))
    return EvaluateForcesLi(body, li->series(), pose, twist, options);
  return Accumulate(
      body,
      [&law](double cb, double sb, double cg, double sg, double d) {
        return law.Stress(cb, sb, cg, sg, d);
      },
      pose, twist, options);
}

ForceResult EvaluateForcesLi(const Body& body, const LiSeries& law, const Pose& pose,
                             const Twist& twist, const EvaluateOptions& options) {
  std::string err;
  if (!law.IsValid(&err)) throw Error("Li 2013 law: " + err);
  const LiSeriesEvaluator eval(law);
  return Accumulate(
      body,
      [&eval](double cb, double sb, double cg, double sg, double d) {
        const Alpha a = eval(cb, sb, cg, sg);
        return PlaneStress{-a.x_N_m3 * d, a.z_N_m3 * d};
      },
      pose, twist, options);
}

std::string ToVtk(const Body& body, const Pose& pose, const ForceResult& r,
                  const std::string& title) {
  if (r.elements.size() != body.elements.size())
    throw Error("ToVtk: the force result has no per-element detail (keep_elements)");
  std::ostringstream os;
  os.precision(9);
  std::string t = title;
  for (char& ch : t)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (t.size() > 200) t.resize(200);
  os << "# vtk DataFile Version 3.0\n" << t << "\nASCII\nDATASET POLYDATA\nPOINTS "
     << body.mesh.vertices.size() << " double\n";
  for (const Vec3& v : body.mesh.vertices) {
    const Vec3 w = pose.rotation * v + pose.position_m;
    os << w.x() << " " << w.y() << " " << w.z() << "\n";
  }
  const std::size_t nt = body.mesh.triangles.size();
  os << "POLYGONS " << nt << " " << 4 * nt << "\n";
  for (const auto& tri : body.mesh.triangles)
    os << "3 " << tri[0] << " " << tri[1] << " " << tri[2] << "\n";
  os << "CELL_DATA " << nt << "\nVECTORS stress_Pa double\n";
  for (std::size_t i = 0; i < nt; ++i) {
    const Vec3 s = r.elements[i].force_N / body.elements[i].area_m2;
    os << s.x() << " " << s.y() << " " << s.z() << "\n";
  }
  auto scalars = [&](const char* name, auto get) {
    os << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < nt; ++i) os << get(r.elements[i]) << "\n";
  };
  scalars("depth_m", [](const ElementForce& e) { return e.depth_m; });
  scalars("active", [](const ElementForce& e) { return e.active ? 1.0 : 0.0; });
  scalars("beta_deg", [](const ElementForce& e) { return RadToDeg(e.beta_rad); });
  scalars("gamma_deg", [](const ElementForce& e) { return RadToDeg(e.gamma_rad); });
  return os.str();
}

}  // namespace grft::rft3d
