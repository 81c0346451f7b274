#pragma once
// Deterministic particle insertion: bodies on a jittered lattice filling a box region (the
// loose initial state of a pour), free spheres or randomly oriented clumps.
#include <cstdint>
#include <random>
#include <vector>

#include "dem/particles/particle_system.h"

namespace dem {

struct InsertionBox {
  Vec3 lower, upper;  ///< corners of the region that the bodies must lie inside [m]
};

struct LatticeInsertion {
  std::size_t count = 0;         ///< bodies to insert
  real spacing_factor = 1.05;    ///< lattice spacing / body diameter
  real jitter_fraction = 0.02;   ///< random offset per axis, as a fraction of the spacing
  std::uint64_t seed = 1;
  Vec3 initial_velocity = Vec3::Zero();
};

/// Inserts `count` free spheres with radii drawn uniformly in [r_min, r_max] (diameter-uniform),
/// layer by layer from the bottom of the box. Throws InputError if they do not fit.
void insert_spheres(ParticleSystem& system, const InsertionBox& box, const LatticeInsertion& how,
                    real r_min, real r_max, std::uint16_t material);

/// Inserts `count` clumps drawn round-robin from `shapes`, each with a uniformly random
/// orientation, on a lattice of spacing 2 x max bounding radius x spacing_factor.
void insert_clumps(ParticleSystem& system, const InsertionBox& box, const LatticeInsertion& how,
                   const std::vector<ClumpTemplate>& shapes, std::uint16_t material);

/// Uniformly distributed random rotation (Shoemake 1992).
Quat random_rotation(std::mt19937_64& rng);

}  // namespace dem
