#pragma once
// Inverting a noisy calibration grid (anode calibrate-friction): a DEM figure (slip angle, angle
// of repose) sampled at a few friction values need not rise monotonically, so the samples are
// first fitted by the closest non-decreasing sequence in the least-squares sense (isotonic
// regression, pool-adjacent-violators), and the target is then found by linear interpolation
// between the pooled points. A target outside the fitted range is not extrapolated.
#include <string>
#include <vector>

namespace anode {

/// Isotonic (non-decreasing) least-squares fit of y, in the given order, with weights w (empty =
/// all 1; else one positive weight per value): pool-adjacent-violators. The fit preserves the
/// weighted mean of y, and each pooled block takes the weighted mean of its values.
std::vector<double> isotonic_fit(const std::vector<double>& y, const std::vector<double>& w = {});

/// The increasing fit of figures y sampled at abscissae x: one knot per pooled block, at the
/// mean abscissa of its points, with the block's mean figure (strictly increasing knots).
struct IncreasingFit {
  std::vector<double> x;        ///< the samples, sorted by x
  std::vector<double> y;        ///< their figures, in the same order
  std::vector<double> fitted;   ///< the isotonic fit of y, per sample
  std::vector<double> knot_x;   ///< pooled points: mean abscissa of each block
  std::vector<double> knot_y;   ///< and its fitted figure (strictly increasing)
};
/// Throws dem::InputError if x and y differ in length, are empty or not finite.
IncreasingFit fit_increasing(const std::vector<double>& x, const std::vector<double>& y);

struct Inversion {
  bool reachable = false;
  double value = 0;             ///< the abscissa whose fitted figure is the target (if reachable)
  double figure_min = 0, figure_max = 0;  ///< the fitted range (first and last knot)
  double x_min = 0, x_max = 0;            ///< the sampled abscissae
};
/// The abscissa at which the piecewise-linear curve through the knots takes `target`; not
/// reachable if the target lies outside [first knot, last knot] (no extrapolation; a single
/// knot reaches only its own value).
Inversion invert(const IncreasingFit& fit, double target);

}  // namespace anode
