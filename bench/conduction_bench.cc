// Conduction benchmarks (issue 5; the lead engineer runs the timing, see bench/run_conduction_bench.sh):
//   conduction_bench network N      random-conductance 3D lattice of N^3 nodes (N = 70: ~1.0e6
//                                   contacts) between bus bars, solved with CG + incomplete Cholesky
//   mpirun -np P conduction_bench fe N   FE conduction on an N^3 Q1 mesh ((N+1)^3 unknowns;
//                                   N = 128: 2.1e6), two-phase voxel conductivity, AMG + CG
// Prints wall times of the solve phases and the peak resident memory (VmHWM) per unknown.
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "coupling/resistor_network.h"
#include "fem/conduction/conduction_solver.h"
#include "fem/conduction/voxel_conductivity.h"

namespace {
double peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb;
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, key);
  }
  return 0;
}
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string mode = argc > 1 ? argv[1] : "network";
  const int n = argc > 2 ? std::atoi(argv[2]) : (mode == "fe" ? 128 : 70);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (mode == "network") {
    auto t0 = std::chrono::steady_clock::now();
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> lg(-2, 2);
    coupling::ResistorNetwork net(std::size_t(n) * n * n + 2);
    auto id = [n](int i, int j, int k) { return std::size_t(i) + std::size_t(n) * (std::size_t(j) + std::size_t(n) * std::size_t(k)); };
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          if (i + 1 < n) net.add_edge(id(i, j, k), id(i + 1, j, k), std::pow(10.0, lg(rng)));
          if (j + 1 < n) net.add_edge(id(i, j, k), id(i, j + 1, k), std::pow(10.0, lg(rng)));
          if (k + 1 < n) net.add_edge(id(i, j, k), id(i, j, k + 1), std::pow(10.0, lg(rng)));
        }
    const std::size_t top = std::size_t(n) * n * n, bottom = top + 1;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        net.add_edge(top, id(i, j, n - 1), 1.0);
        net.add_edge(bottom, id(i, j, 0), 1.0);
      }
    net.set_electrodes({top}, {bottom});
    const double t_build = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    net.solve(1.0, coupling::ResistorNetwork::LinearSolver::conjugate_gradient, 1e-10);
    const double t_solve = seconds_since(t0);
    std::printf("network: %zu nodes, %zu contacts, build %.3f s, solve %.3f s, G = %.6g S, |I_in - I_out|/I = %.2e, peak RSS %.1f MB (%.0f B/contact)\n",
                net.n_nodes(), net.n_edges(), t_build, t_solve, net.effective_conductance(),
                std::abs(net.total_current() - net.ground_current()) / net.total_current(),
                peak_rss_bytes() / 1e6, peak_rss_bytes() / double(net.n_edges()));
    return 0;
  }
  // FE: two-phase checkerboard-like random voxel image (contrast 100) on an N^3 mesh.
  std::vector<double> sigma(std::size_t(n) * n * n);
  std::mt19937_64 rng(2);
  for (auto& s : sigma) s = rng() % 2 ? 1.0 : 0.01;
  fem::conduction::VoxelConductivity conductivity(dealii::Point<3>(1, 1, 1),
                                                  {{unsigned(n), unsigned(n), unsigned(n)}}, sigma);
  fem::conduction::ConductionParameters p;
  // Few coarse cells, refined globally to n per direction: every coarse cell is a p4est tree and
  // the coarse mesh is replicated on each rank, so n^3 coarse cells made grid creation 90 % of
  // the run (and 2 ranks slower than 1).
  unsigned coarse = unsigned(n), levels = 0;
  while (coarse % 2 == 0 && coarse > 4) {
    coarse /= 2;
    ++levels;
  }
  p.n_cells = {{coarse, coarse, coarse}};
  p.n_global_refinements = levels;
  p.conductivity_at_cell_centres = true;
  p.solver_tolerance = 1e-8;
  p.max_iterations = 10000;
  p.verbose = true;
  const auto t0 = std::chrono::steady_clock::now();
  fem::conduction::ConductionSolver solver(MPI_COMM_WORLD, p, conductivity);
  const auto r = solver.run().back();
  const double t_total = seconds_since(t0);
  solver.print_timing_summary();
  const double rss = dealii::Utilities::MPI::sum(peak_rss_bytes(), MPI_COMM_WORLD);
  if (root)
    std::printf("fe: %u ranks, %llu unknowns, %u CG iterations, total %.3f s, sigma_eff = %.6g S/m, peak RSS (sum over ranks) %.1f MB (%.0f B/unknown)\n",
                dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), (unsigned long long)r.n_dofs,
                r.solver_iterations, t_total, r.effective_conductivity, rss / 1e6, rss / double(r.n_dofs));
  return 0;
}
