// Building the plate law of a lift computation from what a user gives — a
// σ(α), τ(α) table, the Coulomb wedge model (optionally fitted to a table)
// or Li 2013's RFT — and the wedge-angle sweep of Fig. 49: the logic shared
// by `grft lift` and the Python module's grft.lift / grft.wedge_sweep, so
// both build the same law with the same checks and messages.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grft/core/record.hpp"
#include "grft/core/schema.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/plate_law.hpp"
#include "grft/lift/shape_integral.hpp"
#include "grft/lift/wedge_fit.hpp"
#include "grft/lift/wedge_model.hpp"

namespace grft::lift {

/// The model plate laws' options, declared: the flags --wedge-c-N,
/// --wedge-psi-deg, ..., --li-zeta-N-m3 and the keywords wedge_c_N, ...,
/// li_zeta_N_m3.
struct PlateModelOptions {
  WedgeModelOptions wedge;
  Li2013Options li;
  template <class A>
  void Describe(A& a) {
    a.Section("wedge", wedge);
    a.Section("li", li);
  }
};

/// What the plate law is built from: exactly one of `stress` (a table
/// already read, from a file or built in memory) or `model`.
struct PlateLawSpec {
  std::optional<PlateTable> stress;
  /// The depth at which `stress` was measured (overrides its depth_m); NaN:
  /// the table's, else `depth_m` (the intruder's depth, as in Sec. 4.4).
  double table_depth_m = std::numeric_limits<double>::quiet_NaN();
  std::optional<PlateModel> model;
  PlateModelOptions models;
  /// Wedge model: μ_peff = τ/σ from this table instead of the default profile.
  std::optional<PlateTable> wedge_friction;
  /// Wedge model: fit c, ψ̄, α_vp (and γ with fit_gamma) to this table's σ(α).
  std::optional<PlateTable> fit_wedge;
  bool fit_gamma = false;
  /// The intruder's depth (IntegrationOptions::depth_m; NaN when not given).
  double depth_m = std::numeric_limits<double>::quiet_NaN();
};

struct PlateLawSetup {
  std::shared_ptr<const PlateLaw> law;
  /// "table", "wedge" or "li2013".
  std::string kind;
  /// NaN for li2013 (its stresses per depth need no reference).
  double reference_depth_m = std::numeric_limits<double>::quiet_NaN();
  std::string reference_depth_source;
  /// The law's description: kind, file, rows, reference depth (table);
  /// c_N, psi_bar_deg, gamma_deg, alpha_vp_deg, plate_length_m,
  /// plate_width_m, reference_depth_m, friction (wedge); zeta_N_m3 (li2013).
  Record info;
  /// With fit_wedge: file, status, rms_residual_Pa, rows, iterations, fit_gamma.
  std::optional<Record> fit_info;
  std::string fit_report;  ///< the wedge fit's BriefReport ("" without one)
};

/// Builds the law. @throws grft::Error (naming the flag: --stress,
/// --table-depth-m, --fit-wedge) for no or two laws, a table without a depth,
/// invalid wedge parameters or a failed wedge fit.
PlateLawSetup MakePlateLaw(const PlateLawSpec& spec);

/// An angle [rad] in degrees with |value| < 1e-9 deg shown as 0 (the α range
/// of a result, free of round-off's -1e-15).
double TidyDegrees(double rad);

/// The mean length of the sweep's wedges: given (> 0), or long enough for
/// every angle (1.1 H at least; only the front face leads, so the forces do
/// not depend on it).
double SweepWedgeLength(const std::vector<double>& alpha_deg, double height_m, double mean_length_m);

struct WedgeSweep {
  std::vector<double> alpha_deg;
  double height_m = 0, mean_length_m = 0;
  std::vector<ShapeForces> forces;  ///< one per angle, all usable
};

/// The wedges of Fig. 48 of height H at each angle (in (0°, 180°)) through
/// IntegrateShape. @throws grft::Error for an angle outside (0, 180), H not in
/// [1e-9, 100] m, or an integral that fails ("wedge:ANGLE: why").
WedgeSweep SweepWedge(const std::vector<double>& alpha_deg, double height_m, double mean_length_m,
                      const PlateLaw& law, const IntegrationOptions& options);

}  // namespace grft::lift
