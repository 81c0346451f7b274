// @sect3{anode fit-burgers: Burger's parameters from a measured frequency sweep}
//
// A researcher measures a frequency sweep on a new pitch (dynamic shear rheometer: f, G', G''
// or |G*|, delta, at one temperature) and wants the four Burger's parameters for the DEM
// contact law. This command reads the sweep CSV (format in models/sweep_csv.h), fits Km, Cm,
// Kk, Ck by least squares on the relative errors of G' and G'' (thesis eq 8.11) from the
// thesis starting point (eq 8.10), and writes the parameters with their standard errors from
// the Jacobian. A sweep that cannot determine the four parameters (missing columns, negative
// moduli, fewer than three frequencies) or a fit that does not converge stops with a message
// naming the cause, exit code 2, and no output directory.
//
// @sect3{Results}
// See docs/rheology.md (synthetic sweep of pitch at 150 C, table 8.4, recovered within its
// uncertainty) and docs/validation/rheology.md.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/run_directory.h"
#include "models/burgers_fit.h"
#include "models/sweep_csv.h"

namespace anode {

namespace {

using dealii::ParameterHandler;
constexpr double two_pi = 2.0 * M_PI;

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/fit-burgers", "Output directory (created; run.json inside).");
  prm.enter_subsection("Sweep");
  declare_text(prm, "file", "",
               "Frequency sweep CSV: columns frequency_Hz and G_storage_Pa + G_loss_Pa and/or "
               "G_star_Pa + phase_angle_deg; optional temperature_C, material ('#' lines are comments).");
  declare_text(prm, "material", "", "Fit only rows whose 'material' column equals this (empty = all rows).");
  declare_text(prm, "temperature_C", "",
               "Fit only rows at this temperature [C] (empty = all rows; they must share one temperature).");
  prm.leave_subsection();
  prm.enter_subsection("Fit");
  declare_int(prm, "max_iterations", 200, 1, 100000,
              "Ceres iterations per solve; reaching the limit is a failure (no output).");
  declare_bool(prm, "free_maxwell", true,
               "true: refine all four parameters after the Kelvin fit; false: keep Km and Cm at the "
               "thesis estimate of eq 8.10 (the thesis's procedure).");
  prm.leave_subsection();
}

int run(ParameterHandler& prm, const CommandContext& context) {
  // --- Read and fit everything first: bad input must fail before anything is written.
  const std::filesystem::path directory = read_output_directory(prm, context);
  prm.enter_subsection("Sweep");
  const std::string file = prm.get("file");
  models::SweepFilter filter;
  filter.material = prm.get("material");
  const std::string temperature_text = prm.get("temperature_C");
  prm.leave_subsection();
  if (file.empty()) throw dem::InputError("Sweep/file is empty: name the frequency sweep CSV to fit");
  if (!temperature_text.empty()) {
    std::size_t used = 0;
    try {
      filter.temperature = std::stod(temperature_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != temperature_text.size())
      throw dem::InputError("Sweep/temperature_C = '" + temperature_text + "' is not a number");
  }
  prm.enter_subsection("Fit");
  models::FitOptions options;
  options.max_iterations = int(prm.get_integer("max_iterations"));
  options.free_maxwell = prm.get_bool("free_maxwell");
  prm.leave_subsection();

  const std::vector<models::SweepRow> rows = models::read_sweep_csv(file, filter);
  const std::vector<models::SweepPoint> sweep = models::points(rows);
  models::BurgersFit fit;
  models::validate_sweep(sweep, file);
  if (stop_for_check(context, dem::cat(sweep.size(), " sweep points of ", file))) return 0;
  try {
    fit = models::fit_burgers(sweep, options);
  } catch (const dem::InputError& e) {
    throw dem::InputError(file + ": " + e.what());
  }
  const double temperature = rows.front().temperature;
  const std::string material = rows.front().material;

  // --- Write: the parameter file, the fit point by point, run.json.
  dem::io::RunDirectory dir(directory, "fit-burgers");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  const auto& p = fit.parameters;
  const auto& s = fit.standard_error;
  dem::io::CsvTable parameters({"material", "temperature_C", "Km_Pa", "Cm_Pa_s", "Kk_Pa", "Ck_Pa_s",
                                "sigma_Km_Pa", "sigma_Cm_Pa_s", "sigma_Kk_Pa", "sigma_Ck_Pa_s",
                                "objective_eq8_11", "rms_relative_error", "n_points"});
  parameters.add_row({material.empty() ? std::string("unnamed") : material},
                     {temperature, p.maxwell_stiffness, p.maxwell_viscosity, p.kelvin_stiffness,
                      p.kelvin_viscosity, s.maxwell_stiffness, s.maxwell_viscosity, s.kelvin_stiffness,
                      s.kelvin_viscosity, fit.objective, fit.rms_relative_error, double(fit.n_points)});
  parameters.write(dir.file("burgers_parameters.csv"),
                   {"anode fit-burgers: Burger's parameters (Maxwell Km, Cm in series with Kelvin Kk, Ck) fitted to " + file,
                    "least squares on relative errors of G' and G'' (thesis eq 8.11) from eq 8.10; sigma_*: one "
                    "standard error from the Jacobian (covariance s^2 (J^T J)^-1)",
                    "temperature_C is NaN where the sweep has no temperature column"});
  dem::io::CsvTable points({"frequency_Hz", "G_storage_measured_Pa", "G_loss_measured_Pa", "G_storage_fit_Pa",
                            "G_loss_fit_Pa", "G_star_fit_Pa", "phase_angle_fit_deg"});
  for (const auto& pt : sweep) {
    const auto r = models::dynamic_response(p, two_pi * pt.frequency);
    points.add_row({pt.frequency, pt.storage_modulus, pt.loss_modulus, r.storage_modulus, r.loss_modulus,
                    r.complex_modulus, r.phase_angle * 180 / M_PI});
  }
  points.write(dir.file("fit.csv"), {"anode fit-burgers: measured and fitted dynamic moduli"});
  dem::io::Json correlation = dem::io::Json::array();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) correlation.push(fit.correlation(a, b));
  dir.record("correlation_Km_Cm_Kk_Ck_row_major", correlation);
  dir.record("objective_eq8_11", fit.objective);
  dir.record("iterations", fit.iterations);
  dir.record("ceres_report", fit.report);
  dir.record("start_Km_Pa_eq8_10", fit.starting_point.maxwell_stiffness);
  dir.record("start_Cm_Pa_s_eq8_10", fit.starting_point.maxwell_viscosity);
  dir.add_output("burgers_parameters.csv");
  dir.add_output("fit.csv");
  dir.finish();

  std::cout << std::setprecision(5) << "anode fit-burgers: " << fit.n_points << " points";
  if (!std::isnan(temperature)) std::cout << " at " << temperature << " C";
  std::cout << (material.empty() ? "" : " (" + material + ")") << "\n"
            << "  Km = " << p.maxwell_stiffness << " +- " << s.maxwell_stiffness << " Pa\n"
            << "  Cm = " << p.maxwell_viscosity << " +- " << s.maxwell_viscosity << " Pa.s\n"
            << "  Kk = " << p.kelvin_stiffness << " +- " << s.kelvin_stiffness << " Pa\n"
            << "  Ck = " << p.kelvin_viscosity << " +- " << s.kelvin_viscosity << " Pa.s\n"
            << "  eq 8.11 objective " << fit.objective << ", rms relative error " << fit.rms_relative_error
            << "\n  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command fit_burgers_command() {
  return {"fit-burgers", "fit Burger's parameters Km, Cm, Kk, Ck to a frequency sweep (rheometry)",
          "Reads a dynamic-shear frequency sweep CSV (frequency_Hz with G_storage_Pa + G_loss_Pa "
          "and/or G_star_Pa + phase_angle_deg, optional temperature_C and material), fits the "
          "four-element Burger's model by least squares on relative errors of G' and G'' "
          "(thesis eq 8.11, start eq 8.10, Ceres), and writes burgers_parameters.csv (with "
          "standard errors from the Jacobian), fit.csv and run.json. Bad sweeps and fits that do "
          "not converge exit with code 2 and write nothing.",
          declare, run};
}

}  // namespace anode
