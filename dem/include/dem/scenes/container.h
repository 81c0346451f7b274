#pragma once
// Containers built from walls: an open or closed rectangular box, a cylinder with a floor.
#include <vector>

#include "dem/walls/wall.h"

namespace dem {

/// Box [0, width] x [0, depth] x [0, height] of inward-facing planes; `lid` adds the top plane.
/// Wall names: floor, x_min, x_max, y_min, y_max, lid.
std::vector<Wall> make_box(real width, real depth, real height, std::uint16_t material, bool lid);

/// Cylinder of inner diameter `diameter` around the z axis through (0,0), floor at z = 0,
/// side wall up to `height`. Wall names: floor, side.
std::vector<Wall> make_cylinder(real diameter, real height, std::uint16_t material);

/// Index of the wall called `name`; throws InputError if there is none.
std::size_t find_wall(const std::vector<Wall>& walls, const std::string& name);

}  // namespace dem
