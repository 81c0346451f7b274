// @sect3{anode penetrate: pitch penetration into a fixed layer of coke grains (thesis 8.6.3)}
//
// Thirty coke grains fixed in the middle of a 60 x 20 x 50 mm box (a density of 1e15 kg/m^3 in
// the dynamics: the test's forces move them by less than a nanometre; gravity off), a layer of
// pitch elements (R = 0.4 mm, simple cubic, 16.8 mm) under them pushed up by a servo plate at
// 80 kPa for a fixed time. Counts per case of Binder/cases: penetrated elements (centre above
// the lowest point of the grain layer), elements through the layer (centre above its highest
// point) and pitch-coke contacts (touching element-grain pairs; and element-member sphere pairs).
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "common/command.h"
#include "common/mixture_parameters.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/scenes/pitch_compaction.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/penetrate", "Output directory (created; run.json inside).");
  prm.enter_subsection("Box");
  declare_real(prm, "size_x_mm", 60, 1e-3, 1e4, "Box length [mm] (thesis 60).");
  declare_real(prm, "size_y_mm", 20, 1e-3, 1e4, "Box width [mm] (thesis 20).");
  declare_real(prm, "size_z_mm", 50, 1e-3, 1e4, "Box height, plate to lid [mm] (thesis 50).");
  declare_int(prm, "grains", 30, 1, 100000, "Fixed coke grains (thesis 30).");
  declare_real(prm, "grain_layer_centre_mm", 25, 0, 1e4, "Height of the middle of the grain slab [mm].");
  declare_real(prm, "grain_layer_thickness_mm", 8, 1e-3, 1e4, "Thickness of the slab the grains are placed in [mm].");
  declare_real(prm, "fixed_density", 1e15, 1, 1e30, "Dynamics density of the fixed grains [kg/m^3].");
  prm.leave_subsection();
  declare_mixture_coke(prm, "meshes/coke/-4+8", 2.38, 4.76, 0);
  declare_mixture_binder(prm, 0.4, 0);
  prm.enter_subsection("Pitch layer");
  declare_real(prm, "thickness_mm", 16.8, 1e-3, 1e4, "Layer thickness [mm] (thesis 16.8 = 21 layers of 0.8 mm).");
  declare_real(prm, "width_x_mm", 0, 0, 1e4, "Lattice extent along x [mm]; 0 = the box.");
  declare_real(prm, "width_y_mm", 0, 0, 1e4, "Lattice extent along y [mm]; 0 = the box.");
  declare_real(prm, "overlap_fraction", 0.02, 0, 0.19, "Neighbours overlap by this fraction of 2R (cohesive body).");
  prm.leave_subsection();
  prm.enter_subsection("Protocol");
  declare_real(prm, "stress_kPa", 80, 1e-9, 1e6, "Plate stress [kPa] (thesis 80).");
  declare_choice(prm, "push", "speed_limited", "speed_limited|stress",
                 "speed_limited: push for duration_s with a servo at its speed cap (session 5); stress: push the "
                 "pitch against the grains and the lid until the plate stress reaches stress_kPa, then hold it "
                 "for hold_time_s (docs/rheology.md section 8).");
  declare_real(prm, "duration_s", 0.5, 1e-9, 1e4,
               "speed_limited: pushing time [s] (the thesis does not give one); stress: longest time to reach the stress.");
  declare_real(prm, "max_plate_speed_m_per_s", 0.05, 1e-9, 1e3, "Largest plate speed [m/s].");
  declare_real(prm, "servo_gain_m_per_s_Pa", 0, 0, 1e3,
               "Servo gain; 0 = speed_limited: max speed / stress (full speed at zero load); stress: A / (K tau), "
               "K the pitch layer's Maxwell stiffness.");
  declare_real(prm, "servo_response_time_s", 2e-3, 1e-9, 1e3, "stress push: tau of the automatic gain [s].");
  declare_real(prm, "hold_time_s", 0.05, 1e-9, 1e4, "stress push: time the stress is held once reached [s].");
  declare_real(prm, "stress_tolerance", 0.05, 1e-6, 0.99, "stress push: |stress / target - 1| band [-].");
  declare_real(prm, "time_step_fraction", 0.2, 1e-4, 0.5, "Time step / critical step.");
  declare_real(prm, "history_interval_s", 5e-3, 1e-9, 1e3, "Interval of the history rows [s].");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the grain sizes, shapes and placement.");
  prm.leave_subsection();
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const std::filesystem::path directory = read_output_directory(prm, context);
  dem::PenetrationSetup s;
  prm.enter_subsection("Box");
  s.box_x = 1e-3 * prm.get_double("size_x_mm");
  s.box_y = 1e-3 * prm.get_double("size_y_mm");
  s.box_z = 1e-3 * prm.get_double("size_z_mm");
  s.grains = std::size_t(prm.get_integer("grains"));
  s.grain_layer_centre = 1e-3 * prm.get_double("grain_layer_centre_mm");
  s.grain_layer_thickness = 1e-3 * prm.get_double("grain_layer_thickness_mm");
  s.fixed_density = prm.get_double("fixed_density");
  prm.leave_subsection();
  const std::vector<BinderCase> cases = read_mixture_binders(prm);  // before the (slower) clump library
  const dem::CokePhase coke = read_mixture_coke(prm);
  prm.enter_subsection("Pitch layer");
  s.pitch_layer_thickness = 1e-3 * prm.get_double("thickness_mm");
  s.pitch_layer_width_x = 1e-3 * prm.get_double("width_x_mm");
  s.pitch_layer_width_y = 1e-3 * prm.get_double("width_y_mm");
  s.lattice_overlap = prm.get_double("overlap_fraction");
  prm.leave_subsection();
  prm.enter_subsection("Protocol");
  s.top_stress = 1e3 * prm.get_double("stress_kPa");
  s.duration = prm.get_double("duration_s");
  s.max_plate_speed = prm.get_double("max_plate_speed_m_per_s");
  s.servo_gain = prm.get_double("servo_gain_m_per_s_Pa");
  s.push = prm.get("push") == "stress" ? dem::PenetrationSetup::Push::stress : dem::PenetrationSetup::Push::speed_limited;
  s.servo_response_time = prm.get_double("servo_response_time_s");
  s.hold_time = prm.get_double("hold_time_s");
  s.stress_tolerance = prm.get_double("stress_tolerance");
  s.time_step_fraction = prm.get_double("time_step_fraction");
  s.record_interval = prm.get_double("history_interval_s");
  s.seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  if (stop_for_check(context, dem::cat(cases.size(), " binder case(s), ", s.grains, " grains of ", coke.shapes.size(), " shapes")))
    return 0;

  dem::io::RunDirectory dir(directory, "penetrate");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(s.seed);
  dem::io::CsvTable summary({"material", "temperature_C", "elements", "grains", "grain_spheres", "grain_bottom_mm",
                             "grain_top_mm", "penetrated", "through_layer", "pitch_coke_contacts",
                             "pitch_coke_sphere_contacts", "plate_height_mm", "stress_mean_kPa",
                             "max_grain_displacement_m", "time_step_s", "steps", "wall_time_s", "stress_max_kPa",
                             "reach_time_s", "reach_plate_height_mm", "reach_penetrated", "reach_pitch_coke_contacts",
                             "hold_time_s", "hold_stress_mean_kPa", "hold_stress_sd_kPa", "hold_stress_min_kPa",
                             "hold_stress_max_kPa", "hold_within_tolerance", "hold_plate_travel_mm"});
  std::cout << std::setprecision(4);
  dem::io::Progress progress("penetrate", double(cases.size()), context.quiet);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const BinderCase& c = cases[k];
    const auto start = std::chrono::steady_clock::now();
    const dem::PenetrationResult r =
        dem::run_penetration(s, coke, c.phase, [&](double f) { progress.update(double(k) + f, c.material); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.add_row({c.material}, {c.temperature_C, double(r.elements), double(r.grains), double(r.grain_spheres),
                                   r.grain_bottom * 1e3, r.grain_top * 1e3, double(r.penetrated),
                                   double(r.above_layer), double(r.pitch_coke_contacts),
                                   double(r.pitch_coke_sphere_contacts), r.plate_height * 1e3, r.stress_mean * 1e-3,
                                   r.max_grain_displacement, r.time_step, double(r.steps), wall,
                                   r.stress_max * 1e-3, r.reach_time, r.reach_plate_height * 1e3,
                                   double(r.reach_penetrated), double(r.reach_pitch_coke_contacts), r.hold_time,
                                   r.hold_stress_mean * 1e-3, r.hold_stress_sd * 1e-3, r.hold_stress_min * 1e-3,
                                   r.hold_stress_max * 1e-3, r.hold_within_tolerance, r.hold_plate_travel * 1e3});
    const std::string stem = "history_" + c.material + "_" + std::to_string(int(std::lround(c.temperature_C))) + ".csv";
    dem::io::CsvTable history({"time_s", "plate_height_mm", "stress_kPa", "penetrated", "pitch_coke_contacts",
                               "pitch_coke_sphere_contacts"});
    for (const auto& h : r.history)
      history.add_row({h.time, h.plate_height * 1e3, h.stress * 1e-3, double(h.penetrated),
                       double(h.pitch_coke_contacts), double(h.pitch_coke_sphere_contacts)});
    history.write(dir.file(stem), {"anode penetrate: " + c.material});
    dir.add_output(stem);
    progress.finish();
    std::cout << "anode penetrate: " << c.material << " at " << c.temperature_C << " C: " << r.elements
              << " elements, " << r.grains << " fixed grains (layer " << r.grain_bottom * 1e3 << " - "
              << r.grain_top * 1e3 << " mm), " << r.steps << " steps of " << r.time_step << " s\n  penetrated "
              << r.penetrated << ", through the layer " << r.above_layer << ", pitch-coke contacts "
              << r.pitch_coke_contacts << " (" << r.pitch_coke_sphere_contacts << " with member spheres), plate at "
              << r.plate_height * 1e3 << " mm, stress " << r.stress_mean * 1e-3 << " kPa, grains moved "
              << r.max_grain_displacement << " m, " << std::setprecision(3) << wall << " s wall\n"
              << std::setprecision(4);
    if (s.push == dem::PenetrationSetup::Push::stress)
      std::cout << "  stress push: " << s.top_stress * 1e-3 << " kPa reached at t = " << r.reach_time << " s (plate at "
                << r.reach_plate_height * 1e3 << " mm, penetrated " << r.reach_penetrated << ", pitch-coke contacts "
                << r.reach_pitch_coke_contacts << "), held " << r.hold_time << " s: " << r.hold_stress_mean * 1e-3
                << " +- " << r.hold_stress_sd * 1e-3 << " kPa (min " << r.hold_stress_min * 1e-3 << ", max "
                << r.hold_stress_max * 1e-3 << "), " << 100 * r.hold_within_tolerance << " % of the hold within "
                << 100 * s.stress_tolerance << " %, plate crept " << r.hold_plate_travel * 1e3 << " mm\n";
  }
  summary.write(dir.file("summary.csv"),
                {"anode penetrate: penetrated = element centre above the lowest point of the grain layer"});
  dir.add_output("summary.csv");
  dir.finish();
  std::cout << "  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command penetrate_command() {
  return {"penetrate", "pitch penetration into a fixed layer of coke grains (thesis 8.6.3)",
          "Fixed coke grains in the middle of a box, a pitch layer under them pushed up by a servo plate; "
          "penetrated elements and pitch-coke contacts per Binder/cases. Writes summary.csv, "
          "history_<case>.csv and run.json.",
          declare, run};
}

}  // namespace anode
