#pragma once
// Coke/binder mixtures under load (thesis section 8.6.3): vibro-compaction of coke grains with
// pitch or binder matrix, and the pitch penetration test. docs/rheology.md section 8 has the
// method, docs/validation/rheology.md the runs.
//
// Vibro-compaction. Coke clumps (e.g. -14+28, 0.6-1.4 mm volume-equivalent diameters) up to a
// coke mass and binder elements (free Burger's spheres) up to a binder mass are placed at random
// (random sequential addition, no overlap) in a box of plane walls, settle under gravity, then a
// servo top plate is brought down to the target stress and the box (floor and side walls) is
// vibrated vertically for a whole number of cycles while the plate holds the stress. Porosity:
//   porosity = 1 - (V_coke + V_binder) / (A h),
// V_coke the clumps' union volumes, V_binder the elements' volumes (4/3 pi R^3 each: the
// binder's real volume, m_binder / rho_binder), A the box section and h the distance from the
// floor to the top plate ("voids / sample volume, sample volume from the top plate height").
//
// Pitch penetration. Coke grains fixed in space in a slab in the middle of a box (no fixed-body
// flag exists: the grains get a density so large that the test's forces move them by less than
// a nanometre, and gravity is off: the pitch's weight, rho g h ~ 0.2 kPa for a 16.8 mm layer, is
// small against the 80 kPa), a layer of pitch elements on a lattice under them, pushed up by a
// servo plate at the target stress. Penetrated element: its centre above the lowest point of the
// grain layer (the lowest point of any member sphere); pitch-coke contacts: touching (element,
// grain) pairs, each pair once however many member spheres the element touches.
//
// Contacts (thesis figure 8.1): coke-coke and coke-wall linear springs with Coulomb friction;
// binder-binder, binder-coke and binder-wall Burger's with the binder's own values (the elastic
// partner is rigid, burgers_model.h).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/contact/burgers_parameters.h"
#include "dem/core/types.h"
#include "dem/particles/clump_template.h"

namespace dem {

class ParticleSystem;

/// The viscoelastic phase: pitch or binder matrix elements.
struct BinderPhase {
  std::string name = "pitch";
  BurgersMaterial burgers;        ///< macroscale [Pa, Pa.s] at the test temperature
  real density = 1310;            ///< [kg/m^3] (pitch, table 8.2)
  real element_radius = 0.12e-3;  ///< [m] (thesis 0.12 mm)
  real mass = 0.09e-3;            ///< [kg]: the element count is round(mass / element mass)
  /// Mass scaling of the elements in the dynamics only (time step); porosity, masses and volumes
  /// use `density`. 1 = none.
  real density_scale = 1;
  real friction = 0.5;  ///< Coulomb coefficient of the Burger's contacts (beyond cohesion) [-]
};

/// The coke grains: rigid clumps, linear springs.
struct CokePhase {
  std::vector<ClumpTemplate> shapes;  ///< grain shapes (any scale), drawn at random
  real diameter_min = 0.6e-3;         ///< volume-equivalent diameters [m] (-14+28 mesh)
  real diameter_max = 1.4e-3;
  real mass = 0.528e-3;               ///< [kg] (compaction); grains added until closest
  real density = 2057;                ///< [kg/m^3] (real density, table 8.1)
  real contact_stiffness = 1e4;       ///< coke-coke and coke-wall pair k_n = k_s [N/m] (section 5.5)
  real friction = 0.27;               ///< inter-particle (angle of repose, section 5.6.1)
  real wall_friction = 0.45;          ///< particle-plate (tilting plate, section 5.6.1)
  real restitution = 0.5;
};

struct CompactionBox {
  real width_x = 8e-3, width_y = 8e-3;  ///< [m]
  real height = 15e-3;                  ///< placement height [m]; raised by 10 % steps if the
                                        ///< grains and elements do not fit (reported)
};

struct CompactionProtocol {
  real settle_time = 0.05;          ///< gravity settling before the plate comes down [s]
  real load_time = 0.02;            ///< plate brought down and the stress held, no vibration [s]
  real top_stress = 0.25e6;         ///< [Pa]
  real frequency = 60;              ///< [Hz]
  real amplitude = 0.2e-3;          ///< box displacement amplitude [m]
  real vibration_time = 5;          ///< rounded to whole cycles [s]
  real servo_gain = 0;              ///< [m/(s Pa)]; 0 = from the bed stiffness (bed_servo_gain)
  real servo_response_time = 2e-4;  ///< for the automatic gain [s]
  real max_plate_speed = 0.5;       ///< [m/s]
  real time_step_fraction = 0.2;    ///< of dsr_critical_time_step (per contact class)
  real record_interval = 1e-3;      ///< history rows [s]
  std::uint64_t seed = 1;
};

struct CompactionRecord {
  real time, phase;      ///< phase 0 settle, 1 load, 2 vibrate
  real plate_height;     ///< top plate above the floor [m]
  real stress;           ///< top plate stress [Pa]
  real porosity;         ///< with plate_height (only meaningful once the plate touches)
  real kinetic_energy;   ///< [J] (dynamics masses)
};

struct CompactionResult {
  std::size_t clumps = 0, coke_spheres = 0, binder_elements = 0;
  real coke_mass = 0, binder_mass = 0;      ///< [kg] at the real densities
  real coke_volume = 0, binder_volume = 0;  ///< [m^3]
  real placement_height = 0;                ///< box height actually used to place [m]
  real settled_height = 0;                  ///< highest sphere top after settling [m]
  real time_step = 0, critical_time_step = 0;
  std::uint64_t steps = 0;
  real vibration_time = 0;                  ///< whole cycles [s]
  real plate_height = 0;                    ///< final, floor at rest [m]
  real porosity = 0;                        ///< final
  real porosity_before_vibration = 0;       ///< end of the load phase
  real porosity_last_cycle = 0;             ///< mean over the last cycle (or load phase)
  real stress_mean = 0, stress_rms = 0;     ///< top plate over the last half of the vibration [Pa]
  real servo_gain = 0;
  std::size_t outside = 0;                  ///< bodies whose centre left the box (should be 0)
  real total_mass_start = 0, total_mass_end = 0;  ///< dynamics masses [kg] (conservation check)
  std::vector<CompactionRecord> history;
};

/// porosity = 1 - solid volume / (area x height).
real sample_porosity(real solid_volume, real area, real height);

/// Runs the vibro-compaction (throws InputError on bad input, SimulationError if it fails).
/// `progress` (optional) gets the fraction of simulated time done.
CompactionResult run_vibro_compaction(const CompactionBox& box, const CokePhase& coke, const BinderPhase& binder,
                                      const CompactionProtocol& protocol,
                                      const std::function<void(double)>& progress = {});

// ---------------------------------------------------------------------------------------------

struct PenetrationSetup {
  real box_x = 60e-3, box_y = 20e-3, box_z = 50e-3;  ///< [m]
  std::size_t grains = 30;
  real grain_layer_centre = 25e-3;     ///< height of the slab that holds the grains [m]
  real grain_layer_thickness = 8e-3;   ///< [m]
  real fixed_density = 1e15;           ///< "fixed" grains: density in the dynamics [kg/m^3]
  real pitch_layer_thickness = 16.8e-3;  ///< [m]
  real lattice_overlap = 0.02;         ///< neighbours overlap by this fraction of 2R (cohesive body)
  real pitch_layer_width_x = 0;        ///< lattice extent [m]; 0 = the box
  real pitch_layer_width_y = 0;
  real top_stress = 80e3;              ///< [Pa] on the plate area
  /// speed_limited: a fixed pushing time (`duration`) with a servo whose speed cap binds (the
  /// stress is whatever the pitch's drag gives; session 5). stress: the plate (PI servo, speed
  /// <= max_plate_speed) pushes the pitch against the fixed grains and the lid until the plate
  /// stress first reaches top_stress (1 - stress_tolerance) (within `duration`, else
  /// SimulationError), then holds top_stress for `hold_time` (docs/rheology.md section 8).
  enum class Push { speed_limited, stress };
  Push push = Push::speed_limited;
  real duration = 0.5;                 ///< speed_limited: pushing time; stress: longest approach [s]
  real max_plate_speed = 0.05;         ///< [m/s]
  real servo_gain = 0;                 ///< [m/(s Pa)]; 0 = speed_limited: max_plate_speed / top_stress,
                                       ///< stress: A / (K tau) with K the pitch layer's Maxwell stiffness
  real servo_response_time = 2e-3;     ///< stress push, automatic gain: tau [s]
  real hold_time = 0.05;               ///< stress push: hold after the target is reached [s]
  real stress_tolerance = 0.05;        ///< stress push: |sigma / target - 1| band [-]
  real time_step_fraction = 0.2;
  real record_interval = 5e-3;         ///< [s]
  std::uint64_t seed = 1;
};

struct PenetrationRecord {
  real time, plate_height, stress;
  std::size_t penetrated, pitch_coke_contacts, pitch_coke_sphere_contacts;
};

struct PenetrationResult {
  std::size_t elements = 0, grains = 0, grain_spheres = 0;
  real grain_bottom = 0, grain_top = 0;  ///< lowest / highest point of the grain layer [m]
  real time_step = 0;
  std::uint64_t steps = 0;
  std::size_t penetrated = 0;            ///< centre above grain_bottom
  std::size_t above_layer = 0;           ///< centre above grain_top (passed through)
  std::size_t pitch_coke_contacts = 0;   ///< touching (element, grain) pairs
  std::size_t pitch_coke_sphere_contacts = 0;  ///< touching (element, member sphere) pairs
  real plate_height = 0;                 ///< final [m]
  real stress_mean = 0;                  ///< speed_limited: over the last half; stress: over the hold [Pa]
  real max_grain_displacement = 0;       ///< largest displacement of a grain centre [m]
  real stress_max = 0;                   ///< largest plate stress seen [Pa]
  real servo_gain = 0;                   ///< [m/(s Pa)]
  // Stress push only (zero otherwise):
  real reach_time = 0;                   ///< first time the stress reached (1 - tol) target [s]
  real reach_plate_height = 0;           ///< plate height then [m]
  std::size_t reach_penetrated = 0, reach_pitch_coke_contacts = 0;  ///< counts then
  real hold_time = 0;                    ///< [s]
  real hold_stress_mean = 0, hold_stress_sd = 0;  ///< plate stress over the hold [Pa]
  real hold_stress_min = 0, hold_stress_max = 0;  ///< [Pa]
  real hold_within_tolerance = 0;        ///< fraction of the hold steps within the band
  real hold_plate_travel = 0;            ///< plate creep over the hold [m]
  std::vector<PenetrationRecord> history;
};

/// Penetration counts of a state: elements (free spheres of material `pitch_material`) whose
/// centre is above `grain_bottom`, above `grain_top`, and the touching (element, clump) and
/// (element, member) pairs.
void count_penetration(const ParticleSystem& system, std::uint16_t pitch_material, real grain_bottom, real grain_top,
                       std::size_t* penetrated, std::size_t* above, std::size_t* pair_contacts,
                       std::size_t* sphere_contacts);

PenetrationResult run_penetration(const PenetrationSetup& setup, const CokePhase& coke, const BinderPhase& pitch,
                                  const std::function<void(double)>& progress = {});

}  // namespace dem
