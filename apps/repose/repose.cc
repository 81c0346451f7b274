// @sect3{anode repose: angle of repose of a heap poured through a funnel}
//
// The sample (thesis 5.6.1: 10 g) is fed into a conical funnel whose orifice is held above a
// flat floor; the grains run out and form a heap. When the heap has come to rest its surface
// is sampled in azimuthal sectors around the funnel axis: in each sector, the surface height
// h(r) of a radial bin is the highest sphere top in it; a straight line is fitted to the bins
// of the flank (0.2 h_max < h < 0.8 h_max) and the sector's angle is atan(-slope). The angle
// of repose is the mean over the sectors (the scatter is their standard deviation). The
// thesis calibrated the inter-particle friction on it (31 deg <-> mu = 0.27).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "common/command.h"
#include "common/grain_sample.h"
#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/particle_output.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/scenes/grain_feed.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output(prm, "runs/repose", 0);
  declare_grain_sample(prm, 10, "S5", "-4+8");
  prm.enter_subsection("Funnel");
  declare_real(prm, "orifice_diameter_mm", 30, 1, 1e3, "Diameter of the funnel outlet [mm].");
  declare_real(prm, "top_diameter_mm", 70, 1, 1e4, "Diameter of the funnel top [mm].");
  declare_real(prm, "half_angle_deg", 30, 5, 80, "Cone half angle from the vertical [deg].");
  declare_real(prm, "orifice_height_mm", 30, 0, 1e4, "Height of the outlet above the floor [mm].");
  declare_choice(prm, "feed_mode", "rain", "rain|layers",
                 "rain = each release fills a slot above the funnel top with grains at random "
                 "positions and orientations (a free-space test per member sphere: elongated coke "
                 "grains fit); layers = square lattices of sites spaced by the largest bounding "
                 "sphere, released over feed_time_s (few sites for elongated grains: the feed can stall).");
  declare_real(prm, "slot_height_mm", 40, 1, 1e4,
               "Rain mode: height of the release slot, which starts 1 mm above the funnel top [mm].");
  declare_real(prm, "feed_time_s", 0.4, 0, 1e3,
               "Layers mode: time over which the layers are released into the funnel [s]. Rain "
               "mode: the next release waits until the slot is free.");
  declare_real(prm, "run_time_s", 2.0, 0, 1e4,
               "Simulated time after the last layer, for the outflow and the heap to come to rest [s].");
  prm.leave_subsection();
  prm.enter_subsection("Fit");
  declare_int(prm, "sectors", 8, 1, 360, "Azimuthal sectors around the funnel axis.");
  declare_real(prm, "bin_mm", 0, 0, 1e3, "Radial bin width [mm]; 0 = the mean grain diameter.");
  prm.leave_subsection();
  declare_contact(prm);
  declare_time(prm, 0, 0);
  prm.enter_subsection("Random");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the population, shapes and insertion.");
  prm.leave_subsection();
}

// Least-squares slope of y(x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : 0;
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const OutputSettings out = read_output(prm, context);
  prm.enter_subsection("Random");
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  GrainSample sample = read_grain_sample(prm, seed);
  prm.enter_subsection("Funnel");
  const double r_out = 0.5e-3 * prm.get_double("orifice_diameter_mm");
  const double r_top = 0.5e-3 * prm.get_double("top_diameter_mm");
  const double half = prm.get_double("half_angle_deg") * dem::pi / 180;
  const double z_out = 1e-3 * prm.get_double("orifice_height_mm");
  const double feed_time = prm.get_double("feed_time_s");
  const bool rain = prm.get("feed_mode") == "rain";
  const double slot_height = 1e-3 * prm.get_double("slot_height_mm");
  const double run_time = prm.get_double("run_time_s");
  prm.leave_subsection();
  prm.enter_subsection("Fit");
  const int sectors = int(prm.get_integer("sectors"));
  double bin = 1e-3 * prm.get_double("bin_mm");
  prm.leave_subsection();
  if (!(r_top > r_out))
    throw dem::InputError("Funnel/top_diameter_mm must be larger than Funnel/orifice_diameter_mm");
  double unused = 0;
  dem::SimulationSettings settings = read_time(prm, &unused);
  settings.contact = read_contact(prm);
  prm.enter_subsection("Time");
  const double density_scale = prm.get_double("density_scale");
  prm.leave_subsection();

  // Funnel: cone with its apex below the outlet, axis up; the outlet is at axial distance
  // r_out / tan(half) from the apex.
  const double a_out = r_out / std::tan(half), a_top = r_top / std::tan(half);
  const dem::Vec3 apex(0, 0, z_out - a_out);
  std::vector<dem::Wall> walls;
  walls.emplace_back("floor", dem::PlaneGeometry{dem::Vec3::Zero(), dem::Vec3::UnitZ()}, sample.wall_material);
  walls.emplace_back("funnel", dem::ConeGeometry{apex, dem::Vec3::UnitZ(), half, a_out, a_top},
                     sample.wall_material);
  const double z_top = apex.z() + a_top;
  // Layers go in at the top of the funnel, inside its top radius.
  dem::FeedArea area;
  area.radius = r_top;
  dem::GrainFeeder feeder(sample.library, sample.grains, area, seed);
  const double b = feeder.max_bounding_radius();
  // Layers: the inscribed radius of the cone at the insertion height must hold the layer sites.
  // Rain: the slot is a cylinder 1 mm above the funnel top, 1 mm inside its rim, so every grain
  // falls into the funnel.
  const double slot_bottom = z_top + 1e-3;
  {
    dem::FeedArea inner;
    const double z_insert = z_top - 2 * b;
    inner.radius = rain ? r_top - 1e-3 : (z_insert - apex.z()) * std::tan(half) - 0.5 * b;
    if (inner.radius <= b)
      throw dem::InputError("Funnel: the funnel top is too narrow for one grain; enlarge top_diameter_mm");
    feeder = dem::GrainFeeder(sample.library, sample.grains, inner, seed);
  }
  if (2 * feeder.max_bounding_radius() >= 2 * r_out)
    throw dem::InputError(dem::cat("Funnel/orifice_diameter_mm = ", 2e3 * r_out,
                                   " mm is not wider than the largest grain (", 2e3 * b, " mm)"));
  dem::ParticleSystem system(sample.materials, density_scale);
  const double z_insert = z_top - 2 * b;
  auto release = [&]() {
    return rain ? feeder.insert_rain(system, slot_bottom, slot_bottom + slot_height)
                : feeder.insert_layer(system, z_insert - b);
  };
  if (release() == 0)
    throw dem::InputError(dem::cat("Funnel: not one grain fits the release slot (slot_height_mm = ",
                                   1e3 * slot_height, ", top_diameter_mm = ", 2e3 * r_top,
                                   "); raise Funnel/slot_height_mm"));
  // Time step and skin from all grains.
  {
    dem::ParticleSystem all(sample.materials, density_scale);
    dem::GrainFeeder probe(sample.library, sample.grains, area, seed);
    double r_min = 1e300;
    for (std::size_t k = 0; !probe.done(); ++k) probe.insert_layer(all, 10.0 * double(k));
    for (const double r : all.spheres.radius) r_min = std::min(r_min, r);
    dem::Simulation s(all, {}, settings);
    if (settings.time_step == 0) settings.time_step = settings.auto_time_step_fraction * s.critical_time_step();
    if (settings.skin <= 0) settings.skin = 0.5 * r_min;
  }
  dem::Simulation sim(system, std::move(walls), settings);
  sim.setup();
  const double dt = sim.settings().time_step;
  const std::size_t n_layers = rain ? 1 : feeder.layers_needed();
  const double interval = n_layers > 1 ? feed_time / double(n_layers - 1) : 0;

  dem::io::RunDirectory dir(out.directory, "repose");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.record("sample", sample.record());
  dir.record("time_step_s", dt);

  dir.start_phase("simulate");
  const double t_end = interval * double(n_layers - 1) + run_time;
  dem::io::Progress progress("repose", t_end, context.quiet);
  const bool log_lines = !context.quiet && !dem::io::Progress::stderr_is_terminal();
  double next_log = 0.1 * t_end;
  double next_layer = interval;
  // Grains that pile up above the insertion height wait in the funnel: the next layer waits.
  while (sim.time() < t_end - 0.5 * dt) {
    if (!feeder.done() && sim.time() >= next_layer - 0.5 * dt &&
        dem::highest_sphere_top(system) < (rain ? slot_bottom : z_insert - 2 * b)) {
      release();
      next_layer += interval;
    }
    sim.step();
    progress.update(sim.time());
    if (log_lines && sim.time() >= next_log) {
      std::cerr << "repose: t = " << std::setprecision(3) << sim.time() << " / " << t_end << " s, "
                << system.n_clumps() << " of " << feeder.size() << " grains fed" << std::endl;
      next_log += 0.1 * t_end;
    }
  }
  progress.finish();
  if (!feeder.done()) {
    dir.fail(dem::cat("only ", feeder.inserted(), " of ", feeder.size(), " grains entered the funnel"));
    throw dem::SimulationError(dem::cat("repose: only ", feeder.inserted(), " of ", feeder.size(),
                                   " grains entered the funnel in time (it clogged or drains too "
                                   "slowly); widen Funnel/orifice_diameter_mm or lengthen run_time_s"));
  }

  // --- Heap surface and fit.
  dir.start_phase("fit");
  const auto& s = system.spheres;
  if (bin <= 0) {
    double sum = 0;
    for (const auto& g : sample.grains) sum += g.diameter;
    bin = sum / double(sample.grains.size());
  }
  double r_max = 0;
  for (std::size_t i = 0; i < s.size(); ++i) r_max = std::max(r_max, std::hypot(s.position[i].x(), s.position[i].y()));
  const std::size_t n_bins = std::size_t(r_max / bin) + 1;
  dem::io::CsvTable profile({"sector", "r_mm", "h_mm"});
  dem::io::CsvTable fits({"sector", "bins_fitted", "angle_deg"});
  std::vector<double> angles;
  double still_in_funnel = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.position[i].z() > z_out) still_in_funnel += 1;
  for (int q = 0; q < sectors; ++q) {
    std::vector<double> h(n_bins, 0);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.position[i].z() > z_out - b) continue;  // grains still in or at the funnel
      double phi = std::atan2(s.position[i].y(), s.position[i].x());
      if (phi < 0) phi += 2 * dem::pi;
      if (int(phi / (2 * dem::pi) * sectors) % sectors != q) continue;
      const std::size_t k = std::size_t(std::hypot(s.position[i].x(), s.position[i].y()) / bin);
      h[k] = std::max(h[k], s.position[i].z() + s.radius[i]);
    }
    const double h_max = *std::max_element(h.begin(), h.end());
    std::vector<double> x, y;
    for (std::size_t k = 0; k < n_bins; ++k) {
      profile.add_row({double(q), (k + 0.5) * bin * 1e3, h[k] * 1e3});
      // The flank: outside the peak bin, between 20 % and 80 % of the peak height.
      if (h[k] > 0.2 * h_max && h[k] < 0.8 * h_max) {
        x.push_back((k + 0.5) * bin);
        y.push_back(h[k]);
      }
    }
    const double angle = x.size() >= 2 ? std::atan(-slope(x, y)) * 180 / dem::pi : -1;
    fits.add_row({double(q), double(x.size()), angle});
    if (x.size() >= 2) angles.push_back(angle);
  }
  double mean = 0, sd = 0;
  for (const double a : angles) mean += a / double(angles.size());
  for (const double a : angles) sd += (a - mean) * (a - mean) / std::max<double>(1, double(angles.size()) - 1);
  sd = std::sqrt(sd);
  dir.start_phase("output");
  profile.write(dir.file("profile.csv"), {"heap surface: highest sphere top per radial bin and sector"});
  fits.write(dir.file("fits.csv"), {"angle of each sector's flank fit (0.2 < h/h_max < 0.8)"});
  dem::io::CsvTable summary({"grains", "friction", "angle_of_repose_deg", "angle_std_deg", "sectors_fitted",
                             "spheres_left_in_funnel", "kinetic_energy_J"});
  summary.add_row({double(system.n_clumps()), sample.materials.pair(0, 0).friction, mean, sd,
                   double(angles.size()), still_in_funnel, system.kinetic_energy()});
  summary.write(dir.file("summary.csv"), {"angle of repose = mean of the sector flank fits"});
  dem::io::write_spheres_vtu(sim, dir.file("spheres.vtu"));
  for (const char* f : {"summary.csv", "fits.csv", "profile.csv", "spheres.vtu"}) dir.add_output(f);
  dir.record("angle_of_repose_deg", mean);
  dir.record("angle_std_deg", sd);
  dir.record("final_kinetic_energy_J", system.kinetic_energy());
  dir.finish();
  std::cout << std::setprecision(4) << "anode repose: " << system.n_clumps() << " grains, friction "
            << sample.materials.pair(0, 0).friction << ": angle of repose " << mean << " +- " << sd
            << " deg (" << angles.size() << " sectors), kinetic energy " << system.kinetic_energy()
            << " J\n  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command repose_command() {
  return {"repose", "angle of repose: heap poured through a funnel onto a plate (DEM)",
          "Feeds the sample into a conical funnel above a floor, lets it run out and come to "
          "rest, and fits straight lines to the heap flank in azimuthal sectors (summary.csv, "
          "fits.csv, profile.csv, spheres.vtu, run.json).",
          declare, run};
}

}  // namespace anode
