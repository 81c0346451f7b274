// @sect3{anode study: the coupled compaction - conduction study of a coke bed}
//
// recipe -> grains (dem/particles/recipe.h through the shared lab-sample sections) -> fed into
// the resistivity cell (alumina tube, 25.4 mm) -> settled -> vibrated -> compressed by a servo
// plunger through a list of stress levels up to 3 MPa, recording the stress - density curve ->
// at each level: the contact network (Hertz radii from the contact forces, Holm constrictions
// plus the FE-derived grain bulk path) and the FE conductivity of the voxelised packing (phase
// image on the square prism inscribed in the tube), and FE on the same prism with sigma(phi) of
// the coarse-grained solid fraction anchored on the network (the continuum model) -> four-probe
// resistivity vs stress and density by all three -> summary.csv, history.csv, PNG plots (scripts/plot_study.py),
// VTK of grains, contacts (with currents), fields and the FE solution; run.json.
//
// Stress scaling: with the thesis' soft contacts (k_n = 1e4 N/m) a 3 MPa load would overlap the
// grains by more than their size. The DEM therefore runs at the physical stress divided by
// Compression/stress_scale = s; for linear springs the state at sigma / s with stiffness k_n is
// the state at sigma with stiffness s k_n (same overlaps, forces times s), so the network takes
// the DEM forces times s (coupling::GrainConduction::force_scale). See docs/conduction.md §7.
//
// All parameters are checked, and the whole computation (DEM, networks, FE) is done, before the
// output directory is created: a bed without a percolating path writes nothing.
//
// Re-analysis: with Analysis/reanalyse_state = the state.h5 of an earlier study run (the bed at
// its last stress level), the DEM is skipped and that state's contact network (and FE) is
// computed with this input's Conduction parameters; the input must repeat the run's Sample,
// Shapes, material, Cell, Compression and Time parameters (checked: grain masses, density scale,
// walls, and, from the "study" datasets of state.h5, the cell, the stress scale and the last
// level, whose hold result the re-analysis reports). This separates model effects (contact-radius model, bulk path, voxel size) from packing
// noise: every variant sees the same grains.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "common/command.h"
#include "common/grain_sample.h"
#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "coupling/contact_network.h"
#include "coupling/fe_transfer.h"
#include "coupling/fields.h"
#include "coupling/network_amg.h"
#include "dem/core/error.h"
#include "dem/io/checkpoint.h"
#include "dem/io/csv_writer.h"
#include "dem/io/hdf5_file.h"
#include "dem/io/particle_output.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_writer.h"
#include "dem/particles/insertion.h"
#include "dem/scenes/container.h"
#include "dem/scenes/grain_feed.h"
#include "dem/walls/servo.h"
#include "fem/conduction/conduction_solver.h"
#include "models/fines_coarse_graining.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

std::vector<double> parse_levels(const std::string& text, const std::string& entry) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    while (end && *end == ' ') ++end;
    if (item.find_first_not_of(' ') == std::string::npos || !end || *end != '\0' || !(v > 0) ||
        (!out.empty() && !(v > out.back())))
      throw dem::InputError(entry + ": '" + item +
                            "' must be a positive number, the list increasing (e.g. 0.5, 1, 3)");
    out.push_back(v);
  }
  if (out.empty()) throw dem::InputError(entry + ": give at least one stress level");
  return out;
}

// --- Feed: batches of grains at random positions (no two bounding spheres overlapping) in a
// slab of thickness 2 b_max above the bed, inside the tube, until the bounding spheres fill
// `fill` of the slab or a grain finds no place in 200 tries (it opens the next batch). Big and
// small grains fall together (a lattice with the spacing of the largest grain would release a
// mixture with fines one grain per layer).
class BatchFeeder {
 public:
  BatchFeeder(const std::vector<dem::ClumpTemplate>& library, std::vector<dem::GrainSpec> grains,
              double tube_radius, std::uint64_t seed, double fill = 0.2)
      : grains_(std::move(grains)), radius_(tube_radius), fill_(fill), rng_(seed) {
    for (const auto& g : grains_) {
      const auto& t = library.at(g.shape);
      scaled_.push_back(dem::scaled_template(t, g.diameter / dem::equivalent_diameter(t)));
      bound_ = std::max(bound_, double(scaled_.back().bounding_radius));
      if (!(scaled_.back().bounding_radius < tube_radius))
        throw dem::InputError(dem::cat("a grain of ", g.diameter * 1e3, " mm (bounding radius ",
                                       scaled_.back().bounding_radius * 1e3,
                                       " mm) does not fit the tube: enlarge Cell/diameter_mm"));
    }
  }
  bool done() const { return next_ == grains_.size(); }
  std::size_t size() const { return grains_.size(); }
  double max_bounding_radius() const { return bound_; }
  /// Batches needed if every batch reaches its fill (a lower bound).
  std::size_t batches_estimate() const {
    double v = 0;
    for (const auto& t : scaled_) v += std::pow(double(t.bounding_radius), 3) * 4 * dem::pi / 3;
    const double slab = dem::pi * radius_ * radius_ * 2 * bound_;
    return std::max<std::size_t>(1, std::size_t(std::ceil(v / (fill_ * slab))));
  }
  std::size_t insert_batch(dem::ParticleSystem& system, double z_bottom) {
    auto uniform = [&] { return double(rng_() >> 11) * (1.0 / 9007199254740992.0); };
    const double slab = dem::pi * radius_ * radius_ * 2 * bound_;
    std::vector<std::pair<dem::Vec3, double>> placed;
    double filled = 0;
    while (!done() && filled < fill_ * slab) {
      const auto& t = scaled_[next_];
      const double b = t.bounding_radius, reach = radius_ - b;
      bool ok = false;
      dem::Vec3 x;
      for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
        const double rr = reach * std::sqrt(uniform()), phi = 2 * dem::pi * uniform();
        x = dem::Vec3(rr * std::cos(phi), rr * std::sin(phi), z_bottom + b + (2 * (bound_ - b)) * uniform());
        ok = true;
        for (const auto& [y, c] : placed)
          if ((x - y).squaredNorm() < (b + c) * (b + c)) {
            ok = false;
            break;
          }
      }
      if (!ok) {
        if (placed.empty()) throw dem::InputError("feed: a grain finds no place in an empty slab");
        break;
      }
      placed.emplace_back(x, b);
      filled += 4 * dem::pi / 3 * b * b * b;
      system.add_clump(t, grains_[next_].shape, x, dem::random_rotation(rng_), grains_[next_].material);
      ++next_;
    }
    return placed.size();
  }

 private:
  std::vector<dem::GrainSpec> grains_;
  std::vector<dem::ClumpTemplate> scaled_;
  double radius_ = 0, fill_ = 0.2, bound_ = 0;
  std::size_t next_ = 0;
  std::mt19937_64 rng_;
};

void declare(ParameterHandler& prm) {
  declare_output(prm, "runs/study", 0);
  declare_grain_sample(prm, 4, "S5", "");
  prm.enter_subsection("Sample");
  declare_real(prm, "fines_cutoff_mm", 0, 0, 1e3,
               "d_cut: grains below it are represented by grains of ~d_cut, solid volume (mass) "
               "per fraction conserved; 0 = every grain simulated (docs/validation/resistivity.md).");
  declare_choice(prm, "fines_representation", "sphere", "sphere|clump",
                 "Shape of the representatives of the fines: one sphere each, or the fraction's clumps.");
  prm.leave_subsection();
  prm.enter_subsection("Cell");
  declare_real(prm, "diameter_mm", 25.4, 1, 1e4,
               "Inner diameter of the alumina tube (thesis 4.3.5 prints 2.54 mm; 25.4 mm = 1 in).");
  declare_real(prm, "height_mm", 90, 1, 1e5, "Height of the tube wall; the plunger starts here [mm].");
  prm.leave_subsection();
  prm.enter_subsection("Feed");
  declare_real(prm, "feed_time_s", 0.6, 0, 1e4, "Time over which the layers are released [s].");
  declare_real(prm, "drop_gap_mm", 3, 0, 1e4, "Gap between the bed top and a new layer [mm].");
  declare_real(prm, "settle_time_s", 0.2, 0, 1e4, "Settling before the vibration [s].");
  prm.leave_subsection();
  prm.enter_subsection("Vibration");
  declare_real(prm, "frequency_Hz", 60, 0, 1e4, "Vertical vibration frequency [Hz].");
  declare_real(prm, "amplitude_mm", 0.2, 0, 100, "Vibration amplitude [mm].");
  declare_real(prm, "duration_s", 0.25, 0, 1e4, "Vibration time, whole cycles [s].");
  declare_real(prm, "settle_time_s", 0.1, 0, 1e4, "Settling after the vibration [s].");
  prm.leave_subsection();
  prm.enter_subsection("Compression");
  declare_text(prm, "stress_levels_MPa", "0.5, 1, 2, 3",
               "Increasing axial stresses at which the bed is held and its conductivity computed [MPa].");
  declare_real(prm, "stress_scale", 300, 1, 1e9,
               "s: the DEM runs at stress / s and the network takes forces x s (linear springs).");
  declare_real(prm, "approach_time_s", 0.4, 1e-3, 1e4, "Time for the plunger to reach the bed [s].");
  declare_real(prm, "ramp_time_s", 0.05, 1e-4, 1e4, "Ramp from one stress level to the next [s].");
  declare_real(prm, "hold_time_s", 0.05, 1e-4, 1e4, "Hold at each level before the analysis [s].");
  declare_real(prm, "servo_time_constant_s", 0.002, 1e-5, 1e3,
               "Response time of the servo: gain = A / (K_bed tau), K_bed estimated from k_n.");
  declare_real(prm, "servo_integral_time_s", 0.008, 0, 1e3,
               "tau_i of the servo's integral action (PI; removes the lag on a compacting bed); 0 = proportional only.");
  declare_real(prm, "max_hold_time_s", 0.5, 1e-4, 1e4,
               "Longest hold at a level: the hold goes on past hold_time_s until the mean stress is within the tolerance [s].");
  declare_real(prm, "stress_window_s", 0.01, 1e-5, 1e3, "Averaging window of the plunger stress at a level [s].");
  declare_real(prm, "stress_tolerance", 0.03, 1e-4, 1, "Accepted |mean stress / target - 1| at a level.");
  prm.leave_subsection();
  prm.enter_subsection("Conduction");
  declare_real(prm, "coke_resistivity_uohm_m", 50, 1e-6, 1e12,
               "Intrinsic resistivity of the coke grains [micro-ohm m] (prior; docs/validation/resistivity.md).");
  declare_real(prm, "coke_youngs_modulus_GPa", 10, 1e-6, 1e4, "Real Young's modulus of coke [GPa] (Hertz radius).");
  declare_real(prm, "coke_poisson_ratio", 0.2, 0, 0.5, "Poisson's ratio of coke.");
  declare_real(prm, "plunger_resistivity_uohm_m", 0.0265, 1e-9, 1e12, "Aluminium plungers [micro-ohm m].");
  declare_real(prm, "plunger_youngs_modulus_GPa", 70, 1e-6, 1e4, "Aluminium [GPa].");
  declare_choice(prm, "contact_radius_model", "hertz", "hertz|overlap",
                 "Contact radius from the force (Hertz, real constants) or the DEM overlap sqrt(R* delta).");
  declare_real(prm, "bulk_coefficient", 0.3, 0, 100,
               "beta of the grain bulk path (beta rho / (2 R) per grain and contact; docs/conduction.md 6.4).");
  declare_real(prm, "probe_z1_fraction", 0.25, 0, 1, "Lower voltage probe, fraction of the bed height.");
  declare_real(prm, "probe_z2_fraction", 0.75, 0, 1, "Upper voltage probe, fraction of the bed height.");
  declare_bool(prm, "finite_elements", true, "Also solve the FE model on the voxelised packing.");
  declare_real(prm, "voxel_mm", 0.6, 1e-4, 1e3,
               "Voxel (= FE cell) size of the phase image; must not exceed the smallest grain diameter [mm].");
  declare_int(prm, "subsampling_depth", 3, 0, 8, "Octree levels of the sphere-in-voxel volume fractions.");
  declare_real(prm, "pore_conductivity_ratio", 1e-6, 1e-12, 1e-1, "sigma_pore / sigma_coke (air; > 0 for the solver).");
  declare_choice(prm, "voxel_mixing", "arithmetic", "arithmetic|harmonic|threshold",
                 "Conductivity of a partly filled voxel from its solid fraction.");
  declare_real(prm, "kernel_width_mm", 1.5, 1e-4, 1e3, "Gaussian width w of the coarse-grained fields [mm].");
  declare_real(prm, "continuum_kernel_width_mm", 0, 0, 1e3,
               "Gaussian width of the solid fraction of the continuum model [mm]; 0 = the mean grain diameter.");
  declare_real(prm, "continuum_critical_fraction", 0.3, 0, 0.99,
               "phi_c of the continuum model sigma = sigma_net ((phi - phi_c)/(phi_mean - phi_c))^t on the "
               "coarse-grained solid fraction (FE, with finite_elements; docs/conduction.md 6.5).");
  declare_real(prm, "continuum_exponent", 2.0, 0, 10, "t of the continuum model (3D percolation: about 2).");
  prm.leave_subsection();
  prm.enter_subsection("Analysis");
  declare_real(prm, "history_interval_s", 0.005, 1e-6, 1e3, "Interval of history.csv rows [s].");
  declare_bool(prm, "plots", true, "Make the PNG plots with scripts/plot_study.py (python3-matplotlib).");
  declare_text(prm, "reanalyse_state", "",
               "state.h5 of an earlier study run: skip the DEM and analyse that bed (its last stress level) "
               "with this input's Conduction parameters; Sample, Shapes, materials, Cell, Compression and "
               "Time must be those of the run (the cell, stress_scale and the last level are checked "
               "against the state). Empty: run the DEM.");
  prm.leave_subsection();
  declare_grain_scene_controls(prm);
}

struct LevelResult {
  double stress = 0;          ///< physical axial stress on the plunger [Pa]
  double bed_height = 0;      ///< plunger - floor [m]
  double bulk_density = 0;    ///< [kg/m^3]
  double solid_fraction = 0;  ///< solid volume / (A H)
  std::size_t contacts = 0;   ///< conducting grain-grain contacts
  double coordination = 0;    ///< 2 grain contacts / grains
  double contact_density = 0; ///< grain contacts per bed volume [1/m^3]
  double mean_radius = 0;     ///< mean grain-grain contact radius [m]
  double rho_network = 0;     ///< four-probe, network [Ohm m]
  double rho_network_2p = 0;  ///< two-probe (plunger to plunger), network [Ohm m]
  double rho_fe = 0;          ///< four-probe, FE on the voxel image [Ohm m]
  double fe_dofs = 0;
  double fe_solid_fraction = 0;  ///< mean phase-image fraction of the FE box
  double rho_continuum = 0;      ///< four-probe, FE on sigma(phi) of the coarse-grained field [Ohm m]
  double continuum_solid_fraction = 0;  ///< mean coarse-grained phi of the prism between the probes
  double hold_time = 0;          ///< hold used at the level [s]
  bool reached = false;          ///< window mean within the tolerance
};

// Everything the analysis of a stress level needs besides the DEM state.
struct AnalysisSettings {
  coupling::GrainConduction conduction;
  double z1_fraction = 0.25, z2_fraction = 0.75;  ///< probe planes, fractions of the bed height
  bool use_fe = false;
  double voxel = 0;  ///< [m]
  int depth = 3;
  double pore_ratio = 1e-6;
  coupling::VoxelMixing mixing = coupling::VoxelMixing::arithmetic;
  double kernel_width = 0;  ///< [m]
  double continuum_width = 0;                ///< kernel width of the continuum's phi [m]
  double continuum_critical_fraction = 0.3;  ///< phi_c of the sigma(phi) law
  double continuum_exponent = 2.0;           ///< t of the sigma(phi) law
  double diameter = 0;      ///< tube [m]
  double cell_area = 0;     ///< [m^2]
  double d_mean = 0;        ///< mean grain diameter (probe-plane band) [m]
  double mass = 0;          ///< sample [kg]
  double solid_volume = 0;  ///< [m^3]
};

// One level's results and what the files of the last level are written from.
struct LevelAnalysis {
  LevelResult result;
  coupling::ContactNetwork network;
  std::vector<double> potentials;
  coupling::CoarseGrainedFields fields;
  std::vector<double> phase;
  coupling::Grid fe_grid;
  std::unique_ptr<fem::conduction::VoxelConductivity> sigma;
  std::unique_ptr<fem::conduction::ConductionSolver> solver;  ///< refers to *sigma
  coupling::Grid continuum_grid;
  std::unique_ptr<fem::conduction::VoxelConductivity> continuum_sigma;
  std::unique_ptr<fem::conduction::ConductionSolver> continuum_solver;  ///< refers to *continuum_sigma
};

// The contact network, its four-probe and two-probe resistivities, the coarse-grained fields
// and (if a.use_fe) the FE resistivity of the bed in `sim`, whose plunger is `bed_height` above
// the floor; `level_mpa` names the level in messages. Throws dem::InputError for a bed without
// a percolating path. result.stress, hold_time and reached are left to the caller.
LevelAnalysis analyse_level(const dem::Simulation& sim, const AnalysisSettings& a, double bed_height,
                            double level_mpa, MPI_Comm communicator) {
  LevelAnalysis out;
  LevelResult r;
  r.bed_height = bed_height;
  r.bulk_density = a.mass / (a.cell_area * r.bed_height);
  r.solid_fraction = a.solid_volume / (a.cell_area * r.bed_height);
  coupling::ContactNetwork net = coupling::build_contact_network(sim, a.conduction, "plunger", "floor");
  coupling::ResistorNetwork rn = net.resistor_network();
  rn.set_external_solver(coupling::trilinos_amg_solver());  // AMG-CG above 50 000 free nodes
  rn.solve(1.0);
  if (!(rn.total_current() > 0))
    throw dem::InputError(dem::cat("no percolating path of touching grains between the plunger "
                                   "and the floor at ", level_mpa, " MPa (plunger at z = ", bed_height * 1e3,
                                   " mm, highest grain top at z = ", dem::highest_sphere_top(sim.system()) * 1e3,
                                   " mm, ", net.contacts.size(), " conducting contacts): nothing written "
                                   "(check the sample mass, the stress and, for a re-analysis, the Cell size)"));
  std::size_t grain_contacts = 0;
  double radius_sum = 0;
  for (const auto& c : net.contacts)
    if (c.node_a < net.n_grains && c.node_b < net.n_grains) {
      ++grain_contacts;
      radius_sum += c.contact_radius;
    }
  r.contacts = grain_contacts;
  r.coordination = 2.0 * double(grain_contacts) / double(net.n_grains);
  r.contact_density = double(grain_contacts) / (a.cell_area * r.bed_height);
  r.mean_radius = grain_contacts ? radius_sum / double(grain_contacts) : 0;
  r.rho_network_2p = a.cell_area / (rn.effective_conductance() * r.bed_height);
  // Four-probe on the network: mean potential of the grains whose centres lie within half a
  // mean diameter of each probe plane.
  const auto& ps = sim.system();
  std::vector<double> zc(net.n_grains);
  {
    std::size_t free_index = ps.n_clumps();
    for (std::size_t i = 0; i < ps.spheres.size(); ++i)
      if (ps.spheres.clump[i] < 0) zc[free_index++] = ps.spheres.position[i].z();
    for (std::size_t c = 0; c < ps.n_clumps(); ++c) zc[c] = ps.clumps.position[c].z();
  }
  const double z1 = a.z1_fraction * r.bed_height, z2 = a.z2_fraction * r.bed_height;
  auto plane_potential = [&](double z) {
    double s = 0;
    int n = 0;
    for (std::size_t g = 0; g < net.n_grains; ++g)
      if (std::abs(zc[g] - z) < 0.5 * a.d_mean && std::isfinite(rn.potentials()[g])) {
        s += rn.potentials()[g];
        ++n;
      }
    if (n == 0) throw dem::InputError(dem::cat("no conducting grain at the probe plane z = ", z * 1e3, " mm"));
    return s / n;
  };
  r.rho_network = (plane_potential(z2) - plane_potential(z1)) / (z2 - z1) * a.cell_area / rn.total_current();

  // Fields on the cylinder's bounding box, phase image and FE on the inscribed square prism.
  const std::vector<coupling::SolidSphere> solids = coupling::solid_spheres(sim);
  coupling::Grid field_grid;
  field_grid.lower = dem::Vec3(-0.5 * a.diameter, -0.5 * a.diameter, 0);
  field_grid.upper = dem::Vec3(0.5 * a.diameter, 0.5 * a.diameter, r.bed_height);
  for (int d = 0; d < 3; ++d)
    field_grid.n[d] = std::max(2, int(std::lround((field_grid.upper[d] - field_grid.lower[d]) / a.kernel_width)));
  out.fields = coupling::coarse_grain(sim, field_grid, {a.kernel_width, 3.0});
  if (a.use_fe) {
    const double half = 0.5 * a.diameter / std::sqrt(2.0);
    out.fe_grid.lower = dem::Vec3(-half, -half, 0);
    out.fe_grid.upper = dem::Vec3(half, half, r.bed_height);
    for (int d = 0; d < 3; ++d)
      out.fe_grid.n[d] = std::max(2, int(std::ceil((out.fe_grid.upper[d] - out.fe_grid.lower[d]) / a.voxel)));
    out.phase = coupling::phase_image(solids, out.fe_grid, a.depth);
    double mean = 0;
    for (const double f : out.phase) mean += f / double(out.phase.size());
    r.fe_solid_fraction = mean;
    const double sigma_s = 1 / a.conduction.resistivity;
    out.sigma = std::make_unique<fem::conduction::VoxelConductivity>(coupling::voxel_conductivity(
        out.fe_grid, coupling::conductivity_image(out.phase, sigma_s, a.pore_ratio * sigma_s, a.mixing)));
    fem::conduction::ConductionParameters cp;
    cp.box_size = coupling::fe_box_size(out.fe_grid);
    cp.n_cells = {{unsigned(out.fe_grid.n[0]), unsigned(out.fe_grid.n[1]), unsigned(out.fe_grid.n[2])}};
    cp.conductivity_at_cell_centres = true;
    cp.probe_z1 = z1;
    cp.probe_z2 = z2;
    cp.solver_tolerance = 1e-8;
    cp.max_iterations = 5000;
    out.solver = std::make_unique<fem::conduction::ConductionSolver>(communicator, cp, *out.sigma);
    const auto fr = out.solver->run().back();
    if (!(fr.effective_conductivity > 100 * a.pore_ratio * sigma_s))
      throw dem::InputError(dem::cat("no percolating solid path in the phase image at ", level_mpa,
                                     " MPa (sigma_eff = ", fr.effective_conductivity,
                                     " S/m is at the pore level): refine Conduction/voxel_mm"));
    r.rho_fe = fr.four_probe_resistivity;
    r.fe_dofs = double(fr.n_dofs);

    // (b) The continuum model on the same prism: sigma(phi) of the solid fraction coarse-grained
    // at a width of about a grain (a continuum field, not the grain-resolving one of fields.vtu),
    // on cells of w_c/2, the percolation law anchored on this bed's network resistivity at the
    // probe section's mean phi. A uniform bed gives rho_network back, so the ratio shows what the
    // density variations inside the column do to the reading.
    const double wc = a.continuum_width > 0 ? a.continuum_width : a.d_mean;
    coupling::Grid wide = field_grid;
    for (int d = 0; d < 3; ++d)
      wide.n[d] = std::max(2, int(std::lround((wide.upper[d] - wide.lower[d]) / (0.5 * wc))));
    coupling::CoarseGrainedFields continuum_fields = coupling::coarse_grain(sim, wide, {wc, 3.0});
    {
      // Wall correction: a kernel this wide reaches through the tube wall, where there is no
      // bed, and would read the bed near the wall as looser than it is. Divide by the same
      // coarse-graining of the tube's own volume (a lattice of points filling the cylinder),
      // i.e. by the fraction of each kernel that lies inside the tube.
      std::vector<coupling::SolidSphere> tube;
      const double h = 0.25 * wc, rt = 0.5 * a.diameter;
      for (double z = 0.5 * h; z < r.bed_height; z += h)
        for (double y = -rt + 0.5 * h; y < rt; y += h)
          for (double x = -rt + 0.5 * h; x < rt; x += h)
            if (x * x + y * y < rt * rt) tube.push_back({dem::Vec3(x, y, z), 0.1 * h, h * h * h});
      const coupling::CoarseGrainedFields inside = coupling::coarse_grain(tube, wide, {wc, 3.0});
      for (std::size_t c = 0; c < continuum_fields.solid_fraction.size(); ++c)
        continuum_fields.solid_fraction[c] =
            inside.solid_fraction[c] > 0.05 ? continuum_fields.solid_fraction[c] / inside.solid_fraction[c] : 0.0;
    }
    out.continuum_grid = out.fe_grid;
    for (int d = 0; d < 3; ++d)
      out.continuum_grid.n[d] =
          std::max(2, int(std::ceil((out.fe_grid.upper[d] - out.fe_grid.lower[d]) / (0.5 * wc))));
    const std::vector<double> phi = coupling::sample_solid_fraction(continuum_fields, out.continuum_grid);
    // The anchor is the mean phi between the probe planes: the network's four-probe reading
    // is the resistivity of that part of the bed (the looser layers at the floor and the
    // plunger lie outside it).
    double phi_mean = 0;
    std::size_t n_probe = 0;
    for (int k = 0; k < out.continuum_grid.n[2]; ++k) {
      const double zc = out.continuum_grid.centre(0, 0, k)[2];
      if (zc < z1 || zc > z2) continue;
      for (int j = 0; j < out.continuum_grid.n[1]; ++j)
        for (int i = 0; i < out.continuum_grid.n[0]; ++i) {
          phi_mean += phi[out.continuum_grid.index(i, j, k)];
          ++n_probe;
        }
    }
    phi_mean /= double(std::max<std::size_t>(n_probe, 1));
    r.continuum_solid_fraction = phi_mean;
    if (!(phi_mean > a.continuum_critical_fraction))
      throw dem::InputError(dem::cat("Conduction/continuum_critical_fraction = ", a.continuum_critical_fraction,
                                     " is not below the mean coarse-grained solid fraction ", phi_mean,
                                     " of the bed at ", level_mpa, " MPa: lower it"));
    coupling::DensityConductivityLaw law;
    law.reference_conductivity = 1 / r.rho_network;
    law.reference_fraction = phi_mean;
    law.critical_fraction = a.continuum_critical_fraction;
    law.exponent = a.continuum_exponent;
    law.floor_conductivity = a.pore_ratio * law.reference_conductivity;
    out.continuum_sigma = std::make_unique<fem::conduction::VoxelConductivity>(
        coupling::density_conductivity(continuum_fields, out.continuum_grid, law));
    cp.n_cells = {{unsigned(out.continuum_grid.n[0]), unsigned(out.continuum_grid.n[1]),
                   unsigned(out.continuum_grid.n[2])}};
    out.continuum_solver = std::make_unique<fem::conduction::ConductionSolver>(communicator, cp, *out.continuum_sigma);
    r.rho_continuum = out.continuum_solver->run().back().four_probe_resistivity;
  }
  out.potentials = rn.potentials();
  out.network = std::move(net);
  out.result = r;
  return out;
}

// What the study stores in state.h5 beside the DEM state (datasets of group "study", SI): the
// cell the bed was made in (the checkpoint has the walls' displacements, not their geometry, so a
// re-analysis in another cell would put the plunger elsewhere) and the last stress level with
// its hold result (the plunger force in the checkpoint is that of the last step only).
struct SavedStudy {
  double cell_diameter = 0, cell_height = 0;  ///< [m]
  double stress_scale = 0;
  double target = 0;       ///< last level [Pa]
  double mean_stress = 0;  ///< window mean of the plunger stress at that level, physical [Pa]
  double hold_time = 0;    ///< [s]
  bool reached = false;
};

dem::io::CheckpointExtras study_extras(const SavedStudy& s) {
  return {{"study/cell_diameter", {s.cell_diameter}}, {"study/cell_height", {s.cell_height}},
          {"study/stress_scale", {s.stress_scale}},   {"study/target_stress", {s.target}},
          {"study/mean_stress", {s.mean_stress}},     {"study/hold_time", {s.hold_time}},
          {"study/target_reached", {s.reached ? 1.0 : 0.0}}};
}

/// The "study" group of a state.h5, or false if the file has none (written before session 6).
bool read_saved_study(const std::filesystem::path& path, SavedStudy& s) {
  const dem::io::Hdf5Reader h5(path);
  if (!h5.has("study/cell_diameter")) return false;
  auto value = [&](const char* name) {
    const std::vector<double> v = h5.read_double(name);
    if (v.size() != 1) throw dem::InputError(dem::cat(path, ": dataset '", name, "' has ", v.size(), " values, not 1"));
    return v[0];
  };
  s.cell_diameter = value("study/cell_diameter");
  s.cell_height = value("study/cell_height");
  s.stress_scale = value("study/stress_scale");
  s.target = value("study/target_stress");
  s.mean_stress = value("study/mean_stress");
  s.hold_time = value("study/hold_time");
  s.reached = value("study/target_reached") != 0;
  return true;
}

/// Refuses a re-analysis whose input differs from the saved run in `entry` (a value in the
/// input's units, `factor` x SI).
void require_same(const std::filesystem::path& state, const std::string& entry, double saved_si, double input_si,
                  double factor, const std::string& why) {
  if (std::abs(input_si - saved_si) <= 1e-9 * std::abs(saved_si)) return;
  throw dem::InputError(dem::cat("Analysis/reanalyse_state: ", state.string(), " holds a bed made with ", entry, " = ",
                                 saved_si * factor, "; this input has ", entry, " = ", input_si * factor, " (", why,
                                 "): give the ", entry, " of the run that wrote it"));
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const auto wall_start = std::chrono::steady_clock::now();
  const MPI_Comm communicator = MPI_COMM_WORLD;
  const bool root = root_process();  // (MPI calls come after the --check point)
  // --- Read and validate everything before anything is written.
  const OutputSettings out = read_output(prm, context);
  if (!out.restart_from.empty())
    throw dem::InputError("Output/restart_from: the study does not restart (it feeds grains)");
  prm.enter_subsection("Random");
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  GrainSample sample = read_grain_sample(prm, seed);
  prm.enter_subsection("Sample");
  const double fines_cutoff = 1e-3 * prm.get_double("fines_cutoff_mm");
  const bool fines_as_spheres = prm.get("fines_representation") == "sphere";
  prm.leave_subsection();
  const std::size_t original_grains = sample.grains.size();
  const models::FinesCoarseGraining fines = models::coarse_grain_fines(
      sample.grains, sample.library, fines_cutoff,
      fines_as_spheres ? models::FinesRepresentation::sphere : models::FinesRepresentation::clump, seed);
  prm.enter_subsection("Cell");
  const double diameter = 1e-3 * prm.get_double("diameter_mm");
  const double height = 1e-3 * prm.get_double("height_mm");
  prm.leave_subsection();
  prm.enter_subsection("Feed");
  const double feed_time = prm.get_double("feed_time_s");
  const double drop_gap = 1e-3 * prm.get_double("drop_gap_mm");
  const double settle_1 = prm.get_double("settle_time_s");
  prm.leave_subsection();
  prm.enter_subsection("Vibration");
  const double frequency = prm.get_double("frequency_Hz");
  const double amplitude = 1e-3 * prm.get_double("amplitude_mm");
  const double cycles = std::round(prm.get_double("duration_s") * frequency);
  const double vibration_time = frequency > 0 ? cycles / frequency : 0;
  const double settle_2 = prm.get_double("settle_time_s");
  prm.leave_subsection();
  prm.enter_subsection("Compression");
  const std::vector<double> levels_mpa = parse_levels(prm.get("stress_levels_MPa"), "Compression/stress_levels_MPa");
  const double stress_scale = prm.get_double("stress_scale");
  const double approach_time = prm.get_double("approach_time_s");
  const double ramp_time = prm.get_double("ramp_time_s");
  const double hold_time = prm.get_double("hold_time_s");
  const double servo_tau = prm.get_double("servo_time_constant_s");
  dem::StressHoldOptions hold;
  hold.ramp_time = ramp_time;
  hold.min_hold = hold_time;
  hold.max_hold = prm.get_double("max_hold_time_s");
  hold.window = prm.get_double("stress_window_s");
  hold.tolerance = prm.get_double("stress_tolerance");
  const double servo_integral_time = prm.get_double("servo_integral_time_s");
  if (hold.max_hold < hold.min_hold)
    throw dem::InputError(dem::cat("Compression/max_hold_time_s = ", hold.max_hold,
                                   " must not be below hold_time_s = ", hold.min_hold));
  prm.leave_subsection();
  coupling::GrainConduction conduction;
  prm.enter_subsection("Conduction");
  conduction.resistivity = 1e-6 * prm.get_double("coke_resistivity_uohm_m");
  conduction.youngs_modulus = 1e9 * prm.get_double("coke_youngs_modulus_GPa");
  conduction.poisson_ratio = prm.get_double("coke_poisson_ratio");
  conduction.electrode_resistivity = 1e-6 * prm.get_double("plunger_resistivity_uohm_m");
  conduction.electrode_youngs_modulus = 1e9 * prm.get_double("plunger_youngs_modulus_GPa");
  conduction.radius_model = prm.get("contact_radius_model") == "hertz"
                                ? coupling::ContactRadiusModel::hertz_from_force
                                : coupling::ContactRadiusModel::geometric_overlap;
  conduction.bulk_coefficient = prm.get_double("bulk_coefficient");
  conduction.force_scale = conduction.radius_model == coupling::ContactRadiusModel::hertz_from_force ? stress_scale : 1.0;
  const double z1_fraction = prm.get_double("probe_z1_fraction");
  const double z2_fraction = prm.get_double("probe_z2_fraction");
  const bool use_fe = prm.get_bool("finite_elements");
  const double voxel = 1e-3 * prm.get_double("voxel_mm");
  const int depth = int(prm.get_integer("subsampling_depth"));
  const double pore_ratio = prm.get_double("pore_conductivity_ratio");
  const std::string mixing_name = prm.get("voxel_mixing");
  const double kernel_width = 1e-3 * prm.get_double("kernel_width_mm");
  const double continuum_width = 1e-3 * prm.get_double("continuum_kernel_width_mm");
  const double continuum_critical_fraction = prm.get_double("continuum_critical_fraction");
  const double continuum_exponent = prm.get_double("continuum_exponent");
  prm.leave_subsection();
  prm.enter_subsection("Analysis");
  const double history_interval = prm.get_double("history_interval_s");
  const bool plots = prm.get_bool("plots");
  const std::filesystem::path reanalyse_state = prm.get("reanalyse_state");
  prm.leave_subsection();
  const bool reanalyse = !reanalyse_state.empty();
  if (reanalyse && !std::filesystem::is_regular_file(reanalyse_state))
    throw dem::InputError(dem::cat("Analysis/reanalyse_state: ", reanalyse_state, " is not a file"));
  SavedStudy saved_study;
  const bool has_saved_study = reanalyse && read_saved_study(reanalyse_state, saved_study);
  if (has_saved_study) {
    const char* moved = "the state stores the plunger's displacement, not the cell";
    require_same(reanalyse_state, "Cell/height_mm", saved_study.cell_height, height, 1e3, moved);
    require_same(reanalyse_state, "Cell/diameter_mm", saved_study.cell_diameter, diameter, 1e3, moved);
    require_same(reanalyse_state, "Compression/stress_scale", saved_study.stress_scale, stress_scale, 1,
                 "the network takes the DEM forces times it");
    require_same(reanalyse_state, "the last of Compression/stress_levels_MPa", saved_study.target,
                 1e6 * levels_mpa.back(), 1e-6, "the level the bed was saved at");
  } else if (reanalyse && root) {
    std::cerr << "study: warning: " << reanalyse_state.string()
              << " does not record the cell it was made in (written before the study stored it): "
                 "Cell/diameter_mm and Cell/height_mm must be those of that run, or the plunger is "
                 "analysed where it was not; the stress reported is the plunger's at save time\n";
  }
  if (!(z1_fraction < z2_fraction))
    throw dem::InputError(dem::cat("Conduction/probe_z1_fraction = ", z1_fraction,
                                   " must be below probe_z2_fraction = ", z2_fraction));
  double d_min = 1e300;
  for (const auto& g : sample.grains) d_min = std::min(d_min, double(g.diameter));
  if (use_fe && voxel > d_min)
    throw dem::InputError(dem::cat("Conduction/voxel_mm = ", voxel * 1e3,
                                   " mm is larger than the smallest grain (", d_min * 1e3,
                                   " mm volume-equivalent diameter): the phase image cannot "
                                   "resolve it; use voxel_mm <= ", d_min * 1e3));
  const coupling::VoxelMixing mixing = mixing_name == "arithmetic" ? coupling::VoxelMixing::arithmetic
                                       : mixing_name == "harmonic" ? coupling::VoxelMixing::harmonic
                                                                   : coupling::VoxelMixing::threshold;
  double unused_duration = 0;
  dem::SimulationSettings settings = read_time(prm, &unused_duration);
  settings.contact = read_contact(prm);
  prm.enter_subsection("Time");
  const double density_scale = prm.get_double("density_scale");
  prm.leave_subsection();

  // --- Scene: tube (floor + side), plunger at the top (fixed until the compression), feeder.
  dem::FeedArea area;
  area.radius = 0.5 * diameter;
  BatchFeeder feeder(sample.library, sample.grains, 0.5 * diameter, seed);
  if (!reanalyse) {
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
  walls.emplace_back("plunger", dem::PlaneGeometry{dem::Vec3(0, 0, height), -dem::Vec3::UnitZ()},
                     sample.wall_material);
  if (!reanalyse) {
    feeder.insert_batch(system, drop_gap);
    if (dem::highest_sphere_top(system) > height)
      throw dem::InputError(dem::cat("Cell/height_mm = ", height * 1e3, " mm is below the first layer of grains"));
  }
  dem::Simulation sim(system, std::move(walls), settings);
  const std::size_t floor = dem::find_wall(sim.walls(), "floor");
  const std::size_t plunger = dem::find_wall(sim.walls(), "plunger");
  const double cell_area = dem::pi * diameter * diameter / 4;
  if (!reanalyse) {
    sim.setup();
  } else {
    // The saved bed must be this input's sample: the same grain masses, one by one (sorted;
    // load_checkpoint checks the density scale, the walls and the contact law).
    dem::io::load_checkpoint(sim, reanalyse_state);
    std::vector<double> saved(system.clumps.mass.begin(), system.clumps.mass.end()), expected;
    for (const auto& g : sample.grains)
      expected.push_back(sample.materials[g.material].density * density_scale * dem::pi *
                         std::pow(double(g.diameter), 3) / 6);
    std::sort(saved.begin(), saved.end());
    std::sort(expected.begin(), expected.end());
    double worst = 0;  // largest relative difference of a grain mass
    for (std::size_t i = 0; i < std::min(saved.size(), expected.size()); ++i)
      worst = std::max(worst, std::abs(saved[i] / expected[i] - 1));
    if (saved.size() != expected.size() || system.spheres.size() == 0 || !(worst < 1e-9))
      throw dem::InputError(dem::cat("Analysis/reanalyse_state: ", reanalyse_state, " is not this input's sample (",
                                     saved.size(), " grains saved, ", sample.grains.size(), " in the input",
                                     saved.size() == expected.size() ? dem::cat("; grain masses differ by up to ", worst * 100, " %") : "",
                                     "): give the Sample, Shapes, Random and Time parameters of the run that wrote it"));
    dem::WallMotion held_plunger;  // fixed; axis and area for the plunger stress
    held_plunger.axis = -dem::Vec3::UnitZ();
    held_plunger.area = cell_area;
    sim.walls()[plunger].motion() = held_plunger;
  }
  const double dt = sim.settings().time_step;
  if (stop_for_check(context, reanalyse ? dem::cat("a re-analysis of ", reanalyse_state.string(), ", ",
                                                  sample.grains.size(), " grains")
                                        : dem::cat(sample.grains.size(), " grains, time step ", dt, " s, ",
                                                   levels_mpa.size(), " stress level(s)")))
    return 0;
  auto plunger_height = [&] { return height + sim.walls()[plunger].displacement().z(); };
  double d_mean = 0;
  for (const auto& g : sample.grains) d_mean += g.diameter / double(sample.grains.size());
  AnalysisSettings analysis;
  analysis.conduction = conduction;
  analysis.z1_fraction = z1_fraction;
  analysis.z2_fraction = z2_fraction;
  analysis.use_fe = use_fe;
  analysis.voxel = voxel;
  analysis.depth = depth;
  analysis.pore_ratio = pore_ratio;
  analysis.mixing = mixing;
  analysis.kernel_width = kernel_width;
  analysis.continuum_width = continuum_width;
  analysis.continuum_critical_fraction = continuum_critical_fraction;
  analysis.continuum_exponent = continuum_exponent;
  analysis.diameter = diameter;
  analysis.cell_area = cell_area;
  analysis.d_mean = d_mean;
  analysis.mass = sample.mass;
  analysis.solid_volume = sample.solid_volume;
  std::vector<LevelResult> results;
  std::vector<double> targets_mpa;  // the level of each result
  LevelAnalysis last;
  dem::WallMotion servo;
  dem::io::CsvTable history({"time_s", "phase", "plunger_stress_MPa", "bed_height_mm",
                             "bulk_density_g_cm3", "kinetic_energy_J"});
  if (reanalyse) {
    // The bed of the state, at the run's last level.
    last = analyse_level(sim, analysis, plunger_height(), levels_mpa.back(), communicator);
    LevelResult& r = last.result;
    if (has_saved_study) {  // the level's hold result, as the run reported it
      r.stress = saved_study.mean_stress;
      r.hold_time = saved_study.hold_time;
      r.reached = saved_study.reached;
    } else {  // an older state: the plunger stress of the last step before the save
      r.stress = stress_scale * sim.walls()[plunger].normal_stress();
      r.reached = std::abs(r.stress / (1e6 * levels_mpa.back()) - 1) <= hold.tolerance;
    }
    results.push_back(r);
    targets_mpa.push_back(levels_mpa.back());
  } else {
    const std::size_t n_layers = feeder.batches_estimate();
    const double layer_interval = n_layers > 1 ? feed_time / double(n_layers - 1) : 0;

    // --- Feed, settle, vibrate (floor and tube), settle.
    dem::io::Progress progress("study", 1.0, context.quiet || !root);
    const std::uint64_t history_every = std::max<std::uint64_t>(1, std::llround(history_interval / dt));
    int phase_id = 0;
    auto record = [&] {
      const double h = plunger_height();
      history.add_row({sim.time(), double(phase_id),
                       stress_scale * sim.walls()[plunger].normal_stress() * 1e-6, h * 1e3,
                       1e-3 * sample.mass / (cell_area * h), system.kinetic_energy()});
    };
    const double t_fill = layer_interval * double(n_layers > 0 ? n_layers - 1 : 0) + settle_1;
    double next_layer = layer_interval;
    const double t_prepared = t_fill + vibration_time + settle_2;
    const double t_total_estimate = t_prepared + approach_time + double(levels_mpa.size()) * (ramp_time + hold_time);
    auto advance_to = [&](double t_end, const char* name) {
      while (sim.time() < t_end - 0.5 * dt) {
        if (!feeder.done() && sim.time() >= next_layer - 0.5 * dt) {
          feeder.insert_batch(system, std::max(dem::highest_sphere_top(system) + drop_gap, drop_gap));
          next_layer += layer_interval;
          if (dem::highest_sphere_top(system) > height)
            throw dem::InputError(dem::cat("the feed reached the top of the tube (", height * 1e3,
                                           " mm): raise Cell/height_mm or lengthen Feed/feed_time_s"));
        }
        sim.step();
        if (sim.step_count() % history_every == 0) record();
        progress.update(sim.time() / t_total_estimate, name);
      }
    };
    record();
    advance_to(t_fill, "feed");
    // Batches that did not reach their fill leave grains for more batches at the same interval.
    double t_extra = 0;
    while (!feeder.done()) {
      const double step = std::max(layer_interval, 0.01);
      t_extra += step;
      advance_to(t_fill + t_extra, "feed");
    }
    if (t_extra > 0) advance_to(t_fill + t_extra + settle_1, "settle");
    const double t_fed = sim.time();
    if (vibration_time > 0) {
      phase_id = 1;
      for (const std::size_t w : {floor, dem::find_wall(sim.walls(), "side")}) {
        dem::WallMotion m;
        m.kind = dem::WallMotion::Kind::sinusoidal;
        m.amplitude = amplitude;
        m.frequency = frequency;
        m.phase = -2 * dem::pi * frequency * sim.time();
        sim.walls()[w].motion() = m;
      }
      advance_to(t_fed + vibration_time, "vibrate");
      for (auto& w : sim.walls()) w.motion() = dem::WallMotion{};
    }
    phase_id = 2;
    advance_to(t_fed + vibration_time + settle_2, "settle");
    const double prepared_top = dem::highest_sphere_top(system);

    // --- Servo compression. The bed stiffness K ~ (contacts across the section) k_n / (layers):
    // K ~ k_n (D / d)^2 / (H / d) with the mean grain d; gain = A / (K tau).
    const double k_n = sample.materials.pair(0, 0).normal_stiffness;
    servo.kind = dem::WallMotion::Kind::servo;
    servo.axis = -dem::Vec3::UnitZ();
    servo.area = cell_area;
    servo.servo_gain = dem::bed_servo_gain(cell_area, k_n, diameter, d_mean, prepared_top, servo_tau);
    servo.servo_integral_time = servo_integral_time;
    servo.max_speed = 0.05;
    // Approach at full speed until the plunger carries 5 % of the first level, then servo.
    phase_id = 3;
    {
      // (A servo at full speed while unloaded: Kind::constant_velocity moves by v t from t = 0.)
      const double first = 0.1e6 * levels_mpa.front() / stress_scale;
      const double speed = std::max(1e-3, (height - prepared_top) / approach_time);
      dem::WallMotion approach = servo;
      approach.target_stress = first;
      approach.max_speed = speed;
      approach.servo_gain = speed / first;
      sim.walls()[plunger].motion() = approach;
      while (sim.walls()[plunger].normal_stress() < 0.5 * first) {
        if (plunger_height() < 0.5 * prepared_top)
          throw dem::InputError("the plunger found no bed to press on (Sample/sample_mass_g too small?)");
        sim.step();
        if (sim.step_count() % history_every == 0) record();
        progress.update(sim.time() / t_total_estimate, "approach");
      }
    }
    sim.walls()[plunger].motion() = servo;

    for (std::size_t k = 0; k < levels_mpa.size(); ++k) {
      const double target = 1e6 * levels_mpa[k] / stress_scale;
      const double from = k == 0 ? 0.1 * target : 1e6 * levels_mpa[k - 1] / stress_scale;
      // Ramp, then hold until the window mean of the plunger stress is within the tolerance
      // (dem/walls/servo.h; PI servo), at most max_hold_time_s.
      const dem::StressHoldResult held = dem::ramp_and_hold(sim, plunger, from, target, hold, [&] {
        if (sim.step_count() % history_every == 0) record();
        progress.update(sim.time() / t_total_estimate, "compress");
      });
      // --- Analysis at this level.
      LevelResult r;
      r.stress = stress_scale * held.mean_stress;
      r.hold_time = held.hold_time;
      r.reached = held.reached;
      if (!held.reached && root)  // a warning, also with --quiet (which silences progress only)
        std::cerr << "study: warning: " << levels_mpa[k] << " MPa not reached within "
                  << hold.max_hold << " s of hold (window mean " << r.stress * 1e-6 << " MPa)\n";
      LevelAnalysis level = analyse_level(sim, analysis, plunger_height(), levels_mpa[k], communicator);
      level.result.stress = r.stress;
      level.result.hold_time = r.hold_time;
      level.result.reached = r.reached;
      r = level.result;
      results.push_back(r);
      targets_mpa.push_back(levels_mpa[k]);
      last = std::move(level);
      if (root && !context.quiet)
        std::cerr << std::setprecision(4) << "study: " << levels_mpa[k] << " MPa: stress "
                  << r.stress * 1e-6 << " MPa, density " << r.bulk_density * 1e-3
                  << " g/cm3, rho_network " << r.rho_network * 1e6 << " uOhm m"
                  << (use_fe ? dem::cat(", rho_FE ", r.rho_fe * 1e6, " uOhm m, rho_continuum ",
                                        r.rho_continuum * 1e6, " uOhm m")
                             : std::string())
                  << std::endl;
    }
    progress.finish();
  }
  const double wall_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // --- Everything computed: write (rank 0 writes the DEM/network files; FE is collective).
  std::unique_ptr<dem::io::RunDirectory> dir;
  if (root) {
    dir = std::make_unique<dem::io::RunDirectory>(out.directory, "study");
    dir->set_inputs(parameters_as_json(prm), context.parameter_file);
    dir->set_seed(seed);
    dir->set_ranks(int(dealii::Utilities::MPI::n_mpi_processes(communicator)));
    dir->record("sample", sample.record());
    dir->record("time_step_s", dt);
    dir->record("stress_scale", stress_scale);
    if (reanalyse) {
      dir->record("reanalysed_state", std::filesystem::absolute(reanalyse_state).string());
    } else {
      dir->record("servo_gain_m_per_s_Pa", servo.servo_gain);
      dir->record("servo_integral_time_s", servo.servo_integral_time);
    }
    {
      dem::io::Json f = dem::io::Json::object();
      f.set("fines_cutoff_mm", fines.cutoff * 1e3);
      f.set("representation", fines.cutoff > 0 ? (fines_as_spheres ? "sphere" : "clump") : "none");
      f.set("grains_in_recipe_sample", original_grains);
      f.set("grains_replaced", fines.replaced);
      f.set("representatives", fines.representatives);
      f.set("grains_simulated", sample.grains.size());
      f.set("solid_volume_relative_error", fines.volume_error);
      dir->record("fines_coarse_graining", f);
    }
    dir->record("coke_resistivity_ohm_m", conduction.resistivity);
    dir->record("contact_radius_model", conduction.radius_model == coupling::ContactRadiusModel::hertz_from_force ? "hertz" : "overlap");
    dir->record("bulk_coefficient", conduction.bulk_coefficient);
    dir->record("continuum_law", dem::cat("sigma = sigma_network ((phi - ", continuum_critical_fraction,
                                          ") / (phi_mean - ", continuum_critical_fraction, "))^",
                                          continuum_exponent, ", phi coarse-grained at w = ",
                                          (continuum_width > 0 ? continuum_width : d_mean) * 1e3, " mm"));
    dir->record("wall_time_s", wall_total);
    dir->record("steps", sim.step_count());
  }
  MPI_Barrier(communicator);
  if (use_fe && last.solver) {
    const std::string pvtu = last.solver->write_output(out.directory.string(), "conduction", 0);
    if (root) dir->add_output(pvtu);
    const std::string continuum = last.continuum_solver->write_output(out.directory.string(), "continuum", 0);
    if (root) dir->add_output(continuum);
  }
  if (!root) return 0;
  dem::io::CsvTable summary({"stress_MPa", "target_MPa", "bed_height_mm", "bulk_density_g_cm3",
                             "solid_fraction", "grain_contacts", "mean_coordination",
                             "contact_density_per_mm3", "mean_contact_radius_um",
                             "rho_network_uohm_m", "rho_network_two_probe_uohm_m", "rho_fe_uohm_m",
                             "rho_network_over_rho_coke", "rho_fe_over_rho_coke", "fe_dofs",
                             "fe_image_solid_fraction", "rho_continuum_uohm_m", "continuum_solid_fraction",
                             "hold_time_s", "target_reached"});
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    summary.add_row({r.stress * 1e-6, targets_mpa[k], r.bed_height * 1e3, r.bulk_density * 1e-3,
                     r.solid_fraction, double(r.contacts), r.coordination, r.contact_density * 1e-9,
                     r.mean_radius * 1e6, r.rho_network * 1e6, r.rho_network_2p * 1e6, r.rho_fe * 1e6,
                     r.rho_network / conduction.resistivity, r.rho_fe / conduction.resistivity,
                     r.fe_dofs, r.fe_solid_fraction, r.rho_continuum * 1e6, r.continuum_solid_fraction,
                     r.hold_time, r.reached ? 1.0 : 0.0});
  }
  std::vector<std::string> comments{
      "anode study: " + sample.population.recipe + ", resistivity vs stress by network (Holm + bulk) and FE (voxel image)",
      "stress_MPa is the measured plunger stress x stress_scale; rho_*_over_rho_coke is linear in the coke resistivity (calibration)"};
  if (reanalyse)
    comments.push_back(has_saved_study
                           ? "re-analysis of " + reanalyse_state.string() + ": stress_MPa, hold_time_s, target_reached are the saved run's at its last level"
                           : "re-analysis of " + reanalyse_state.string() + " (no saved level): stress_MPa is the plunger's at save time, not the level's hold mean");
  summary.write(dir->file("summary.csv"), comments);
  if (!reanalyse) {  // a re-analysis writes the analysis only (the bed is the state's)
    history.write(dir->file("history.csv"), {"phase: 0 feed/settle, 1 vibrate, 2 settle, 3 compression; stress physical (x stress_scale)"});
    dem::io::write_spheres_vtu(sim, dir->file("spheres.vtu"));
    dem::io::write_clumps_vtu(sim, dir->file("clumps.vtu"));
    SavedStudy saved;
    saved.cell_diameter = diameter;
    saved.cell_height = height;
    saved.stress_scale = stress_scale;
    saved.target = 1e6 * targets_mpa.back();
    saved.mean_stress = results.back().stress;
    saved.hold_time = results.back().hold_time;
    saved.reached = results.back().reached;
    dem::io::save_checkpoint(sim, dir->file("state.h5"), study_extras(saved));
  }
  {
    // The network of the last level: grain centres + electrode points, contacts with currents.
    const auto& net = last.network;
    const auto& ps = sim.system();
    std::vector<dem::Vec3> points(net.n_grains + 2);
    std::size_t free_index = ps.n_clumps();
    for (std::size_t i = 0; i < ps.spheres.size(); ++i)
      if (ps.spheres.clump[i] < 0) points[free_index++] = ps.spheres.position[i];
    for (std::size_t c = 0; c < ps.n_clumps(); ++c) points[c] = ps.clumps.position[c];
    points[net.high_node] = dem::Vec3(0, 0, plunger_height());
    points[net.ground_node] = dem::Vec3(0, 0, 0);
    std::vector<std::pair<dem::index_t, dem::index_t>> lines;
    std::vector<double> current, radius, force, conductance;
    std::vector<double> phi = last.potentials;
    for (const auto& c : net.contacts) {
      lines.emplace_back(dem::index_t(c.node_a), dem::index_t(c.node_b));
      const double pa = phi[c.node_a], pb = phi[c.node_b];
      current.push_back(std::isfinite(pa) && std::isfinite(pb) ? c.conductance * (pa - pb) : 0.0);
      radius.push_back(c.contact_radius);
      force.push_back(c.normal_force);
      conductance.push_back(c.conductance);
    }
    for (auto& p : phi)
      if (!std::isfinite(p)) p = -1;  // floating grains
    dem::io::VtuWriter w(points, lines);
    w.add_point_scalar("potential_V", phi);
    w.add_cell_scalar("current_A", current);
    w.add_cell_scalar("contact_radius_m", radius);
    w.add_cell_scalar("normal_force_N", force);
    w.add_cell_scalar("conductance_S", conductance);
    w.write(dir->file("network.vtu"));
  }
  {
    const auto& g = last.fields.grid;
    std::vector<dem::Vec3> centres;
    std::vector<double> phi, szz;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          centres.push_back(g.centre(i, j, k));
          phi.push_back(last.fields.solid_fraction[g.index(i, j, k)]);
          szz.push_back(stress_scale * last.fields.stress[g.index(i, j, k)][2]);
        }
    dem::io::VtuWriter w(centres);
    w.add_point_scalar("solid_fraction", phi);
    w.add_point_scalar("stress_zz_Pa", szz);
    w.write(dir->file("fields.vtu"));
    if (use_fe) {
      std::vector<dem::Vec3> c2;
      for (int k = 0; k < last.fe_grid.n[2]; ++k)
        for (int j = 0; j < last.fe_grid.n[1]; ++j)
          for (int i = 0; i < last.fe_grid.n[0]; ++i) c2.push_back(last.fe_grid.centre(i, j, k));
      dem::io::VtuWriter p(c2);
      p.add_point_scalar("voxel_solid_fraction", last.phase);
      p.write(dir->file("phase_image.vtu"));
    }
  }
  for (const char* f : {"summary.csv", "network.vtu", "fields.vtu"}) dir->add_output(f);
  if (!reanalyse)
    for (const char* f : {"history.csv", "spheres.vtu", "clumps.vtu", "state.h5"}) dir->add_output(f);
  if (use_fe) dir->add_output("phase_image.vtu");
  if (plots && !reanalyse) {
    // Debian's interpreter (python3-matplotlib) before whatever python3 the PATH holds.
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = python + " scripts/plot_study.py '" + dir->path().string() + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) {
      dir->add_output("resistivity_vs_stress.png");
      dir->add_output("density_vs_stress.png");
    } else {
      dir->record("plots", "scripts/plot_study.py failed or python3-matplotlib is missing");
    }
  }
  const LevelResult& final_level = results.back();
  dir->record("final_stress_MPa", final_level.stress * 1e-6);
  dir->record("final_rho_network_uohm_m", final_level.rho_network * 1e6);
  dir->record("final_rho_fe_uohm_m", final_level.rho_fe * 1e6);
  dir->record("final_rho_continuum_uohm_m", final_level.rho_continuum * 1e6);
  dir->finish();
  std::cout << std::setprecision(4) << "anode study: " << sample.population.recipe << ", "
            << sample.mass * 1e3 << " g, " << system.n_clumps() << " grains in the "
            << diameter * 1e3 << " mm cell, " << sim.step_count() << " steps\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    std::cout << "  " << r.stress * 1e-6 << " MPa"
              << (!reanalyse         ? ""
                  : has_saved_study ? dem::cat(" (the saved run's hold at the ", targets_mpa[k], " MPa level)")
                                    : dem::cat(" (plunger at save time; the ", targets_mpa[k], " MPa level's hold mean is not in this state)"))
              << ": density " << r.bulk_density * 1e-3
              << " g/cm3, Z = " << r.coordination << ", <a> = " << r.mean_radius * 1e6
              << " um, rho network " << r.rho_network * 1e6 << " uOhm m";
    if (use_fe)
      std::cout << ", rho FE (voxels) " << r.rho_fe * 1e6 << " uOhm m, rho FE (continuum) "
                << r.rho_continuum * 1e6 << " uOhm m";
    std::cout << '\n';
  }
  std::cout << "  wall time " << wall_total << " s\n  output: " << dir->path().string() << '\n';
  return 0;
}

}  // namespace

Command study_command() {
  return {"study", "compaction - conduction study of a coke bed (DEM + network + FE)",
          "Feeds a recipe's grains into the 25.4 mm resistivity cell, settles and vibrates them, "
          "compresses the bed with a servo plunger through stress levels up to 3 MPa, and at each "
          "level computes the four-probe resistivity from the contact network (Hertz radii, Holm "
          "constrictions, grain bulk path) and from FE on the voxelised packing. Writes "
          "summary.csv, history.csv (stress-density curve), PNG plots, network.vtu (contact "
          "currents), fields.vtu, phase_image.vtu, conduction_000.pvtu, continuum_000.pvtu, grains VTK, state.h5, run.json.",
          declare, run};
}

}  // namespace anode
