#pragma once
// Reading back the .vtu files of VtuWriter (vtk_writer.h): raw appended data, UInt64 block
// headers, little endian. Only what the writer writes: the points and the Float64 point arrays.
// Used to re-analyse a finished run from its spheres.vtu (anode repose Fit/only_from).
#include <filesystem>
#include <string>
#include <vector>

#include "dem/core/types.h"

namespace dem::io {

struct VtuPoints {
  std::vector<Vec3> points;
  /// The Float64 point array `name` (components interleaved), empty if not asked for.
  std::vector<double> array;
};

/// Reads the points and the Float64 point array `array_name` (of `components` per point) of a
/// file written by VtuWriter. Throws InputError naming the file if it cannot be opened, is not
/// such a file, or lacks the array.
VtuPoints read_vtu_points(const std::filesystem::path& path, const std::string& array_name,
                          int components = 1);

}  // namespace dem::io
