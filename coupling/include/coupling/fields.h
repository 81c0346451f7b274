#pragma once
// Continuum fields of a DEM packing on a regular grid, for the conduction models:
//
// * coarse-grained solid fraction phi(x) and contact stress sigma(x) with a truncated Gaussian
//   kernel of width w (Goldhirsch, Granular Matter 12, 2010; Weinhart et al., Granular Matter
//   14, 2012), each particle's kernel renormalised on the grid so that the grid integral of
//   the solid volume equals the particles' volume (mass conservation to round-off);
// * a phase image: the solid volume fraction of every voxel, from the union of the spheres, by
//   adaptive octree sub-sampling (cells wholly inside a sphere or wholly outside all spheres
//   are exact, only cells cut by a sphere surface are subdivided), converged in the depth;
// * conductivity images and sigma(phi) laws built on them (coupling/fe_transfer.h hands them
//   to deal.II).
// docs/conduction.md section 6 gives the definitions and the tests.
#include <array>
#include <cstddef>
#include <vector>

#include "dem/core/types.h"

namespace dem {
class Simulation;
}

namespace coupling {

/// A regular grid of n[0] x n[1] x n[2] cells over the box [lower, upper]; cell (i,j,k) has
/// linear index i + n0 (j + n1 k) (x fastest, the order of fem::conduction::VoxelConductivity).
struct Grid {
  dem::Vec3 lower = dem::Vec3::Zero();
  dem::Vec3 upper = dem::Vec3::Ones();
  std::array<int, 3> n{{1, 1, 1}};

  /// Throws dem::InputError unless upper > lower and n >= 1 on every axis.
  void validate() const;
  std::size_t size() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
  double spacing(int d) const { return (upper[d] - lower[d]) / n[d]; }
  double cell_volume() const { return spacing(0) * spacing(1) * spacing(2); }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
  }
  dem::Vec3 centre(int i, int j, int k) const;
};

/// One spherical piece of solid: a free sphere, or a member sphere of a clump carrying its share
/// of the clump's volume.
struct SolidSphere {
  dem::Vec3 centre;
  double radius;
  double volume;  ///< solid volume carried by this sphere [m^3] (4/3 pi r^3 for a free sphere)
};

/// The solid spheres of the current state: free spheres with their own volume; the members of a
/// clump share the clump's solid volume m / rho (not the sum of their overlapping volumes) in
/// proportion to r^3.
std::vector<SolidSphere> solid_spheres(const dem::Simulation& sim);

struct CoarseGraining {
  double width = 1e-3;        ///< Gaussian standard deviation w [m], > 0
  double cutoff_widths = 3.0; ///< kernel truncated at cutoff_widths * w, >= 1
};

struct CoarseGrainedFields {
  Grid grid;
  std::vector<double> solid_fraction;        ///< phi per cell [-]
  /// Contact stress per cell, compression positive, components xx yy zz yz xz xy [Pa]:
  /// sigma_ab(x) = sum_c sym(f_c (x) l_c)_ab * int_0^1 W(x - (x_j + s l_c)) ds.
  std::vector<std::array<double, 6>> stress;
  double particle_volume = 0;  ///< sum of the particle volumes whose kernel reached the grid [m^3]
  double lost_volume = 0;      ///< volume of particles farther than the cutoff from the grid [m^3]
  /// sum_cells phi * cell volume [m^3]; equals particle_volume to round-off.
  double grid_volume() const;
  /// Mean of phi over the cells whose centres lie in [lower, upper] (a sub-box).
  double mean_solid_fraction(const dem::Vec3& lower, const dem::Vec3& upper) const;
  /// phi at x, trilinear between the cell centres (exact for a linear field); outside the
  /// hull of the centres (within half a cell of the grid faces, or beyond) the nearest centre
  /// plane's value is kept on that axis.
  double solid_fraction_at(const dem::Vec3& x) const;
};

/// phi at every cell centre of `target` (e.g. an FE box inside the fields' grid), by
/// CoarseGrainedFields::solid_fraction_at; x fastest, as Grid::index.
std::vector<double> sample_solid_fraction(const CoarseGrainedFields& fields, const Grid& target);

/// Solid fraction of `spheres` on `grid` (stress left zero).
/// The kernel of each sphere, W(x) ~ exp(-|x - x_p|^2 / (2 w^2)) - exp(-c^2 / 2) for
/// |x - x_p| <= c w (shifted so that it is continuous at the cutoff), is
/// sampled at the cell centres and divided by its own grid sum, so each particle deposits
/// exactly its volume. A particle whose cutoff sphere contains no cell centre deposits into
/// the nearest cell if it lies inside the grid, else it counts as lost_volume.
/// @throws dem::InputError for a bad grid or kernel
CoarseGrainedFields coarse_grain(const std::vector<SolidSphere>& spheres, const Grid& grid,
                                 const CoarseGraining& kernel);

/// Solid fraction and contact stress of a DEM state. Branch vectors join the body centres
/// (clump centroid or free sphere centre); a wall contact's branch joins the contact point to
/// the body centre. The line integral over the branch uses 8 midpoint samples, each renormalised
/// like a particle, so sum_cells sigma * cell volume = sum_c sym(f_c (x) l_c) (the virial).
CoarseGrainedFields coarse_grain(const dem::Simulation& sim, const Grid& grid,
                                 const CoarseGraining& kernel);

/// Solid volume fraction of every cell of `grid` covered by the union of the spheres.
/// Cells are split recursively into octants while they are cut by a sphere surface, down to
/// `max_depth` levels; a leaf at the last level counts as solid if its centre is inside a
/// sphere. The error of the cut cells falls like 2^-max_depth (faces) or faster.
/// @throws dem::InputError for a bad grid or max_depth > 10
std::vector<double> phase_image(const std::vector<SolidSphere>& spheres, const Grid& grid,
                                int max_depth = 4);

/// Conductivity of each voxel from its solid fraction f.
enum class VoxelMixing {
  arithmetic,  ///< sigma = f sigma_s + (1 - f) sigma_p (Wiener upper bound; layers in parallel)
  harmonic,    ///< 1/sigma = f/sigma_s + (1 - f)/sigma_p (Wiener lower bound; in series)
  threshold    ///< sigma_s if f >= 0.5 else sigma_p
};

/// @param solid_fraction voxel fractions in [0, 1]
/// @param solid_conductivity sigma_s [S/m], > 0
/// @param pore_conductivity sigma_p [S/m], > 0 (the FE solver needs sigma > 0 everywhere)
/// @throws dem::InputError for non-positive conductivities or fractions outside [0, 1]
std::vector<double> conductivity_image(const std::vector<double>& solid_fraction,
                                       double solid_conductivity, double pore_conductivity,
                                       VoxelMixing mixing = VoxelMixing::arithmetic);

/// Constitutive law of the continuum model, the conductivity of a bed of solid fraction phi:
/// a percolation power law (Kirkpatrick, Rev. Mod. Phys. 45, 1973; McLachlan et al., J. Am.
/// Ceram. Soc. 73, 1990)
///
///   sigma(phi) = sigma_0 ((phi - phi_c) / (phi_ref - phi_c))^t   for phi > phi_c,
///
/// floored at `floor_conductivity` (the solver needs sigma > 0). sigma_0 is the bed conductivity
/// at phi_ref (in the study: the network result of the same bed), so the law only carries the
/// density dependence.
struct DensityConductivityLaw {
  double reference_conductivity = 1.0;  ///< sigma_0 at phi_ref [S/m]
  double reference_fraction = 0.6;      ///< phi_ref [-]
  double critical_fraction = 0.3;       ///< phi_c [-], < phi_ref
  double exponent = 2.0;                ///< t [-], 3D percolation ~2.0
  double floor_conductivity = 1e-9;     ///< [S/m], > 0
  void validate() const;
  double operator()(double phi) const;
};

}  // namespace coupling
