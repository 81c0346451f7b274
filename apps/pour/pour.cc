// @sect3{anode pour: pour and settle a bed of spheres or clumps}
//
// Fills a box or a cylinder with particles on a loose jittered lattice, lets them fall under
// gravity and settle, and reports the state: kinetic energy, contacts, and the floor force
// against the bed weight (at rest the floor carries the weight minus the side-wall friction).
// This is the README's embedded default job and the template of every DEM scene.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "common/command.h"
#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "dem/core/error.h"
#include "dem/io/checkpoint.h"
#include "dem/io/csv_writer.h"
#include "dem/io/particle_output.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_writer.h"
#include "dem/particles/clump_shapes.h"
#include "dem/particles/insertion.h"
#include "dem/scenes/container.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

void declare(ParameterHandler& prm) {
  declare_output(prm, "runs/pour", 0.05);
  prm.enter_subsection("Container");
  declare_choice(prm, "shape", "box", "box|cylinder", "Rectangular box or cylinder.");
  declare_real(prm, "width_mm", 20, 1e-3, 1e5, "Box side along x [mm].");
  declare_real(prm, "depth_mm", 20, 1e-3, 1e5, "Box side along y [mm].");
  declare_real(prm, "diameter_mm", 37, 1e-3, 1e5, "Cylinder inner diameter [mm].");
  declare_real(prm, "height_mm", 60, 1e-3, 1e5, "Container height; particles start below it [mm].");
  prm.leave_subsection();

  prm.enter_subsection("Particles");
  declare_int(prm, "count", 1500, 1, 100000000, "Number of bodies.");
  declare_choice(prm, "shape", "sphere", "sphere|clump", "Free spheres or rigid clumps.");
  declare_real(prm, "diameter_mm", 2, 1e-4, 1e4,
               "Sphere diameter (largest, if diameter_ratio > 1) [mm].");
  declare_real(prm, "diameter_ratio", 1, 1, 100,
               "Largest / smallest sphere diameter; diameters uniform in between.");
  declare_int(prm, "spheres_per_clump", 10, 1, 1000, "Member spheres per clump.");
  declare_real(prm, "clump_spread_mm", 0.8, 0, 1e4,
               "Member centres lie within this distance of the clump centre [mm].");
  declare_int(prm, "clump_shapes", 4, 1, 1000, "Number of distinct random clump shapes.");
  declare_real(prm, "spacing_factor", 1.05, 1, 10, "Initial lattice spacing / body diameter.");
  prm.leave_subsection();

  dem::Material coke;
  coke.name = "particle";
  coke.density = 1500;
  coke.normal_stiffness = 2e4;
  coke.tangential_stiffness = 2e4 * 2.0 / 7.0;
  coke.friction = 0.27;
  coke.restitution = 0.5;
  declare_material(prm, "Particle material", coke);
  dem::Material wall = coke;
  wall.friction = 0.27;
  declare_material(prm, "Wall material", wall);
  declare_contact(prm);
  declare_time(prm, 0, 0.25);
  prm.enter_subsection("Random");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the insertion jitter and clump shapes.");
  prm.leave_subsection();
  prm.enter_subsection("Testing");
  declare_int(prm, "nan_after_step", 0, 0, 2147483647,
              "Fault injection, to test the failure path: after this step body 0's velocity becomes NaN "
              "(the run must stop at the next state check with exit code 3 and keep its last checkpoint); "
              "0 = off.");
  prm.leave_subsection();
}

int run(ParameterHandler& prm, const CommandContext& context) {
  // --- Read everything first: bad input must fail before anything is written.
  const OutputSettings out = read_output(prm, context);
  prm.enter_subsection("Container");
  const std::string container = prm.get("shape");
  const double width = 1e-3 * prm.get_double("width_mm"), depth = 1e-3 * prm.get_double("depth_mm");
  const double diameter = 1e-3 * prm.get_double("diameter_mm");
  const double height = 1e-3 * prm.get_double("height_mm");
  prm.leave_subsection();
  prm.enter_subsection("Particles");
  const std::size_t count = std::size_t(prm.get_integer("count"));
  const bool clumps = prm.get("shape") == "clump";
  const double d_max = 1e-3 * prm.get_double("diameter_mm");
  const double d_min = d_max / prm.get_double("diameter_ratio");
  const int per_clump = int(prm.get_integer("spheres_per_clump"));
  const double spread = 1e-3 * prm.get_double("clump_spread_mm");
  const int n_shapes = int(prm.get_integer("clump_shapes"));
  const double spacing = prm.get_double("spacing_factor");
  prm.leave_subsection();
  prm.enter_subsection("Random");
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  prm.enter_subsection("Testing");
  const std::uint64_t nan_after_step = std::uint64_t(prm.get_integer("nan_after_step"));
  prm.leave_subsection();

  dem::MaterialTable materials;
  const auto particle = materials.add(read_material(prm, "Particle material", "particle"));
  const auto wall_material = materials.add(read_material(prm, "Wall material", "wall"));
  {
    // Particle-wall friction is the wall material's (the tilting-plate value for coke).
    dem::PairOverride o;
    o.material_a = "particle";
    o.material_b = "wall";
    o.friction = materials[wall_material].friction;
    materials.add_override(o);
  }
  materials.finalize();
  double duration = 0;
  dem::SimulationSettings settings = read_time(prm, &duration);
  settings.contact = read_contact(prm);

  // --- Build the scene.
  std::vector<dem::Wall> walls = container == "box"
                                     ? dem::make_box(width, depth, height, wall_material, false)
                                     : dem::make_cylinder(diameter, height, wall_material);
  prm.enter_subsection("Time");
  const double density_scale = prm.get_double("density_scale");
  prm.leave_subsection();
  dem::ParticleSystem system(materials, density_scale);
  dem::LatticeInsertion how;
  how.count = count;
  how.seed = seed;
  how.spacing_factor = spacing;
  // Insertion box: inside the container (for the cylinder, the inscribed square).
  dem::InsertionBox box;
  if (container == "box") {
    box = {dem::Vec3(0, 0, 0), dem::Vec3(width, depth, height)};
  } else {
    const double half = 0.5 * diameter / std::sqrt(2.0);
    box = {dem::Vec3(-half, -half, 0), dem::Vec3(half, half, height)};
  }
  std::vector<dem::ClumpTemplate> shapes;
  if (clumps) {
    for (int k = 0; k < n_shapes; ++k)
      shapes.push_back(dem::random_clump(per_clump, 0.5 * d_max, spread, seed * 1000 + k));
    dem::insert_clumps(system, box, how, shapes, particle);
  } else {
    dem::insert_spheres(system, box, how, 0.5 * d_min, 0.5 * d_max, particle);
  }
  dem::Simulation sim(system, std::move(walls), settings);
  if (!out.restart_from.empty())
    dem::io::load_checkpoint(sim, out.restart_from);
  else
    sim.setup();  // validates the scene (time step, walls, overlaps)

  if (stop_for_check(context, dem::cat(system.n_bodies(), " bodies, time step ", sim.settings().time_step, " s")))
    return 0;

  // --- Run, writing snapshots and checkpoints.
  dem::io::RunDirectory dir(out.directory, "pour");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.record("bodies", system.n_bodies());
  dir.record("spheres", system.n_spheres());
  dir.record("clumps", system.n_clumps());
  dir.record("density_scale", system.density_scale());
  dir.record("critical_time_step_s", sim.critical_time_step());
  dir.record("contact_model", sim.settings().contact.describe());
  if (clumps) {
    dem::io::Json volume_errors = dem::io::Json::array();
    for (const auto& s : shapes) volume_errors.push(s.volume_error);
    dir.record("clump_volume_relative_error", volume_errors);
  }
  const double weight = system.total_mass() * settings.gravity.norm();
  const std::size_t floor = dem::find_wall(sim.walls(), "floor");

  dem::io::CsvTable history({"time_s", "kinetic_energy_J", "contacts", "floor_force_N",
                             "weight_N", "neighbor_builds"});
  // Force exerted by the bed on every wall (and the normal stress where an area is defined).
  std::vector<std::string> wall_columns = {"time_s"};
  for (const auto& w : sim.walls())
    for (const char* c : {"_fx_N", "_fy_N", "_fz_N"}) wall_columns.push_back(w.name() + c);
  dem::io::CsvTable wall_history(wall_columns);
  dem::io::PvdSeries series(dir.file("spheres.pvd"));
  int snapshot = 0;
  auto write_snapshot = [&] {
    char name[64];
    std::snprintf(name, sizeof name, "spheres_%04d.vtu", snapshot++);
    dem::io::write_spheres_vtu(sim, dir.file(name));
    series.add(sim.time(), dir.file(name));
  };
  auto record = [&] {
    std::vector<double> wall_row = {sim.time()};
    for (const auto& w : sim.walls()) wall_row.insert(wall_row.end(), {w.force.x(), w.force.y(), w.force.z()});
    wall_history.add_row(wall_row);
    history.add_row({sim.time(), system.kinetic_energy(), double(sim.contacts().size()),
                     -sim.walls()[floor].force.z(), weight, double(sim.neighbors().n_builds())});
  };

  const double dt = sim.settings().time_step;  // after setup: the automatic step is resolved
  dir.record("time_step_s", dt);
  const std::uint64_t end_step = std::uint64_t(std::llround(duration / dt));
  const std::uint64_t snapshot_every =
      out.snapshot_interval > 0 ? std::max<std::uint64_t>(1, std::llround(out.snapshot_interval / dt)) : 0;
  const std::uint64_t checkpoint_every =
      out.checkpoint_interval > 0 ? std::max<std::uint64_t>(1, std::llround(out.checkpoint_interval / dt)) : 0;
  const std::uint64_t record_every = std::max<std::uint64_t>(1, end_step / 200);

  dir.start_phase("simulate");
  dem::io::Progress progress("pour", duration, context.quiet);
  record();
  if (snapshot_every) write_snapshot();
  try {
    while (sim.step_count() < end_step) {
      sim.step();
      const std::uint64_t k = sim.step_count();
      if (k == nan_after_step) {  // Testing/nan_after_step: body 0 (a clump, or sphere 0)
        if (system.n_clumps() > 0) system.clumps.velocity[0].x() = std::nan("");
        else system.spheres.velocity[0].x() = std::nan("");
      }
      if (k % record_every == 0) record();
      if (snapshot_every && k % snapshot_every == 0) write_snapshot();
      if (checkpoint_every && k % checkpoint_every == 0)
        dem::io::save_checkpoint(sim, dir.file("checkpoint.h5"));
      progress.update(sim.time());
    }
  } catch (const dem::SimulationError& e) {
    // The last good checkpoint (if any) stays; record what happened.
    progress.finish();
    history.write(dir.file("history.csv"));
    wall_history.write(dir.file("walls.csv"));
    dir.fail(e.what());
    throw;
  }
  progress.finish();
  dir.start_phase("output");
  if (!snapshot_every || sim.step_count() % snapshot_every != 0) write_snapshot();  // final state
  dem::io::write_contacts_vtu(sim, dir.file("contacts.vtu"));
  if (clumps) dem::io::write_clumps_vtu(sim, dir.file("clumps.vtu"));
  dem::io::save_checkpoint(sim, dir.file("state.h5"));
  history.write(dir.file("history.csv"), {"anode pour: time series of the settling bed"});
  wall_history.write(dir.file("walls.csv"), {"force exerted by the particles on each wall [N]"});

  const double floor_force = -sim.walls()[floor].force.z();  // load the bed puts on the floor
  const auto contacts = sim.contacts();
  dir.record("final_kinetic_energy_J", system.kinetic_energy());
  dir.record("final_contacts", contacts.size());
  dir.record("floor_force_N", floor_force);
  dir.record("bed_weight_N", weight);
  dir.record("neighbor_builds", sim.neighbors().n_builds());
  for (const char* f : {"spheres.pvd", "contacts.vtu", "state.h5", "history.csv", "walls.csv"})
    dir.add_output(f);
  dir.finish();

  std::cout << std::setprecision(5) << "anode pour: " << system.n_bodies() << " bodies ("
            << system.n_spheres() << " spheres), t = " << sim.time() << " s, "
            << contacts.size() << " contacts, kinetic energy " << system.kinetic_energy()
            << " J\n  floor load " << floor_force << " N, bed weight " << weight
            << " N (ratio " << floor_force / weight
            << (floor_force < weight ? "; the side walls carry the rest through friction"
                                     : "; above 1: the wall friction holds the bed down, or it still moves")
            << ")\n  output: "
            << dir.path().string()
            << '\n';
  return 0;
}

}  // namespace

Command pour_command() {
  return {"pour", "pour and settle spheres or clumps in a box or cylinder (DEM)",
          "Inserts bodies on a loose lattice inside a box or cylinder, lets them fall and settle "
          "under gravity, and writes VTK snapshots (spheres.pvd), the contact network "
          "(contacts.vtu), an HDF5 state/checkpoint (state.h5), a time series (history.csv) and "
          "run.json. The floor force is compared with the bed weight.",
          declare, run};
}

}  // namespace anode
