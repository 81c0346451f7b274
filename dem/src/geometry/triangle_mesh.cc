#include "dem/geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "dem/core/error.h"

namespace dem::geometry {

real TriangleMesh::volume() const {
  // V = 1/6 sum a . (b x c) over triangles (a, b, c) (divergence theorem).
  real v = 0;
  for (const auto& t : triangles)
    v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v / 6;
}

real TriangleMesh::area() const {
  real a = 0;
  for (const auto& t : triangles)
    a += (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return a / 2;
}

Vec3 TriangleMesh::centroid() const {
  // Each signed tetrahedron (0, a, b, c) has volume a.(b x c)/6 and centroid (a + b + c)/4.
  real v = 0;
  Vec3 m = Vec3::Zero();
  for (const auto& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    const real w = a.dot(b.cross(c)) / 6;
    v += w;
    m += w * (a + b + c) / 4;
  }
  return m / v;
}

real wadell_sphericity(real volume, real area) {
  return std::cbrt(pi) * std::pow(6 * volume, two_thirds) / area;
}

real TriangleMesh::sphericity() const { return wadell_sphericity(volume(), area()); }

real TriangleMesh::equivalent_diameter() const { return std::cbrt(6 * volume() / pi); }

bool TriangleMesh::is_closed() const {
  std::map<std::pair<index_t, index_t>, int> directed;
  for (const auto& t : triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    for (int k = 0; k < 3; ++k) {
      const index_t a = t[k], b = t[(k + 1) % 3];
      if (a >= vertices.size() || b >= vertices.size()) return false;
      if (++directed[{a, b}] > 1) return false;
    }
  }
  for (const auto& [edge, n] : directed)
    if (!directed.count({edge.second, edge.first})) return false;
  return !triangles.empty();
}

void TriangleMesh::translate(const Vec3& shift) {
  for (auto& v : vertices) v += shift;
}

void TriangleMesh::scale(real factor) {
  for (auto& v : vertices) v *= factor;
}

void TriangleMesh::orient_outward() {
  if (volume() < 0)
    for (auto& t : triangles) std::swap(t[1], t[2]);
}

Vec3 TriangleMesh::lower_corner() const {
  Vec3 lo = Vec3::Constant(1e300);
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Vec3 TriangleMesh::upper_corner() const {
  Vec3 hi = Vec3::Constant(-1e300);
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

TriangleMesh make_box(const Vec3& size) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back((k & 1) * size.x(), ((k >> 1) & 1) * size.y(), ((k >> 2) & 1) * size.z());
  // Two triangles per face, outward normals.
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriangleMesh make_ellipsoid(const Vec3& semi_axes, int level) {
  if (level < 0 || level > 7) throw InputError(cat("subdivision level ", level, " not in [0, 7]"));
  TriangleMesh m;
  const real phi = (1 + std::sqrt(5.0)) / 2;
  for (const Vec3& v : {Vec3(-1, phi, 0), Vec3(1, phi, 0), Vec3(-1, -phi, 0), Vec3(1, -phi, 0),
                        Vec3(0, -1, phi), Vec3(0, 1, phi), Vec3(0, -1, -phi), Vec3(0, 1, -phi),
                        Vec3(phi, 0, -1), Vec3(phi, 0, 1), Vec3(-phi, 0, -1), Vec3(-phi, 0, 1)})
    m.vertices.push_back(v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<index_t, index_t>, index_t> midpoint;
    auto mid = [&](index_t a, index_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return midpoint[key] = index_t(m.vertices.size() - 1);
    };
    std::vector<std::array<index_t, 3>> finer;
    for (const auto& t : m.triangles) {
      const index_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    m.triangles = std::move(finer);
  }
  for (auto& v : m.vertices) v = v.cwiseProduct(semi_axes);
  m.orient_outward();
  return m;
}

}  // namespace dem::geometry
