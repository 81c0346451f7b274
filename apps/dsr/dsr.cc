// @sect3{anode dsr: dynamic shear rheometer in silico}
//
// A pitch disc of spheres in hcp packing between two plates; the upper plate oscillates in
// rotation (strain controlled) at each frequency of a sweep, with optional frequency
// amplification xi (thesis section 7.6). |G*| and delta come from least-squares sinusoid fits
// of the plate torque and rotation (dem/scenes/dsr.h); the lattice factor alpha =
// |G*|_DEM / |G*|_Burgers is calibrated at one frequency (the thesis calibrates its plate
// stiffness at 60 Hz) and every frequency is compared with the analytic Burger's model.
//
// @sect3{Results}
// See docs/rheology.md (section 5) for the sweep of pitch at 150 C and the effect of the time
// step and of xi.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/scenes/dsr.h"
#include "models/burgers.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  prm.enter_subsection("Output");
  declare_text(prm, "directory", "runs/dsr", "Output directory (created; run.json inside).");
  prm.leave_subsection();
  prm.enter_subsection("Sample");
  declare_real(prm, "element_radius_mm", 0.08, 1e-4, 10, "Radius of the hcp pitch spheres [mm] (thesis 0.08).");
  declare_real(prm, "diameter_mm", 2, 1e-3, 1e3, "Disc diameter [mm] (thesis 12; small by default for speed).");
  declare_real(prm, "height_mm", 0.5, 1e-3, 1e3, "Disc thickness target [mm] (thesis 2).");
  declare_real(prm, "overlap_fraction", 0.02, 0, 0.19, "Initial overlap of neighbours / diameter [-].");
  declare_real(prm, "density", 1310, 1, 1e5, "Pitch density [kg/m^3] (table 8.2).");
  prm.leave_subsection();
  prm.enter_subsection("Pitch");
  declare_real(prm, "Km_Pa", 1231, 1e-12, 1e15, "Maxwell spring [Pa] (table 8.4, 150 C).");
  declare_real(prm, "Cm_Pa_s", 721, 1e-12, 1e15, "Maxwell dashpot [Pa.s].");
  declare_real(prm, "Kk_Pa", 24.8, 1e-12, 1e15, "Kelvin spring [Pa].");
  declare_real(prm, "Ck_Pa_s", 11.85, 1e-12, 1e15, "Kelvin dashpot [Pa.s].");
  prm.leave_subsection();
  prm.enter_subsection("Test");
  declare_text(prm, "frequencies_Hz", "60, 6, 0.6", "Sweep frequencies [Hz] (comma separated; the first calibrates alpha).");
  declare_real(prm, "amplification", 1, 1, 1e6, "Frequency amplification xi (dashpots / xi, run at xi f).");
  declare_real(prm, "strain_amplitude", 0.01, 1e-6, 1, "Shear strain amplitude at the rim [-].");
  declare_int(prm, "settle_cycles", 1, 0, 100, "Cycles before the fit window.");
  declare_int(prm, "fit_cycles", 1, 1, 100, "Whole cycles in the fit window.");
  declare_real(prm, "time_step_fraction", 0.2, 1e-4, 0.2, "Time step / critical step (at most 1/200 cycle).");
  prm.leave_subsection();
}

int run(ParameterHandler& prm, const CommandContext& context) {
  // --- Read and check everything before writing anything.
  prm.enter_subsection("Output");
  const std::filesystem::path directory =
      context.output.empty() ? std::filesystem::path(prm.get("directory")) : context.output;
  prm.leave_subsection();
  dem::DsrSample sample;
  prm.enter_subsection("Sample");
  sample.element_radius = 1e-3 * prm.get_double("element_radius_mm");
  sample.diameter = 1e-3 * prm.get_double("diameter_mm");
  sample.height = 1e-3 * prm.get_double("height_mm");
  sample.overlap_fraction = prm.get_double("overlap_fraction");
  sample.density = prm.get_double("density");
  prm.leave_subsection();
  prm.enter_subsection("Pitch");
  sample.pitch.normal = {prm.get_double("Km_Pa"), prm.get_double("Cm_Pa_s"), prm.get_double("Kk_Pa"),
                         prm.get_double("Ck_Pa_s")};
  sample.pitch.tangential = sample.pitch.normal;  // the thesis uses the same values (section 7.6)
  prm.leave_subsection();
  dem::DsrTest test;
  std::vector<double> frequencies;
  prm.enter_subsection("Test");
  {
    std::stringstream list(prm.get("frequencies_Hz"));
    for (std::string item; std::getline(list, item, ',');) {
      std::size_t used = 0;
      double f = 0;
      try {
        f = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || !(f > 0))
        throw dem::InputError("Test/frequencies_Hz: '" + item + "' is not a frequency > 0");
      frequencies.push_back(f);
    }
  }
  test.amplification = prm.get_double("amplification");
  test.strain_amplitude = prm.get_double("strain_amplitude");
  test.settle_cycles = int(prm.get_integer("settle_cycles"));
  test.fit_cycles = int(prm.get_integer("fit_cycles"));
  test.time_step_fraction = prm.get_double("time_step_fraction");
  prm.leave_subsection();
  if (frequencies.empty()) throw dem::InputError("Test/frequencies_Hz is empty");
  if (directory.empty()) throw dem::InputError("Output/directory is empty");
  const models::BurgersParameters analytic{sample.pitch.normal.maxwell_stiffness, sample.pitch.normal.maxwell_viscosity,
                                           sample.pitch.normal.kelvin_stiffness, sample.pitch.normal.kelvin_viscosity};
  analytic.validate("Pitch");

  // --- Run the sweep (run_dsr checks the sample and test first); results stay in memory until
  // the sweep is complete, so bad input or a failure writes nothing.
  std::vector<dem::DsrResult> results;
  dem::io::Progress progress("dsr", double(frequencies.size()), context.quiet);
  for (std::size_t k = 0; k < frequencies.size(); ++k) {
    test.frequency = frequencies[k];
    results.push_back(dem::run_dsr(sample, test, [&](double done) { progress.update(double(k) + done); }));
  }
  progress.finish();
  const double alpha = results.front().complex_modulus /
                       models::dynamic_response(analytic, 2 * M_PI * frequencies.front()).complex_modulus;

  dem::io::RunDirectory dir(directory, "dsr");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dem::io::CsvTable table({"frequency_Hz", "simulated_frequency_Hz", "time_step_s", "steps", "G_star_Pa",
                           "phase_angle_deg", "G_storage_Pa", "G_loss_Pa", "G_star_analytic_Pa",
                           "phase_angle_analytic_deg", "G_star_error_after_calibration", "phase_angle_error"});
  std::cout << std::setprecision(5) << "anode dsr: " << results.front().n_spheres << " spheres, disc radius "
            << 1e3 * results.front().radius << " mm, gap " << 1e3 * results.front().gap << " mm, xi = "
            << test.amplification << ", alpha = " << alpha << " (calibrated at " << frequencies.front() << " Hz)\n";
  for (const auto& r : results) {
    const auto a = models::dynamic_response(analytic, 2 * M_PI * r.frequency);
    const double g_error = r.complex_modulus / (alpha * a.complex_modulus) - 1;
    const double d_error = r.phase_angle / a.phase_angle - 1;
    table.add_row({r.frequency, r.simulated_frequency, r.time_step, double(r.steps), r.complex_modulus,
                   r.phase_angle * 180 / M_PI, r.storage_modulus, r.loss_modulus, a.complex_modulus,
                   a.phase_angle * 180 / M_PI, g_error, d_error});
    std::cout << "  f = " << r.frequency << " Hz: |G*| = " << r.complex_modulus << " Pa (alpha x analytic "
              << alpha * a.complex_modulus << ", error " << 100 * g_error << " %), delta = "
              << r.phase_angle * 180 / M_PI << " deg (analytic " << a.phase_angle * 180 / M_PI << ", error "
              << 100 * d_error << " %)\n";
  }
  table.write(dir.file("dsr.csv"), {"anode dsr: DEM frequency sweep vs the analytic Burger's model",
                                    "G_star_error_after_calibration = |G*| / (alpha |G*|_analytic) - 1, alpha from the first frequency"});
  dir.record("lattice_factor_alpha", alpha);
  dir.record("spheres", results.front().n_spheres);
  dir.record("plate_gap_m", results.front().gap);
  dir.add_output("dsr.csv");
  dir.finish();
  std::cout << "  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command dsr_command() {
  return {"dsr", "dynamic shear rheometer in silico: hcp pitch disc, frequency sweep, G* and delta (DEM)",
          "Builds a pitch disc of spheres in hcp packing between two plates (Burger's contacts), "
          "oscillates the upper plate in rotation at each frequency of the sweep (optionally "
          "amplified by xi), fits sinusoids to torque and rotation, and writes |G*|, delta, G', G'' "
          "against the analytic Burger's model (dsr.csv, run.json). The lattice factor alpha is "
          "calibrated at the first frequency.",
          declare, run};
}

}  // namespace anode
