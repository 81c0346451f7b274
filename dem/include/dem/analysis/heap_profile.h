#pragma once
// The surface of a conical heap poured onto a floor (angle of repose, thesis 5.6.1) and the fits
// of its angle. Pure functions of sphere centres and radii; the definitions are in
// docs/validation/packing.md, section "anode repose".
//
// Profile: the floor around the heap axis is cut into `sectors` azimuthal sectors and radial
// bins of width `bin`; the surface height of a bin is the highest sphere top (z + r above the
// floor) among the spheres whose centre lies in it (0 if none).
//
// Fits of one sector's profile h(r) (angles in rad, atan of minus the least-squares slope):
//  - window fit (sessions 1-6): every bin with 0.2 h_max < h < 0.8 h_max. A heap that spreads
//    into a monolayer of scattered grains puts most of those bins in the monolayer, whose
//    height is one grain whatever the heap.
//  - flank fit: the heap is the part of the surface above a skirt height s (bins lower than s
//    are the scattered layer); its flank is the run of bins from the peak outwards up to the
//    first bin below s, and of those the bins with s + 0.2 (h_peak - s) < h < s + 0.8 (h_peak - s).
//  - lab estimate: atan((h_peak - s) / r_base), r_base the radius where the surface first drops
//    to s (linear between the bin centres on either side). h_peak and r_base are measured from
//    the same level s, so a cone gives its angle also with the skirt; from the floor instead,
//    atan(h_peak / r_base) is larger by about s / h_peak in tan.
#include <cstddef>
#include <limits>
#include <vector>

#include "dem/core/types.h"

namespace dem::analysis {

struct HeapProfileSettings {
  real centre_x = 0, centre_y = 0;  ///< the heap axis [m]
  real floor_z = 0;                 ///< [m]
  int sectors = 8;                  ///< azimuthal sectors (sector q: q 2pi/n <= phi < (q+1) 2pi/n)
  real bin = 0;                     ///< radial bin width [m], > 0
  /// Spheres whose centre lies above this height are left out (grains still in the funnel) [m].
  real max_centre_z = std::numeric_limits<real>::infinity();
};

struct HeapProfile {
  real bin = 0;  ///< [m]
  /// height[q][k]: surface height above the floor of sector q, bin k (k bin <= r < (k+1) bin) [m];
  /// every sector has the same number of bins (up to the farthest sphere counted).
  std::vector<std::vector<real>> height;
  real radius(std::size_t k) const { return (real(k) + 0.5) * bin; }  ///< bin centre [m]
};

/// The profile of the spheres (centre, radius); throws InputError for bin <= 0, sectors < 1
/// or arrays of different sizes.
HeapProfile heap_profile(const std::vector<Vec3>& centre, const std::vector<real>& radius,
                         const HeapProfileSettings& settings);

constexpr real not_fitted = std::numeric_limits<real>::quiet_NaN();

/// The fits of one sector (see the header comment); an angle is NaN where fewer than 2 bins
/// qualify (or, for the lab estimate, where the peak does not reach above the skirt).
struct SectorFit {
  real peak_height = 0;  ///< h_max [m]
  std::size_t window_bins = 0;
  real window_angle = not_fitted;  ///< [rad]
  std::size_t flank_bins = 0;
  real flank_angle = not_fitted;   ///< [rad]
  real base_radius = not_fitted;   ///< r_base [m]
  real lab_angle = not_fitted;     ///< [rad]
};

/// Fits of one profile h (bin k centred at (k + 1/2) bin) with skirt height s [m] (s >= 0).
SectorFit fit_heap_sector(const std::vector<real>& height, real bin, real skirt_height);

/// Mean and sample standard deviation over the sectors where an angle was fitted.
struct AngleStatistics {
  real mean = not_fitted, std_dev = 0;  ///< [rad]
  std::size_t sectors = 0;
};
AngleStatistics angle_statistics(const std::vector<real>& angles);

struct HeapFit {
  std::vector<SectorFit> sectors;
  AngleStatistics window, flank, lab;
};
/// Every sector of the profile fitted, and the statistics over the sectors.
HeapFit fit_heap(const HeapProfile& profile, real skirt_height);

}  // namespace dem::analysis
