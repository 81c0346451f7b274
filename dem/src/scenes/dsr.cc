#include "dem/scenes/dsr.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dem/core/error.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/particle_system.h"
#include "dem/walls/servo.h"
#include "dem/walls/wall.h"

namespace dem {

std::pair<real, real> fit_sinusoid(const std::vector<real>& t, const std::vector<real>& y, real omega,
                                   real* residual) {
  Eigen::MatrixXd a(t.size(), 4);
  Eigen::VectorXd b(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    a.row(Eigen::Index(k)) << std::sin(omega * t[k]), std::cos(omega * t[k]), 1.0, t[k] - t.front();
    b(Eigen::Index(k)) = y[k];
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
  if (residual) *residual = std::sqrt((a * x - b).squaredNorm() / double(t.size()));
  // a sin + b cos = A sin(w t + phase), A = hypot(a, b), phase = atan2(b, a)
  return {std::hypot(x(0), x(1)), std::atan2(x(1), x(0))};
}

namespace {

void validate_sample(const DsrSample& sample) {
  const real r = sample.element_radius;
  if (!(r > 0) || !(sample.diameter > 4 * r) || !(sample.height > 2 * r))
    throw InputError(cat("DSR sample: element radius ", r, " m, diameter ", sample.diameter, " m, height ",
                         sample.height, " m: need diameter > 4 R and height > 2 R"));
  if (!(sample.overlap_fraction >= 0 && sample.overlap_fraction < 0.2))
    throw InputError(cat("DSR sample: overlap_fraction = ", sample.overlap_fraction, " must be in [0, 0.2)"));
  if (!(sample.coke_density > 0) || !(sample.coke_stiffness_ratio > 0) || !(sample.coke_friction >= 0))
    throw InputError(cat("DSR sample: coke density ", sample.coke_density, " kg/m^3, stiffness ratio ",
                         sample.coke_stiffness_ratio, ", friction ", sample.coke_friction,
                         ": need density > 0, ratio > 0, friction >= 0"));
}

}  // namespace

DsrDisc build_pitch_disc(const DsrSample& sample) {
  validate_sample(sample);
  const real r = sample.element_radius;
  DsrDisc disc;
  // hcp: triangular layers of spacing d, layer distance sqrt(2/3) d, ABAB stacking.
  const real d = 2 * r * (1 - sample.overlap_fraction);
  const real layer = std::sqrt(2.0 / 3.0) * d;
  const real disc_radius = 0.5 * sample.diameter;
  const int n_layers = std::max(2, int(std::floor((sample.height - d) / layer)) + 1);
  const real z0 = r - 0.5 * sample.overlap_fraction * 2 * r;  // overlaps the lower plate like a neighbour
  const int n_side = int(std::ceil(disc_radius / d)) + 2;
  for (int l = 0; l < n_layers; ++l) {
    const real shift_x = (l % 2) ? 0.5 * d : 0.0, shift_y = (l % 2) ? d / (2 * std::sqrt(3.0)) : 0.0;
    for (int j = -2 * n_side; j <= 2 * n_side; ++j)
      for (int i = -2 * n_side; i <= 2 * n_side; ++i) {
        const real x = (i + 0.5 * (j & 1)) * d + shift_x;
        const real y = j * d * std::sqrt(3.0) / 2 + shift_y;
        if (std::hypot(x, y) > disc_radius - r) continue;
        disc.sphere_centres.emplace_back(x, y, z0 + l * layer);
        disc.sphere_radii.push_back(r);
      }
  }
  disc.radius = disc_radius;
  disc.gap = z0 + (n_layers - 1) * layer + z0;
  disc.lattice_spacing = d;
  return disc;
}

real coke_pitch_rigid_scale(const DsrDisc& disc) {
  if (disc.clump_shapes.empty()) return 1;
  real sum_r = 0, sum_star = 0;    // over the touching pairs
  real all_r = 0, all_star = 0;    // every member against a full element (no touching pair)
  const real r_full = disc.sphere_radii.empty()
                          ? 0.5 * disc.lattice_spacing
                          : *std::max_element(disc.sphere_radii.begin(), disc.sphere_radii.end());
  for (std::size_t c = 0; c < disc.clump_shapes.size(); ++c) {
    const ClumpTemplate& shape = disc.clump_shapes[c];
    for (const auto& m : shape.members) {
      const Vec3 x = disc.clump_positions[c] + disc.clump_orientations[c] * m.centre;
      all_r += r_full;
      all_star += r_full * m.radius / (r_full + m.radius);
      for (std::size_t i = 0; i < disc.sphere_centres.size(); ++i) {
        const real rp = disc.sphere_radii[i];
        if ((disc.sphere_centres[i] - x).squaredNorm() >= (rp + m.radius) * (rp + m.radius)) continue;
        sum_r += rp;
        sum_star += rp * m.radius / (rp + m.radius);
      }
    }
  }
  return sum_star > 0 ? sum_r / sum_star : (all_star > 0 ? all_r / all_star : 1);
}

MaterialTable dsr_materials(const DsrSample& sample, real amplification, bool with_coke, real coke_pitch_scale) {
  const real r = sample.element_radius;
  // Materials: pitch (Burger's, dashpots divided by xi) and the plates (elastic; the
  // pitch-plate pair is Burger's with the pitch's values); coke (elastic, Burger's with pitch).
  MaterialTable materials;
  Material pitch;
  pitch.name = "pitch";
  pitch.density = sample.density;
  pitch.friction = 0.5;
  BurgersMaterial b = sample.pitch;
  for (auto* e : {&b.normal, &b.tangential}) {
    e->maxwell_viscosity /= amplification;
    e->kelvin_viscosity /= amplification;
  }
  pitch.burgers = b;
  Material plate;
  plate.name = "plate";
  plate.friction = 0.5;
  // The plates never touch each other; their own (linear) pair stiffness only enters the
  // critical time step, so it is set to the pitch's contact stiffness 4 R Km.
  plate.normal_stiffness = plate.tangential_stiffness = 4 * r * b.normal.maxwell_stiffness;
  const real coke_stiffness = sample.coke_stiffness_ratio * 4 * r * b.normal.maxwell_stiffness;
  Material coke;
  coke.name = "coke";
  coke.density = sample.coke_density;
  coke.friction = sample.coke_friction;
  coke.normal_stiffness = coke.tangential_stiffness = 2 * coke_stiffness;  // coke-coke pair: k_c (series)
  materials.add(pitch);
  materials.add(plate);
  if (!with_coke) {  // a pure pitch disc: the coke's stiffness must not enter its time step
    materials.finalize();
    return materials;
  }
  materials.add(coke);
  PairOverride coke_plate;
  coke_plate.material_a = "coke";
  coke_plate.material_b = "plate";
  coke_plate.normal_stiffness = coke_plate.tangential_stiffness = coke_stiffness;
  coke_plate.friction = sample.coke_friction;
  materials.add_override(coke_plate);
  if (!(coke_pitch_scale > 0)) throw InputError(cat("DSR: coke-pitch scale ", coke_pitch_scale, " must be > 0"));
  if (coke_pitch_scale != 1) {  // the coke is the rigid partner: the pitch's values, scaled
    PairOverride coke_pitch;
    coke_pitch.material_a = "coke";
    coke_pitch.material_b = "pitch";
    BurgersMaterial scaled = b;
    for (auto* e : {&scaled.normal, &scaled.tangential}) {
      e->maxwell_stiffness *= coke_pitch_scale;
      e->maxwell_viscosity *= coke_pitch_scale;
      e->kelvin_stiffness *= coke_pitch_scale;
      e->kelvin_viscosity *= coke_pitch_scale;
    }
    coke_pitch.burgers = scaled;
    materials.add_override(coke_pitch);
  }
  materials.finalize();
  return materials;
}

real dsr_critical_time_step(const ParticleSystem& system) {
  const MaterialTable& m = system.materials();
  real r_max = 0, m_min = std::numeric_limits<real>::infinity();
  for (std::size_t i = 0; i < system.n_spheres(); ++i)
    if (system.spheres.clump[i] < 0) {
      r_max = std::max(r_max, system.spheres.radius[i]);
      m_min = std::min(m_min, system.spheres.body_mass[i]);
    }
  real dt = burgers_critical_time_step(m, NormalModel::linear, r_max, m_min);
  if (system.n_clumps() == 0) {
    // A pure pitch disc: the simulation's own estimate (plates included), as before pastes.
    return std::min(dt, Simulation(const_cast<ParticleSystem&>(system), {}, SimulationSettings{}).critical_time_step());
  }
  // Coke: the linear pairs (coke-coke, coke-plate) on the lightest clump contact mass.
  real k_max = 0;
  for (std::size_t a = 0; a < m.size(); ++a)
    for (std::size_t b = 0; b < m.size(); ++b)
      if (m.pair(a, b).normal_model != NormalModel::burgers && (m[a].name == "coke" || m[b].name == "coke"))
        k_max = std::max({k_max, m.pair(a, b).normal_stiffness, m.pair(a, b).tangential_stiffness});
  real clump_mass = std::numeric_limits<real>::infinity();
  for (std::size_t c = 0; c < system.n_clumps(); ++c) {
    real lever = 0;
    const auto& cl = system.clumps;
    for (index_t s = cl.first_member[c]; s < cl.first_member[c] + cl.n_members[c]; ++s)
      lever = std::max(lever, system.spheres.body_offset[s].norm() + system.spheres.radius[s]);
    clump_mass = std::min(clump_mass, 1.0 / (1.0 / cl.mass[c] + lever * lever / cl.principal_inertia[c].minCoeff()));
  }
  if (k_max > 0) dt = std::min(dt, 2 * std::sqrt(0.5 * clump_mass / k_max));
  return dt;
}

DsrResult run_dsr(const DsrSample& sample, const DsrTest& test, const std::function<void(double)>& progress) {
  return run_dsr(build_pitch_disc(sample), sample, test, progress);
}

DsrResult run_dsr(const DsrDisc& disc, const DsrSample& sample, const DsrTest& test,
                  const std::function<void(double)>& progress) {
  validate_sample(sample);
  if (!(test.frequency > 0) || !(test.amplification >= 1) || !(test.strain_amplitude > 0) ||
      test.fit_cycles < 1 || test.settle_cycles < 0)
    throw InputError(cat("DSR test: frequency ", test.frequency, " Hz, amplification ", test.amplification,
                         ", strain ", test.strain_amplitude, ", cycles ", test.settle_cycles, "+", test.fit_cycles,
                         ": need f > 0, xi >= 1, strain > 0, fit_cycles >= 1"));
  if (!(test.normal_preload >= 0) || !std::isfinite(test.normal_preload) || test.preload_cycles < 0)
    throw InputError(cat("DSR test: normal preload ", test.normal_preload, " Pa over ", test.preload_cycles,
                         " cycles: need a compressive preload >= 0 Pa (0 = none) and preload_cycles >= 0"));
  if (disc.sphere_centres.empty() || !(disc.gap > 0) || !(disc.radius > 0))
    throw InputError("DSR disc: no pitch elements, or no gap");

  const bool paste = !disc.clump_shapes.empty();
  const real coke_pitch_scale = paste && sample.coke_pitch_rigid_limit ? coke_pitch_rigid_scale(disc) : 1;
  const MaterialTable materials = dsr_materials(sample, test.amplification, paste, coke_pitch_scale);
  ParticleSystem system(materials, 1.0);
  for (std::size_t k = 0; k < disc.sphere_centres.size(); ++k)
    system.add_sphere(disc.sphere_centres[k], disc.sphere_radii[k], 0);
  for (std::size_t c = 0; c < disc.clump_shapes.size(); ++c)
    system.add_clump(disc.clump_shapes[c], std::uint32_t(c), disc.clump_positions[c], disc.clump_orientations[c], 2);
  const real gap = disc.gap;
  const real disc_radius = disc.radius;

  const real omega_sim = 2 * pi * test.frequency * test.amplification;
  const real theta0 = test.strain_amplitude * gap / disc_radius;  // eq 7.9 inverted
  std::vector<Wall> walls;
  walls.emplace_back("lower_plate", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, 1);
  walls.emplace_back("upper_plate", PlaneGeometry{Vec3(0, 0, gap), -Vec3::UnitZ()}, 1);
  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  // The time step: a fraction of the critical step, at most 1/200 cycle, and a whole number of
  // steps per cycle (the fit windows hold whole cycles).
  const real period = 2 * pi / omega_sim;
  const real critical = dsr_critical_time_step(system);
  if (paste) settings.time_step_safety = 1e6;  // dsr_critical_time_step is the binding check here
  const std::size_t steps_per_cycle = std::size_t(
      std::ceil(period / std::min(test.time_step_fraction * critical, period / 200)));
  settings.time_step = period / real(steps_per_cycle);
  const bool preload = test.normal_preload > 0;
  // The upper plate: its axis (into the disc) and area give the normal stress on it,
  // Wall::normal_stress(), compressive > 0; fixed, or with a preload a PI servo on that stress.
  WallMotion plate;
  plate.axis = -Vec3::UnitZ();
  plate.area = pi * disc_radius * disc_radius;
  if (preload) {
    plate.kind = WallMotion::Kind::servo;
    plate.target_stress = test.normal_preload;
    const real k_contact = 4 * sample.element_radius * sample.pitch.normal.maxwell_stiffness;
    plate.servo_gain = bed_servo_gain(plate.area, k_contact, 2 * disc_radius, disc.lattice_spacing, gap, 0.02 * period);
    // PI with the integral time a quarter period, without the reset of the integral (the stress
    // ripple at 2 xi f would clear it every half period while the pitch creeps under the load).
    plate.servo_integral_time = 0.25 * period;
    plate.servo_reset_integral_on_overshoot = false;
    plate.max_speed = 0.1 * gap / period;
  }
  walls[1].motion() = plate;
  Simulation run(system, std::move(walls), settings);
  run.setup();  // at rest: the contacts start force-free
  // Pressing (a whole number of periods, so the oscillation below starts at phase 0).
  const std::size_t preload_steps = preload ? steps_per_cycle * std::size_t(test.preload_cycles) : 0;
  run.run(preload_steps);
  WallMotion& motion = run.walls()[1].motion();
  motion.rotation_axis = Vec3::UnitZ();
  motion.rotation_centre = Vec3(0, 0, gap);
  motion.rotation_amplitude = theta0;
  motion.rotation_frequency = test.frequency * test.amplification;

  const std::size_t total = steps_per_cycle * std::size_t(test.settle_cycles + test.fit_cycles);
  const std::size_t fit_start = steps_per_cycle * std::size_t(test.settle_cycles);
  std::vector<real> times, torques, angles;
  real angle = 0;  // the rotation the contacts see: sum of omega(t) dt
  real stress_sum = 0, stress_square_sum = 0, gap_sum = 0;
  for (std::size_t k = 0; k < total; ++k) {
    run.step();
    angle += run.walls()[1].angular_velocity().z() * run.settings().time_step;
    if (k >= fit_start) {
      times.push_back(run.time());
      torques.push_back(-run.walls()[1].torque.z());  // torque applied to the sample
      angles.push_back(angle);
      const real stress = run.walls()[1].normal_stress();  // compressive > 0
      stress_sum += stress;
      stress_square_sum += stress * stress;
      gap_sum += gap + run.walls()[1].displacement().z();
    }
    if (progress && k % 1000 == 0) progress(double(k) / double(total));
  }

  DsrResult out;
  out.frequency = test.frequency;
  out.simulated_frequency = test.frequency * test.amplification;
  out.time_step = run.settings().time_step;
  out.steps = total + preload_steps;
  out.n_spheres = system.n_spheres();
  out.n_clumps = system.n_clumps();
  out.coke_pitch_scale = coke_pitch_scale;
  out.radius = disc_radius;
  out.gap = gap;
  const real n_fit = real(times.size());
  out.normal_stress_mean = stress_sum / n_fit;
  out.normal_stress_rms =
      std::sqrt(std::max(real(0), stress_square_sum / n_fit - out.normal_stress_mean * out.normal_stress_mean));
  out.test_gap = preload ? gap_sum / n_fit : gap;  // the plates are fixed without a preload
  real residual = 0;
  const auto [torque_amplitude, torque_phase] = fit_sinusoid(times, torques, omega_sim, &residual);
  const auto [angle_amplitude, angle_phase] = fit_sinusoid(times, angles, omega_sim);
  out.torque_amplitude = torque_amplitude;
  out.angle_amplitude = angle_amplitude;
  out.torque_fit_residual = residual / torque_amplitude;
  out.stress_amplitude = 2 * torque_amplitude / (pi * std::pow(disc_radius, 3));  // eq 7.8
  out.strain_amplitude = angle_amplitude * disc_radius / out.test_gap;             // eq 7.9
  out.complex_modulus = out.stress_amplitude / out.strain_amplitude;               // eq 7.10
  real delta = torque_phase - angle_phase;
  while (delta > pi) delta -= 2 * pi;
  while (delta < -pi) delta += 2 * pi;
  out.phase_angle = delta;
  out.storage_modulus = out.complex_modulus * std::cos(delta);  // eq 7.11
  out.loss_modulus = out.complex_modulus * std::sin(delta);     // eq 7.12
  return out;
}

}  // namespace dem
