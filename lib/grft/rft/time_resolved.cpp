#include "grft/rft/time_resolved.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft {

using forcelaw::Components;

// ---------------------------------------------------------------------------
// ElementLaw

ElementLaw::ElementLaw(const forcelaw::ForceLaw& law, int intervals)
    : law_(law), intervals_(intervals) {
  if (intervals < 16 || intervals > 1000000)
    throw Error("ElementLaw intervals = " + std::to_string(intervals) + " is outside [16, 1e6]");
  n_ = law.model() == forcelaw::Model::VISCOUS_EQ10 ? 1 : 0;
  // The table assumes P(ψ, |u|) = |u|ⁿ P(ψ, 1); check it on the law itself.
  for (double psi : {0.3, 1.1}) {
    const auto p1 = law.BodyStress(psi, 1.0), p2 = law.BodyStress(psi, 2.0);
    const double k = n_ == 1 ? 2.0 : 1.0;
    const double scale = std::fabs(p1.perp) + std::fabs(p1.par) + 1e-300;
    if (std::fabs(p2.perp - k * p1.perp) + std::fabs(p2.par - k * p1.par) > 1e-12 * k * scale)
      throw Error("force law " + forcelaw::ModelToString(law.model()) +
                  " is not of the form |u|^n P(psi): cannot tabulate it");
  }
  // A negative stress would make the medium drive the body: the solver
  // would balance it and report negative power as CONVERGED (issue 18).
  if (const std::string nd = forcelaw::NonDissipativeReason(law); !nd.empty())
    throw Error("force law " + forcelaw::ModelToString(law.model()) + " is not dissipative: " + nd);
  const auto N = static_cast<std::size_t>(intervals + 1);
  body_.resize(N);
  cap_.resize(N);
  cylinder_.resize(N);
  const double h = 1e-5;  // central differences in ψ: error ~h² f(3)/6 + 1e-16/h
  const double dx = 1.0 / intervals;
  for (std::size_t j = 0; j < N; ++j) {
    const double x = static_cast<double>(j) * dx;
    const double psi = std::atan2(x, 1 - x);
    const double dpsi_dx = 1 / (x * x + (1 - x) * (1 - x));
    const auto b = law.BodyStress(psi, 1.0), bp = law.BodyStress(psi + h, 1.0),
               bm = law.BodyStress(psi - h, 1.0);
    body_[j] = {b.perp, (bp.perp - bm.perp) / (2 * h) * dpsi_dx * dx, b.par,
                (bp.par - bm.par) / (2 * h) * dpsi_dx * dx};
    const auto c = law.HeadCapForce(psi, 1.0), cp = law.HeadCapForce(psi + h, 1.0),
               cm = law.HeadCapForce(psi - h, 1.0);
    cap_[j] = {c.perp, (cp.perp - cm.perp) / (2 * h) * dpsi_dx * dx, c.par,
               (cp.par - cm.par) / (2 * h) * dpsi_dx * dx};
    // Eq. 11, the whole measured cylinder (zero for laws other than eq12).
    const auto w = law.CylinderTotalForce(psi), wp = law.CylinderTotalForce(psi + h),
               wm = law.CylinderTotalForce(psi - h);
    cylinder_[j] = {w.perp, (wp.perp - wm.perp) / (2 * h) * dpsi_dx * dx, w.par,
                    (wp.par - wm.par) / (2 * h) * dpsi_dx * dx};
  }
}

namespace {
void FromX(const ElementLaw& t, ElementLaw::Part part, double psi, Components<double>* p,
           Components<double>* dp) {
  const double sn = std::sin(psi), cs = std::cos(psi);
  const double x = sn / (sn + cs);
  t.LookupX(part, x, p, dp);
  const double dx_dpsi = 1 / ((sn + cs) * (sn + cs));  // d/dψ [sin/(sin+cos)]
  dp->perp *= dx_dpsi;
  dp->par *= dx_dpsi;
}
}  // namespace

void ElementLaw::Body(double psi, Components<double>* p, Components<double>* dp) const {
  FromX(*this, Part::BODY, psi, p, dp);
}
void ElementLaw::Cap(double psi, Components<double>* p, Components<double>* dp) const {
  FromX(*this, Part::CAP, psi, p, dp);
}
void ElementLaw::Cylinder(double psi, Components<double>* p, Components<double>* dp) const {
  FromX(*this, Part::CYLINDER, psi, p, dp);
}

// ---------------------------------------------------------------------------
// Options, enums

bool SwimOptions::IsValid(std::string* error) const {
  if (IsConstantHead(head))
    return ValidationFail(error, "head = " + std::string(EnumName(head)) +
                                     " is a cycle-averaged model (allowed: none, flat, block, cylinder)");
  if (!InRange(head_scale, 0.0, 1e3)) return ValidationFail(error, OutsideRange("head_scale", head_scale, "[0, 1000]"));
  if (!schema::CheckRanges(body_force, error)) return false;
  if (!InRange(body_height_m, 1e-6, 100.0))
    return ValidationFail(error, OutsideRange("body_height_m", body_height_m, "(0, 100]"));
  if (!InRange(frequency_hz, 1e-9, 1e3))
    return ValidationFail(error, OutsideRange("frequency_hz", frequency_hz, "(0, 1000]"));
  if (steps_per_cycle < 4 || steps_per_cycle > 100000)
    return ValidationFail(error, "steps_per_cycle = " + std::to_string(steps_per_cycle) +
                           " is outside [4, 100000]");
  if (cycles < 1 || cycles > 1000)
    return ValidationFail(error, "cycles = " + std::to_string(cycles) + " is outside [1, 1000]");
  if (!InRange(rest_speed, 0.0, 1e-2)) return ValidationFail(error, OutsideRange("rest_speed", rest_speed, "[0, 0.01]"));
  if (!InRange(residual_tol, 1e-15, 1e-3))
    return ValidationFail(error, OutsideRange("residual_tol", residual_tol, "[1e-15, 1e-3]"));
  if (max_newton_iterations < 1 || max_newton_iterations > 10000)
    return ValidationFail(error, "max_newton_iterations = " + std::to_string(max_newton_iterations) +
                           " is outside [1, 10000]");
  for (double v : {initial_x_m, initial_y_m, initial_heading_rad})
    if (!std::isfinite(v)) return ValidationFail(error, "initial pose must be finite");
  for (double u : tracked_points)
    if (!InRange(u, 0.0, 1.0)) return ValidationFail(error, OutsideRange("tracked_points", u, "[0, 1]"));
  return true;
}

// ---------------------------------------------------------------------------
// The instantaneous balance

namespace {

// Force on one point (B axes) from the tabulated law, its normal and
// parallel stresses times k_perp and k_par (the body-force scale), and, if
// G != nullptr, its Jacobian G = ∂f/∂u (row-major 2 × 2).
inline void PointForce(const ElementLaw& law, ElementLaw::Part part, double W, double k_perp,
                       double k_par, double tx, double ty, double ux, double uy, double tiny2,
                       double s_rest, double* fx, double* fy, double* G) {
  const double nx = -ty, ny = tx;
  const double ut = ux * tx + uy * ty, un = ux * nx + uy * ny;
  const double s2 = ut * ut + un * un;
  if (s2 <= tiny2) {  // at rest: no force (ψ undefined)
    *fx = *fy = 0;
    if (G) G[0] = G[1] = G[2] = G[3] = 0;
    return;
  }
  const double aut = std::fabs(ut), aun = std::fabs(un);
  // ψ (Eq. 4, the angle between t̂ and u) through x = tan ψ/(1 + tan ψ).
  const double l1 = aun + aut;
  const double x = aun / l1;
  Components<double> p, dp;
  law.LookupX(part, x, &p, &dp);
  p.perp *= k_perp;
  dp.perp *= k_perp;
  p.par *= k_par;
  dp.par *= k_par;
  const double sgt = (ut > 0) - (ut < 0), sgn = (un > 0) - (un < 0);
  const double s = std::sqrt(s2);
  // P = |u|ⁿ p(ψ); for the speed-independent laws (n = 0) the force is
  // ramped to zero below the rest speed s_rest (Swim docs: a point at rest
  // carries any force up to the law's, like static friction).
  double sn = 1, dsn = 0;
  if (law.speed_exponent() == 1) {
    sn = s;
    dsn = 1;
  } else if (s < s_rest) {
    sn = s / s_rest;
    dsn = 1 / s_rest;
  }
  const double ft = -W * sgt * p.par * sn, fn = -W * sgn * p.perp * sn;
  *fx = ft * tx + fn * nx;
  *fy = ft * ty + fn * ny;
  if (!G) return;
  // x as the angle variable: ∂x/∂u_t = −sgn(u_t)|u_n|/l1², ∂x/∂u_n = sgn(u_n)|u_t|/l1².
  const double dpsi_dut = -sgt * aun / (l1 * l1), dpsi_dun = sgn * aut / (l1 * l1);
  const double ds_dut = ut / s, ds_dun = un / s;
  const double a = -W * sgt * (sn * dp.par * dpsi_dut + dsn * p.par * ds_dut);
  const double b = -W * sgt * (sn * dp.par * dpsi_dun + dsn * p.par * ds_dun);
  const double c = -W * sgn * (sn * dp.perp * dpsi_dut + dsn * p.perp * ds_dut);
  const double d = -W * sgn * (sn * dp.perp * dpsi_dun + dsn * p.perp * ds_dun);
  // G = Q J Qᵀ with Q = [t̂ n̂] and J = [[a b], [c d]] acting on (u_t, u_n).
  const double m00 = a * tx + b * nx, m01 = a * ty + b * ny;
  const double m10 = c * tx + d * nx, m11 = c * ty + d * ny;
  G[0] = tx * m00 + nx * m10;
  G[1] = tx * m01 + nx * m11;
  G[2] = ty * m00 + ny * m10;
  G[3] = ty * m01 + ny * m11;
}

struct Balance {
  Eigen::Vector3d R;  // (F_x, F_y, M_z / Ls)
  Eigen::Matrix3d J;  // ∂R/∂(v_x, v_y, ω Ls)
  double scale = 0;   // Σ|f|
  double norm() const { return R.cwiseAbs().maxCoeff(); }
};

struct Context {
  const ElementLaw& law;
  const kinematics::BodyShape& shape;
  const SwimOptions& opt;
  double W;       // h ds per point
  double f;       // frequency
  double Ls;      // L/2
  double vscale;  // f L, a velocity scale
  double tiny2;   // speed² below which a point is exactly at rest
  double s_rest;  // rest speed of the speed-independent laws
  bool head;
  ElementLaw::Part head_part;  // the head's table: the cap or the whole cylinder
  double head_k_perp;  // factor on the head's across-axis force (0: cylinder, axial only)
  double head_scale;   // factor on the head cap (the continuation lowers it)
  double k_perp, k_par;  // body-force scale on P⊥ and P∥ of body points
  double max_step;  // trust-region radius for (v_x, v_y, ω Ls)
};

// Evaluates R and J at z = (v_x, v_y, ω Ls); fills point forces/velocities.
void Evaluate(const Context& c, const kinematics::ShapeState& st, const Eigen::Vector3d& z,
              SwimWorkspace& ws, Balance* out) {
  const double vx = z[0], vy = z[1], om = z[2] / c.Ls;
  double Fx = 0, Fy = 0, M = 0, scale = 0;
  double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const std::size_t n = st.points.size();
  auto accumulate = [&](double x, double y, double fx, double fy, const double* G) {
    Fx += fx;
    Fy += fy;
    M += x * fy - y * fx;
    scale += std::sqrt(fx * fx + fy * fy);
    // ∂f/∂(vx, vy, ω): columns G·e_x, G·e_y, G·(−y, x)
    const double dfx[3] = {G[0], G[1], -G[0] * y + G[1] * x};
    const double dfy[3] = {G[2], G[3], -G[2] * y + G[3] * x};
    for (int k = 0; k < 3; ++k) {
      J[0][k] += dfx[k];
      J[1][k] += dfy[k];
      J[2][k] += x * dfy[k] - y * dfx[k];
    }
  };
  double G[4];
  for (std::size_t i = 0; i < n; ++i) {
    const kinematics::ShapePoint& p = st.points[i];
    const double ux = vx - om * p.y + c.f * p.vx, uy = vy + om * p.x + c.f * p.vy;
    double fx, fy;
    PointForce(c.law, ElementLaw::Part::BODY, c.W, c.k_perp, c.k_par, p.tx, p.ty, ux, uy, c.tiny2,
               c.s_rest, &fx, &fy, G);
    ws.fx[i] = fx;
    ws.fy[i] = fy;
    ws.ux[i] = ux;
    ws.uy[i] = uy;
    accumulate(p.x, p.y, fx, fy, G);
  }
  if (c.head) {
    const kinematics::ShapePoint& p = st.head;
    const double ux = vx - om * p.y + c.f * p.vx, uy = vy + om * p.x + c.f * p.vy;
    double fx, fy;
    PointForce(c.law, c.head_part, c.head_scale, c.head_k_perp, 1.0, p.tx, p.ty, ux, uy, c.tiny2,
               c.s_rest, &fx, &fy, G);
    ws.fx[n] = fx;
    ws.fy[n] = fy;
    ws.ux[n] = ux;
    ws.uy[n] = uy;
    accumulate(p.x, p.y, fx, fy, G);
  }
  out->R = {Fx, Fy, M / c.Ls};
  for (int k = 0; k < 3; ++k) {
    const double col = k == 2 ? 1.0 / c.Ls : 1.0;
    out->J(0, k) = J[0][k] * col;
    out->J(1, k) = J[1][k] * col;
    out->J(2, k) = J[2][k] * col / c.Ls;
  }
  out->scale = scale;
}

struct InstantOutcome {
  bool converged = false;
  bool fallback = false;
  int iterations = 0;
  double residual = 0;  // relative
};

// Newton with backtracking line search and a Levenberg-Marquardt fallback.
InstantOutcome SolveInstant(const Context& c, const kinematics::ShapeState& st,
                            Eigen::Vector3d* z, SwimWorkspace& ws) {
  InstantOutcome out;
  const bool free = c.opt.recoil == Recoil::FREE;
  if (!free) (*z)[1] = (*z)[2] = 0.0;
  Balance b, trial;
  Evaluate(c, st, *z, ws, &b);
  auto rel = [&](const Balance& x) {
    const double r = free ? x.norm() : std::fabs(x.R[0]);
    return x.scale > 0 ? r / x.scale : r;
  };
  auto merit = [&](const Balance& x) { return free ? 0.5 * x.R.squaredNorm() : 0.5 * x.R[0] * x.R[0]; };
  for (int it = 0; it < c.opt.max_newton_iterations; ++it) {
    out.residual = rel(b);
    if (out.residual <= c.opt.residual_tol || b.scale == 0) {
      out.converged = true;
      return out;
    }
    ++out.iterations;
    Eigen::Vector3d dz = Eigen::Vector3d::Zero();
    bool ok;
    if (free) {
      Eigen::PartialPivLU<Eigen::Matrix3d> lu(b.J);
      dz = lu.solve(-b.R);
      ok = dz.allFinite() && std::fabs(b.J.determinant()) > 0;
    } else {
      dz[0] = -b.R[0] / b.J(0, 0);
      ok = std::isfinite(dz[0]);
    }
    // Trust region: a swimmer's rigid velocity is of the order of its shape
    // velocities (~ f L); longer steps chase the spurious descent toward
    // |v| → ∞, where the speed-independent forces saturate.
    const double len = dz.norm();
    if (len > c.max_step) dz *= c.max_step / len;
    const double m0 = merit(b);
    bool accepted = false;
    if (ok) {
      double alpha = 1.0;
      for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
        Evaluate(c, st, *z + alpha * dz, ws, &trial);
        if (merit(trial) <= (1 - 1e-4 * alpha) * m0) {
          *z += alpha * dz;
          b = trial;
          accepted = true;
          break;
        }
      }
    }
    if (!accepted) {
      // Levenberg-Marquardt: (JᵀJ + μ diag) dz = −JᵀR, μ grows until descent.
      out.fallback = true;
      Eigen::Matrix3d JJ = b.J.transpose() * b.J;
      Eigen::Vector3d g = b.J.transpose() * b.R;
      if (!free) {
        JJ = Eigen::Matrix3d::Zero();
        JJ(0, 0) = b.J(0, 0) * b.J(0, 0);
        g = Eigen::Vector3d(b.J(0, 0) * b.R[0], 0, 0);
      }
      double mu = 1e-6 * (JJ.trace() + 1e-300);
      for (int k = 0; k < 30 && !accepted; ++k, mu *= 10) {
        Eigen::Matrix3d A = JJ;
        for (int d = 0; d < 3; ++d) A(d, d) += mu;
        Eigen::Vector3d step = A.ldlt().solve(-g);
        if (!free) step[1] = step[2] = 0;
        if (!step.allFinite()) continue;
        if (step.norm() > c.max_step) step *= c.max_step / step.norm();
        Evaluate(c, st, *z + step, ws, &trial);
        if (merit(trial) < m0) {
          *z += step;
          b = trial;
          accepted = true;
        }
      }
    }
    if (!accepted) break;  // no descent direction found: stop
  }
  out.residual = rel(b);
  // Stalled at the rounding floor: accept within 100 × tol.
  out.converged = out.residual <= 100 * c.opt.residual_tol || b.scale == 0;
  // The last evaluation was a rejected trial: leave the workspace's forces
  // at the final iterate.
  Evaluate(c, st, *z, ws, &b);
  return out;
}

double WrapAngle(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

// ---------------------------------------------------------------------------
// Swim, in pieces that each do one thing: check and set up, solve one
// instant robustly, accumulate its powers and torques, mirror the half
// cycle, integrate the pose once per cycle, and fill the result.

namespace {

void CheckSwimInputs(const ElementLaw& law, const SwimOptions& opt) {
  std::string err;
  if (!opt.IsValid(&err)) throw Error(err);
  if (opt.head != HeadModel::NONE && !law.has_head_cap())
    throw Error("head = " + std::string(EnumName(opt.head)) + " needs head-cap forces, but force law " +
                forcelaw::ModelToString(law.law().model()) + " has none (use head = none)");
  if (IsCylinderHead(opt.head) && !law.law().has_cylinder_total())
    throw Error("head = " + std::string(EnumName(opt.head)) +
                " is the whole measured cylinder of Eq. 11 and needs an eq12 law, but the law is " +
                forcelaw::ModelToString(law.law().model()) + " (use head = flat)");
}

// Sizes the workspace for the shape (allocates only when it changed) and
// clears the sums.
void PrepareWorkspace(const kinematics::BodyShape& shape, const SwimOptions& opt,
                      SwimWorkspace& ws) {
  const int P = shape.points(), NJ = shape.joints();
  if (static_cast<int>(ws.shape.points.size()) != P ||
      static_cast<int>(ws.shape.link_angle.size()) != shape.links())
    shape.Prepare(&ws.shape);
  const auto np = static_cast<std::size_t>(P + 1);
  const auto nS = static_cast<std::size_t>(opt.steps_per_cycle);
  ws.fx.resize(np);
  ws.fy.resize(np);
  ws.ux.resize(np);
  ws.uy.resize(np);
  ws.torque_sum2.assign(static_cast<std::size_t>(NJ), 0.0);
  ws.power_sum.assign(static_cast<std::size_t>(NJ), 0.0);
  ws.point_power_sum.assign(static_cast<std::size_t>(P), 0.0);
  ws.vx.assign(nS, 0.0);
  ws.vy.assign(nS, 0.0);
  ws.om.assign(nS, 0.0);
  ws.frame.assign(nS, 0.0);
  ws.pose_x.assign(nS, 0.0);
  ws.pose_y.assign(nS, 0.0);
  ws.pose_heading.assign(nS, 0.0);
}

Context MakeContext(const ElementLaw& law, const kinematics::BodyShape& shape,
                    const SwimOptions& opt) {
  const double L = shape.options().body_length_m, f = opt.frequency_hz;
  const double vscale = f * L;  // a velocity scale for "at rest"
  return Context{law,
                 shape,
                 opt,
                 opt.body_height_m * shape.link_length_m() / shape.points_per_link(),
                 f,
                 0.5 * L,
                 vscale,
                 1e-28 * vscale * vscale,
                 opt.rest_speed * vscale,
                 opt.head != HeadModel::NONE,
                 opt.head == HeadModel::CYLINDER ? ElementLaw::Part::CYLINDER : ElementLaw::Part::CAP,
                 // The cylinder head is the whole cylinder's axial force F∥ᵀ
                 // alone (rft::HeadModel; cycle_averaged.cpp, HeadForceSC).
                 opt.head == HeadModel::CYLINDER ? 0.0 : 1.0,
                 opt.head_scale * HeadCapAreaFactor(opt.head, law.law().head_cap_area_m2()),
                 opt.body_force.normal_factor(),
                 opt.body_force.parallel_factor(),
                 4 * vscale};
}

// One instant, robustly: Newton from the warm start z; if it fails,
// restarts from the last solution, from rest and from small velocities in
// each direction; then continuation in the rest speed (a wider ramp smooths
// the balance where a point nearly stops; it is shrunk back, warm-starting)
// and in the head force, from the headless body (the steep head-cap force
// of a slow head is what defeats Newton there).
InstantOutcome SolveInstantRobustly(const Context& ctx, const Eigen::Vector3d& z_prev,
                                    Eigen::Vector3d* z_io, SwimWorkspace& ws,
                                    int* widened_rest_steps) {
  Eigen::Vector3d& z = *z_io;
  const Eigen::Vector3d start = z;
  InstantOutcome o = SolveInstant(ctx, ws.shape, &z, ws);
  const double e = 0.05 * ctx.vscale;
  for (const Eigen::Vector3d& retry :
       {z_prev, Eigen::Vector3d(Eigen::Vector3d::Zero()), Eigen::Vector3d(e, 0, 0),
        Eigen::Vector3d(-e, 0, 0), Eigen::Vector3d(0, e, 0), Eigen::Vector3d(0, 0, e)}) {
    if (o.converged || retry == start) continue;
    z = retry;
    InstantOutcome o2 = SolveInstant(ctx, ws.shape, &z, ws);
    o2.iterations += o.iterations;
    o = o2;
    o.fallback = true;
  }
  if (!o.converged && ctx.law.speed_exponent() == 0) {
    z = z_prev;
    Eigen::Vector3d best_z = z;
    double best_widen = 0;
    for (double widen : {1e3, 1e2, 1e1, 1.0}) {
      Context wide = ctx;
      wide.s_rest = ctx.s_rest * widen;
      InstantOutcome o2 = SolveInstant(wide, ws.shape, &z, ws);
      o2.iterations += o.iterations;
      o = o2;
      o.fallback = true;
      if (o.converged) {
        best_z = z;
        best_widen = widen;
      }
    }
    if (!o.converged && best_widen > 0) {
      // Keep the narrowest ramp that balanced: those points are at rest
      // within best_widen × rest_speed (counted in widened_rest_steps).
      Context wide = ctx;
      wide.s_rest = ctx.s_rest * best_widen;
      z = best_z;
      const int it = o.iterations;
      o = SolveInstant(wide, ws.shape, &z, ws);
      o.iterations += it;
      o.fallback = true;
      ++*widened_rest_steps;
    }
  }
  if (!o.converged && ctx.head) {
    z = z_prev;
    Context scaled = ctx;
    for (int i = 0; i <= 10; ++i) {
      scaled.head_scale = ctx.head_scale * i / 10.0;
      InstantOutcome o2 = SolveInstant(scaled, ws.shape, &z, ws);
      o2.iterations += o.iterations;
      o = o2;
      o.fallback = true;
    }
  }
  return o;
}

// Solver diagnostics over all instants.
struct Tally {
  bool all_converged = true;
  double max_residual = 0, period_error = 0, vmax = 0, max_beta = 0;
};

void CountInstant(const InstantOutcome& o, Tally* t, SwimResult* r) {
  t->all_converged = t->all_converged && o.converged;
  r->newton_iterations += o.iterations;
  r->max_step_iterations = std::max(r->max_step_iterations, o.iterations);
  r->fallback_steps += o.fallback ? 1 : 0;
  t->max_residual = std::max(t->max_residual, o.residual);
}

// Stores the rigid velocity of instant k in the cycle buffers (after
// measuring its change since the previous cycle) and, in the first cycle,
// the largest joint angle.
void StoreVelocity(const Context& ctx, const Eigen::Vector3d& z, std::size_t k, int cyc,
                   SwimWorkspace& ws, Tally* t) {
  const double vx = z[0], vy = z[1], om = z[2] / ctx.Ls;
  if (cyc > 0) {
    t->period_error = std::max({t->period_error, std::fabs(vx - ws.vx[k]),
                                std::fabs(vy - ws.vy[k]), std::fabs(om - ws.om[k]) * ctx.Ls});
  }
  ws.vx[k] = vx;
  ws.vy[k] = vy;
  ws.om[k] = om;
  ws.frame[k] = ws.shape.frame_angle;
  t->vmax = std::max({t->vmax, std::fabs(vx), std::fabs(vy), std::fabs(om) * ctx.Ls});
  if (cyc == 0) {
    for (int m = 0; m + 1 < ctx.shape.links(); ++m)
      t->max_beta = std::max(t->max_beta, std::fabs(ws.shape.link_angle[static_cast<std::size_t>(m + 1)] -
                                                    ws.shape.link_angle[static_cast<std::size_t>(m)]));
  }
}

struct InstantPowers {
  double actuator = 0, dissipated = 0, head = 0;
};

// Sums over the last cycle (the per-joint and per-point ones are in the
// workspace).
struct CycleSums {
  double actuator = 0, dissipated = 0, head = 0, peak_torque = 0;
};

// The powers of one solved instant: dissipated −Σ f·u (Fig. 35B), joint
// torques (Sec. 3.4.6) and actuator power (Sec. 3.4.7), sweeping from the
// head; added to the cycle sums when `last`.
InstantPowers AccumulateInstant(const Context& ctx, SwimWorkspace& ws, bool last, CycleSums* sums) {
  const kinematics::BodyShape& shape = ctx.shape;
  const int P = shape.points(), q = shape.points_per_link();
  InstantPowers out;
  double diss = 0;
  for (int i = 0; i < P; ++i) {
    const auto is = static_cast<std::size_t>(i);
    const double pw = -(ws.fx[is] * ws.ux[is] + ws.fy[is] * ws.uy[is]);
    diss += pw;
    if (last) ws.point_power_sum[is] += pw;
  }
  double head_pw = 0;
  double Fx = 0, Fy = 0, Mo = 0;  // forces on the head side; moment about B's origin
  if (ctx.head) {
    const auto ih = static_cast<std::size_t>(P);
    head_pw = -(ws.fx[ih] * ws.ux[ih] + ws.fy[ih] * ws.uy[ih]);
    Fx = ws.fx[ih];
    Fy = ws.fy[ih];
    Mo = ws.shape.head.x * Fy - ws.shape.head.y * Fx;
  }
  diss += head_pw;
  double act = 0;
  for (int m = 0; m + 1 < shape.links(); ++m) {
    for (int j = 0; j < q; ++j) {
      const auto is = static_cast<std::size_t>(m * q + j);
      const kinematics::ShapePoint& p = ws.shape.points[is];
      Fx += ws.fx[is];
      Fy += ws.fy[is];
      Mo += p.x * ws.fy[is] - p.y * ws.fx[is];
    }
    // Moment about joint p_{m+1} of all forces on the head side; the
    // actuator applies τ = −(that moment) to the head-side link.
    const auto m1 = static_cast<std::size_t>(m + 1);
    const double tau_j = -(Mo - (ws.shape.joint_x[m1] * Fy - ws.shape.joint_y[m1] * Fx));
    const double rel_rate =
        ctx.f * (ws.shape.link_rate[static_cast<std::size_t>(m)] - ws.shape.link_rate[m1]);
    const double pw = tau_j * rel_rate;
    act += pw;
    if (last) {
      ws.torque_sum2[static_cast<std::size_t>(m)] += tau_j * tau_j;
      ws.power_sum[static_cast<std::size_t>(m)] += pw;
      sums->peak_torque = std::max(sums->peak_torque, std::fabs(tau_j));
    }
  }
  if (last) {
    sums->actuator += act;
    sums->dissipated += diss;
    sums->head += head_pw;
  }
  out.actuator = act;
  out.dissipated = diss;
  out.head = head_pw;
  return out;
}

// The history row of one solved instant (all but the pose, which the
// integration fills).
void RecordStep(const Context& ctx, const SwimWorkspace& ws, std::size_t row, double time_s,
                const InstantPowers& pw, const InstantOutcome& o, SwimResult* r) {
  const auto P = static_cast<std::size_t>(ctx.shape.points());
  const std::size_t k = row % ws.vx.size();
  SwimStep& s = r->history[row];
  s.time_s = time_s;
  s.vx_m_s = ws.vx[k];
  s.vy_m_s = ws.vy[k];
  s.omega_rad_s = ws.om[k];
  s.actuator_power_W = pw.actuator;
  s.dissipated_power_W = pw.dissipated;
  if (ctx.head) {
    s.head_force_x_N = ws.fx[P];
    s.head_force_y_N = ws.fy[P];
  }
  s.residual = o.residual;
  s.iterations = o.iterations;
  std::copy(ws.fx.begin(), ws.fx.begin() + static_cast<std::ptrdiff_t>(P), r->point_force_x_N[row].begin());
  std::copy(ws.fy.begin(), ws.fy.begin() + static_cast<std::ptrdiff_t>(P), r->point_force_y_N[row].begin());
}

// Mirror symmetry: the shape at τ + ½ is the mirror image (y → −y) of the
// shape at τ for all BodyShape waves, so the solution there is
// (v_x, −v_y, −ω) with equal powers and opposite torques. Fills steps
// K..S-1 of cycle `cyc` from steps 0..K-1.
void MirrorHalfCycle(int cyc, int K, double dt, bool history, int points, SwimWorkspace& ws,
                     SwimResult* r) {
  const int S = static_cast<int>(ws.vx.size());
  for (int k = K; k < S; ++k) {
    const auto a = static_cast<std::size_t>(k - K), b = static_cast<std::size_t>(k);
    ws.vx[b] = ws.vx[a];
    ws.vy[b] = -ws.vy[a];
    ws.om[b] = -ws.om[a];
    ws.frame[b] = -ws.frame[a];
    if (!history) continue;
    const auto src = static_cast<std::size_t>(cyc * S + k - K);
    const auto dst = static_cast<std::size_t>(cyc * S + k);
    SwimStep& d = r->history[dst];
    d = r->history[src];
    d.time_s = (cyc * S + k) * dt;
    d.vy_m_s = -d.vy_m_s;
    d.omega_rad_s = -d.omega_rad_s;
    d.head_force_y_N = -d.head_force_y_N;
    r->point_force_x_N[dst] = r->point_force_x_N[src];
    for (int i = 0; i < points; ++i)
      r->point_force_y_N[dst][static_cast<std::size_t>(i)] =
          -r->point_force_y_N[src][static_cast<std::size_t>(i)];
  }
}

struct Pose {
  double x, y, heading;
};

// The lab pose over one cycle: trapezoidal rule on ω and on the lab
// velocity, closing with v_S = v_0 (the body-frame velocity is periodic).
// Stores the pose at the start of every step in the workspace, and in the
// history rows from `first_row` when history != nullptr; advances *pose to
// the end of the cycle.
void IntegratePose(double dt, SwimWorkspace& ws, Pose* pose, std::vector<SwimStep>* history,
                   std::size_t first_row) {
  const std::size_t S = ws.vx.size();
  double X = pose->x, Y = pose->y, H = pose->heading;
  for (std::size_t k0 = 0; k0 < S; ++k0) {
    const std::size_t k1 = (k0 + 1) % S;
    ws.pose_x[k0] = X;
    ws.pose_y[k0] = Y;
    ws.pose_heading[k0] = H;
    if (history) {
      SwimStep& s = (*history)[first_row + k0];
      s.x_m = X;
      s.y_m = Y;
      s.heading_rad = H;
    }
    const double H1 = H + 0.5 * dt * (ws.om[k0] + ws.om[k1]);
    X += 0.5 * dt * (std::cos(H) * ws.vx[k0] - std::sin(H) * ws.vy[k0] + std::cos(H1) * ws.vx[k1] -
                     std::sin(H1) * ws.vy[k1]);
    Y += 0.5 * dt * (std::sin(H) * ws.vx[k0] + std::cos(H) * ws.vy[k0] + std::sin(H1) * ws.vx[k1] +
                     std::cos(H1) * ws.vy[k1]);
    H = H1;
  }
  *pose = {X, Y, H};
}

// The motion of the last cycle, from its poses in the workspace: speed,
// η, yaw of the body and of the wave's axis, rotation, travel direction
// (returned as the unit vector *dir) and the lateral excursion of B's
// origin across it.
void FillMotion(const SwimWorkspace& ws, const Pose& start, const Pose& end, double L, double f,
                SwimResult* r, double* dirx_out, double* diry_out) {
  const std::size_t S = ws.vx.size();
  double hmin = 1e300, hmax = -1e300, hsum = 0, wmin = 1e300, wmax = -1e300;
  for (std::size_t k = 0; k < S; ++k) {
    const double H = ws.pose_heading[k];
    hmin = std::min(hmin, H);
    hmax = std::max(hmax, H);
    hsum += H;
    wmin = std::min(wmin, H - ws.frame[k]);
    wmax = std::max(wmax, H - ws.frame[k]);
  }
  const double dx = end.x - start.x, dy = end.y - start.y;
  const double disp = std::hypot(dx, dy);
  const double mean_h = hsum / static_cast<double>(S);
  double dirx = std::cos(mean_h), diry = std::sin(mean_h);
  if (disp > 1e-14 * L) {
    dirx = dx / disp;
    diry = dy / disp;
  }
  // Signed: negative when the body travels tail first (the displacement
  // points against its mean heading), as the cycle-averaged model's F̄_x(0)
  // < 0 (NO_THRUST) says it would; a magnitude here once reported a
  // backward swimmer as η > 0 (issue 18, docs/swim.md).
  const double forward = dx * std::cos(mean_h) + dy * std::sin(mean_h);
  const double signed_disp = forward < 0 ? -disp : disp;
  r->speed_per_cycle = signed_disp / L;
  r->wave_efficiency = r->wavelength_m > 0 ? signed_disp / r->wavelength_m : 0.0;
  r->mean_speed_m_s = signed_disp * f;
  r->yaw_amplitude_deg = 0.5 * (hmax - hmin) * 180 / kPi;
  r->wave_axis_yaw_amplitude_deg = 0.5 * (wmax - wmin) * 180 / kPi;
  r->rotation_per_cycle_deg = (end.heading - start.heading) * 180 / kPi;
  r->travel_direction_deg = WrapAngle(std::atan2(diry, dirx) - mean_h) * 180 / kPi;
  double lmin = 1e300, lmax = -1e300;
  for (std::size_t k = 0; k < S; ++k) {
    const double lat = -(ws.pose_x[k] - start.x) * diry + (ws.pose_y[k] - start.y) * dirx;
    lmin = std::min(lmin, lat);
    lmax = std::max(lmax, lat);
  }
  r->lateral_amplitude_m = 0.5 * (lmax - lmin);
  r->lateral_amplitude = r->lateral_amplitude_m / L;
  *dirx_out = dirx;
  *diry_out = diry;
}

// Cycle means of the powers, the cost of transport and the per-joint and
// per-point distributions (Fig. 34B, 35).
void FillPowers(const kinematics::BodyShape& shape, const SwimWorkspace& ws, const CycleSums& sums,
                SwimResult* r) {
  const int P = shape.points(), NJ = shape.joints();
  const auto S = static_cast<double>(ws.vx.size());
  r->actuator_power_W = sums.actuator / S;
  r->dissipated_power_W = sums.dissipated / S;
  r->head_power_W = sums.head / S;
  // Per metre of forward travel: infinite when the body does not move
  // forward (at rest or tail first).
  r->cost_of_transport_J_per_m = r->mean_speed_m_s > 0 ? r->actuator_power_W / r->mean_speed_m_s
                                                       : std::numeric_limits<double>::infinity();
  r->peak_joint_torque_Nm = sums.peak_torque;
  r->joint_position.resize(static_cast<std::size_t>(NJ));
  r->joint_driven.resize(static_cast<std::size_t>(NJ));
  r->joint_torque_rms_Nm.resize(static_cast<std::size_t>(NJ));
  r->joint_power_W.resize(static_cast<std::size_t>(NJ));
  for (int j = 0; j < NJ; ++j) {
    const auto js = static_cast<std::size_t>(j);
    r->joint_position[js] = shape.joint_position(j);
    r->joint_driven[js] = shape.joint_driven(j) ? 1 : 0;
    r->joint_torque_rms_Nm[js] = std::sqrt(ws.torque_sum2[js] / S);
    r->joint_power_W[js] = ws.power_sum[js] / S;
  }
  r->point_position.resize(static_cast<std::size_t>(P));
  r->point_power_W.resize(static_cast<std::size_t>(P));
  for (int i = 0; i < P; ++i) {
    r->point_position[static_cast<std::size_t>(i)] = shape.point_position(i);
    r->point_power_W[static_cast<std::size_t>(i)] = ws.point_power_sum[static_cast<std::size_t>(i)] / S;
  }
}

// Trajectories of the tracked points (all steps) and the lateral RMS of
// every force point across the travel direction (last cycle, Fig. 31).
void FillTrajectories(const kinematics::BodyShape& shape, const SwimOptions& opt, const Pose& start,
                      double dirx, double diry, SwimWorkspace& ws, SwimResult* r) {
  const int P = shape.points(), S = opt.steps_per_cycle;
  const auto nS = static_cast<std::size_t>(S);
  const double L = shape.options().body_length_m;
  const std::size_t nt = opt.tracked_points.size(), nsteps = r->history.size();
  r->tracked_points = opt.tracked_points;
  r->tracked_x_m.assign(nt, std::vector<double>(nsteps));
  r->tracked_y_m.assign(nt, std::vector<double>(nsteps));
  std::vector<double> sum(static_cast<std::size_t>(P), 0.0), sum2(sum.size(), 0.0);
  for (std::size_t k = 0; k < nsteps; ++k) {
    const SwimStep& s = r->history[k];
    shape.Evaluate(static_cast<double>(k % nS) / S, &ws.shape);
    const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad);
    for (std::size_t t = 0; t < nt; ++t) {
      const kinematics::ShapePoint p = shape.PointAt(ws.shape, opt.tracked_points[t]);
      r->tracked_x_m[t][k] = s.x_m + c * p.x - sn * p.y;
      r->tracked_y_m[t][k] = s.y_m + sn * p.x + c * p.y;
    }
    if (k >= nsteps - nS) {
      for (int i = 0; i < P; ++i) {
        const kinematics::ShapePoint& p = ws.shape.points[static_cast<std::size_t>(i)];
        const double px = s.x_m + c * p.x - sn * p.y - start.x;
        const double py = s.y_m + sn * p.x + c * p.y - start.y;
        const double lat = -px * diry + py * dirx;
        sum[static_cast<std::size_t>(i)] += lat;
        sum2[static_cast<std::size_t>(i)] += lat * lat;
      }
    }
  }
  r->lateral_rms.resize(static_cast<std::size_t>(P));
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double mean = sum[i] / S;
    r->lateral_rms[i] = std::sqrt(std::max(0.0, sum2[i] / S - mean * mean)) / L;
  }
}

void FillStatus(const Tally& t, int instants, SwimResult* r) {
  r->status = t.all_converged ? SwimStatus::CONVERGED : SwimStatus::NOT_CONVERGED;
  std::ostringstream msg;
  msg.precision(3);
  msg << (t.all_converged ? "balanced" : "NOT balanced") << " at " << instants
      << " instants, largest relative residual " << t.max_residual << ", " << r->newton_iterations
      << " Newton iterations";
  if (r->fallback_steps > 0) msg << ", " << r->fallback_steps << " with a fallback";
  if (r->widened_rest_steps > 0)
    msg << ", " << r->widened_rest_steps << " with a point at rest within a widened rest speed";
  r->message = msg.str();
}

}  // namespace

SwimResult Swim(const ElementLaw& law, const kinematics::BodyShape& shape, const SwimOptions& opt,
                SwimWorkspace* workspace) {
  CheckSwimInputs(law, opt);
  SwimWorkspace local;
  SwimWorkspace& ws = workspace ? *workspace : local;
  PrepareWorkspace(shape, opt, ws);
  const Context ctx = MakeContext(law, shape, opt);
  const int P = shape.points(), S = opt.steps_per_cycle, C = opt.cycles;
  const double dt = 1.0 / (S * opt.frequency_hz);

  SwimResult r;
  r.wavelength_m = shape.wavelength_m();
  if (opt.record_history) {
    const std::size_t n = static_cast<std::size_t>(S) * static_cast<std::size_t>(C);
    r.history.resize(n);
    r.point_force_x_N.assign(n, std::vector<double>(static_cast<std::size_t>(P)));
    r.point_force_y_N.assign(n, std::vector<double>(static_cast<std::size_t>(P)));
  }
  Tally tally;
  CycleSums sums;
  Eigen::Vector3d z = Eigen::Vector3d::Zero(), z_prev = z;
  Pose pose{opt.initial_x_m, opt.initial_y_m, opt.initial_heading_rad}, start = pose;
  // Solve half a cycle and mirror it where the symmetry holds (see
  // MirrorHalfCycle).
  const bool mirror = opt.use_symmetry && S % 2 == 0;
  const int K = mirror ? S / 2 : S;
  for (int cyc = 0; cyc < C; ++cyc) {
    const bool last = cyc == C - 1;
    for (int k = 0; k < K; ++k) {
      shape.Evaluate(static_cast<double>(k) / S, &ws.shape);
      // Warm start: linear extrapolation of the last two instants.
      if (cyc > 0 || k >= 2) {
        const Eigen::Vector3d guess = 2 * z - z_prev;
        z_prev = z;
        z = guess;
      } else {
        z_prev = z;
      }
      const InstantOutcome o = SolveInstantRobustly(ctx, z_prev, &z, ws, &r.widened_rest_steps);
      CountInstant(o, &tally, &r);
      StoreVelocity(ctx, z, static_cast<std::size_t>(k), cyc, ws, &tally);
      const InstantPowers pw = AccumulateInstant(ctx, ws, last, &sums);
      if (opt.record_history)
        RecordStep(ctx, ws, static_cast<std::size_t>(cyc * S + k), (cyc * S + k) * dt, pw, o, &r);
    }
    if (mirror) MirrorHalfCycle(cyc, K, dt, opt.record_history, P, ws, &r);
    if (last) start = pose;
    IntegratePose(dt, ws, &pose, opt.record_history ? &r.history : nullptr,
                  static_cast<std::size_t>(cyc * S));
  }
  if (mirror) {  // the mirrored half contributes equally to the cycle sums
    for (double& v : ws.torque_sum2) v *= 2;
    for (double& v : ws.power_sum) v *= 2;
    for (double& v : ws.point_power_sum) v *= 2;
    sums.actuator *= 2;
    sums.dissipated *= 2;
    sums.head *= 2;
  }
  double dirx = 0, diry = 0;
  FillMotion(ws, start, pose, shape.options().body_length_m, opt.frequency_hz, &r, &dirx, &diry);
  FillPowers(shape, ws, sums, &r);
  r.max_joint_angle_deg = tally.max_beta * 180 / kPi;
  r.max_residual = tally.max_residual;
  r.periodicity_error =
      C > 1 ? (tally.vmax > 0 ? tally.period_error / tally.vmax : 0.0) : SwimResult::kNaN;
  if (opt.record_history) FillTrajectories(shape, opt, start, dirx, diry, ws, &r);
  FillStatus(tally, S * C, &r);
  return r;
}

SwimResult Swim(const forcelaw::ForceLaw& law, const kinematics::BodyShapeOptions& shape_options,
                const SwimOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw Error(err);
  const ElementLaw table(law);
  const kinematics::BodyShape shape(shape_options);
  return Swim(table, shape, options);
}

BalanceCheck CheckBalance(const forcelaw::ForceLaw& law, const kinematics::BodyShape& shape,
                          const SwimOptions& opt, double tau, double vx, double vy, double omega) {
  kinematics::ShapeState st;
  shape.Prepare(&st);
  shape.Evaluate(tau, &st);
  const double f = opt.frequency_hz;
  const double W = opt.body_height_m * shape.link_length_m() / shape.points_per_link();
  BalanceCheck b;
  auto add = [&](const kinematics::ShapePoint& p, bool cap) {
    const double ux = vx - omega * p.y + f * p.vx, uy = vy + omega * p.x + f * p.vy;
    const double nx = -p.ty, ny = p.tx;
    const double ut = ux * p.tx + uy * p.ty, un = ux * nx + uy * ny;
    const double speed = std::hypot(ut, un);
    if (speed == 0) return;
    const double s_rest = opt.rest_speed * f * shape.options().body_length_m;
    const double ramp = law.model() != forcelaw::Model::VISCOUS_EQ10 && speed < s_rest
                            ? speed / s_rest
                            : 1.0;
    const double psi = std::atan2(std::fabs(un), std::fabs(ut));
    Components<double> P;
    double w;
    if (cap) {
      P = law.HeadCapForce(psi, speed);
      if (opt.head == HeadModel::CYLINDER) P = {0.0, law.CylinderTotalForce(psi).par};
      w = opt.head_scale * HeadCapAreaFactor(opt.head, law.head_cap_area_m2());
    } else {
      P = law.BodyStress(psi, speed);
      P.perp *= opt.body_force.normal_factor();
      P.par *= opt.body_force.parallel_factor();
      w = W;
    }
    const double ft = -w * ramp * ((ut > 0) - (ut < 0)) * P.par;
    const double fn = -w * ramp * ((un > 0) - (un < 0)) * P.perp;
    const double fx = ft * p.tx + fn * nx, fy = ft * p.ty + fn * ny;
    b.fx_N += fx;
    b.fy_N += fy;
    b.mz_Nm += p.x * fy - p.y * fx;
    b.force_scale_N += std::hypot(fx, fy);
  };
  for (const auto& p : st.points) add(p, false);
  if (opt.head != HeadModel::NONE) add(st.head, true);
  return b;
}

std::string SwimResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << EnumName(status) << ": speed per cycle = " << speed_per_cycle
     << " L, eta = " << wave_efficiency << ", yaw amplitude = " << yaw_amplitude_deg
     << " deg, CoT = " << cost_of_transport_J_per_m << " J/m (" << message << ")";
  return os.str();
}

}  // namespace grft::rft
