#pragma once
// The DEM time loop. Velocity Verlet (kick-drift-kick) for translation; for clumps the drift
// rotates with the symplectic splitting of rigid_rotation.h and the kicks add torque to the
// world-frame angular momentum. Contact forces use the velocities after the first half kick.
//
//   v(t+dt/2) = v(t) + dt/2 F(t)/m          L(t+dt/2) = L(t) + dt/2 T(t)
//   x(t+dt)   = x(t) + dt v(t+dt/2)         q(t+dt)   = free rotation of q(t) by L(t+dt/2)
//   F(t+dt)   = contacts(x(t+dt), v(t+dt/2)) + m g
//   v(t+dt)   = v(t+dt/2) + dt/2 F(t+dt)/m  L(t+dt)   = L(t+dt/2) + dt/2 T(t+dt)
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/contact/contact_law.h"
#include "dem/neighbors/neighbor_list.h"
#include "dem/particles/particle_system.h"
#include "dem/walls/wall.h"

namespace dem {

struct SimulationSettings {
  real time_step = 1e-6;               ///< [s]; 0 = automatic (auto_time_step_fraction x critical)
  real auto_time_step_fraction = 0.1;  ///< used when time_step = 0
  Vec3 gravity = Vec3(0, 0, -9.81);    ///< [m/s^2]
  real skin = 0;                       ///< Verlet skin [m]; 0 = half the smallest radius (set by setup)
  real time_step_safety = 0.2;         ///< refuse dt above this fraction of the critical step
  ContactModelChoice contact;          ///< contact law
  int check_interval = 100;            ///< steps between NaN/inf checks
  /// Evaluate the linear law without rolling (the common elastic case) with the SIMD kernel of
  /// linear_contact_block.h; results are bit-identical to the scalar loop (false: scalar loop).
  bool vector_contacts = true;
  /// Cundall's non-viscous ("local") damping, 0 <= alpha < 1: every component of a body's
  /// unbalanced force (contacts + gravity) and torque loses alpha times its magnitude against
  /// the body's velocity, F_i -= alpha |F_i| sign(v_i) (PFC's "local damping", Yade's
  /// NewtonIntegrator damping). 0 = off: dissipation only in the contacts (restitution).
  real local_damping = 0;
};

/// One contact of the current state, for snapshots and the coupling layer.
struct ContactRecord {
  index_t sphere_i;
  std::int64_t sphere_j;  ///< -1 - wall index for a wall contact
  Vec3 point, normal;
  real overlap;
  real contact_radius;    ///< geometric: sqrt(R* delta) [m]
  real normal_force;      ///< [N]
  Vec3 tangential_force;  ///< on i [N]
};

class Simulation {
 public:
  Simulation(ParticleSystem& system, std::vector<Wall> walls, SimulationSettings settings);

  /// Validates the scene (throws InputError with what to change), builds the neighbour list and
  /// evaluates the initial forces. Called once before the first step (also by step()).
  void setup();
  void step();
  /// Runs n steps; `observer(step)` is called every `every` steps (0 = never).
  void run(std::size_t n, const std::function<void(const Simulation&)>& observer = {},
           std::size_t every = 0);

  real time() const { return time_; }
  std::uint64_t step_count() const { return step_; }
  const SimulationSettings& settings() const { return settings_; }
  ParticleSystem& system() { return system_; }
  const ParticleSystem& system() const { return system_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  NeighborList& neighbors() { return *neighbors_; }
  const NeighborList& neighbors() const { return *neighbors_; }

  /// Critical time step: linear law 2 sqrt(m_min / k_max) (thesis eq 3.12);
  /// Hertz law: Rayleigh step pi r_min sqrt(rho/G) / (0.1631 nu + 0.8766).
  real critical_time_step() const;

  /// Contacts currently touching (recomputed from the state; does not alter history).
  std::vector<ContactRecord> contacts() const;
  /// Number of touching contacts per sphere (pairs within one clump excluded; walls counted).
  std::vector<int> coordination() const;
  /// Potential energy stored in normal, tangential and rolling springs (linear law) [J].
  real elastic_energy() const;
  /// Gravitational potential energy -sum m g.x [J].
  real gravitational_energy() const;

  /// Restart support: sets time and step (particle, wall and neighbour state set separately).
  void set_clock(real time, std::uint64_t step) {
    time_ = time;
    step_ = step;
  }
  /// Restart support: validates the scene like setup(), then installs the saved neighbour list
  /// (with contact history) instead of building one, and keeps the saved forces.
  void setup_from_restart(real skin, NeighborList::State neighbor_state);

  /// Throws SimulationError if any state is not finite.
  void check_state() const;

 private:
  void validate_scene();
  /// Forces at the current state; then, if half_dt > 0, the second half kick.
  void compute_forces(real half_dt);
  template <class Law>
  void contact_forces(const Law& law, real half_dt);
  /// First half kick and drift of every body; returns true if a sphere moved more than half the
  /// Verlet skin since the last list build.
  bool kick_and_drift(real half_dt, real dt);

  ParticleSystem& system_;
  std::vector<Wall> walls_;
  SimulationSettings settings_;
  std::unique_ptr<NeighborList> neighbors_;
  real time_ = 0;
  std::uint64_t step_ = 0;
  bool ready_ = false;
  // Per-thread force/torque buffers (threads > 0); thread 0 writes into the sphere arrays.
  // They are kept all zero between steps: the reduction zeroes what it consumed, and only the
  // index range a thread touched [thread_lo_, thread_hi_) is read, so no full clear per step.
  std::vector<std::vector<Vec3>> thread_force_, thread_torque_;
  std::vector<std::ptrdiff_t> thread_lo_, thread_hi_;
  // The kick of kick_and_drift() zeroes the sphere forces it consumed (the arrays are in cache
  // there), so the force pass does not clear them again.
  bool forces_zeroed_ = false;
  // Pair-loop split between threads, balanced by cost (touching pairs cost several times more
  // than listed pairs that are apart); recomputed at each neighbour-list build. Deterministic:
  // it depends only on the state at the build and on the thread count.
  std::vector<std::ptrdiff_t> pair_split_;
  std::size_t split_build_ = std::size_t(-1);
  void balance_pairs(int n_threads);
  // Whether every sphere has the same material (the SIMD loop then fills the parameter lanes
  // once), for the sphere count and list build it was computed at.
  bool uniform_material_ = true;
  std::size_t uniform_for_n_ = std::size_t(-1), uniform_for_build_ = std::size_t(-1);
  void linear_pair_loop(std::ptrdiff_t p_begin, std::ptrdiff_t p_end, bool uniform_material,
                        Vec3* force, Vec3* torque, std::ptrdiff_t& lo, std::ptrdiff_t& hi);
  std::vector<std::vector<Vec3>> thread_wall_force_, thread_wall_torque_;
};

}  // namespace dem
