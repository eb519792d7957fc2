// Angle of repose of a DEM medium by the thesis's protocol (Sec. 4.5,
// footnote to the wedge model): "measured in separate simulations by tilting
// the initially horizontal container and recording the post avalanche
// surface orientation"; the thesis's simulated 3 mm glass gives
// γ = 13° ± 1° (experiment 20° ± 2°).
//
// A loose bed is prepared (PrepareBed), the container is tilted about the
// y axis by rotating gravity in the x-z plane, g = g (−sin θ, 0, −cos θ),
// at a constant rate up to the final tilt, and held there. Every sample
// interval the free surface is located and its angle to the (lab)
// horizontal is fitted (SurfaceAngleDeg), with the kinetic energy per grain.
//
// Post-avalanche angle (the result): the avalanche has happened once the
// kinetic energy per grain exceeded ke_avalanche (units m g d of the
// smallest grain); it is over at the first later sample at which the
// kinetic energy per grain is below ke_stop (the settled-bed criterion of
// bed.hpp) and the angle has changed by less than still_deg over the last
// still_window_s. Eq. 29's friction is regularised (no static friction), so
// a slope never stops creeping entirely: the rule reads the angle when the
// flow has died down, and the series records the creep afterwards.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "grft/dem/bed.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

struct ReposeOptions {
  BedOptions bed;                 ///< medium, container (lx, ly, fill height), seed, threads
  double tilt_deg = 30.0;         ///< final tilt of the container
  double rate_deg_s = 20.0;       ///< tilting rate
  double hold_s = 4.0;            ///< simulated time at the final tilt
  double sample_every_s = 0.05;   ///< surface fit and kinetic energy interval
  double ke_avalanche = 1e-3;     ///< avalanche seen: KE per grain > this x m g d
  double ke_stop = 1e-4;          ///< flow over: KE per grain < this x m g d ...
  double still_deg = 0.5;         ///< ... and the angle moved less than this ...
  double still_window_s = 1.0;    ///< ... over this window
  double fit_fraction = 0.8;      ///< middle part of the length used in the fit
  /// Friction regularisation x_t (contact.hpp) during the tilt and hold; the
  /// bed is always prepared with the medium's own. < 0: the medium's. Large
  /// x_t approaches Eq. 29's literal F_s = μ F_n (docs/dem.md, "Angle of repose").
  double tilt_tangential_damping_ratio = -1.0;
  /// The strict bounds ((0, 90), > 0, ...) are IsValid's; the declared
  /// ranges below are their closures (the flags' and the docs' ranges).
  bool IsValid(std::string* error) const;

  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    constexpr double inf = std::numeric_limits<double>::infinity();
    a.Section("bed", bed);
    a.Visit("tilt_deg", tilt_deg, Doc("final tilt of the container [deg], in (0, 90)").Range(0.0, 90.0));
    a.Visit("rate_deg_s", rate_deg_s, Doc("tilting rate [deg/s], > 0").Range(0.0, inf));
    a.Visit("hold_s", hold_s, Doc("simulated seconds held at the final tilt, > 0").Range(0.0, inf));
    a.Visit("sample_every_s", sample_every_s,
            Doc("surface fit and kinetic energy interval [s], in (0, hold_s]").Range(0.0, inf));
    a.Visit("ke_avalanche", ke_avalanche,
            Doc("avalanche seen: kinetic energy per grain > this x m g d (> ke_stop)").Range(0.0, inf));
    a.Visit("ke_stop", ke_stop,
            Doc("flow over: kinetic energy per grain < this x m g d, > 0").Range(0.0, inf));
    a.Visit("still_deg", still_deg,
            Doc("post-avalanche rule: the angle must move less than this [deg] over still_window_s, > 0")
                .Range(0.0, inf));
    a.Visit("still_window_s", still_window_s,
            Doc("post-avalanche rule: the angle must move less than still_deg over this [s]")
                .Range(0.0, inf));
    a.Visit("fit_fraction", fit_fraction,
            Doc("middle part of the length used in the surface fit, in (0, 1]").Range(0.0, 1.0));
    a.Visit("tilt_tangential_damping_ratio", tilt_tangential_damping_ratio,
            Doc("friction regularisation x_t during the tilt and hold (< 0: the medium's)").Range(-inf, 1e6));
  }
};

struct ReposeSample {
  double t_s = 0.0;          ///< time since the tilt started
  double tilt_deg = 0.0;     ///< container tilt at t
  double angle_deg = 0.0;    ///< surface angle to the horizontal
  double ke_mgd = 0.0;       ///< kinetic energy per grain in m g d
};

struct ReposeResult {
  BedResult bed;
  std::vector<ReposeSample> series;
  bool avalanche_seen = false;
  bool stopped = false;           ///< the post-avalanche rule was met
  double t_stop_s = -1.0;         ///< time of the post-avalanche reading
  double angle_deg = -1.0;        ///< post-avalanche angle (valid when stopped)
  double initial_angle_deg = 0.0; ///< surface angle of the bed before tilting
  double final_angle_deg = 0.0;   ///< at the end of the hold
  std::size_t grains = 0;
};

/// Angle to the lab horizontal, in degrees, of the free surface of the
/// grains in `sim` for a container tilted by tilt_rad about y (gravity
/// toward −x and −z): the box's length is cut into columns one largest
/// diameter wide, the top of each column (highest z + r) is taken over the
/// middle `fit_fraction` of the length, and a least-squares line
/// z = a + b x through the tops gives atan(b) + tilt. Throws if fewer than
/// three columns hold grains.
double SurfaceAngleDeg(const Simulation& sim, double tilt_rad, double fit_fraction = 0.8);

/// Applies the post-avalanche rule (see the top of this file) to a series;
/// sets avalanche_seen, stopped, t_stop_s and angle_deg of `r`.
void ApplyPostAvalancheRule(const ReposeOptions& o, ReposeResult* r);

/// Prepares the bed, tilts and holds, and applies the rule. on_sample (if
/// set) sees every sample as it is taken (progress).
ReposeResult MeasureAngleOfRepose(const ReposeOptions& o,
                                  const std::function<void(const ReposeSample&)>& on_sample = {});

}  // namespace grft::dem
