// Verification driver (not a unit test: minutes, not seconds): the simple cubic array of grains
// with contact radius a, FE unit cell vs the Holm asymptote and the contact network, for a/R
// from 0.02 to 0.2, with mesh refinement levels to show convergence. Results: docs/conduction.md.
//   SWEEP_BASE=4 SWEEP_SURFACE=2 build/bench/sc_array_sweep [rim_levels...]
#include <deal.II/base/mpi.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fem/conduction/sphere_contact_cell.h"

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<unsigned> levels;
  for (int k = 1; k < argc; ++k) levels.push_back(unsigned(std::atoi(argv[k])));
  if (levels.empty()) levels = {6, 7, 8, 9};
  // Environment: SWEEP_BASE (coarse cells per axis, 4), SWEEP_SURFACE (levels on the grain
  // surface, 2), SWEEP_DEGREE (1), SWEEP_RATIOS ("0.02,0.05,0.1,0.2").
  auto env = [](const char* name, unsigned fallback) {
    const char* v = std::getenv(name);
    return v ? unsigned(std::atoi(v)) : fallback;
  };
  const unsigned base = env("SWEEP_BASE", 4), surface = env("SWEEP_SURFACE", 2), degree = env("SWEEP_DEGREE", 1);
  std::vector<double> ratios = {0.02, 0.05, 0.1, 0.2};
  if (const char* v = std::getenv("SWEEP_RATIOS")) {
    ratios.clear();
    for (const char* c = v; *c;) {
      char* end;
      ratios.push_back(std::strtod(c, &end));
      c = *end ? end + 1 : end;
    }
  }
  std::printf("a_over_R,rim_levels,cells,dofs,R_cell_over_holm,sigma_ratio,sigma_ratio_over_a_over_R,bulk_beta\n");
  for (const double ar : ratios)
    for (const unsigned l : levels) {
      fem::conduction::SphereContactCellParameters p;
      p.contact_radius = ar;
      p.rim_refinements = l;
      p.surface_refinements = surface;
      p.base_cells = base;
      p.degree = degree;
      const auto r = fem::conduction::solve_sphere_contact_cell(MPI_COMM_WORLD, p);
      // bulk term: R_cell = rho/(2a) + beta rho / R  ->  beta = (R_cell - rho/(2a)) R / rho
      std::printf("%g,%u,%lu,%lu,%.6f,%.6f,%.6f,%.5f\n", ar, l, r.n_cells, r.n_dofs,
                  r.cell_resistance / r.holm_resistance, r.conductivity_ratio, r.conductivity_ratio / ar,
                  r.cell_resistance - r.holm_resistance);
      std::fflush(stdout);
    }
}
