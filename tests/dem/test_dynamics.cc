// Verification of the time integration: rigid-body rotation, conservation laws, friction on an
// incline, and the static balance of a settled column.
#include <gtest/gtest.h>

#include <cmath>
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
  // are conserved to round-off, since every pair force acts at one contact point.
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

// A clump of three spheres in a row, lying on a floor under gravity tilted by theta.
real incline_acceleration(real theta_deg, real mu, real* displacement) {
  test::Scene scene;
  Material m = linear_material(0.3, mu);
  m.normal_stiffness = 2e5;
  m.tangential_stiffness = 2e5;
  scene.materials.add(m);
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

}  // namespace
}  // namespace dem
