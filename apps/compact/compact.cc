// @sect3{anode compact: vibro-compaction of coke with pitch or binder matrix (thesis 8.6.3)}
//
// Coke clumps (-14+28, 0.6-1.4 mm) and Burger's elements (pitch or binder matrix, R = 0.12 mm)
// at random in an 8 x 8 x 15 mm box, settled under gravity, then a servo top plate at 0.25 MPa
// and a vertical vibration of the box (60 Hz) for a whole number of cycles. Porosity = 1 -
// (coke + binder volume) / (box section x plate height), per case of Binder/cases, compared with
// the thesis's table 8.5 (compaction_porosity_ch8.csv) where it has the case. The embedded
// defaults are the thesis's sample with a 0.2 mm amplitude and a 5 s vibration (~4e6 steps:
// hours); examples/compact/vibro_compaction_reduced.prm is the reduced, documented case.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "common/command.h"
#include "common/mixture_parameters.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_reader.h"
#include "dem/io/csv_writer.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/scenes/pitch_compaction.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/compact", "Output directory (created; run.json inside).");
  prm.enter_subsection("Box");
  declare_real(prm, "width_x_mm", 8, 1e-3, 1e4, "Box section, x [mm] (thesis 8).");
  declare_real(prm, "width_y_mm", 8, 1e-3, 1e4, "Box section, y [mm] (thesis 8).");
  declare_real(prm, "height_mm", 15, 1e-3, 1e4,
               "Placement height [mm] (thesis 15); raised in 10 % steps if the sample does not fit (reported).");
  prm.leave_subsection();
  declare_mixture_coke(prm, "meshes/coke/-14+30", 0.6, 1.4, 0.528);
  declare_mixture_binder(prm, 0.12, 0.09);
  prm.enter_subsection("Protocol");
  declare_real(prm, "settle_time_s", 0.05, 0, 1e3, "Gravity settling before the plate comes down [s].");
  declare_real(prm, "load_time_s", 0.02, 1e-6, 1e3, "Plate brought down and the stress held, no vibration [s].");
  declare_real(prm, "top_stress_MPa", 0.25, 1e-9, 1e3, "Servo top plate stress [MPa] (thesis 0.25).");
  declare_real(prm, "frequency_Hz", 60, 0, 1e4, "Vertical vibration of the box [Hz] (thesis 60).");
  declare_real(prm, "amplitude_mm", 0.2, 0, 100,
               "Box displacement amplitude [mm]. The thesis prints +-5 mm (72 g at 60 Hz in a 15 mm box); "
               "0.2 mm is the VBD test's amplitude (docs/rheology.md section 8).");
  declare_real(prm, "duration_s", 5, 0, 1e4, "Vibration time [s] (thesis 5), rounded to whole cycles.");
  declare_real(prm, "servo_gain_m_per_s_Pa", 0, 0, 1e3, "Servo gain; 0 = from the bed stiffness and the response time.");
  declare_real(prm, "servo_response_time_s", 2e-4, 1e-9, 1e3, "Response time of the automatic servo gain [s].");
  declare_real(prm, "max_plate_speed_m_per_s", 0.5, 1e-9, 1e3, "Largest plate speed [m/s].");
  declare_real(prm, "time_step_fraction", 0.2, 1e-4, 0.5, "Time step / critical step (per contact class).");
  declare_real(prm, "history_interval_s", 1e-3, 1e-9, 1e3, "Interval of the history rows [s].");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the grain sizes, shapes and placement.");
  prm.leave_subsection();
}

// Table 8.5 value of a case, or NaN.
double thesis_porosity(const std::string& material, double temperature) {
  const dem::io::CsvFile t(std::string(ANODE_REFERENCE_DIR) + "/compaction_porosity_ch8.csv");
  const std::string mixture = "coke+" + material;
  for (std::size_t r = 0; r < t.n_rows(); ++r)
    if (t.text(r, t.column("mixture")) == mixture && std::abs(t.number(r, t.column("temperature_C")) - temperature) < 1e-9)
      return t.number(r, t.column("porosity"));
  return std::nan("");
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const std::filesystem::path directory = read_output_directory(prm, context);
  dem::CompactionBox box;
  prm.enter_subsection("Box");
  box.width_x = 1e-3 * prm.get_double("width_x_mm");
  box.width_y = 1e-3 * prm.get_double("width_y_mm");
  box.height = 1e-3 * prm.get_double("height_mm");
  prm.leave_subsection();
  const std::vector<BinderCase> cases = read_mixture_binders(prm);  // before the (slower) clump library
  const dem::CokePhase coke = read_mixture_coke(prm);
  if (!(coke.mass > 0)) throw dem::InputError("Coke/mass_g must be > 0");
  for (const auto& c : cases)
    if (!(c.phase.mass > 0)) throw dem::InputError("Binder/mass_g must be > 0");
  dem::CompactionProtocol protocol;
  prm.enter_subsection("Protocol");
  protocol.settle_time = prm.get_double("settle_time_s");
  protocol.load_time = prm.get_double("load_time_s");
  protocol.top_stress = 1e6 * prm.get_double("top_stress_MPa");
  protocol.frequency = prm.get_double("frequency_Hz");
  protocol.amplitude = 1e-3 * prm.get_double("amplitude_mm");
  protocol.vibration_time = prm.get_double("duration_s");
  protocol.servo_gain = prm.get_double("servo_gain_m_per_s_Pa");
  protocol.servo_response_time = prm.get_double("servo_response_time_s");
  protocol.max_plate_speed = prm.get_double("max_plate_speed_m_per_s");
  protocol.time_step_fraction = prm.get_double("time_step_fraction");
  protocol.record_interval = prm.get_double("history_interval_s");
  protocol.seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  if (stop_for_check(context, dem::cat(cases.size(), " binder case(s), coke ", 1e3 * coke.mass, " g of ", coke.shapes.size(), " shapes")))
    return 0;

  dem::io::RunDirectory dir(directory, "compact");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(protocol.seed);
  dem::io::CsvTable summary({"material", "temperature_C", "clumps", "coke_spheres", "binder_elements", "coke_mass_g",
                             "binder_mass_g", "placement_height_mm", "settled_height_mm", "plate_height_mm",
                             "porosity", "porosity_last_cycle", "porosity_before_vibration", "thesis_porosity",
                             "stress_mean_MPa", "stress_rms_MPa", "vibration_s", "time_step_s", "critical_step_s",
                             "steps", "density_scale", "outside", "wall_time_s"});
  std::vector<std::string> names;
  std::cout << std::setprecision(4);
  dem::io::Progress progress("compact", double(cases.size()), context.quiet);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const BinderCase& c = cases[k];
    const auto start = std::chrono::steady_clock::now();
    const dem::CompactionResult r = dem::run_vibro_compaction(
        box, coke, c.phase, protocol, [&](double f) { progress.update(double(k) + f, c.material); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double thesis = thesis_porosity(c.material, c.temperature_C);
    summary.add_row({c.material}, {c.temperature_C, double(r.clumps), double(r.coke_spheres), double(r.binder_elements),
                     r.coke_mass * 1e3, r.binder_mass * 1e3, r.placement_height * 1e3, r.settled_height * 1e3,
                     r.plate_height * 1e3, r.porosity, r.porosity_last_cycle, r.porosity_before_vibration, thesis,
                     r.stress_mean * 1e-6, r.stress_rms * 1e-6, r.vibration_time, r.time_step, r.critical_time_step,
                     double(r.steps), c.phase.density_scale, double(r.outside), wall});
    names.push_back(c.material);
    const std::string stem = "history_" + c.material + "_" + std::to_string(int(std::lround(c.temperature_C))) + ".csv";
    dem::io::CsvTable history({"time_s", "phase", "plate_height_mm", "stress_MPa", "porosity", "kinetic_energy_J"});
    for (const auto& h : r.history)
      history.add_row({h.time, h.phase, h.plate_height * 1e3, h.stress * 1e-6, h.porosity, h.kinetic_energy});
    history.write(dir.file(stem), {"anode compact: " + c.material + ", phase 0 settle, 1 load, 2 vibrate"});
    dir.add_output(stem);
    progress.finish();
    std::cout << "anode compact: coke + " << c.material << " at " << c.temperature_C << " C: " << r.clumps
              << " grains (" << r.coke_mass * 1e3 << " g), " << r.binder_elements << " elements ("
              << r.binder_mass * 1e3 << " g), " << r.vibration_time * protocol.frequency << " cycles, "
              << r.steps << " steps of " << r.time_step << " s\n  porosity " << r.porosity << " (last cycle "
              << r.porosity_last_cycle << ", before vibration " << r.porosity_before_vibration << "; thesis "
              << thesis << "), plate at " << r.plate_height * 1e3 << " mm, stress " << r.stress_mean * 1e-6
              << " +- " << r.stress_rms * 1e-6 << " MPa, " << r.outside << " bodies outside, " << std::setprecision(3)
              << wall << " s wall\n"
              << std::setprecision(4);
  }
  std::string header = "anode compact: porosity = 1 - (coke + binder volume) / (box section x plate height); cases:";
  for (const auto& n : names) header += " " + n;
  summary.write(dir.file("summary.csv"), {header});
  dir.add_output("summary.csv");
  dir.finish();
  std::cout << "  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command compact_command() {
  return {"compact", "vibro-compaction of coke with pitch or binder matrix (thesis 8.6.3)",
          "Coke clumps and Burger's elements (pitch or binder matrix, table 8.4) at random in a box, settled "
          "under gravity, then a servo top plate at the target stress while the box vibrates vertically; "
          "porosity = 1 - solid volume / (section x plate height) per Binder/cases, against table 8.5. Writes "
          "summary.csv, history_<case>.csv and run.json.",
          declare, run};
}

}  // namespace anode
