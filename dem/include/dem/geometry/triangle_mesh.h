#pragma once
// A closed triangle surface (a grain scan or a generated grain) and its exact integral
// properties: volume and centroid by the divergence theorem over the signed tetrahedra from the
// origin, surface area, and Wadell's sphericity psi = pi^(1/3) (6 V)^(2/3) / A (Wadell 1935;
// thesis eq. 5.1), the area of the volume-equivalent sphere over the actual area.
#include <array>
#include <vector>

#include "dem/core/types.h"

namespace dem::geometry {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<index_t, 3>> triangles;  ///< counter-clockwise seen from outside

  std::size_t n_triangles() const { return triangles.size(); }
  /// Enclosed volume [m^3] (positive for outward orientation).
  real volume() const;
  real area() const;
  /// Centroid of the enclosed solid.
  Vec3 centroid() const;
  /// Wadell sphericity pi^(1/3) (6 V)^(2/3) / A (1 for a sphere, 0.806 for a cube).
  real sphericity() const;
  /// Diameter of the sphere of equal volume, (6 V / pi)^(1/3).
  real equivalent_diameter() const;
  /// True if every edge is shared by exactly two triangles traversing it in opposite
  /// directions (closed, oriented 2-manifold), and no triangle is degenerate.
  bool is_closed() const;
  void translate(const Vec3& shift);
  void scale(real factor);
  /// Flips all triangles if the volume is negative (inward orientation).
  void orient_outward();
  Vec3 lower_corner() const;
  Vec3 upper_corner() const;
};

/// Sphericity from volume and area: pi^(1/3) (6 V)^(2/3) / A.
real wadell_sphericity(real volume, real area);

/// Axis-aligned box with corners at the origin and `size` (12 triangles).
TriangleMesh make_box(const Vec3& size);
/// Icosahedron subdivided `level` times and projected onto the unit sphere
/// (20 x 4^level triangles), then scaled by `semi_axes` (an ellipsoid; (1,1,1) = unit sphere).
TriangleMesh make_ellipsoid(const Vec3& semi_axes, int level);

}  // namespace dem::geometry
