// @sect3{anode vbd: vibrated bulk density (ASTM D4292 as in the thesis)}
//
// A sample (recipe or sieve fraction, e.g. 10 g of -4+8) is fed layer by layer into a glass
// cylinder of 37 mm inner diameter over feed_time_s, left to settle, vibrated vertically
// (cylinder floor and wall together, 60 Hz, 0.2 mm amplitude) for a whole number of cycles,
// left to settle again; then the bed height is measured as the mean top-surface height
// (dem/analysis/bed.h) and VBD = mass / (area x height). The bed analyses (layers, coordination,
// contacts by class pair) of the final state are written beside it.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

#include "common/command.h"
#include "common/grain_sample.h"
#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "dem/analysis/bed.h"
#include "dem/core/error.h"
#include "dem/io/checkpoint.h"
#include "dem/io/csv_writer.h"
#include "dem/io/particle_output.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_writer.h"
#include "dem/scenes/container.h"
#include "dem/scenes/grain_feed.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output(prm, "runs/vbd", 0);
  declare_grain_sample(prm, 10, "S5", "");
  prm.enter_subsection("Cylinder");
  declare_real(prm, "diameter_mm", 37, 1, 1e4, "Inner diameter of the glass cylinder [mm].");
  declare_real(prm, "height_mm", 120, 1, 1e5, "Height of the cylinder wall [mm].");
  prm.leave_subsection();
  prm.enter_subsection("Feed");
  declare_choice(prm, "mode", "rain", "rain|layers",
                 "rain = each release fills the slot [release height, + slot height] with grains at "
                 "random positions and orientations, checked for overlap member sphere by member "
                 "sphere (elongated coke grains); layers = one square lattice of sites spaced by the "
                 "largest bounding sphere per release (the session-2 rule).");
  declare_real(prm, "slot_height_mm", 50, 1, 1e4,
               "Rain mode: height of the release slot above release_height_mm [mm].");
  declare_int(prm, "max_tries", 300, 1, 100000,
              "Rain mode: random trials per grain before a release is considered full.");
  declare_real(prm, "feed_time_s", 0.5, 0, 1e4,
               "Time over which the layers of grains (layers mode) or the rain batches (rain mode "
               "with grains_per_release > 0) are released (the 70-100 s of the laboratory feed are "
               "not simulated; see docs/validation/packing.md).");
  declare_int(prm, "grains_per_release", 0, 0, 1000000,
              "Rain mode: at most this many grains per release, the releases spread evenly over "
              "feed_time_s (a trickle, as the lab's vibrating conveyor feeds the cylinder); a "
              "release also waits until the slot is free. 0 = the whole sample in as few releases "
              "as fit the slot (one for 10 g).");
  declare_real(prm, "release_height_mm", 40, 0, 1e4,
               "A layer is released with its lowest point at this height above the floor, once "
               "no sphere is above it (the previous layer has dropped out of the slot) [mm].");
  declare_real(prm, "drop_gap_mm", 5, 0, 1e4,
               "If the slot stays occupied for 0.2 s (a bed higher than the release height), the "
               "layer goes this gap above the highest sphere instead [mm].");
  declare_real(prm, "settle_time_s", 0.3, 0, 1e4, "Settling after the last layer, before vibration [s].");
  prm.leave_subsection();
  prm.enter_subsection("Vibration");
  declare_choice(prm, "start", "after_feed", "after_feed|with_feed",
                 "after_feed = the cylinder vibrates for duration_s once the sample is fed and has "
                 "settled; with_feed = it vibrates from the first release on, through the feed and "
                 "the settling (the lab feeds the vibrating cylinder, ASTM D4292), then duration_s "
                 "more, ending at the first whole cycle counted from the start.");
  declare_real(prm, "frequency_Hz", 60, 0, 1e4, "Vertical vibration frequency [Hz].");
  declare_real(prm, "amplitude_mm", 0.2, 0, 100, "Vibration amplitude [mm].");
  declare_real(prm, "duration_s", 2, 0, 1e4,
               "Vibration time [s], rounded to a whole number of cycles (the table ends at rest "
               "position).");
  declare_real(prm, "settle_time_s", 0.2, 0, 1e4, "Settling after the vibration [s].");
  prm.leave_subsection();
  prm.enter_subsection("Analysis");
  declare_real(prm, "layer_thickness_mm", 3, 1e-3, 1e3, "Thickness of the horizontal layers [mm].");
  declare_int(prm, "layers", 8, 1, 10000, "Number of layers above the floor.");
  declare_real(prm, "height_cell_mm", 0, 0, 1e3,
               "Cell size of the top-surface height measurement [mm]; 0 = mean grain diameter.");
  declare_choice(prm, "top_plane", "mean", "mean|percentile",
                 "Top plane of the bed for the VBD (dem/analysis/bed.h): mean = the mean of the "
                 "surface height map (cells of height_cell_mm; also its volume-equivalent plane); "
                 "percentile = the top_percentile-th percentile of the cell heights (0 = the "
                 "lowest occupied cell). summary.csv gives the mean, 10th percentile and minimum "
                 "beside the chosen one.");
  declare_real(prm, "top_percentile", 10, 0, 100,
               "With top_plane = percentile: the percentile of the cell heights [%].");
  declare_real(prm, "history_interval_s", 0.01, 1e-6, 1e3, "Interval of history.csv rows [s].");
  prm.leave_subsection();
  declare_grain_scene_controls(prm);
}

struct Phase {
  std::string name;
  double end_time;
};

int run(ParameterHandler& prm, const CommandContext& context) {
  const auto wall_start = std::chrono::steady_clock::now();
  // --- Read and validate everything before anything is written.
  const OutputSettings out = read_output(prm, context);
  if (!out.restart_from.empty())
    throw dem::InputError("Output/restart_from: the vbd scene does not restart (it feeds grains)");
  prm.enter_subsection("Random");
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  GrainSample sample = read_grain_sample(prm, seed);
  prm.enter_subsection("Cylinder");
  const double diameter = 1e-3 * prm.get_double("diameter_mm");
  const double height = 1e-3 * prm.get_double("height_mm");
  prm.leave_subsection();
  prm.enter_subsection("Feed");
  const bool rain = prm.get("mode") == "rain";
  const double slot_height = 1e-3 * prm.get_double("slot_height_mm");
  const int max_tries = int(prm.get_integer("max_tries"));
  const double feed_time = prm.get_double("feed_time_s");
  const double drop_gap = 1e-3 * prm.get_double("drop_gap_mm");
  const double release = 1e-3 * prm.get_double("release_height_mm");
  const double settle_1 = prm.get_double("settle_time_s");
  const std::size_t per_release = std::size_t(prm.get_integer("grains_per_release"));
  prm.leave_subsection();
  if (!rain && per_release > 0)
    throw dem::InputError("Feed/grains_per_release: only for mode = rain (layers mode releases one lattice layer at a time); set it to 0");
  prm.enter_subsection("Vibration");
  const bool vibrate_with_feed = prm.get("start") == "with_feed";
  const double frequency = prm.get_double("frequency_Hz");
  const double amplitude = 1e-3 * prm.get_double("amplitude_mm");
  double cycles = std::round(prm.get_double("duration_s") * frequency);
  const double vibration_time = frequency > 0 ? cycles / frequency : 0;
  const double settle_2 = prm.get_double("settle_time_s");
  prm.leave_subsection();
  dem::analysis::BedAnalysisSettings analysis;
  prm.enter_subsection("Analysis");
  analysis.layer_thickness = 1e-3 * prm.get_double("layer_thickness_mm");
  analysis.n_layers = int(prm.get_integer("layers"));
  analysis.height_cell_size = 1e-3 * prm.get_double("height_cell_mm");
  analysis.top_plane = dem::analysis::TopPlane::parse(prm.get("top_plane"), prm.get_double("top_percentile"));
  const double history_interval = prm.get_double("history_interval_s");
  prm.leave_subsection();
  double unused_duration = 0;
  dem::SimulationSettings settings = read_time(prm, &unused_duration);
  settings.contact = read_contact(prm);
  prm.enter_subsection("Time");
  const double density_scale = prm.get_double("density_scale");
  prm.leave_subsection();

  // --- Scene: cylinder, feeder, first layer; time step and skin from ALL grains.
  dem::FeedArea area;
  area.radius = 0.5 * diameter;
  dem::GrainFeeder feeder(sample.library, sample.grains, area, seed);
  {
    // Critical step of the whole population (later layers may hold lighter grains).
    dem::ParticleSystem all(sample.materials, density_scale);
    dem::GrainFeeder probe(sample.library, sample.grains, area, seed);
    double r_min = 1e300;
    for (std::size_t k = 0; !probe.done(); ++k) probe.insert_layer(all, 10.0 * double(k));
    for (const double r : all.spheres.radius) r_min = std::min(r_min, r);
    dem::Simulation probe_sim(all, {}, settings);
    if (settings.time_step == 0) settings.time_step = settings.auto_time_step_fraction * probe_sim.critical_time_step();
    if (settings.skin <= 0) settings.skin = 0.5 * r_min;
  }
  dem::ParticleSystem system(sample.materials, density_scale);
  std::vector<dem::Wall> walls = dem::make_cylinder(diameter, height, sample.wall_material);
  // One release: a rain batch into the slot above z_bottom, or one lattice layer.
  auto release_at = [&](double z_bottom) {
    return rain ? feeder.insert_rain(system, z_bottom, z_bottom + slot_height, max_tries, dem::Vec3::Zero(),
                                     per_release > 0 ? per_release : std::numeric_limits<std::size_t>::max())
                : feeder.insert_layer(system, z_bottom);
  };
  if (release_at(std::max(release, drop_gap)) == 0)
    throw dem::InputError(dem::cat("Feed: not one grain fits the release slot (slot_height_mm = ",
                                   slot_height * 1e3, ", cylinder diameter ", diameter * 1e3,
                                   " mm); raise Feed/slot_height_mm"));
  if (dem::highest_sphere_top(system) > height)
    throw dem::InputError(dem::cat("Cylinder/height_mm = ", height * 1e3,
                                   " mm is below the first layer of grains; raise it"));
  dem::Simulation sim(system, std::move(walls), settings);
  sim.setup();  // validates the time step against the critical step
  const double dt = sim.settings().time_step;
  // Rain mode: the number of releases is not known beforehand; a release follows as soon as the
  // slot is free (the feed phase ends with the last release). With grains_per_release, the
  // releases are spread over feed_time_s.
  const std::size_t n_layers =
      rain ? (per_release > 0 ? (feeder.size() + per_release - 1) / per_release : 1) : feeder.layers_needed();
  const double layer_interval = n_layers > 1 ? feed_time / double(n_layers - 1) : 0;
  const dem::analysis::BedRegion region = dem::analysis::BedRegion::cylinder(diameter);

  if (stop_for_check(context, dem::cat(sample.grains.size(), " grains, time step ", dt, " s, ",
                                      system.n_bodies(), " in the first release")))
    return 0;

  // --- Output directory and record.
  dem::io::RunDirectory dir(out.directory, "vbd");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.record("sample", sample.record());
  dir.record("time_step_s", dt);
  dir.record("critical_time_step_s", sim.critical_time_step());
  dir.record("density_scale", density_scale);
  dir.record("contact_model", sim.settings().contact.describe());
  dir.record("feed_mode", rain ? "rain" : "layers");
  if (!rain) {
    dir.record("feed_layers", n_layers);
    dir.record("grains_per_layer", feeder.sites_per_layer());
  }
  dir.record("vibration_start", vibrate_with_feed ? "with_feed" : "after_feed");
  if (rain) dir.record("grains_per_release", per_release);

  std::vector<Phase> phases;
  double t_end = layer_interval * double(n_layers > 0 ? n_layers - 1 : 0);
  phases.push_back({"feed", t_end});
  phases.push_back({"settle", t_end += settle_1});
  phases.push_back({"vibrate", t_end += vibration_time});
  phases.push_back({"settle_after", t_end += settle_2});
  double t_total = t_end;

  dem::io::CsvTable history({"time_s", "phase", "grains", "kinetic_energy_J", "bed_height_mm",
                             "vbd_g_cm3", "max_height_mm", "floor_displacement_mm"});
  const double cell = [&] {
    if (analysis.height_cell_size > 0) return analysis.height_cell_size;
    double sum = 0;
    for (const auto& gr : sample.grains) sum += gr.diameter;
    return sum / double(sample.grains.size());
  }();
  analysis.height_cell_size = cell;
  std::size_t phase = 0;
  auto record = [&] {
    const auto h = dem::analysis::measure_bed_height(system, region, cell);
    const double hb = dem::analysis::top_plane_height(h, analysis.top_plane);
    const double m = dem::analysis::bed_mass(system, region);
    history.add_row({sim.time(), double(phase), double(system.n_clumps()), system.kinetic_energy(),
                     hb * 1e3, hb > 0 ? 1e-3 * m / (region.area() * hb) : 0,
                     h.max_height * 1e3, sim.walls()[0].displacement().z() * 1e3});
  };

  dir.start_phase("simulate");
  dem::io::Progress progress("vbd", t_total, context.quiet);
  const bool log_lines = !context.quiet && !dem::io::Progress::stderr_is_terminal();
  double next_log = 0.1 * t_total;
  const std::uint64_t history_every = std::max<std::uint64_t>(1, std::llround(history_interval / dt));
  double next_layer = layer_interval;
  std::size_t releases = 1;
  const auto sim_start = std::chrono::steady_clock::now();
  // The table's motion, from the rest position at time t0.
  auto start_vibration = [&](double t0) {
    for (auto& w : sim.walls()) {
      dem::WallMotion m;
      m.kind = dem::WallMotion::Kind::sinusoidal;
      m.axis = dem::Vec3::UnitZ();
      m.amplitude = amplitude;
      m.frequency = frequency;
      m.phase = -2 * dem::pi * frequency * t0;
      w.motion() = m;
    }
  };
  if (vibrate_with_feed && frequency > 0) start_vibration(0);
  record();
  try {
    // The feed phase lasts until every grain is in, however long the releases wait for the slot.
    while (phase == 0 || sim.time() < t_total - 0.5 * dt) {
      if (phase < phases.size() - 1 && sim.time() >= phases[phase].end_time - 0.5 * dt &&
          (phase > 0 || feeder.done())) {
        if (phase == 0) {  // the feed took longer than planned: shift the later phases
          const double delay = sim.time() - phases[0].end_time;
          for (auto& p : phases) p.end_time += delay;
          t_total += delay;
        }
        ++phase;
        if (phases[phase].name == "vibrate" && vibrate_with_feed && frequency > 0) {
          // Vibrating since t = 0: duration_s more, to the next whole cycle counted from 0.
          cycles = std::ceil((sim.time() + vibration_time) * frequency - 1e-9);
          const double end = cycles / frequency;
          t_total += end - phases[phase].end_time;
          phases[phase].end_time = end;
          phases[phase + 1].end_time = end + settle_2;
        } else if (phases[phase].name == "vibrate" && vibration_time > 0) {
          start_vibration(sim.time());  // starts at rest position
        } else if (phases[phase].name == "settle_after") {
          for (auto& w : sim.walls()) w.motion() = dem::WallMotion{};  // ends a whole cycle: at rest position
        }
      }
      if (!feeder.done() && sim.time() >= next_layer - 0.5 * dt) {
        const double top = dem::highest_sphere_top(system);
        const bool slot_free = top < release;
        if (slot_free || sim.time() >= next_layer + 0.2) {
          if (release_at(slot_free ? release : top + drop_gap) == 0)
            throw dem::SimulationError(dem::cat("feed: no grain fits the release slot at t = ",
                                                sim.time(), " s"));
          ++releases;
          next_layer = sim.time() + layer_interval;
        }
        if (dem::highest_sphere_top(system) > height)
          throw dem::SimulationError(dem::cat("the feed reached the top of the cylinder (",
                                              height * 1e3, " mm): raise Cylinder/height_mm or "
                                              "lengthen Feed/feed_time_s"));
      }
      sim.step();
      if (sim.step_count() % history_every == 0) record();
      progress.update(sim.time(), phases[phase].name);
      if (log_lines && sim.time() >= next_log) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
        std::cerr << "vbd: " << phases[phase].name << " t = " << std::setprecision(3) << sim.time() << " / "
                  << t_total << " s, " << system.n_clumps() << " grains, elapsed "
                  << dem::io::Progress::format_duration(elapsed) << ", ETA "
                  << dem::io::Progress::format_duration(elapsed * (t_total - sim.time()) / sim.time())
                  << std::endl;
        next_log += 0.1 * t_total;
      }
    }
  } catch (const dem::SimulationError& e) {
    progress.finish();
    history.write(dir.file("history.csv"));
    dir.fail(e.what());
    throw;
  }
  progress.finish();
  const double sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
  record();

  // --- Analyses and output.
  dir.start_phase("output");
  const dem::analysis::BedReport report =
      dem::analysis::analyse_bed(sim, region, feeder.inserted_classes(), sample.class_names, analysis);
  const auto bed_files = dem::analysis::write_bed_report(report, sim, feeder.inserted_classes(), dir.path());
  const double h = report.bed_height;
  const double vbd = report.bulk_density;
  // Inter-particle porosity: 1 - solid volume (mass / apparent density per grain) / bed volume.
  double solid = 0;
  {
    const auto& c = system.clumps;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (region.contains(c.position[k].x(), c.position[k].y()))
        solid += c.mass[k] / (sample.materials[system.spheres.material[c.first_member[k]]].density * density_scale);
  }
  const double porosity = h > 0 ? 1 - solid / (region.area() * h) : 0;
  // Side-wall effect: solid fraction of the bodies whose centre lies in the inner cylinder
  // (1.5 mean grain diameters away from the side wall) against the whole cross-section, both
  // over the bed height (counting by centre is unbiased away from the wall).
  const double inner_diameter = diameter - 3 * cell;
  double phi_inner = 0, phi_whole = 0;
  if (h > 0 && inner_diameter > 0) {
    phi_inner = dem::analysis::layer_solid_fraction(system, dem::analysis::BedRegion::cylinder(inner_diameter), h, 1)[0].solid_fraction;
    phi_whole = dem::analysis::layer_solid_fraction(system, region, h, 1)[0].solid_fraction;
  }
  const double wall_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  dem::io::CsvTable summary({"sample_mass_g", "grains", "spheres", "bed_height_mm", "max_height_mm",
                             "vbd_g_cm3", "vbd_max_height_g_cm3", "interparticle_porosity",
                             "mean_coordination", "simulated_time_s", "time_step_s", "steps",
                             "wall_time_s", "threads", "solid_fraction_whole",
                             "solid_fraction_inner", "inner_diameter_mm", "diameter_scale",
                             "bed_height_mean_mm", "bed_height_p10_mm", "bed_height_min_mm",
                             "vbd_mean_plane_g_cm3", "vbd_p10_plane_g_cm3", "vbd_min_plane_g_cm3"});
  // The three top planes side by side (the chosen one is bed_height_mm / vbd_g_cm3).
  const double h_mean = report.height.mean_top_height, h_p10 = report.height.percentile(10),
               h_min = report.height.min_cell_height;
  auto vbd_at = [&](double hh) { return hh > 0 ? 1e-3 * report.mass / (region.area() * hh) : 0.0; };
  summary.add_row({report.mass * 1e3, double(system.n_clumps()), double(system.n_spheres()), h * 1e3,
                   report.height.max_height * 1e3, vbd * 1e-3, report.bulk_density_max * 1e-3,
                   porosity, report.contacts.mean_coordination, sim.time(), dt,
                   double(sim.step_count()), wall_total, double(dem::io::thread_count()),
                   phi_whole, phi_inner, inner_diameter * 1e3, sample.diameter_scale,
                   h_mean * 1e3, h_p10 * 1e3, h_min * 1e3, vbd_at(h_mean), vbd_at(h_p10), vbd_at(h_min)});
  summary.write(dir.file("summary.csv"),
                {"anode vbd: " + sample.population.recipe +
                 ", VBD = mass / (cylinder area x bed height), bed height = top plane '" +
                 analysis.top_plane.describe() + "' of the top-surface height map"});
  history.write(dir.file("history.csv"),
                {"phase: 0 feed, 1 settle, 2 vibrate, 3 settle after vibration"});
  dem::io::write_spheres_vtu(sim, dir.file("spheres.vtu"));
  dem::io::write_clumps_vtu(sim, dir.file("clumps.vtu"));
  dem::io::write_contacts_vtu(sim, dir.file("contacts.vtu"));
  dem::io::save_checkpoint(sim, dir.file("state.h5"));
  for (const char* f : {"summary.csv", "history.csv", "spheres.vtu", "clumps.vtu", "contacts.vtu", "state.h5"})
    dir.add_output(f);
  for (const auto& f : bed_files) dir.add_output(f);
  dir.record("bed_height_mm", h * 1e3);
  dir.record("top_plane", analysis.top_plane.describe());
  dir.record("vbd_g_cm3", vbd * 1e-3);
  dir.record("interparticle_porosity", porosity);
  dir.record("solid_fraction_whole", phi_whole);
  dir.record("solid_fraction_inner", phi_inner);
  dir.record("simulation_wall_time_s", sim_seconds);
  dir.record("steps", sim.step_count());
  dir.record("feed_releases", releases);
  dir.record("vibration_cycles", cycles);
  dir.finish();

  std::cout << std::setprecision(4) << "anode vbd: " << sample.population.recipe << ", "
            << report.mass * 1e3 << " g, " << system.n_clumps() << " grains ("
            << system.n_spheres() << " spheres), " << cycles << " cycles at " << frequency
            << " Hz / " << amplitude * 1e3 << " mm\n  bed height " << h * 1e3
            << " mm (top plane " << analysis.top_plane.describe() << "; mean surface " << h_mean * 1e3
            << ", 10th percentile " << h_p10 * 1e3 << ", min " << h_min * 1e3 << ", max "
            << report.height.max_height * 1e3 << " mm), VBD "
            << vbd * 1e-3 << " g/cm3, inter-particle porosity " << porosity
            << ", mean coordination " << report.contacts.mean_coordination << "\n  "
            << sim.step_count() << " steps of " << dt << " s, simulated " << sim.time()
            << " s in " << std::setprecision(3) << sim_seconds << " s wall time on "
            << dem::io::thread_count() << " threads\n  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command vbd_command() {
  return {"vbd", "vibrated bulk density test (ASTM D4292 as in the thesis, DEM)",
          "Feeds a sample (recipe of recipes.csv or one sieve fraction) layer by layer into the "
          "37 mm glass cylinder, settles it, vibrates the cylinder vertically (60 Hz, 0.2 mm) for "
          "a whole number of cycles, settles again and measures the bed height (mean top "
          "surface); VBD = mass / (area x height). Writes summary.csv, history.csv (VBD over "
          "time), the bed analyses (bed_*.csv, bed.vtu), spheres/clumps/contacts VTK, state.h5 "
          "and run.json.",
          declare, run};
}

}  // namespace anode
