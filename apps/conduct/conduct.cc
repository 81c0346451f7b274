// @sect3{anode conduct: steady conduction through a box of (homogenised) coke bed}
//
// Solves -div(sigma grad phi) = 0 in a box [0,Lx]x[0,Ly]x[0,Lz] with electrodes phi = V on the
// top face (z = Lz) and phi = 0 on the bottom face (z = 0), insulated side faces, and reports
// the electrode current I, the effective conductivity sigma_eff = I Lz / (V A) and a virtual
// four-probe resistivity from the mean potentials on two planes (fem::conduction). The
// conductivity is uniform or a stack of equal-thickness layers along z; for both the exact
// sigma_eff is known (sigma, or the harmonic mean of the layers) and is recorded next to the
// computed one as the physics check. MPI-parallel: mpirun -np N anode conduct ...
// docs/conduction.md has the equations and an example.
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/run_directory.h"
#include "fem/conduction/conduction_solver.h"
#include "fem/conduction/layered_conductivity.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/conduct", "Output directory (created if missing); --out overrides it.");
  prm.enter_subsection("Output");
  declare_bool(prm, "write_vtu", true,
               "Write the potential, conductivity and current density (conduction_000.pvtu).");
  prm.leave_subsection();

  prm.enter_subsection("Domain");
  declare_real(prm, "length_x_mm", 10, 1e-6, 1e6, "Box side Lx [mm].");
  declare_real(prm, "length_y_mm", 10, 1e-6, 1e6, "Box side Ly [mm].");
  declare_real(prm, "length_z_mm", 20, 1e-6, 1e6, "Box height Lz, electrode to electrode [mm].");
  declare_int(prm, "cells_x", 4, 1, 10000, "Coarse cells along x.");
  declare_int(prm, "cells_y", 4, 1, 10000, "Coarse cells along y.");
  declare_int(prm, "cells_z", 8, 1, 10000, "Coarse cells along z (a multiple of the layer count "
                                           "puts the layer interfaces on cell faces).");
  prm.leave_subsection();

  prm.enter_subsection("Discretization");
  declare_int(prm, "degree", 1, 1, 2, "Polynomial degree of the FE_Q elements.");
  declare_int(prm, "global_refinements", 1, 0, 8, "Uniform refinements of the coarse mesh.");
  declare_int(prm, "adaptive_cycles", 0, 0, 20,
              "Kelly-indicator refinement cycles after the first solve.");
  declare_real(prm, "refine_fraction", 0.3, 0, 1, "Fraction of cells refined per adaptive cycle.");
  prm.leave_subsection();

  prm.enter_subsection("Conductivity");
  declare_choice(prm, "profile", "uniform", "uniform|layered",
                 "uniform: sigma everywhere; layered: equal-thickness layers stacked along z, "
                 "bottom first.");
  prm.declare_entry("conductivity_S_m", "100", dealii::Patterns::Double(),
                    "Uniform conductivity sigma [S/m], > 0.");
  prm.declare_entry("layer_conductivities_S_m", "100, 50",
                    dealii::Patterns::List(dealii::Patterns::Double(), 1, 1000, ","),
                    "Layer conductivities from bottom (z = 0) to top [S/m], each > 0.");
  prm.leave_subsection();

  prm.enter_subsection("Electrodes");
  prm.declare_entry("voltage_V", "1", dealii::Patterns::Double(),
                    "Potential of the top electrode (z = Lz); the bottom one is at 0 [V], != 0.");
  declare_real(prm, "probe_z1_fraction", 0.25, 0, 1, "Lower four-probe plane, z1 / Lz.");
  declare_real(prm, "probe_z2_fraction", 0.75, 0, 1, "Upper four-probe plane, z2 / Lz.");
  prm.leave_subsection();

  prm.enter_subsection("Solver");
  declare_real(prm, "tolerance", 1e-12, 1e-16, 0.1, "CG relative residual |r| / |b|.");
  declare_int(prm, "max_iterations", 2000, 1, 1000000, "CG iteration limit.");
  prm.leave_subsection();
}

std::vector<double> split_doubles(const std::string& text) {
  std::vector<double> values;
  for (const std::string& item : dealii::Utilities::split_string_list(text, ','))
    values.push_back(dealii::Utilities::string_to_double(item));
  return values;
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const MPI_Comm communicator = MPI_COMM_WORLD;
  const bool root = root_process();  // (MPI calls come after the --check point)

  // --- Read and check everything first: bad input must fail before anything is written.
  const std::filesystem::path directory = read_output_directory(prm, context);
  prm.enter_subsection("Output");
  const bool write_vtu = prm.get_bool("write_vtu");
  prm.leave_subsection();

  fem::conduction::ConductionParameters p;
  prm.enter_subsection("Domain");
  p.box_size = dealii::Point<3>(1e-3 * prm.get_double("length_x_mm"),
                                1e-3 * prm.get_double("length_y_mm"),
                                1e-3 * prm.get_double("length_z_mm"));
  p.n_cells = {{unsigned(prm.get_integer("cells_x")), unsigned(prm.get_integer("cells_y")),
                unsigned(prm.get_integer("cells_z"))}};
  prm.leave_subsection();
  prm.enter_subsection("Discretization");
  p.degree = unsigned(prm.get_integer("degree"));
  p.n_global_refinements = unsigned(prm.get_integer("global_refinements"));
  p.n_adaptive_cycles = unsigned(prm.get_integer("adaptive_cycles"));
  p.refine_fraction = prm.get_double("refine_fraction");
  prm.leave_subsection();

  prm.enter_subsection("Conductivity");
  const bool layered = prm.get("profile") == "layered";
  std::vector<double> sigma = layered ? split_doubles(prm.get("layer_conductivities_S_m"))
                                      : std::vector<double>{prm.get_double("conductivity_S_m")};
  prm.leave_subsection();
  const std::string sigma_name =
      layered ? "Conductivity/layer_conductivities_S_m" : "Conductivity/conductivity_S_m";
  for (std::size_t l = 0; l < sigma.size(); ++l)
    if (!(sigma[l] > 0) || !std::isfinite(sigma[l]))
      throw dem::InputError(dem::cat(sigma_name, layered ? dem::cat("[", l, "]") : "", " = ",
                                     sigma[l], " S/m must be finite and > 0"));

  prm.enter_subsection("Electrodes");
  p.voltage = prm.get_double("voltage_V");
  const double z1_fraction = prm.get_double("probe_z1_fraction");
  const double z2_fraction = prm.get_double("probe_z2_fraction");
  prm.leave_subsection();
  if (p.voltage == 0 || !std::isfinite(p.voltage))
    throw dem::InputError(dem::cat("Electrodes/voltage_V = ", p.voltage, " must be finite and != 0"));
  if (!(z1_fraction < z2_fraction))
    throw dem::InputError(dem::cat("Electrodes/probe_z1_fraction = ", z1_fraction,
                                   " must be < Electrodes/probe_z2_fraction = ", z2_fraction));
  const double height = p.box_size[2];
  p.probe_z1 = z1_fraction * height;
  p.probe_z2 = z2_fraction * height;

  prm.enter_subsection("Solver");
  p.solver_tolerance = prm.get_double("tolerance");
  p.max_iterations = unsigned(prm.get_integer("max_iterations"));
  prm.leave_subsection();
  p.verbose = !context.quiet;

  // Layer l of n covers [l Lz/n, (l+1) Lz/n).
  std::vector<double> interfaces;
  for (std::size_t l = 1; l < sigma.size(); ++l) interfaces.push_back(height * double(l) / sigma.size());
  const fem::conduction::LayeredConductivity conductivity(interfaces, sigma);
  const double exact = fem::conduction::series_effective_conductivity(interfaces, sigma, height);
  const bool interfaces_on_faces = p.n_cells[2] % sigma.size() == 0;

  if (stop_for_check(context, dem::cat(p.n_cells[0], " x ", p.n_cells[1], " x ", p.n_cells[2], " cells, ",
                                      sigma.size(), " conductivity layer(s)")))
    return 0;

  // --- Output directory (rank 0 writes run.json; every rank writes its piece of the VTU).
  std::unique_ptr<dem::io::RunDirectory> dir;
  if (root) {
    dir = std::make_unique<dem::io::RunDirectory>(directory, "conduct");
    dir->set_inputs(parameters_as_json(prm), context.parameter_file);
    dir->set_ranks(int(dealii::Utilities::MPI::n_mpi_processes(communicator)));
    dir->record("analytic_effective_conductivity_S_m", exact);
    dir->record("layer_interfaces_on_cell_faces", interfaces_on_faces);
  }
  MPI_Barrier(communicator);

  std::vector<fem::conduction::ConductionResults> cycles;
  std::string record_file;
  try {
    if (root) dir->start_phase("solve");
    fem::conduction::ConductionSolver solver(communicator, p, conductivity);
    cycles = solver.run();
    if (write_vtu) {
      if (root) dir->start_phase("output");
      record_file = solver.write_output(directory.string(), "conduction", 0);
    }
    solver.print_timing_summary();
  } catch (const std::exception& e) {
    if (root) dir->fail(e.what());
    throw;
  }

  const fem::conduction::ConductionResults& r = cycles.back();
  if (root) {
    dem::io::CsvTable summary({"cycle", "cells", "dofs", "cg_iterations", "current_A",
                               "current_flux_A", "current_ground_A", "effective_conductivity_S_m",
                               "probe_potential_1_V", "probe_potential_2_V",
                               "four_probe_resistivity_ohm_m", "analytic_effective_conductivity_S_m"});
    for (const auto& c : cycles)
      summary.add_row({double(c.cycle), double(c.n_active_cells), double(c.n_dofs),
                       double(c.solver_iterations), c.current, c.current_flux, c.current_ground,
                       c.effective_conductivity, c.probe_potential_1, c.probe_potential_2,
                       c.four_probe_resistivity, exact});
    summary.write(dir->file("summary.csv"),
                  {"anode conduct: one row per refinement cycle; current from the weak residual "
                   "(current_A) and the face flux (current_flux_A)"});
    dir->record("cells", r.n_active_cells);
    dir->record("dofs", r.n_dofs);
    dir->record("current_A", r.current);
    dir->record("current_flux_A", r.current_flux);
    dir->record("effective_conductivity_S_m", r.effective_conductivity);
    dir->record("effective_conductivity_relative_error",
                std::abs(r.effective_conductivity - exact) / exact);
    dir->record("four_probe_resistivity_ohm_m", r.four_probe_resistivity);
    dir->record("probe_z1_m", r.probe_z1);
    dir->record("probe_z2_m", r.probe_z2);
    dir->add_output("summary.csv");
    if (!record_file.empty()) dir->add_output(record_file);
    dir->finish();

    std::cout << std::setprecision(8) << "anode conduct: " << r.n_active_cells << " cells, "
              << r.n_dofs << " dofs, I = " << r.current << " A at V = " << p.voltage
              << " V\n  sigma_eff = " << r.effective_conductivity << " S/m (analytic " << exact
              << "), rho_4probe = " << r.four_probe_resistivity << " Ohm m\n  output: "
              << dir->path().string() << '\n';
  }
  return 0;
}

}  // namespace

Command conduct_command() {
  return {"conduct", "steady electrical conduction through a box, FE (MPI)",
          "Solves -div(sigma grad phi) = 0 in a box with phi = V on the top face, phi = 0 on the "
          "bottom face and insulated sides (deal.II, p4est, Trilinos AMG; run with mpirun -np N). "
          "The conductivity is uniform or layered along z. Reports the electrode current, the "
          "effective conductivity sigma_eff = I Lz / (V A) next to its analytic value, and the "
          "four-probe resistivity from two potential planes; writes summary.csv, run.json and "
          "conduction_000.pvtu.",
          declare, run};
}

}  // namespace anode
