// Force Eigen's small fixed-size expressions inline in the hot contact loop: with the whole
// contact law inlined, GCC otherwise stops inlining them (measured: ~23 % of the step in calls).
#define EIGEN_STRONG_INLINE inline __attribute__((always_inline))

#include "dem/integrate/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/contact/linear_contact_block.h"
#include "dem/core/error.h"
#include "dem/integrate/rigid_rotation.h"

namespace dem {

namespace {
int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Calls f with the contact law chosen at setup, as a value whose operator() evaluates a contact
// (static dispatch in the hot loop, style G3). Pairwise model overrides take the branching law.
template <class F>
void with_law(const ContactModelChoice& c, const MaterialTable& materials, F&& f) {
  // The rolling spring exists for the elastic laws only: setup's history_size(materials) has
  // already refused it with Burger's pairs, so it is not checked again on every step here.
  if (c.rolling_spring()) {
    if (materials.has_pairwise_models())
      f(PairwiseContactLaw<true, false, true>{c.normal});
    else if (c.normal == NormalModel::hertz)
      f(ContactLaw<HertzMindlin, true, true>{});
    else
      f(ContactLaw<LinearSpringDashpot, true, true>{});
    return;
  }
  if (c.uses_burgers(materials)) {  // Burger's pitch contacts (alone, or mixed with elastic pairs)
    const bool only_burgers = materials.all_pairs_use(NormalModel::burgers, c.normal);
    if (only_burgers && c.rolling)
      f(BurgersContactLaw<true>{});
    else if (only_burgers)
      f(BurgersContactLaw<false>{});
    else if (c.rolling)
      f(PairwiseContactLaw<true, true>{c.normal});
    else
      f(PairwiseContactLaw<false, true>{c.normal});
  } else if (materials.has_pairwise_models()) {
    if (c.rolling)
      f(PairwiseContactLaw<true>{c.normal});
    else
      f(PairwiseContactLaw<false>{c.normal});
  } else if (c.normal == NormalModel::hertz) {
    if (c.rolling)
      f(ContactLaw<HertzMindlin, true>{});
    else
      f(ContactLaw<HertzMindlin, false>{});
  } else {
    if (c.rolling)
      f(ContactLaw<LinearSpringDashpot, true>{});
    else
      f(ContactLaw<LinearSpringDashpot, false>{});
  }
}

struct PairState {  // geometry and kinematics of one sphere pair
  ContactGeometry geometry;
  ContactKinematics kinematics;
  real arm_i, arm_j;
};

[[gnu::always_inline]] inline bool pair_state(const SphereArrays& s, index_t i, index_t j, real dt,
                                             PairState& out) {
  const Vec3 d = s.position[i] - s.position[j];
  const real r_sum = s.radius[i] + s.radius[j];
  const real dist2 = d.squaredNorm();
  if (dist2 >= r_sum * r_sum) return false;
  const real dist = std::sqrt(dist2);
  const Vec3 n = d * (1.0 / dist);
  const real overlap = r_sum - dist;
  out.arm_i = s.radius[i] - 0.5 * overlap;
  out.arm_j = s.radius[j] - 0.5 * overlap;
  out.geometry.normal = n;
  out.geometry.overlap = overlap;
  out.geometry.effective_radius = s.radius[i] * s.radius[j] / r_sum;
  const real mi = s.body_mass[i], mj = s.body_mass[j];
  out.geometry.effective_mass = mi * mj / (mi + mj);
  // v_i + w_i x (-arm_i n) - v_j - w_j x (arm_j n)
  out.kinematics.relative_velocity =
      s.velocity[i] - s.velocity[j] -
      (out.arm_i * s.angular_velocity[i] + out.arm_j * s.angular_velocity[j]).cross(n);
  out.kinematics.relative_angular_velocity = s.angular_velocity[i] - s.angular_velocity[j];
  out.kinematics.dt = dt;
  return true;
}

struct WallState {
  ContactGeometry geometry;
  ContactKinematics kinematics;
  Vec3 point;
};

[[gnu::always_inline]] inline bool wall_state(const SphereArrays& s, const Wall& wall, index_t i,
                                             real dt, WallState& out) {
  const auto c = wall.contact(s.position[i], s.radius[i]);
  if (!c || c->overlap <= 0) return false;
  out.geometry.normal = c->normal;
  out.geometry.overlap = c->overlap;
  out.geometry.effective_radius = s.radius[i];
  out.geometry.effective_mass = s.body_mass[i];
  out.point = c->point;
  const Vec3 arm = c->point - s.position[i];
  out.kinematics.relative_velocity =
      s.velocity[i] + s.angular_velocity[i].cross(arm) - wall.velocity_at(c->point);
  out.kinematics.relative_angular_velocity = s.angular_velocity[i] - wall.angular_velocity();
  out.kinematics.dt = dt;
  return true;
}

void check_planes(const std::vector<Wall>& walls) {
  for (std::size_t a = 0; a < walls.size(); ++a)
    for (std::size_t b = a + 1; b < walls.size(); ++b) {
      const auto* pa = std::get_if<PlaneGeometry>(&walls[a].geometry());
      const auto* pb = std::get_if<PlaneGeometry>(&walls[b].geometry());
      if (!pa || !pb) continue;
      const real c = pa->normal.dot(pb->normal);
      const real gap = (pb->point - pa->point).dot(pa->normal);
      if (c < -1 + 1e-9 && gap <= 0)
        throw InputError(cat("walls '", walls[a].name(), "' and '", walls[b].name(),
                             "' overlap: they face each other with a gap of ", gap,
                             " m, so no particle fits between them; move one of them"));
      if (c > 1 - 1e-9 && std::abs(gap) < 1e-12)
        throw InputError(cat("walls '", walls[a].name(), "' and '", walls[b].name(),
                             "' coincide; remove one of them"));
    }
}

// Cundall's non-viscous damping of one body's unbalanced force (or torque) f against its
// velocity (or angular velocity) v, component by component: f_d -= alpha |f_d| sign(v_d).
// Zero at rest, so it leaves static equilibria alone; during a collision it stiffens the
// approach and softens the rebound, e = sqrt((1 - alpha) / (1 + alpha)) for a linear spring.
inline void damp_locally(Vec3& f, const Vec3& v, real alpha) {
  for (int d = 0; d < 3; ++d) {
    if (v[d] > 0)
      f[d] -= alpha * std::abs(f[d]);
    else if (v[d] < 0)
      f[d] += alpha * std::abs(f[d]);
  }
}
}  // namespace

Simulation::Simulation(ParticleSystem& system, std::vector<Wall> walls,
                       SimulationSettings settings)
    : system_(system), walls_(std::move(walls)), settings_(settings) {}

real Simulation::critical_time_step() const {
  const MaterialTable& m = system_.materials();
  bool uses_linear = settings_.contact.normal == NormalModel::linear;
  bool uses_hertz = settings_.contact.normal == NormalModel::hertz;
  for (std::size_t a = 0; a < m.size(); ++a)
    for (std::size_t b = 0; b < m.size(); ++b) {
      uses_linear |= m.pair(a, b).normal_model == NormalModel::linear;
      uses_hertz |= m.pair(a, b).normal_model == NormalModel::hertz;
    }
  real dt = 1e300;
  if (uses_linear) {
    real k_max = 0;
    for (std::size_t a = 0; a < m.size(); ++a)
      for (std::size_t b = 0; b < m.size(); ++b)
        if (m.pair(a, b).normal_model != NormalModel::burgers)  // Burger's pairs: see below
          k_max = std::max({k_max, m.pair(a, b).normal_stiffness, m.pair(a, b).tangential_stiffness});
    // Two bodies of the smallest contact mass: omega^2 = k / m*, m* = m/2; dt_crit = 2/omega.
    dt = 2 * std::sqrt(0.5 * system_.smallest_contact_mass() / k_max);
  }
  if (settings_.contact.uses_burgers(m))  // instantaneous stiffness 4 R* Km of the largest contact
    dt = std::min(dt, burgers_critical_time_step(m, settings_.contact.normal,
                                                *std::max_element(system_.spheres.radius.begin(), system_.spheres.radius.end()),
                                                system_.smallest_contact_mass()));
  if (uses_hertz) {
    // Rayleigh step of the particle materials (walls are geometry; their modulus may be huge).
    const SphereArrays& s = system_.spheres;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Material& mat = m[s.material[i]];
      const real rho = mat.density * system_.density_scale();
      dt = std::min(dt, pi * s.radius[i] * std::sqrt(rho / mat.shear_modulus()) /
                            (0.1631 * mat.poisson_ratio + 0.8766));
    }
  }
  return dt;
}

void Simulation::setup() {
  if (ready_) return;
  validate_scene();
  neighbors_ = std::make_unique<NeighborList>(settings_.skin, settings_.contact.history_size(system_.materials()));
  neighbors_->build(system_, walls_);
  // F(0) for the first half kick. The laws advance their per-contact history by one step as they
  // evaluate (tangential spring += v_t dt, Burger's dashpots), which belongs to the first step,
  // not to t = 0: evaluate on the history, then put the t = 0 history back.
  const std::vector<real> history = neighbors_->history();
  std::vector<std::vector<real>> wall_history(neighbors_->n_walls());
  for (std::size_t w = 0; w < wall_history.size(); ++w) wall_history[w] = neighbors_->wall_history(w);
  compute_forces(0);
  neighbors_->history() = history;
  for (std::size_t w = 0; w < wall_history.size(); ++w) neighbors_->wall_history(w) = wall_history[w];
  ready_ = true;
}

void Simulation::setup_from_restart(real skin, NeighborList::State neighbor_state) {
  settings_.skin = skin;
  validate_scene();
  neighbors_ = std::make_unique<NeighborList>(settings_.skin, settings_.contact.history_size(system_.materials()));
  neighbors_->set_state(std::move(neighbor_state));
  ready_ = true;
}

void Simulation::validate_scene() {
  SphereArrays& s = system_.spheres;
  if (s.size() == 0)
    throw InputError("the scene is empty: no particle was created (check the particle count, "
                     "the insertion region and the recipe)");
  if (!system_.materials().finalized())
    throw std::logic_error("MaterialTable::finalize() must be called before Simulation::setup()");
  if (settings_.time_step == 0) settings_.time_step = settings_.auto_time_step_fraction * critical_time_step();
  const real dt = settings_.time_step;
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError(cat("time_step = ", dt, " s must be > 0"));
  if (!(settings_.local_damping >= 0 && settings_.local_damping < 1))
    throw InputError(cat("local_damping = ", settings_.local_damping, " must be in [0, 1)"));
  for (const auto& w : walls_) {
    validate_wall(w);
    if (w.material() >= system_.materials().size())
      throw InputError(cat("wall '", w.name(), "': material index ", w.material(), " undefined"));
  }
  check_planes(walls_);
  const real critical = critical_time_step();
  if (dt > settings_.time_step_safety * critical)
    throw InputError(cat("time_step = ", dt, " s is above ", settings_.time_step_safety,
                         " x the critical step ", critical,
                         " s (stiffest contact, lightest body); use time_step <= ",
                         settings_.time_step_safety * critical, " s"));
  for (std::size_t i = 0; i < s.size(); ++i)
    for (const auto& w : walls_)
      if (const auto c = w.contact(s.position[i], s.radius[i]); c && c->overlap > s.radius[i])
        throw InputError(cat("sphere ", i, " at (", s.position[i].transpose(),
                             ") starts beyond wall '", w.name(),
                             "' (overlap > radius); move the insertion region inside the walls"));
  if (settings_.skin <= 0) {
    real r_min = 1e300;
    for (const real r : s.radius) r_min = std::min(r_min, r);
    settings_.skin = 0.5 * r_min;
  }
}

// Phase 1 of a step, fused so that one parallel loop per body kind does it all: first half kick,
// drift, member update and the displacement check of the Verlet list. Few synchronisation points
// matter: on a busy machine each one waits for the slowest, possibly descheduled, thread.
bool Simulation::kick_and_drift(real half_dt, real dt) {
  SphereArrays& s = system_.spheres;
  ClumpArrays& c = system_.clumps;
  const std::ptrdiff_t n = std::ptrdiff_t(s.size()), nc = std::ptrdiff_t(c.size());
  const std::vector<Vec3>& reference = neighbors_->reference_positions();
  const real limit2 = 0.25 * neighbors_->skin() * neighbors_->skin();
  const bool have_reference = reference.size() == s.size();
  int moved = have_reference ? 0 : 1;
#pragma omp parallel if (n > parallel_threshold) reduction(| : moved)
  {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (s.clump[i] < 0) {
        s.velocity[i] += (half_dt / s.body_mass[i]) * s.force[i];
        s.angular_velocity[i] += (half_dt * s.inverse_inertia[i]) * s.torque[i];
        s.position[i] += dt * s.velocity[i];
      }
      s.force[i].setZero();  // consumed (members: already summed into their clump)
      s.torque[i].setZero();
      if (s.clump[i] >= 0) continue;
      if (have_reference && (s.position[i] - reference[i]).squaredNorm() > limit2) moved = 1;
    }
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t k = 0; k < nc; ++k) {
      c.velocity[k] += (half_dt / c.mass[k]) * c.force[k];
      c.angular_momentum[k] += half_dt * c.torque[k];
      c.position[k] += dt * c.velocity[k];
      c.orientation[k] =
          rotate_free_body(c.orientation[k], c.angular_momentum[k], c.principal_inertia[k], dt);
      system_.update_members(std::size_t(k));
      if (have_reference)
        for (index_t m = c.first_member[k]; m < c.first_member[k] + c.n_members[k]; ++m)
          if ((s.position[m] - reference[m]).squaredNorm() > limit2) moved = 1;
    }
  }
  forces_zeroed_ = true;
  return moved != 0;
}

void Simulation::step() {
  if (!ready_) setup();
  const real dt = settings_.time_step;
  const bool moved = kick_and_drift(0.5 * dt, dt);
  for (auto& w : walls_) w.advance(time_, dt);
  time_ += dt;
  ++step_;
  if (moved || neighbors_->walls_need_rebuild(walls_)) neighbors_->build(system_, walls_);
  compute_forces(0.5 * dt);  // forces at t + dt, then the second half kick
  if (settings_.check_interval > 0 && step_ % std::uint64_t(settings_.check_interval) == 0)
    check_state();
}

void Simulation::run(std::size_t n, const std::function<void(const Simulation&)>& observer,
                     std::size_t every) {
  if (!ready_) setup();
  for (std::size_t k = 0; k < n; ++k) {
    step();
    if (observer && every > 0 && (k + 1) % every == 0) observer(*this);
  }
}

void Simulation::compute_forces(real half_dt) {
  with_law(settings_.contact, system_.materials(), [&](auto law) { contact_forces(law, half_dt); });
  // Clumps: sum member forces and moments about the centre of mass (thesis eqs 5.10-5.11), add
  // gravity, then the half kick (if any).
  SphereArrays& s = system_.spheres;
  ClumpArrays& c = system_.clumps;
  const Vec3 g = settings_.gravity;
  const std::ptrdiff_t nc = std::ptrdiff_t(c.size());
#pragma omp parallel for schedule(static) if (nc > parallel_threshold)
  for (std::ptrdiff_t k = 0; k < nc; ++k) {
    Vec3 f = c.mass[k] * g, t = Vec3::Zero();
    for (index_t m = c.first_member[k]; m < c.first_member[k] + c.n_members[k]; ++m) {
      f += s.force[m];
      t += (s.position[m] - c.position[k]).cross(s.force[m]) + s.torque[m];
    }
    if (settings_.local_damping > 0) {
      damp_locally(f, c.velocity[k], settings_.local_damping);
      damp_locally(t, system_.clump_angular_velocity(std::size_t(k)), settings_.local_damping);
    }
    c.force[k] = f;
    c.torque[k] = t;
    if (half_dt > 0) {
      c.velocity[k] += (half_dt / c.mass[k]) * f;
      c.angular_momentum[k] += half_dt * t;
    }
  }
}

void Simulation::balance_pairs(int n_threads) {
  const NeighborList& nl = *neighbors_;
  if (split_build_ == nl.n_builds() && pair_split_.size() == std::size_t(n_threads) + 1) return;
  split_build_ = nl.n_builds();
  // Cost model: a listed pair that is apart costs one distance test; a touching pair evaluates
  // the contact law, measured at about 6 times that.
  constexpr std::ptrdiff_t apart_cost = 1, touching_cost = 6;
  const SphereArrays& s = system_.spheres;
  const std::ptrdiff_t n_pairs = std::ptrdiff_t(nl.n_pairs());
  std::vector<std::ptrdiff_t> cost(std::size_t(n_pairs) + 1, 0);
  for (std::ptrdiff_t p = 0; p < n_pairs; ++p) {
    const index_t i = nl.first()[std::size_t(p)], j = nl.second()[std::size_t(p)];
    const real r = s.radius[i] + s.radius[j];
    const bool touching = (s.position[i] - s.position[j]).squaredNorm() < r * r;
    cost[std::size_t(p) + 1] = cost[std::size_t(p)] + (touching ? touching_cost : apart_cost);
  }
  pair_split_.assign(std::size_t(n_threads) + 1, n_pairs);
  pair_split_[0] = 0;
  std::ptrdiff_t p = 0;
  for (int t = 1; t < n_threads; ++t) {
    const std::ptrdiff_t target = cost.back() * t / n_threads;
    while (p < n_pairs && cost[std::size_t(p)] < target) ++p;
    pair_split_[std::size_t(t)] = p;
  }
}

// The sphere-sphere pairs [p_begin, p_end) of the linear law without rolling, through the
// SIMD kernel: blocks of listed pairs are split branch-free into touching and apart ones; the
// apart ones get their history cleared, the touching ones are gathered into a LinearContactBlock,
// evaluated, and their forces, torques and histories scattered back in pair order, so the sums
// are the scalar loop's, bit for bit.
void Simulation::linear_pair_loop(std::ptrdiff_t p_begin, std::ptrdiff_t p_end, bool uniform_material,
                                  Vec3* force, Vec3* torque, std::ptrdiff_t& lo, std::ptrdiff_t& hi) {
  const SphereArrays& s = system_.spheres;
  const MaterialTable& materials = system_.materials();
  NeighborList& nl = *neighbors_;
  constexpr std::size_t hs = CoulombTangential::history_size;
  const index_t* first = nl.first().data();
  const index_t* second = nl.second().data();
  real* history = nl.history().data();
  const real dt = settings_.time_step;
  constexpr int cap = LinearContactBlock::capacity;
  LinearContactBlock b;  // on the stack: lanes past the count hold stale values, never used
  std::ptrdiff_t touching_pair[cap], apart_pair[cap];
  index_t bi[cap], bj[cap];
  auto set_parameters = [&b](int k, const PairParameters& pp) {
    b.kn[k] = pp.normal_stiffness;
    b.kt[k] = pp.tangential_stiffness;
    b.damping[k] = pp.linear_damping;
    b.damping_ratio[k] = pp.tangential_damping_ratio;
    b.friction[k] = pp.friction;
  };
  if (uniform_material && s.size() > 0) {
    const PairParameters& pp = materials.pair(s.material[0], s.material[0]);
    for (int k = 0; k < LinearContactBlock::padded; ++k) set_parameters(k, pp);
  }
  for (std::ptrdiff_t p0 = p_begin; p0 < p_end; p0 += cap) {
    const std::ptrdiff_t p1 = std::min(p_end, p0 + cap);
    int c = 0, a = 0;
    for (std::ptrdiff_t p = p0; p < p1; ++p) {  // the distance test of pair_state
      const index_t i = first[p], j = second[p];
      const Vec3 d = s.position[i] - s.position[j];
      const real ri = s.radius[i], rj = s.radius[j];
      const real r_sum = ri + rj;
      const bool apart = d.squaredNorm() >= r_sum * r_sum;
      b.r_i[c] = ri;
      b.r_j[c] = rj;
      b.dx[c] = d.x();
      b.dy[c] = d.y();
      b.dz[c] = d.z();
      bi[c] = i;
      bj[c] = j;
      touching_pair[c] = p;
      apart_pair[a] = p;
      c += !apart;
      a += apart;
    }
    for (int k = 0; k < a; ++k) {  // separated: the history starts afresh
      real* h = history + std::size_t(apart_pair[k]) * hs;
      std::uint64_t bits[hs];
      std::memcpy(bits, h, sizeof bits);
      if (((bits[0] | bits[1] | bits[2]) << 1) == 0) continue;  // all +-0: nothing to write
      for (std::size_t q = 0; q < hs; ++q)
        if (h[q] != 0) h[q] = 0;
    }
    for (int k = 0; k < c; ++k) {
      const index_t i = bi[k], j = bj[k];
      b.m_i[k] = s.body_mass[i];
      b.m_j[k] = s.body_mass[j];
      const Vec3 dv = s.velocity[i] - s.velocity[j];
      b.dvx[k] = dv.x();
      b.dvy[k] = dv.y();
      b.dvz[k] = dv.z();
      const Vec3& wi = s.angular_velocity[i];
      const Vec3& wj = s.angular_velocity[j];
      b.wix[k] = wi.x();
      b.wiy[k] = wi.y();
      b.wiz[k] = wi.z();
      b.wjx[k] = wj.x();
      b.wjy[k] = wj.y();
      b.wjz[k] = wj.z();
      const real* h = history + std::size_t(touching_pair[k]) * hs;
      b.hx[k] = h[0];
      b.hy[k] = h[1];
      b.hz[k] = h[2];
      if (!uniform_material) set_parameters(k, materials.pair(s.material[i], s.material[j]));
    }
    evaluate_linear_block(b, c, dt);
    // Scatter. Pairs come sorted by i, and no pair of a run of equal i has that i as its j
    // (j > i), so the run's force and torque on i stay in registers, added in the same order
    // as one by one: the sums are bit-identical.
    index_t cur = c > 0 ? bi[0] : 0;
    Vec3 f_cur = c > 0 ? force[cur] : Vec3::Zero(), t_cur = c > 0 ? torque[cur] : Vec3::Zero();
    for (int k = 0; k < c; ++k) {
      const index_t i = bi[k], j = bj[k];
      if (i != cur) {
        force[cur] = f_cur;
        torque[cur] = t_cur;
        cur = i;
        f_cur = force[i];
        t_cur = torque[i];
      }
      real* h = history + std::size_t(touching_pair[k]) * hs;
      h[0] = b.hx[k];
      h[1] = b.hy[k];
      h[2] = b.hz[k];
      const Vec3 f(b.fx[k], b.fy[k], b.fz[k]);
      f_cur += f;
      force[j] -= f;
      t_cur += Vec3(b.tix[k], b.tiy[k], b.tiz[k]);
      torque[j] -= Vec3(b.tjx[k], b.tjy[k], b.tjz[k]);
      lo = std::min(lo, std::ptrdiff_t(std::min(i, j)));
      hi = std::max(hi, std::ptrdiff_t(std::max(i, j)) + 1);
    }
    if (c > 0) {
      force[cur] = f_cur;
      torque[cur] = t_cur;
    }
  }
}

template <class Law>
void Simulation::contact_forces(const Law& law, real half_dt) {
  SphereArrays& s = system_.spheres;
  const MaterialTable& materials = system_.materials();
  NeighborList& nl = *neighbors_;
  const std::size_t n = s.size();
  const std::size_t hs = Law::history_size;
  const real dt = settings_.time_step;
  const std::ptrdiff_t n_pairs = std::ptrdiff_t(nl.n_pairs());
  const int n_threads = n_pairs > parallel_threshold ? max_threads() : 1;
  if (int(thread_force_.size()) != n_threads) {
    thread_force_.assign(std::size_t(n_threads), {});
    thread_torque_.assign(std::size_t(n_threads), {});
  }
  // Every thread overwrites its own wall entries below, so these only need the right size
  // (no allocation per step).
  if (thread_wall_force_.size() != std::size_t(n_threads) ||
      (n_threads > 0 && thread_wall_force_[0].size() != walls_.size())) {
    thread_wall_force_.assign(std::size_t(n_threads), std::vector<Vec3>(walls_.size(), Vec3::Zero()));
    thread_wall_torque_.assign(std::size_t(n_threads), std::vector<Vec3>(walls_.size(), Vec3::Zero()));
  }
  for (int t = 1; t < n_threads; ++t) {  // new entries zero; old ones are zero (see the header)
    thread_force_[std::size_t(t)].resize(n, Vec3::Zero());
    thread_torque_[std::size_t(t)].resize(n, Vec3::Zero());
  }
  thread_lo_.assign(std::size_t(n_threads), std::ptrdiff_t(n));
  thread_hi_.assign(std::size_t(n_threads), 0);
  const index_t* first = nl.first().data();
  const index_t* second = nl.second().data();
  real* history = nl.history().data();

  if (n_threads > 1) balance_pairs(n_threads);
  const bool forces_zeroed = forces_zeroed_;
  forces_zeroed_ = false;
  const std::ptrdiff_t* split = pair_split_.data();
  // The SIMD kernel takes the elastic law without rolling; one material pair for all spheres
  // lets it fill the parameter lanes once per block instead of per contact.
  const bool vector_contacts = settings_.vector_contacts;
  bool uniform_material = true;
  if constexpr (std::is_same_v<Law, ContactLaw<LinearSpringDashpot, false>>)
    if (vector_contacts) {
      // Materials change only where spheres are added or removed, and that changes the count
      // or forces a list build: scan once per (count, build), not every step.
      if (uniform_for_n_ != n || uniform_for_build_ != nl.n_builds()) {
        uniform_material_ = true;
        for (std::size_t i = 1; i < n && uniform_material_; ++i)
          uniform_material_ = s.material[i] == s.material[0];
        uniform_for_n_ = n;
        uniform_for_build_ = nl.n_builds();
      }
      uniform_material = uniform_material_;
    }
  int team = 1;
#pragma omp parallel num_threads(n_threads) if (n_threads > 1)
  {
    const int tid = thread_id();
    // The runtime may give fewer threads than asked for; only buffers of threads that ran are
    // summed (read after the barrier below, which also makes `team` visible).
#pragma omp single nowait
    team = team_size();
    Vec3* force = tid == 0 ? s.force.data() : thread_force_[std::size_t(tid)].data();
    Vec3* torque = tid == 0 ? s.torque.data() : thread_torque_[std::size_t(tid)].data();
    // Thread 0 clears the sphere arrays unless the kick did; the other buffers are already zero.
    if (tid == 0 && !forces_zeroed) {
      std::fill(force, force + n, Vec3::Zero());
      std::fill(torque, torque + n, Vec3::Zero());
    }
    // The sphere indices this thread writes: with pairs sorted by i and partners near i, each
    // thread's static chunk touches a narrow band, so the reduction reads only that band.
    std::ptrdiff_t lo = std::ptrdiff_t(n), hi = 0;

    // This thread's share of the pairs: the balanced split (all of them on one thread). If the
    // runtime gave fewer threads than asked for, the last thread takes the remaining shares.
    const std::ptrdiff_t p_begin = n_threads > 1 ? split[tid] : 0;
    const std::ptrdiff_t p_end =
        n_threads > 1 ? (tid + 1 == team_size() ? n_pairs : split[tid + 1]) : n_pairs;
    bool pairs_done = false;
    if constexpr (std::is_same_v<Law, ContactLaw<LinearSpringDashpot, false>>) {
      if (vector_contacts) {
        linear_pair_loop(p_begin, p_end, uniform_material, force, torque, lo, hi);
        pairs_done = true;
      }
    }
    for (std::ptrdiff_t p = pairs_done ? p_end : p_begin; p < p_end; ++p) {
      const index_t i = first[p], j = second[p];
      real* h = history + std::size_t(p) * hs;
      PairState st;
      if (!pair_state(s, i, j, dt, st)) {
        // Separated: the history starts afresh. Most listed pairs are apart; writing only when
        // needed keeps their cache lines clean.
        for (std::size_t k = 0; k < hs; ++k)
          if (h[k] != 0) h[k] = 0;
        continue;
      }
      const PairParameters& pp = materials.pair(s.material[i], s.material[j]);
      const ContactForce cf = law(st.geometry, st.kinematics, pp, h);
      const Vec3 n_cross_f = st.geometry.normal.cross(cf.force);
      force[i] += cf.force;
      force[j] -= cf.force;
      torque[i] += cf.rolling_torque - st.arm_i * n_cross_f;
      torque[j] -= cf.rolling_torque + st.arm_j * n_cross_f;
      lo = std::min(lo, std::ptrdiff_t(std::min(i, j)));
      hi = std::max(hi, std::ptrdiff_t(std::max(i, j)) + 1);
    }

    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Wall& wall = walls_[w];
      const auto& candidates = nl.wall_spheres(w);
      real* wall_history = nl.wall_history(w).data();
      const Vec3 centre = wall.torque_centre();
      const std::ptrdiff_t nw = std::ptrdiff_t(candidates.size());
      Vec3 wall_force = Vec3::Zero(), wall_torque = Vec3::Zero();
      const std::uint16_t wall_material = wall.material();
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t k = 0; k < nw; ++k) {
        const index_t i = candidates[std::size_t(k)];
        real* h = wall_history + std::size_t(k) * hs;
        WallState st;
        if (!wall_state(s, wall, i, dt, st)) {
          for (std::size_t q = 0; q < hs; ++q)
            if (h[q] != 0) h[q] = 0;
          continue;
        }
        const PairParameters& pp = materials.pair(s.material[i], wall_material);
        const ContactForce cf = law(st.geometry, st.kinematics, pp, h);
        force[i] += cf.force;
        torque[i] += cf.rolling_torque + (st.point - s.position[i]).cross(cf.force);
        lo = std::min(lo, std::ptrdiff_t(i));
        hi = std::max(hi, std::ptrdiff_t(i) + 1);
        wall_force -= cf.force;
        wall_torque -= (st.point - centre).cross(cf.force) + cf.rolling_torque;
      }
      thread_wall_force_[std::size_t(tid)][w] = wall_force;
      thread_wall_torque_[std::size_t(tid)][w] = wall_torque;
    }
    thread_lo_[std::size_t(tid)] = lo;
    thread_hi_[std::size_t(tid)] = hi;

    // Sum the other threads' buffers (in thread order: deterministic), add gravity to free
    // spheres and give them the second half kick, all in one pass over the spheres.
    if (n_threads > 1) {
#pragma omp barrier
    }
    const Vec3 g = settings_.gravity;
    const real alpha = settings_.local_damping;
    const std::ptrdiff_t nn = std::ptrdiff_t(n);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < nn; ++i) {
      for (int t = 1; t < team; ++t) {
        if (i < thread_lo_[std::size_t(t)] || i >= thread_hi_[std::size_t(t)]) continue;
        Vec3& ft = thread_force_[std::size_t(t)][std::size_t(i)];
        Vec3& tt = thread_torque_[std::size_t(t)][std::size_t(i)];
        s.force[i] += ft;
        s.torque[i] += tt;
        ft.setZero();
        tt.setZero();
      }
      if (s.clump[i] >= 0) continue;
      s.force[i] += s.body_mass[i] * g;
      if (alpha > 0) {
        damp_locally(s.force[i], s.velocity[i], alpha);
        damp_locally(s.torque[i], s.angular_velocity[i], alpha);
      }
      if (half_dt > 0) {
        s.velocity[i] += (half_dt / s.body_mass[i]) * s.force[i];
        s.angular_velocity[i] += (half_dt * s.inverse_inertia[i]) * s.torque[i];
      }
    }
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    walls_[w].force = Vec3::Zero();
    walls_[w].torque = Vec3::Zero();
    for (int t = 0; t < team; ++t) {
      walls_[w].force += thread_wall_force_[std::size_t(t)][w];
      walls_[w].torque += thread_wall_torque_[std::size_t(t)][w];
    }
  }
}

std::vector<ContactRecord> Simulation::contacts() const {
  std::vector<ContactRecord> out;
  if (!neighbors_) return out;
  const SphereArrays& s = system_.spheres;
  const MaterialTable& materials = system_.materials();
  const NeighborList& nl = *neighbors_;
  const std::size_t hs = nl.history_size();
  with_law(settings_.contact, materials, [&](auto law) {
    std::vector<real> scratch(hs);
    for (std::size_t p = 0; p < nl.n_pairs(); ++p) {
      const index_t i = nl.first()[p], j = nl.second()[p];
      PairState st;
      if (!pair_state(s, i, j, 0.0, st)) continue;
      std::copy_n(&nl.history()[p * hs], hs, scratch.data());
      const ContactForce cf = law(st.geometry, st.kinematics,
                                  materials.pair(s.material[i], s.material[j]), scratch.data());
      const Vec3 n = st.geometry.normal;
      out.push_back({i, std::int64_t(j), s.position[j] + (s.radius[j] - 0.5 * st.geometry.overlap) * n,
                     n, st.geometry.overlap,
                     std::sqrt(st.geometry.effective_radius * st.geometry.overlap),
                     cf.normal_force, cf.force - cf.normal_force * n});
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const auto& candidates = nl.wall_spheres(w);
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        const index_t i = candidates[k];
        WallState st;
        if (!wall_state(s, walls_[w], i, 0.0, st)) continue;
        std::copy_n(&nl.wall_history(w)[k * hs], hs, scratch.data());
        const ContactForce cf = law(st.geometry, st.kinematics,
                                    materials.pair(s.material[i], walls_[w].material()),
                                    scratch.data());
        const Vec3 n = st.geometry.normal;
        out.push_back({i, -1 - std::int64_t(w), st.point, n, st.geometry.overlap,
                       std::sqrt(st.geometry.effective_radius * st.geometry.overlap),
                       cf.normal_force, cf.force - cf.normal_force * n});
      }
    }
  });
  return out;
}

std::vector<int> Simulation::coordination() const {
  std::vector<int> z(system_.n_spheres(), 0);
  for (const auto& c : contacts()) {
    ++z[c.sphere_i];
    if (c.sphere_j >= 0) ++z[std::size_t(c.sphere_j)];
  }
  return z;
}

real Simulation::elastic_energy() const {
  real e = 0;
  const auto& materials = system_.materials();
  const auto& s = system_.spheres;
  const NeighborList& nl = *neighbors_;
  const std::size_t hs = nl.history_size();
  auto model_of = [&](const PairParameters& p) {
    return p.normal_model == NormalModel::pair_default ? settings_.contact.normal : p.normal_model;
  };
  const bool rolling_spring = settings_.contact.rolling_spring();
  auto spring = [&](const PairParameters& p, const ContactGeometry& g, const real* h) {
    if (model_of(p) == NormalModel::linear) {
      const Vec3 xi(h[0], h[1], h[2]);
      real e = 0.5 * p.normal_stiffness * g.overlap * g.overlap + 0.5 * p.tangential_stiffness * xi.squaredNorm();
      if (rolling_spring && p.tangential_stiffness > 0) {  // M^2 / (2 k_r), k_r = k_t R*^2
        const real* m = h + CoulombTangential::history_size;  // the rolling moment follows the tangential spring
        const Vec3 moment(m[0], m[1], m[2]);
        const real r = g.effective_radius;
        e += 0.5 * moment.squaredNorm() / (p.tangential_stiffness * r * r);
      }
      return e;
    }
    return 0.0;  // Hertz: normal part added by the caller
  };
  for (std::size_t p = 0; p < nl.n_pairs(); ++p) {
    const index_t i = nl.first()[p], j = nl.second()[p];
    PairState st;
    if (!pair_state(s, i, j, 0.0, st)) continue;
    const auto& pp = materials.pair(s.material[i], s.material[j]);
    e += spring(pp, st.geometry, &nl.history()[p * hs]);
    if (model_of(pp) == NormalModel::hertz)
      e += 0.4 * four_thirds * pp.effective_modulus * std::sqrt(st.geometry.effective_radius) *
           std::pow(st.geometry.overlap, 2.5);
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto& candidates = nl.wall_spheres(w);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      WallState st;
      if (!wall_state(s, walls_[w], candidates[k], 0.0, st)) continue;
      const auto& pp = materials.pair(s.material[candidates[k]], walls_[w].material());
      e += spring(pp, st.geometry, &nl.wall_history(w)[k * hs]);
      if (model_of(pp) == NormalModel::hertz)
        e += 0.4 * four_thirds * pp.effective_modulus * std::sqrt(st.geometry.effective_radius) *
             std::pow(st.geometry.overlap, 2.5);
    }
  }
  return e;
}

real Simulation::gravitational_energy() const {
  real e = 0;
  const auto& s = system_.spheres;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.clump[i] < 0) e -= s.body_mass[i] * settings_.gravity.dot(s.position[i]);
  const auto& c = system_.clumps;
  for (std::size_t k = 0; k < c.size(); ++k) e -= c.mass[k] * settings_.gravity.dot(c.position[k]);
  return e;
}

void Simulation::check_state() const {
  const auto& s = system_.spheres;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!s.position[i].allFinite() || !s.velocity[i].allFinite() || !s.force[i].allFinite())
      throw SimulationError(cat(
          "step ", step_, " (t = ", time_, " s): sphere ", i,
          s.clump[i] >= 0 ? cat(" (clump ", s.clump[i], ")") : std::string(),
          " has a non-finite position, velocity or force. The time step ", settings_.time_step,
          " s may be too large for the contact stiffness (critical ", critical_time_step(),
          " s), or the input has an overlap too deep; reduce time_step or check the scene"));
}

}  // namespace dem
