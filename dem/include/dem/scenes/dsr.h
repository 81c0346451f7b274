#pragma once
// Dynamic shear rheometer in silico (thesis sections 7.4-7.7, 8.6.2): a pitch disc of spheres
// in hcp packing between two parallel plates, the lower fixed, the upper rotating
// sinusoidally about the disc axis (strain controlled). From the torque T(t) on the upper
// plate and its rotation theta(t):
//   tau_max = 2 T / (pi r^3)   (eq 7.8 / 8.2),   gamma_max = theta r / h   (eq 7.9 / 8.3),
//   G* = tau_max / gamma_max   (eq 7.10 / 8.4),  G' = G* cos(delta), G'' = G* sin(delta),
// with amplitudes and the phase lag delta from least-squares fits of
// a sin(wt) + b cos(wt) + c + d t to both signals over whole cycles (not peak timing).
//
// Frequency amplification (section 7.6): the test at frequency f runs at xi f with both
// dashpots divided by xi (fewer steps per cycle); xi = 1 disables it.
//
// Plate coupling: pitch-plate contacts are Burger's with the pitch's values and R* = r, the
// rigid-partner limit of eq 7.15 (no separate plate stiffness). Every contact of the sample
// then has a complex stiffness proportional to the same G*_Burgers(omega), so in the
// quasi-static limit G*_DEM(omega) = alpha G*_Burgers(omega) with a constant lattice factor
// alpha and delta_DEM = delta_Burgers. alpha is calibrated at one frequency (as the thesis
// calibrates its plate stiffness at 60 Hz); inertia and the time step cause the departures
// (docs/rheology.md).
#include <functional>
#include <vector>

#include "dem/contact/burgers_parameters.h"
#include "dem/core/types.h"
#include "dem/particles/clump_template.h"
#include "dem/particles/material.h"

namespace dem {

struct DsrSample {
  real element_radius = 0.08e-3;  ///< R of the hcp spheres [m] (thesis 0.08 mm)
  real diameter = 12e-3;          ///< disc diameter [m] (thesis 12 mm)
  real height = 2e-3;             ///< disc thickness target [m] (thesis 2 mm); the plate gap is
                                  ///< the lattice height that fits
  real overlap_fraction = 0.02;   ///< neighbours overlap by this fraction of the diameter
  real density = 1310;            ///< [kg/m^3] (pitch, table 8.2)
  BurgersMaterial pitch;          ///< macroscale Burger's parameters [Pa, Pa.s] at the test temperature
  // Coke of a paste (dem/scenes/paste.h); unused by a pure pitch disc. Coke-pitch contacts are
  // Burger's with the pitch's values (the coke is the rigid partner, burgers_model.h), at the
  // rigid-partner limit of eq 7.15 when coke_pitch_rigid_limit (see coke_pitch_rigid_scale);
  // coke-coke and coke-plate contacts are linear springs of stiffness k_c =
  // coke_stiffness_ratio x 4 R Km (R the pitch element radius; k_c >> the pitch contacts).
  real coke_density = 2057;        ///< [kg/m^3] (real density, table 8.1)
  real coke_stiffness_ratio = 100; ///< k_c / (4 R Km) [-]
  real coke_friction = 0.5;        ///< coke-coke and coke-plate Coulomb coefficient [-]
  /// true: coke-pitch pair values P x coke_pitch_rigid_scale(disc), so that the pitch-coke
  /// contacts have on average the rigid-partner stiffness 4 r_p P (eq 7.15 with P_coke -> inf);
  /// false: P (the law's 4 R* P, softer by r_c / (r_c + r_p)).
  bool coke_pitch_rigid_limit = true;
};

/// The geometry of a DSR sample, independent of the materials (so one sample serves every
/// frequency and amplification of a sweep): free pitch elements, coke clumps, the disc radius
/// and the plate gap. The lower plate is z = 0, the upper one z = gap.
struct DsrDisc {
  std::vector<Vec3> sphere_centres;   ///< pitch elements [m]
  std::vector<real> sphere_radii;     ///< [m]
  std::vector<ClumpTemplate> clump_shapes;  ///< one per coke clump, sized (principal frame)
  std::vector<Vec3> clump_positions;        ///< centroids [m]
  std::vector<Quat> clump_orientations;     ///< principal frame -> world
  real radius = 0;   ///< disc radius r [m]
  real gap = 0;      ///< plate gap h [m]
  real lattice_spacing = 0;  ///< hcp neighbour distance d = 2 R (1 - overlap) [m]
};

/// The hcp pitch disc of `sample` (validates the sample; throws InputError).
DsrDisc build_pitch_disc(const DsrSample& sample);

struct DsrTest {
  real frequency = 1;             ///< test frequency f [Hz] (before amplification)
  real amplification = 1;         ///< xi >= 1: simulated at xi f with dashpots / xi
  real strain_amplitude = 0.01;   ///< gamma_max at the rim [-]
  int settle_cycles = 1;          ///< cycles run before the fit window
  int fit_cycles = 1;             ///< whole cycles fitted
  real time_step_fraction = 0.1;  ///< dt = this x the critical step (and at most 1/200 cycle)
  /// Normal preload [Pa] (compressive, >= 0): 0 = both plates fixed (no preload). > 0: the upper
  /// plate is a PI servo on this normal stress (dem/walls/servo.h gain for a response time of
  /// 0.02 simulated period, integral time a quarter period): it presses the disc for
  /// `preload_cycles` simulated periods before the oscillation and keeps the stress through the
  /// test (normal-force control), so the gap follows the pitch's creep under the load.
  real normal_preload = 0;
  int preload_cycles = 1;         ///< simulated periods of pressing before the oscillation
};

struct DsrResult {
  real frequency = 0;            ///< f [Hz] (the material frequency, before amplification)
  real simulated_frequency = 0;  ///< xi f [Hz]
  real time_step = 0;            ///< [s]
  std::size_t steps = 0;
  std::size_t n_spheres = 0;       ///< all spheres (pitch elements and clump members)
  std::size_t n_clumps = 0;
  real radius = 0, gap = 0;      ///< disc radius r and plate gap h [m]
  real torque_amplitude = 0;     ///< T [N m]
  real angle_amplitude = 0;      ///< theta [rad]
  real stress_amplitude = 0;     ///< tau_max [Pa]
  real strain_amplitude = 0;     ///< gamma_max [-]
  real complex_modulus = 0;      ///< |G*| [Pa]
  real phase_angle = 0;          ///< delta [rad]
  real storage_modulus = 0;      ///< G' [Pa]
  real loss_modulus = 0;         ///< G'' [Pa]
  real torque_fit_residual = 0;  ///< rms residual of the torque fit / T [-]
  real coke_pitch_scale = 1;     ///< factor on the pitch values of the coke-pitch pair [-]
  real normal_stress_mean = 0;   ///< upper-plate normal stress over the fit window, mean [Pa]
  real normal_stress_rms = 0;    ///< and its rms deviation from the mean [Pa]
  real test_gap = 0;             ///< mean plate gap over the fit window [m] (h of eq 7.9)
};

/// Builds the disc and runs one oscillation test. Throws InputError on bad parameters.
/// `progress` (optional) is called with the fraction done.
DsrResult run_dsr(const DsrSample& sample, const DsrTest& test,
                  const std::function<void(double)>& progress = {});
/// Runs one oscillation test on a prepared disc (pure pitch or a paste); the materials come from
/// `sample` (pitch, coke), the geometry from `disc`. Every contact starts force-free (at rest).
DsrResult run_dsr(const DsrDisc& disc, const DsrSample& sample, const DsrTest& test,
                  const std::function<void(double)>& progress = {});

/// The material table of a DSR run: "pitch" (0, Burger's with the dashpots / amplification),
/// "plate" (1) and, `with_coke`, "coke" (2) with the coke-coke and coke-plate pairs at k_c and
/// the coke-pitch pair at `coke_pitch_scale` x the pitch's values (all four elements, so the
/// pair's phase angle is the pitch's).
MaterialTable dsr_materials(const DsrSample& sample, real amplification, bool with_coke,
                            real coke_pitch_scale = 1);

/// The factor that puts the coke-pitch contacts of `disc` at the rigid-partner limit on average:
/// sum r_p / sum R* over the overlapping (pitch element, clump member) pairs, R* = r_p r_c /
/// (r_p + r_c); the law's contact value 4 R* x factor P then sums to the rigid limit 4 r_p P
/// over the interface (each contact within the spread of r_c). Without such a pair (a paste of
/// the thesis rule before consolidation): the same sum over every member against a full element.
/// 1 without clumps.
real coke_pitch_rigid_scale(const DsrDisc& disc);

class ParticleSystem;
/// Critical time step of a DSR sample, per contact class: the Burger's contacts of the free
/// pitch elements (burgers_critical_time_step) and, with clumps, the linear coke pairs on the
/// lightest clump contact mass (the conservative Simulation estimate would pair the coke's
/// stiffness with the lightest pitch element, which never carries it).
real dsr_critical_time_step(const ParticleSystem& system);

/// Least-squares fit y(t) = a sin(w t) + b cos(w t) + c + d t; returns {amplitude, phase}
/// with y = amplitude sin(w t + phase) + trend, and the rms residual in `residual`.
std::pair<real, real> fit_sinusoid(const std::vector<real>& t, const std::vector<real>& y, real omega,
                                   real* residual = nullptr);

}  // namespace dem
