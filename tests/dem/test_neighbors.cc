// The hierarchical-grid Verlet list must find exactly the pairs a brute-force search finds, for
// size ratios up to 30 (coke beds), and carry contact history across rebuilds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "dem/neighbors/neighbor_list.h"
#include "dem/particles/clump_shapes.h"
#include "scene_helpers.h"

namespace dem {
namespace {

std::set<std::pair<index_t, index_t>> brute_force(const ParticleSystem& ps, real skin) {
  std::set<std::pair<index_t, index_t>> pairs;
  const auto& s = ps.spheres;
  for (index_t i = 0; i < s.size(); ++i)
    for (index_t j = i + 1; j < s.size(); ++j) {
      if (s.clump[i] >= 0 && s.clump[i] == s.clump[j]) continue;
      const real cut = s.radius[i] + s.radius[j] + skin;
      if ((s.position[i] - s.position[j]).squaredNorm() < cut * cut) pairs.emplace(i, j);
    }
  return pairs;
}

std::set<std::pair<index_t, index_t>> listed(const NeighborList& nl) {
  std::set<std::pair<index_t, index_t>> pairs;
  for (std::size_t p = 0; p < nl.n_pairs(); ++p) {
    const index_t a = nl.first()[p], b = nl.second()[p];
    const bool fresh = pairs.emplace(std::min(a, b), std::max(a, b)).second;
    EXPECT_TRUE(fresh) << "pair listed twice: " << a << " " << b;
  }
  return pairs;
}

TEST(UnitNeighbors, PolydisperseRatio30MatchesBruteForce) {
  test::Scene scene;
  scene.materials.add(Material{});
  scene.finalize();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(0, 1);
  // Log-uniform radii from 0.075 to 2.25 mm (ratio 30), packed densely in a 20 mm cube.
  for (int k = 0; k < 3000; ++k) {
    const real r = 0.075e-3 * std::pow(30.0, u(rng));
    scene.system->add_sphere(Vec3(u(rng), u(rng), u(rng)) * 0.02, r, 0);
  }
  const real skin = 0.05e-3;
  NeighborList nl(skin, 3);
  nl.build(*scene.system, {});
  const auto expected = brute_force(*scene.system, skin);
  EXPECT_GT(expected.size(), 3000u);
  EXPECT_EQ(listed(nl), expected);
}

TEST(UnitNeighbors, ClumpMembersAreExcluded) {
  test::Scene scene;
  scene.materials.add(Material{});
  scene.finalize();
  const ClumpTemplate shape = random_clump(10, 1e-3, 0.8e-3, 3, 60);
  scene.system->add_clump(shape, 0, Vec3::Zero(), Quat::Identity(), 0);
  scene.system->add_clump(shape, 0, Vec3(2.5e-3, 0, 0), Quat::Identity(), 0);
  NeighborList nl(0.1e-3, 3);
  nl.build(*scene.system, {});
  EXPECT_EQ(listed(nl), brute_force(*scene.system, 0.1e-3));
  for (std::size_t p = 0; p < nl.n_pairs(); ++p)
    EXPECT_NE(scene.system->spheres.clump[nl.first()[p]], scene.system->spheres.clump[nl.second()[p]]);
}

TEST(UnitNeighbors, HistorySurvivesRebuildAndRebuildIsLazy) {
  test::Scene scene;
  scene.materials.add(Material{});
  scene.finalize();
  for (int k = 0; k < 50; ++k) scene.system->add_sphere(Vec3(k * 1.9e-3, 0, 0), 1e-3, 0);
  const real skin = 0.2e-3;
  NeighborList nl(skin, 3);
  std::vector<Wall> walls;
  walls.emplace_back("floor", PlaneGeometry{Vec3(0, 0, -1.05e-3), Vec3::UnitZ()}, 0);
  nl.build(*scene.system, walls);
  ASSERT_EQ(nl.n_pairs(), 49u);
  ASSERT_EQ(nl.wall_spheres(0).size(), 50u);
  for (std::size_t p = 0; p < nl.n_pairs(); ++p) nl.history()[3 * p] = double(nl.first()[p]) + 0.5;
  for (std::size_t k = 0; k < 50; ++k) nl.wall_history(0)[3 * k + 1] = -double(k);
  // Small moves (< skin/2): no rebuild needed.
  for (auto& x : scene.system->spheres.position) x.y() += 0.4 * skin;
  EXPECT_FALSE(nl.needs_rebuild(*scene.system, walls));
  // Larger move of one sphere: rebuild, history carried over pair by pair.
  scene.system->spheres.position[10].z() += 0.6 * skin;
  EXPECT_TRUE(nl.needs_rebuild(*scene.system, walls));
  nl.build(*scene.system, walls);
  ASSERT_EQ(nl.n_pairs(), 49u);
  for (std::size_t p = 0; p < nl.n_pairs(); ++p)
    EXPECT_EQ(nl.history()[3 * p], double(nl.first()[p]) + 0.5);
  for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(nl.wall_history(0)[3 * k + 1], -double(k));
}

}  // namespace
}  // namespace dem
