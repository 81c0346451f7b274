#pragma once
// STL -> sphere clump: approximates a closed surface mesh by a union of inscribed spheres, the
// open replacement for the proprietary sphere-clump generator of the thesis (ASG, 5.4.2, 9.3).
//
// Method (greedy maximal-coverage packing of inscribed spheres):
//  1. The solid is sampled by the centres of a jittered regular grid that lie inside the mesh
//     (CGAL Side_of_triangle_mesh on an AABB tree), about `volume_samples` points.
//  2. Candidate centres are a random subset of those points, each pushed away from its closest
//     surface point while its distance to the surface grows (a hill climb onto the medial
//     axis; CGAL AABB closest-point queries); its radius is that distance, the largest that
//     stays inside the mesh.
//  3. Spheres are chosen one by one, each time the candidate that covers the most sample points
//     not yet covered (lazy greedy: a candidate's gain can only shrink), until `n_spheres` are
//     chosen or, in tolerance mode, the uncovered share of the samples is <= `tolerance`.
//  4. The chosen centres climb once more with a finer step (radii only grow).
// Every sphere is inscribed, so the clump never leaves the mesh and its volume approaches the
// mesh volume from below as spheres are added (the coverage is monotone in the count).
// The report compares the exact mesh volume and sphericity with the clump's union volume
// (dem::integrate_sphere_union) and union-surface sphericity (dem::sphere_union_area).
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/geometry/triangle_mesh.h"
#include "dem/particles/clump_library.h"

namespace dem::geometry {

struct ClumpFitOptions {
  enum class Mode { count, tolerance };
  Mode mode = Mode::count;
  int n_spheres = 30;            ///< count mode: spheres per clump (thesis: ~30)
  real tolerance = 0.05;         ///< tolerance mode: allowed relative volume deficit
  int max_spheres = 400;         ///< tolerance mode: give up (and report) beyond this
  int volume_samples = 10000;    ///< interior sample points
  int candidates = 1500;         ///< candidate centres (a subset of the samples)
  std::uint64_t seed = 1;        ///< grid jitter
  int quadrature_columns = 300;  ///< union volume integration (ClumpTemplate::from_spheres)
  int area_points = 4000;        ///< per sphere, for the union surface area
};

struct ClumpFit {
  ClumpShapeRecord record;       ///< template (principal frame), volumes, sphericities
  real sample_coverage = 0;      ///< share of interior samples inside the clump
  bool tolerance_met = true;     ///< tolerance mode: false if max_spheres was not enough
  std::size_t n_spheres() const { return record.shape.members.size(); }
};

/// Fits `mesh` (closed, outward; see TriangleMesh::is_closed). Throws InputError naming `name`
/// if the mesh is open, has no volume, or the options are out of range.
ClumpFit fit_clump(const TriangleMesh& mesh, const ClumpFitOptions& options,
                   const std::string& name = "mesh");

/// The shape library at `path`: a converted clump library (a directory with clumps.csv, or a
/// clumps.csv file) is read as it is; a directory of mesh files (*.stl, *.obj, *.ply, *.off, in
/// name order) or a single mesh file is converted with `options`. `mesh_unit` converts mesh
/// coordinates to metres (1e-3 for millimetres).
ClumpLibrary load_shape_library(const std::filesystem::path& path, const ClumpFitOptions& options,
                                real mesh_unit = 1e-3);

}  // namespace dem::geometry
