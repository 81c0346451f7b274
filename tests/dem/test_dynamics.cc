// Verification of the time integration: rigid-body rotation, conservation laws, friction on an
// incline and between clumps in a groove, the static balance of a settled column, and rolling resistance (roll-out, slope,
// sphere-sphere, at-rest chatter).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "dem/integrate/rigid_rotation.h"
#include "dem/particles/clump_shapes.h"
#include "dem/particles/insertion.h"
#include "dem/scenes/container.h"
#include "scene_helpers.h"

namespace dem {
namespace {

Material linear_material(real restitution, real friction) {
  Material m;
  m.name = "grain";
  m.density = 1500;
  m.normal_stiffness = 2e4;
  m.tangential_stiffness = 2e4;
  m.restitution = restitution;
  m.friction = friction;
  return m;
}

TEST(VerificationRigidBody, FreeAsymmetricClumpConservesEnergyAndMomentum) {
  test::Scene scene;
  scene.materials.add(linear_material(1.0, 0.0));
  scene.finalize();
  const ClumpTemplate shape = ClumpTemplate::from_spheres(
      {{Vec3(0, 0, 0), 1e-3}, {Vec3(1.2e-3, 0.2e-3, 0), 0.7e-3}, {Vec3(0.1e-3, 0.9e-3, 0.5e-3), 0.5e-3}},
      300);
  ASSERT_GT(shape.principal_inertia[1] - shape.principal_inertia[0], 0.05 * shape.principal_inertia[0]);
  ASSERT_GT(shape.principal_inertia[2] - shape.principal_inertia[1], 0.05 * shape.principal_inertia[1]);
  // Spin mostly about the intermediate axis plus a little about the others: a tumbling motion
  // that a non-symplectic integrator would not keep on its energy surface.
  const Quat q0 = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  const Vec3 omega_body(2.0, 40.0, 3.0);
  scene.system->add_clump(shape, 0, Vec3::Zero(), q0, 0, Vec3(0.01, 0, 0),
                          q0 * omega_body);
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.time_step = 2e-6;  // omega dt = 8e-5
  Simulation sim(*scene.system, {}, s);
  sim.setup();
  const real e0 = scene.system->kinetic_energy();
  const Vec3 l0 = scene.system->clumps.angular_momentum[0];
  real max_energy_error = 0;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    if (k % 1000 == 0)
      max_energy_error = std::max(max_energy_error, std::abs(scene.system->kinetic_energy() / e0 - 1));
  }
  EXPECT_LT(std::abs(scene.system->kinetic_energy() / e0 - 1), 1e-6);
  EXPECT_LT(max_energy_error, 1e-6);
  EXPECT_LT((scene.system->clumps.angular_momentum[0] - l0).norm() / l0.norm(), 1e-12);
  // The body really tumbled: its orientation changed a lot.
  EXPECT_LT(std::abs(scene.system->clumps.orientation[0].dot(q0)), 0.999);
}

TEST(VerificationRigidBody, TorqueFreeSymmetricTopPrecessesAtTheEulerRate) {
  // Axisymmetric body (I1 = I2 != I3): the body-frame angular momentum precesses about axis 3
  // at Omega = (I3 - I1)/I1 omega3 (Euler's equations, closed form).
  const Vec3 inertia(1.0, 1.0, 2.0);
  const Vec3 omega_body(0.3, 0.0, 5.0);
  const Vec3 l_world = inertia.cwiseProduct(omega_body);  // q = identity at t = 0
  Quat q = Quat::Identity();
  const real dt = 1e-4;
  const int n = 20000;
  for (int k = 0; k < n; ++k) q = rotate_free_body(q, l_world, inertia, dt);
  const Vec3 pi_body = q.conjugate() * l_world;
  const real rate = (inertia[2] - inertia[0]) / inertia[0] * omega_body[2];
  const real t = n * dt;
  // pi' = pi x Omega turns (pi1, pi2) counter-clockwise at `rate`: angle(t) = rate t.
  const real angle = std::atan2(pi_body.y(), pi_body.x());
  const real expected = std::remainder(rate * t, 2 * pi);
  EXPECT_NEAR(std::remainder(angle - expected, 2 * pi), 0, 1e-4);
  EXPECT_NEAR(pi_body.z(), l_world.z(), 1e-12);
}

TEST(VerificationConservation, UndampedElasticBedEnergy) {
  test::Scene scene;
  scene.materials.add(linear_material(1.0, 0.0));
  scene.finalize();
  LatticeInsertion how;
  how.count = 216;
  how.spacing_factor = 1.3;
  how.jitter_fraction = 0.05;
  insert_spheres(*scene.system, {Vec3::Zero(), Vec3(0.016, 0.016, 0.03)}, how, 0.8e-3, 1.2e-3, 0);
  for (auto& v : scene.system->spheres.velocity) v = Vec3(0.05, -0.03, 0.0);
  SimulationSettings s;
  s.time_step = 5e-7;  // t_c / 110
  Simulation sim(*scene.system, make_box(0.016, 0.016, 0.03, 0, true), s);
  sim.setup();
  auto energy = [&] {
    return scene.system->kinetic_energy() + sim.gravitational_energy() + sim.elastic_energy();
  };
  const real e0 = energy();
  const real scale = scene.system->total_mass() * 9.81 * 0.03;  // energy scale of the bed
  real worst = 0;
  std::size_t collisions = 0;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    if (k % 20 == 0) collisions += sim.contacts().size();
    if (k % 500 == 0) worst = std::max(worst, std::abs(energy() - e0));
  }
  EXPECT_GT(collisions, 1000u) << "the spheres must collide for this to test anything";
  EXPECT_LT(std::abs(energy() - e0) / e0, 1e-4);
  EXPECT_LT(worst / e0, 1e-4);
  EXPECT_GT(e0, 0.1 * scale);
}

TEST(VerificationConservation, MomentumWithoutWalls) {
  // Frictional, damped collisions in free space: linear and angular momentum (orbital + spin)
  // are conserved to round-off, since every pair force acts at one contact point and every
  // rolling torque acts on the two bodies with opposite signs (both rolling models).
  for (const RollingModel rolling : {RollingModel::constant_torque, RollingModel::elastic_plastic_spring}) {
    SCOPED_TRACE(rolling == RollingModel::constant_torque ? "constant torque" : "rolling spring");
    test::Scene scene;
    Material m = linear_material(0.4, 0.5);
    m.rolling_friction = 0.05;
    scene.materials.add(m);
    scene.finalize();
    LatticeInsertion how;
    how.count = 125;
    how.spacing_factor = 1.02;
    how.seed = 7;
    insert_spheres(*scene.system, {Vec3::Zero(), Vec3(0.0105, 0.0105, 0.0105)}, how, 0.7e-3, 1.0e-3, 0);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<real> u(-0.2, 0.2);
    for (auto& v : scene.system->spheres.velocity) v = Vec3(u(rng), u(rng), u(rng));
    for (auto& w : scene.system->spheres.angular_velocity) w = Vec3(u(rng), u(rng), u(rng)) * 100;
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.time_step = 2e-6;
    s.contact.rolling = true;
    s.contact.rolling_model = rolling;
    Simulation sim(*scene.system, {}, s);
    sim.setup();
    const Vec3 p0 = scene.system->linear_momentum(), l0 = scene.system->angular_momentum();
    const real e0 = scene.system->kinetic_energy();
    std::size_t contacts_seen = 0;
    for (int k = 0; k < 20000; ++k) {
      sim.step();
      if (k % 10 == 0) contacts_seen += sim.contacts().size();
    }
    EXPECT_GT(contacts_seen, 50u);
    EXPECT_LT(scene.system->kinetic_energy(), 0.9 * e0) << "dissipation expected";
    const real p_scale = scene.system->total_mass() * 0.2;
    EXPECT_LT((scene.system->linear_momentum() - p0).norm(), 1e-12 * p_scale);
    EXPECT_LT((scene.system->angular_momentum() - l0).norm(), 1e-12 * std::max(l0.norm(), p_scale * 0.01));
  }
}

// Cundall's local damping in free flight: the unbalanced force is gravity alone, so a body
// thrown up decelerates at (1 + alpha) g and falls back at (1 - alpha) g (PFC's damped free
// fall); a torque-free clump keeps its angular momentum.
TEST(VerificationLocalDamping, ThrownBodiesRiseAtOnePlusAlphaGAndFallAtOneMinusAlphaG) {
  const real alpha = 0.4, g = 9.81, v0 = 1.0;
  test::Scene scene;
  scene.materials.add(linear_material(0.5, 0.3));
  scene.finalize();
  scene.system->add_sphere(Vec3::Zero(), 1e-3, 0, Vec3(0, 0, v0));
  const ClumpTemplate dumbbell =
      ClumpTemplate::from_spheres({{Vec3(-1e-3, 0, 0), 1e-3}, {Vec3(1e-3, 0, 0), 1e-3}}, 200);
  scene.system->add_clump(dumbbell, 0, Vec3(0.01, 0, 0), Quat::Identity(), 0, Vec3(0, 0, v0),
                          Vec3(0, 30, 5));
  const Vec3 l0 = scene.system->clumps.angular_momentum[0];
  SimulationSettings s;
  s.time_step = 2e-6;  // no contact happens, but the scene check uses the stiffest contact
  s.local_damping = alpha;
  Simulation sim(*scene.system, {}, s);
  const real t_apex = v0 / ((1 + alpha) * g), h_apex = v0 * v0 / (2 * (1 + alpha) * g);
  real h_max_sphere = 0, h_max_clump = 0;
  const real t_end = t_apex + 0.05;
  while (sim.time() < t_end - 0.5 * s.time_step) {
    sim.step();
    h_max_sphere = std::max(h_max_sphere, scene.system->spheres.position[0].z());
    h_max_clump = std::max(h_max_clump, scene.system->clumps.position[0].z());
  }
  EXPECT_NEAR(h_max_sphere / h_apex, 1, 1e-4);
  EXPECT_NEAR(h_max_clump / h_apex, 1, 1e-4);
  const real v_fall = -(1 - alpha) * g * (sim.time() - t_apex);
  std::cout << "local damping alpha " << alpha << ": apex / analytic " << h_max_sphere / h_apex << " (sphere), "
            << h_max_clump / h_apex << " (clump); fall velocity / analytic "
            << scene.system->spheres.velocity[0].z() / v_fall << '\n';
  EXPECT_NEAR(scene.system->spheres.velocity[0].z() / v_fall, 1, 5e-4);
  EXPECT_NEAR(scene.system->clumps.velocity[0].z() / v_fall, 1, 5e-4);
  EXPECT_LT((scene.system->clumps.angular_momentum[0] - l0).norm(), 1e-12 * l0.norm());
}

// The grain of the friction tests: stiff enough that the elastic creep is far below the
// displacements asserted.
Material friction_material(real mu) {
  Material m = linear_material(0.3, mu);
  m.normal_stiffness = 2e5;
  m.tangential_stiffness = 2e5;
  return m;
}

// A clump of three spheres in a row, lying on a floor under gravity tilted by theta.
real incline_acceleration(real theta_deg, real mu, real* displacement) {
  test::Scene scene;
  scene.materials.add(friction_material(mu));
  scene.finalize();
  const real r = 1e-3;
  const ClumpTemplate block =
      ClumpTemplate::from_spheres({{Vec3(-2 * r, 0, 0), r}, {Vec3(0, 0, 0), r}, {Vec3(2 * r, 0, 0), r}}, 200);
  scene.system->add_clump(block, 0, Vec3(0, 0, r - 1e-6), Quat::Identity(), 0);
  const real th = theta_deg * pi / 180;
  SimulationSettings s;
  s.gravity = 9.81 * Vec3(std::sin(th), 0, -std::cos(th));
  s.time_step = 4e-7;
  std::vector<Wall> walls;
  walls.emplace_back("incline", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, 0);
  Simulation sim(*scene.system, std::move(walls), s);
  sim.run(100000);  // 0.04 s: the normal oscillation is damped out
  const real x1 = scene.system->clumps.position[0].x(), v1 = scene.system->clumps.velocity[0].x();
  const real t1 = sim.time();
  sim.run(100000);
  const real v2 = scene.system->clumps.velocity[0].x();
  *displacement = scene.system->clumps.position[0].x() - x1;
  return (v2 - v1) / (sim.time() - t1);
}

TEST(VerificationFriction, ClumpOnInclineSticksBelowAndSlidesAbove) {
  const real mu = 0.5;  // atan(mu) = 26.57 deg
  real displacement = 0;
  const real a_stick = incline_acceleration(20, mu, &displacement);
  EXPECT_LT(std::abs(a_stick), 1e-3 * 9.81);
  EXPECT_LT(std::abs(displacement), 1e-6) << "sticks: no creep";
  for (const real theta : {30.0, 40.0}) {
    const real th = theta * pi / 180;
    const real a = incline_acceleration(theta, mu, &displacement);
    const real expected = 9.81 * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(a / expected, 1, 0.01) << theta;
  }
}

// Friction between clumps: a "log" of three spheres in a row lies in the groove of a raft of two
// equal logs side by side (one clump, on a floor whose friction 1.0 holds it); then gravity is
// tilted by theta along the logs. Each of the 6 sphere-sphere contacts has its normal 30 deg off
// the vertical, so the normal forces sum to m g cos(theta) / cos(30 deg) and the top log is held
// while tan(theta) < mu / cos(30 deg); above that it slides at g (sin(theta) - mu cos(theta) /
// cos(30 deg)). The groove of spheres undulates along x with the period 2 r, so the acceleration
// is measured over the first 2 ms of sliding (a few um), where the contact angles are those of
// the start. Particle-particle friction of clumps with several contacts per pair, the path every
// heap uses.
real groove_acceleration(real theta_deg, real mu, real* displacement) {
  test::Scene scene;
  const Material grain = friction_material(mu);
  scene.materials.add(grain);
  Material floor = grain;
  floor.name = "wall";
  scene.materials.add(floor);
  scene.materials.add_override(PairOverride{"grain", "wall", 1.0, {}, {}, {}, {}});
  scene.finalize();
  const real r = 1e-3;
  const ClumpTemplate log =
      ClumpTemplate::from_spheres({{Vec3(-2 * r, 0, 0), r}, {Vec3(0, 0, 0), r}, {Vec3(2 * r, 0, 0), r}}, 200);
  // The groove: the two lower logs as one rigid raft (two logs side by side would roll apart).
  std::vector<MemberSphere> raft_spheres;
  for (const real y : {-r, r})
    for (const real x : {-2 * r, 0.0, 2 * r}) raft_spheres.push_back({Vec3(x, y, 0), r});
  const ClumpTemplate raft = ClumpTemplate::from_spheres(raft_spheres, 200);
  scene.system->add_clump(raft, 0, Vec3(0, 0, r), Quat::Identity(), 0);  // touching: no launch
  scene.system->add_clump(log, 0, Vec3(0, 0, r + std::sqrt(3.0) * r), Quat::Identity(), 0);
  const auto make_walls = [] {
    std::vector<Wall> walls;
    walls.emplace_back("floor", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, 1);
    return walls;
  };
  SimulationSettings s;
  s.time_step = 4e-7;
  {
    Simulation settle(*scene.system, make_walls(), s);  // gravity straight down
    settle.run(12500);  // 5 ms: the normal oscillation (period ~35 us) is damped out
  }
  const real th = theta_deg * pi / 180;
  s.gravity = 9.81 * Vec3(std::sin(th), 0, -std::cos(th));
  Simulation sim(*scene.system, make_walls(), s);
  sim.run(1250);  // 0.5 ms: the tangential springs load (their period is ~35 us too)
  const auto& c = scene.system->clumps;
  const auto relative = [&]() { return c.position[1].x() - c.position[0].x(); };
  const auto relative_v = [&]() { return c.velocity[1].x() - c.velocity[0].x(); };
  const real x1 = relative(), v1 = relative_v(), t1 = sim.time();
  sim.run(3750);  // 1.5 ms
  *displacement = relative() - x1;
  EXPECT_LT(c.velocity[0].norm(), 1e-6) << "the floor holds the raft";
  return (relative_v() - v1) / (sim.time() - t1);
}

TEST(VerificationFriction, LogInAGrooveIsHeldBelowMuOverCos30AndSlidesAbove) {
  const real mu = 0.4;  // held while tan(theta) < mu / cos(30 deg) = 0.462: theta < 24.8 deg
  const real wedge = mu / std::cos(pi / 6);
  real displacement = 0;
  const real a_stick = groove_acceleration(22, mu, &displacement);  // tan 22 = 0.404 > mu: a wall would let it slide
  EXPECT_LT(std::abs(a_stick), 1e-3 * 9.81);
  EXPECT_LT(std::abs(displacement), 1e-9) << "held: no creep";
  std::cout << "log in a groove, mu " << mu << ": at 22 deg held (a = " << a_stick << " m/s2, moved "
            << displacement << " m)";
  for (const real theta : {28.0, 35.0}) {
    const real th = theta * pi / 180;
    const real a = groove_acceleration(theta, mu, &displacement);
    const real expected = 9.81 * (std::sin(th) - wedge * std::cos(th));
    std::cout << "; at " << theta << " deg a / analytic " << a / expected;
    EXPECT_NEAR(a / expected, 1, 0.01) << theta;
  }
  std::cout << '\n';
}

TEST(VerificationStatics, SettledColumnBasePressureEqualsWeight) {
  // Frictionless side walls carry no weight, so at rest the floor stress is the bed weight
  // per area (to 1 %).
  test::Scene scene;
  scene.materials.add(linear_material(0.3, 0.3));
  Material wall = linear_material(0.3, 0.0);
  wall.name = "wall";
  scene.materials.add(wall);
  PairOverride o{"grain", "wall", 0.0, {}, {}, {}, {}};
  scene.materials.add_override(o);
  scene.finalize();
  const real side = 0.012;
  LatticeInsertion how;
  how.count = 500;
  how.seed = 5;
  insert_spheres(*scene.system, {Vec3::Zero(), Vec3(side, side, 0.05)}, how, 0.8e-3, 1.0e-3, 0);
  SimulationSettings s;
  s.time_step = 5e-6;
  Simulation sim(*scene.system, make_box(side, side, 0.05, 1, false), s);
  sim.run(80000);  // 0.4 s
  const real weight = scene.system->total_mass() * 9.81;
  const real kinetic = scene.system->kinetic_energy();
  // At rest: kinetic energy far below the work of lifting the bed by one grain diameter.
  EXPECT_LT(kinetic, 1e-4 * weight * 2e-3) << "the bed must be at rest";
  const Wall& floor = sim.walls()[find_wall(sim.walls(), "floor")];
  const real base_pressure = -floor.force.z() / (side * side);
  EXPECT_NEAR(base_pressure / (weight / (side * side)), 1, 0.01);
}


// ---- Rolling resistance: the "type A" constant torque of rolling_model.h ----------------------
// M_r = -mu_r R* |F_n,el| w_perp / |w_perp| (Ai et al. 2011), R* = R for a sphere on a wall and
// R1 R2 / (R1 + R2) for two spheres. A body rolling without slip on a plane (the contact point at
// the arm a = R - delta below the centre, the normal force N) obeys m dv/dt = F_t and
// I dw/dt = -a F_t - mu_r R N with v = w a, so it decelerates at
//   A = mu_r N R a / (I + m a^2)   (= (5/7) mu_r g for a solid sphere with a = R),
// and on a slope at theta it accelerates at g (a sin(theta) - mu_r R cos(theta)) m a / (I + m a^2)
// if tan(theta) > mu_r R / a, else it is held (the torque about the contact point
// m g sin(theta) a is below mu_r R m g cos(theta)).

Material rolling_material(real rolling_friction) {
  Material m = linear_material(0.5, 1.0);  // mu = 1: rolls without slip in every case below
  m.normal_stiffness = 2e5;                // pair (grain-grain and grain-wall) k = 1e5 N/m
  m.tangential_stiffness = 2e5;
  m.rolling_friction = rolling_friction;
  return m;
}
constexpr real rolling_pair_stiffness = 1e5;  // series rule of two 2e5 bodies

/// A scene on the floor z = 0 (one wall of the grain material) with rolling resistance on.
struct RollingBed {
  test::Scene scene;
  std::unique_ptr<Simulation> sim;
  void start(real theta, real dt, NormalModel normal = NormalModel::linear,
             RollingModel rolling = RollingModel::constant_torque) {
    SimulationSettings s;
    s.contact.normal = normal;
    s.contact.rolling_model = rolling;
    s.gravity = 9.81 * Vec3(std::sin(theta), 0, -std::cos(theta));
    s.time_step = dt;
    s.contact.rolling = true;
    std::vector<Wall> walls;
    walls.emplace_back("floor", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, 0);
    sim = std::make_unique<Simulation>(*scene.system, std::move(walls), s);
    sim->setup();
  }
};

/// One sphere of radius R resting on the floor at its equilibrium overlap under gravity tilted
/// by theta (about y), moving at v0 along x and rolling without slip (w_y = v0 / a).
std::unique_ptr<RollingBed> rolling_sphere(real radius, real rolling_friction, real theta, real v0, real dt,
                                           real* arm, NormalModel normal = NormalModel::linear,
                                           RollingModel rolling = RollingModel::constant_torque) {
  auto bed = std::make_unique<RollingBed>();
  bed->scene.materials.add(rolling_material(rolling_friction));
  bed->scene.finalize();
  const real mass = 1500 * four_thirds * pi * radius * radius * radius;
  const real weight = mass * 9.81 * std::cos(theta);
  // Linear: k delta = W; Hertz: (4/3) E* sqrt(R) delta^(3/2) = W.
  const real e_star = bed->scene.materials.pair(0, 0).effective_modulus;
  const real delta = normal == NormalModel::hertz
                         ? std::pow(weight / (four_thirds * e_star * std::sqrt(radius)), 2.0 / 3.0)
                         : weight / rolling_pair_stiffness;
  *arm = radius - delta;
  bed->scene.system->add_sphere(Vec3(0, 0, radius - delta), radius, 0, Vec3(v0, 0, 0),
                                Vec3(0, v0 / *arm, 0));
  EXPECT_NEAR(bed->scene.system->spheres.body_mass[0] / mass, 1, 1e-12);
  bed->start(theta, dt, normal, rolling);
  return bed;
}

/// What a roll-out to rest measured: when the speed first reached zero (interpolated between
/// steps), how far it went, the velocity at the first step at or after t_half (and that time),
/// and the worst slip |v - w a| from t_settle (after the tangential spring has taken up the
/// rolling friction force: an elastic transient of ~1 ms) until v < v0 / 100 (at the stop the
/// torque flips sign with w: that chatter is the at-rest test's subject).
struct RollOut {
  real stop_time = -1, distance = 0, velocity_at_half = 0, half_time = 0, worst_slip = 0;
};

template <class Velocity, class Spin, class Position>
RollOut roll_out(Simulation& sim, real t_settle, real t_half, real t_end, real arm, Velocity v, Spin w,
                 Position x) {
  RollOut out;
  const real x0 = x();
  const real v_start = v();
  real v_prev = v_start, t_prev = sim.time();
  bool half_seen = false;
  while (sim.time() < t_end) {
    sim.step();
    const real vn = v();
    if (out.stop_time < 0) {
      if (sim.time() >= t_settle && vn > 0.01 * v_start)
        out.worst_slip = std::max(out.worst_slip, std::abs(vn - w() * arm));
      if (vn <= 0) out.stop_time = t_prev + (sim.time() - t_prev) * v_prev / (v_prev - vn);
    }
    if (!half_seen && sim.time() >= t_half - 1e-12) {
      out.velocity_at_half = vn;
      out.half_time = sim.time();
      half_seen = true;
    }
    v_prev = vn;
    t_prev = sim.time();
  }
  out.distance = x() - x0;
  return out;
}

// Linear law and Hertz law (E = 1e8 Pa: delta / R = 2.6e-4; the arm a = R - delta is used).
TEST(VerificationRolling, SphereRollingOnAPlaneDeceleratesAtFiveSeventhsMuRG) {
  for (const NormalModel normal : {NormalModel::linear, NormalModel::hertz}) {
    const real R = 5e-3, mu_r = 0.05, v0 = 0.1, g = 9.81, dt = 1e-5;
    real arm = 0;
    auto bed = rolling_sphere(R, mu_r, 0, v0, dt, &arm, normal);
    const SphereArrays& s = bed->scene.system->spheres;
    const real m = s.body_mass[0], inertia = 0.4 * m * R * R;
    const real decel = mu_r * m * g * R * arm / (inertia + m * arm * arm);
    if (normal == NormalModel::linear)  // a = R (1 - 1.5e-5)
      EXPECT_NEAR(decel / (5.0 / 7.0 * mu_r * g), 1, 1e-4);
    const real t_stop = v0 / decel, x_stop = v0 * v0 / (2 * decel);
    const RollOut r = roll_out(
        *bed->sim, 0.02, 0.5 * t_stop, t_stop + 0.05, arm, [&] { return s.velocity[0].x(); },
        [&] { return s.angular_velocity[0].y(); }, [&] { return s.position[0].x(); });
    const real v_half = v0 - decel * r.half_time;
    const char* law = normal == NormalModel::hertz ? "Hertz" : "linear";
    std::cout << std::setprecision(8) << "rolling sphere, " << law << " law (a / R " << arm / R
              << ", mu_r " << mu_r << ", v0 " << v0 << " m/s, dt " << dt
              << " s): stop time / analytic " << r.stop_time / t_stop << ", distance / analytic "
              << r.distance / x_stop << ", v(t_stop/2) / analytic " << r.velocity_at_half / v_half
              << ", worst slip |v - w a| / v0 " << r.worst_slip / v0 << '\n';
    EXPECT_NEAR(r.stop_time / t_stop, 1, 1e-6);
    EXPECT_NEAR(r.distance / x_stop, 1, 3e-5);  // -1.1e-5: the at-rest creep over the last 0.05 s
    EXPECT_NEAR(r.velocity_at_half / v_half, 1, 1e-6);
    EXPECT_LT(r.worst_slip / v0, 1e-6) << "it must roll, not slide";
  }
}

// The same roll-out for a clump: an "axle" of two equal spheres whose centres lie on the world
// y axis, rolling about that axis on both member contacts (each carries N / 2 and the torque
// mu_r R N / 2). I is the clump's own axial principal inertia (of the integrated union).
TEST(VerificationRolling, ClumpAxleRollingOnAPlaneDeceleratesWithItsOwnInertia) {
  const real R = 5e-3, mu_r = 0.05, v0 = 0.1, g = 9.81, dt = 5e-6;
  RollingBed bed;
  bed.scene.materials.add(rolling_material(mu_r));
  bed.scene.finalize();
  const ClumpTemplate axle =
      ClumpTemplate::from_spheres({{Vec3(-1.5 * R, 0, 0), R}, {Vec3(1.5 * R, 0, 0), R}}, 200);
  const real mass = 1500 * axle.volume;
  const real delta = 0.5 * mass * g / rolling_pair_stiffness, arm = R - delta;
  const Quat x_to_y(Eigen::AngleAxisd(pi / 2, Vec3::UnitZ()));
  bed.scene.system->add_clump(axle, 0, Vec3(0, 0, arm), x_to_y, 0, Vec3(v0, 0, 0), Vec3(0, v0 / arm, 0));
  const ClumpArrays& c = bed.scene.system->clumps;
  const SphereArrays& s = bed.scene.system->spheres;
  ASSERT_NEAR(std::abs(s.position[0].y()), 1.5 * R, 1e-12);  // the axle lies along y
  ASSERT_NEAR(s.position[0].x(), 0, 1e-12);
  ASSERT_NEAR(c.mass[0] / mass, 1, 1e-12);
  const real inertia = c.principal_inertia[0][0];  // the smallest: about the line of centres
  EXPECT_NEAR(inertia / (2 * 0.4 * 0.5 * mass * R * R), 1, 1e-3);  // two solid spheres
  bed.start(0, dt);
  const real decel = mu_r * mass * g * R * arm / (inertia + mass * arm * arm);
  const real t_stop = v0 / decel, x_stop = v0 * v0 / (2 * decel);
  const RollOut r = roll_out(
      *bed.sim, 0.02, 0.5 * t_stop, t_stop + 0.05, arm, [&] { return c.velocity[0].x(); },
      [&] { return bed.scene.system->clump_angular_velocity(0).y(); }, [&] { return c.position[0].x(); });
  const real v_half = v0 - decel * r.half_time;
  std::cout << std::setprecision(8) << "rolling clump axle (mu_r " << mu_r << ", v0 " << v0 << " m/s, dt "
            << dt << " s): deceleration / ((5/7) mu_r g) " << decel / (5.0 / 7.0 * mu_r * g)
            << ", stop time / analytic " << r.stop_time / t_stop << ", distance / analytic "
            << r.distance / x_stop << ", v(t_stop/2) / analytic " << r.velocity_at_half / v_half
            << ", worst slip |v - w a| / v0 " << r.worst_slip / v0 << '\n';
  EXPECT_NEAR(r.stop_time / t_stop, 1, 1e-6);
  EXPECT_NEAR(r.distance / x_stop, 1, 3e-5);
  EXPECT_NEAR(r.velocity_at_half / v_half, 1, 1e-6);
  EXPECT_LT(r.worst_slip / v0, 1e-6) << "it must roll, not slide";
  EXPECT_LT(std::abs(c.velocity[0].y()) + std::abs(c.position[0].y()), 1e-9) << "no drift along the axle";
}

// Two spheres of radii R1 != R2 in a frictionless, elastic head-on collision in free space with
// opposite spins about an axis normal to the line of centres: the only torque is the rolling
// one, so each spin changes by mu_r R* J / I with J = int F_n dt = 2 m* v (e = 1), R* = R1 R2 /
// (R1 + R2). Per step the rolling torque and the normal force share F_n, so the angular impulse
// over the linear impulse is mu_r R* to round-off; the impulse itself is 2 m* v to the time
// discretisation.
TEST(VerificationRolling, SphereSphereCollisionSpinChangeUsesTheHarmonicMeanRadius) {
  const real r1 = 2.5e-3, r2 = 5e-3, mu_r = 0.1, v = 0.2, spin = 50;
  test::Scene scene;
  Material m = rolling_material(mu_r);
  m.friction = 0;
  m.restitution = 1;
  scene.materials.add(m);
  scene.finalize();
  scene.system->add_sphere(Vec3(-r1 - 1e-5, 0, 0), r1, 0, Vec3(v / 2, 0, 0), Vec3(0, spin, 0));
  scene.system->add_sphere(Vec3(r2 + 1e-5, 0, 0), r2, 0, Vec3(-v / 2, 0, 0), Vec3(0, -spin, 0));
  const SphereArrays& s = scene.system->spheres;
  const real m1 = s.body_mass[0], m2 = s.body_mass[1], m_eff = m1 * m2 / (m1 + m2);
  const real i1 = 0.4 * m1 * r1 * r1, i2 = 0.4 * m2 * r2 * r2, r_eff = r1 * r2 / (r1 + r2);
  const Vec3 p1 = m1 * s.velocity[0], w1 = s.angular_velocity[0], w2 = s.angular_velocity[1];
  SimulationSettings st;
  st.gravity = Vec3::Zero();
  st.time_step = 1e-6;  // contact time pi sqrt(m*/k) = 9.3e-5 s
  st.contact.rolling = true;
  Simulation sim(*scene.system, {}, st);
  sim.run(1000);  // 1 ms: well after the contact
  ASSERT_LT(s.velocity[0].x(), 0) << "the spheres must have collided and separated";
  const real impulse = std::abs(m1 * s.velocity[0].x() - p1.x());
  const real angular_1 = i1 * (w1.y() - s.angular_velocity[0].y());
  const real angular_2 = i2 * (s.angular_velocity[1].y() - w2.y());
  std::cout << std::setprecision(10) << "sphere-sphere rolling (R1 " << r1 << ", R2 " << r2
            << ", mu_r " << mu_r << "): normal impulse / 2 m* v " << impulse / (2 * m_eff * v)
            << ", angular impulse on 1 / (mu_r R* J) " << angular_1 / (mu_r * r_eff * impulse)
            << ", on 2 " << angular_2 / (mu_r * r_eff * impulse) << ", spins after "
            << s.angular_velocity[0].y() << ", " << s.angular_velocity[1].y() << " rad/s\n";
  EXPECT_NEAR(impulse / (2 * m_eff * v), 1, 2e-4);
  EXPECT_NEAR(angular_1 / (mu_r * r_eff * impulse), 1, 1e-9);
  EXPECT_NEAR(angular_2 / (mu_r * r_eff * impulse), 1, 1e-9);
  EXPECT_GT(s.angular_velocity[0].y() - s.angular_velocity[1].y(), 0) << "the relative spin did not reverse";
  EXPECT_LT(std::hypot(s.angular_velocity[0].x(), s.angular_velocity[0].z()), 1e-10) << "spin stays about y";
}

// After the roll-out the type-A torque chatters: each step w changes sign and the torque, of
// fixed size M_r = mu_r R m g, kicks it back by at most M_r dt / I. Measured over 0.2 s at
// rest: the residual spin, speed and kinetic energy, and the creep (the mean speed: a cycle
// such as w_s, w_s - M_r dt / I need not average to zero, so the resting sphere drifts at a
// constant speed set by the phase at which it stopped; measured 0.25 a M_r dt / I at dt = 1e-5 s
// and 0.22 at 5e-6 s: it vanishes with dt). Bounds asserted: |w| <= M_r dt / I,
// |v| <= a M_r dt / I, |creep| <= a M_r dt / (2 I), and the creep halves (to 25 %) with dt.
TEST(VerificationRolling, TypeAChatterAtRestIsBoundedByOneTorqueStep) {
  const real R = 5e-3, mu_r = 0.05, v0 = 0.1, g = 9.81;
  real creeps[2] = {0, 0};
  int run = 0;
  for (const real dt : {1e-5, 5e-6}) {
    real arm = 0;
    auto bed = rolling_sphere(R, mu_r, 0, v0, dt, &arm);
    const SphereArrays& s = bed->scene.system->spheres;
    const real m = s.body_mass[0], inertia = 0.4 * m * R * R, i_contact = inertia + m * arm * arm;
    const real t_stop = v0 / (mu_r * m * g * R * arm / i_contact);
    bed->sim->run(std::size_t((t_stop + 0.02) / dt));
    const real x0 = s.position[0].x(), t0 = bed->sim->time();
    real w_max = 0, v_max = 0, e_max = 0;
    while (bed->sim->time() < t0 + 0.2) {
      bed->sim->step();
      w_max = std::max(w_max, s.angular_velocity[0].norm());
      v_max = std::max(v_max, std::hypot(s.velocity[0].x(), s.velocity[0].y()));
      const real vz = s.velocity[0].z();  // the (damped) normal motion is not rolling
      e_max = std::max(e_max, bed->scene.system->kinetic_energy() - 0.5 * m * vz * vz);
    }
    const real creep = (s.position[0].x() - x0) / (bed->sim->time() - t0);
    const real kick = mu_r * R * m * g * dt / inertia;  // M_r dt / I
    const real e0 = 0.5 * i_contact * (v0 / arm) * (v0 / arm);
    std::cout << std::setprecision(4) << "type-A chatter at rest (mu_r " << mu_r << ", dt " << dt
              << " s): max |w| " << w_max << " rad/s = " << w_max / kick << " M_r dt / I; max |v| "
              << v_max << " m/s; max kinetic energy / initial " << e_max / e0 << "; creep " << creep
              << " m/s = " << creep / (arm * kick) << " a M_r dt / I\n";
    EXPECT_LE(w_max, kick);
    EXPECT_LE(v_max, arm * kick);
    EXPECT_LE(std::abs(creep), 0.5 * arm * kick);
    EXPECT_LT(e_max / e0, 1e-8);
    creeps[run++] = creep;
  }
  std::cout << "at-rest creep ratio dt / (dt/2): " << creeps[0] / creeps[1] << '\n';
  EXPECT_NEAR(creeps[0] / creeps[1], 2, 0.5);
}

/// A sphere released at rest on the slope theta: 0.05 s to settle, then 0.25 s measured, calling
/// `each_step(spheres, run)` after every step of the measured part (`run` then holds the arm, the
/// masses and the state at the start of it). Returns that, with the measured duration.
struct SlopeRun {
  std::unique_ptr<RollingBed> bed;
  real arm = 0, mass = 0, i_contact = 0, x1 = 0, v1 = 0, duration = 0;
};
template <class F>
SlopeRun run_on_slope(real radius, real rolling_friction, real theta, real dt, RollingModel model, F each_step) {
  SlopeRun r;
  r.bed = rolling_sphere(radius, rolling_friction, theta, 0, dt, &r.arm, NormalModel::linear, model);
  const SphereArrays& s = r.bed->scene.system->spheres;
  r.mass = s.body_mass[0];
  r.i_contact = 0.4 * r.mass * radius * radius + r.mass * r.arm * r.arm;
  r.bed->sim->run(std::size_t(0.05 / dt));
  r.x1 = s.position[0].x();
  r.v1 = s.velocity[0].x();
  const real t1 = r.bed->sim->time();
  while (r.bed->sim->time() < t1 + 0.25 - 0.5 * dt) {
    r.bed->sim->step();
    each_step(s, r);
  }
  r.duration = r.bed->sim->time() - t1;
  return r;
}

// On a slope the rolling torque holds a sphere at rest while tan(theta) < mu_r R / a (the
// gravity torque about the contact point m g sin(theta) a is below mu_r R m g cos(theta)); above,
// the sphere rolls without slip at g (a sin(theta) - mu_r R cos(theta)) m a / (I + m a^2)
// = (5/7) g (sin(theta) - mu_r cos(theta)) for a = R. Held, it creeps downhill at the chatter's
// mean speed, below one torque kick a M_r dt / I (at tan(theta) = mu_r / 2 measured 0.53 of it
// at dt = 1e-5 s, 0.35 at 5e-6 s: it vanishes with dt, asserted at least linearly; 0.71 at
// tan(theta) = 0.9 mu_r). Tested at tan(theta) / mu_r = 0.5, 0.9 (held) and 1.1, 2 (rolls).
TEST(VerificationRolling, SphereOnASlopeIsHeldBelowTanThetaEqualsMuRAndRollsAbove) {
  const real R = 5e-3, mu_r = 0.05, g = 9.81;
  for (const real ratio : {0.5, 0.9, 1.1, 2.0}) {  // tan(theta) / mu_r
    const real theta = std::atan(ratio * mu_r);
    real creep_speed[2] = {0, 0};
    int run = 0;
    for (const real dt : {1e-5, 5e-6}) {
      if (ratio != 0.5 && run > 0) break;  // the time-step convergence of the creep: one angle
      real worst_slip = 0;
      const SlopeRun sr = run_on_slope(R, mu_r, theta, dt, RollingModel::constant_torque,
                                       [&](const SphereArrays& s, const SlopeRun& r) {
                                         worst_slip = std::max(worst_slip, std::abs(s.velocity[0].x() -
                                                                                    s.angular_velocity[0].y() * r.arm));
                                       });
      const SphereArrays& s = sr.bed->scene.system->spheres;
      const real m = sr.mass, i_contact = sr.i_contact, arm = sr.arm, x1 = sr.x1, v1 = sr.v1, t = sr.duration;
      const real accel = (s.velocity[0].x() - v1) / t;
      const real expected = g * (arm * std::sin(theta) - mu_r * R * std::cos(theta)) * m * arm / i_contact;
      if (ratio < 1) {
        creep_speed[run] = (s.position[0].x() - x1) / t;
        const real kick = arm * mu_r * R * m * g * std::cos(theta) * dt / (0.4 * m * R * R);  // a M_r dt / I
        std::cout << std::setprecision(6) << "slope tan(theta) = " << ratio << " mu_r, dt " << dt
                  << " s: held, creep speed " << creep_speed[run] << " m/s = " << creep_speed[run] / kick
                  << " a M_r dt / I; displacement over 0.25 s " << s.position[0].x() - x1
                  << " m (rolling freely it would go " << 0.5 * 5.0 / 7.0 * g * std::sin(theta) * t * t
                  << " m)\n";
        EXPECT_GT(creep_speed[run], 0);
        EXPECT_LT(creep_speed[run], kick);
        // The chatter band: kicks of (M_r + D) dt / I, D = m g a sin(theta) the driving torque.
        EXPECT_LT(std::abs(s.velocity[0].x()), (1 + ratio) * kick);
      } else {
        std::cout << std::setprecision(8) << "slope tan(theta) = " << ratio << " mu_r, dt " << dt
                  << " s: acceleration / analytic " << accel / expected
                  << ", analytic / ((5/7) g (sin - mu_r cos)) "
                  << expected / (5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta)))
                  << ", worst slip " << worst_slip << " m/s\n";
        EXPECT_NEAR(accel / expected, 1, 1e-6);
        EXPECT_LT(worst_slip, 1e-6 * expected * t);
      }
      ++run;
    }
    if (ratio == 0.5) {
      std::cout << "creep speed ratio dt / (dt/2): " << creep_speed[0] / creep_speed[1] << '\n';
      EXPECT_GT(creep_speed[0] / creep_speed[1], 1.6) << "the creep is a time-step artefact";
    }
  }
}

// ---- Rolling resistance: the elastic-plastic rolling spring (EPSD) of rolling_model.h --------
// M_r -= k_r w_perp dt, |M_r| <= mu_r R* |F_n,el|, k_r = k_t R*^2. Once the spring has wound up
// (an elastic angle M_r / k_r) a rolling body feels type A's torque, so the roll-out and the slope
// acceleration are type A's closed forms; at rest the spring holds a static moment, so a held body
// stays within its elastic wind-up a M_r / k_r instead of creeping at O(dt) like type A.
// Sphere of R = 5 mm, mu_r = 0.05, k_t (pair) = 1e5 N/m: k_r = 2.5 N m/rad, M_r = 1.9e-6 N m,
// a M_r / k_r = 3.9 nm, against type A's creep of 0.25 a M_r dt / I = 3.1 um/s at dt = 1e-5 s.
TEST(VerificationRolling, ElasticPlasticSpringRollsOutLikeTypeAAndThenHoldsWithoutCreep) {
  const real R = 5e-3, mu_r = 0.05, v0 = 0.1, g = 9.81, dt = 1e-5;
  real arm = 0;
  auto bed = rolling_sphere(R, mu_r, 0, v0, dt, &arm, NormalModel::linear, RollingModel::elastic_plastic_spring);
  const SphereArrays& s = bed->scene.system->spheres;
  const real m = s.body_mass[0], inertia = 0.4 * m * R * R, i_contact = inertia + m * arm * arm;
  const real decel = mu_r * m * g * R * arm / i_contact;
  const real t_stop = v0 / decel, x_stop = v0 * v0 / (2 * decel);
  const RollOut r = roll_out(
      *bed->sim, 0.02, 0.5 * t_stop, t_stop + 0.02, arm, [&] { return s.velocity[0].x(); },
      [&] { return s.angular_velocity[0].y(); }, [&] { return s.position[0].x(); });
  const real moment = mu_r * R * m * g, k_r = rolling_pair_stiffness * R * R;
  const real wind_up = arm * moment / k_r;  // the elastic roll of the spring at the plastic limit
  // Then at rest for 0.2 s: the displacement stays within the wind-up.
  const real x0 = s.position[0].x(), t0 = bed->sim->time();
  real excursion = 0;
  while (bed->sim->time() < t0 + 0.2) {
    bed->sim->step();
    excursion = std::max(excursion, std::abs(s.position[0].x() - x0));
  }
  const real drift = s.position[0].x() - x0;
  const real type_a_creep = 0.25 * arm * moment * dt / inertia * 0.2;  // what type A drifts in 0.2 s
  std::cout << std::setprecision(6) << "EPSD rolling sphere (mu_r " << mu_r << ", k_r " << k_r
            << " N m/rad, dt " << dt << " s): stop time / analytic " << r.stop_time / t_stop
            << ", distance / analytic " << r.distance / x_stop << ", v(t_stop/2) / analytic "
            << r.velocity_at_half / (v0 - decel * r.half_time) << "; at rest over 0.2 s: drift " << drift
            << " m, largest excursion " << excursion << " m = " << excursion / wind_up
            << " a M_r / k_r (type A would drift " << type_a_creep << " m)\n";
  // The wind-up at the start (w_y = v0 / a from t = 0, spring zero) delays the full torque by
  // about k_r^-1 M_r / w, a few microseconds of a 0.29 s roll.
  EXPECT_NEAR(r.stop_time / t_stop, 1, 1e-4);
  EXPECT_NEAR(r.distance / x_stop, 1, 1e-4);
  EXPECT_NEAR(r.velocity_at_half / (v0 - decel * r.half_time), 1, 1e-4);
  EXPECT_LT(r.worst_slip / v0, 1e-6) << "it must roll, not slide";
  EXPECT_LT(excursion, 2 * wind_up) << "held by the spring: no creep";
  EXPECT_LT(std::abs(drift), 0.02 * type_a_creep);
}

// On a slope the spring holds the sphere while tan(theta) < mu_r R / a with a constant moment
// m g a sin(theta) (displacement within the wind-up, no creep); above, the spring is fully
// mobilised and the sphere rolls at type A's acceleration g (a sin - mu_r R cos) m a / (I + m a^2).
TEST(VerificationRolling, ElasticPlasticSpringHoldsASphereOnASlopeBelowTanThetaEqualsMuRAndRollsAbove) {
  const real R = 5e-3, mu_r = 0.05, g = 9.81, dt = 1e-5;
  for (const real ratio : {0.5, 0.9, 1.1, 2.0}) {  // tan(theta) / mu_r
    const real theta = std::atan(ratio * mu_r);
    real excursion = 0;
    const SlopeRun sr = run_on_slope(R, mu_r, theta, dt, RollingModel::elastic_plastic_spring,
                                     [&](const SphereArrays& s, const SlopeRun& r) {
                                       excursion = std::max(excursion, std::abs(s.position[0].x() - r.x1));
                                     });
    const SphereArrays& s = sr.bed->scene.system->spheres;
    const real m = sr.mass, i_contact = sr.i_contact, arm = sr.arm, x1 = sr.x1, v1 = sr.v1, t = sr.duration;
    const real k_r = rolling_pair_stiffness * R * R;
    const real moment = mu_r * R * m * g * std::cos(theta);
    if (ratio < 1) {
      const real kick = arm * moment * dt / (0.4 * m * R * R);  // type A's creep scale a M_r dt / I
      std::cout << std::setprecision(6) << "EPSD slope tan(theta) = " << ratio << " mu_r: held, largest excursion "
                << excursion << " m = " << excursion / (arm * moment / k_r) << " a M_r / k_r, mean speed "
                << (s.position[0].x() - x1) / t << " m/s (type A: up to " << kick << ")\n";
      EXPECT_LT(excursion, 2 * arm * moment / k_r) << ratio;
      EXPECT_LT(std::abs(s.position[0].x() - x1) / t, 1e-3 * kick) << ratio;
    } else {
      const real accel = (s.velocity[0].x() - v1) / t;
      const real expected = g * (arm * std::sin(theta) - mu_r * R * std::cos(theta)) * m * arm / i_contact;
      std::cout << std::setprecision(8) << "EPSD slope tan(theta) = " << ratio
                << " mu_r: acceleration / analytic " << accel / expected << '\n';
      EXPECT_NEAR(accel / expected, 1, 1e-4) << ratio;
    }
  }
}

// The spring-dashpot on its own (Ai et al. 2011 type C): a rotor of the law's inertia
// I_r = 1.4 m* R*^2 on the moment alone, I_r phi'' = -k_r phi - C_r phi', is the damped oscillator
// of ratio eta_r: successive peaks of the spring moment fall by exp(-2 pi eta / sqrt(1 - eta^2))
// and come every 2 pi / (omega_n sqrt(1 - eta^2)), omega_n = sqrt(k_r / I_r). Integrated as the
// simulation does (the law's spring update, then omega += M dt / I), 4000 steps a period.
// Fully mobilised (Ai's f = 0) the moment is the plastic limit alone, without the dashpot.
TEST(VerificationRolling, ElasticPlasticSpringDashpotRingsDownAtItsDampingRatio) {
  const real r_star = 2.5e-3, m_star = 4e-4, k_t = 1e5, k_r = k_t * r_star * r_star;
  const real i_r = 1.4 * m_star * r_star * r_star, omega_n = std::sqrt(k_r / i_r);
  const ContactGeometry g{Vec3::UnitZ(), 1e-6, r_star, m_star};
  for (const real eta : {0.0, 0.1, 0.3}) {
    const real omega_d = omega_n * std::sqrt(1 - eta * eta), dt = 2 * pi / omega_d / 4000;
    real history[3] = {0, 0, 0};
    real spin = 1.0, previous = 0, before = 0;  // the moment two steps back and one step back
    std::vector<std::pair<real, real>> peaks;       // (time, moment) of the positive maxima
    for (int step = 0; step < 16000; ++step) {
      const ContactKinematics k{Vec3::Zero(), Vec3(0, spin, 0), dt};
      const Vec3 m = ElasticPlasticRollingSpring::torque(g, k, 1.0, k_t, 1e3, eta, history);
      spin += m.y() / i_r * dt;
      const real spring = -history[1];  // positive while wound forward
      if (step >= 2 && previous > before && previous >= spring && previous > 0) {
        // parabola through the three samples: the peak between steps
        const real curvature = before - 2 * previous + spring, shift = 0.5 * (before - spring) / curvature;
        peaks.emplace_back((step - 1 + shift) * dt, previous - 0.25 * (before - spring) * shift);
      }
      before = previous;
      previous = spring;
    }
    ASSERT_GE(peaks.size(), 3u) << eta;
    const real ratio = peaks[2].second / peaks[1].second, period = peaks[2].first - peaks[1].first;
    const real expected_ratio = std::exp(-2 * pi * eta / std::sqrt(1 - eta * eta));
    std::cout << std::setprecision(8) << "EPSD dashpot eta_r " << eta << ": peak ratio " << ratio << " (analytic "
              << expected_ratio << "), period * omega_d / 2 pi " << period * omega_d / (2 * pi) << '\n';
    EXPECT_NEAR(ratio / expected_ratio, 1, 1e-3) << eta;
    EXPECT_NEAR(period * omega_d / (2 * pi), 1, 1e-3) << eta;
  }
  // Fully mobilised: the spring sits at the limit mu_r R* |F_n| and no dashpot is added.
  real history[3] = {0, 0, 0};
  const ContactKinematics fast{Vec3::Zero(), Vec3(0, 1e3, 0), 1e-5};
  const real limit = 0.1 * r_star * 2.0;
  Vec3 m;
  for (int step = 0; step < 10; ++step) m = ElasticPlasticRollingSpring::torque(g, fast, 2.0, k_t, 0.1, 0.3, history);
  EXPECT_NEAR(m.y() / limit, -1, 1e-12);
  EXPECT_NEAR(m.x(), 0, 1e-18);
}

// A sphere rocking on the floor under its rolling spring (and the tangential spring that keeps its
// contact point): elastic collisions, no tangential dashpot, far below the Coulomb and rolling
// limits. The energy balance E(t) + int C_r |omega_perp|^2 dt = E(0) holds, with E the kinetic,
// gravitational and elastic energy including the rolling spring's M^2 / (2 k_r). Undamped
// (eta_r = 0) the error is the integrator's, second order in dt; damped (eta_r = 0.3) the
// explicit dashpot (it sees the spin at the start of the step) makes it first order.
TEST(VerificationConservation, RollingSpringEnergyBalanceOfARockingSphere) {
  const real R = 5e-3, duration = 0.02;
  for (const real eta : {0.0, 0.3}) {
    real worst[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const real dt = level == 0 ? 2e-6 : 1e-6;  // 180 and 360 steps per rocking period
      RollingBed bed;
      Material m = rolling_material(1.0);
      m.restitution = 1.0;  // no normal dashpot
      m.tangential_damping_ratio = 0;
      m.rolling_damping_ratio = eta;
      bed.scene.materials.add(m);
      bed.scene.finalize();
      const real mass = 1500 * four_thirds * pi * R * R * R, delta = mass * 9.81 / rolling_pair_stiffness;
      // rad/s: a rocking of about 1 urad, k_r phi about 7 % of the limit mu_r R m g (elastic throughout)
      const real spin0 = 0.02;
      bed.scene.system->add_sphere(Vec3(0, 0, R - delta), R, 0, Vec3::Zero(), Vec3(0, spin0, 0));
      bed.start(0, dt, NormalModel::linear, RollingModel::elastic_plastic_spring);
      Simulation& sim = *bed.sim;
      const SphereArrays& s = bed.scene.system->spheres;
      auto energy = [&] { return bed.scene.system->kinetic_energy() + sim.gravitational_energy() + sim.elastic_energy(); };
      const real e0 = energy(), rocking = 0.5 * (0.4 * mass * R * R) * spin0 * spin0;
      const real c_r = 2 * eta * R * R * std::sqrt(1.4 * mass * rolling_pair_stiffness);
      const real k_r = rolling_pair_stiffness * R * R;
      real dissipated = 0, angle = 0, largest_rolling_energy = 0;
      for (int step = 0; step < int(duration / dt); ++step) {
        const Vec3 w0 = s.angular_velocity[0];
        sim.step();
        const Vec3 w = 0.5 * (w0 + s.angular_velocity[0]);
        dissipated += c_r * (w.x() * w.x() + w.y() * w.y()) * dt;
        worst[level] = std::max(worst[level], std::abs(energy() + dissipated - e0) / rocking);
        angle += w.y() * dt;  // the spring's wind-up (elastic throughout), for its share of E
        largest_rolling_energy = std::max(largest_rolling_energy, 0.5 * k_r * angle * angle);
      }
      std::cout << std::setprecision(6) << "rocking sphere, eta_r " << eta << ", dt " << dt
                << " s: rolling spring up to " << largest_rolling_energy / rocking
                << " of the rocking energy, dashpot took " << dissipated / rocking << " of it, worst |E + D - E0| "
                << worst[level] << " of it\n";
      EXPECT_GT(largest_rolling_energy, 0.1 * rocking) << "the rolling spring must hold a share of the energy";
      if (eta > 0) EXPECT_GT(dissipated, 0.9 * rocking);
    }
    const real order = std::log2(worst[0] / worst[1]);
    std::cout << "  convergence order of the balance error: " << order << '\n';
    if (eta == 0) {
      EXPECT_LT(worst[0], 5e-3);
      EXPECT_GT(order, 1.8);
    } else {
      EXPECT_LT(worst[0], 0.05);
      EXPECT_GT(order, 0.9);
    }
  }
}

// The rolling spring is refused for Burger's contacts (not implemented there), with a message.
TEST(UnitRolling, ElasticPlasticSpringIsRefusedForBurgersContacts) {
  ContactModelChoice c;
  c.rolling = true;
  c.rolling_model = RollingModel::elastic_plastic_spring;
  EXPECT_EQ(c.history_size(), CoulombTangential::history_size + ElasticPlasticRollingSpring::history_size);
  EXPECT_EQ(ContactModelChoice::parse_rolling("epsd"), RollingModel::elastic_plastic_spring);
  EXPECT_EQ(ContactModelChoice::parse_rolling("constant_torque"), RollingModel::constant_torque);
  EXPECT_THROW(ContactModelChoice::parse_rolling("sds"), InputError);
  c.normal = NormalModel::burgers;
  MaterialTable t;  // every pair takes the Burger's default: refused before its parameters are read
  t.add(linear_material(0.5, 0.5));
  t.finalize();
  try {
    (void)c.history_size(t);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("epsd"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dem
