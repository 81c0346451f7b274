#pragma once
// Analyses of a packed bed (any DEM state): bed height and bulk density, solid fraction in
// horizontal layers, coordination numbers, contact density, contact radii and contacts per
// particle by class pair (thesis sections 5.6, 6.7, 9.6.2). Pure functions of the particle
// system and its contact list; the definitions are in docs/validation/packing.md, section
// "Bed analyses".
//
// Bodies: a clump is one body, a free sphere is one body. Body ids follow the VTK writer:
// clump c -> c, free sphere i -> n_clumps + (rank of i among the free spheres).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/core/types.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/particle_system.h"

namespace dem::analysis {

/// Horizontal cross-section of the container (the bed lies above floor_z).
struct BedRegion {
  enum class Shape { cylinder, box };
  Shape shape = Shape::cylinder;
  real centre_x = 0, centre_y = 0, radius = 0;        ///< cylinder [m]
  real x_min = 0, x_max = 0, y_min = 0, y_max = 0;     ///< box [m]
  real floor_z = 0;                                    ///< [m]

  static BedRegion cylinder(real diameter, real floor_z = 0, real cx = 0, real cy = 0);
  static BedRegion box(real x_min, real x_max, real y_min, real y_max, real floor_z = 0);
  real area() const;  ///< [m^2]
  bool contains(real x, real y) const;
};

/// Body id of every sphere (see the header comment) and the number of bodies.
std::vector<index_t> body_of_sphere(const ParticleSystem& system);

/// Bed height from the top surface: the cross-section is tiled with square cells of side
/// `cell_size` (aligned to x_min/y_min of the region's bounding square); a cell counts if its
/// centre lies inside the region. The surface height of a cell is the highest sphere top
/// (z + r) among the spheres whose centre lies in the cell; the bed height is the mean over the
/// occupied cells, minus floor_z. On a simple cubic lattice of n layers with a cell per column
/// it is n d exactly, and a top layer filled to a fraction f adds f d.
struct BedHeight {
  real mean_top_height = 0;  ///< mean of the cell heights (the default top plane) [m]
  real max_height = 0;       ///< highest sphere top above the floor (an upper envelope) [m]
  real min_cell_height = 0, max_cell_height = 0;  ///< spread of the cell heights [m]
  std::size_t cells = 0;     ///< occupied cells
  std::vector<real> cell_heights;  ///< height of every occupied cell, ascending [m]
  /// The p-th percentile (0 <= p <= 100) of the cell heights: linear interpolation between the
  /// order statistics at rank p/100 (cells - 1); p = 0 is the lowest cell, p = 100 the highest.
  /// 0 if no cell is occupied; throws InputError for p outside [0, 100].
  real percentile(real p) const;
};
BedHeight measure_bed_height(const ParticleSystem& system, const BedRegion& region,
                             real cell_size);

/// Which plane of the surface height map is the top of the bed (the bed height of the VBD).
/// mean: the mean cell height; it is also the volume-equivalent plane of the height map (the
/// volume of the map above it equals the empty volume below it, as a straightedge levelling the
/// surface would leave it). percentile: a low percentile of the cell heights (0 = the lowest
/// occupied cell), a plane below most of the rough top layer, so that the pockets between the
/// top grains are not counted as bed.
struct TopPlane {
  enum class Kind { mean, percentile };
  Kind kind = Kind::mean;
  real percentile = 10;  ///< with kind = percentile, 0 ... 100
  static TopPlane parse(const std::string& name, real percentile);  ///< "mean" | "percentile"
  std::string describe() const;  ///< "mean" or "percentile 10"
};
/// The height of the chosen plane above the floor [m].
real top_plane_height(const BedHeight& height, const TopPlane& plane);

/// Mass [kg] of the bodies whose centre of mass lies inside the region's cross-section
/// (grains spilled outside do not count). Real masses: the density scale is divided out.
real bed_mass(const ParticleSystem& system, const BedRegion& region);

/// Volume of the part of a sphere (centre z, radius r) between the planes z = a and z = b (a <
/// b), exact (difference of two spherical caps) [m^3].
real sphere_slab_volume(real z, real r, real a, real b);

/// Solid volume of every layer [floor + k t, floor + (k+1) t], k < n_layers. Free spheres and
/// clumps whose members do not overlap: exact sphere-slab volumes. Clumps with overlapping
/// members: the union of the members is integrated on columns x columns vertical columns over
/// the clump's horizontal bounding box (exact chords in z, midpoint rule in x-y), then scaled
/// so that the clump's total equals its union volume (mass / density), so overlaps are never
/// counted twice and a clump's volume is conserved across layers.
struct Layer {
  real z_bottom, z_top;     ///< above the floor [m]
  real solid_volume;        ///< [m^3]
  real solid_fraction;      ///< solid_volume / (area x thickness)
  real contact_density;     ///< body-body contacts with the contact point in the layer per m^3
};
std::vector<Layer> layer_solid_fraction(const ParticleSystem& system, const BedRegion& region,
                                        real thickness, int n_layers, int columns = 24);

/// Contact statistics between bodies. Several sphere-sphere contacts between the same two
/// bodies are one body contact; contacts inside a clump do not exist (not in the neighbour
/// list). `body_class[b]` (size n_bodies, values < n_classes) labels body b, e.g. its sieve
/// fraction.
struct ContactStatistics {
  std::size_t bodies = 0;
  std::size_t sphere_contacts = 0;   ///< sphere-sphere contacts between different bodies
  std::size_t body_contacts = 0;     ///< distinct touching body pairs
  std::size_t wall_contacts = 0;     ///< distinct touching (body, wall) pairs
  real mean_coordination = 0;        ///< 2 body_contacts / bodies (walls excluded)
  real mean_coordination_with_walls = 0;  ///< (2 body_contacts + wall_contacts) / bodies
  real rattler_fraction = 0;         ///< bodies with fewer than 2 contacts (walls included)
  real mean_contact_radius = 0;      ///< mean sqrt(R* delta) over sphere-sphere contacts [m]
  real contact_density = 0;          ///< body_contacts / bed volume [1/m^3]
  std::vector<int> coordination;     ///< per body, body contacts (walls excluded)
  std::vector<int> body_wall_contacts;  ///< per body
  /// per_particle[a][b]: mean number of class-b neighbours of a class-a body (row a sums to the
  /// mean coordination of class a); pair_contacts[a][b] (a <= b): body contacts of that pair.
  std::vector<std::vector<real>> per_particle;
  std::vector<std::vector<std::size_t>> pair_contacts;
  std::vector<std::size_t> class_count;
};
ContactStatistics contact_statistics(const ParticleSystem& system,
                                     const std::vector<ContactRecord>& contacts,
                                     const std::vector<int>& body_class, int n_classes,
                                     real bed_volume);

/// Everything above for one state.
struct BedReport {
  BedRegion region;
  BedHeight height;
  TopPlane top_plane;             ///< the definition used for bed_height
  real bed_height = 0;            ///< top_plane_height(height, top_plane) [m]
  real mass = 0;                  ///< [kg] (real masses)
  real bulk_density = 0;          ///< mass / (area x bed_height) [kg/m^3]
  real bulk_density_max = 0;      ///< mass / (area x max_height) [kg/m^3] (lower bound)
  std::vector<Layer> layers;
  ContactStatistics contacts;
  std::vector<std::string> class_names;
};
struct BedAnalysisSettings {
  real height_cell_size = 0;      ///< [m]; 0 = the mean body diameter (volume-equivalent)
  TopPlane top_plane;             ///< the bed height used for bulk density and contact density
  real layer_thickness = 3e-3;    ///< [m] (thesis 9.6.2: 8 layers of 3 mm)
  int n_layers = 8;
  int layer_columns = 24;
};
BedReport analyse_bed(const Simulation& sim, const BedRegion& region,
                      const std::vector<int>& body_class,
                      const std::vector<std::string>& class_names,
                      const BedAnalysisSettings& settings = {});

/// Writes bed_summary.csv, bed_layers.csv, bed_contact_classes.csv into `directory`
/// (atomically) and bed.vtu (spheres with body, class, coordination, wall contacts, layer and
/// the layer's solid fraction as point fields). Returns the file names written.
std::vector<std::string> write_bed_report(const BedReport& report, const Simulation& sim,
                                          const std::vector<int>& body_class,
                                          const std::filesystem::path& directory,
                                          const std::string& prefix = "bed");

}  // namespace dem::analysis
