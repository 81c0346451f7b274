#include "models/burgers_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/core/error.h"

namespace models {

namespace {

constexpr double two_pi = 2.0 * M_PI;
/// A parameter that moves this many decades from its start has run away (no minimum).
constexpr double runaway_decades = 12.0;

// Residuals of eq 8.11 at one frequency; parameters are ln(Km, Cm, Kk, Ck).
struct RelativeErrorResidual {
  double omega, storage, loss;
  template <class T>
  bool operator()(const T* const log_p, T* residual) const {
    using std::exp;
    const T km = exp(log_p[0]), cm = exp(log_p[1]), kk = exp(log_p[2]), ck = exp(log_p[3]);
    const T kelvin = kk * kk + omega * omega * ck * ck;
    const T d_storage = 1.0 / km + kk / kelvin;                 // eq 8.7
    const T d_loss = 1.0 / (omega * cm) + omega * ck / kelvin;  // eq 8.8
    const T d2 = d_storage * d_storage + d_loss * d_loss;
    residual[0] = d_storage / d2 / storage - 1.0;  // G' / G'0 - 1
    residual[1] = d_loss / d2 / loss - 1.0;        // G'' / G''0 - 1
    return true;
  }
};

struct Stage {
  double log_p[4];
  ceres::Solver::Summary summary;
};

Stage solve(const std::vector<SweepPoint>& sweep, const double start[4], bool hold_maxwell,
            const FitOptions& options) {
  Stage s;
  std::copy(start, start + 4, s.log_p);
  ceres::Problem problem;
  for (const auto& pt : sweep)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativeErrorResidual, 2, 4>(
                                 new RelativeErrorResidual{two_pi * pt.frequency, pt.storage_modulus,
                                                           pt.loss_modulus}),
                             nullptr, s.log_p);
  if (hold_maxwell) problem.SetManifold(s.log_p, new ceres::SubsetManifold(4, {0, 1}));
  const double span = runaway_decades * std::log(10.0);
  for (int k = 0; k < 4; ++k) {
    problem.SetParameterLowerBound(s.log_p, k, start[k] - span);
    problem.SetParameterUpperBound(s.log_p, k, start[k] + span);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  ceres::Solve(o, &problem, &s.summary);
  return s;
}

BurgersParameters from_log(const double log_p[4]) {
  return {std::exp(log_p[0]), std::exp(log_p[1]), std::exp(log_p[2]), std::exp(log_p[3])};
}

}  // namespace

SweepPoint SweepPoint::from_polar(double frequency, double complex_modulus, double phase_angle) {
  return {frequency, complex_modulus * std::cos(phase_angle), complex_modulus * std::sin(phase_angle)};
}

void validate_sweep(const std::vector<SweepPoint>& sweep, const std::string& what) {
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const SweepPoint& p = sweep[k];
    const auto where = [&] { return dem::cat(what, " point ", k + 1, " (f = ", p.frequency, " Hz): "); };
    if (!std::isfinite(p.frequency) || p.frequency <= 0)
      throw dem::InputError(where() + "frequency must be finite and > 0");
    if (!std::isfinite(p.storage_modulus) || p.storage_modulus <= 0)
      throw dem::InputError(dem::cat(where(), "storage modulus G' = ", p.storage_modulus,
                                     " Pa must be finite and > 0 (phase angle in (0, 90) deg)"));
    if (!std::isfinite(p.loss_modulus) || p.loss_modulus <= 0)
      throw dem::InputError(dem::cat(where(), "loss modulus G'' = ", p.loss_modulus,
                                     " Pa must be finite and > 0 (phase angle in (0, 90) deg)"));
  }
  std::vector<double> f;
  for (const auto& p : sweep) f.push_back(p.frequency);
  std::sort(f.begin(), f.end());
  const auto distinct = std::unique(f.begin(), f.end(), [](double a, double b) {
                          return std::abs(a - b) <= 1e-9 * std::max(a, b);
                        }) - f.begin();
  if (distinct < 3)
    throw dem::InputError(dem::cat(what, ": ", distinct, " distinct frequenc", distinct == 1 ? "y" : "ies",
                                   " (", sweep.size(), " points); a Burger's fit of four parameters "
                                   "needs a frequency sweep with at least 3 distinct frequencies"));
}

BurgersParameters starting_point(const std::vector<SweepPoint>& sweep) {
  validate_sweep(sweep);
  const auto by_frequency = [](const SweepPoint& a, const SweepPoint& b) { return a.frequency < b.frequency; };
  const SweepPoint& low = *std::min_element(sweep.begin(), sweep.end(), by_frequency);
  const SweepPoint& high = *std::max_element(sweep.begin(), sweep.end(), by_frequency);
  const double g_high = std::hypot(high.storage_modulus, high.loss_modulus);
  const double g_low = std::hypot(low.storage_modulus, low.loss_modulus);
  BurgersParameters p;
  p.maxwell_stiffness = g_high;                               // eq 8.10: Km = |G*| at omega_max
  p.maxwell_viscosity = g_low / (two_pi * low.frequency);     // eq 8.10: Cm = |G*| / omega at omega_min
  p.kelvin_stiffness = p.maxwell_stiffness;
  p.kelvin_viscosity = p.maxwell_viscosity;
  return p;
}

double relative_error_objective(const BurgersParameters& p, const std::vector<SweepPoint>& sweep) {
  double f = 0;
  for (const auto& pt : sweep) {
    const DynamicResponse r = dynamic_response(p, two_pi * pt.frequency);
    f += std::pow(r.storage_modulus / pt.storage_modulus - 1, 2) +
         std::pow(r.loss_modulus / pt.loss_modulus - 1, 2);
  }
  return f;
}

BurgersFit fit_burgers(const std::vector<SweepPoint>& sweep, const FitOptions& options) {
  validate_sweep(sweep);
  if (options.max_iterations < 1)
    throw dem::InputError(dem::cat("max_iterations = ", options.max_iterations, " must be >= 1"));
  const BurgersParameters start = starting_point(sweep);
  double f_min = sweep[0].frequency, f_max = f_min;
  for (const auto& p : sweep) f_min = std::min(f_min, p.frequency), f_max = std::max(f_max, p.frequency);
  const double omegas[3] = {two_pi * f_min, two_pi * std::sqrt(f_min * f_max), two_pi * f_max};

  // Stage 1: Km, Cm held at eq 8.10; Kk, Ck from a grid of starts (best objective wins).
  BurgersFit fit;
  Stage best;
  double best_cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (int decade = -3; decade <= 1; ++decade)
    for (double omega : omegas) {
      const double kk0 = start.maxwell_stiffness * std::pow(10.0, decade);
      const double log_start[4] = {std::log(start.maxwell_stiffness), std::log(start.maxwell_viscosity),
                                   std::log(kk0), std::log(kk0 / omega)};
      Stage s = solve(sweep, log_start, true, options);
      iterations += int(s.summary.iterations.size());
      if (s.summary.IsSolutionUsable() && s.summary.final_cost < best_cost) {
        best_cost = s.summary.final_cost;
        best = s;
      }
    }
  if (!std::isfinite(best_cost))
    throw dem::InputError("Burger's fit: no stage-1 start gave a usable solution (the sweep is not "
                          "described by a Burger's model)");
  fit.starting_point = start;
  fit.starting_point.kelvin_stiffness = std::exp(best.log_p[2]);
  fit.starting_point.kelvin_viscosity = std::exp(best.log_p[3]);

  // Stage 2: all four free (or stage 1 is the result, as in the thesis).
  Stage final_stage = best;
  if (options.free_maxwell) {
    final_stage = solve(sweep, best.log_p, false, options);
    iterations += int(final_stage.summary.iterations.size());
  }
  const ceres::Solver::Summary& summary = final_stage.summary;
  if (summary.termination_type != ceres::CONVERGENCE)
    throw dem::InputError(dem::cat("Burger's fit did not converge after ", summary.iterations.size(),
                                   " iterations (max_iterations = ", options.max_iterations,
                                   "): ", summary.message));
  const char* names[4] = {"Km", "Cm", "Kk", "Ck"};
  const double log_start[4] = {std::log(start.maxwell_stiffness), std::log(start.maxwell_viscosity),
                               best.log_p[2], best.log_p[3]};
  for (int k = 0; k < 4; ++k)
    if (std::abs(final_stage.log_p[k] - log_start[k]) > 0.999 * runaway_decades * std::log(10.0))
      throw dem::InputError(dem::cat("Burger's fit did not converge: ", names[k], " ran ", runaway_decades,
                                     " decades away from its start (the sweep does not determine it)"));

  fit.parameters = from_log(final_stage.log_p);
  fit.n_points = int(sweep.size());
  fit.iterations = iterations;
  fit.objective = relative_error_objective(fit.parameters, sweep);
  fit.rms_relative_error = std::sqrt(fit.objective / (2.0 * sweep.size()));
  fit.report = summary.BriefReport();

  // Uncertainty: covariance of ln P = s^2 (J^T J)^{-1}, J d(residual)/d(ln P) at the solution.
  Eigen::MatrixXd jacobian(2 * sweep.size(), 4);
  for (std::size_t j = 0; j < sweep.size(); ++j) {
    RelativeErrorResidual r{two_pi * sweep[j].frequency, sweep[j].storage_modulus, sweep[j].loss_modulus};
    using Jet = ceres::Jet<double, 4>;
    Jet x[4], out[2];
    for (int k = 0; k < 4; ++k) x[k] = Jet(final_stage.log_p[k], k);
    r(x, out);
    for (int i = 0; i < 2; ++i) jacobian.row(2 * j + i) = out[i].v.transpose();
  }
  const Eigen::Matrix4d normal = jacobian.transpose() * jacobian;
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(normal);
  const double condition = svd.singularValues()(0) / svd.singularValues()(3);
  fit.identifiable = lu.isInvertible() && condition < 1e14;
  if (!fit.identifiable) {
    // The direction of the (near) null space names the parameter the sweep does not fix.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(normal);
    int worst = 0;
    eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
    throw dem::InputError(dem::cat("Burger's fit did not converge to a determined minimum: the sweep does "
                                   "not determine ", names[worst], " (it drifted to ", std::exp(final_stage.log_p[worst]),
                                   "; condition number of J^T J = ", condition,
                                   "). Measure lower/higher frequencies or fix the model."));
  }
  const double p[4] = {fit.parameters.maxwell_stiffness, fit.parameters.maxwell_viscosity,
                       fit.parameters.kelvin_stiffness, fit.parameters.kelvin_viscosity};
  if (fit.identifiable) {
    const double dof = 2.0 * sweep.size() - 4.0;
    const Eigen::Matrix4d log_cov = (fit.objective / dof) * lu.inverse();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) fit.covariance(a, b) = p[a] * p[b] * log_cov(a, b);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        fit.correlation(a, b) = fit.covariance(a, b) / std::sqrt(fit.covariance(a, a) * fit.covariance(b, b));
  } else {
    fit.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
    fit.correlation.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  fit.standard_error = {std::sqrt(fit.covariance(0, 0)), std::sqrt(fit.covariance(1, 1)),
                        std::sqrt(fit.covariance(2, 2)), std::sqrt(fit.covariance(3, 3))};
  return fit;
}

std::vector<SweepPoint> synthetic_sweep(const BurgersParameters& p, const std::vector<double>& frequencies) {
  std::vector<SweepPoint> sweep;
  for (double f : frequencies) {
    const DynamicResponse r = dynamic_response(p, two_pi * f);
    sweep.push_back({f, r.storage_modulus, r.loss_modulus});
  }
  return sweep;
}

std::vector<double> log_spaced(double f_min, double f_max, int n) {
  if (n < 2 || !(f_min > 0) || !(f_max > f_min))
    throw dem::InputError(dem::cat("log_spaced(", f_min, ", ", f_max, ", ", n, "): need 0 < f_min < f_max, n >= 2"));
  std::vector<double> f(n);
  for (int k = 0; k < n; ++k) f[k] = f_min * std::pow(f_max / f_min, double(k) / (n - 1));
  return f;
}

}  // namespace models
