#pragma once
// De Larrard's compressible packing model (CPM) of a multi-class granular mix:
// F. de Larrard, Concrete Mixture Proportioning: A Scientific Approach, E & FN Spon, 1999,
// chapter 1 (eqs 1.48-1.50, 1.62-1.64, table 1.1); Sedran & de Larrard (1994).
//
// Classes i = 1..n, sorted from coarse (d_1) to fine (d_n), solid volume fractions y_i
// (sum 1) and residual packing densities beta_i (the virtual density of the class alone).
//  - Virtual packing density when class i is dominant (eq 1.50):
//      gamma_i = beta_i / (1 - sum_{j<i} [1 - beta_i + b_ij beta_i (1 - 1/beta_j)] y_j
//                            - sum_{j>i} [1 - a_ij beta_i / beta_j] y_j),
//    gamma = min_i gamma_i. j < i are coarser (wall effect b_ij they exert on class i),
//    j > i finer (loosening effect a_ij they exert on class i).
//  - Interaction coefficients for size ratio d_fine / d_coarse (eqs 1.62-1.63, fitted by de
//    Larrard on rounded and crushed aggregates):
//      loosening  a_ij = sqrt(1 - (1 - d_j/d_i)^1.02)   (j finer than i),
//      wall       b_ij = 1 - (1 - d_i/d_j)^1.50         (j coarser than i).
//    Both vanish for very different sizes and tend to 1 for equal sizes.
//  - Compaction index (eq 1.64): K = sum_i (y_i / beta_i) / (1/phi - 1/gamma_i); the actual
//    packing density phi < gamma solves K(phi) = K of the placing process. Table 1.1:
//    pouring 4.1, sticking with a rod 4.5, VIBRATION 4.75, vibration + 10 kPa 9, virtual
//    infinity. The VBD test (ASTM D4292, vibration without load) uses K = 4.75.
//  - A mono class gives K = 1 / (beta/phi - 1), so a measured mono-class packing density phi
//    (e.g. VBD / apparent density) yields beta = phi (1 + 1/K) (residual_packing_density).
// Limits (tested): one class returns its own phi; two classes of very different sizes reach
// the Furnas maximum gamma = beta_1 + (1 - beta_1) beta_2 at y_1 = beta_1 / gamma.
#include <string>
#include <vector>

namespace models {

/// One size class of the mix.
struct PackingClass {
  std::string name;               ///< e.g. "-4+8"
  double diameter = 0;            ///< characteristic size [m] (sieve classes: sqrt(d_min d_max))
  double residual_density = 0;    ///< beta_i in (0, 1]: virtual packing density of the class alone
};

/// The compaction index of vibration (de Larrard 1999, table 1.1), used for the VBD test.
inline constexpr double vibration_compaction_index = 4.75;

/// Loosening effect exerted by a finer class (d_fine) on a coarser one (d_coarse).
double loosening_coefficient(double d_fine, double d_coarse);
/// Wall effect exerted by a coarser class (d_coarse) on a finer one (d_fine).
double wall_effect_coefficient(double d_fine, double d_coarse);

/// beta from a measured mono-class packing density phi at compaction index K.
double residual_packing_density(double actual_density, double compaction_index);

/// Mix solid volume fractions from mass fractions and apparent (particle) densities:
/// y_i = (w_i / rho_i) / sum_j (w_j / rho_j).
std::vector<double> volume_fractions(const std::vector<double>& mass_fractions,
                                     const std::vector<double>& apparent_densities);

class CompressiblePackingModel {
 public:
  /// Throws dem::InputError unless every class has d > 0 and beta in (0, 1].
  explicit CompressiblePackingModel(std::vector<PackingClass> classes);

  const std::vector<PackingClass>& classes() const { return classes_; }  ///< as given
  std::size_t n_classes() const { return classes_.size(); }

  /// gamma_i for the volume fractions y (in the order of classes(); sum 1, y_i >= 0).
  std::vector<double> partial_virtual_densities(const std::vector<double>& y) const;
  /// gamma = min_i over the classes present (y_i > 0).
  double virtual_density(const std::vector<double>& y) const;
  /// K(phi) of eq 1.64 for phi in (0, gamma).
  double compaction_index(const std::vector<double>& y, double phi) const;
  /// The actual packing density phi with K(phi) = K (bisection to 1e-12).
  double packing_density(const std::vector<double>& y,
                         double compaction_index = vibration_compaction_index) const;

 private:
  void check(const std::vector<double>& y) const;
  std::vector<PackingClass> classes_;
};

}  // namespace models
