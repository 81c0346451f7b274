#include "calibrate/inversion.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dem/core/error.h"

namespace anode {

std::vector<double> isotonic_fit(const std::vector<double>& y, const std::vector<double>& w) {
  if (!w.empty() && w.size() != y.size())
    throw dem::InputError(dem::cat("isotonic fit: ", w.size(), " weights for ", y.size(), " values"));
  struct Block {
    double mean, weight;
    std::size_t count;
  };
  std::vector<Block> blocks;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double wk = w.empty() ? 1.0 : w[k];
    if (!(wk > 0) || !std::isfinite(y[k]))
      throw dem::InputError(dem::cat("isotonic fit: value ", k, " (", y[k], ", weight ", wk,
                                     ") must be finite with a positive weight"));
    blocks.push_back({y[k], wk, 1});
    // Pool while the last two blocks violate the order.
    while (blocks.size() > 1 && blocks[blocks.size() - 2].mean > blocks.back().mean) {
      Block& a = blocks[blocks.size() - 2];
      const Block& b = blocks.back();
      a.mean = (a.mean * a.weight + b.mean * b.weight) / (a.weight + b.weight);
      a.weight += b.weight;
      a.count += b.count;
      blocks.pop_back();
    }
  }
  std::vector<double> fit;
  for (const Block& b : blocks) fit.insert(fit.end(), b.count, b.mean);
  return fit;
}

IncreasingFit fit_increasing(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.empty())
    throw dem::InputError(dem::cat("increasing fit: ", x.size(), " abscissae and ", y.size(),
                                   " figures (need the same number, at least one)"));
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k])) throw dem::InputError(dem::cat("increasing fit: abscissa ", k, " is not finite"));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  IncreasingFit f;
  for (const std::size_t k : order) {
    f.x.push_back(x[k]);
    f.y.push_back(y[k]);
  }
  f.fitted = isotonic_fit(f.y);
  // Knots: runs of equal fitted values are the pooled blocks (adjacent blocks differ).
  for (std::size_t a = 0; a < f.x.size();) {
    std::size_t b = a;
    double sum_x = 0;
    while (b < f.x.size() && f.fitted[b] == f.fitted[a]) sum_x += f.x[b++];
    f.knot_x.push_back(sum_x / double(b - a));
    f.knot_y.push_back(f.fitted[a]);
    a = b;
  }
  return f;
}

Inversion invert(const IncreasingFit& fit, double target) {
  Inversion r;
  if (fit.knot_x.empty()) throw dem::InputError("inversion: the fit has no points");
  r.figure_min = fit.knot_y.front();
  r.figure_max = fit.knot_y.back();
  r.x_min = fit.x.front();
  r.x_max = fit.x.back();
  if (!std::isfinite(target) || target < r.figure_min || target > r.figure_max) return r;
  r.reachable = true;
  if (fit.knot_y.size() == 1) {
    r.value = fit.knot_x.front();
    return r;
  }
  // First segment whose upper knot reaches the target (knots strictly increase).
  std::size_t k = 1;
  while (k + 1 < fit.knot_y.size() && fit.knot_y[k] < target) ++k;
  const double s = (target - fit.knot_y[k - 1]) / (fit.knot_y[k] - fit.knot_y[k - 1]);
  r.value = fit.knot_x[k - 1] + s * (fit.knot_x[k] - fit.knot_x[k - 1]);
  return r;
}

}  // namespace anode
