#pragma once
// Recipe -> bodies: from a dry-aggregate recipe (weight percent per sieve fraction, thesis
// tables 6.1, 6.4, 9.4), the sieve fractions with their apparent (particle) density (tables
// 4.1, 6.1, 6.2) and, where measured, the size distribution inside a fraction (table 5.1),
// build the particle population of a sample of given mass: per body its size fraction,
// volume-equivalent diameter, mass and shape index. Deterministic for a seed.
//
// Conventions and assumptions (also in docs/shapes.md, "Recipe -> bodies"):
//  - A body's "diameter" is its volume-equivalent sphere diameter d: V = pi d^3 / 6 and
//    m = rho_apparent V. A clump template is scaled to that volume at insertion.
//  - Inside a fraction with a measured distribution (psd_within_fraction_ch5.csv: percent by
//    NUMBER per diameter interval) an interval is drawn with its number probability, then d is
//    uniform inside the interval. The measured diameters (image analysis) are taken as
//    volume-equivalent diameters.
//  - Inside a fraction without one (every fraction of recipes.csv), d is uniform BY NUMBER
//    between the sieve openings d_min and d_max (DiameterModel::uniform_number). The
//    alternative DiameterModel::uniform_mass (mass uniform in d, number density ~ d^-3) is
//    offered for sensitivity studies.
//  - Mass closure: bodies are drawn until the next one would overshoot the fraction's target
//    mass; the remainder r is then given to one last body of diameter (6 r / (pi rho))^(1/3)
//    if that diameter lies inside the fraction's range, else it is left out (so the deficit is
//    below the mass of the fraction's smallest body). FractionSummary reports what was made.
//  - Weight percents are normalised by their sum (Standard sums to 99.9); a sum outside
//    [99, 101] is an input error.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "dem/core/types.h"

namespace dem {

/// A sieve fraction, e.g. "-4+8": passes mesh 4 (d_max), retained on mesh 8 (d_min).
struct SizeFraction {
  std::string name;           ///< US mesh notation as in the thesis, e.g. "-4+8"
  real d_min = 0;             ///< lower sieve opening [m]
  real d_max = 0;             ///< upper sieve opening [m]
  real apparent_density = 0;  ///< particle density incl. closed pores [kg/m^3]; 0 = not measured
};

/// One interval of a measured within-fraction size distribution.
struct DiameterInterval {
  real d_lo = 0;              ///< [m]
  real d_hi = 0;              ///< [m]
  real number_fraction = 0;   ///< share of the bodies (by number) in [d_lo, d_hi), sums to 1
};

struct RecipeComponent {
  std::string fraction;       ///< name of a SizeFraction
  real mass_fraction = 0;     ///< in [0, 1]; the components of a recipe sum to 1
};

struct Recipe {
  std::string name;
  std::vector<RecipeComponent> components;  ///< only fractions with a non-zero share
  /// Measured VBD [kg/m^3] where the reference gives it (NaN = not given / withheld).
  real measured_vbd = std::numeric_limits<real>::quiet_NaN();
  /// Measured bed resistivity at 3 MPa [ohm m] (NaN = not given / withheld).
  real measured_resistivity = std::numeric_limits<real>::quiet_NaN();
};

/// US standard sieve openings as printed in the thesis (mesh 4 -> 4.76 mm, 6 -> 3.36 mm,
/// 8 -> 2.38 mm, 14 -> 1.41 mm, 30 -> 0.595 mm, 50 -> 0.297 mm, 100 -> 0.149 mm,
/// 200 -> 0.074 mm) [m]. Throws InputError for a mesh number not in this table.
real sieve_opening(int mesh);

/// A fraction from its name ("-4+6") with the openings of sieve_opening() and the given
/// apparent density [kg/m^3]; for fractions not listed in size_fractions.csv (the chapter 5
/// fractions -4+6 and -6+14). Throws InputError for a malformed name.
SizeFraction fraction_from_sieves(const std::string& name, real apparent_density);

/// Sieve fractions, their measured size distributions, and look-up by name.
struct GrainCatalogue {
  std::vector<SizeFraction> fractions;
  std::map<std::string, std::vector<DiameterInterval>> distributions;  ///< by fraction name

  /// Throws InputError naming the known fractions if `name` is not one.
  const SizeFraction& fraction(const std::string& name) const;
  bool has_distribution(const std::string& name) const { return distributions.count(name) > 0; }
  /// Adds (or replaces) a fraction.
  void add(const SizeFraction& fraction);
};

/// Reads size_fractions.csv (columns fraction_mesh,d_min_mm,d_max_mm,apparent_density_g_cm3;
/// an empty density means "not measured"). Throws InputError "<file>:<line>: column <k>
/// (<name>): ..." for anything malformed.
std::vector<SizeFraction> read_size_fractions(const std::filesystem::path& path);

/// Reads psd_within_fraction_ch5.csv (fraction_mesh,d_lo_mm,d_hi_mm,percent, percent by number).
/// Percent per fraction must sum to 100 +- 1 (normalised to 1); intervals must not overlap.
std::map<std::string, std::vector<DiameterInterval>> read_within_fraction_distributions(
    const std::filesystem::path& path);

/// Reads recipes.csv (recipe,w_4_8,w_8_14,...,vbd_g_cm3,resistivity_uohm_m). A column
/// "w_A_B" is the fraction "-A+B". Every weight must be a number >= 0 (empty = 0) and each
/// recipe's weights must sum to 100 +- 1.
std::vector<Recipe> read_recipes(const std::filesystem::path& path);

/// The reference tables of a directory (size_fractions.csv, psd_within_fraction_ch5.csv) plus the
/// chapter 5 fractions -4+6 (1377 kg/m^3) and -6+14 (1532 kg/m^3) of vbd_chapter5.csv, whose
/// measured distributions are in the psd file.
GrainCatalogue read_grain_catalogue(const std::filesystem::path& reference_directory);

/// Finds a recipe by name; throws InputError listing the known names.
const Recipe& find_recipe(const std::vector<Recipe>& recipes, const std::string& name);

/// A mono-fraction "recipe" (100 % of one fraction).
Recipe mono_fraction_recipe(const std::string& fraction);

enum class DiameterModel {
  uniform_number,  ///< d uniform by number in [d_min, d_max] (default assumption)
  uniform_mass,    ///< mass uniform in d (number density ~ d^-3)
};

/// How shape indices are drawn from a library of `n_shapes` templates.
struct ShapeSelection {
  std::uint32_t n_shapes = 60;
  /// Optional: sphericity of each template (size n_shapes) and a target mean. The index is then
  /// drawn with probabilities p_i ~ exp(lambda psi_i), lambda solved so that sum p_i psi_i =
  /// target (the least-biased re-weighting of the library towards that mean). 0 = uniform.
  std::vector<real> sphericity;
  real target_mean_sphericity = 0;
};

struct PopulationOptions {
  real sample_mass = 0.010;  ///< [kg]
  std::uint64_t seed = 1;
  DiameterModel default_model = DiameterModel::uniform_number;
  bool use_measured_distributions = true;  ///< use GrainCatalogue::distributions where present
  /// Volume-equivalent / measured diameter for the measured distributions (1 = take the image
  /// analysis diameters as volume-equivalent). Table 5.1 of -6+14 at 1532 kg/m^3 gives a mean
  /// body mass of 13.2 mg where the thesis (5.6.2) states 9.3 mg, i.e. a ratio ~0.89; the
  /// default keeps the data as printed (see docs/shapes.md).
  real measured_diameter_scale = 1;
  bool shuffle = true;                     ///< mix the fractions (else grouped by fraction)
  ShapeSelection shapes;                   ///< for every fraction unless overridden below
  std::map<std::string, ShapeSelection> shapes_per_fraction;
};

struct BodySpec {
  std::uint16_t fraction = 0;   ///< index into Population::fractions
  real diameter = 0;            ///< volume-equivalent diameter [m]
  real mass = 0;                ///< [kg]
  std::uint32_t shape_index = 0;
  real volume() const { return pi * diameter * diameter * diameter / 6.0; }
};

struct FractionSummary {
  std::string fraction;
  real target_mass = 0;      ///< [kg]
  real generated_mass = 0;   ///< [kg]
  std::size_t n_bodies = 0;
  real mean_diameter = 0;    ///< number mean [m]
  real min_diameter = 0, max_diameter = 0;  ///< [m]
  real mean_sphericity = 0;  ///< of the drawn shapes (0 if no sphericities were given)
  std::string distribution;  ///< "measured (table 5.1)", "uniform by number (assumed)", ...
  real relative_mass_error() const { return (generated_mass - target_mass) / target_mass; }
};

struct Population {
  std::string recipe;
  std::vector<SizeFraction> fractions;  ///< the recipe's fractions, in recipe order
  std::vector<BodySpec> bodies;
  std::vector<FractionSummary> summary;  ///< one per fraction
  real total_mass() const;
  /// Solid volume [m^3] (sum of body volumes).
  real total_volume() const;
};

/// Builds the population of `options.sample_mass` of `recipe`. Throws InputError if a fraction
/// is unknown, has no apparent density, or the sample mass is not positive.
Population generate_population(const Recipe& recipe, const GrainCatalogue& catalogue,
                               const PopulationOptions& options);

/// Probabilities p_i ~ exp(lambda psi_i) with sum p_i psi_i = target (bisection on lambda).
/// Throws InputError if target is outside (min psi, max psi).
std::vector<real> tilted_shape_weights(const std::vector<real>& sphericity, real target);

}  // namespace dem
