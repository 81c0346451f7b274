#include "dem/geometry/grain_shapes.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "cgal_mesh.h"
#include "dem/core/error.h"

namespace dem::geometry {

namespace {

using detail::Point;
using detail::SurfaceMesh;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

real uniform01(std::mt19937_64& rng) { return real(rng() >> 11) * (1.0 / 9007199254740992.0); }

Vec3 random_direction(std::mt19937_64& rng) {
  const real z = 2 * uniform01(rng) - 1, phi = 2 * pi * uniform01(rng);
  const real r = std::sqrt(std::max<real>(0, 1 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Fibonacci spiral on the unit sphere, triangulated as its convex hull.
TriangleMesh unit_sphere_points(int n) {
  if (n < 12 || n > 100000) throw InputError(cat("grain mesh vertices = ", n, " not in [12, 1e5]"));
  std::vector<Point> points;
  const real golden_angle = pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const real z = 1 - (2 * i + 1) / real(n), r = std::sqrt(1 - z * z), a = golden_angle * i;
    points.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  SurfaceMesh hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  const TriangleMesh h = detail::from_surface_mesh(hull);
  // Canonical numbering (the hull's vertex order depends on memory addresses): vertices in
  // spiral order, each triangle rotated to start at its smallest index, triangles sorted.
  std::map<std::array<real, 3>, index_t> index;
  TriangleMesh m;
  for (const auto& p : points) {
    index[{p.x(), p.y(), p.z()}] = index_t(m.vertices.size());
    m.vertices.push_back(Vec3(p.x(), p.y(), p.z()).normalized());
  }
  for (const auto& t : h.triangles) {
    std::array<index_t, 3> u;
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = h.vertices[t[k]];
      auto it = index.find({v.x(), v.y(), v.z()});
      if (it == index.end()) throw std::logic_error("convex hull created a vertex");
      u[k] = it->second;
    }
    std::rotate(u.begin(), std::min_element(u.begin(), u.end()), u.end());
    m.triangles.push_back(u);
  }
  std::sort(m.triangles.begin(), m.triangles.end());
  m.orient_outward();
  return m;
}

struct Features {
  real gamma = 0.5;
  std::vector<Vec3> cut_normals;
  std::vector<real> cut_depths;
  std::vector<Vec3> bump_centres;
  std::vector<real> bump_amplitudes;
};

Features draw_features(std::uint64_t seed, const GrainShapeParameters& p) {
  std::mt19937_64 rng(splitmix64(seed));
  Features f;
  f.gamma = p.flatness_min + (p.flatness_max - p.flatness_min) * uniform01(rng);
  const int n_cuts =
      p.min_cuts + int(std::min<real>(p.max_cuts - p.min_cuts, uniform01(rng) * (p.max_cuts - p.min_cuts + 1)));
  for (int k = 0; k < n_cuts; ++k) {
    f.cut_normals.push_back(random_direction(rng));
    f.cut_depths.push_back(p.cut_depth_min + (p.cut_depth_max - p.cut_depth_min) * uniform01(rng));
  }
  for (int j = 0; j < p.n_bumps; ++j) {
    f.bump_centres.push_back(random_direction(rng));
    f.bump_amplitudes.push_back(2 * uniform01(rng) - 1);
  }
  return f;
}

TriangleMesh shape_for(const TriangleMesh& sphere, const Features& f, real s,
                       const GrainShapeParameters& p) {
  const Vec3 axes(s, std::pow(s, f.gamma), 1);
  TriangleMesh m = sphere;
  const real w2 = p.bump_width * p.bump_width;
  for (auto& v : m.vertices) {
    const Vec3 u = v;  // unit direction
    real bump = 0;
    for (std::size_t j = 0; j < f.bump_centres.size(); ++j)
      bump += f.bump_amplitudes[j] * std::exp((u.dot(f.bump_centres[j]) - 1) / w2);
    real r = 1 + p.roughness * bump;
    for (std::size_t k = 0; k < f.cut_normals.size(); ++k) {
      const real c = u.dot(f.cut_normals[k]);
      if (c > 0) r = std::min(r, f.cut_depths[k] / c);
    }
    v = (r * u).cwiseProduct(axes);  // the affine stretch keeps planes planar
  }
  return m;
}

void normalise(TriangleMesh& m) {
  m.translate(-m.centroid());
  m.scale(1 / m.equivalent_diameter());
}

}  // namespace

std::pair<real, real> reachable_sphericity(std::uint64_t seed, const GrainShapeParameters& p) {
  const TriangleMesh sphere = unit_sphere_points(p.n_vertices);
  const Features f = draw_features(seed, p);
  return {shape_for(sphere, f, p.max_elongation, p).sphericity(), shape_for(sphere, f, 1, p).sphericity()};
}

GrainShape generate_grain(std::uint64_t seed, real target, const GrainShapeParameters& p) {
  if (!(target > 0 && target <= 1))
    throw InputError(cat("target sphericity = ", target, " must be in (0, 1]"));
  if (!(p.cut_depth_min > 0 && p.cut_depth_min <= p.cut_depth_max && p.cut_depth_max <= 1))
    throw InputError("cut depths must satisfy 0 < cut_depth_min <= cut_depth_max <= 1");
  if (!(p.max_elongation >= 1)) throw InputError("max_elongation must be >= 1");
  if (p.min_cuts < 0 || p.max_cuts < p.min_cuts) throw InputError("need 0 <= min_cuts <= max_cuts");
  if (!(p.roughness >= 0 && p.roughness < 0.5)) throw InputError("roughness must be in [0, 0.5)");
  if (p.max_attempts < 1) throw InputError("max_attempts must be >= 1");
  const TriangleMesh sphere = unit_sphere_points(p.n_vertices);
  GrainShape g;
  g.target_sphericity = target;
  Features f;
  real lo = 1, hi = p.max_elongation, s = 1;
  auto psi = [&](real e) { return shape_for(sphere, f, e, p).sphericity(); };
  bool bracketed = false;
  for (int attempt = 0; attempt < p.max_attempts && !bracketed; ++attempt) {
    f = draw_features(attempt == 0 ? seed : splitmix64(seed ^ (0xA5A5A5A5ull * attempt)), p);
    g.attempts = attempt + 1;
    bracketed = psi(lo) > target && psi(hi) < target;
  }
  g.flatness_exponent = f.gamma;
  g.n_cuts = int(f.cut_normals.size());
  // Bisection on the elongation s: psi(1) is the most compact shape these features allow.
  if (!bracketed) {
    s = psi(lo) <= target ? lo : hi;
  } else {
    for (int it = 0; it < 60 && hi - lo > 1e-6; ++it) {
      const real mid = 0.5 * (lo + hi);
      (psi(mid) > target ? lo : hi) = mid;
    }
    s = 0.5 * (lo + hi);
  }
  g.mesh = shape_for(sphere, f, s, p);
  normalise(g.mesh);
  g.elongation = s;
  g.sphericity = g.mesh.sphericity();
  g.reached = std::abs(g.sphericity - target) <= p.sphericity_tolerance;
  return g;
}

std::vector<GrainShape> generate_grain_library(int n, real psi_min, real psi_max, std::uint64_t seed,
                                               const GrainShapeParameters& p) {
  if (n < 1) throw InputError(cat("number of shapes = ", n, " must be >= 1"));
  if (!(psi_min > 0 && psi_min <= psi_max && psi_max <= 1))
    throw InputError(cat("sphericity range [", psi_min, ", ", psi_max, "] must satisfy 0 < min <= max <= 1"));
  std::vector<GrainShape> out;
  for (int i = 0; i < n; ++i) {
    const real target = psi_min + (psi_max - psi_min) * (i + 0.5) / n;
    out.push_back(generate_grain(splitmix64(seed * 1000003ull + std::uint64_t(i)), target, p));
  }
  return out;
}

bool self_intersects(const TriangleMesh& mesh) {
  const SurfaceMesh s = detail::to_surface_mesh(mesh);
  return CGAL::Polygon_mesh_processing::does_self_intersect(s);
}

}  // namespace dem::geometry
