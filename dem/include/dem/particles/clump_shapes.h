#pragma once
// Simple clump shapes for tests, benchmarks and demos (the coke grain library of meshes/coke is
// built by the shape tool of the packing module).
#include <cstdint>

#include "dem/particles/clump_template.h"

namespace dem {

/// n spheres of radius r whose centres are uniform in a ball of radius `spread` (the benchmark
/// template of shared/bench-peers/gen_clumps.py uses n = 10, r = 1 mm, spread = 0.8 mm).
ClumpTemplate random_clump(int n_spheres, real sphere_radius, real spread, std::uint64_t seed,
                           int quadrature_columns = 200);

/// Two spheres of radius r with centres 2 h apart along x (a dumbbell; overlapping if h < r).
ClumpTemplate dumbbell(real sphere_radius, real half_distance, int quadrature_columns = 400);

}  // namespace dem
