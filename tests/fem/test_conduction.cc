// Verification of the FE conduction solver (fem/conduction) against exact solutions:
//  - a uniform slab and a two-layer series slab, whose FE solutions are exact (phi is piecewise
//    linear in z and the layer interface is a mesh face), so only solver round-off remains;
//  - a manufactured smooth solution, whose L2 error must fall like h^{p+1} for Q_p elements
//    (Ciarlet, The Finite Element Method for Elliptic Problems, 1978, Thm. 3.2.5).
// deal.II's p4est/Trilinos back ends need MPI, which a global test environment starts.
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "fem/conduction/conduction_solver.h"
#include "fem/conduction/layered_conductivity.h"
#include "fem/conduction/voxel_conductivity.h"

#include "../mpi_test_environment.h"

namespace {

using dealii::Point;
using namespace fem::conduction;

[[maybe_unused]] ::testing::Environment* const mpi_environment =
    anode_test::add_mpi_environment("fem_tests");

double relative_error(double value, double exact) { return std::abs(value - exact) / std::abs(exact); }

// @sect3{Uniform slab}
// phi = V z / Lz, I = sigma V A / Lz: sigma_eff = sigma and rho_4probe = 1 / sigma.
TEST(VerificationConduction, UniformSlabGivesSigmaAndFourProbeResistivity) {
  constexpr double sigma = 50.0;  // [S/m]
  for (unsigned int degree : {1u, 2u}) {
    ConductionParameters p;
    p.box_size = Point<3>(0.02, 0.01, 0.03);
    p.n_cells = {{4, 2, 6}};
    p.degree = degree;
    p.voltage = 2.0;
    const dealii::Functions::ConstantFunction<3> conductivity(sigma);
    ConductionSolver solver(MPI_COMM_WORLD, p, conductivity);
    const ConductionResults r = solver.run().back();
    std::cout << std::setprecision(16) << "Q" << degree << " uniform slab: sigma_eff = "
              << r.effective_conductivity << " S/m, rho_4probe = " << r.four_probe_resistivity
              << " Ohm m (1/sigma = " << 1 / sigma << "), I = " << r.current
              << " A, I_flux = " << r.current_flux << " A, I_ground = " << r.current_ground
              << " A\n";
    EXPECT_LT(relative_error(r.effective_conductivity, sigma), 1e-10);
    EXPECT_LT(relative_error(r.four_probe_resistivity, 1 / sigma), 1e-10);
    EXPECT_LT(relative_error(r.current_ground, r.current), 1e-10);
    EXPECT_LT(relative_error(r.current_flux, r.current), 1e-9);  // exact for linear phi
    EXPECT_NEAR(r.probe_potential_1, 0.25 * p.voltage, 1e-10);
    EXPECT_NEAR(r.probe_potential_2, 0.75 * p.voltage, 1e-10);
  }
}

// @sect3{Two layers in series}
// sigma_eff = Lz / (t1/sigma1 + t2/sigma2) = 2 sigma1 sigma2 / (sigma1 + sigma2) for t1 = t2.
// Both probe planes in the lower layer read rho = 1/sigma1.
TEST(VerificationConduction, TwoLayerSeriesSlabGivesHarmonicMean) {
  constexpr double sigma1 = 1.0, sigma2 = 10.0;  // [S/m]
  const double harmonic = 2 * sigma1 * sigma2 / (sigma1 + sigma2);
  ConductionParameters p;
  p.box_size = Point<3>(1.0, 1.0, 1.0);
  p.n_cells = {{3, 3, 8}};
  p.probe_z1 = 0.125;
  p.probe_z2 = 0.375;
  const LayeredConductivity conductivity({0.5}, {sigma1, sigma2});
  EXPECT_NEAR(series_effective_conductivity({0.5}, {sigma1, sigma2}, 1.0), harmonic, 1e-15);
  for (unsigned int degree : {1u, 2u}) {
    p.degree = degree;
    ConductionSolver solver(MPI_COMM_WORLD, p, conductivity);
    const ConductionResults r = solver.run().back();
    std::cout << std::setprecision(16) << "Q" << degree << " two layers: sigma_eff = "
              << r.effective_conductivity << " S/m (harmonic mean " << harmonic
              << "), rho_4probe(lower layer) = " << r.four_probe_resistivity << " Ohm m, "
              << r.solver_iterations << " CG iterations\n";
    EXPECT_LT(relative_error(r.effective_conductivity, harmonic), 1e-8);
    EXPECT_LT(relative_error(r.four_probe_resistivity, 1 / sigma1), 1e-8);
    EXPECT_LT(relative_error(r.current_ground, r.current), 1e-8);
  }
}

// The same stack as a voxel image (1 x 1 x 2 voxels), evaluated at cell centres.
TEST(VerificationConduction, VoxelImageOfTwoLayersGivesHarmonicMean) {
  ConductionParameters p;
  p.n_cells = {{2, 2, 4}};
  p.conductivity_at_cell_centres = true;
  const VoxelConductivity image(Point<3>(1, 1, 1), {{1, 1, 2}}, {1.0, 10.0});
  ConductionSolver solver(MPI_COMM_WORLD, p, image);
  const ConductionResults r = solver.run().back();
  EXPECT_LT(relative_error(r.effective_conductivity, 20.0 / 11.0), 1e-8);
}

// Adaptive cycles create hanging nodes; phi stays exactly representable, so sigma_eff and
// charge conservation must stay exact on the adapted meshes.
TEST(VerificationConduction, AdaptiveCyclesKeepTheSeriesResult) {
  ConductionParameters p;
  p.n_cells = {{2, 2, 4}};
  p.n_adaptive_cycles = 2;
  const LayeredConductivity conductivity({0.5}, {1.0, 10.0});
  ConductionSolver solver(MPI_COMM_WORLD, p, conductivity);
  const std::vector<ConductionResults> cycles = solver.run();
  ASSERT_EQ(cycles.size(), 3u);
  EXPECT_GT(cycles.back().n_active_cells, cycles.front().n_active_cells);
  for (const ConductionResults& r : cycles) {
    EXPECT_LT(relative_error(r.effective_conductivity, 20.0 / 11.0), 1e-8) << "cycle " << r.cycle;
    EXPECT_LT(relative_error(r.current_ground, r.current), 1e-8) << "cycle " << r.cycle;
  }
  // One directory for all ranks (named by rank 0's process id), removed by rank 0 when the test
  // ends, also after a failure (an exception from write_output).
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  long pid = long(::getpid());
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  struct RemovedByRoot {
    std::filesystem::path path;
    bool root;
    ~RemovedByRoot() {
      std::error_code ec;
      if (root) std::filesystem::remove_all(path, ec);
    }
  } const scratch{std::filesystem::temp_directory_path() / ("anode_fem_tests_output_" + std::to_string(pid)), root};
  const std::filesystem::path& directory = scratch.path;
  std::filesystem::create_directories(directory);
  const std::string record = solver.write_output(directory.string(), "conduction", 7);
  EXPECT_EQ(record, "conduction_007.pvtu");
  MPI_Barrier(MPI_COMM_WORLD);  // rank 0 writes the record; every rank writes its .vtu
  if (root) {
    EXPECT_TRUE(std::filesystem::exists(directory / record));
    EXPECT_TRUE(std::filesystem::exists(directory / "conduction_007.0.vtu"));
  }
}

// @sect3{Manufactured solution}
// u = sin(pi x) sin(pi y) sin(pi z) + z on the unit cube, sigma = 1 + x, and
// f = -div(sigma grad u) = 3 pi^2 (1 + x) s - pi cos(pi x) sin(pi y) sin(pi z),
// s = sin(pi x) sin(pi y) sin(pi z); Dirichlet data u on all six faces.
class ManufacturedPotential : public dealii::Function<3> {
 public:
  double value(const Point<3>& p, const unsigned int = 0) const override {
    using dealii::numbers::PI;
    return std::sin(PI * p[0]) * std::sin(PI * p[1]) * std::sin(PI * p[2]) + p[2];
  }
};
class ManufacturedConductivity : public dealii::Function<3> {
 public:
  double value(const Point<3>& p, const unsigned int = 0) const override { return 1 + p[0]; }
};
class ManufacturedSource : public dealii::Function<3> {
 public:
  double value(const Point<3>& p, const unsigned int = 0) const override {
    using dealii::numbers::PI;
    const double sy = std::sin(PI * p[1]), sz = std::sin(PI * p[2]);
    const double s = std::sin(PI * p[0]) * sy * sz;
    return 3 * PI * PI * (1 + p[0]) * s - PI * std::cos(PI * p[0]) * sy * sz;
  }
};

std::vector<double> manufactured_errors(unsigned int degree, const std::vector<unsigned int>& meshes) {
  const ManufacturedPotential exact;
  const ManufacturedConductivity conductivity;
  const ManufacturedSource source;
  std::map<dealii::types::boundary_id, const dealii::Function<3>*> dirichlet;
  for (dealii::types::boundary_id b = 0; b < 6; ++b) dirichlet[b] = &exact;
  std::vector<double> errors;
  for (unsigned int n : meshes) {
    ConductionParameters p;
    p.n_cells = {{n, n, n}};
    p.degree = degree;
    ConductionSolver solver(MPI_COMM_WORLD, p, conductivity);
    solver.set_right_hand_side(source);
    solver.set_dirichlet_boundaries(dirichlet);
    solver.run();
    errors.push_back(solver.l2_error(exact));
  }
  return errors;
}

void check_order(unsigned int degree, double expected, double tolerance) {
  const std::vector<unsigned int> meshes = {4, 8, 16};
  const std::vector<double> errors = manufactured_errors(degree, meshes);
  std::cout << "Q" << degree << " manufactured solution, L2 error:\n";
  double order = 0;
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    std::cout << std::scientific << std::setprecision(4) << "  h = 1/" << meshes[k] << ": "
              << errors[k];
    if (k > 0) {
      order = std::log2(errors[k - 1] / errors[k]);
      std::cout << std::fixed << std::setprecision(3) << "  order " << order;
    }
    std::cout << '\n';
  }
  EXPECT_NEAR(order, expected, tolerance);  // on the finest pair
  EXPECT_LT(errors.back(), errors.front());
}

TEST(VerificationConduction, ManufacturedSolutionConvergesAtOrderTwoForQ1) { check_order(1, 2.0, 0.2); }
TEST(VerificationConduction, ManufacturedSolutionConvergesAtOrderThreeForQ2) { check_order(2, 3.0, 0.3); }

// @sect3{Input checks and the voxel lookup}
TEST(UnitConduction, BadInputThrows) {
  const dealii::Functions::ConstantFunction<3> one(1.0);
  ConductionParameters p;
  p.degree = 0;
  EXPECT_THROW(ConductionSolver(MPI_COMM_WORLD, p, one), dealii::ExceptionBase);
  p.degree = 1;
  p.box_size = Point<3>(1, -1, 1);
  EXPECT_THROW(ConductionSolver(MPI_COMM_WORLD, p, one), dealii::ExceptionBase);
  p.box_size = Point<3>(1, 1, 1);
  p.probe_z1 = 0.8;
  p.probe_z2 = 0.2;
  EXPECT_THROW(ConductionSolver(MPI_COMM_WORLD, p, one), dealii::ExceptionBase);
  p.probe_z1 = p.probe_z2 = -1;
  const dealii::Functions::ConstantFunction<3> negative(-2.0);
  ConductionSolver solver(MPI_COMM_WORLD, p, negative);
  EXPECT_THROW(solver.run(), dealii::ExceptionBase);
  EXPECT_THROW(LayeredConductivity({0.5}, {1.0, 0.0}), dealii::ExceptionBase);
  EXPECT_THROW(VoxelConductivity(Point<3>(1, 1, 1), {{2, 1, 1}}, {1.0}), dealii::ExceptionBase);
}

TEST(UnitVoxelConductivity, LooksUpTheVoxelHoldingThePoint) {
  // 2 x 1 x 3 voxels over a 2 x 1 x 3 m box; value = 1 + i + 2 k.
  const VoxelConductivity image(Point<3>(2, 1, 3), {{2, 1, 3}}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(image.value(Point<3>(0.5, 0.5, 0.5)), 1);
  EXPECT_EQ(image.value(Point<3>(1.5, 0.5, 0.5)), 2);
  EXPECT_EQ(image.value(Point<3>(1.5, 0.5, 2.5)), 6);
  EXPECT_EQ(image.value(Point<3>(1.0, 0.5, 1.0)), 4);   // faces belong to the voxel above
  EXPECT_EQ(image.value(Point<3>(2.0, 1.0, 3.0)), 6);   // the far corner clamps inside
  EXPECT_EQ(image.value(Point<3>(-1, -1, -1)), 1);      // outside: nearest voxel
  EXPECT_EQ(image.voxel(0, 0, 2), 5);
}

}  // namespace

// @sect3{Two grains joined by a contact spot: the simple cubic array}
//
// fem::conduction::solve_sphere_contact_cell (one octant of the unit cell, disc electrode of
// radius a on the contact plane, mesh refined around the rim). Holm's asymptote: the cell
// resistance (one grain, one contact) tends to rho / (2 a), sigma_eff / sigma to a / R. The
// remainder is the grain's bulk path beta rho / R; the sweep (bench/sc_array_sweep.cc,
// docs/conduction.md 6.4) gives beta = 0.22-0.53 for a/R = 0.02-0.2, used as beta = 0.3.
#include "fem/conduction/sphere_contact_cell.h"

namespace fem::conduction {
namespace {

TEST(VerificationSphereContact, SmallContactApproachesTheHolmConstriction) {
  SphereContactCellParameters p;
  p.contact_radius = 0.02;  // R = 1
  p.rim_refinements = 11;
  p.surface_refinements = 2;
  const SphereContactCellResult r = solve_sphere_contact_cell(MPI_COMM_WORLD, p);
  // R_cell = rho/(2a) (1 + 2 beta a/R): within 3 % of Holm and above it (the bulk adds).
  EXPECT_GT(r.cell_resistance / r.holm_resistance, 1.0);
  EXPECT_LT(r.cell_resistance / r.holm_resistance, 1.03);
  EXPECT_NEAR(r.conductivity_ratio / 0.02, 1.0, 0.03);
}

TEST(VerificationSphereContact, BulkPathOfALargeContactMatchesTheNetworkTerm) {
  SphereContactCellParameters p;
  p.contact_radius = 0.2;
  p.rim_refinements = 6;
  p.surface_refinements = 2;
  const SphereContactCellResult r = solve_sphere_contact_cell(MPI_COMM_WORLD, p);
  const double beta = (r.cell_resistance - r.holm_resistance) * p.radius / p.resistivity;
  EXPECT_GT(beta, 0.15);
  EXPECT_LT(beta, 0.45);
  // The network conductance with beta = 0.3 is within 4 % of the FE cell on this coarse mesh
  // (2.9 % converged, docs/conduction.md 6.4).
  EXPECT_NEAR((r.holm_resistance + 0.3 * p.resistivity / p.radius) / r.cell_resistance, 1.0, 0.04);
}

}  // namespace
}  // namespace fem::conduction
