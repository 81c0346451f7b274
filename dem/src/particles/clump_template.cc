#include "dem/particles/clump_template.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "dem/core/error.h"

namespace dem {

namespace {

struct Moments {  // integrals of 1, x, y, z, xx, yy, zz, xy, xz, yz over a region
  real m0 = 0;
  Vec3 m1 = Vec3::Zero();
  Mat3 m2 = Mat3::Zero();  // integrals of x_i x_j
};

// Integrates over the union with `n` x `n` midpoint columns in the bounding box.
Moments integrate_columns(const std::vector<MemberSphere>& spheres, int n) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
  }
  const real hx = (hi.x() - lo.x()) / n, hy = (hi.y() - lo.y()) / n;
  Moments m;
  std::vector<std::pair<real, real>> chords;
  for (int ix = 0; ix < n; ++ix) {
    const real x = lo.x() + (ix + 0.5) * hx;
    for (int iy = 0; iy < n; ++iy) {
      const real y = lo.y() + (iy + 0.5) * hy;
      chords.clear();
      for (const auto& s : spheres) {
        const real d2 = (x - s.centre.x()) * (x - s.centre.x()) +
                        (y - s.centre.y()) * (y - s.centre.y());
        const real h2 = s.radius * s.radius - d2;
        if (h2 > 0) {
          const real h = std::sqrt(h2);
          chords.emplace_back(s.centre.z() - h, s.centre.z() + h);
        }
      }
      if (chords.empty()) continue;
      std::sort(chords.begin(), chords.end());
      // Merge the chords into disjoint intervals and integrate 1, z, z^2 exactly.
      real a = chords[0].first, b = chords[0].second;
      real i0 = 0, i1 = 0, i2 = 0;
      auto close = [&](real za, real zb) {
        i0 += zb - za;
        i1 += 0.5 * (zb * zb - za * za);
        i2 += (zb * zb * zb - za * za * za) / 3.0;
      };
      for (std::size_t k = 1; k < chords.size(); ++k) {
        if (chords[k].first <= b) {
          b = std::max(b, chords[k].second);
        } else {
          close(a, b);
          a = chords[k].first;
          b = chords[k].second;
        }
      }
      close(a, b);
      const real w = hx * hy;
      m.m0 += w * i0;
      m.m1 += w * Vec3(x * i0, y * i0, i1);
      m.m2(0, 0) += w * x * x * i0;
      m.m2(1, 1) += w * y * y * i0;
      m.m2(2, 2) += w * i2;
      m.m2(0, 1) += w * x * y * i0;
      m.m2(0, 2) += w * x * i1;
      m.m2(1, 2) += w * y * i1;
    }
  }
  m.m2(1, 0) = m.m2(0, 1);
  m.m2(2, 0) = m.m2(0, 2);
  m.m2(2, 1) = m.m2(1, 2);
  return m;
}

UnionMassProperties to_properties(const Moments& m) {
  UnionMassProperties p;
  p.volume = m.m0;
  p.centroid = m.m1 / m.m0;
  // Second moments about the centroid, then I = tr(S) 1 - S.
  const Mat3 s = m.m2 - m.m0 * p.centroid * p.centroid.transpose();
  p.inertia = s.trace() * Mat3::Identity() - s;
  return p;
}

}  // namespace

UnionMassProperties integrate_sphere_union(const std::vector<MemberSphere>& spheres,
                                           int columns) {
  if (spheres.empty()) throw InputError("a clump needs at least one sphere");
  for (const auto& s : spheres)
    if (!(s.radius > 0) || !s.centre.allFinite())
      throw InputError(cat("clump member sphere with radius ", s.radius, " is invalid"));
  if (spheres.size() == 1) {  // exact
    UnionMassProperties p;
    const real r = spheres[0].radius;
    p.volume = sphere_volume(r);
    p.centroid = spheres[0].centre;
    p.inertia = Mat3::Identity() * (two_fifths * p.volume * r * r);
    return p;
  }
  const Moments fine = integrate_columns(spheres, columns);
  const Moments coarse = integrate_columns(spheres, std::max(2, columns / 2));
  UnionMassProperties p = to_properties(fine);
  p.relative_error = std::abs(fine.m0 - coarse.m0) / fine.m0;
  return p;
}

UnionMassProperties sum_of_spheres(const std::vector<MemberSphere>& spheres) {
  Moments m;
  for (const auto& s : spheres) {
    const real v = sphere_volume(s.radius);
    m.m0 += v;
    m.m1 += v * s.centre;
    // Sphere's own second moment about its centre is (1/5) v r^2 per axis.
    m.m2 += v * (s.centre * s.centre.transpose() +
                 Mat3::Identity() * (s.radius * s.radius / 5.0));
  }
  return to_properties(m);
}

ClumpTemplate ClumpTemplate::from_spheres(std::vector<MemberSphere> spheres, int columns,
                                          Mat3* rotation_to_input, Vec3* centroid_in_input) {
  const UnionMassProperties p = integrate_sphere_union(spheres, columns);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  Mat3 axes = eig.eigenvectors();  // columns: principal axes in the input frame
  if (axes.determinant() < 0) axes.col(2) *= -1;  // keep a right-handed frame
  ClumpTemplate t;
  t.volume = p.volume;
  t.volume_error = p.relative_error;
  t.principal_inertia = eig.eigenvalues();
  for (auto& s : spheres) {
    s.centre = axes.transpose() * (s.centre - p.centroid);
    t.bounding_radius = std::max(t.bounding_radius, s.centre.norm() + s.radius);
  }
  t.members = std::move(spheres);
  if (rotation_to_input) *rotation_to_input = axes;
  if (centroid_in_input) *centroid_in_input = p.centroid;
  return t;
}

}  // namespace dem
