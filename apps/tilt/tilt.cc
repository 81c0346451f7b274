// @sect3{anode tilt: tilting plate, slip angle of grains on a plate (particle-wall friction)}
//
// One layer of grains is dropped onto a horizontal square plate and settles; the plate then
// turns about the y axis through its centre at a constant slow rate. A grain has slipped when
// its centre has moved more than slip_distance relative to the plate (in the plate's frame);
// the slip angle of the sample is the plate angle at which half of the grains have slipped
// (thesis 5.6.1: coke on the plate slips where tan(angle) = 0.45). Calibration: vary
// Wall material/friction until the slip angle matches the measured one.
//
// A grain can also get there by tipping over an edge or rolling, at an angle set by its shape,
// not by mu_w. So each grain's rotation relative to the plate (its tilt away from the plate
// normal; a yaw about the normal does not count) is recorded when it slips: to move its centre by
// d while turning about a contact point at most its bounding radius b away, a tipping or rolling
// grain must turn by at least about d / b; a sliding one hardly turns. A grain
// that turned by less than half of d / b counts as sliding, and the sliding slip angle (the plate
// angle at which half of the sliding grains have slipped) is the figure that follows mu_w.
//
// A grain can also be knocked: a tipping or rolling neighbour runs into it and pushes it over d at
// an angle that is not its friction angle, while it hardly turns. So the grain-grain contacts are
// watched from the start of the tilt; a contact between two grains that did not touch when the tilt
// began marks both as knocked, and a grain knocked before its slip does not count as sliding.
// Nor does a grain that touches another at its slip: a neighbour that leans on it from the start
// can push it through that same contact as it tips (coke-10, seed 15: a grain slid 1.1 deg early
// while the grain it had touched since the start tipped), or hold it back.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <set>
#include <utility>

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
  declare_output(prm, "runs/tilt", 0);
  declare_grain_sample(prm, 0.4, "S5", "-4+8");
  prm.enter_subsection("Plate");
  declare_real(prm, "side_mm", 60, 1, 1e4, "Side of the square plate [mm].");
  declare_real(prm, "settle_time_s", 0.25, 0, 1e3, "Settling on the flat plate [s].");
  declare_real(prm, "tilt_rate_deg_s", 20, 1e-3, 1e4, "Tilting rate [deg/s].");
  declare_real(prm, "max_angle_deg", 60, 1, 89, "The run stops at this angle [deg].");
  declare_real(prm, "slip_distance_mm", 1, 1e-4, 1e3,
               "Displacement relative to the plate that counts as slip [mm].");
  prm.leave_subsection();
  declare_grain_scene_controls(prm);
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const OutputSettings out = read_output(prm, context);
  prm.enter_subsection("Random");
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  GrainSample sample = read_grain_sample(prm, seed);
  prm.enter_subsection("Plate");
  const double side = 1e-3 * prm.get_double("side_mm");
  const double settle = prm.get_double("settle_time_s");
  const double rate = prm.get_double("tilt_rate_deg_s") * dem::pi / 180;
  const double max_angle = prm.get_double("max_angle_deg") * dem::pi / 180;
  const double slip_distance = 1e-3 * prm.get_double("slip_distance_mm");
  prm.leave_subsection();
  double unused = 0;
  dem::SimulationSettings settings = read_time(prm, &unused);
  settings.contact = read_contact(prm);
  prm.enter_subsection("Time");
  const double density_scale = prm.get_double("density_scale");
  prm.leave_subsection();

  dem::FeedArea area;
  area.shape = dem::FeedArea::Shape::rectangle;
  area.half_x = area.half_y = 0.4 * side;
  dem::GrainFeeder feeder(sample.library, sample.grains, area, seed);
  if (feeder.layers_needed() > 1)
    throw dem::InputError(dem::cat("Sample: ", feeder.size(), " grains do not fit one layer on the plate (",
                                   feeder.sites_per_layer(), " sites); use a smaller sample_mass_g or a larger Plate/side_mm"));
  dem::ParticleSystem system(sample.materials, density_scale);
  feeder.insert_layer(system, 0.2e-3);
  std::vector<dem::Wall> walls;
  walls.emplace_back("plate",
                     dem::RectangleGeometry{dem::Vec3::Zero(), dem::Vec3::UnitZ(), dem::Vec3::UnitX(),
                                            0.5 * side, 0.5 * side},
                     sample.wall_material);
  dem::Simulation sim(system, std::move(walls), settings);
  sim.setup();
  const double dt = sim.settings().time_step;
  if (stop_for_check(context, dem::cat(sample.grains.size(), " grains on the plate, time step ", dt, " s")))
    return 0;

  dem::io::RunDirectory dir(out.directory, "tilt");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.record("sample", sample.record());
  dir.record("time_step_s", dt);
  dir.record("particle_wall_friction", sample.materials.pair(0, sample.wall_material).friction);

  dir.start_phase("simulate");
  const double t_tilt_end = settle + max_angle / rate;
  dem::io::Progress progress("tilt", t_tilt_end, context.quiet);
  const std::size_t n = system.n_clumps();
  std::vector<dem::Vec3> reference(n);
  std::vector<dem::Quat> reference_orientation(n);
  std::vector<double> slip_angle(n, -1), rotation_at_slip(n, -1);
  std::vector<char> knocked(n, 0), knocked_at_slip(n, 0);
  // Grain-grain contacts: the grains each touched when the tilt began; whether it touches one now
  // (this step) and did at its slip.
  std::vector<int> touched_at_start(n, 0);
  std::vector<char> touching_now(n, 0), touching_at_slip(n, 0);
  dem::io::CsvTable history({"tilt_time_s", "plate_angle_deg", "slipped_fraction", "mean_relative_displacement_mm",
                             "kinetic_energy_J"});
  const std::uint64_t record_every = std::max<std::uint64_t>(1, std::llround(0.005 / dt));
  double angle = 0;
  double half_angle = -1;
  // From the lab to the plate frame: the rotation by -angle about y through the origin, set once
  // per step (an AngleAxis applied to a vector is this matrix times it, so the numbers are the same).
  dem::Mat3 to_plate = dem::Mat3::Identity();
  dem::Quat plate_turn = dem::Quat::Identity();
  auto in_plate_frame = [&](const dem::Vec3& x) { return dem::Vec3(to_plate * x); };
  // How far grain k has tipped or rolled since the tilt began, seen from the plate (which has
  // turned by `angle` about y): the angle between the plate normal and the body direction that
  // lay along it at the start. A turn about the normal (a sliding grain that yaws) does not count.
  auto rotation_on_plate = [&](std::size_t k) {
    const dem::Quat relative = plate_turn *
                               system.clumps.orientation[k].normalized() * reference_orientation[k].normalized().conjugate();
    const double cosine = (relative.toRotationMatrix() * dem::Vec3::UnitZ()).z();
    return std::acos(std::clamp(cosine, -1.0, 1.0));
  };
  // Calls f(a, c) for every pair of member spheres of two grains (clump indices a < c) that
  // overlap now; a pair of grains touching at several spheres comes once per sphere pair.
  auto for_each_touching = [&](auto&& f) {
    const dem::NeighborList& nl = sim.neighbors();
    const dem::SphereArrays& sp = system.spheres;
    for (std::size_t p = 0; p < nl.n_pairs(); ++p) {
      const dem::index_t i = nl.first()[p], j = nl.second()[p];
      const std::int32_t a = sp.clump[i], c = sp.clump[j];
      if (a == c || a < 0 || c < 0) continue;
      const double reach = sp.radius[i] + sp.radius[j];
      if ((sp.position[i] - sp.position[j]).squaredNorm() < reach * reach) f(std::min(a, c), std::max(a, c));
    }
  };
  std::set<std::pair<std::int32_t, std::int32_t>> touching_at_start;
  // Settle on the flat plate, then restart the clock at 0: the wall's rotation angle is
  // rotation_rate x time, so the tilt starts from the flat plate.
  while (sim.time() < settle - 0.5 * dt) {
    sim.step();
    progress.update(sim.time());
  }
  const double settled_kinetic_energy = system.kinetic_energy();
  sim.set_clock(0, sim.step_count());
  {
    dem::WallMotion m;
    m.rotation_axis = dem::Vec3::UnitY();
    m.rotation_centre = dem::Vec3::Zero();
    m.rotation_rate = rate;
    sim.walls()[0].motion() = m;
    for (std::size_t k = 0; k < n; ++k) {
      reference[k] = system.clumps.position[k];
      reference_orientation[k] = system.clumps.orientation[k];
    }
    for_each_touching([&](std::int32_t a, std::int32_t c) {
      if (touching_at_start.emplace(a, c).second) {  // a new grain pair, not another sphere pair of one
        ++touched_at_start[std::size_t(a)];
        ++touched_at_start[std::size_t(c)];
      }
    });
  }
  while (angle < max_angle) {
    sim.step();
    angle = sim.walls()[0].angle();
    const Eigen::AngleAxisd turn(-angle, dem::Vec3::UnitY());
    to_plate = turn.toRotationMatrix();
    plate_turn = dem::Quat(turn);
    std::fill(touching_now.begin(), touching_now.end(), 0);
    for_each_touching([&](std::int32_t a, std::int32_t c) {
      if (!touching_at_start.count({a, c})) knocked[std::size_t(a)] = knocked[std::size_t(c)] = 1;
      touching_now[std::size_t(a)] = touching_now[std::size_t(c)] = 1;
    });
    std::size_t slipped = 0;
    double mean = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = (in_plate_frame(system.clumps.position[k]) - reference[k]).norm();
      mean += d / double(n);
      if (slip_angle[k] < 0 && d > slip_distance) {
        slip_angle[k] = angle;
        rotation_at_slip[k] = rotation_on_plate(k);
        knocked_at_slip[k] = knocked[k];
        touching_at_slip[k] = touching_now[k];
      }
      slipped += slip_angle[k] >= 0;
    }
    if (half_angle < 0 && 2 * slipped >= n) half_angle = angle;
    if (sim.step_count() % record_every == 0)
      history.add_row({sim.time(), angle * 180 / dem::pi, double(slipped) / double(n), mean * 1e3,
                       system.kinetic_energy()});
    progress.update(settle + sim.time());
    if (slipped == n) break;  // every grain has slipped
  }
  progress.finish();
  std::vector<double> slipped_angles, sliding_angles;
  // Largest turn [rad] of a grain that slid: half of d / b, b its bounding radius.
  auto sliding_limit = [&](std::size_t k) { return 0.5 * slip_distance / feeder.grain_shape(k).bounding_radius; };
  auto sliding = [&](std::size_t k) {
    return slip_angle[k] >= 0 && rotation_at_slip[k] < sliding_limit(k) && !knocked_at_slip[k] &&
           !touching_at_slip[k];
  };
  std::size_t knocked_grains = 0, touching_grains = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (slip_angle[k] >= 0) slipped_angles.push_back(slip_angle[k] * 180 / dem::pi);
    if (sliding(k)) sliding_angles.push_back(slip_angle[k] * 180 / dem::pi);
    knocked_grains += slip_angle[k] >= 0 && knocked_at_slip[k];
    touching_grains += slip_angle[k] >= 0 && touching_at_slip[k];
  }
  std::sort(slipped_angles.begin(), slipped_angles.end());
  std::sort(sliding_angles.begin(), sliding_angles.end());
  // As for the sample: the angle at which half of the sliding grains had slipped.
  const double sliding_deg = sliding_angles.empty() ? -1 : sliding_angles[(sliding_angles.size() - 1) / 2];
  dir.start_phase("output");
  dem::io::CsvTable grains({"grain", "slip_angle_deg", "rotation_at_slip_deg", "sliding_limit_deg",
                            "knocked_before_slip", "grains_touched_at_start", "touching_a_grain_at_slip",
                            "sliding"});
  for (std::size_t k = 0; k < n; ++k)
    grains.add_row({double(k), slip_angle[k] >= 0 ? slip_angle[k] * 180 / dem::pi : -1,
                    slip_angle[k] >= 0 ? rotation_at_slip[k] * 180 / dem::pi : -1,
                    sliding_limit(k) * 180 / dem::pi, knocked_at_slip[k] ? 1.0 : 0.0, double(touched_at_start[k]),
                    touching_at_slip[k] ? 1.0 : 0.0, sliding(k) ? 1.0 : 0.0});
  grains.write(dir.file("grains.csv"),
               {"plate angle at which each grain had moved slip_distance on the plate; -1 = never",
                "rotation_at_slip_deg: its rotation relative to the plate then; knocked_before_slip = 1 if a "
                "grain it did not touch when the tilt began touched it before then; grains_touched_at_start: "
                "the grains it touched then; touching_a_grain_at_slip = 1 if it touched one at its slip; "
                "sliding = 1 if neither knocked nor touching a grain at its slip and the rotation is below "
                "sliding_limit_deg = (slip_distance / 2 / bounding radius), else it tipped, rolled, was "
                "knocked, or was pushed or held by a neighbour"});
  history.write(dir.file("history.csv"), {"anode tilt: plate angle and slipped fraction"});
  const double slip_deg = half_angle >= 0 ? half_angle * 180 / dem::pi : -1;
  dem::io::CsvTable summary({"grains", "particle_wall_friction", "slip_angle_deg", "tan_slip_angle",
                             "first_slip_deg", "last_slip_deg", "sliding_grains", "sliding_slip_angle_deg",
                             "knocked_grains", "touching_grains"});
  summary.add_row({double(n), sample.materials.pair(0, sample.wall_material).friction, slip_deg,
                   slip_deg >= 0 ? std::tan(half_angle) : -1,
                   slipped_angles.empty() ? -1 : slipped_angles.front(),
                   slipped_angles.empty() ? -1 : slipped_angles.back(), double(sliding_angles.size()), sliding_deg,
                   double(knocked_grains), double(touching_grains)});
  summary.write(dir.file("summary.csv"),
                {"slip angle = plate angle at which half of the grains slipped; sliding slip angle = the same over "
                 "the grains that slid (turned by less than slip_distance / 2 / bounding radius, not knocked "
                 "by another grain before, and touching none at their slip), -1 = none; knocked_grains = slipped "
                 "grains knocked before their slip; touching_grains = slipped grains touching another at their slip"});
  dem::io::write_spheres_vtu(sim, dir.file("spheres.vtu"));
  for (const char* f : {"summary.csv", "grains.csv", "history.csv", "spheres.vtu"}) dir.add_output(f);
  dir.record("slip_angle_deg", slip_deg);
  dir.record("sliding_grains", sliding_angles.size());
  dir.record("sliding_slip_angle_deg", sliding_deg);
  dir.record("knocked_grains", knocked_grains);
  dir.record("touching_grains", touching_grains);
  dir.record("settled_kinetic_energy_J", settled_kinetic_energy);
  dir.finish();
  std::cout << std::setprecision(4) << "anode tilt: " << n << " grains, particle-wall friction "
            << sample.materials.pair(0, sample.wall_material).friction << ": slip angle "
            << slip_deg << " deg (tan = " << (slip_deg >= 0 ? std::tan(half_angle) : -1)
            << "), " << slipped_angles.size() << " of " << n << " grains slipped by "
            << std::min(max_angle, angle) * 180 / dem::pi << " deg; " << sliding_angles.size()
            << " slid (the rest tipped, rolled, were knocked or touched a neighbour: " << knocked_grains
            << " knocked by another grain, " << touching_grains
            << " touching one at the slip): sliding slip angle " << sliding_deg << " deg\n  output: "
            << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command tilt_command() {
  return {"tilt", "tilting plate: slip angle of grains on a plate (particle-wall friction, DEM)",
          "Drops one layer of grains on a square plate, lets them settle, tilts the plate at a "
          "constant rate and reports the angle at which half of the grains have moved "
          "slip_distance relative to the plate, and the same angle over the grains that slid "
          "rather than tipped or rolled (turned by less than slip_distance / 2 / bounding radius), "
          "were not knocked by another grain and touched none at their slip "
          "(summary.csv, grains.csv, history.csv, run.json).",
          declare, run};
}

}  // namespace anode
