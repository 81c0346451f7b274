#pragma once
// Crushed-grain-like closed meshes with a controllable Wadell sphericity, for the coke grain
// library (meshes/coke/<fraction>/) that stands in for the 3D scans of the thesis (5.4, 9.3).
//
// Construction (a star-shaped radial surface under a linear map, so the mesh is closed and
// free of self-intersections by construction): a quasi-uniform point set on the unit sphere
// (Fibonacci spiral, triangulated as its convex hull with CGAL) is mapped to
//   x(u) = S r(u) u,   r(u) = min( 1 + roughness B(u),  min_k d_k / (u . n_k) for u . n_k > 0 ),
// where B(u) = sum_j A_j exp((u . v_j - 1) / w^2) is a sum of random bumps (A_j in [-1, 1]),
// n_k . x = d_k are random fracture planes (uniform normals, d_k in [cut_depth_min,
// cut_depth_max]) that cut caps off the rough ball, like the planar faces and sharp edges of
// a crushed fragment (a Voronoi-cell-like polytope with rounded remnants), and
// S = diag(s, s^gamma, 1) stretches it (elongation s >= 1, flatness exponent gamma in
// [flatness_min, flatness_max]). For each shape the random features are drawn once from its
// seed (redrawn if they cannot reach the target); then s is solved by bisection so that the mesh sphericity equals the target (psi
// decreases with s). The result is centred at its centroid and scaled to a volume-equivalent
// diameter of 1 (unit-scaled: size it at run time).
#include <cstdint>
#include <string>
#include <vector>

#include "dem/geometry/triangle_mesh.h"

namespace dem::geometry {

struct GrainShapeParameters {
  int n_vertices = 122;          ///< points on the sphere; triangles = 2 n - 4 (122 -> 240)
  int min_cuts = 6, max_cuts = 12;      ///< number of fracture planes, uniform in between
  real cut_depth_min = 0.35;     ///< plane distance (ball radius 1), lower bound
  real cut_depth_max = 0.70;     ///< upper bound (1 = tangent, no cut)
  real roughness = 0.03;         ///< relative amplitude of the bumps
  int n_bumps = 8;
  real bump_width = 0.45;        ///< angular width w of a bump [rad]
  real flatness_min = 0.3, flatness_max = 0.7;  ///< gamma: middle axis = s^gamma
  real max_elongation = 6;       ///< upper end of the bisection on s
  real sphericity_tolerance = 0.002;
  /// If the target lies outside [psi(s_max), psi(1)] of the drawn features, the features are
  /// drawn again (from a derived seed) up to this many times.
  int max_attempts = 30;
};

struct GrainShape {
  TriangleMesh mesh;             ///< unit volume-equivalent diameter, centroid at the origin
  real target_sphericity = 0;
  real sphericity = 0;           ///< of the mesh
  real elongation = 1;           ///< s: longest / shortest ellipsoid semi-axis
  real flatness_exponent = 0;    ///< gamma
  int n_cuts = 0;
  int attempts = 1;              ///< feature draws needed to bracket the target
  bool reached = false;          ///< |psi - target| <= tolerance
};

/// One grain; deterministic for (seed, target, parameters).
GrainShape generate_grain(std::uint64_t seed, real target_sphericity,
                          const GrainShapeParameters& parameters = {});

/// Sphericity range reachable with these random features (s = 1 and s = max_elongation).
std::pair<real, real> reachable_sphericity(std::uint64_t seed,
                                           const GrainShapeParameters& parameters = {});

/// A library of n grains whose target sphericities are the midpoints of n equal strata of
/// [psi_min, psi_max] (an exactly uniform target distribution), seeds derived from `seed`.
std::vector<GrainShape> generate_grain_library(int n, real psi_min, real psi_max,
                                               std::uint64_t seed,
                                               const GrainShapeParameters& parameters = {});

/// True if two non-adjacent triangles of the mesh intersect (CGAL polygon mesh processing).
bool self_intersects(const TriangleMesh& mesh);

}  // namespace dem::geometry
