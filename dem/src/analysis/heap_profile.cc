#include "dem/analysis/heap_profile.h"

#include <algorithm>
#include <cmath>

#include "dem/core/error.h"

namespace dem::analysis {

namespace {

// Least-squares slope of y(x) (0 for fewer than two distinct x).
real slope(const std::vector<real>& x, const std::vector<real>& y) {
  const real n = real(x.size());
  real sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const real d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : 0;
}

real fitted_angle(const std::vector<real>& x, const std::vector<real>& y) {
  return x.size() >= 2 ? std::atan(-slope(x, y)) : not_fitted;
}

}  // namespace

HeapProfile heap_profile(const std::vector<Vec3>& centre, const std::vector<real>& radius,
                         const HeapProfileSettings& settings) {
  if (!(settings.bin > 0)) throw InputError(cat("heap profile: bin = ", settings.bin, " m must be > 0"));
  if (settings.sectors < 1) throw InputError(cat("heap profile: sectors = ", settings.sectors, " must be >= 1"));
  if (centre.size() != radius.size())
    throw InputError(cat("heap profile: ", centre.size(), " centres but ", radius.size(), " radii"));
  const auto counted = [&](std::size_t i) { return centre[i].z() <= settings.max_centre_z; };
  const auto r_of = [&](std::size_t i) {
    return std::hypot(centre[i].x() - settings.centre_x, centre[i].y() - settings.centre_y);
  };
  real r_max = 0;
  for (std::size_t i = 0; i < centre.size(); ++i)
    if (counted(i)) r_max = std::max(r_max, r_of(i));
  HeapProfile p;
  p.bin = settings.bin;
  const std::size_t n_bins = std::size_t(r_max / settings.bin) + 1;
  p.height.assign(std::size_t(settings.sectors), std::vector<real>(n_bins, 0));
  for (std::size_t i = 0; i < centre.size(); ++i) {
    if (!counted(i)) continue;
    real phi = std::atan2(centre[i].y() - settings.centre_y, centre[i].x() - settings.centre_x);
    if (phi < 0) phi += 2 * pi;
    const std::size_t q = std::size_t(phi / (2 * pi) * settings.sectors) % std::size_t(settings.sectors);
    const std::size_t k = std::min(n_bins - 1, std::size_t(r_of(i) / settings.bin));
    real& h = p.height[q][k];
    h = std::max(h, centre[i].z() + radius[i] - settings.floor_z);
  }
  return p;
}

SectorFit fit_heap_sector(const std::vector<real>& h, real bin, real skirt) {
  SectorFit f;
  if (h.empty()) return f;
  if (!(bin > 0)) throw InputError(cat("heap fit: bin = ", bin, " m must be > 0"));
  if (!(skirt >= 0)) throw InputError(cat("heap fit: skirt height = ", skirt, " m must be >= 0"));
  const auto r = [&](std::size_t k) { return (real(k) + 0.5) * bin; };
  const std::size_t k_peak = std::size_t(std::max_element(h.begin(), h.end()) - h.begin());
  const real h_max = h[k_peak];
  f.peak_height = h_max;
  {
    std::vector<real> x, y;
    for (std::size_t k = 0; k < h.size(); ++k)
      if (h[k] > 0.2 * h_max && h[k] < 0.8 * h_max) {
        x.push_back(r(k));
        y.push_back(h[k]);
      }
    f.window_bins = x.size();
    f.window_angle = fitted_angle(x, y);
  }
  if (!(h_max > skirt)) return f;
  // The heap: from the peak outwards up to the first bin below the skirt (or empty).
  std::size_t k_end = k_peak;
  while (k_end + 1 < h.size() && h[k_end + 1] >= skirt && h[k_end + 1] > 0) ++k_end;
  const real lo = skirt + 0.2 * (h_max - skirt), hi = skirt + 0.8 * (h_max - skirt);
  std::vector<real> x, y;
  for (std::size_t k = k_peak; k <= k_end; ++k)
    if (h[k] > lo && h[k] < hi) {
      x.push_back(r(k));
      y.push_back(h[k]);
    }
  f.flank_bins = x.size();
  f.flank_angle = fitted_angle(x, y);
  f.base_radius = k_end + 1 < h.size()
                      ? r(k_end) + bin * (h[k_end] - skirt) / (h[k_end] - h[k_end + 1])
                      : real(k_end + 1) * bin;
  f.lab_angle = std::atan((h_max - skirt) / f.base_radius);
  return f;
}

AngleStatistics angle_statistics(const std::vector<real>& angles) {
  AngleStatistics s;
  real sum = 0;
  for (const real a : angles)
    if (!std::isnan(a)) {
      sum += a;
      ++s.sectors;
    }
  if (s.sectors == 0) return s;
  s.mean = sum / real(s.sectors);
  real ss = 0;
  for (const real a : angles)
    if (!std::isnan(a)) ss += (a - s.mean) * (a - s.mean);
  s.std_dev = s.sectors > 1 ? std::sqrt(ss / real(s.sectors - 1)) : 0;
  return s;
}

HeapFit fit_heap(const HeapProfile& profile, real skirt_height) {
  HeapFit fit;
  std::vector<real> window, flank, lab;
  for (const auto& h : profile.height) {
    fit.sectors.push_back(fit_heap_sector(h, profile.bin, skirt_height));
    window.push_back(fit.sectors.back().window_angle);
    flank.push_back(fit.sectors.back().flank_angle);
    lab.push_back(fit.sectors.back().lab_angle);
  }
  fit.window = angle_statistics(window);
  fit.flank = angle_statistics(flank);
  fit.lab = angle_statistics(lab);
  return fit;
}

}  // namespace dem::analysis
