#pragma once
// One place for the scalar and small fixed-size types of the whole project (style G9).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dem {
using real = double;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using index_t = std::uint32_t;

inline constexpr real pi = 3.14159265358979323846;
inline constexpr real two_thirds = 2.0 / 3.0;
inline constexpr real four_thirds = 4.0 / 3.0;
inline constexpr real two_fifths = 2.0 / 5.0;

/// Loops shorter than this run on one thread: the start-up of an OpenMP team costs more than
/// the work, and on a loaded machine spinning threads slow small systems down by orders of
/// magnitude.
inline constexpr std::ptrdiff_t parallel_threshold = 2048;

/// Volume of a sphere of radius r [m^3].
inline real sphere_volume(real r) { return four_thirds * pi * r * r * r; }
}  // namespace dem
