#pragma once
// Conductivity given on a regular voxel image of the box [0,Lx]x[0,Ly]x[0,Lz]: the value of a
// voxel applies to every point inside it (piecewise constant). Used to map a segmented CT scan
// or a rasterised DEM packing onto the finite-element mesh.
#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <array>
#include <vector>

namespace fem::conduction {

/// sigma(x) = sigma[i + nx*(j + ny*k)] with (i,j,k) the voxel that contains x.
/// Points on a voxel face belong to the voxel above (half-open voxels); points outside the box
/// are clamped to the nearest voxel. The solver evaluates it at cell centres when
/// ConductionParameters::conductivity_at_cell_centres is set, which makes each cell take the
/// value of one voxel (exact when the mesh is aligned with the voxels).
class VoxelConductivity : public dealii::Function<3> {
 public:
  /// @param box_size     (Lx, Ly, Lz) [m], all > 0
  /// @param n_voxels     (nx, ny, nz), all >= 1
  /// @param conductivity nx*ny*nz values [S/m], x fastest, all > 0 and finite
  VoxelConductivity(const dealii::Point<3>& box_size, const std::array<unsigned int, 3>& n_voxels,
                    std::vector<double> conductivity);

  /// @return sigma [S/m] at the point p [m]
  double value(const dealii::Point<3>& p, const unsigned int component = 0) const override;

  const std::array<unsigned int, 3>& n_voxels() const { return n_voxels_; }
  /// @return sigma [S/m] of voxel (i, j, k)
  double voxel(unsigned int i, unsigned int j, unsigned int k) const;

 private:
  dealii::Point<3> box_size_;
  std::array<unsigned int, 3> n_voxels_;
  std::vector<double> conductivity_;
};

}  // namespace fem::conduction
