// Bed preparation (thesis Sec. 3.2.1): random placement, overlap removal,
// settling under gravity, and measurement in an interior window.
//
//  1. N particles (bi-disperse by the medium's number fraction) are placed
//     uniformly at random in the box lx × ly × H_place, where H_place is the
//     height at the placement volume fraction φ_place (default 0.35): the
//     thesis's "randomly distributing the particles in the volume
//     corresponding to the desired volume fraction".
//  2. Overlaps are removed by iterative relaxation (Jacobi sweeps that move
//     every particle by half of each overlap along the contact normal, as in
//     the relaxation method the thesis cites [95]) until the largest overlap
//     is below 0.1 % of a diameter.
//  3. The particles settle under gravity in the frictionless box with the
//     Eq. 29 normal force and STATIC friction between grains: the
//     preparation-only tangential spring (contact.hpp, k_t = k), with the
//     packing's settling friction: `loose` μ_settle = 0.2, `close` the
//     medium's own μ_pp (0.08 for 6 mm). A background drag −c m v (c = 10/s)
//     removes the energy faster. Stage 3 ends once t ≥ 1.5 × the free-fall
//     time and the kinetic energy per particle is below ke_threshold × m g d
//     (m, d of the small species; default 1e-4, rms speeds of about
//     0.014 √(g d), 3 mm/s for the 6 mm medium). Measured for the 6 mm
//     medium (docs/dem.md, Beds): loose φ = 0.587-0.599, close 0.624-0.628,
//     the thesis's 0.58-0.60 and 0.62-0.63.
//  4. Hand-off: spring and drag are switched off and the forces recomputed
//     with the medium's own law. With relax_with_medium_law the bed then
//     relaxes in it (at least 0.02 s, until the kinetic energy is below the
//     threshold again): the close bed does not change, the loose bed (held
//     by more friction than the medium has) compacts to φ ≈ 0.61.
//  5. φ is measured in an interior window 2 d from the side walls and the
//     floor and 3 d below the surface, as the exact particle volume inside
//     the window (SphereVolumeInBox) over the window volume (margins shrink
//     to a quarter of the extent for small beds).
#pragma once

#include <cstdint>
#include <string>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

/// Version of the preparation procedure below. Bump it whenever a change
/// alters the beds PrepareBed makes from the same options, so that caches
/// keyed on the options (experiment.cpp's bed cache) are not reused.
/// 1: settling with Eq. 29 friction only; 2: settling with a tangential
/// spring (static friction), exact-volume φ.
inline constexpr int kBedPreparationVersion = 2;

enum class Packing { LOOSE, CLOSE };
inline constexpr EnumTable<Packing, 2> kPackingNames{
    {{{Packing::LOOSE, "loose"}, {Packing::CLOSE, "close"}}}};
constexpr const auto& EnumNames(Packing) { return kPackingNames; }
/// EnumName(p) as a std::string (kept for the table and LAMMPS metadata writers).
inline std::string PackingToString(Packing p) { return std::string(EnumName(p)); }

/// The settling keys BedOptions shares with a scene's [bed] table
/// (experiment.hpp): one declaration of their doc and range for both.
template <class Archive>
void DescribeSettling(Archive& a, double& ke_threshold, double& max_settle_time_s,
                      double& steps_per_contact) {
  a.Visit("ke_threshold", ke_threshold,
          schema::Doc("settled when the kinetic energy per particle is below this x m g d")
              .Range(1e-15, 1.0));
  a.Visit("max_settle_time_s", max_settle_time_s,
          schema::Doc("simulated time limit per settling stage [s]").Range(1e-3, 1e4));
  a.Visit("steps_per_contact", steps_per_contact,
          schema::Doc("settling time step: dt = Hertz contact time at the fall speed / this")
              .Range(10.0, 1e4));
}

struct BedOptions {
  Medium medium;
  double lx_m = 0.0, ly_m = 0.0;   ///< container floor size
  double height_m = 0.0;           ///< nominal fill height
  Packing packing = Packing::LOOSE;
  std::uint64_t seed = 1;
  double place_fraction = 0.35;    ///< φ during random placement
  /// Friction during settling (with the tangential spring, i.e. static
  /// friction); chosen so that the settled beds reach the thesis's φ
  /// (docs/dem.md, Beds). Negative: the medium's μ_pp.
  double mu_settle_loose = 0.2;
  double mu_settle_close = -1.0;
  double background_damping_per_s = 10.0;
  /// Tangential-spring stiffness during settling (stage 3) as a fraction of
  /// the medium's k (static friction, contact.hpp); 0: Eq. 29's friction only.
  double settle_spring_ratio = 1.0;
  /// After settling, continue in the medium's own law (Eq. 29 with μ_pp, no
  /// static friction) until the kinetic energy is below the threshold again.
  /// Off by default: the bed is handed off at the settled φ. On, it
  /// compacts to φ ≈ 0.63-0.64 whatever the packing (docs/dem.md, Beds).
  bool relax_with_medium_law = false;
  double ke_threshold = 1e-4;      ///< in units of m g d per particle
  double max_settle_time_s = 2.0;  ///< simulated time limit per settling stage
  double steps_per_contact = 40.0;
  int threads = 1;
  std::size_t min_rows_per_thread = 1000;  ///< EngineOptions::min_rows_per_thread
  bool progress = false;                   ///< (not declared: no part of the result)
  bool IsValid(std::string* error) const;

  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Section("medium", medium);
    a.Visit("lx_m", lx_m, Doc("container length along x [m] (at least 4 grain diameters)").Range(0.0, 100.0));
    a.Visit("ly_m", ly_m, Doc("container width along y [m] (at least 4 grain diameters)").Range(0.0, 100.0));
    a.Visit("height_m", height_m,
            Doc("nominal fill height [m] (at least 2 grain diameters)").Range(0.0, 100.0));
    a.Visit("packing", packing, Doc("settling friction: loose (phi ~ 0.59) or close (phi ~ 0.62)"));
    a.Visit("seed", seed, Doc("random seed (same seed: same bed, bit for bit)"));
    a.Visit("place_fraction", place_fraction,
            Doc("volume fraction during random placement").Range(0.01, 0.45));
    a.Visit("mu_settle_loose", mu_settle_loose,
            Doc("settling friction of a loose bed (negative: the medium's mu_pp)"));
    a.Visit("mu_settle_close", mu_settle_close,
            Doc("settling friction of a close bed (negative: the medium's mu_pp)"));
    a.Visit("background_damping_per_s", background_damping_per_s,
            Doc("background drag -c m v during settling [1/s]").Range(0.0, 1e4));
    a.Visit("settle_spring_ratio", settle_spring_ratio,
            Doc("tangential-spring stiffness during settling / the medium's k (0: Eq. 29's friction only)")
                .Range(0.0, 10.0));
    a.Visit("relax_with_medium_law", relax_with_medium_law,
            Doc("after the static-friction settling, relax in the medium's own Eq. 29 law (a bed at "
                "rest for runs; a loose bed compacts to phi ~ 0.61, docs/dem.md)"));
    DescribeSettling(a, ke_threshold, max_settle_time_s, steps_per_contact);
    a.Visit("threads", threads, Doc("OpenMP threads (results do not depend on it)").Range(1, 256));
    a.Visit("min_rows_per_thread", min_rows_per_thread,
            Doc("particles per thread below which fewer threads are used"));
  }
  /// Number of particles that fills lx × ly × height at the nominal φ of
  /// the packing (0.59 loose, 0.63 close).
  long ParticleCount() const;
};

struct BedInfo {
  long n = 0;
  double volume_fraction = -1.0;  ///< in the interior window
  double height_m = -1.0;         ///< bed volume / (lx ly φ)
  double kinetic_energy_J = -1.0;
  double max_overlap_fraction = -1.0;
  long window_particles = 0;
};

enum class BedStatus { NOT_RUN, SETTLED, NOT_SETTLED };
inline constexpr EnumTable<BedStatus, 3> kBedStatusNames{{{{BedStatus::NOT_RUN, "NOT_RUN"},
                                                           {BedStatus::SETTLED, "SETTLED"},
                                                           {BedStatus::NOT_SETTLED, "NOT_SETTLED"}}}};
constexpr const auto& EnumNames(BedStatus) { return kBedStatusNames; }

struct BedResult {
  BedStatus status = BedStatus::NOT_RUN;
  std::string message = "PrepareBed was not called";
  BedInfo info;
  long relax_iterations = -1;
  double settle_time_s = -1.0;
  /// φ at the end of stage 3 (settling friction), before the relaxation
  /// with the medium's own law.
  double settled_volume_fraction = -1.0;
  std::string BriefReport() const;
};

/// Prepares a bed; the simulation holds it afterwards (real μ_pp, no drag).
Simulation PrepareBed(const BedOptions& options, BedResult* result);

/// Measures a bed in its container (box lx, ly from the scene). φ is the
/// particle volume inside the interior window (each sphere's part inside
/// it: SphereVolumeInBox) over the window volume.
BedInfo MeasureBed(const Simulation& sim);

/// Volume of the part of a sphere (centre c, radius r) inside the box
/// [lo, hi] (each side longer than 2r): the sphere minus the caps beyond
/// each face (π h² (3r − h)/3), plus the parts beyond two faces at the box's
/// edges (subtracted twice); the parts beyond three faces (corners) are
/// neglected, an error of order 8 r³ / box volume.
double SphereVolumeInBox(Vec3 c, double r, Vec3 lo, Vec3 hi);

/// Total vertical force transmitted by particle–particle contacts across the
/// horizontal plane at height z (pairs with centres on either side) [N].
/// In a static bed with frictionless side walls it equals the weight of the
/// particles above the plane.
double VerticalForceAcross(const Simulation& sim, double z_m);

}  // namespace grft::dem
