#pragma once
// @sect3{The unit cell of a simple cubic array of grains with contact spots of radius a}
//
// Spheres of radius R on a simple cubic lattice, flattened against each other so that every
// contact is a disc of radius a: the lattice spacing is 2h with h = sqrt(R^2 - a^2). With the
// field along z, symmetry makes the planes x = 0, y = 0 (through the grain centre) and the
// lateral contact planes insulating, and the midplane z = 0 of the grain an equipotential. The
// solver takes one octant [0, h]^3 of the cell: grain = {|x| < R}, conductivity 1/rho inside and
// pore_ratio/rho outside; electrode phi = V on the contact disc {z = h, r < a} (the rest of the
// face insulated), phi = 0 on the grain's midplane section {z = 0, r < R}. The mesh is refined
// geometrically around the disc rim, where the current density is singular, and along the grain
// surface. The full cell (one grain, one contact) then has R_cell = R_octant / 2 and the array
// sigma_eff = 1 / (2 h R_cell). Holm's asymptote for a << R: R_cell -> rho / (2 a), so
// sigma_eff / sigma -> a / h -> a / R.
#include <deal.II/base/mpi.h>

namespace fem::conduction {

struct SphereContactCellParameters {
  double radius = 1.0;            ///< R [m]
  double contact_radius = 0.1;    ///< a [m], 0 < a < R
  double resistivity = 1.0;       ///< rho of the grain [Ohm m]
  double pore_ratio = 1e-8;       ///< sigma_pore / sigma_grain (> 0: the solver needs sigma > 0)
  unsigned int base_cells = 4;    ///< coarse cells per axis of the octant
  unsigned int rim_refinements = 5;      ///< levels of refinement around the contact rim
  unsigned int surface_refinements = 1;  ///< levels of refinement along the grain surface
  unsigned int degree = 1;
  bool verbose = false;
};

struct SphereContactCellResult {
  double cell_resistance = 0;       ///< R_cell: one grain and one contact [Ohm]
  double holm_resistance = 0;       ///< rho / (2 a) [Ohm]
  double conductivity_ratio = 0;    ///< sigma_eff / sigma of the array [-]
  unsigned long n_cells = 0, n_dofs = 0;
};

SphereContactCellResult solve_sphere_contact_cell(MPI_Comm communicator,
                                                  const SphereContactCellParameters& p);

}  // namespace fem::conduction
