#include "dem/scenes/pitch_compaction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "dem/core/error.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/clump_library.h"
#include "dem/particles/insertion.h"
#include "dem/particles/material.h"
#include "dem/particles/particle_system.h"
#include "dem/scenes/dsr.h"
#include "dem/walls/servo.h"
#include "dem/walls/wall.h"

namespace dem {

namespace {

real uniform01(std::mt19937_64& rng) { return real(rng() >> 11) * (1.0 / 9007199254740992.0); }

void validate_phases(const CokePhase& coke, const BinderPhase& binder, bool need_binder_mass) {
  if (coke.shapes.empty()) throw InputError("coke: at least one clump shape is needed");
  for (std::size_t k = 0; k < coke.shapes.size(); ++k)
    if (coke.shapes[k].members.empty() || !(coke.shapes[k].volume > 0))
      throw InputError(cat("coke: clump shape ", k, " has no members or no volume"));
  if (!(coke.diameter_min > 0) || !(coke.diameter_max >= coke.diameter_min))
    throw InputError(cat("coke: diameters ", coke.diameter_min, " - ", coke.diameter_max, " m: need 0 < min <= max"));
  if (!(coke.density > 0) || !(coke.contact_stiffness > 0) || !(coke.friction >= 0) || !(coke.wall_friction >= 0) ||
      !(coke.restitution > 0 && coke.restitution <= 1))
    throw InputError(cat("coke: density ", coke.density, " kg/m^3, stiffness ", coke.contact_stiffness,
                         " N/m, friction ", coke.friction, "/", coke.wall_friction, ", restitution ",
                         coke.restitution, ": need density > 0, stiffness > 0, friction >= 0, restitution in (0, 1]"));
  if (!binder.burgers.normal.valid() || !binder.burgers.tangential.valid())
    throw InputError(cat(binder.name, ": the four Burger's elements must be > 0"));
  if (!(binder.density > 0) || !(binder.element_radius > 0) || !(binder.density_scale > 0) ||
      !(binder.friction >= 0) || (need_binder_mass && !(binder.mass > 0)))
    throw InputError(cat(binder.name, ": density ", binder.density, " kg/m^3, element radius ", binder.element_radius,
                         " m, mass ", binder.mass, " kg, density scale ", binder.density_scale,
                         ": need all > 0 (friction >= 0)"));
}

// Materials: 0 coke (linear, pair k = contact_stiffness by the series rule), 1 binder
// (Burger's), 2 wall (coke-wall pair overridden to k and the wall friction; binder-wall
// Burger's with the binder's values). `coke_density` is the dynamics density of the grains.
// `coke_wall_restitution` < 0: the coke's restitution.
MaterialTable make_materials(const CokePhase& coke, const BinderPhase& binder, real coke_density,
                             real coke_wall_restitution = -1) {
  MaterialTable table;
  Material c;
  c.name = "coke";
  c.density = coke_density;
  c.normal_stiffness = c.tangential_stiffness = 2 * coke.contact_stiffness;
  c.friction = coke.friction;
  c.restitution = coke.restitution;
  Material b;
  b.name = binder.name.empty() ? "binder" : binder.name;
  if (b.name == "coke" || b.name == "wall") b.name = "binder";
  b.density = binder.density * binder.density_scale;
  b.friction = binder.friction;
  b.burgers = binder.burgers;
  Material w;
  w.name = "wall";
  w.normal_stiffness = w.tangential_stiffness = 2 * coke.contact_stiffness;
  w.friction = coke.wall_friction;
  w.restitution = coke.restitution;
  table.add(c);
  table.add(b);
  table.add(w);
  PairOverride cw;
  cw.material_a = "coke";
  cw.material_b = "wall";
  cw.normal_stiffness = cw.tangential_stiffness = coke.contact_stiffness;
  cw.friction = coke.wall_friction;
  if (coke_wall_restitution >= 0) cw.restitution = coke_wall_restitution;
  table.add_override(cw);
  table.finalize();
  return table;
}

// Random sequential addition with overlap checks (clumps by bounding sphere, then members).
struct Placement {
  struct Body {
    Vec3 centre;
    real bound;
    std::vector<Vec3> spheres;
    std::vector<real> radii;
  };
  std::vector<Body> bodies;
  bool free(const Body& b) const {
    for (const Body& o : bodies) {
      const real reach = o.bound + b.bound;
      if ((o.centre - b.centre).squaredNorm() >= reach * reach) continue;
      for (std::size_t i = 0; i < b.spheres.size(); ++i)
        for (std::size_t j = 0; j < o.spheres.size(); ++j) {
          const real r = b.radii[i] + o.radii[j];
          if ((b.spheres[i] - o.spheres[j]).squaredNorm() < r * r) return false;
        }
    }
    return true;
  }
};

Placement::Body clump_body(const ClumpTemplate& shape, const Vec3& position, const Quat& q) {
  Placement::Body b{position, shape.bounding_radius, {}, {}};
  for (const auto& m : shape.members) {
    b.spheres.push_back(position + q * m.centre);
    b.radii.push_back(m.radius);
  }
  return b;
}

bool inside(const Placement::Body& b, const Vec3& lo, const Vec3& hi) {
  for (std::size_t i = 0; i < b.spheres.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (b.spheres[i][a] - b.radii[i] < lo[a] || b.spheres[i][a] + b.radii[i] > hi[a]) return false;
  return true;
}

// Diameters drawn uniformly in [d_min, d_max] until the mass is closest to the target, sorted
// from the largest (placed first).
std::vector<real> grain_diameters(const CokePhase& coke, real target_mass, std::mt19937_64& rng) {
  std::vector<real> d;
  real m = 0;
  for (;;) {
    const real di = coke.diameter_min + (coke.diameter_max - coke.diameter_min) * uniform01(rng);
    const real mi = coke.density * pi / 6 * di * di * di;
    if (std::abs(m + mi - target_mass) >= std::abs(m - target_mass)) break;
    d.push_back(di);
    m += mi;
  }
  std::sort(d.begin(), d.end(), std::greater<>());
  return d;
}

std::vector<Wall> box_walls(real wx, real wy, real z_top, bool top_faces_down, real z_bottom = 0) {
  std::vector<Wall> walls;
  walls.emplace_back("floor", PlaneGeometry{Vec3(0, 0, z_bottom), Vec3::UnitZ()}, 2);
  walls.emplace_back("x_min", PlaneGeometry{Vec3(0, 0, 0), Vec3::UnitX()}, 2);
  walls.emplace_back("x_max", PlaneGeometry{Vec3(wx, 0, 0), -Vec3::UnitX()}, 2);
  walls.emplace_back("y_min", PlaneGeometry{Vec3(0, 0, 0), Vec3::UnitY()}, 2);
  walls.emplace_back("y_max", PlaneGeometry{Vec3(0, wy, 0), -Vec3::UnitY()}, 2);
  walls.emplace_back("top", PlaneGeometry{Vec3(0, 0, z_top), top_faces_down ? Vec3(-Vec3::UnitZ()) : Vec3(Vec3::UnitZ())}, 2);
  return walls;
}

real wall_height(const Wall& w) { return std::get<PlaneGeometry>(w.geometry()).point.z(); }

}  // namespace

real sample_porosity(real solid_volume, real area, real height) {
  if (!(area > 0) || !(height > 0)) throw InputError(cat("porosity: area ", area, " m^2, height ", height, " m must be > 0"));
  return 1 - solid_volume / (area * height);
}

CompactionResult run_vibro_compaction(const CompactionBox& box, const CokePhase& coke, const BinderPhase& binder,
                                      const CompactionProtocol& p, const std::function<void(double)>& progress) {
  validate_phases(coke, binder, true);
  if (!(box.width_x > 0) || !(box.width_y > 0) || !(box.height > 0))
    throw InputError(cat("compaction box ", box.width_x, " x ", box.width_y, " x ", box.height, " m: need sizes > 0"));
  if (!(coke.mass > 0)) throw InputError("coke: mass must be > 0");
  if (!(p.settle_time >= 0) || !(p.load_time > 0) || !(p.top_stress > 0) || !(p.frequency >= 0) ||
      !(p.amplitude >= 0) || !(p.vibration_time >= 0) || !(p.servo_gain >= 0) || !(p.servo_response_time > 0) ||
      !(p.max_plate_speed > 0) || !(p.time_step_fraction > 0 && p.time_step_fraction <= 0.5) ||
      !(p.record_interval > 0))
    throw InputError(cat("compaction protocol: settle ", p.settle_time, " s, load ", p.load_time, " s, stress ",
                         p.top_stress, " Pa, ", p.frequency, " Hz, amplitude ", p.amplitude, " m, vibration ",
                         p.vibration_time, " s, time step fraction ", p.time_step_fraction,
                         ": need times >= 0 (load > 0), stress > 0, fraction in (0, 0.5]"));
  if (2 * coke.diameter_max > std::min(box.width_x, box.width_y))
    throw InputError(cat("compaction box ", box.width_x * 1e3, " x ", box.width_y * 1e3,
                         " mm is narrower than two of the largest grains (", coke.diameter_max * 1e3, " mm)"));

  std::mt19937_64 rng(p.seed);
  CompactionResult out;
  // --- Sample: grain sizes and element count.
  const std::vector<real> diameters = grain_diameters(coke, coke.mass, rng);
  const real r = binder.element_radius;
  const real v_element = 4.0 / 3.0 * pi * r * r * r;
  const std::size_t n_elements = std::size_t(std::llround(binder.mass / (binder.density * v_element)));
  std::vector<ClumpTemplate> unit;
  for (const auto& s : coke.shapes) unit.push_back(scaled_to_volume(s, pi / 6));

  // --- Placement in the box, raised by 10 % whenever an object does not fit.
  real height = box.height;
  Placement placement;
  std::vector<ClumpTemplate> shapes;
  std::vector<std::uint32_t> shape_ids;
  std::vector<Vec3> positions;
  std::vector<Quat> orientations;
  std::vector<Vec3> elements;
  const int attempts = 3000;
  for (const real d : diameters) {
    const std::size_t s = std::size_t(rng() % unit.size());
    const ClumpTemplate shape = scaled(unit[s], d);
    for (bool placed = false; !placed;) {
      for (int a = 0; a < attempts && !placed; ++a) {
        const Quat q = random_rotation(rng);
        const Vec3 x(box.width_x * uniform01(rng), box.width_y * uniform01(rng), height * uniform01(rng));
        const Placement::Body b = clump_body(shape, x, q);
        if (!inside(b, Vec3::Zero(), Vec3(box.width_x, box.width_y, height)) || !placement.free(b)) continue;
        placement.bodies.push_back(b);
        shapes.push_back(shape);
        shape_ids.push_back(std::uint32_t(s));
        positions.push_back(x);
        orientations.push_back(q);
        placed = true;
      }
      if (!placed) height *= 1.1;
      if (height > 100 * box.height) throw InputError("compaction: the grains do not fit the box");
    }
  }
  for (std::size_t k = 0; k < n_elements; ++k) {
    for (bool placed = false; !placed;) {
      for (int a = 0; a < attempts && !placed; ++a) {
        const Vec3 x(r + (box.width_x - 2 * r) * uniform01(rng), r + (box.width_y - 2 * r) * uniform01(rng),
                     r + (height - 2 * r) * uniform01(rng));
        const Placement::Body b{x, r, {x}, {r}};
        if (!placement.free(b)) continue;
        placement.bodies.push_back(b);
        elements.push_back(x);
        placed = true;
      }
      if (!placed) height *= 1.1;
      if (height > 100 * box.height) throw InputError("compaction: the binder elements do not fit the box");
    }
  }
  out.placement_height = height;

  // --- System, walls, time step.
  const MaterialTable materials = make_materials(coke, binder, coke.density);
  ParticleSystem system(materials, 1.0);
  for (std::size_t c = 0; c < shapes.size(); ++c) {
    system.add_clump(shapes[c], shape_ids[c], positions[c], orientations[c], 0);
    out.coke_volume += shapes[c].volume;
  }
  for (const Vec3& x : elements) system.add_sphere(x, r, 1);
  out.clumps = shapes.size();
  out.coke_spheres = system.n_spheres() - elements.size();
  out.binder_elements = elements.size();
  out.binder_volume = real(elements.size()) * v_element;
  out.coke_mass = coke.density * out.coke_volume;
  out.binder_mass = binder.density * out.binder_volume;
  const real solid = out.coke_volume + out.binder_volume;
  const real area = box.width_x * box.width_y;

  SimulationSettings settings;
  settings.time_step_safety = 1e6;  // dsr_critical_time_step (per contact class) is the check
  out.critical_time_step = dsr_critical_time_step(system);
  settings.time_step = p.time_step_fraction * out.critical_time_step;
  if (p.frequency > 0) settings.time_step = std::min(settings.time_step, 1 / (200 * p.frequency));
  const real dt = settings.time_step;
  out.time_step = dt;
  Simulation sim(system, box_walls(box.width_x, box.width_y, height + 2 * r, true), settings);
  sim.setup();
  out.total_mass_start = system.total_mass();
  const std::size_t top = 5;

  const real cycles = p.frequency > 0 ? std::round(p.vibration_time * p.frequency) : 0;
  out.vibration_time = p.frequency > 0 ? cycles / p.frequency : 0;
    const std::uint64_t n_settle = std::uint64_t(std::llround(p.settle_time / dt));
  const std::uint64_t n_load = n_settle + std::uint64_t(std::llround(p.load_time / dt));
  const std::uint64_t n_end = n_load + std::uint64_t(std::llround(out.vibration_time / dt));
  const std::uint64_t record_every = std::max<std::uint64_t>(1, std::uint64_t(std::llround(p.record_interval / dt)));
  const std::uint64_t last_cycle_from =
      p.frequency > 0 && cycles > 0 ? n_end - std::min(n_end - n_load, std::uint64_t(std::llround(1 / (p.frequency * dt))))
                                    : n_load - (n_load - n_settle) / 2;
  const std::uint64_t stress_from = n_load + (n_end - n_load) / 2;

  auto plate_height = [&] { return wall_height(sim.walls()[top]) - wall_height(sim.walls()[0]); };
  auto record = [&](int phase) {
    const real h = plate_height();
    out.history.push_back({sim.time(), real(phase), h, sim.walls()[top].normal_stress(), 1 - solid / (area * h),
                           system.kinetic_energy()});
  };
  record(0);
  real porosity_sum = 0, stress_sum = 0, stress_sq = 0;
  std::uint64_t porosity_n = 0, stress_n = 0;
  for (std::uint64_t k = 0; k < n_end; ++k) {
    if (k == n_settle) {  // the plate comes down and holds the stress
      real top_of_bed = 0;
      for (std::size_t i = 0; i < system.n_spheres(); ++i)
        top_of_bed = std::max(top_of_bed, system.spheres.position[i].z() + system.spheres.radius[i]);
      out.settled_height = top_of_bed;
      real d_mean = 0;
      for (const real d : diameters) d_mean += d / real(diameters.size());
      WallMotion m;
      m.kind = WallMotion::Kind::servo;
      m.axis = -Vec3::UnitZ();
      m.target_stress = p.top_stress;
      m.area = area;
      m.max_speed = p.max_plate_speed;
      m.servo_gain = p.servo_gain > 0 ? p.servo_gain
                                      : bed_servo_gain(area, coke.contact_stiffness, std::sqrt(area), d_mean,
                                                       std::max(top_of_bed, d_mean), p.servo_response_time);
      m.servo_integral_time = 20 * p.servo_response_time;
      out.servo_gain = m.servo_gain;
      sim.walls()[top].motion() = m;
    }
    if (k == n_load) {
      out.porosity_before_vibration = 1 - solid / (area * plate_height());
      if (cycles > 0)
        for (std::size_t w = 0; w < top; ++w) {
          WallMotion m;
          m.kind = WallMotion::Kind::sinusoidal;
          m.axis = Vec3::UnitZ();
          m.amplitude = p.amplitude;
          m.frequency = p.frequency;
          m.phase = -2 * pi * p.frequency * sim.time();  // starts at the rest position
          sim.walls()[w].motion() = m;
        }
    }
    sim.step();
    if (k + 1 >= last_cycle_from && k + 1 <= (cycles > 0 ? n_end : n_load)) {
      porosity_sum += 1 - solid / (area * plate_height());
      ++porosity_n;
    }
    if (k + 1 >= stress_from && k + 1 > n_load) {
      const real s = sim.walls()[top].normal_stress();
      stress_sum += s;
      stress_sq += s * s;
      ++stress_n;
    }
    if ((k + 1) % record_every == 0) record(k + 1 <= n_settle ? 0 : (k + 1 <= n_load ? 1 : 2));
    if (progress && k % 2000 == 0) progress(double(k) / double(n_end));
  }
  for (std::size_t w = 0; w < top; ++w) sim.walls()[w].motion() = WallMotion{};
  out.steps = sim.step_count();
  out.plate_height = plate_height();
  out.porosity = 1 - solid / (area * out.plate_height);
  out.porosity_last_cycle = porosity_n ? porosity_sum / real(porosity_n) : out.porosity;
  if (stress_n) {
    out.stress_mean = stress_sum / real(stress_n);
    out.stress_rms = std::sqrt(std::max<real>(0, stress_sq / real(stress_n) - out.stress_mean * out.stress_mean));
  } else {
    out.stress_mean = sim.walls()[top].normal_stress();
  }
  const real floor_z = wall_height(sim.walls()[0]), top_z = wall_height(sim.walls()[top]);
  for (std::size_t i = 0; i < system.n_spheres(); ++i) {
    if (system.spheres.clump[i] >= 0) continue;
    const Vec3& x = system.spheres.position[i];
    if (x.x() < 0 || x.x() > box.width_x || x.y() < 0 || x.y() > box.width_y || x.z() < floor_z || x.z() > top_z)
      ++out.outside;
  }
  for (std::size_t c = 0; c < system.n_clumps(); ++c) {
    const Vec3& x = system.clumps.position[c];
    if (x.x() < 0 || x.x() > box.width_x || x.y() < 0 || x.y() > box.width_y || x.z() < floor_z || x.z() > top_z)
      ++out.outside;
  }
  out.total_mass_end = system.total_mass();
  record(2);
  return out;
}

// ---------------------------------------------------------------------------------------------

void count_penetration(const ParticleSystem& system, std::uint16_t pitch_material, real grain_bottom, real grain_top,
                       std::size_t* penetrated, std::size_t* above, std::size_t* pair_contacts,
                       std::size_t* sphere_contacts) {
  std::size_t n_pen = 0, n_above = 0, n_pairs = 0, n_spheres = 0;
  const auto& s = system.spheres;
  const auto& c = system.clumps;
  std::vector<real> bound(c.size(), 0);
  for (std::size_t k = 0; k < c.size(); ++k)
    for (index_t m = c.first_member[k]; m < c.first_member[k] + c.n_members[k]; ++m)
      bound[k] = std::max(bound[k], (s.position[m] - c.position[k]).norm() + s.radius[m]);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.clump[i] >= 0 || s.material[i] != pitch_material) continue;
    const Vec3& x = s.position[i];
    if (x.z() > grain_bottom) ++n_pen;
    if (x.z() > grain_top) ++n_above;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const real reach = bound[k] + s.radius[i];
      if ((x - c.position[k]).squaredNorm() >= reach * reach) continue;
      std::size_t touching = 0;
      for (index_t m = c.first_member[k]; m < c.first_member[k] + c.n_members[k]; ++m) {
        const real rr = s.radius[i] + s.radius[m];
        if ((x - s.position[m]).squaredNorm() < rr * rr) ++touching;
      }
      n_spheres += touching;
      if (touching) ++n_pairs;
    }
  }
  if (penetrated) *penetrated = n_pen;
  if (above) *above = n_above;
  if (pair_contacts) *pair_contacts = n_pairs;
  if (sphere_contacts) *sphere_contacts = n_spheres;
}

PenetrationResult run_penetration(const PenetrationSetup& setup, const CokePhase& coke, const BinderPhase& pitch,
                                  const std::function<void(double)>& progress) {
  validate_phases(coke, pitch, false);
  const PenetrationSetup& p = setup;
  const real r = pitch.element_radius;
  if (!(p.box_x > 0) || !(p.box_y > 0) || !(p.box_z > 0) || p.grains < 1 || !(p.grain_layer_thickness > 0) ||
      !(p.fixed_density > 0) || !(p.pitch_layer_thickness >= 2 * r) || !(p.lattice_overlap >= 0 && p.lattice_overlap < 0.2) ||
      !(p.top_stress > 0) || !(p.duration > 0) || !(p.max_plate_speed > 0) || !(p.servo_gain >= 0) ||
      !(p.time_step_fraction > 0 && p.time_step_fraction <= 0.5) || !(p.record_interval > 0))
    throw InputError(cat("penetration: box ", p.box_x, " x ", p.box_y, " x ", p.box_z, " m, ", p.grains,
                         " grains, pitch layer ", p.pitch_layer_thickness, " m, stress ", p.top_stress, " Pa, duration ",
                         p.duration, " s: need positive sizes, >= 1 grain, a layer of at least one element, "
                         "overlap in [0, 0.2), time step fraction in (0, 0.5]"));
  const bool stress_push = p.push == PenetrationSetup::Push::stress;
  if (stress_push && (!(p.hold_time > 0) || !(p.servo_response_time > 0) ||
                      !(p.stress_tolerance > 0 && p.stress_tolerance < 1)))
    throw InputError(cat("penetration, stress push: hold time ", p.hold_time, " s, servo response time ",
                         p.servo_response_time, " s, tolerance ", p.stress_tolerance,
                         ": need hold and response time > 0, tolerance in (0, 1)"));
  const real slab_lo = p.grain_layer_centre - 0.5 * p.grain_layer_thickness;
  const real slab_hi = p.grain_layer_centre + 0.5 * p.grain_layer_thickness;
  if (!(slab_lo > p.pitch_layer_thickness) || !(slab_hi < p.box_z))
    throw InputError(cat("penetration: the grain slab [", slab_lo * 1e3, ", ", slab_hi * 1e3,
                         "] mm must lie above the pitch layer (", p.pitch_layer_thickness * 1e3,
                         " mm) and below the lid (", p.box_z * 1e3, " mm)"));
  std::mt19937_64 rng(p.seed);
  std::vector<ClumpTemplate> unit;
  for (const auto& s : coke.shapes) unit.push_back(scaled_to_volume(s, pi / 6));
  // Grains: random sequential addition in the slab, largest first.
  std::vector<real> diameters;
  for (std::size_t k = 0; k < p.grains; ++k)
    diameters.push_back(coke.diameter_min + (coke.diameter_max - coke.diameter_min) * uniform01(rng));
  std::sort(diameters.begin(), diameters.end(), std::greater<>());
  Placement placement;
  std::vector<ClumpTemplate> shapes;
  std::vector<std::uint32_t> ids;
  std::vector<Vec3> positions;
  std::vector<Quat> orientations;
  for (const real d : diameters) {
    const std::size_t s = std::size_t(rng() % unit.size());
    const ClumpTemplate shape = scaled(unit[s], d);
    bool placed = false;
    for (int a = 0; a < 20000 && !placed; ++a) {
      const Quat q = random_rotation(rng);
      const Vec3 x(p.box_x * uniform01(rng), p.box_y * uniform01(rng), slab_lo + p.grain_layer_thickness * uniform01(rng));
      const Placement::Body b = clump_body(shape, x, q);
      if (!inside(b, Vec3(0, 0, slab_lo), Vec3(p.box_x, p.box_y, slab_hi)) || !placement.free(b)) continue;
      placement.bodies.push_back(b);
      shapes.push_back(shape);
      ids.push_back(std::uint32_t(s));
      positions.push_back(x);
      orientations.push_back(q);
      placed = true;
    }
    if (!placed)
      throw InputError(cat("penetration: grain ", shapes.size() + 1, " of ", p.grains, " does not fit the slab of ",
                           p.grain_layer_thickness * 1e3, " mm; thicken it or use fewer or smaller grains"));
  }
  // The plate against a fixed grain: undamped (restitution 1). The damping of a restitution < 1
  // scales with sqrt(m k), and with the fixed grains' 1e15 kg/m^3 it would put ~1e4 N on the
  // plate at 0.1 m/s (seen as 1e5 kPa spikes when a stress push first meets the grains).
  const MaterialTable materials = make_materials(coke, pitch, p.fixed_density, 1.0);
  ParticleSystem system(materials, 1.0);
  for (std::size_t c = 0; c < shapes.size(); ++c) system.add_clump(shapes[c], ids[c], positions[c], orientations[c], 0);
  PenetrationResult out;
  out.grains = shapes.size();
  out.grain_spheres = system.n_spheres();
  out.grain_bottom = std::numeric_limits<real>::infinity();
  out.grain_top = -std::numeric_limits<real>::infinity();
  for (std::size_t i = 0; i < system.n_spheres(); ++i) {
    out.grain_bottom = std::min(out.grain_bottom, system.spheres.position[i].z() - system.spheres.radius[i]);
    out.grain_top = std::max(out.grain_top, system.spheres.position[i].z() + system.spheres.radius[i]);
  }
  // Pitch: simple cubic lattice of spacing d = 2R (1 - overlap) (thesis: 21 layers of 0.8 mm
  // for 16.8 mm), centred in the section; the first layer overlaps the plate like a neighbour.
  const real d = 2 * r * (1 - p.lattice_overlap);
  const real wx = p.pitch_layer_width_x > 0 ? std::min(p.pitch_layer_width_x, p.box_x) : p.box_x;
  const real wy = p.pitch_layer_width_y > 0 ? std::min(p.pitch_layer_width_y, p.box_y) : p.box_y;
  const int nx = std::max(1, int(std::floor((wx - 2 * r) / d + 1e-9)) + 1);
  const int ny = std::max(1, int(std::floor((wy - 2 * r) / d + 1e-9)) + 1);
  const int nz = std::max(1, int(std::floor(p.pitch_layer_thickness / d + 1e-9)));
  const real x0 = 0.5 * (p.box_x - (nx - 1) * d), y0 = 0.5 * (p.box_y - (ny - 1) * d);
  const real z0 = r * (1 - p.lattice_overlap);
  const std::uint16_t pitch_material = 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) system.add_sphere(Vec3(x0 + i * d, y0 + j * d, z0 + k * d), r, pitch_material);
  out.elements = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);

  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  settings.time_step_safety = 1e6;
  settings.time_step = p.time_step_fraction * dsr_critical_time_step(system);
  out.time_step = settings.time_step;
  // Plate (z = 0, pushing up), side walls, lid at box_z.
  std::vector<Wall> walls = box_walls(p.box_x, p.box_y, p.box_z, true);
  WallMotion m;
  m.kind = WallMotion::Kind::servo;
  m.axis = Vec3::UnitZ();
  m.target_stress = p.top_stress;
  m.area = p.box_x * p.box_y;
  m.max_speed = p.max_plate_speed;
  if (!stress_push) {
    m.servo_gain = p.servo_gain > 0 ? p.servo_gain : p.max_plate_speed / p.top_stress;
  } else {
    // Gain A / (K tau), K the stiffest resistance the plate meets: the pitch layer's
    // instantaneous (Maxwell) stiffness (nx ny columns of nz contacts of 4 R Km in series) or
    // one fixed grain touching the plate (the coke-wall pair, k = contact_stiffness), whichever
    // is larger, so that the loop stays stable once the pitch has flowed aside and the grains
    // carry the plate; the integral (10 tau) supplies the creep speed.
    const real k_column = 4 * r * pitch.burgers.normal.maxwell_stiffness / real(nz);
    const real k_resist = std::max(real(nx) * real(ny) * k_column, coke.contact_stiffness);
    m.servo_gain = p.servo_gain > 0 ? p.servo_gain : m.area / (k_resist * p.servo_response_time);
    m.servo_integral_time = 10 * p.servo_response_time;
    // Approach at the speed cap: the integral starts full and is reset (walls/wall.cc) when the
    // stress first passes the target; from then on the PI servo holds it.
    m.servo_integral = p.max_plate_speed;
  }
  out.servo_gain = m.servo_gain;
  walls[0].motion() = m;
  Simulation sim(system, std::move(walls), settings);
  sim.setup();
  const std::vector<Vec3> grain_start = system.clumps.position;
  const std::uint64_t n_steps = std::uint64_t(std::llround(p.duration / settings.time_step));
  const std::uint64_t every = std::max<std::uint64_t>(1, std::uint64_t(std::llround(p.record_interval / settings.time_step)));
  real stress_sum = 0;
  std::uint64_t stress_n = 0;
  auto record = [&] {
    PenetrationRecord rec{sim.time(), wall_height(sim.walls()[0]), sim.walls()[0].normal_stress(), 0, 0, 0};
    count_penetration(system, pitch_material, out.grain_bottom, out.grain_top, &rec.penetrated, nullptr,
                      &rec.pitch_coke_contacts, &rec.pitch_coke_sphere_contacts);
    out.history.push_back(rec);
  };
  record();
  const real target = p.top_stress;
  // A failed step names the push's state (the plate, its stress, reached or not).
  auto step = [&] {
    try {
      sim.step();
    } catch (const SimulationError& e) {
      throw SimulationError(cat(e.what(), " [penetration: plate at ", wall_height(sim.walls()[0]) * 1e3,
                                " mm, plate stress ", sim.walls()[0].normal_stress() * 1e-3, " kPa, ",
                                out.reach_time > 0 ? "holding since t = " : "approaching",
                                out.reach_time > 0 ? std::to_string(out.reach_time) + " s" : std::string(), "]"));
    }
  };
  auto state_check = [&] {
    for (std::size_t i = 0; i < system.n_spheres(); ++i)
      if (!std::isfinite(system.spheres.position[i].squaredNorm()))
        throw SimulationError(cat("penetration: non-finite state at t = ", sim.time(), " s (sphere ", i,
                                  "); plate at ", wall_height(sim.walls()[0]) * 1e3, " mm, stress ",
                                  sim.walls()[0].normal_stress() * 1e-3, " kPa"));
  };
  if (!stress_push) {
    for (std::uint64_t k = 0; k < n_steps; ++k) {
      step();
      out.stress_max = std::max(out.stress_max, sim.walls()[0].normal_stress());
      if (k >= n_steps / 2) {
        stress_sum += sim.walls()[0].normal_stress();
        ++stress_n;
      }
      if ((k + 1) % every == 0) record();
      if (progress && k % 500 == 0) progress(double(k) / double(n_steps));
    }
  } else {
    // Approach: up to `duration` until the stress first reaches the band's lower edge.
    const std::uint64_t n_hold = std::max<std::uint64_t>(1, std::uint64_t(std::llround(p.hold_time / settings.time_step)));
    const double total = double(n_steps + n_hold);
    std::uint64_t k = 0;
    for (; k < n_steps; ++k) {
      step();
      const real sigma = sim.walls()[0].normal_stress();
      out.stress_max = std::max(out.stress_max, sigma);
      if ((k + 1) % every == 0) {
        record();
        state_check();
      }
      if (progress && k % 500 == 0) progress(double(k) / total);
      if (sigma >= (1 - p.stress_tolerance) * target) break;
    }
    if (k == n_steps) {
      state_check();
      throw SimulationError(cat("penetration: the plate stress did not reach ", target * 1e-3, " kPa (within ",
                                p.stress_tolerance * 100, " %) in ", p.duration, " s: largest ", out.stress_max * 1e-3,
                                " kPa, plate at ", wall_height(sim.walls()[0]) * 1e3, " mm; ",
                                "the pitch carries about Km = ", pitch.burgers.normal.maxwell_stiffness * 1e-3,
                                " kPa (its Maxwell springs), a larger stress only once the plate meets the fixed grains (lowest at ",
                                out.grain_bottom * 1e3, " mm; docs/rheology.md section 8): lengthen Protocol/duration_s, "
                                "raise the plate speed, or lower Protocol/stress_kPa"));
    }
    out.reach_time = sim.time();
    out.reach_plate_height = wall_height(sim.walls()[0]);
    count_penetration(system, pitch_material, out.grain_bottom, out.grain_top, &out.reach_penetrated, nullptr,
                      &out.reach_pitch_coke_contacts, nullptr);
    // Hold: the servo keeps the target while the pitch creeps.
    real sq = 0;
    std::uint64_t within = 0;
    out.hold_stress_min = std::numeric_limits<real>::infinity();
    out.hold_stress_max = -std::numeric_limits<real>::infinity();
    for (std::uint64_t h = 0; h < n_hold; ++h) {
      step();
      const real sigma = sim.walls()[0].normal_stress();
      out.stress_max = std::max(out.stress_max, sigma);
      stress_sum += sigma;
      sq += sigma * sigma;
      ++stress_n;
      if (std::abs(sigma / target - 1) <= p.stress_tolerance) ++within;
      out.hold_stress_min = std::min(out.hold_stress_min, sigma);
      out.hold_stress_max = std::max(out.hold_stress_max, sigma);
      if ((h + 1) % every == 0) {
        record();
        state_check();
      }
      if (progress && h % 500 == 0) progress((double(k) + double(h)) / total);
    }
    state_check();
    out.hold_time = real(n_hold) * settings.time_step;
    out.hold_stress_mean = stress_sum / real(stress_n);
    out.hold_stress_sd = std::sqrt(std::max<real>(0, sq / real(stress_n) - out.hold_stress_mean * out.hold_stress_mean));
    out.hold_within_tolerance = real(within) / real(n_hold);
    out.hold_plate_travel = wall_height(sim.walls()[0]) - out.reach_plate_height;
  }
  out.steps = sim.step_count();
  count_penetration(system, pitch_material, out.grain_bottom, out.grain_top, &out.penetrated, &out.above_layer,
                    &out.pitch_coke_contacts, &out.pitch_coke_sphere_contacts);
  out.plate_height = wall_height(sim.walls()[0]);
  out.stress_mean = stress_n ? stress_sum / real(stress_n) : 0;
  for (std::size_t c = 0; c < system.n_clumps(); ++c)
    out.max_grain_displacement = std::max(out.max_grain_displacement, (system.clumps.position[c] - grain_start[c]).norm());
  return out;
}

}  // namespace dem
