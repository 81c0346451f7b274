#include "dem/particles/clump_shapes.h"

#include <random>

#include "dem/core/error.h"

namespace dem {

ClumpTemplate random_clump(int n_spheres, real sphere_radius, real spread, std::uint64_t seed,
                           int quadrature_columns) {
  if (n_spheres < 1) throw InputError(cat("spheres per clump = ", n_spheres, " must be >= 1"));
  std::mt19937_64 rng(seed);
  auto u = [&] { return real(rng() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<MemberSphere> members;
  while (int(members.size()) < n_spheres) {
    const Vec3 p(spread * (2 * u() - 1), spread * (2 * u() - 1), spread * (2 * u() - 1));
    if (p.norm() <= spread) members.push_back({p, sphere_radius});
  }
  return ClumpTemplate::from_spheres(members, quadrature_columns);
}

ClumpTemplate dumbbell(real sphere_radius, real half_distance, int quadrature_columns) {
  return ClumpTemplate::from_spheres({{Vec3(-half_distance, 0, 0), sphere_radius},
                                      {Vec3(half_distance, 0, 0), sphere_radius}},
                                     quadrature_columns);
}

}  // namespace dem
