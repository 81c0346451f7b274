#pragma once
// Least-squares fit of the four Burger's parameters to a measured frequency sweep (thesis
// section 8.6.2), with Ceres.
//
//  - objective (eq 8.11): f = sum_j ([G'_j / G'0_j - 1]^2 + [G''_j / G''0_j - 1]^2), i.e. the
//    relative errors of storage and loss moduli (G'0, G''0 measured, G', G'' predicted);
//  - starting point (eq 8.10, after Yu and Shen): Km = |G*| at the highest frequency of the
//    sweep, Cm = |G*| / omega at the lowest (the limits of eq 8.9 taken at the sweep's ends);
//  - procedure: stage 1 holds Km, Cm at the starting point and fits Kk, Ck (as the thesis
//    does with Excel's solver) from a small grid of starting values (Kk0 = Km0 * 10^{-3..1},
//    Ck0 = Kk0 / omega for omega at the sweep's ends and middle); stage 2 frees all four from
//    the best stage-1 result. Parameters are fitted as logarithms (always positive);
//  - uncertainties: covariance = s^2 (J^T J)^{-1} at the solution, J the Jacobian of the
//    residuals, s^2 = 2 f / (2 m - 4) the residual variance (m frequencies), transformed from
//    log to linear parameters (first order: sigma_P = P sigma_lnP);
//  - failure: a sweep that cannot determine four parameters, or a fit that does not converge
//    (iteration limit, a parameter running off by 12 decades, or a minimum that leaves a
//    parameter undetermined: J^T J singular, condition number >= 1e14) throws dem::InputError
//    naming the parameter.
//
// Typical use:
//   std::vector<models::SweepPoint> sweep = ...;           // G', G'' per frequency
//   const models::BurgersFit fit = models::fit_burgers(sweep);
//   fit.parameters.maxwell_stiffness;  fit.standard_error.maxwell_stiffness;  // Km +- sigma
#include <Eigen/Core>
#include <string>
#include <vector>

#include "models/burgers.h"

namespace models {

/// One measured point of a frequency sweep.
struct SweepPoint {
  double frequency = 0;       ///< f [Hz] (omega = 2 pi f)
  double storage_modulus = 0; ///< G' [Pa], > 0
  double loss_modulus = 0;    ///< G'' [Pa], > 0
  /// From |G*| [Pa] and phase angle delta [rad]: G' = |G*| cos(delta), G'' = |G*| sin(delta).
  static SweepPoint from_polar(double frequency, double complex_modulus, double phase_angle);
};

/// Checks that `sweep` can determine the four parameters: every value finite, f > 0,
/// G' > 0, G'' > 0, and at least three distinct frequencies (two residuals each, so at least
/// two degrees of freedom are left for the uncertainty). Throws dem::InputError naming the
/// offending point (`what` + " point k").
void validate_sweep(const std::vector<SweepPoint>& sweep, const std::string& what = "sweep");

/// The thesis starting point (eq 8.10) for Km and Cm; Kk, Ck set to Km and Cm (the stage-1
/// grid replaces them). Requires a valid sweep.
BurgersParameters starting_point(const std::vector<SweepPoint>& sweep);

/// Objective of eq 8.11 for parameters `p` on `sweep`.
double relative_error_objective(const BurgersParameters& p, const std::vector<SweepPoint>& sweep);

struct FitOptions {
  int max_iterations = 200;           ///< per Ceres solve; reaching it = not converged
  double function_tolerance = 1e-12;  ///< Ceres relative cost-change tolerance
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  bool free_maxwell = true;  ///< stage 2 (all four free); false = the thesis's Km, Cm of eq 8.10
};

struct BurgersFit {
  BurgersParameters parameters;      ///< the fitted Km, Cm, Kk, Ck
  BurgersParameters starting_point;  ///< eq 8.10 (Kk, Ck: best stage-1 start)
  BurgersParameters standard_error;  ///< one standard deviation of each parameter (same units)
  /// Covariance of (Km, Cm, Kk, Ck) in this order [unit_i * unit_j];
  /// never NaN for a returned fit (an undetermined parameter throws).
  Eigen::Matrix4d covariance;
  Eigen::Matrix4d correlation;  ///< covariance normalised to a unit diagonal
  bool identifiable = false;    ///< J^T J invertible at the solution (always true when returned)
  double objective = 0;         ///< eq 8.11 at the solution
  double rms_relative_error = 0;///< sqrt(objective / (2 m))
  int n_points = 0;             ///< m
  int iterations = 0;           ///< Ceres iterations, both stages
  std::string report;           ///< Ceres brief report of the last stage
};

/// Fits `sweep` (validated first). Throws dem::InputError on a bad sweep or no convergence.
BurgersFit fit_burgers(const std::vector<SweepPoint>& sweep, const FitOptions& options = {});

/// Synthetic sweep of `p` at `frequencies` [Hz] (no noise): for tests and close-the-loop use.
std::vector<SweepPoint> synthetic_sweep(const BurgersParameters& p, const std::vector<double>& frequencies);

/// n frequencies log-spaced from f_min to f_max [Hz] inclusive (n >= 2).
std::vector<double> log_spaced(double f_min, double f_max, int n);

}  // namespace models
