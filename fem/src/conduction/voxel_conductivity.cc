#include "fem/conduction/voxel_conductivity.h"

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>

namespace fem::conduction {

using dealii::ExcMessage;

VoxelConductivity::VoxelConductivity(const dealii::Point<3>& box_size,
                                     const std::array<unsigned int, 3>& n_voxels,
                                     std::vector<double> conductivity)
    : box_size_(box_size), n_voxels_(n_voxels), conductivity_(std::move(conductivity)) {
  for (unsigned int d = 0; d < 3; ++d) {
    AssertThrow(box_size_[d] > 0, ExcMessage("VoxelConductivity: box size along axis " +
                                             std::to_string(d) + " = " +
                                             std::to_string(box_size_[d]) + " m must be > 0"));
    AssertThrow(n_voxels_[d] >= 1, ExcMessage("VoxelConductivity: the number of voxels along axis " +
                                              std::to_string(d) + " must be >= 1"));
  }
  const std::size_t n = std::size_t(n_voxels_[0]) * n_voxels_[1] * n_voxels_[2];
  AssertThrow(conductivity_.size() == n,
              ExcMessage("VoxelConductivity: " + std::to_string(conductivity_.size()) +
                         " conductivity values given for " + std::to_string(n) + " voxels"));
  for (std::size_t v = 0; v < n; ++v)
    AssertThrow(conductivity_[v] > 0 && std::isfinite(conductivity_[v]),
                ExcMessage("VoxelConductivity: conductivity of voxel " + std::to_string(v) + " = " +
                           std::to_string(conductivity_[v]) + " S/m must be finite and > 0"));
}

double VoxelConductivity::voxel(unsigned int i, unsigned int j, unsigned int k) const {
  AssertIndexRange(i, n_voxels_[0]);
  AssertIndexRange(j, n_voxels_[1]);
  AssertIndexRange(k, n_voxels_[2]);
  return conductivity_[i + std::size_t(n_voxels_[0]) * (j + std::size_t(n_voxels_[1]) * k)];
}

double VoxelConductivity::value(const dealii::Point<3>& p, const unsigned int component) const {
  (void)component;
  AssertIndexRange(component, 1);
  std::array<unsigned int, 3> index;
  for (unsigned int d = 0; d < 3; ++d) {
    // Voxel d-index = floor(x_d / h_d), h_d = L_d / n_d, clamped to [0, n_d - 1].
    const double scaled = std::floor(p[d] / box_size_[d] * n_voxels_[d]);
    index[d] = static_cast<unsigned int>(std::clamp(scaled, 0.0, double(n_voxels_[d] - 1)));
  }
  return voxel(index[0], index[1], index[2]);
}

}  // namespace fem::conduction
