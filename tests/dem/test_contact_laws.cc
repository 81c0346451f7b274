// Unit tests of the contact sub-models as pure functions (no simulation, style G2).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact/contact_law.h"
#include "dem/core/error.h"
#include "dem/particles/material.h"

namespace dem {
namespace {

MaterialTable two_materials() {
  MaterialTable t;
  Material a;
  a.name = "a";
  a.normal_stiffness = 1e4;
  a.tangential_stiffness = 4e3;
  a.friction = 0.2;
  a.restitution = 0.5;
  Material b = a;
  b.name = "b";
  b.normal_stiffness = 3e4;
  b.friction = 0.4;
  t.add(a);
  t.add(b);
  return t;
}

TEST(UnitMaterial, SeriesStiffnessAndMixing) {
  MaterialTable t = two_materials();
  t.finalize();
  const auto& p = t.pair(0, 1);
  EXPECT_DOUBLE_EQ(p.normal_stiffness, 1e4 * 3e4 / 4e4);  // eq 3.7
  EXPECT_DOUBLE_EQ(p.tangential_stiffness, 2e3);          // eq 3.8
  EXPECT_DOUBLE_EQ(p.friction, 0.3);
  EXPECT_DOUBLE_EQ(t.pair(1, 0).normal_stiffness, p.normal_stiffness);
}

TEST(UnitMaterial, OverrideBeatsMixing) {
  MaterialTable t = two_materials();
  PairOverride o{"a", "b", 0.45, {}, {}, {}, {}};
  t.add_override(o);
  t.finalize();
  EXPECT_DOUBLE_EQ(t.pair(0, 1).friction, 0.45);
  EXPECT_DOUBLE_EQ(t.pair(1, 0).friction, 0.45);
  EXPECT_DOUBLE_EQ(t.pair(0, 0).friction, 0.2);
}

TEST(UnitMaterial, InvalidValuesNameTheParameter) {
  Material m;
  m.restitution = 1.3;
  try {
    m.validate();
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("restitution = 1.3"), std::string::npos) << e.what();
  }
}

TEST(UnitContactLaw, LinearDampingGivesRestitution) {
  // Damped oscillator x'' + 2 zeta w x' + w^2 x = 0 over half a period: e = exp(-zeta pi / sqrt(1-zeta^2)).
  for (const real e : {0.1, 0.5, 0.9}) {
    const real zeta = 0.5 * linear_damping_factor(e);
    EXPECT_NEAR(std::exp(-zeta * pi / std::sqrt(1 - zeta * zeta)), e, 1e-12);
  }
  EXPECT_EQ(linear_damping_factor(1.0), 0.0);
}

TEST(UnitContactLaw, LinearNormalForce) {
  MaterialTable t = two_materials();
  t.finalize();
  ContactGeometry g{Vec3::UnitZ(), 1e-5, 1e-3, 1e-5};
  ContactKinematics k{Vec3(0, 0, -0.1), Vec3::Zero(), 1e-6};
  real history[3] = {0, 0, 0};
  const auto f = ContactLaw<LinearSpringDashpot, false>::evaluate(g, k, t.pair(0, 0), history);
  const real kn = 5e3, cn = linear_damping_factor(0.5) * std::sqrt(1e-5 * kn);
  EXPECT_NEAR(f.normal_force, kn * 1e-5 + cn * 0.1, 1e-15);
  EXPECT_NEAR(f.force.z(), f.normal_force, 1e-15);
}

TEST(UnitContactLaw, HertzNormalForce) {
  MaterialTable t;
  Material m;
  m.youngs_modulus = 7e10;
  m.poisson_ratio = 0.3;
  m.restitution = 1.0;
  t.add(m);
  t.finalize();
  const real e_star = 7e10 / (2 * (1 - 0.09));
  EXPECT_NEAR(t.pair(0, 0).effective_modulus, e_star, 1e-3);
  ContactGeometry g{Vec3::UnitX(), 1e-6, 0.05, 1.0};
  ContactKinematics k{Vec3::Zero(), Vec3::Zero(), 1e-7};
  real history[3] = {0, 0, 0};
  const auto f = ContactLaw<HertzMindlin, false>::evaluate(g, k, t.pair(0, 0), history);
  EXPECT_NEAR(f.normal_force / (four_thirds * e_star * std::sqrt(0.05) * std::pow(1e-6, 1.5)), 1,
              1e-12);
}

TEST(UnitContactLaw, CoulombLimitAndSpringReset) {
  // Sliding at 1 m/s: |F_t| = mu F_n exactly, opposite to the slip; the spring is truncated so
  // that it alone gives the limited force.
  real history[3] = {0, 0, 0};
  const Vec3 n = Vec3::UnitZ(), vt(1, 0, 0);
  const Vec3 f = CoulombTangential::force(n, vt, 10.0, 1e4, 0.0, 0.3, 1e-3, history);
  EXPECT_NEAR(f.x(), -3.0, 1e-12);
  EXPECT_NEAR(history[0] * 1e4, 3.0, 1e-12);
  // Sticking: small displacement, elastic force -k xi.
  real h2[3] = {0, 0, 0};
  const Vec3 f2 = CoulombTangential::force(n, Vec3(1e-6, 0, 0), 10.0, 1e4, 0.0, 0.3, 1e-3, h2);
  EXPECT_NEAR(f2.x(), -1e4 * 1e-9, 1e-18);
}

TEST(UnitContactLaw, TangentialSpringFollowsRotatingNormal) {
  // A stored spring keeps its length when the contact normal turns, and stays tangent.
  real history[3] = {1e-4, 0, 0};
  const Vec3 n = Vec3(0.1, 0, 1).normalized();
  CoulombTangential::force(n, Vec3::Zero(), 100.0, 1e4, 0.0, 1.0, 1e-6, history);
  const Vec3 xi(history[0], history[1], history[2]);
  EXPECT_NEAR(xi.norm(), 1e-4, 1e-16);
  EXPECT_NEAR(xi.dot(n), 0, 1e-18);
}

TEST(UnitContactLaw, RollingTorqueOpposesRelativeSpin) {
  ContactGeometry g{Vec3::UnitZ(), 1e-5, 1e-3, 1e-5};
  ContactKinematics k{Vec3::Zero(), Vec3(0, 2, 0), 1e-6};
  const Vec3 t = ConstantRollingTorque::torque(g, k, 5.0, 0.1);
  EXPECT_NEAR(t.y(), -0.1 * 1e-3 * 5.0, 1e-15);
  EXPECT_NEAR(t.x(), 0, 1e-18);
}

TEST(UnitContactLaw, ParseNames) {
  EXPECT_EQ(ContactModelChoice::parse_normal("hertz"), NormalModel::hertz);
  EXPECT_THROW(ContactModelChoice::parse_normal("jkr"), InputError);
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {
TEST(UnitContactLaw, PairwiseModelOverrideSelectsHertzForOnePair) {
  MaterialTable t;
  Material a;
  a.name = "a";
  a.youngs_modulus = 1e9;
  Material b = a;
  b.name = "b";
  t.add(a);
  t.add(b);
  PairOverride o{"a", "b", {}, {}, {}, {}, {}};
  o.normal_model = NormalModel::hertz;
  t.add_override(o);
  t.finalize();
  ASSERT_TRUE(t.has_pairwise_models());
  const PairwiseContactLaw<false> law{NormalModel::linear};
  ContactGeometry g{Vec3::UnitZ(), 1e-6, 1e-3, 1e-5};
  ContactKinematics k{Vec3::Zero(), Vec3::Zero(), 1e-7};
  real h[3] = {0, 0, 0};
  const real hertz = law(g, k, t.pair(0, 1), h).normal_force;
  const real linear = law(g, k, t.pair(0, 0), h).normal_force;
  EXPECT_NEAR(hertz, four_thirds * t.pair(0, 1).effective_modulus * std::sqrt(1e-3) * std::pow(1e-6, 1.5), 1e-12);
  EXPECT_NEAR(linear, t.pair(0, 0).normal_stiffness * 1e-6, 1e-15);
}
}  // namespace
}  // namespace dem
