// Unit tests of wall geometry and motion, and a servo-controlled plate holding a stress.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dem/particles/insertion.h"
#include "dem/scenes/container.h"
#include "dem/walls/servo.h"
#include "scene_helpers.h"

namespace dem {
namespace {

TEST(UnitWalls, PlaneOverlapAndNormal) {
  const Wall w("p", PlaneGeometry{Vec3(0, 0, 1), Vec3::UnitZ()}, 0);
  const auto c = w.contact(Vec3(0.3, 0.2, 1.4), 0.5);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.1, 1e-15);
  EXPECT_EQ(c->normal, Vec3::UnitZ());
  EXPECT_NEAR((c->point - Vec3(0.3, 0.2, 1.0)).norm(), 0, 1e-15);
  EXPECT_FALSE(w.contact(Vec3(0, 0, 1.6), 0.5));
}

TEST(UnitWalls, RectangleFaceAndEdge) {
  const Wall w("plate", RectangleGeometry{Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 1.0, 0.5}, 0);
  const auto face = w.contact(Vec3(0.2, 0.1, -0.3), 0.4);  // two-sided: from below
  ASSERT_TRUE(face);
  EXPECT_NEAR(face->overlap, 0.1, 1e-14);
  EXPECT_NEAR(face->normal.z(), -1, 1e-14);
  const auto edge = w.contact(Vec3(1.3, 0, 0.3), 0.5);  // beyond the x edge, diagonal
  ASSERT_TRUE(edge);
  EXPECT_NEAR(edge->overlap, 0.5 - std::sqrt(0.18), 1e-14);
  EXPECT_NEAR(edge->normal.dot(Vec3(1, 0, 1).normalized()), 1, 1e-14);
  EXPECT_FALSE(w.contact(Vec3(2, 0, 0), 0.5));
}

TEST(UnitWalls, CylinderInnerSurface) {
  const Wall w("tube", CylinderGeometry{Vec3::Zero(), Vec3::UnitZ(), 1.0, 0, 5}, 0);
  const auto c = w.contact(Vec3(0.8, 0, 2), 0.3);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.1, 1e-14);
  EXPECT_NEAR(c->normal.x(), -1, 1e-14);
  EXPECT_NEAR((c->point - Vec3(1, 0, 2)).norm(), 0, 1e-14);
  EXPECT_FALSE(w.contact(Vec3(0.5, 0, 2), 0.3));
  EXPECT_FALSE(w.contact(Vec3(0.8, 0, 6), 0.3)) << "beyond the axial extent";
}

// Beyond its axial extent a tube is touched at its rim circle: the nearest rim point lies in the
// sphere's meridian plane, and the overlap joins the inner surface's where the centre crosses the
// end plane.
TEST(UnitWalls, CylinderRimEdges) {
  const Wall w("tube", CylinderGeometry{Vec3::Zero(), Vec3::UnitZ(), 1.0, 0, 5}, 0);
  const real r = 0.3;
  const auto below = w.contact(Vec3(0, 0.9, -0.1), r);  // inside, under the bottom rim
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->overlap, r - std::sqrt(0.02), 1e-14);
  EXPECT_NEAR(below->normal.dot(Vec3(0, -1, -1).normalized()), 1, 1e-14);
  EXPECT_NEAR((below->point - Vec3(0, 1, 0)).norm(), 0, 1e-14);
  const auto outside = w.contact(Vec3(1.1, 0, 5.1), r);  // outside, over the top rim
  ASSERT_TRUE(outside);
  EXPECT_NEAR(outside->overlap, r - std::sqrt(0.02), 1e-14);
  EXPECT_NEAR(outside->normal.dot(Vec3(1, 0, 1).normalized()), 1, 1e-14);
  // Continuity across the end plane: the surface contact at z = +eps, the rim at z = -eps.
  const real eps = 1e-9;
  const auto in = w.contact(Vec3(0.9, 0, eps), r), out = w.contact(Vec3(0.9, 0, -eps), r);
  ASSERT_TRUE(in && out);
  EXPECT_NEAR(in->overlap, out->overlap, 1e-12);
  EXPECT_NEAR((in->normal - out->normal).norm(), 0, 1e-7);  // eps / 0.1
  // On the axis every rim point is as far: a ball on a narrow tube still touches its rim.
  const Wall narrow("tube", CylinderGeometry{Vec3::Zero(), Vec3::UnitZ(), 0.2, 0, 5}, 0);
  const auto on_axis = narrow.contact(Vec3(0, 0, 5.1), r);
  ASSERT_TRUE(on_axis);
  EXPECT_NEAR(on_axis->overlap, r - std::sqrt(0.05), 1e-14);
  EXPECT_FALSE(w.contact(Vec3(0.5, 0, -0.1), r)) << "well inside the rim";
  EXPECT_FALSE(w.contact(Vec3(0.9, 0, -0.4), r)) << "well below the rim";
  // rim = false (sessions 6-15, LAMMPS' open region cylinder): the shell just ends, also after a
  // rotation of the wall (the flag travels with the geometry).
  CylinderGeometry bare{Vec3::Zero(), Vec3::UnitZ(), 1.0, 0, 5};
  bare.rim = false;
  WallMotion turning;
  turning.rotation_axis = Vec3::UnitZ();
  turning.rotation_rate = 1.0;
  Wall open("tube", bare, 0, turning);
  open.advance(0, 0.5);
  EXPECT_FALSE(open.contact(Vec3(0, 0.9, -0.1), r));
  EXPECT_TRUE(open.contact(Vec3(0, 0.9, 0.1), r)) << "the inner surface stays";
}

TEST(UnitWalls, ConeInnerSurface) {
  // Funnel with a 45 degree half angle: wall points satisfy rho = s.
  const real a = pi / 4;
  const Wall w("funnel", ConeGeometry{Vec3::Zero(), Vec3::UnitZ(), a, 0.1, 3}, 0);
  // Point on the axis side of the wall at s = 2, rho = 1.5: distance to the wall line
  // = (2 - 1.5) sin(45) = 0.3536.
  const real r = 0.4;
  const auto c = w.contact(Vec3(1.5, 0, 2), r);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, r - 0.5 * std::sin(a), 1e-12);
  EXPECT_NEAR(c->normal.dot(Vec3(-1, 0, 1).normalized()), 1, 1e-12);
  EXPECT_NEAR(c->point.x(), c->point.z(), 1e-12) << "contact point on the cone";
  EXPECT_FALSE(w.contact(Vec3(0.2, 0, 2), r));
  // Thin shell: a sphere just outside (s = 2, rho = 2.5: 0.3536 beyond the wall) is pushed
  // outwards with the same overlap; one far outside does not touch it.
  const auto outside = w.contact(Vec3(2.5, 0, 2), r);
  ASSERT_TRUE(outside);
  EXPECT_NEAR(outside->overlap, r - 0.5 * std::sin(a), 1e-12);
  EXPECT_NEAR(outside->normal.dot(Vec3(1, 0, -1).normalized()), 1, 1e-12);
  EXPECT_FALSE(w.contact(Vec3(3.5, 0, 2), r));
  // Beyond the shell's ends, the outlet rim (rho = s = 0.1) and the top rim (rho = s = 3).
  const real r_small = 0.2;
  const auto outlet = w.contact(Vec3(0.05, 0, 0), r_small);
  ASSERT_TRUE(outlet);
  EXPECT_NEAR(outlet->overlap, r_small - std::hypot(0.05, 0.1), 1e-12);
  EXPECT_NEAR(outlet->normal.dot(Vec3(-0.05, 0, -0.1).normalized()), 1, 1e-12);
  EXPECT_NEAR((outlet->point - Vec3(0.1, 0, 0.1)).norm(), 0, 1e-12);
  const auto top = w.contact(Vec3(0, 2.9, 3.2), r);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->overlap, r - std::hypot(0.1, 0.2), 1e-12);
  EXPECT_NEAR((top->point - Vec3(0, 3, 3)).norm(), 0, 1e-12);
  EXPECT_FALSE(w.contact(Vec3(0, 0, -0.2), r_small)) << "well below the outlet";
  ConeGeometry bare{Vec3::Zero(), Vec3::UnitZ(), a, 0.1, 3};
  bare.rim = false;
  EXPECT_FALSE(Wall("funnel", bare, 0).contact(Vec3(0.05, 0, 0), r_small)) << "no outlet rim";
}

TEST(UnitWalls, SinusoidalMotionVelocityIsTheDerivative) {
  WallMotion m;
  m.kind = WallMotion::Kind::sinusoidal;
  m.axis = Vec3::UnitZ();
  m.amplitude = 0.2e-3;
  m.frequency = 60;
  Wall w("floor", PlaneGeometry{}, 0, m);
  const real dt = 1e-7;
  w.advance(0.0, 1e-3);
  const real z1 = w.displacement().z();
  const real v = w.velocity().z();
  w.advance(1e-3, dt);
  EXPECT_NEAR((w.displacement().z() - z1) / dt, v, 1e-4 * 2 * pi * 60 * 0.2e-3);
  EXPECT_NEAR(std::abs(v), 0.2e-3 * 2 * pi * 60 * std::abs(std::cos(2 * pi * 60 * 1e-3)), 1e-12);
}

TEST(UnitWalls, OverlappingWallsAreRejected) {
  test::Scene scene;
  Material m;
  scene.materials.add(m);
  scene.finalize();
  scene.system->add_sphere(Vec3(0, 0, 0.5), 0.1, 0);
  std::vector<Wall> walls;
  walls.emplace_back("bottom", PlaneGeometry{Vec3(0, 0, 1), Vec3::UnitZ()}, 0);
  walls.emplace_back("top", PlaneGeometry{Vec3(0, 0, 0.5), -Vec3::UnitZ()}, 0);
  SimulationSettings s;
  Simulation sim(*scene.system, std::move(walls), s);
  try {
    sim.setup();
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

// The servo tests' bed: 200 spheres (radius 0.9-1.0 mm) on a lattice above the floor of an open
// 10 mm square box; linear springs of the given stiffness per body, e = 0.3, mu = 0.3.
constexpr real servo_box_side = 0.01;
std::vector<Wall> fill_servo_box(test::Scene& scene, real stiffness) {
  Material m;
  m.name = "grain";
  m.normal_stiffness = stiffness;
  m.tangential_stiffness = stiffness;
  m.restitution = 0.3;
  m.friction = 0.3;
  scene.materials.add(m);
  scene.finalize();
  const real side = servo_box_side;
  LatticeInsertion how;
  how.count = 200;
  insert_spheres(*scene.system, {Vec3::Zero(), Vec3(side, side, 0.03)}, how, 0.9e-3, 1.0e-3, 0);
  return make_box(side, side, 0.04, 0, false);
}

TEST(VerificationWalls, ServoPlateHoldsTargetStress) {
  test::Scene scene;
  std::vector<Wall> walls = fill_servo_box(scene, 2e4);
  const real side = servo_box_side;
  WallMotion servo;
  servo.kind = WallMotion::Kind::servo;
  servo.axis = -Vec3::UnitZ();  // moves down into the bed
  servo.target_stress = 2000;   // Pa
  servo.area = side * side;
  servo.servo_gain = 4e-5;      // m/(s Pa)
  servo.max_speed = 0.1;
  walls.emplace_back("plunger", PlaneGeometry{Vec3(0, 0, 0.032), -Vec3::UnitZ()}, 0, servo);
  SimulationSettings s;
  s.time_step = 5e-6;
  Simulation sim(*scene.system, std::move(walls), s);
  sim.run(60000);
  const Wall& plunger = sim.walls().back();
  real mean = 0;
  const int samples = 200;
  for (int k = 0; k < samples; ++k) {
    sim.run(50);
    mean += plunger.normal_stress() / samples;
  }
  EXPECT_NEAR(mean / servo.target_stress, 1, 0.02);
}

// A loose bed of linear-spring spheres compressed through increasing stress levels by the
// PI servo of dem/walls/servo.h with the study's gain rule: every level is reached (window mean
// within 3 %) and then held (the next 10 ms: mean within 5 %, no excursion beyond 20 %), the first levels included,
// where most of the plunger travel is rearrangement of the bed, not elastic deflection.
TEST(VerificationWalls, PiServoReachesAndHoldsStressLevels) {
  test::Scene scene;
  const real stiffness = 1e4;
  std::vector<Wall> walls = fill_servo_box(scene, stiffness);
  const real side = servo_box_side;
  walls.emplace_back("plunger", PlaneGeometry{Vec3(0, 0, 0.034), -Vec3::UnitZ()}, 0);
  SimulationSettings s;
  s.time_step = 5e-6;
  Simulation sim(*scene.system, std::move(walls), s);
  sim.run(20000);  // the lattice falls and settles loosely (0.1 s)
  real top = 0;
  for (std::size_t i = 0; i < sim.system().spheres.size(); ++i)
    top = std::max(top, sim.system().spheres.position[i].z() + sim.system().spheres.radius[i]);
  Wall& plunger = sim.walls().back();
  plunger.set_state(Vec3(0, 0, top + 0.2e-3 - 0.034), 0, Vec3::Zero(), sim.time());  // just above the bed
  WallMotion servo;
  servo.kind = WallMotion::Kind::servo;
  servo.axis = -Vec3::UnitZ();
  servo.area = side * side;
  const real tau = 0.002;  // the defaults of anode study
  servo.servo_gain = bed_servo_gain(servo.area, stiffness, side, 1.9e-3, top, tau);
  servo.servo_integral_time = 4 * tau;
  servo.max_speed = 0.05;
  plunger.motion() = servo;
  StressHoldOptions o;
  o.ramp_time = 0.02;
  o.min_hold = 0.02;
  o.max_hold = 0.3;
  o.window = 0.01;
  o.tolerance = 0.03;
  real from = 0;
  for (const real target : {500.0, 1000.0, 2000.0}) {
    const StressHoldResult r = ramp_and_hold(sim, sim.walls().size() - 1, from, target, o);
    EXPECT_TRUE(r.reached) << target << " Pa: window mean " << r.mean_stress << " Pa after "
                           << r.hold_time << " s";
    real mean = 0, lo = 1e30, hi = -1e30;
    const int samples = 2000;
    for (int k = 0; k < samples; ++k) {
      sim.step();
      mean += plunger.normal_stress() / samples;
      lo = std::min(lo, plunger.normal_stress());
      hi = std::max(hi, plunger.normal_stress());
    }
    EXPECT_NEAR(mean / target, 1, 0.05) << target << " Pa";  // the next 10 ms
    EXPECT_GT(lo / target, 0.8) << target << " Pa";
    EXPECT_LT(hi / target, 1.2) << target << " Pa";
    from = target;
  }
}

// The servo alone (no particles): a plate on a bed that creeps away from it at speed c under a
// sinusoidal load, sigma = K (d - c t) + A sin(2 pi t / T), d the plate's travel along its axis;
// K, the gain g = 1 / (K tau) and the integral time as the DSR preload uses them (tau = 0.02 T,
// tau_i = 0.25 T). To follow the bed the plate must move at c on average, which the integral
// term I supplies; since dI/dt = g e / tau_i, the mean error over a window is
// tau_i (I_end - I_start) / (g T_window), zero in the periodic steady state. The reset of the
// integral (the default) clears I whenever the ripple turns the error against it, and the
// plate then trails the bed with a steady error (a proportional servo's is c / g = 20 %).
TEST(VerificationWalls, PiServoWithoutResetHoldsTheMeanStressUnderASinusoidalLoad) {
  const real period = 1, target = 100, stiffness = 1e5;  // [s], [Pa], [Pa/m]
  const real area = 1e-4, tau = 0.02 * period, creep = 0.2 * target / (stiffness * tau);
  const std::size_t steps_per_period = 2000;
  const real dt = period / real(steps_per_period);
  const auto mean_error = [&](bool reset) {  // relative mean error over periods 10-20
    WallMotion servo;
    servo.kind = WallMotion::Kind::servo;
    servo.axis = -Vec3::UnitZ();
    servo.area = area;
    servo.target_stress = target;
    servo.servo_gain = 1 / (stiffness * tau);
    servo.servo_integral_time = 0.25 * period;
    servo.servo_reset_integral_on_overshoot = reset;
    servo.max_speed = 100 * creep;
    Wall plate("plate", PlaneGeometry{Vec3::Zero(), -Vec3::UnitZ()}, 0, servo);
    real sum = 0;
    for (std::size_t k = 0; k < 20 * steps_per_period; ++k) {
      const real t = real(k) * dt;
      const real stress = stiffness * (plate.displacement().dot(servo.axis) - creep * t) +
                          0.5 * target * std::sin(2 * pi * t / period);
      plate.force = -stress * area * servo.axis;  // the bed pushes back against the axis
      EXPECT_NEAR(plate.normal_stress(), stress, 1e-9 * target);
      if (k >= 10 * steps_per_period) sum += target - plate.normal_stress();
      plate.advance(t, dt);
    }
    return sum / (10 * steps_per_period) / target;
  };
  const real held = mean_error(false), reset = mean_error(true);
  std::printf("servo under a sinusoidal load: mean error %.3g (no reset), %.3g (reset)\n", held, reset);
  EXPECT_LT(std::abs(held), 1e-6);
  EXPECT_GT(reset, 0.02);
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {
TEST(UnitBadInput, EmptySceneZeroMassAndNaNAreReported) {
  test::Scene scene;
  scene.materials.add(Material{});
  scene.finalize();
  {
    Simulation empty(*scene.system, {}, SimulationSettings{});
    try {
      empty.setup();
      FAIL();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(scene.system->add_sphere(Vec3::Zero(), 0.0, 0), InputError);  // zero mass
  for (int k = 0; k < 4; ++k) scene.system->add_sphere(Vec3(0.003 * k, 0, 0), 1e-3, 0);
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.check_interval = 1;
  Simulation sim(*scene.system, {}, s);
  sim.run(3);
  scene.system->spheres.velocity[2].x() = std::nan("");
  try {
    sim.step();
    FAIL() << "a NaN state must stop the run";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("sphere 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step 4"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace dem
