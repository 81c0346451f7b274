#pragma once
// Hand-over of the coupling fields to the deal.II conduction solver: a per-cell conductivity
// (fem::conduction::VoxelConductivity) from a conductivity image or from the coarse-grained
// solid fraction through a sigma(phi) law. The FE box is [0, L] with L = grid.upper - grid.lower,
// so a DEM point x maps to x - grid.lower. Give the solver n_cells = grid.n (or a multiple) and
// conductivity_at_cell_centres = true: every FE cell then takes exactly one voxel's value.
#include <deal.II/base/point.h>

#include <vector>

#include "coupling/fields.h"
#include "fem/conduction/voxel_conductivity.h"

namespace coupling {

inline dealii::Point<3> fe_box_size(const Grid& grid) {
  return dealii::Point<3>(grid.upper[0] - grid.lower[0], grid.upper[1] - grid.lower[1],
                          grid.upper[2] - grid.lower[2]);
}

/// Per-cell conductivity [S/m] of an image on `grid` (x fastest).
inline fem::conduction::VoxelConductivity voxel_conductivity(const Grid& grid,
                                                             std::vector<double> sigma) {
  return fem::conduction::VoxelConductivity(
      fe_box_size(grid), {{unsigned(grid.n[0]), unsigned(grid.n[1]), unsigned(grid.n[2])}},
      std::move(sigma));
}

/// The continuum model: sigma(phi(x)) per cell from the coarse-grained solid fraction.
inline fem::conduction::VoxelConductivity density_conductivity(const CoarseGrainedFields& fields,
                                                               const DensityConductivityLaw& law) {
  law.validate();
  std::vector<double> sigma(fields.solid_fraction.size());
  for (std::size_t c = 0; c < sigma.size(); ++c) sigma[c] = law(fields.solid_fraction[c]);
  return voxel_conductivity(fields.grid, std::move(sigma));
}

/// The continuum model on an FE box `target` (e.g. the four-probe prism inside the fields'
/// grid): sigma(phi) at each target cell centre, phi interpolated from the fields
/// (sample_solid_fraction). Passes back the sampled phi in `phi` if it is not null.
inline fem::conduction::VoxelConductivity density_conductivity(const CoarseGrainedFields& fields,
                                                               const Grid& target,
                                                               const DensityConductivityLaw& law,
                                                               std::vector<double>* phi = nullptr) {
  law.validate();
  std::vector<double> f = sample_solid_fraction(fields, target);
  std::vector<double> sigma(f.size());
  for (std::size_t c = 0; c < sigma.size(); ++c) sigma[c] = law(f[c]);
  if (phi) *phi = std::move(f);
  return voxel_conductivity(target, std::move(sigma));
}

}  // namespace coupling
