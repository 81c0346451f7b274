#include "models/compressible_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/core/error.h"

namespace models {

using dem::cat;
using dem::InputError;

double loosening_coefficient(double d_fine, double d_coarse) {
  if (!(d_fine > 0 && d_coarse > 0 && d_fine <= d_coarse))
    throw InputError(cat("loosening coefficient: need 0 < d_fine = ", d_fine,
                         " <= d_coarse = ", d_coarse));
  return std::sqrt(1 - std::pow(1 - d_fine / d_coarse, 1.02));  // eq 1.62
}

double wall_effect_coefficient(double d_fine, double d_coarse) {
  if (!(d_fine > 0 && d_coarse > 0 && d_fine <= d_coarse))
    throw InputError(cat("wall effect coefficient: need 0 < d_fine = ", d_fine,
                         " <= d_coarse = ", d_coarse));
  return 1 - std::pow(1 - d_fine / d_coarse, 1.50);  // eq 1.63
}

double residual_packing_density(double actual_density, double compaction_index) {
  if (!(actual_density > 0 && actual_density < 1))
    throw InputError(cat("packing density = ", actual_density, " must be in (0, 1)"));
  if (!(compaction_index > 0))
    throw InputError(cat("compaction index K = ", compaction_index, " must be > 0"));
  const double beta = actual_density * (1 + 1 / compaction_index);
  if (beta > 1)
    throw InputError(cat("packing density ", actual_density, " at K = ", compaction_index,
                         " implies a residual density ", beta, " > 1"));
  return beta;
}

std::vector<double> volume_fractions(const std::vector<double>& w, const std::vector<double>& rho) {
  if (w.size() != rho.size() || w.empty())
    throw InputError(cat("volume fractions: ", w.size(), " mass fractions for ", rho.size(), " densities"));
  std::vector<double> y(w.size());
  double sum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!(w[i] >= 0)) throw InputError(cat("mass fraction ", i, " = ", w[i], " must be >= 0"));
    if (!(rho[i] > 0)) throw InputError(cat("apparent density ", i, " = ", rho[i], " must be > 0"));
    sum += y[i] = w[i] / rho[i];
  }
  if (!(sum > 0)) throw InputError("volume fractions: all mass fractions are 0");
  for (auto& v : y) v /= sum;
  return y;
}

CompressiblePackingModel::CompressiblePackingModel(std::vector<PackingClass> classes)
    : classes_(std::move(classes)) {
  if (classes_.empty()) throw InputError("compressible packing model: no classes");
  for (const auto& c : classes_) {
    if (!(c.diameter > 0))
      throw InputError(cat("class ", c.name, ": diameter = ", c.diameter, " must be > 0"));
    if (!(c.residual_density > 0 && c.residual_density <= 1))
      throw InputError(cat("class ", c.name, ": residual packing density = ", c.residual_density,
                           " must be in (0, 1]"));
  }
}

void CompressiblePackingModel::check(const std::vector<double>& y) const {
  if (y.size() != classes_.size())
    throw InputError(cat("compressible packing model: ", y.size(), " volume fractions for ",
                         classes_.size(), " classes"));
  double sum = 0;
  for (double v : y) {
    if (!(v >= 0)) throw InputError(cat("volume fraction ", v, " must be >= 0"));
    sum += v;
  }
  if (std::abs(sum - 1) > 1e-9) throw InputError(cat("volume fractions sum to ", sum, ", not 1"));
}

std::vector<double> CompressiblePackingModel::partial_virtual_densities(const std::vector<double>& y) const {
  check(y);
  const std::size_t n = classes_.size();
  std::vector<double> gamma(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double di = classes_[i].diameter, bi = classes_[i].residual_density;
    double denominator = 1;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || y[j] == 0) continue;
      const double dj = classes_[j].diameter, bj = classes_[j].residual_density;
      if (dj > di) {  // j coarser: wall effect on i
        const double b = wall_effect_coefficient(di, dj);
        denominator -= (1 - bi + b * bi * (1 - 1 / bj)) * y[j];
      } else {  // j finer (or equal): loosening of i
        const double a = loosening_coefficient(dj, di);
        denominator -= (1 - a * bi / bj) * y[j];
      }
    }
    gamma[i] = bi / denominator;
  }
  return gamma;
}

double CompressiblePackingModel::virtual_density(const std::vector<double>& y) const {
  const auto gamma = partial_virtual_densities(y);
  double g = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < gamma.size(); ++i)
    if (y[i] > 0) g = std::min(g, gamma[i]);
  return g;
}

double CompressiblePackingModel::compaction_index(const std::vector<double>& y, double phi) const {
  const auto gamma = partial_virtual_densities(y);
  double k = 0;
  for (std::size_t i = 0; i < gamma.size(); ++i) {
    if (y[i] == 0) continue;
    if (!(phi > 0 && phi < gamma[i]))
      throw InputError(cat("packing density ", phi, " must lie in (0, gamma_i = ", gamma[i], ")"));
    k += (y[i] / classes_[i].residual_density) / (1 / phi - 1 / gamma[i]);  // eq 1.64
  }
  return k;
}

double CompressiblePackingModel::packing_density(const std::vector<double>& y, double k) const {
  if (!(k > 0)) throw InputError(cat("compaction index K = ", k, " must be > 0"));
  const double gamma = virtual_density(y);
  // K(phi) rises monotonically from 0 (phi -> 0) to infinity (phi -> gamma): bisection.
  double lo = 0, hi = gamma;
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (compaction_index(y, mid) < k ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace models
