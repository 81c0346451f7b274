// @sect3{anode repose: angle of repose of a heap poured through a funnel}
//
// The sample (thesis 5.6.1: 10 g) is fed into a conical funnel whose orifice is held above a
// flat floor; the grains run out and form a heap. When the heap has come to rest its surface
// is sampled in azimuthal sectors around the funnel axis: in each sector, the surface height
// h(r) of a radial bin is the highest sphere top in it (dem/analysis/heap_profile.h). The heap
// is the part of the surface above a skirt height (Fit/skirt_height_grains; lower bins are the
// scattered layer around it), its flank the bins from the peak outwards to the first bin below
// the skirt that lie within 0.2-0.8 of the peak height above the skirt; a straight line fitted
// to them gives the sector's angle atan(-slope). The angle of repose is the mean over the
// sectors (the scatter is their standard deviation). Also reported: the lab estimate
// atan((h_peak - s) / r_base) and the window fit of sessions 1-6 (every bin with
// 0.2 h_max < h < 0.8 h_max). The thesis calibrated the inter-particle friction on it
// (31 deg <-> mu = 0.27).
//
// Gate (Funnel/gate_open_time_s > 0): a flat plate just under the outlet holds the sample in the
// funnel while it is fed and settles; at the opening time it slides away horizontally.
// Refit (Fit/only_from = a finished run directory): the fits of its spheres.vtu (or, without
// one, its profile.csv), no simulation.
// Lifted cylinder (Heap/method = lifted_cylinder): instead of the funnel, the sample is rained
// into an open cylinder standing on the floor, settles, and the cylinder is lifted at a constant
// speed until it clears the grains: the heap forms by the collapse of a settled column, without
// the fall through a funnel (the "cylinder lifting" test of DEM calibration practice). It
// separates the statics of the pile from the dynamics of the pour.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <iomanip>
#include <iostream>

#include "common/command.h"
#include "common/grain_sample.h"
#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "dem/analysis/heap_profile.h"
#include "dem/core/error.h"
#include "dem/io/atomic_file.h"
#include "dem/io/csv_reader.h"
#include "dem/io/csv_writer.h"
#include "dem/io/json_writer.h"
#include "dem/io/particle_output.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_reader.h"
#include "dem/scenes/grain_feed.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

// column.json, written with the column files at the lift: what a rerun of the lift in another
// code needs (scripts/peer_lift_lammps.py): the time step, gravity, the cylinder and the contact
// law of the grain pairs and of the grain-wall pairs, in SI units. Written at once (atomically),
// since run.json is written only when the run ends.
struct LiftedColumn {
  double lift_speed = 0, cylinder_radius = 0, cylinder_height = 0;  // [m/s], [m], [m]
  double largest_bounding_radius = 0, column_top = 0;               // [m]
  double run_time_after_clearing = 0;                               // [s]
  bool rim_edges = true;  // the cylinder's bottom edge is a contact
};
void write_column_record(const dem::io::RunDirectory& dir, const dem::Simulation& sim,
                         const GrainSample& sample, const LiftedColumn& column) {
  auto law = [](const dem::PairParameters& p) {
    dem::io::Json j = dem::io::Json::object();
    j.set("normal_stiffness_N_m", p.normal_stiffness);
    j.set("tangential_stiffness_N_m", p.tangential_stiffness);
    j.set("friction", p.friction);
    j.set("restitution", p.restitution);
    j.set("rolling_friction", p.rolling_friction);
    j.set("rolling_damping_ratio", p.rolling_damping_ratio);
    j.set("tangential_damping_ratio", p.tangential_damping_ratio);
    return j;
  };
  const dem::SimulationSettings& st = sim.settings();
  dem::io::Json j = dem::io::Json::object();
  j.set("time_s", sim.time());
  j.set("time_step_s", st.time_step);
  j.set("gravity_m_s2", std::abs(st.gravity.z()));
  j.set("local_damping", st.local_damping);
  j.set("normal_model", dem::ContactModelChoice::normal_name(st.contact.normal));
  j.set("rolling_resistance", st.contact.rolling);
  if (st.contact.rolling) j.set("rolling_model", dem::ContactModelChoice::rolling_name(st.contact.rolling_model));
  j.set("lift_speed_m_s", column.lift_speed);
  j.set("cylinder_radius_m", column.cylinder_radius);
  j.set("cylinder_height_m", column.cylinder_height);
  j.set("largest_bounding_radius_m", column.largest_bounding_radius);
  j.set("column_top_m", column.column_top);
  j.set("run_time_after_clearing_s", column.run_time_after_clearing);
  j.set("rim_edges", column.rim_edges);
  // Material 0 stands for every fraction: they differ only in density (read_grain_sample).
  j.set("grain_grain", law(sample.materials.pair(0, 0)));
  j.set("grain_wall", law(sample.materials.pair(0, sample.wall_material)));
  dem::io::write_atomically(dir.file("column.json"), [&](std::ostream& out) { j.write(out); out << '\n'; });
}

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
               "Layers mode, and rain mode with grains_per_release > 0: time over which the "
               "layers or batches are released into the funnel [s]. A release also waits until "
               "the slot is free.");
  declare_int(prm, "grains_per_release", 0, 0, 1000000,
              "Rain mode: at most this many grains per release, the releases spread evenly over "
              "feed_time_s (a trickle onto the growing heap); 0 = the whole sample in as few "
              "releases as fit the slot (one for 10 g).");
  declare_real(prm, "run_time_s", 2.0, 0, 1e4,
               "Simulated time after the last layer (with a gate: after the gate opens), for the "
               "outflow and the heap to come to rest [s].");
  declare_real(prm, "gate_open_time_s", 0, 0, 1e4,
               "0 = no gate (the grains run out as they are fed). > 0: a flat plate just under the "
               "outlet holds the sample in the funnel until this time, then slides away "
               "horizontally (how the lab fills the funnel before it lets the sample run). The "
               "feed must be done and the grains settled by then (rms speed < 0.05 m/s), or the "
               "run stops with an error [s].");
  declare_real(prm, "gate_speed_m_s", 0.5, 1e-3, 1e2, "Speed at which the opened gate slides away [m/s].");
  prm.leave_subsection();
  prm.enter_subsection("Heap");
  declare_choice(prm, "method", "funnel", "funnel|lifted_cylinder",
                 "funnel = the thesis' test: the sample runs through the funnel (section Funnel) onto "
                 "the floor; lifted_cylinder = the sample is rained into an open cylinder on the floor "
                 "(section Cylinder), settles, and the cylinder is lifted away (no funnel, no fall; "
                 "Funnel/run_time_s then counts from the moment the cylinder clears the grains).");
  declare_bool(prm, "rim_edges", true,
               "true = a grain beyond the funnel's or the cylinder's end touches its rim (the outlet "
               "and top circles, the cylinder's bottom edge as it lifts); false = the shell just ends "
               "there, as in every run before session 16 and in LAMMPS' open region cylinder (for "
               "reproducing those runs and the peer check).");
  prm.leave_subsection();
  prm.enter_subsection("Cylinder");
  declare_real(prm, "diameter_mm", 25, 1, 1e4,
               "Lifted cylinder: inner diameter [mm]. The default makes 10 g of -4+8 a column about "
               "30 mm (8 grains) high, taller than a 31 deg cone of the same bulk volume (17 mm).");
  declare_real(prm, "height_mm", 150, 1, 1e4,
               "Lifted cylinder: height; the sample is rained into it in one release, from 1 mm above "
               "the floor to 1 mm below its top [mm].");
  declare_real(prm, "lift_time_s", 1.0, 1e-3, 1e4,
               "Lifted cylinder: when the lift starts; the sample must be settled by then (rms speed "
               "< 0.05 m/s), or the run stops with an error [s].");
  declare_real(prm, "lift_speed_mm_s", 50, 1e-3, 1e5, "Lifted cylinder: lifting speed [mm/s].");
  prm.leave_subsection();
  prm.enter_subsection("Fit");
  declare_int(prm, "sectors", 8, 1, 360, "Azimuthal sectors around the funnel axis.");
  declare_real(prm, "bin_mm", 0, 0, 1e3, "Radial bin width [mm]; 0 = the mean grain diameter.");
  declare_real(prm, "skirt_height_grains", 1.5, 0, 1e3,
               "Skirt height in mean grain diameters: surface bins lower than this are the "
               "scattered layer around the heap, not the heap; the flank runs from the peak to the "
               "first bin below it.");
  declare_text(prm, "only_from", "",
               "A finished repose run directory: refit it without simulating, from its "
               "spheres.vtu (any Fit/bin_mm) or, without one, its profile.csv (the run's bins). "
               "Give the same Sample, Shapes, Random and Funnel settings as that run (grain "
               "diameter, the funnel cut-off); the results go to Output/directory.");
  prm.leave_subsection();
  declare_grain_scene_controls(prm);
}

constexpr double gate_settled_rms_speed = 0.05;  // [m/s], the gate opens (the cylinder lifts) only on a settled sample
// A grain whose centre still moves faster than moving_grain_speed [m/s] at the reading is moving (at
// 1 mm/s a -4+8 grain shifts by its own size within seconds). One or two grains rolling away on the
// floor do not make the heap's angle a snapshot (sessions 14b-15: the whole kinetic energy of a pile
// at rest was one such grain), so the heap counts as flowing only if more than flowing_fraction of
// the grains, and more than two, move; the run then warns on stderr and records heap_at_rest =
// false, and still fits.
constexpr double moving_grain_speed = 1e-3;
constexpr double flowing_fraction = 0.05;
constexpr std::size_t stray_grains = 2;
// The lowest sphere bottom while the gate is closed (the record that shows the gate held) is the
// minimum over every 100th step and the step the gate opens, not a scan of all spheres each step.
// A grain that got through or past the gate falls to the floor and stays below it, so a later
// sample (100 steps: 0.3 ms at the automatic step of the test scene) or the one at opening sees
// it. A sample can miss the deepest moment of an impact on the gate, a contact overlap: in the
// test scene (apps_tests ReposeGate...) the overlap was 0.076 mm scanned every step, 0.056 mm
// sampled, against the 0.25 mm the test allows.
constexpr std::uint64_t lowest_bottom_sample_steps = 100;
// A jam: an arch over the outlet (or grains stopped on the funnel wall) holds grains in the funnel.
// Once the sample is fed and the gate is out of the way, the spheres above the outlet are counted
// every jam_check_interval of simulated time. When their number has not fallen for jam_time while
// they rest (rms speed below jam_rest_speed), nothing more will run out: the run stops there, writes
// the heap as it stands and fails (exit 3), naming the orifice width in grain diameters. (A draining
// funnel loses spheres at every check; an arch of coke grains comes to rest within a few tens of ms.)
// A jam holds more than jam_min_fraction of the spheres; fewer are grains caught on the wall: the run
// goes on, and they are reported at the end (spheres_left_in_funnel, and a warning).
constexpr double jam_check_interval = 0.01;  // [s]
constexpr double jam_time = 0.2;             // [s]
constexpr double jam_rest_speed = 0.01;      // [m/s]
constexpr double jam_min_fraction = 0.05;

// The spheres whose centre is above the outlet, and their rms speed.
struct FunnelContents {
  std::size_t spheres = 0;
  double rms_speed = 0;
};
FunnelContents funnel_contents(const dem::SphereArrays& s, double z_out) {
  FunnelContents c;
  double v2 = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.position[i].z() > z_out) {
      ++c.spheres;
      v2 += s.velocity[i].squaredNorm();
    }
  if (c.spheres > 0) c.rms_speed = std::sqrt(v2 / double(c.spheres));
  return c;
}

double degrees_or_minus_one(double rad) { return std::isnan(rad) ? -1 : rad * 180 / dem::pi; }

// The outputs of the fit (profile.csv, fits.csv, summary.csv, records); returns the summary line.
struct HeapFacts {
  double grains = 0, friction = 0, spheres_left_in_funnel = 0, kinetic_energy = 0;
};
std::string write_fit(dem::io::RunDirectory& dir, const dem::analysis::HeapProfile& profile,
                      double skirt, const HeapFacts& facts) {
  using dem::analysis::HeapFit;
  const HeapFit fit = dem::analysis::fit_heap(profile, skirt);
  dem::io::CsvTable table({"sector", "r_mm", "h_mm"});
  for (std::size_t q = 0; q < profile.height.size(); ++q)
    for (std::size_t k = 0; k < profile.height[q].size(); ++k)
      table.add_row({double(q), profile.radius(k) * 1e3, profile.height[q][k] * 1e3});
  dem::io::CsvTable fits({"sector", "flank_bins", "angle_deg", "peak_height_mm", "base_radius_mm",
                          "lab_angle_deg", "window_bins", "window_angle_deg"});
  for (std::size_t q = 0; q < fit.sectors.size(); ++q) {
    const auto& f = fit.sectors[q];
    fits.add_row({double(q), double(f.flank_bins), degrees_or_minus_one(f.flank_angle), f.peak_height * 1e3,
                  std::isnan(f.base_radius) ? -1 : f.base_radius * 1e3, degrees_or_minus_one(f.lab_angle),
                  double(f.window_bins), degrees_or_minus_one(f.window_angle)});
  }
  const double deg = 180 / dem::pi;
  dem::io::CsvTable summary({"grains", "friction", "angle_of_repose_deg", "angle_std_deg", "sectors_fitted",
                             "lab_angle_deg", "lab_angle_std_deg", "window_angle_deg", "window_angle_std_deg",
                             "window_sectors_fitted", "skirt_height_mm", "spheres_left_in_funnel",
                             "kinetic_energy_J"});
  summary.add_row({facts.grains, facts.friction, degrees_or_minus_one(fit.flank.mean), fit.flank.std_dev * deg,
                   double(fit.flank.sectors), degrees_or_minus_one(fit.lab.mean), fit.lab.std_dev * deg,
                   degrees_or_minus_one(fit.window.mean), fit.window.std_dev * deg, double(fit.window.sectors),
                   skirt * 1e3, facts.spheres_left_in_funnel, facts.kinetic_energy});
  table.write(dir.file("profile.csv"), {"heap surface: highest sphere top per radial bin and sector"});
  fits.write(dir.file("fits.csv"),
             {"per sector: angle_deg = flank fit above the skirt (bins from the peak to the first one below "
              "the skirt, within 0.2-0.8 of the peak height above the skirt); lab_angle_deg = "
              "atan((h_peak - skirt) / r_base); window_angle_deg = the fit of sessions 1-6 (every bin with "
              "0.2 < h/h_max < 0.8); -1 = not fitted (fewer than 2 bins, or no heap above the skirt)"});
  summary.write(dir.file("summary.csv"),
                {"angle of repose = mean of the sector flank fits above the skirt; -1 = no sector fitted"});
  for (const char* f : {"summary.csv", "fits.csv", "profile.csv"}) dir.add_output(f);
  dir.record("angle_of_repose_deg", degrees_or_minus_one(fit.flank.mean));
  dir.record("angle_std_deg", fit.flank.std_dev * deg);
  dir.record("lab_angle_deg", degrees_or_minus_one(fit.lab.mean));
  dir.record("window_angle_deg", degrees_or_minus_one(fit.window.mean));
  dir.record("skirt_height_mm", skirt * 1e3);
  std::ostringstream line;
  line << std::setprecision(4) << "angle of repose " << degrees_or_minus_one(fit.flank.mean) << " +- "
       << fit.flank.std_dev * deg << " deg (" << fit.flank.sectors << " sectors, flank above the skirt at "
       << skirt * 1e3 << " mm), lab estimate " << degrees_or_minus_one(fit.lab.mean) << " +- "
       << fit.lab.std_dev * deg << " deg, window fit (0.2-0.8 h_max, sessions 1-6) "
       << degrees_or_minus_one(fit.window.mean) << " +- " << fit.window.std_dev * deg << " deg";
  return line.str();
}

// Fit/only_from: the profile.csv of a finished run (sector, r_mm, h_mm), checked against the bin
// width of these parameters.
dem::analysis::HeapProfile read_profile(const std::filesystem::path& run, double bin) {
  const dem::io::CsvFile csv(run / "profile.csv");
  const std::size_t cs = csv.column("sector"), cr = csv.column("r_mm"), ch = csv.column("h_mm");
  dem::analysis::HeapProfile p;
  p.bin = bin;
  for (std::size_t row = 0; row < csv.n_rows(); ++row) {
    const double q = csv.number(row, cs), r = 1e-3 * csv.number(row, cr), h = 1e-3 * csv.number(row, ch);
    if (q < 0 || q != std::floor(q) || q > 1e4) throw dem::InputError(csv.where(row, cs) + "not a sector number");
    const std::size_t sq = std::size_t(q);
    if (sq >= p.height.size()) p.height.resize(sq + 1);
    const std::size_t k = p.height[sq].size();
    if (std::abs(r - p.radius(k)) > 1e-3 * bin)
      throw dem::InputError(dem::cat(csv.where(row, cr), "bin centre ", r * 1e3, " mm where these parameters give ",
                                     p.radius(k) * 1e3, " mm (bin ", bin * 1e3,
                                     " mm): use the run's Sample, Shapes, Random and Fit/bin_mm settings"));
    p.height[sq].push_back(h);
  }
  if (p.height.empty()) throw dem::InputError(csv.path().string() + ": no profile rows");
  return p;
}

int refit(ParameterHandler& prm, const CommandContext& context, const std::filesystem::path& source,
          const GrainSample& sample, const dem::analysis::HeapProfileSettings& cut, double skirt) {
  namespace fs = std::filesystem;
  const OutputSettings out = read_output(prm, context);
  if (!fs::is_directory(source)) throw dem::InputError("Fit/only_from: '" + source.string() + "' is not a directory");
  if (fs::exists(out.directory) && fs::equivalent(out.directory, source))
    throw dem::InputError("Fit/only_from: the output directory is the run to refit; choose another --out");
  // The spheres if the run left them, else its profile.
  const bool from_spheres = fs::exists(source / "spheres.vtu");
  dem::analysis::HeapProfile profile;
  if (from_spheres) {
    const dem::io::VtuPoints spheres = dem::io::read_vtu_points(source / "spheres.vtu", "radius");
    profile = dem::analysis::heap_profile(spheres.points, spheres.array, cut);
  } else {
    profile = read_profile(source, cut.bin);
  }
  HeapFacts facts;
  facts.grains = double(sample.grains.size());
  facts.friction = sample.materials.pair(0, 0).friction;
  if (fs::exists(source / "summary.csv")) {  // the run's own facts
    const dem::io::CsvFile s(source / "summary.csv");
    if (s.n_rows() > 0) {
      const auto take = [&](const char* name, double& v) {
        if (const auto c = s.find_column(name)) v = s.number(0, *c);
      };
      take("grains", facts.grains);
      take("friction", facts.friction);
      take("spheres_left_in_funnel", facts.spheres_left_in_funnel);
      take("kinetic_energy_J", facts.kinetic_energy);
    }
  }
  if (stop_for_check(context, dem::cat("a refit of ", source.string(), " from ",
                                      from_spheres ? "spheres.vtu" : "profile.csv")))
    return 0;
  dem::io::RunDirectory dir(out.directory, "repose");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.record("refit_of", fs::absolute(source).string());
  dir.record("bin_mm", cut.bin * 1e3);
  dir.record("refit_from", from_spheres ? "spheres.vtu" : "profile.csv");
  dir.start_phase("fit");
  const std::string line = write_fit(dir, profile, skirt, facts);
  dir.finish();
  std::cout << "anode repose (refit of " << (source / (from_spheres ? "spheres.vtu" : "profile.csv")).string()
            << ", bins " << cut.bin * 1e3 << " mm): " << line
            << "\n  output: " << dir.path().string() << '\n';
  return 0;
}

int run(ParameterHandler& prm, const CommandContext& context) {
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
  const std::size_t per_release = std::size_t(prm.get_integer("grains_per_release"));
  const double slot_height = 1e-3 * prm.get_double("slot_height_mm");
  const double run_time = prm.get_double("run_time_s");
  const double gate_open = prm.get_double("gate_open_time_s");
  const double gate_speed = prm.get_double("gate_speed_m_s");
  prm.leave_subsection();
  prm.enter_subsection("Heap");
  const bool lifted = prm.get("method") == "lifted_cylinder";
  const bool rim_edges = prm.get_bool("rim_edges");
  prm.leave_subsection();
  prm.enter_subsection("Cylinder");
  const double r_cyl = 0.5e-3 * prm.get_double("diameter_mm");
  const double h_cyl = 1e-3 * prm.get_double("height_mm");
  const double lift_time = prm.get_double("lift_time_s");
  const double lift_speed = 1e-3 * prm.get_double("lift_speed_mm_s");
  prm.leave_subsection();
  prm.enter_subsection("Fit");
  const int sectors = int(prm.get_integer("sectors"));
  double bin = 1e-3 * prm.get_double("bin_mm");
  const double skirt_grains = prm.get_double("skirt_height_grains");
  const std::string only_from = prm.get("only_from");
  prm.leave_subsection();
  // Radial bins and the skirt height from the mean grain diameter.
  double mean_diameter = 0;
  for (const auto& g : sample.grains) mean_diameter += g.diameter / double(sample.grains.size());
  if (bin <= 0) bin = mean_diameter;
  const double skirt = skirt_grains * mean_diameter;
  // The heap surface of the scene and of a refit: spheres with their centre above z_out - b (b the
  // largest bounding radius) are still in the funnel.
  dem::FeedArea area;
  area.radius = r_top;
  dem::GrainFeeder feeder(sample.library, sample.grains, area, seed);
  const double b = feeder.max_bounding_radius();
  dem::analysis::HeapProfileSettings cut;
  cut.sectors = sectors;
  cut.bin = bin;
  // Lifted cylinder: no funnel, every grain counts.
  cut.max_centre_z = lifted ? std::numeric_limits<double>::infinity() : z_out - b;
  if (!only_from.empty()) return refit(prm, context, only_from, sample, cut, skirt);
  const OutputSettings out = read_output(prm, context);
  if (!(r_top > r_out))
    throw dem::InputError("Funnel/top_diameter_mm must be larger than Funnel/orifice_diameter_mm");
  if (lifted && gate_open > 0)
    throw dem::InputError("Funnel/gate_open_time_s: the gate belongs to the funnel; set it to 0 with Heap/method = lifted_cylinder");
  if (lifted && per_release > 0)
    throw dem::InputError("Funnel/grains_per_release: the lifted cylinder takes the sample in one release; set it to 0");
  if (lifted && !rain)
    throw dem::InputError("Funnel/feed_mode: the lifted cylinder is filled by the rain feed; set it to rain");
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
  // The lifted cylinder, like the gate below: a constant-velocity wall is displaced by v t
  // (absolute time), so its reference lies at -v t_lift and it starts displaced by +v t_lift.
  if (lifted)
    walls.emplace_back("cylinder",
                       dem::CylinderGeometry{dem::Vec3(0, 0, -lift_speed * lift_time), dem::Vec3::UnitZ(), r_cyl, 0,
                                             h_cyl, rim_edges},
                       sample.wall_material);
  else
    walls.emplace_back("funnel", dem::ConeGeometry{apex, dem::Vec3::UnitZ(), half, a_out, a_top, rim_edges},
                       sample.wall_material);
  const std::size_t container_wall = walls.size() - 1;
  const bool gated = gate_open > 0;
  const double z_top = apex.z() + a_top;
  // Layers: the inscribed radius of the cone at the insertion height must hold the layer sites.
  // Rain: the slot is a cylinder 1 mm above the funnel top, 1 mm inside its rim, so every grain
  // falls into the funnel.
  // Lifted cylinder: the slot is the cylinder itself, 1 mm above the floor to 1 mm below its top.
  const double slot_bottom = lifted ? 1e-3 : z_top + 1e-3;
  const double slot_top = lifted ? h_cyl - 1e-3 : slot_bottom + slot_height;
  {
    dem::FeedArea inner;
    const double z_insert = z_top - 2 * b;
    inner.radius = lifted ? r_cyl - 1e-3 : rain ? r_top - 1e-3 : (z_insert - apex.z()) * std::tan(half) - 0.5 * b;
    if (inner.radius <= b)
      throw dem::InputError(lifted ? "Cylinder: too narrow for one grain; enlarge diameter_mm"
                                   : "Funnel: the funnel top is too narrow for one grain; enlarge top_diameter_mm");
    if (lifted && !(slot_top > slot_bottom + 2 * b))
      throw dem::InputError("Cylinder: too low for one grain; raise height_mm");
    feeder = dem::GrainFeeder(sample.library, sample.grains, inner, seed);
  }
  if (!lifted && 2 * feeder.max_bounding_radius() >= 2 * r_out)
    throw dem::InputError(dem::cat("Funnel/orifice_diameter_mm = ", 2e3 * r_out,
                                   " mm is not wider than the largest grain (", 2e3 * b, " mm)"));
  // The gate: a square plate a tenth of the largest grain radius under the outlet, wider than the
  // outlet by two grains on each side; it opens along +x and stops once clear of the outlet. A
  // constant-velocity wall is displaced by v t (absolute time): its reference lies at -v t_open
  // and it starts displaced by +v t_open, so that it is under the outlet until t_open.
  const double z_gate = z_out - 0.1 * b, gate_half = r_out + 2 * b;
  if (gated) {
    if (!(z_gate > b))
      throw dem::InputError(dem::cat("Funnel/gate_open_time_s: the outlet (", 1e3 * z_out,
                                     " mm) is too low for a gate under it; raise Funnel/orifice_height_mm"));
    dem::RectangleGeometry plate;
    plate.centre = dem::Vec3(-gate_speed * gate_open, 0, z_gate);
    plate.half_u = plate.half_v = gate_half;
    walls.emplace_back("gate", plate, sample.wall_material);
  }
  const std::size_t gate_wall = walls.size() - 1;
  dem::ParticleSystem system(sample.materials, density_scale);
  const double z_insert = z_top - 2 * b;
  auto release = [&]() {
    return rain ? feeder.insert_rain(system, slot_bottom, slot_top, 300, dem::Vec3::Zero(),
                                     per_release > 0 ? per_release : std::numeric_limits<std::size_t>::max())
                : feeder.insert_layer(system, z_insert - b);
  };
  // The feed as it happened (run.json "feed"): releases, the largest one, the time of the last.
  std::size_t releases = 0, largest_release = 0;
  double last_release_time = 0;
  auto record_release = [&](std::size_t grains, double t) {
    if (grains == 0) return;
    ++releases;
    largest_release = std::max(largest_release, grains);
    last_release_time = t;
  };
  const std::size_t first_release = release();
  record_release(first_release, 0);
  if (first_release == 0)
    throw dem::InputError(lifted ? std::string("Cylinder: not one grain fits in it; enlarge diameter_mm or height_mm")
                                 : dem::cat("Funnel: not one grain fits the release slot (slot_height_mm = ",
                                            1e3 * slot_height, ", top_diameter_mm = ", 2e3 * r_top,
                                            "); raise Funnel/slot_height_mm"));
  if (lifted && !feeder.done())
    throw dem::InputError(dem::cat("Cylinder: only ", feeder.inserted(), " of ", feeder.size(),
                                   " grains fit in one release; raise height_mm or diameter_mm"));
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
  if (gated) sim.walls()[gate_wall].set_state(dem::Vec3(gate_speed * gate_open, 0, 0), 0, dem::Vec3::Zero(), 0);
  if (lifted)
    sim.walls()[container_wall].set_state(dem::Vec3(0, 0, lift_speed * lift_time), 0, dem::Vec3::Zero(), 0);
  sim.setup();
  const double dt = sim.settings().time_step;
  const std::size_t n_layers =
      rain ? (per_release > 0 ? (feeder.size() + per_release - 1) / per_release : 1) : feeder.layers_needed();
  const double interval = n_layers > 1 ? feed_time / double(n_layers - 1) : 0;
  if (gated && interval * double(n_layers - 1) >= gate_open)
    throw dem::InputError(dem::cat("Funnel/gate_open_time_s = ", gate_open, " s: the layers are fed until ",
                                   interval * double(n_layers - 1), " s; open the gate later"));
  // The orifice width in grain sizes (for --check and the jam report).
  const double orifice_in_largest = r_out / b, orifice_in_mean = 2 * r_out / mean_diameter;
  const std::string orifice_width =
      lifted ? std::string()
             : dem::cat(", orifice ", 2e3 * r_out, " mm = ", orifice_in_largest, " largest grains (bounding spheres) or ",
                        orifice_in_mean, " mean grain diameters wide");
  if (stop_for_check(context, dem::cat(sample.grains.size(), " grains, ", feeder.inserted(),
                                      " in the first release, time step ", dt, " s", orifice_width)))
    return 0;

  dem::io::RunDirectory dir(out.directory, "repose");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.record("sample", sample.record());
  dir.record("time_step_s", dt);

  dir.start_phase("simulate");
  // Lifted cylinder: t_end is first a bound (lifting the whole cylinder height), then, once the
  // cylinder has cleared the grains, that time + run_time.
  double t_end = lifted ? lift_time + (h_cyl + 2 * b) / lift_speed + run_time
                        : (gated ? gate_open : interval * double(n_layers - 1)) + run_time;
  dem::io::Progress progress("repose", t_end, context.quiet);
  const bool log_lines = !context.quiet && !dem::io::Progress::stderr_is_terminal();
  double next_log = 0.1 * t_end;
  double next_layer = interval;
  // Gate: closed until gate_open, then sliding along +x until its trailing edge clears the outlet
  // by two grains.
  enum class Gate { none, closed, opening, open } gate = gated ? Gate::closed : Gate::none;
  double lowest_while_closed = std::numeric_limits<double>::infinity(), gate_cleared = -1;
  enum class Lift { none, waiting, lifting, done } lift = lifted ? Lift::waiting : Lift::none;
  // The sample is released (the gate opens, the cylinder lifts) only once it is all fed and
  // settled; otherwise the run stops, naming the event and its entry. Returns the rms speed.
  auto check_release = [&](const char* event, const char* entry, double time, const char* advice) {
    const double v_rms = std::sqrt(2 * system.kinetic_energy() / system.total_mass());
    std::string why;
    if (!feeder.done())
      why = dem::cat("only ", feeder.inserted(), " of ", feeder.size(), " grains were fed");
    else if (!(v_rms < gate_settled_rms_speed))
      why = dem::cat("the grains are not settled (rms speed ", v_rms, " m/s >= ", gate_settled_rms_speed, " m/s)");
    if (!why.empty()) {
      dir.fail(std::string(event) + " at " + std::to_string(time) + " s: " + why);
      throw dem::SimulationError(dem::cat("repose: at ", entry, " = ", time, " s ", why, "; ", advice));
    }
    return v_rms;
  };
  auto move_wall = [&](std::size_t wall, const dem::Vec3& velocity) {
    dem::WallMotion m;
    m.kind = dem::WallMotion::Kind::constant_velocity;
    m.velocity = velocity;
    sim.walls()[wall].motion() = m;
  };
  // The jam watch (funnel only): the contents at the last check, and since when they have stalled.
  FunnelContents watched;
  double next_jam_check = 0, stalled_since = -1;
  bool jammed = false;
  // Grains that pile up above the insertion height wait in the funnel: the next layer waits.
  while (sim.time() < t_end - 0.5 * dt) {
    if (!lifted && feeder.done() && (gate == Gate::none || gate == Gate::open) &&
        sim.time() >= next_jam_check - 0.5 * dt) {
      next_jam_check = sim.time() + jam_check_interval;
      const FunnelContents now = funnel_contents(system.spheres, z_out);
      if (double(now.spheres) > jam_min_fraction * double(system.spheres.size()) &&
          now.spheres >= watched.spheres && now.rms_speed < jam_rest_speed) {
        if (stalled_since < 0) stalled_since = sim.time();
        if (sim.time() - stalled_since >= jam_time - 0.5 * dt) {
          jammed = true;
          watched = now;
          break;
        }
      } else {
        stalled_since = -1;
      }
      watched = now;
    }
    if (gate == Gate::closed) {
      const bool open_now = sim.time() >= gate_open - 0.5 * dt;
      if (open_now || sim.step_count() % lowest_bottom_sample_steps == 0)
        for (std::size_t i = 0; i < system.spheres.size(); ++i)
          lowest_while_closed = std::min(lowest_while_closed, system.spheres.position[i].z() - system.spheres.radius[i]);
      if (open_now) {
        const double v_rms = check_release("gate opening", "Funnel/gate_open_time_s", gate_open, "open the gate later");
        dem::io::Json rec = dem::io::Json::object();
        rec.set("open_time_s", gate_open);
        rec.set("speed_m_s", gate_speed);
        rec.set("height_mm", 1e3 * z_gate);
        rec.set("rms_speed_at_open_m_s", v_rms);
        rec.set("lowest_sphere_bottom_while_closed_mm", 1e3 * lowest_while_closed);
        dir.record("gate", rec);
        move_wall(gate_wall, dem::Vec3(gate_speed, 0, 0));
        gate = Gate::opening;
      }
    } else if (gate == Gate::opening &&
               sim.walls()[gate_wall].displacement().x() - gate_speed * gate_open - gate_half > r_out + 2 * b) {
      sim.walls()[gate_wall].motion() = dem::WallMotion{};
      gate_cleared = sim.time();
      dir.record("gate_cleared_time_s", gate_cleared);
      gate = Gate::open;
    }
    if (lift == Lift::waiting && sim.time() >= lift_time - 0.5 * dt) {
      const double v_rms = check_release("cylinder lift", "Cylinder/lift_time_s", lift_time, "lift later");
      dem::io::Json rec = dem::io::Json::object();
      rec.set("lift_time_s", lift_time);
      rec.set("speed_m_s", lift_speed);
      rec.set("diameter_mm", 2e3 * r_cyl);
      rec.set("rms_speed_at_lift_m_s", v_rms);
      const double column_top = dem::highest_sphere_top(system);
      rec.set("column_top_mm", 1e3 * column_top);
      dir.record("cylinder", rec);
      // The settled column as it stood when the lift began: the common start of a rerun in
      // another code (scripts/peer_lift_lammps.py) and a view of the column in ParaView.
      dem::io::write_spheres_vtu(sim, dir.file("column_spheres.vtu"));
      dem::io::write_clumps_vtu(sim, dir.file("column_clumps.vtu"));
      dir.add_output("column_spheres.vtu");
      dir.add_output("column_clumps.vtu");
      write_column_record(dir, sim, sample, LiftedColumn{lift_speed, r_cyl, h_cyl, b, column_top, run_time, rim_edges});
      dir.add_output("column.json");
      move_wall(container_wall, dem::Vec3(0, 0, lift_speed));
      lift = Lift::lifting;
    } else if (lift == Lift::lifting && sim.step_count() % lowest_bottom_sample_steps == 0 &&
               sim.walls()[container_wall].displacement().z() - lift_speed * lift_time >
                   dem::highest_sphere_top(system) + 2 * b) {
      // The cylinder's bottom rim is two grain radii above every grain: it stops there.
      sim.walls()[container_wall].motion() = dem::WallMotion{};
      dir.record("cylinder_cleared_time_s", sim.time());
      t_end = sim.time() + run_time;
      lift = Lift::done;
    }
    if (!feeder.done() && sim.time() >= next_layer - 0.5 * dt &&
        dem::highest_sphere_top(system) < (rain ? slot_bottom : z_insert - 2 * b)) {
      record_release(release(), sim.time());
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
  {
    dem::io::Json rec = dem::io::Json::object();
    rec.set("releases", double(releases));
    rec.set("largest_release_grains", double(largest_release));
    rec.set("last_release_time_s", last_release_time);
    rec.set("grains_fed", double(feeder.inserted()));
    dir.record("feed", rec);
  }
  if (!feeder.done()) {
    dir.fail(dem::cat("only ", feeder.inserted(), " of ", feeder.size(), " grains entered the funnel"));
    throw dem::SimulationError(dem::cat("repose: only ", feeder.inserted(), " of ", feeder.size(),
                                   " grains entered the funnel in time (it clogged or drains too "
                                   "slowly); widen Funnel/orifice_diameter_mm or lengthen run_time_s"));
  }

  // --- Heap surface and fit (grains still in or at the funnel are left out).
  dir.start_phase("fit");
  const auto& s = system.spheres;
  const double still_in_funnel = lifted ? 0 : double(funnel_contents(s, z_out).spheres);
  const auto profile = dem::analysis::heap_profile(s.position, s.radius, cut);
  dir.start_phase("output");
  HeapFacts facts{double(system.n_clumps()), sample.materials.pair(0, 0).friction, still_in_funnel,
                  system.kinetic_energy()};
  const std::string line = write_fit(dir, profile, skirt, facts);
  dem::io::write_spheres_vtu(sim, dir.file("spheres.vtu"));
  dir.add_output("spheres.vtu");
  dir.record("final_kinetic_energy_J", system.kinetic_energy());
  std::size_t moving = 0;
  for (const dem::Vec3& v : system.clumps.velocity) moving += v.norm() > moving_grain_speed;
  const double grain_count = double(system.n_clumps());
  const bool at_rest = moving <= stray_grains || double(moving) <= flowing_fraction * grain_count;
  dir.record("grains_moving_at_end", double(moving));
  dir.record("heap_at_rest", at_rest);
  if (!lifted) {
    dir.record("funnel_jammed", jammed);
    if (jammed) {
      dem::io::Json rec = dem::io::Json::object();
      rec.set("stalled_since_s", stalled_since);
      rec.set("stopped_at_s", sim.time());
      rec.set("spheres_above_outlet", double(watched.spheres));
      rec.set("rms_speed_m_s", watched.rms_speed);
      rec.set("orifice_in_largest_grains", orifice_in_largest);
      rec.set("orifice_in_mean_diameters", orifice_in_mean);
      dir.record("funnel_jam", rec);
      const std::string why = dem::cat(
          "the funnel jammed: ", watched.spheres, " spheres above the outlet have rested (rms speed ",
          watched.rms_speed, " m/s) since t = ", stalled_since, " s, so the run stopped at ", sim.time(),
          " s with the heap as it stood (written); the orifice (", 2e3 * r_out, " mm) is ", orifice_in_largest,
          " largest grains or ", orifice_in_mean, " mean grain diameters wide");
      dir.fail(why);
      throw dem::SimulationError("repose: " + why + " (an arch over the outlet, grains at rest on the "
                                 "funnel wall, or a heap grown up to the outlet); widen "
                                 "Funnel/orifice_diameter_mm, steepen Funnel/half_angle_deg or raise "
                                 "Funnel/orifice_height_mm");
    }
  }
  dir.finish();
  if (still_in_funnel > 0)  // grains caught on the wall (too few for a jam) or a funnel still draining
    std::cerr << "anode repose: warning: " << still_in_funnel << " spheres were still in the funnel (above "
              << "its outlet) at the end; the heap lacks them\n";
  if (!at_rest)  // also with --quiet, which silences progress only
    std::cerr << "anode repose: warning: the heap is still moving at the end (" << moving << " of "
              << grain_count << " grains faster than " << moving_grain_speed << " m/s: more than "
              << 100 * flowing_fraction << " % and more than " << stray_grains
              << "), so the angle below is a snapshot of a flowing pile; lengthen Funnel/run_time_s\n";
  std::cout << std::setprecision(4) << "anode repose: " << system.n_clumps() << " grains, friction "
            << sample.materials.pair(0, 0).friction << ": " << line << ", kinetic energy "
            << system.kinetic_energy() << " J\n  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command repose_command() {
  return {"repose", "angle of repose: heap poured through a funnel onto a plate (DEM)",
          "Feeds the sample into a conical funnel above a floor (optionally held by a gate under "
          "the outlet until Funnel/gate_open_time_s), lets it run out and come to rest, and fits "
          "straight lines to the heap flank above the skirt of scattered grains in azimuthal "
          "sectors (summary.csv, fits.csv, profile.csv, spheres.vtu, run.json); Fit/only_from "
          "refits a finished run's profile.csv. Heap/method = lifted_cylinder forms the heap "
          "instead by lifting an open cylinder off a settled column (section Cylinder); the column as "
          "it stood at the lift is written too (column_spheres.vtu, column_clumps.vtu, column.json).",
          declare, run};
}

}  // namespace anode
