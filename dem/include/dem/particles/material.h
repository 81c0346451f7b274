#pragma once
// Material of a body or wall, and the per-pair contact parameters derived from two materials.
#include <optional>
#include <string>
#include <vector>

#include "dem/contact/burgers_parameters.h"
#include "dem/contact/normal_model_kind.h"
#include "dem/core/types.h"

namespace dem {

/// Properties of one material. Stiffnesses are per-body values combined in series for a contact
/// (thesis eqs 3.7-3.8); moduli enter the Hertz-Mindlin law through E* and G*.
struct Material {
  std::string name = "default";
  real density = 1500;                 ///< [kg/m^3] apparent (particle) density
  real normal_stiffness = 2e4;         ///< k_n of the body [N/m] (linear law)
  real tangential_stiffness = 2e4;     ///< k_s of the body [N/m] (linear law)
  real youngs_modulus = 1e8;           ///< E [Pa] (Hertz-Mindlin law)
  real poisson_ratio = 0.3;            ///< nu [-]
  real friction = 0.5;                 ///< Coulomb coefficient mu [-]
  real restitution = 0.5;              ///< coefficient of restitution e in (0, 1]
  real rolling_friction = 0.0;         ///< rolling resistance coefficient mu_r [-] (0 = off)
  real rolling_damping_ratio = 0.0;    ///< eta_r of the rolling spring's dashpot [-] (epsd only)
  real tangential_damping_ratio = 0.5; ///< c_t / c_n [-]
  /// Burger's viscoelastic material (pitch): every pair with this material uses the Burger's
  /// contact law with these macroscale parameters (coke-coke stays elastic; thesis fig. 8.1).
  std::optional<BurgersMaterial> burgers;

  /// Throws InputError naming the parameter if a value is out of its physical range.
  void validate() const;
  real shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
};

/// Contact parameters of one material pair, precomputed at setup (style G4).
struct PairParameters {
  real normal_stiffness;          ///< k_n = kA kB / (kA + kB) [N/m]   (eq 3.7)
  real tangential_stiffness;      ///< k_s = sA sB / (sA + sB) [N/m]   (eq 3.8)
  real effective_modulus;         ///< E*: 1/E* = (1-nuA^2)/EA + (1-nuB^2)/EB [Pa]
  real effective_shear_modulus;   ///< G*: 1/G* = (2-nuA)/GA + (2-nuB)/GB [Pa]
  real friction;                  ///< mu [-]
  real restitution;               ///< e [-]
  real rolling_friction;          ///< mu_r [-]
  real rolling_damping_ratio;     ///< eta_r [-] (rolling_model epsd; see rolling_model.h)
  real tangential_damping_ratio;  ///< c_t / c_n [-]
  /// Linear law: c_n = linear_damping * sqrt(m* k_n), linear_damping = 2 zeta,
  /// zeta = -ln e / sqrt(pi^2 + ln^2 e) (exact restitution e for the linear spring-dashpot).
  real linear_damping;
  /// Hertz law: c_n = hertz_damping * sqrt(S_n m*), hertz_damping = -2 sqrt(5/6) beta,
  /// beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji-type damping).
  real hertz_damping;
  /// Normal model of this pair (pair_default = the simulation's choice).
  NormalModel normal_model = NormalModel::pair_default;
  /// Burger's law: macroscale pair values P_pair [Pa, Pa.s]; the contact uses 4 R* P_pair
  /// (eqs 7.14-7.15, see burgers_model.h). Both materials Burger's: 2 PA PB / (PA + PB);
  /// one of them: its own values (the elastic partner is rigid).
  BurgersElements burgers_normal, burgers_tangential;
  real tensile_strength = 0;  ///< sigma_t [Pa] (weaker of the two materials)
  real shear_strength = 0;    ///< tau_c [Pa]
};

/// Named overrides of one material pair that beat the mixing rule (e.g. coke-wall friction).
struct PairOverride {
  std::string material_a, material_b;
  std::optional<real> friction, restitution, rolling_friction, normal_stiffness,
      tangential_stiffness;
  std::optional<NormalModel> normal_model;  ///< e.g. Hertz for coke-wall, linear elsewhere
  std::optional<BurgersMaterial> burgers;   ///< Burger's values of the pair (sets normal_model)
};

/// Table of PairParameters for every ordered material pair, built once.
class MaterialTable {
 public:
  /// Adds a material and returns its index. Names must be unique.
  std::uint16_t add(const Material& m);
  std::size_t size() const { return materials_.size(); }
  const Material& operator[](std::size_t i) const { return materials_[i]; }
  std::uint16_t index_of(const std::string& name) const;
  void add_override(const PairOverride& o);

  /// Builds the pair table (mixing rules + overrides). Must be called after the last add().
  void finalize();
  const PairParameters& pair(std::size_t a, std::size_t b) const {
    return pairs_[a * materials_.size() + b];
  }
  bool finalized() const { return !pairs_.empty(); }
  /// True if some pair overrides the normal model.
  bool has_pairwise_models() const;
  /// True if some pair uses `model`, or (for pair_default pairs) `default_model` is `model`.
  bool uses_model(NormalModel model, NormalModel default_model) const;
  /// True if every pair uses `model` (pair_default pairs: `default_model`).
  bool all_pairs_use(NormalModel model, NormalModel default_model) const;

 private:
  std::vector<Material> materials_;
  std::vector<PairOverride> overrides_;
  std::vector<PairParameters> pairs_;
};

/// Damping factor 2 zeta of the linear spring-dashpot for restitution e.
real linear_damping_factor(real restitution);
/// Damping factor -2 sqrt(5/6) beta of the Hertz (Tsuji) dashpot for restitution e.
real hertz_damping_factor(real restitution);

}  // namespace dem
