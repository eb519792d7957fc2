// The DEM system: particles (struct-of-arrays of Vec3), species, container
// walls, an intruder hook (issue 8), and the engine that advances them.
//
// Time integration: velocity Verlet (kick–drift–force–kick), as LAMMPS's
// `fix nve`. The thesis's Eq. 30 is the semi-implicit (symplectic) Euler
// scheme x += v dt, F(x(t), v(t−dt)), v += F dt / m; velocity Verlet costs
// the same one force evaluation per step but is second order in dt for the
// elastic part (energy error O(dt²) instead of O(dt)), and identical in its
// sequence to LAMMPS, which makes the side-by-side comparisons of issues 7
// and 9 exact. The velocity-dependent parts of Eq. 29 (G_n, friction) use the
// half-step velocity v(t + dt/2), again as LAMMPS does.
//
// Determinism: each pair (i < j) is evaluated once from i's half list; its
// force is stored per list entry, added to f_i in list order (pass 1), and
// subtracted from f_j in increasing i through a reverse index (pass 2). Every
// sum has a fixed order per particle, so the result does not depend on the
// number of OpenMP threads or their scheduling, and Newton's third law holds
// exactly (the same stored value enters both particles). Reductions are
// max() only, which is order-independent.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grft/core/units.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/neighbor.hpp"
#include "grft/dem/vec3.hpp"

namespace grft::dem {

/// One particle size class; the species index is stored per particle.
struct Species {
  double radius_m = 0.0;
  double mass_kg = 0.0;
};

/// A flat wall n·x = offset; particles live on the side n·x > offset.
/// Uses the Eq. 29 normal law with the wall's own friction (container walls
/// are frictionless in the thesis; the floor of the friction test is not).
struct PlaneWall {
  Vec3 normal{0, 0, 1};  ///< unit normal pointing into the domain
  double offset_m = 0.0;
  double mu = 0.0;
  std::string label;
};

/// Result of an intruder's surface query for one sphere (issue 8 hook).
struct SurfaceContact {
  Vec3 normal;          ///< unit normal from the surface toward the sphere centre
  double overlap_m = 0;  ///< radius − signed distance (> 0 in contact)
  Vec3 surface_velocity;
  int face = 0;          ///< face label for per-face force accounting
  /// Contact point on the body's surface (lab), centre − (radius − overlap)·normal;
  /// filled by bodies that need the point (torques: ArticulatedSwimmer,
  /// swimmer.hpp), left at zero by the others.
  Vec3 point;
};

/// A rigid body described by a signed distance (issue 8). The engine calls
/// Query() for each particle near the body's bounding box, applies Eq. 29
/// with `Params()`, and hands the reaction forces back per face, in particle
/// order (deterministic). RigidIntruder (intruder.hpp) implements it.
class Intruder {
 public:
  virtual ~Intruder() = default;
  /// Axis-aligned bounds, enlarged by the caller by the largest radius.
  virtual void Bounds(Vec3* lo, Vec3* hi) const = 0;
  /// True when a sphere at `centre` with `radius` overlaps the body.
  virtual bool Query(Vec3 centre, double radius, SurfaceContact* out) const = 0;
  virtual ContactParams Params() const = 0;
  virtual int FaceCount() const = 0;
  /// Called once per step after all contacts: force on the body per face
  /// (lab frame) and the number of particles in contact.
  virtual void ReceiveForces(const std::vector<Vec3>& force_per_face_N, long contacts) = 0;
  /// Called for every contact, in particle order, before ReceiveForces, with
  /// the contact as Query returned it and the force on the body (lab frame):
  /// what a body needs for torques (issue 15, swimmer.hpp). The default does
  /// nothing; rigid intruders need the per-face sums only.
  virtual void ReceiveContact(const SurfaceContact& /*contact*/, Vec3 /*force_on_body_N*/) {}
  /// Prescribed motion: move to time t (called before the force pass).
  virtual void AdvanceTo(double time_s) = 0;
};

enum ParticleFlags : std::uint8_t { kFixed = 1 };

/// Particle arrays (struct of arrays; each array has one entry per particle).
struct Particles {
  std::vector<Vec3> x;                 ///< position [m]
  std::vector<Vec3> v;                 ///< velocity [m/s]
  std::vector<Vec3> f;                 ///< force at the last evaluation [N]
  std::vector<std::uint32_t> id;       ///< stable identity (arrays get reordered)
  std::vector<std::uint8_t> species;   ///< index into Scene::species
  std::vector<std::uint8_t> flags;     ///< ParticleFlags
  std::size_t size() const { return x.size(); }
  void Add(Vec3 pos, Vec3 vel, std::uint8_t sp, std::uint8_t fl = 0);
  /// Removes the particles i for which remove(i) is true, keeping the order
  /// of the others; returns how many were removed.
  long RemoveIf(const std::function<bool(std::size_t)>& remove);
};

/// Everything that is fixed during a run.
struct Scene {
  Medium medium;
  std::vector<Species> species;  ///< at most 255
  std::vector<PlaneWall> walls;
  Vec3 gravity{0, 0, -kStandardGravity};  ///< [m/s²]
  /// Box the container spans (x, y) and its nominal height (z); informative.
  Vec3 box_m{0, 0, 0};
  /// Background viscous drag −c m v, for bed preparation only (0 in runs).
  double background_damping_per_s = 0.0;
  /// Friction μ_pp override used during settling (negative: the medium's).
  double mu_pp_override = -1.0;
  /// Bed preparation only: stiffness k_t of a tangential spring (static
  /// friction, contact.hpp TangentialSpringForce) between particles, in the
  /// units of k; 0 (runs, and every saved state): Eq. 29 as in the thesis.
  /// Not saved in states (io.hpp): a restored simulation has none.
  double prep_tangential_spring_k = 0.0;

  bool IsValid(std::string* error) const;
  ContactParams ParticleParticle() const;
  double MaxRadius() const;
  double MinRadius() const;
};

/// Adds species for the medium's two diameters (index 0 small, 1 large).
void AddMediumSpecies(Scene* scene);
/// Adds a floor at z = 0 and four side walls for a box lx × ly (open top).
void AddBoxWalls(Scene* scene, double lx_m, double ly_m, double mu_floor, double mu_sides);

/// Time-step choice from the Hertz contact time (contact.hpp) at the largest
/// expected impact speed, with reduced mass of two small particles:
/// dt = t_c(v_max) / steps_per_contact.
double ChooseTimeStep(const Scene& scene, double max_impact_speed_m_s, double steps_per_contact);

/// Threads a pass over n particles uses: `threads`, capped at one per
/// min_rows_per_thread particles (0: no cap), at least one.
int ThreadsForRows(std::size_t n, int threads, std::size_t min_rows_per_thread);

struct EngineOptions {
  double dt_s = -1.0;                 ///< time step [s]; required
  double skin_fraction = 0.1;         ///< Verlet skin as a fraction of the largest diameter
  double max_overlap_fraction = 0.05; ///< guard: overlap / smaller diameter
  /// Largest impact speed the scene is expected to see; dt must resolve
  /// the Hertz contact at this speed with at least min_steps_per_contact.
  double max_impact_speed_m_s = 1.0;
  double min_steps_per_contact = 10.0;
  int threads = 1;                    ///< OpenMP threads (results are identical for any value)
  /// At most one thread per this many particles (at least one thread): a
  /// step has two barriers of tens of µs under passive waiting, so a small
  /// system runs slower on more threads (571 grains: 134 s on 2 threads,
  /// 69 s on 1). 0: always `threads`. Results do not depend on it.
  std::size_t min_rows_per_thread = 1000;
  int reorder_every_builds = 20;      ///< spatial re-sort of the arrays (0: never)
  bool IsValid(const Scene& scene, std::string* error) const;
};

/// The engine: advances a Scene's particles. Owns the particle arrays and
/// the neighbor-search workspace; allocation happens only at list rebuilds.
class Simulation {
 public:
  /// Throws grft::Error when the scene, options or initial state are bad
  /// (non-finite values, dt too large for the Hertz contact time, ...).
  Simulation(Scene scene, Particles particles, EngineOptions options);

  /// Advances n steps. Throws grft::Error when the guard trips (overlap
  /// above max_overlap_fraction of a diameter, or a non-finite value); the
  /// state is then the one at the failing step (the caller keeps its last
  /// checkpoint; see run.hpp).
  void Advance(long n);

  const Scene& scene() const { return scene_; }
  Scene& mutable_scene() { return scene_; }
  const Particles& particles() const { return p_; }
  Particles& mutable_particles() { return p_; }
  const EngineOptions& options() const { return opt_; }
  long step() const { return step_; }
  double time() const { return static_cast<double>(step_) * opt_.dt_s; }
  double dt() const { return opt_.dt_s; }
  void set_threads(int threads) { opt_.threads = threads; }

  /// Kinetic energy Σ ½ m v² [J] (fixed particles excluded).
  double KineticEnergy() const;
  /// Largest overlap at the last force evaluation, as a fraction of the
  /// smaller diameter of the pair (or of the diameter, for walls).
  double max_overlap_fraction() const { return max_overlap_; }
  long neighbor_builds() const { return builds_; }
  /// Threads the passes use: EngineOptions::threads, capped at one per
  /// min_rows_per_thread particles.
  int threads_in_use() const;
  const NeighborList& neighbors() const { return nl_; }
  /// Bytes held by the particle arrays and the neighbor search.
  std::size_t MemoryBytes() const;

  void AddIntruder(std::shared_ptr<Intruder> body) { intruders_.push_back(std::move(body)); }

  // --- checkpoint support (io.cpp) ---
  /// Positions at the last neighbor build (the list is rebuilt from them on
  /// restore, so a restored run continues bit for bit).
  const std::vector<Vec3>& build_positions() const { return nl_.build_positions(); }
  /// Restores the full dynamic state; rebuilds the list from x_build.
  void Restore(Particles p, long step, long builds, const std::vector<Vec3>& x_build);
  /// Recomputes forces from the current x and v (after editing particles).
  void RecomputeForces();

 private:
  void Rebuild(bool allow_reorder);
  /// Maps the spring state ξ of the old lists onto the new ones (by pair;
  /// old_of_new: the re-sort permutation, empty if none).
  void CarrySpringState(const std::vector<std::uint32_t>& old_off,
                        const std::vector<std::uint32_t>& old_idx,
                        const std::vector<Vec3>& old_spring,
                        const std::vector<std::uint32_t>& old_of_new);
  /// Forces at the current x, v; with kick, also the closing half kick of
  /// velocity Verlet (fused to save a pass over the arrays). With
  /// drift_next (kick, no intruders), also the opening half kick and the
  /// drift of the next step (drifted_ tells whether it was done, need_build_
  /// whether a particle then moved more than skin/2).
  void ComputeForces(bool kick = false, bool drift_next = false);
  void CheckGuard();
  /// Recomputes wall_reach_ after a list build or a change of the walls.
  void UpdateWallReach();

  /// Contiguous row ranges of the threads in a pass over the particles:
  /// thread t takes rows [at[t], at[t + 1]) and took time[t] last time.
  /// Balance() moves the boundaries toward equal times. Only the speed
  /// depends on them: every row's sums have a fixed order.
  struct RowSplit {
    std::vector<std::size_t> at;
    std::vector<double> time;
    void Range(std::size_t n, std::size_t t, std::size_t nt, std::size_t* b, std::size_t* e) const;
    void Balance(std::size_t n, std::size_t threads);
  };

  Scene scene_;
  Particles p_;
  EngineOptions opt_;
  NeighborList nl_;
  std::vector<double> inv_mass_;   // per particle (0 for fixed)
  std::vector<Vec3> pair_force_;   // force on i of half-list entry k (i < j)
  // Preparation only: tangential-spring state ξ per half-list entry (empty
  // when Scene::prep_tangential_spring_k == 0), carried over list rebuilds.
  std::vector<Vec3> spring_;
  std::vector<std::uint32_t> reorder_;  // last re-sort, for CarrySpringState
  // Per particle: bit w set when wall w may touch it before the next build.
  std::vector<std::uint16_t> wall_reach_;
  std::vector<PlaneWall> reach_walls_;
  long reach_builds_ = -1;
  RowSplit split_pairs_;    // pass 1 (pair forces)
  RowSplit split_reduce_;   // pass 2 (reverse sums, kick, fused drift)
  bool drifted_ = false;
  bool need_build_ = false;
  std::vector<std::shared_ptr<Intruder>> intruders_;
  long step_ = 0;
  long builds_ = 0;
  double max_overlap_ = 0.0;
  double skin_m_ = 0.0;
  bool non_finite_ = false;
};

}  // namespace grft::dem
