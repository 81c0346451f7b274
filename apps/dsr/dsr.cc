// @sect3{anode dsr: dynamic shear rheometer in silico}
//
// A pitch disc of spheres in hcp packing between two plates; the upper plate oscillates in
// rotation (strain controlled) at each frequency of a sweep, with optional frequency
// amplification xi (thesis section 7.6). |G*| and delta come from least-squares sinusoid fits
// of the plate torque and rotation (dem/scenes/dsr.h); the lattice factor alpha =
// |G*|_DEM / |G*|_Burgers is calibrated at one frequency (the thesis calibrates its plate
// stiffness at 60 Hz) and every frequency is compared with the analytic Burger's model.
//
// Pastes (thesis section 7.7.2): `Paste/coke_wt_percent` is a list of coke contents; each
// content > 0 gets random coke clumps (the -30+50 grains of meshes/coke) in the disc, hcp
// pitch around them (the elements whose centre falls in the coke deleted, or the thesis's
// delete / shrink rule with `Paste/overlap_rule = thesis`), a consolidation, then the same
// sweep (dem/scenes/paste.h). The coke-pitch contacts are at the rigid-partner limit of
// eq 7.15 (`Paste/coke_pitch_rigid_limit`). With 0 in the list, G'/G'0 and |G*|/|G*|0 per frequency
// are written next to the Hashin-Shtrikman and Krieger-Dougherty ratios at the paste's coke
// volume fraction (models/suspension.h).
//
// @sect3{Results}
// See docs/rheology.md (section 5) for the sweep of pitch at 150 C and the effect of the time
// step and of xi, section 7 and docs/validation/rheology.md for the pastes.
#include <cctype>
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
#include "dem/particles/clump_library.h"
#include "dem/scenes/dsr.h"
#include "dem/scenes/paste.h"
#include "models/burgers.h"
#include "models/suspension.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/dsr", "Output directory (created; run.json inside).");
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
  declare_real(prm, "max_simulated_frequency_Hz", 0, 0, 1e6,
               "0: every frequency at `amplification`. > 0: the xi rule xi(f) = max(amplification, "
               "this / f), i.e. the largest xi that keeps the simulated frequency xi f at or below this "
               "(inertia error ~ rho (xi f)^2 h^2 / |G*(f)|; docs/rheology.md section 5).");
  declare_real(prm, "normal_preload_Pa", 0, 0, 1e9,
               "Normal stress the upper plate holds on the disc (servo, pressed on before the oscillation "
               "and held through it) [Pa]; 0 = no preload (plates fixed).");
  declare_int(prm, "preload_cycles", 1, 0, 100, "Simulated periods of pressing before the oscillation (preload > 0).");
  declare_real(prm, "strain_amplitude", 0.01, 1e-6, 1, "Shear strain amplitude at the rim [-].");
  declare_int(prm, "settle_cycles", 1, 0, 100, "Cycles before the fit window.");
  declare_int(prm, "fit_cycles", 1, 1, 100, "Whole cycles in the fit window.");
  declare_real(prm, "time_step_fraction", 0.2, 1e-4, 0.2, "Time step / critical step (at most 1/200 cycle).");
  prm.leave_subsection();
  prm.enter_subsection("Paste");
  declare_text(prm, "coke_wt_percent", "0",
               "Coke contents [wt %] (comma separated); 0 = pure pitch. Contents > 0 need a disc that "
               "holds the clumps (e.g. 3 mm x 1 mm for -30+50).");
  declare_text(prm, "clump_library", "meshes/coke/-30+50", "Coke clump library (directory with clumps.csv).");
  declare_real(prm, "diameter_min_mm", 0.297, 1e-4, 100, "Smallest volume-equivalent coke diameter [mm] (-30+50).");
  declare_real(prm, "diameter_max_mm", 0.595, 1e-4, 100, "Largest volume-equivalent coke diameter [mm].");
  declare_choice(prm, "overlap_rule", "centre", "centre|thesis",
                 "Lattice sites removed by the coke: centre = the elements whose centre lies inside a clump "
                 "(the others kept whole, bonded to the coke); thesis = delete above delete_overlap_mm, "
                 "shrink lighter overlaps to shrunk_radius_mm (section 7.7.2; leaves a cavity per clump).");
  declare_real(prm, "delete_overlap_mm", 0.02, 0, 10, "Thesis rule: elements overlapping a clump by more are deleted [mm].");
  declare_real(prm, "shrunk_radius_mm", 0.04, 1e-5, 10, "Thesis rule: radius of the elements with a lighter overlap [mm].");
  declare_bool(prm, "coke_pitch_rigid_limit", true,
               "Coke-pitch contacts at the rigid-partner limit 4 r_p P of eq 7.15 on average (false: the "
               "law's 4 R* P with the pitch's values).");
  declare_int(prm, "seed", 1, 0, 2147483647, "Random seed of the clump placement.");
  declare_real(prm, "consolidation_time_s", 0.02, 1e-6, 100, "Plate travel time of the consolidation [s].");
  declare_real(prm, "hold_time_s", 0.01, 0, 100, "Plate held after the travel [s].");
  declare_real(prm, "consolidation_strain", -1, -1, 0.49, "Plate travel / gap; -1 = the cavity fraction.");
  declare_real(prm, "coke_density", 2057, 1, 1e5, "Coke density [kg/m^3] (table 8.1).");
  declare_real(prm, "coke_stiffness_ratio", 100, 1e-3, 1e8, "Coke-coke / coke-plate spring / (4 R Km) [-].");
  prm.leave_subsection();
}

std::vector<double> parse_list(const std::string& text, const std::string& entry, bool allow_zero) {
  std::vector<double> values;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !(allow_zero ? v >= 0 : v > 0))
      throw dem::InputError(entry + ": '" + item + "' is not a number " + (allow_zero ? ">= 0" : "> 0"));
    values.push_back(v);
  }
  if (values.empty()) throw dem::InputError(entry + " is empty");
  return values;
}

int run(ParameterHandler& prm, const CommandContext& context) {
  // --- Read and check everything before writing anything.
  const std::filesystem::path directory = read_output_directory(prm, context);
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
  frequencies = parse_list(prm.get("frequencies_Hz"), "Test/frequencies_Hz", false);
  test.amplification = prm.get_double("amplification");
  const double amplification = test.amplification;
  const double max_simulated_frequency = prm.get_double("max_simulated_frequency_Hz");
  test.normal_preload = prm.get_double("normal_preload_Pa");
  test.preload_cycles = int(prm.get_integer("preload_cycles"));
  test.strain_amplitude = prm.get_double("strain_amplitude");
  test.settle_cycles = int(prm.get_integer("settle_cycles"));
  test.fit_cycles = int(prm.get_integer("fit_cycles"));
  test.time_step_fraction = prm.get_double("time_step_fraction");
  prm.leave_subsection();
  if (frequencies.empty()) throw dem::InputError("Test/frequencies_Hz is empty");
  const models::BurgersParameters analytic{sample.pitch.normal.maxwell_stiffness, sample.pitch.normal.maxwell_viscosity,
                                           sample.pitch.normal.kelvin_stiffness, sample.pitch.normal.kelvin_viscosity};
  analytic.validate("Pitch");

  prm.enter_subsection("Paste");
  const std::vector<double> contents = parse_list(prm.get("coke_wt_percent"), "Paste/coke_wt_percent", true);
  for (double c : contents)
    if (!(c < 60)) throw dem::InputError(dem::cat("Paste/coke_wt_percent: ", c, " must be below 60"));
  dem::PasteRecipe recipe;
  const std::filesystem::path library_path = prm.get("clump_library");
  recipe.diameter_min = 1e-3 * prm.get_double("diameter_min_mm");
  recipe.diameter_max = 1e-3 * prm.get_double("diameter_max_mm");
  recipe.overlap_rule = prm.get("overlap_rule") == "thesis" ? dem::PasteOverlapRule::thesis : dem::PasteOverlapRule::centre;
  sample.coke_pitch_rigid_limit = prm.get_bool("coke_pitch_rigid_limit");
  recipe.delete_overlap = 1e-3 * prm.get_double("delete_overlap_mm");
  recipe.shrunk_radius = 1e-3 * prm.get_double("shrunk_radius_mm");
  recipe.seed = std::uint64_t(prm.get_integer("seed"));
  recipe.consolidation_time = prm.get_double("consolidation_time_s");
  recipe.hold_time = prm.get_double("hold_time_s");
  recipe.consolidation_strain = prm.get_double("consolidation_strain");
  sample.coke_density = prm.get_double("coke_density");
  sample.coke_stiffness_ratio = prm.get_double("coke_stiffness_ratio");
  prm.leave_subsection();
  bool any_paste = false;
  for (double c : contents) any_paste |= c > 0;
  if (any_paste) recipe.shapes = dem::read_clump_library(library_path).templates();
  if (stop_for_check(context, dem::cat(contents.size(), " coke content(s) x ", frequencies.size(), " frequencies",
                                      any_paste ? dem::cat(", ", recipe.shapes.size(), " clump shapes") : "")))
    return 0;

  // --- Build every sample and run the sweeps (run_dsr checks the sample and test first);
  // results stay in memory until everything is done, so bad input or a failure writes nothing.
  struct ContentRun {
    double wt_percent = 0;
    dem::PasteReport paste;
    std::vector<dem::DsrResult> results;
  };
  std::vector<ContentRun> runs;
  dem::io::Progress progress("dsr", double(contents.size() * (frequencies.size() + 1)), context.quiet);
  for (std::size_t c = 0; c < contents.size(); ++c) {
    ContentRun run;
    run.wt_percent = contents[c];
    const double base = double(c * (frequencies.size() + 1));
    dem::DsrDisc disc;
    if (contents[c] > 0) {
      recipe.coke_mass_fraction = 0.01 * contents[c];
      disc = dem::consolidate_paste(dem::generate_paste(sample, recipe, &run.paste), sample, recipe, &run.paste);
    } else {
      disc = dem::build_pitch_disc(sample);
      run.paste.lattice_sites = disc.sphere_centres.size();
      run.paste.gap_generated = run.paste.gap_consolidated = disc.gap;
    }
    progress.update(base + 1);
    for (std::size_t k = 0; k < frequencies.size(); ++k) {
      test.frequency = frequencies[k];
      if (max_simulated_frequency > 0)
        test.amplification = std::max(amplification, max_simulated_frequency / frequencies[k]);
      run.results.push_back(
          dem::run_dsr(disc, sample, test, [&](double done) { progress.update(base + 1 + double(k) + done); }));
    }
    runs.push_back(std::move(run));
  }
  progress.finish();
  // alpha from the first frequency of pure pitch (the first 0 in the list; else the first content).
  std::size_t reference = 0;
  bool has_pitch = false;
  for (std::size_t c = 0; c < runs.size() && !has_pitch; ++c)
    if (runs[c].wt_percent == 0) {
      reference = c;
      has_pitch = true;
    }
  const double alpha = runs[reference].results.front().complex_modulus /
                       models::dynamic_response(analytic, 2 * M_PI * frequencies.front()).complex_modulus;

  dem::io::RunDirectory dir(directory, "dsr");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dem::io::CsvTable table({"coke_wt_percent", "coke_volume_fraction", "frequency_Hz", "simulated_frequency_Hz",
                           "time_step_s", "steps", "G_star_Pa", "phase_angle_deg", "G_storage_Pa", "G_loss_Pa",
                           "G_star_analytic_Pa", "phase_angle_analytic_deg", "G_star_error_after_calibration",
                           "phase_angle_error", "G_star_ratio", "G_storage_ratio", "G_loss_ratio",
                           "hashin_shtrikman_ratio", "krieger_dougherty_ratio", "amplification",
                           "normal_stress_mean_Pa", "normal_stress_rms_Pa", "test_gap_m"});
  dem::io::CsvTable pastes({"coke_wt_percent", "clumps", "lattice_sites", "deleted", "shrunk", "coke_mass_kg",
                            "pitch_mass_kg", "mass_fraction", "coke_volume_fraction", "cavity_fraction",
                            "consolidation_strain", "gap_generated_m", "gap_consolidated_m", "consolidation_steps",
                            "pitch_coke_contacts", "max_pitch_coke_overlap_m", "expelled", "wetting",
                            "coke_pitch_scale"});
  std::cout << std::setprecision(5);
  for (const auto& run : runs) {
    const auto& first = run.results.front();
    const double phi = run.paste.coke_volume_fraction;
    if (run.wt_percent == 0)
      std::cout << "anode dsr: " << first.n_spheres << " spheres, disc radius " << 1e3 * first.radius << " mm, gap "
                << 1e3 * first.gap << " mm, xi = "
                << (max_simulated_frequency > 0 ? dem::cat("max(", amplification, ", ", max_simulated_frequency, " Hz / f)")
                                                : dem::cat(amplification))
                << ", alpha = " << alpha
                << " (calibrated at " << frequencies.front() << " Hz)\n";
    else
      std::cout << "anode dsr: paste " << run.wt_percent << " wt % coke (generated " << 100 * run.paste.mass_fraction
                << " wt %, volume fraction " << phi << "): " << run.paste.clumps << " clumps, "
                << first.n_spheres << " spheres, " << run.paste.deleted << " pitch elements deleted, "
                << run.paste.shrunk << " shrunk, " << run.paste.wetting << " kept touching the coke, coke-pitch x "
                << first.coke_pitch_scale << ", consolidated by " << 100 * run.paste.consolidation_strain
                << " % to a gap of " << 1e3 * first.gap << " mm, " << run.paste.pitch_coke_contacts
                << " pitch-coke contacts, " << run.paste.expelled << " elements expelled\n";
    pastes.add_row({run.wt_percent, double(run.paste.clumps), double(run.paste.lattice_sites),
                    double(run.paste.deleted), double(run.paste.shrunk), run.paste.coke_mass, run.paste.pitch_mass,
                    run.paste.mass_fraction, phi, run.paste.cavity_fraction, run.paste.consolidation_strain,
                    run.paste.gap_generated, run.paste.gap_consolidated, double(run.paste.consolidation_steps),
                    double(run.paste.pitch_coke_contacts), run.paste.clumps ? run.paste.max_overlap_consolidated : 0.0, double(run.paste.expelled),
                    double(run.paste.wetting), first.coke_pitch_scale});
    const double hs = models::hashin_shtrikman_ratio(phi);
    const double kd = phi < 0.64 ? models::krieger_dougherty_ratio(phi) : std::nan("");
    for (std::size_t k = 0; k < run.results.size(); ++k) {
      const auto& r = run.results[k];
      const auto& r0 = runs[reference].results[k];
      const auto a = models::dynamic_response(analytic, 2 * M_PI * r.frequency);
      const double g_error = r.complex_modulus / (alpha * a.complex_modulus) - 1;
      const double d_error = r.phase_angle / a.phase_angle - 1;
      const double nan = std::nan("");
      table.add_row({run.wt_percent, phi, r.frequency, r.simulated_frequency, r.time_step, double(r.steps),
                     r.complex_modulus, r.phase_angle * 180 / M_PI, r.storage_modulus, r.loss_modulus,
                     a.complex_modulus, a.phase_angle * 180 / M_PI, g_error, d_error,
                     has_pitch ? r.complex_modulus / r0.complex_modulus : nan,
                     has_pitch ? r.storage_modulus / r0.storage_modulus : nan,
                     has_pitch ? r.loss_modulus / r0.loss_modulus : nan, hs, kd,
                     r.simulated_frequency / r.frequency, r.normal_stress_mean, r.normal_stress_rms, r.test_gap});
      std::cout << "  f = " << r.frequency << " Hz";
      if (r.simulated_frequency != r.frequency) std::cout << " (xi = " << r.simulated_frequency / r.frequency << ")";
      std::cout << ": |G*| = " << r.complex_modulus << " Pa (alpha x analytic "
                << alpha * a.complex_modulus << ", error " << 100 * g_error << " %), delta = "
                << r.phase_angle * 180 / M_PI << " deg (analytic " << a.phase_angle * 180 / M_PI << ", error "
                << 100 * d_error << " %)";
      if (test.normal_preload > 0)
        std::cout << ", normal stress " << r.normal_stress_mean << " +- " << r.normal_stress_rms << " Pa (target "
                  << test.normal_preload << "), gap " << 1e3 * r.test_gap << " mm";
      if (run.wt_percent > 0 && has_pitch)
        std::cout << ", G'/G'0 = " << r.storage_modulus / r0.storage_modulus << " (Hashin-Shtrikman " << hs
                  << ", Krieger-Dougherty " << kd << ")";
      std::cout << '\n';
    }
  }
  table.write(dir.file("dsr.csv"),
              {"anode dsr: DEM frequency sweep vs the analytic Burger's model (pitch and coke/pitch pastes)",
               "G_star_error_after_calibration = |G*| / (alpha |G*|_analytic) - 1, alpha from the first frequency of pure pitch",
               "ratios: paste / pure pitch at the same frequency; suspension laws at the coke volume fraction"});
  pastes.write(dir.file("paste.csv"), {"anode dsr: generated samples (dem/scenes/paste.h); mass fraction by hcp cells"});
  dir.record("lattice_factor_alpha", alpha);
  dir.record("spheres", runs[reference].results.front().n_spheres);
  dir.record("plate_gap_m", runs[reference].results.front().gap);
  dir.add_output("dsr.csv");
  dir.add_output("paste.csv");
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
