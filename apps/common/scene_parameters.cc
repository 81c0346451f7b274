#include "common/scene_parameters.h"

#include "common/parameters.h"
#include "dem/core/error.h"

namespace anode {

using dealii::ParameterHandler;

void declare_material(ParameterHandler& prm, const std::string& section,
                      const dem::Material& d) {
  prm.enter_subsection(section);
  declare_real(prm, "density_kg_m3", d.density, 1e-3, 1e6,
               "Apparent (particle) density [kg/m^3].");
  declare_real(prm, "normal_stiffness_N_m", d.normal_stiffness, 1e-6, 1e15,
               "Normal stiffness of one body, k_n [N/m]; a contact has kA kB/(kA+kB) (eq 3.7). "
               "Linear law only.");
  declare_real(prm, "tangential_stiffness_N_m", d.tangential_stiffness, 0, 1e15,
               "Tangential stiffness of one body, k_s [N/m] (series rule, eq 3.8). Linear law only.");
  declare_real(prm, "youngs_modulus_Pa", d.youngs_modulus, 1, 1e13,
               "Young's modulus E [Pa]. Hertz-Mindlin law only.");
  declare_real(prm, "poisson_ratio", d.poisson_ratio, -0.99, 0.5, "Poisson's ratio [-].");
  declare_real(prm, "friction", d.friction, 0, 10, "Coulomb friction coefficient [-].");
  declare_real(prm, "restitution", d.restitution, 1e-6, 1,
               "Coefficient of restitution of a binary collision [-] (sets the dashpot).");
  declare_real(prm, "rolling_friction", d.rolling_friction, 0, 10,
               "Rolling resistance coefficient mu_r [-]; 0 switches it off (used only if "
               "Contact/rolling_resistance is true).");
  declare_real(prm, "rolling_damping_ratio", d.rolling_damping_ratio, 0, 10,
               "Damping ratio eta_r of the rolling spring's dashpot [-] (Contact/rolling_model = epsd "
               "only; Ai et al. 2011 type C; none once the spring is fully mobilised); 0 = the spring "
               "alone.");
  declare_real(prm, "tangential_damping_ratio", d.tangential_damping_ratio, 0, 10,
               "Tangential dashpot relative to the normal one, c_t/c_n [-].");
  prm.leave_subsection();
}

dem::Material read_material(ParameterHandler& prm, const std::string& section,
                            const std::string& name) {
  dem::Material m;
  m.name = name;
  prm.enter_subsection(section);
  m.density = prm.get_double("density_kg_m3");
  m.normal_stiffness = prm.get_double("normal_stiffness_N_m");
  m.tangential_stiffness = prm.get_double("tangential_stiffness_N_m");
  m.youngs_modulus = prm.get_double("youngs_modulus_Pa");
  m.poisson_ratio = prm.get_double("poisson_ratio");
  m.friction = prm.get_double("friction");
  m.restitution = prm.get_double("restitution");
  m.rolling_friction = prm.get_double("rolling_friction");
  m.rolling_damping_ratio = prm.get_double("rolling_damping_ratio");
  m.tangential_damping_ratio = prm.get_double("tangential_damping_ratio");
  prm.leave_subsection();
  m.validate();
  return m;
}

void declare_contact(ParameterHandler& prm) {
  prm.enter_subsection("Contact");
  declare_choice(prm, "normal_model", "linear", "linear|hertz",
                 "linear: spring-dashpot with series stiffness (thesis eqs 3.5-3.8); hertz: "
                 "Hertz-Mindlin with Tsuji damping. Both use the Coulomb-limited incremental "
                 "tangential spring.");
  declare_bool(prm, "rolling_resistance", false,
               "Rolling resistance with the materials' rolling_friction mu_r (off by default: clumps "
               "resist rolling by shape); the model is rolling_model.");
  declare_choice(prm, "rolling_model", "constant_torque", "constant_torque|epsd",
                 "constant_torque: type A, M_r = -mu_r R* |F_n| along the relative spin (chatters and "
                 "creeps at O(dt) at rest); epsd: elastic-plastic rolling spring, k_r = k_t R*^2, "
                 "limited to mu_r R* |F_n|, with the materials' rolling_damping_ratio as its dashpot "
                 "(holds a body at rest by a static moment; linear and hertz contacts only).");
  prm.leave_subsection();
}

dem::ContactModelChoice read_contact(ParameterHandler& prm) {
  dem::ContactModelChoice c;
  prm.enter_subsection("Contact");
  c.normal = dem::ContactModelChoice::parse_normal(prm.get("normal_model"));
  c.rolling = prm.get_bool("rolling_resistance");
  c.rolling_model = dem::ContactModelChoice::parse_rolling(prm.get("rolling_model"));
  prm.leave_subsection();
  return c;
}

void declare_time(ParameterHandler& prm, double time_step, double duration) {
  prm.enter_subsection("Time");
  declare_real(prm, "time_step_s", time_step, 0, 1,
               "Time step [s]; 0 = automatic: 0.1 x the critical step (see time_step_safety).");
  declare_real(prm, "duration_s", duration, 0, 1e6, "Simulated time [s].");
  declare_real(prm, "time_step_safety", 0.2, 1e-3, 1,
               "The run is refused if time_step_s exceeds this fraction of the critical step "
               "(linear: 2 sqrt(m*/k) of the lightest body and stiffest contact, eq 3.12; "
               "Hertz: Rayleigh step).");
  declare_real(prm, "gravity_m_s2", 9.81, 0, 1e4, "Gravity, acting along -z [m/s^2].");
  declare_real(prm, "density_scale", 1, 1e-6, 1e12,
               "Multiplies all particle densities (mass scaling for quasi-static runs: a larger "
               "critical step at the price of inertia; recorded in run.json). 1 = real masses.");
  declare_real(prm, "neighbor_skin_mm", 0, 0, 1e3,
               "Verlet skin [mm]; 0 = half the smallest sphere radius.");
  declare_real(prm, "local_damping", 0, 0, 0.99,
               "Cundall's non-viscous damping alpha (PFC's 'local damping', default 0.7 there): "
               "each component of a body's unbalanced force and torque loses alpha |F| against "
               "its velocity, which also slows a free fall to (1 - alpha) g. 0 = off: the "
               "contacts' restitution is the only dissipation.");
  prm.leave_subsection();
}

dem::SimulationSettings read_time(ParameterHandler& prm, double* duration) {
  dem::SimulationSettings s;
  prm.enter_subsection("Time");
  s.time_step = prm.get_double("time_step_s");
  *duration = prm.get_double("duration_s");
  s.time_step_safety = prm.get_double("time_step_safety");
  s.gravity = dem::Vec3(0, 0, -prm.get_double("gravity_m_s2"));
  s.skin = 1e-3 * prm.get_double("neighbor_skin_mm");
  s.local_damping = prm.get_double("local_damping");
  prm.leave_subsection();
  return s;
}

void declare_output(ParameterHandler& prm, const std::string& default_directory,
                    double snapshot_interval) {
  declare_output_directory(prm, default_directory, "Output directory (created if missing); --out overrides it.");
  prm.enter_subsection("Output");
  declare_real(prm, "snapshot_interval_s", snapshot_interval, 0, 1e6,
               "Simulated time between VTK snapshots [s]; 0 = only the final state.");
  declare_real(prm, "checkpoint_interval_s", 0, 0, 1e6,
               "Simulated time between HDF5 checkpoints [s]; 0 = only the final state.");
  declare_text(prm, "restart_from", "",
               "Checkpoint (.h5) to continue from; the scene must be the same input.");
  prm.leave_subsection();
}

OutputSettings read_output(ParameterHandler& prm, const CommandContext& context) {
  OutputSettings o;
  o.directory = read_output_directory(prm, context);
  prm.enter_subsection("Output");
  o.snapshot_interval = prm.get_double("snapshot_interval_s");
  o.checkpoint_interval = prm.get_double("checkpoint_interval_s");
  o.restart_from = prm.get("restart_from");
  prm.leave_subsection();
  return o;
}

}  // namespace anode
