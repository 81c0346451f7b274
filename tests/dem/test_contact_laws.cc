// Unit tests of the contact sub-models as pure functions (no simulation, style G2).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/contact/contact_law.h"
#include "dem/contact/linear_contact_block.h"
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
  for (const NormalModel m : {NormalModel::linear, NormalModel::hertz, NormalModel::burgers})
    EXPECT_EQ(ContactModelChoice::parse_normal(ContactModelChoice::normal_name(m)), m);
  for (const RollingModel m : {RollingModel::constant_torque, RollingModel::elastic_plastic_spring})
    EXPECT_EQ(ContactModelChoice::parse_rolling(ContactModelChoice::rolling_name(m)), m);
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

namespace dem {
namespace {
// The SIMD kernel of the linear law (linear_contact_block.h) against the scalar path of the
// force loop (pair_state + ContactLaw<LinearSpringDashpot, false> + the torque arms), on random
// touching contacts: sticking and sliding, springs in and out of the tangent plane, zero
// springs, kt = 0, a count that is not a multiple of the vector width. Without FMA contraction
// (the default build) the two agree bit for bit; with -march=native they may differ by round-off.
struct ScalarContact {
  Vec3 force, torque_i, torque_j, spring;
  bool sliding;  // |F_t| on the Coulomb limit
};

ScalarContact scalar_linear_contact(const Vec3& xi, const Vec3& xj, real ri, real rj, real mi, real mj,
                                    const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                    const PairParameters& p, real dt, const Vec3& spring) {
  const Vec3 d = xi - xj;  // as pair_state in simulation.cc
  const real r_sum = ri + rj;
  const real dist = std::sqrt(d.squaredNorm());
  const Vec3 n = d * (1.0 / dist);
  const real overlap = r_sum - dist;
  const real arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
  ContactGeometry g{n, overlap, ri * rj / r_sum, mi * mj / (mi + mj)};
  ContactKinematics k{vi - vj - (arm_i * wi + arm_j * wj).cross(n), wi - wj, dt};
  real h[3] = {spring.x(), spring.y(), spring.z()};
  const ContactForce cf = ContactLaw<LinearSpringDashpot, false>::evaluate(g, k, p, h);
  const Vec3 n_cross_f = n.cross(cf.force);
  const real tangential = (cf.force - cf.normal_force * n).norm();
  const real limit = p.friction * p.normal_stiffness * overlap;
  return {cf.force, cf.rolling_torque - arm_i * n_cross_f, cf.rolling_torque + arm_j * n_cross_f,
          Vec3(h[0], h[1], h[2]), tangential >= limit * (1 - 1e-9)};
}

void expect_kernel_matches_scalar(VectorIsa isa) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(0, 1), s(-1, 1);
  auto vec = [&](real scale) -> Vec3 { return Vec3(s(rng), s(rng), s(rng)) * scale; };
  constexpr int count = 61;
  LinearContactBlock b{};
  std::vector<ScalarContact> expected;
  int sliding = 0, rotated = 0;
  for (int c = 0; c < count; ++c) {
    const real ri = 0.5e-3 + 1e-3 * u(rng), rj = 0.5e-3 + 1e-3 * u(rng);
    const Vec3 xj = vec(1e-2);
    const Vec3 dir = vec(1).normalized();
    const Vec3 xi = xj + dir * (ri + rj) * (1 - 0.03 * u(rng));
    const real mi = 1e-6 * (0.5 + u(rng)), mj = 1e-6 * (0.5 + u(rng));
    const Vec3 vi = vec(0.3), vj = vec(0.3), wi = vec(300), wj = vec(300);
    PairParameters p{};
    p.normal_stiffness = 1e3 + 1e5 * u(rng);
    p.tangential_stiffness = c % 17 == 5 ? 0.0 : p.normal_stiffness * (0.2 + u(rng));
    p.linear_damping = 2 * 0.3 * u(rng);
    p.tangential_damping_ratio = u(rng);
    p.friction = c % 13 == 3 ? 0.0 : u(rng);
    // Springs: none, in the tangent plane (rotation below round-off), or tilted; short or long
    // (long ones slide).
    Vec3 spring = Vec3::Zero();
    if (c % 4 != 0) {
      spring = vec(1);
      if (c % 4 == 1) spring -= spring.dot(dir) * dir;
      spring *= (c % 3 == 0 ? 1e-4 : 1e-7);
    }
    const real dt = 1e-6;
    expected.push_back(scalar_linear_contact(xi, xj, ri, rj, mi, mj, vi, vj, wi, wj, p, dt, spring));
    sliding += expected.back().sliding;
    rotated += c % 4 > 1;
    const Vec3 d = xi - xj, dv = vi - vj;
    b.dx[c] = d.x(), b.dy[c] = d.y(), b.dz[c] = d.z();
    b.r_i[c] = ri, b.r_j[c] = rj, b.m_i[c] = mi, b.m_j[c] = mj;
    b.dvx[c] = dv.x(), b.dvy[c] = dv.y(), b.dvz[c] = dv.z();
    b.wix[c] = wi.x(), b.wiy[c] = wi.y(), b.wiz[c] = wi.z();
    b.wjx[c] = wj.x(), b.wjy[c] = wj.y(), b.wjz[c] = wj.z();
    b.hx[c] = spring.x(), b.hy[c] = spring.y(), b.hz[c] = spring.z();
    b.kn[c] = p.normal_stiffness, b.kt[c] = p.tangential_stiffness, b.damping[c] = p.linear_damping;
    b.damping_ratio[c] = p.tangential_damping_ratio, b.friction[c] = p.friction;
    if (c == 0) evaluate_linear_block(b, 0, dt, isa);  // an empty block is a no-op
  }
  EXPECT_GT(sliding, 10);
  EXPECT_LT(sliding, count - 10);
  EXPECT_GT(rotated, 10);
  evaluate_linear_block(b, count, 1e-6, isa);
  int identical = 0;
  for (int c = 0; c < count; ++c) {
    const ScalarContact& e = expected[std::size_t(c)];
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]), ti(b.tix[c], b.tiy[c], b.tiz[c]),
        tj(b.tjx[c], b.tjy[c], b.tjz[c]), h(b.hx[c], b.hy[c], b.hz[c]);
    const real f_scale = e.force.norm(), t_scale = 2e-3 * f_scale;
    EXPECT_LE((f - e.force).norm(), 1e-13 * f_scale) << "contact " << c;
    EXPECT_LE((ti - e.torque_i).norm(), 1e-13 * t_scale) << "contact " << c;
    EXPECT_LE((tj - e.torque_j).norm(), 1e-13 * t_scale) << "contact " << c;
    EXPECT_LE((h - e.spring).norm(), 1e-13 * e.spring.norm()) << "contact " << c;
    identical += f == e.force && ti == e.torque_i && tj == e.torque_j && h == e.spring;
  }
#ifndef __FMA__
  EXPECT_EQ(identical, count) << "without FMA contraction the kernel repeats the scalar operations";
#endif
}

TEST(UnitContactLaw, LinearSimdKernelMatchesScalarLawSse2) { expect_kernel_matches_scalar(VectorIsa::sse2); }

TEST(UnitContactLaw, LinearSimdKernelMatchesScalarLawAvx2) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  expect_kernel_matches_scalar(VectorIsa::avx2);
}
}  // namespace
}  // namespace dem
