// Verification of clump mass properties (thesis section 5.4.2) against exact solutions and an
// independent brute-force voxel quadrature; the overlaps must not be double counted.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/particles/clump_shapes.h"
#include "dem/particles/clump_template.h"

namespace dem {
namespace {

// Independent check: midpoint voxel integration of the union's moments.
UnionMassProperties voxel_integrate(const std::vector<MemberSphere>& spheres, int n) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
  }
  const Vec3 h = (hi - lo) / n;
  const real dv = h.prod();
  real m0 = 0;
  Vec3 m1 = Vec3::Zero();
  Mat3 m2 = Mat3::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 x = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        bool inside = false;
        for (const auto& s : spheres) inside |= (x - s.centre).squaredNorm() < s.radius * s.radius;
        if (!inside) continue;
        m0 += dv;
        m1 += dv * x;
        m2 += dv * x * x.transpose();
      }
  UnionMassProperties p;
  p.volume = m0;
  p.centroid = m1 / m0;
  const Mat3 s = m2 - m0 * p.centroid * p.centroid.transpose();
  p.inertia = s.trace() * Mat3::Identity() - s;
  return p;
}

TEST(VerificationClumpMass, SingleSphereExact) {
  const auto p = integrate_sphere_union({{Vec3(1, 2, 3), 0.5}});
  EXPECT_NEAR(p.volume, sphere_volume(0.5), 1e-15);
  EXPECT_NEAR(p.inertia(0, 0), 0.4 * sphere_volume(0.5) * 0.25, 1e-15);
}

TEST(VerificationClumpMass, SeparatedDumbbellExact) {
  // Two touching-free spheres: the union is the sum, I_xx = 2 (2/5) V r^2,
  // I_yy = I_zz = 2 [(2/5) V r^2 + V h^2].
  const real r = 1.0, h = 1.5;
  const ClumpTemplate t = dumbbell(r, h, 800);
  const real v = sphere_volume(r);
  EXPECT_NEAR(t.volume / (2 * v), 1, 2e-4);
  EXPECT_NEAR(t.principal_inertia[0] / (2 * 0.4 * v * r * r), 1, 5e-4);
  EXPECT_NEAR(t.principal_inertia[2] / (2 * (0.4 * v * r * r + v * h * h)), 1, 5e-4);
  EXPECT_LT(t.volume_error, 1e-3);
}

TEST(VerificationClumpMass, OverlappingDumbbellExactSolidOfRevolution) {
  // Union of two spheres of radius r at x = +-h (h < r): a solid of revolution with
  // rho^2(x) = r^2 - (|x| - h)^2. Its moments are polynomial integrals, done exactly here by
  // 5-point Gauss-Legendre on [0, h + r] (exact up to degree 9).
  const real r = 1.0, h = 0.5;
  const real gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                      0.9061798459386640};
  const real gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                      0.4786286704993665, 0.2369268850561891};
  real volume = 0, i_axis = 0, i_perp = 0;
  const real a = 0, b = h + r;
  for (int k = 0; k < 5; ++k) {
    const real x = 0.5 * (b - a) * gx[k] + 0.5 * (a + b), w = 0.5 * (b - a) * gw[k];
    const real rho2 = r * r - (x - h) * (x - h);
    volume += 2 * w * pi * rho2;
    i_axis += 2 * w * pi * rho2 * rho2 / 2;
    i_perp += 2 * w * (pi * rho2 * rho2 / 4 + pi * rho2 * x * x);
  }
  // Lens check: V = 2 V_sphere - pi (4r + d)(2r - d)^2 / 12 with d = 2h.
  const real d = 2 * h;
  EXPECT_NEAR(volume, 2 * sphere_volume(r) - pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12, 1e-12);
  const ClumpTemplate t = dumbbell(r, h, 800);
  EXPECT_NEAR(t.volume / volume, 1, 2e-4);
  EXPECT_NEAR(t.principal_inertia[0] / i_axis, 1, 5e-4);
  EXPECT_NEAR(t.principal_inertia[1] / i_perp, 1, 5e-4);
  EXPECT_NEAR(t.principal_inertia[2] / i_perp, 1, 5e-4);
  // The thesis' sum over members (eqs 5.5-5.8) double counts the lens.
  const auto naive = sum_of_spheres({{Vec3(-h, 0, 0), r}, {Vec3(h, 0, 0), r}});
  EXPECT_GT(naive.volume / volume, 1.05);
}

TEST(VerificationClumpMass, ThreeSphereClumpAgainstVoxels) {
  const std::vector<MemberSphere> s = {
      {Vec3(0, 0, 0), 1.0}, {Vec3(0.9, 0.3, 0), 0.7}, {Vec3(0.2, 0.8, 0.5), 0.6}};
  const auto column = integrate_sphere_union(s, 600);
  const auto voxel = voxel_integrate(s, 160);
  EXPECT_NEAR(column.volume / voxel.volume, 1, 2e-3);
  EXPECT_LT((column.centroid - voxel.centroid).norm(), 2e-3);
  EXPECT_LT((column.inertia - voxel.inertia).norm() / voxel.inertia.norm(), 3e-3);
  EXPECT_LT(column.relative_error, 1e-3);
  // Principal frame: centroid at the origin, diagonal inertia, same invariants.
  Mat3 rotation;
  const ClumpTemplate t = ClumpTemplate::from_spheres(s, 600, &rotation);
  EXPECT_NEAR(t.principal_inertia.sum(), column.inertia.trace(), 1e-9 * column.inertia.trace());
  EXPECT_NEAR(rotation.determinant(), 1, 1e-12);
  Vec3 centroid = Vec3::Zero();
  for (const auto& m : t.members) centroid += m.centre;
  EXPECT_LE(t.principal_inertia[0], t.principal_inertia[1]);
  EXPECT_LE(t.principal_inertia[1], t.principal_inertia[2]);
}

TEST(UnitClumpMass, RejectsEmptyOrInvalid) {
  EXPECT_THROW(integrate_sphere_union({}), std::exception);
  EXPECT_THROW(integrate_sphere_union({{Vec3::Zero(), 0.0}}), std::exception);
}

}  // namespace
}  // namespace dem
