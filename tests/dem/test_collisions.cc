// Verification: particle-impact benchmarks of Chung & Ooi (2011), as specified in
// shared/reference/dem_benchmarks_chung_ooi.md, plus the linear spring-dashpot collision.
// The closed-form references are computed here from the stated formulas and checked against
// the published numbers first, so that a test failure points at the code, not the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "scene_helpers.h"
#include "dem/scenes/container.h"

namespace dem {
namespace {

struct ImpactResult {
  real max_overlap = 0, max_force = 0, contact_time = 0;
  Vec3 velocity_after, angular_velocity_after;
};

// Runs until the contact has ended; records overlap, force and duration of the (single) contact.
ImpactResult run_impact(Simulation& sim, real max_time) {
  ImpactResult r;
  bool started = false, ended = false;
  real t_start = 0;
  while (sim.time() < max_time && !ended) {
    sim.step();
    const auto contacts = sim.contacts();
    if (!contacts.empty()) {
      if (!started) t_start = sim.time() - 0.5 * sim.settings().time_step;
      started = true;
      r.max_overlap = std::max(r.max_overlap, contacts[0].overlap);
      r.max_force = std::max(r.max_force, contacts[0].normal_force);
    } else if (started) {
      ended = true;
      r.contact_time = sim.time() - 0.5 * sim.settings().time_step - t_start;
    }
  }
  EXPECT_TRUE(ended) << "the contact did not end within " << max_time << " s";
  r.velocity_after = sim.system().spheres.velocity[0];
  r.angular_velocity_after = sim.system().spheres.angular_velocity[0];
  return r;
}

struct Hertz {  // closed-form elastic impact (Johnson 1985)
  real delta_max, force_max, contact_time;
  Hertz(real e_star, real r_star, real m_star, real v) {
    delta_max = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
    force_max = four_thirds * e_star * std::sqrt(r_star) * std::pow(delta_max, 1.5);
    contact_time = 2.94328 * delta_max / v;
  }
};

SimulationSettings hertz_settings(real dt) {
  SimulationSettings s;
  s.time_step = dt;
  s.gravity = Vec3::Zero();
  s.contact.normal = NormalModel::hertz;
  s.check_interval = 1000;
  return s;
}

// Test 1: two identical glass (and limestone) spheres, 10 m/s each, head-on.
void two_sphere_elastic(real E, real nu, real rho, real ref_delta, real ref_force, real ref_tc) {
  test::Scene scene;
  const auto m = scene.materials.add(test::elastic_material("ball", E, nu, rho, 1.0, 0.35));
  scene.finalize();
  const real R = 0.010, v = 10;
  scene.system->add_sphere(Vec3(-R - 1e-6, 0, 0), R, m, Vec3(v, 0, 0));
  scene.system->add_sphere(Vec3(R + 1e-6, 0, 0), R, m, Vec3(-v, 0, 0));
  const real e_star = E / (2 * (1 - nu * nu));
  const real mass = rho * sphere_volume(R);
  const Hertz ref(e_star, R / 2, mass / 2, 2 * v);
  // The closed form reproduces the published reference values (to their printed digits).
  EXPECT_NEAR(ref.delta_max / ref_delta, 1, 2e-3);
  EXPECT_NEAR(ref.force_max / ref_force, 1, 2e-3);
  EXPECT_NEAR(ref.contact_time / ref_tc, 1, 2e-3);

  Simulation sim(*scene.system, {}, hertz_settings(ref.contact_time / 1000));
  const ImpactResult r = run_impact(sim, 10 * ref.contact_time);
  EXPECT_NEAR(r.max_overlap / ref.delta_max, 1, 0.01);
  EXPECT_NEAR(r.max_force / ref.force_max, 1, 0.01);
  EXPECT_NEAR(r.contact_time / ref.contact_time, 1, 0.01);
  EXPECT_NEAR(-r.velocity_after.x() / v, 1, 1e-3) << "elastic: e_out = 1";
}

TEST(VerificationChungOoi, Test1TwoSpheresGlass) {
  two_sphere_elastic(4.8e10, 0.20, 2800, 274.1e-6, 10.70e3, 40.34e-6);
}
TEST(VerificationChungOoi, Test1TwoSpheresLimestone) {
  two_sphere_elastic(2.0e10, 0.25, 2500, 368.3e-6, 7.108e3, 54.20e-6);
}

// A sphere hitting the floor plane (rigid) with normal velocity vn and tangential vt.
struct FloorImpact {
  test::Scene scene;
  std::unique_ptr<Simulation> sim;
  FloorImpact(const Material& ball, real R, real vn, real vt, const Vec3& spin, real dt_fraction,
              NormalModel model = NormalModel::hertz) {
    const auto m = scene.materials.add(ball);
    scene.materials.add(test::rigid_wall(ball));
    scene.finalize();
    scene.system->add_sphere(Vec3(0, 0, R + 1e-9), R, m, Vec3(vt, 0, -vn), spin);
    SimulationSettings s = hertz_settings(1);
    s.contact.normal = model;
    std::vector<Wall> walls;
    walls.emplace_back("floor", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, 1);
    const real mass = ball.density * sphere_volume(R);
    const real e_star = ball.youngs_modulus / (1 - ball.poisson_ratio * ball.poisson_ratio);
    tc = model == NormalModel::hertz ? Hertz(e_star, R, mass, vn).contact_time
                                     : pi * std::sqrt(mass / ball.normal_stiffness);
    s.time_step = tc * dt_fraction;
    sim = std::make_unique<Simulation>(*scene.system, std::move(walls), s);
  }
  real tc;
};

// Test 2: Al alloy and Mg alloy sphere (R = 0.1 m) on a rigid plane at 0.2 m/s.
void sphere_on_plane(real E, real nu, real rho, real ref_delta, real ref_force, real ref_tc) {
  const Material ball = test::elastic_material("ball", E, nu, rho, 1.0, 0.0);
  FloorImpact f(ball, 0.1, 0.2, 0, Vec3::Zero(), 1e-3);
  const real mass = rho * sphere_volume(0.1);
  const Hertz ref(E / (1 - nu * nu), 0.1, mass, 0.2);
  EXPECT_NEAR(ref.delta_max / ref_delta, 1, 2e-3);
  EXPECT_NEAR(ref.force_max / ref_force, 1, 2e-3);
  EXPECT_NEAR(ref.contact_time / ref_tc, 1, 2e-3);
  const ImpactResult r = run_impact(*f.sim, 10 * ref.contact_time);
  EXPECT_NEAR(r.max_overlap / ref.delta_max, 1, 0.01);
  EXPECT_NEAR(r.max_force / ref.force_max, 1, 0.01);
  EXPECT_NEAR(r.contact_time / ref.contact_time, 1, 0.01);
  EXPECT_NEAR(r.velocity_after.z() / 0.2, 1, 1e-3);
}

TEST(VerificationChungOoi, Test2SphereOnPlaneAlAlloy) {
  sphere_on_plane(7.0e10, 0.30, 2699, 49.72e-6, 11.37e3, 731.7e-6);
}
TEST(VerificationChungOoi, Test2SphereOnPlaneMgAlloy) {
  sphere_on_plane(4.0e10, 0.35, 1800, 52.12e-6, 7.233e3, 767.1e-6);
}

// Test 3: restitution of the Tsuji-damped Hertz contact (tensile force kept): e_out = e_in.
TEST(VerificationChungOoi, Test3RestitutionHertz) {
  for (const real e : {0.2, 0.4, 0.6, 0.8, 1.0})
    for (const auto& [E, nu, rho] : {std::tuple{3.8e11, 0.23, 4000.0}, std::tuple{1.0e11, 0.25, 7000.0}}) {
      const Material ball = test::elastic_material("ball", E, nu, rho, e, 0.0);
      FloorImpact f(ball, 2.5e-3, 3.9, 0, Vec3::Zero(), 5e-3);
      const ImpactResult r = run_impact(*f.sim, 20 * f.tc);
      EXPECT_NEAR(r.velocity_after.z() / 3.9, e, 0.005) << "e_in = " << e << ", E = " << E;
    }
}

// Two equal linear-contact balls (R = 1 mm, 1500 kg/m^3, contact k = 1e4 N/m) approaching each
// other head-on along x at +-v, just apart.
void add_head_on_pair(test::Scene& scene, real restitution, real R, real v) {
  Material m;
  m.name = "ball";
  m.density = 1500;
  m.normal_stiffness = 2e4;  // two bodies in series: contact k = 1e4 N/m
  m.tangential_stiffness = 2e4;
  m.restitution = restitution;
  scene.materials.add(m);
  scene.finalize();
  scene.system->add_sphere(Vec3(-R - 1e-7, 0, 0), R, 0, Vec3(v, 0, 0));
  scene.system->add_sphere(Vec3(R + 1e-7, 0, 0), R, 0, Vec3(-v, 0, 0));
}

// Linear spring-dashpot: restitution is exact and the contact lasts pi / omega_d.
TEST(VerificationLinearContact, RestitutionAndDurationTwoSpheres) {
  for (const real e : {0.3, 0.5, 0.9}) {
    test::Scene scene;
    const real R = 1e-3, v = 0.5;
    add_head_on_pair(scene, e, R, v);
    const real mass = 1500 * sphere_volume(R), m_star = mass / 2, k = 1e4;
    const real zeta = -std::log(e) / std::sqrt(pi * pi + std::log(e) * std::log(e));
    const real omega0 = std::sqrt(k / m_star);
    const real tc = pi / (omega0 * std::sqrt(1 - zeta * zeta));
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.time_step = tc / 2000;
    Simulation sim(*scene.system, {}, s);
    const ImpactResult r = run_impact(sim, 10 * tc);
    EXPECT_NEAR(-r.velocity_after.x() / v, e, 1e-3) << "e = " << e;
    EXPECT_NEAR(r.contact_time / tc, 1, 0.01) << "e = " << e;
  }
}

// A rim edge is a point obstacle for the sphere: a sphere running at the rim along the line from
// the rim point through its centre (in the meridian plane) keeps the same nearest point, so the
// impact is the linear spring-dashpot collision with a fixed wall: it rebounds along the same line
// at e v after pi / omega_d. Checked for the bottom rim of a tube (hit from below, inside) and the
// outlet rim of a funnel (hit from below: a ball of radius 1 mm, an outlet of radius 0.6 mm). The
// wall is of the ball's material, so the pair stiffness is k / 2 (springs in series).
TEST(VerificationRimEdge, ImpactOnATubeRimAndAFunnelOutletIsAFixedPointCollision) {
  const real R = 1e-3, v = 0.3, k = 1e4;
  struct Case {
    const char* name;
    WallGeometry geometry;
    Vec3 rim_point, direction;  // direction: the unit vector from the rim point to the centre
  };
  const real a = 0.3;  // funnel half angle [rad]
  const std::vector<Case> cases = {
      {"tube bottom rim", CylinderGeometry{Vec3::Zero(), Vec3::UnitZ(), 5e-3, 0, 0.05},
       Vec3(5e-3, 0, 0), Vec3(-1, 0, -2).normalized()},
      {"funnel outlet", ConeGeometry{Vec3::Zero(), Vec3::UnitZ(), a, 0.6e-3 / std::tan(a), 0.05},
       Vec3(0, 0.6e-3, 0.6e-3 / std::tan(a)), Vec3(0, -0.3, -1).normalized()}};
  for (const real e : {1.0, 0.5}) {
    for (const Case& c : cases) {
      test::Scene scene;
      Material ball = test::elastic_material("ball", 1e9, 0.3, 1500, e, 0.5);
      ball.normal_stiffness = ball.tangential_stiffness = k;
      scene.materials.add(ball);
      scene.finalize();
      scene.system->add_sphere(c.rim_point + (R + 1e-7) * c.direction, R, 0, -v * c.direction);
      std::vector<Wall> walls;
      walls.emplace_back("rim", c.geometry, 0);
      const real mass = 1500 * sphere_volume(R);
      const real zeta = e < 1 ? -std::log(e) / std::sqrt(pi * pi + std::log(e) * std::log(e)) : 0;
      const real tc = pi / (std::sqrt(0.5 * k / mass) * std::sqrt(1 - zeta * zeta));
      SimulationSettings s;
      s.gravity = Vec3::Zero();
      s.time_step = tc / 2000;
      Simulation sim(*scene.system, std::move(walls), s);
      const ImpactResult r = run_impact(sim, 10 * tc);
      EXPECT_NEAR(r.velocity_after.dot(c.direction) / v, e, 1e-3) << c.name << ", e = " << e;
      EXPECT_NEAR((r.velocity_after - r.velocity_after.dot(c.direction) * c.direction).norm() / v, 0, 1e-9)
          << c.name << ": the rebound stays on the line through the rim point";
      EXPECT_NEAR(r.contact_time / tc, 1, 0.01) << c.name << ", e = " << e;
      EXPECT_NEAR(r.angular_velocity_after.norm(), 0, 1e-9) << c.name << ": a head-on impact exerts no torque";
    }
  }
}

// Cundall's local damping on an undamped linear contact: the approach runs on k (1 + alpha),
// the rebound on k (1 - alpha), so e = sqrt((1 - alpha) / (1 + alpha)) and the contact lasts
// pi/2 sqrt(m*/k) (1/sqrt(1 + alpha) + 1/sqrt(1 - alpha)). alpha >= 1 is refused.
TEST(VerificationLocalDamping, LinearCollisionRestitutionAndDuration) {
  for (const real alpha : {0.2, 0.5, 0.7}) {
    test::Scene scene;
    const real R = 1e-3, v = 0.5;
    add_head_on_pair(scene, 1.0, R, v);  // no dashpot: local damping is the only dissipation
    const real m_star = 0.5 * 1500 * sphere_volume(R), k = 1e4;
    const real tc = 0.5 * pi * std::sqrt(m_star / k) * (1 / std::sqrt(1 + alpha) + 1 / std::sqrt(1 - alpha));
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.time_step = tc / 4000;
    s.local_damping = alpha;
    Simulation sim(*scene.system, {}, s);
    const ImpactResult r = run_impact(sim, 10 * tc);
    std::cout << "local damping alpha " << alpha << ": e = " << -r.velocity_after.x() / v << " (analytic "
              << std::sqrt((1 - alpha) / (1 + alpha)) << "), contact time / analytic " << r.contact_time / tc << '\n';
    EXPECT_NEAR(-r.velocity_after.x() / v, std::sqrt((1 - alpha) / (1 + alpha)), 1e-4) << alpha;
    EXPECT_NEAR(r.contact_time / tc, 1, 1e-3) << alpha;
  }
  test::Scene scene;
  scene.materials.add(Material{});
  scene.finalize();
  scene.system->add_sphere(Vec3::Zero(), 1e-3, 0);
  SimulationSettings s;
  s.local_damping = 1.0;
  Simulation sim(*scene.system, {}, s);
  EXPECT_THROW(sim.setup(), InputError);
}

// Test 4: oblique impact of an Al oxide sphere, gross-sliding branch (theta >= 35 deg).
TEST(VerificationChungOoi, Test4ObliqueImpactSliding) {
  const real mu = 0.092, e = 0.98, v = 3.9, R = 2.5e-3;
  for (const real theta_deg : {35.0, 45.0, 60.0, 80.0}) {
    const real th = theta_deg * pi / 180, vn = v * std::cos(th), vt = v * std::sin(th);
    const Material ball = test::elastic_material("ball", 3.8e11, 0.23, 4000, e, mu);
    FloorImpact f(ball, R, vn, vt, Vec3::Zero(), 5e-3);
    const ImpactResult r = run_impact(*f.sim, 20 * f.tc);
    const real et_ref = 1 - mu * (1 + e) / std::tan(th);
    const real omega_ref = 2.5 * mu * (1 + e) * vn / R;
    const real tan_rebound_ref = (std::tan(th) - 3.5 * mu * (1 + e)) / e;
    const real et = r.velocity_after.x() / vt;
    // Contact-point tangential velocity after impact: v_x + (omega x r_c).x = v_x - omega_y R
    // for r_c = -R z.
    const real vct = r.velocity_after.x() - r.angular_velocity_after.y() * R;
    const real rebound_deg = std::atan2(vct, r.velocity_after.z()) * 180 / pi;
    EXPECT_NEAR(et / et_ref, 1, 0.01) << theta_deg;
    EXPECT_NEAR(std::abs(r.angular_velocity_after.y()) / omega_ref, 1, 0.01) << theta_deg;
    EXPECT_NEAR(rebound_deg, std::atan(tan_rebound_ref) * 180 / pi, 0.5) << theta_deg;
  }
}

// Test 6: a spinning sphere (no translation along the plane) hitting the plane: the gross-sliding
// branch X <= 0.9 against rigid-body theory, and X = 1.21 loosely against the paper (0.096).
TEST(VerificationChungOoi, Test6SpinningSphereSliding) {
  const real mu = 0.4, e = 0.5, vn = 0.2, R = 0.1;
  for (const real theta_deg : {60.0, 65.0, 70.0, 75.0, 80.0, 85.0}) {
    const real vct = vn * std::tan(theta_deg * pi / 180);
    const real omega0 = vct / R;
    const Material ball = test::elastic_material("ball", 7.0e10, 0.33, 2700, e, mu);
    // omega about -y gives the contact point a +x velocity: (w (-y)) x (-R z) = w R x.
    FloorImpact f(ball, R, vn, 0, Vec3(0, -omega0, 0), 5e-3);
    const ImpactResult r = run_impact(*f.sim, 20 * f.tc);
    const real vct_after = r.velocity_after.x() - r.angular_velocity_after.y() * R;
    const real X = 3.5 * mu * (1 + e) * vn / vct;
    if (X <= 0.9)
      EXPECT_NEAR(-vct_after / vct, X - 1, 0.01) << theta_deg << " X " << X;
    else {  // model-dependent micro-slip range: loose check against the paper's digitised curve
      const real xs[] = {0.76, 0.98, 1.21, 1.49}, betas[] = {-0.238, -0.017, 0.096, 0.111};
      int k = 0;
      while (k < 2 && X > xs[k + 1]) ++k;
      const real paper = betas[k] + (betas[k + 1] - betas[k]) * (X - xs[k]) / (xs[k + 1] - xs[k]);
      EXPECT_NEAR(-vct_after / vct, paper, 0.1) << theta_deg << " X " << X;
    }
  }
}

// Test 7: two identical spheres with equal and opposite spins: the contact surfaces move
// together, so no tangential force arises and spins and tangential velocities are unchanged.
TEST(VerificationChungOoi, Test7OppositeSpins) {
  test::Scene scene;
  scene.materials.add(test::elastic_material("ball", 7.0e10, 0.33, 2700, 0.5, 0.4));
  scene.finalize();
  const real R = 0.1, v = 0.2, w = 10;
  scene.system->add_sphere(Vec3(-R - 1e-9, 0, 0), R, 0, Vec3(v, 0, 0), Vec3(0, 0, w));
  scene.system->add_sphere(Vec3(R + 1e-9, 0, 0), R, 0, Vec3(-v, 0, 0), Vec3(0, 0, -w));
  const real mass = 2700 * sphere_volume(R);
  const Hertz ref(7e10 / (2 * (1 - 0.33 * 0.33)), R / 2, mass / 2, 2 * v);
  Simulation sim(*scene.system, {}, hertz_settings(ref.contact_time / 500));
  const Vec3 p0 = scene.system->linear_momentum(), l0 = scene.system->angular_momentum();
  const ImpactResult r = run_impact(sim, 10 * ref.contact_time);
  EXPECT_LT(std::abs(r.velocity_after.y()), 1e-9);
  EXPECT_NEAR(r.angular_velocity_after.z() / w, 1, 1e-9);
  EXPECT_NEAR(-r.velocity_after.x() / v, 0.5, 0.005);
  EXPECT_LT((scene.system->linear_momentum() - p0).norm(), 1e-12 * mass * v);
  const real spin_scale = 0.4 * mass * R * R * w;  // |L| of one sphere's spin; total L0 = 0
  EXPECT_LT((scene.system->angular_momentum() - l0).norm(), 1e-12 * spin_scale);
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {
// Two-sphere head-on collision with the damped Hertz law: restitution e_out = e_in.
TEST(VerificationChungOoi, HertzTwoSphereRestitution) {
  for (const real e : {0.3, 0.5, 0.8}) {
    test::Scene scene;
    scene.materials.add(test::elastic_material("ball", 4.8e10, 0.2, 2800, e, 0.35));
    scene.finalize();
    const real R = 0.01, v = 1.0;
    scene.system->add_sphere(Vec3(-R - 1e-7, 0, 0), R, 0, Vec3(v, 0, 0));
    scene.system->add_sphere(Vec3(R + 1e-7, 0, 0), R, 0, Vec3(-v, 0, 0));
    const Hertz ref(4.8e10 / (2 * (1 - 0.04)), R / 2, 2800 * sphere_volume(R) / 2, 2 * v);
    Simulation sim(*scene.system, {}, hertz_settings(ref.contact_time / 500));
    const ImpactResult r = run_impact(sim, 20 * ref.contact_time);
    EXPECT_NEAR(-r.velocity_after.x() / v, e, 0.005) << e;
  }
}
}  // namespace
}  // namespace dem
