#include "dem/particles/insertion.h"

#include <cmath>

#include "dem/core/error.h"

namespace dem {

namespace {
real uniform(std::mt19937_64& rng) {  // [0, 1), same sequence on every platform
  return real(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// Visits lattice sites bottom-up; returns false when the box is full.
struct Lattice {
  InsertionBox box;
  real spacing;
  std::size_t nx, ny, nz;
  Lattice(const InsertionBox& b, real s) : box(b), spacing(s) {
    const Vec3 size = b.upper - b.lower;
    auto count = [&](real l) { return l >= s ? std::size_t(std::floor(l / s)) : std::size_t(0); };
    nx = count(size.x());
    ny = count(size.y());
    nz = count(size.z());
  }
  std::size_t capacity() const { return nx * ny * nz; }
  Vec3 site(std::size_t k) const {
    const std::size_t ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
    return box.lower + spacing * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
  }
};
}  // namespace

Quat random_rotation(std::mt19937_64& rng) {
  const real u1 = uniform(rng), u2 = uniform(rng), u3 = uniform(rng);
  const real a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(b * std::cos(2 * pi * u3), a * std::sin(2 * pi * u2), a * std::cos(2 * pi * u2),
              b * std::sin(2 * pi * u3));
}

void insert_spheres(ParticleSystem& system, const InsertionBox& box, const LatticeInsertion& how,
                    real r_min, real r_max, std::uint16_t material) {
  if (!(r_min > 0) || r_max < r_min)
    throw InputError(cat("sphere radii [", r_min, ", ", r_max, "] m are invalid"));
  const Lattice lattice(box, 2 * r_max * how.spacing_factor);
  if (lattice.capacity() < how.count)
    throw InputError(cat("the insertion region holds ", lattice.capacity(), " spheres of diameter ",
                         2 * r_max, " m, but ", how.count,
                         " were requested; enlarge the container height or insert fewer"));
  std::mt19937_64 rng(how.seed);
  const real jitter = how.jitter_fraction * lattice.spacing;
  const real room = 0.5 * lattice.spacing - r_max;
  for (std::size_t k = 0; k < how.count; ++k) {
    const real r = r_min + (r_max - r_min) * uniform(rng);
    Vec3 x = lattice.site(k);
    for (int a = 0; a < 3; ++a) x[a] += std::min(jitter, room) * (2 * uniform(rng) - 1);
    system.add_sphere(x, r, material, how.initial_velocity);
  }
}

void insert_clumps(ParticleSystem& system, const InsertionBox& box, const LatticeInsertion& how,
                   const std::vector<ClumpTemplate>& shapes, std::uint16_t material) {
  if (shapes.empty()) throw InputError("no clump shape given");
  real bound = 0;
  for (const auto& s : shapes) bound = std::max(bound, s.bounding_radius);
  const Lattice lattice(box, 2 * bound * how.spacing_factor);
  if (lattice.capacity() < how.count)
    throw InputError(cat("the insertion region holds ", lattice.capacity(),
                         " clumps of bounding diameter ", 2 * bound, " m, but ", how.count,
                         " were requested; enlarge the container height or insert fewer"));
  std::mt19937_64 rng(how.seed);
  const real jitter = std::min(how.jitter_fraction * lattice.spacing, 0.5 * lattice.spacing - bound);
  for (std::size_t k = 0; k < how.count; ++k) {
    const std::size_t shape = k % shapes.size();
    Vec3 x = lattice.site(k);
    for (int a = 0; a < 3; ++a) x[a] += jitter * (2 * uniform(rng) - 1);
    system.add_clump(shapes[shape], std::uint32_t(shape), x, random_rotation(rng), material,
                     how.initial_velocity);
  }
}

}  // namespace dem
