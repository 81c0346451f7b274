#pragma once
// Private to dem_geometry: conversions between TriangleMesh and CGAL's Surface_mesh.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "dem/geometry/triangle_mesh.h"

namespace dem::geometry::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

inline SurfaceMesh to_surface_mesh(const TriangleMesh& mesh) {
  SurfaceMesh s;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(s.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) s.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return s;
}

inline TriangleMesh from_surface_mesh(const SurfaceMesh& s) {
  TriangleMesh m;
  std::vector<index_t> index(s.number_of_vertices() + s.number_of_removed_vertices(), 0);
  for (auto v : s.vertices()) {
    index[v.idx()] = index_t(m.vertices.size());
    const Point& p = s.point(v);
    m.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : s.faces()) {
    std::array<index_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(s.halfedge(f), s)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k == 3) m.triangles.push_back(t);
  }
  return m;
}

}  // namespace dem::geometry::detail
