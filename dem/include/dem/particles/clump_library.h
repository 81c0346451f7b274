#pragma once
// A library of clump shapes (e.g. the converted coke grains of meshes/coke/<fraction>/clumps.csv),
// the surface area and sphericity of a sphere union, and resizing a template to a body's volume.
//
// File format (written by `anode shapes convert`, read here without any mesh library):
//   clumps.csv  shape,name,sphere,x_m,y_m,z_m,radius_m   member spheres in the principal frame
//   shapes.csv  shape,name,...,clump_volume_m3,inertia_1_m5,inertia_2_m5,inertia_3_m5,...
//               one row per shape: mass properties per unit density and the fit report
//               (mesh and clump volume and sphericity, volume error, sphere count).
// Lengths are in metres; a unit-scaled library has volume-equivalent diameter 1 m per shape
// (the grain generator's convention) and is sized per body with scaled_to_volume().
#include <filesystem>
#include <string>
#include <vector>

#include "dem/particles/clump_template.h"

namespace dem {

/// Surface area of the union of spheres [m^2]. Each sphere's surface is sampled at
/// `points_per_sphere` points of a Fibonacci spiral (equal-area, quasi-uniform); a point counts
/// when it lies inside no other sphere, so area_i = 4 pi r_i^2 x (exposed share). The error is
/// O(1/n) on smooth caps (quasi-Monte Carlo).
real sphere_union_area(const std::vector<MemberSphere>& spheres, int points_per_sphere = 4000);

/// Wadell sphericity pi^(1/3) (6 V)^(2/3) / A of a clump (V: the template's union volume, A: its
/// union surface area).
real clump_sphericity(const ClumpTemplate& shape, int points_per_sphere = 4000);

/// The template scaled by `factor` (volume x factor^3, inertia per unit density x factor^5).
ClumpTemplate scaled(const ClumpTemplate& shape, real factor);
/// The template scaled so that its union volume is `volume` [m^3].
ClumpTemplate scaled_to_volume(const ClumpTemplate& shape, real volume);

struct ClumpShapeRecord {
  std::string name;          ///< e.g. the STL file's stem
  ClumpTemplate shape;       ///< principal frame
  real mesh_volume = 0;      ///< [m^3] of the source mesh (0 if unknown)
  real mesh_sphericity = 0;  ///< of the source mesh (0 if unknown)
  real clump_sphericity = 0;
  /// (V_clump - V_mesh) / V_mesh (negative: the spheres fill less than the mesh).
  real volume_error() const { return mesh_volume > 0 ? shape.volume / mesh_volume - 1 : 0; }
};

struct ClumpLibrary {
  std::vector<ClumpShapeRecord> shapes;
  std::vector<ClumpTemplate> templates() const;
  /// Sphericity per shape: of the clump (default) or of the source mesh.
  std::vector<real> sphericities(bool of_mesh = false) const;
};

/// Writes clumps.csv and shapes.csv into `directory` (atomically; the directory must exist).
void write_clump_library(const ClumpLibrary& library, const std::filesystem::path& directory);

/// Reads a library from a directory holding clumps.csv (and shapes.csv; without it the mass
/// properties are integrated again) or from a clumps.csv path. Throws InputError with file,
/// line and column for malformed files.
ClumpLibrary read_clump_library(const std::filesystem::path& path);

}  // namespace dem
