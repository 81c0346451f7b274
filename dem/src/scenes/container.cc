#include "dem/scenes/container.h"

#include "dem/core/error.h"

namespace dem {

std::vector<Wall> make_box(real width, real depth, real height, std::uint16_t material, bool lid) {
  if (!(width > 0 && depth > 0 && height > 0))
    throw InputError(cat("box ", width, " x ", depth, " x ", height, " m must have positive sides"));
  std::vector<Wall> walls;
  auto plane = [&](const char* name, Vec3 p, Vec3 n) {
    walls.emplace_back(name, PlaneGeometry{p, n}, material);
  };
  plane("floor", Vec3(0, 0, 0), Vec3::UnitZ());
  plane("x_min", Vec3(0, 0, 0), Vec3::UnitX());
  plane("x_max", Vec3(width, 0, 0), -Vec3::UnitX());
  plane("y_min", Vec3(0, 0, 0), Vec3::UnitY());
  plane("y_max", Vec3(0, depth, 0), -Vec3::UnitY());
  if (lid) plane("lid", Vec3(0, 0, height), -Vec3::UnitZ());
  return walls;
}

std::vector<Wall> make_cylinder(real diameter, real height, std::uint16_t material) {
  if (!(diameter > 0 && height > 0))
    throw InputError(cat("cylinder ", diameter, " x ", height, " m must have positive size"));
  std::vector<Wall> walls;
  walls.emplace_back("floor", PlaneGeometry{Vec3::Zero(), Vec3::UnitZ()}, material);
  walls.emplace_back("side", CylinderGeometry{Vec3::Zero(), Vec3::UnitZ(), 0.5 * diameter, -1e-3, height},
                     material);
  return walls;
}

std::size_t find_wall(const std::vector<Wall>& walls, const std::string& name) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].name() == name) return w;
  throw InputError(cat("no wall named '", name, "'"));
}

}  // namespace dem
