// Grain feeder of the laboratory scenes: template scaling laws (volume ~ s^3, inertia ~ s^5),
// every grain inserted with its volume-equivalent diameter, no overlap between grains of one
// layer, and the total mass equal to the population's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dem/particles/clump_library.h"
#include "dem/particles/clump_shapes.h"
#include "dem/particles/recipe.h"
#include "dem/scenes/grain_feed.h"
#include "scene_helpers.h"

namespace dem {
namespace {

TEST(VerificationGrainFeed, ScaledTemplateFollowsTheScalingLaws) {
  const ClumpTemplate t = random_clump(8, 1e-3, 0.8e-3, 5, 120);
  const real s = 1.7;
  const ClumpTemplate a = scaled_template(t, s);
  // Re-integrating the scaled spheres gives the scaled properties within the quadrature error
  // (re-integration re-centres on its own quadrature centroid).
  std::vector<MemberSphere> members = t.members;
  for (auto& m : members) m.centre *= s, m.radius *= s;
  const ClumpTemplate b = ClumpTemplate::from_spheres(members, 120);
  EXPECT_NEAR(a.volume, b.volume, std::max(1e-4, 3 * t.volume_error) * b.volume);
  EXPECT_NEAR(a.volume, s * s * s * t.volume, 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.principal_inertia[k], b.principal_inertia[k], 2e-4 * b.principal_inertia[k]);
  EXPECT_NEAR(a.bounding_radius, b.bounding_radius, 1e-4 * b.bounding_radius);
  EXPECT_NEAR(equivalent_diameter(a), s * equivalent_diameter(t), 1e-15);
}

TEST(VerificationGrainFeed, LayersHoldEveryGrainWithItsDiameterAndNoOverlap) {
  test::Scene sc;
  Material m;
  m.name = "coke";
  m.density = 1377;
  sc.materials.add(m);
  sc.finalize();
  std::vector<ClumpTemplate> library = {random_clump(6, 1e-3, 0.7e-3, 1, 80),
                                        random_clump(10, 1e-3, 0.9e-3, 2, 80)};
  std::vector<GrainSpec> grains;
  real expected_mass = 0;
  for (int k = 0; k < 50; ++k) {
    const real d = 2.38e-3 + 2.38e-3 * (k % 7) / 6.0;
    grains.push_back({std::uint32_t(k % 2), d, 0, k % 3});
    expected_mass += 1377 * pi * d * d * d / 6;
  }
  FeedArea area;
  area.radius = 0.0185;
  GrainFeeder feeder(library, grains, area, 3);
  ASSERT_GT(feeder.sites_per_layer(), 0u);
  EXPECT_NEAR(feeder.total_mass(sc.materials), expected_mass, 1e-12 * expected_mass);
  std::size_t layers = 0;
  while (!feeder.done()) {
    const real top = sc.system->n_spheres() ? highest_sphere_top(*sc.system) : 0;
    EXPECT_GT(feeder.insert_layer(*sc.system, top + 1e-3), 0u);
    ++layers;
  }
  EXPECT_EQ(layers, feeder.layers_needed());
  ASSERT_EQ(sc.system->n_clumps(), grains.size());
  EXPECT_NEAR(sc.system->total_mass(), expected_mass, 1e-9 * expected_mass);
  const auto& c = sc.system->clumps;
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_NEAR(std::cbrt(6 * c.mass[k] / (1377 * pi)), grains[k].diameter, 1e-12);
    EXPECT_EQ(feeder.inserted_classes()[k], grains[k].class_id);
  }
  // Bounding spheres of different grains never intersect and lie inside the cylinder.
  const real b = feeder.max_bounding_radius();
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_LE(std::hypot(c.position[i].x(), c.position[i].y()) + b, area.radius + 1e-12);
    for (std::size_t j = i + 1; j < c.size(); ++j)
      EXPECT_GE((c.position[i] - c.position[j]).norm(), 2 * b) << i << " " << j;
  }
}

// Rain insertion of elongated grains (a 5:1 rod of 5 spheres): no member sphere of one grain
// overlaps one of another, every member lies inside the cylinder and the slot, a slot takes
// several times the grains of a bounding-sphere lattice layer, and the call stops when full.
TEST(VerificationGrainFeed, RainFillsTheSlotWithoutOverlapAndBeatsTheLattice) {
  test::Scene sc;
  Material m;
  m.name = "coke";
  m.density = 1377;
  sc.materials.add(m);
  sc.finalize();
  std::vector<MemberSphere> rod;
  for (int k = 0; k < 5; ++k) rod.push_back({Vec3(2e-3 * (k - 2), 0, 0), 1e-3});
  const std::vector<ClumpTemplate> library = {ClumpTemplate::from_spheres(rod, 80)};
  const real d = equivalent_diameter(library[0]);
  std::vector<GrainSpec> grains(400, GrainSpec{0, d, 0, 0});
  FeedArea area;
  area.radius = 0.0185;
  GrainFeeder lattice(library, grains, area, 1);
  GrainFeeder feeder(library, grains, area, 7);
  const real z0 = 0.04, z1 = 0.05;
  const std::size_t n = feeder.insert_rain(*sc.system, z0, z1, 300);
  ASSERT_EQ(sc.system->n_clumps(), n);
  EXPECT_LT(n, grains.size());                     // the 10 mm slot is full before 400 grains
  EXPECT_GT(n, 3 * lattice.sites_per_layer());     // a lattice layer (10 mm of bounding spheres) holds far fewer
  const auto& s = sc.system->spheres;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_LE(std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i], area.radius * (1 + 1e-12));
    EXPECT_GE(s.position[i].z() - s.radius[i], z0 - 1e-12);
    EXPECT_LE(s.position[i].z() + s.radius[i], z1 + 1e-12);
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (s.clump[i] != s.clump[j]) {
        EXPECT_GE((s.position[i] - s.position[j]).norm(), s.radius[i] + s.radius[j] - 1e-12) << i << " " << j;
      }
  }
  // A second call into the same, occupied slot tests the free space against the grains already
  // there: whatever it adds overlaps nothing (the slot is nearly full, so few or none fit).
  const std::size_t before = sc.system->n_spheres();
  feeder.insert_rain(*sc.system, z0, z1, 300);
  for (std::size_t i = before; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (s.clump[i] != s.clump[j]) {
        EXPECT_GE((s.position[i] - s.position[j]).norm(), s.radius[i] + s.radius[j] - 1e-12) << i << " " << j;
      }
  // A fresh slot above takes more.
  EXPECT_GT(feeder.insert_rain(*sc.system, z1, z1 + 0.01, 300), 0u);
  EXPECT_THROW(feeder.insert_rain(*sc.system, z1, z1, 300), InputError);
  // A trickle: a batch limit stops the call at that many grains although more would fit, and the
  // next call goes on with the next grains of the sample.
  GrainFeeder trickle(library, grains, area, 7);
  test::Scene sc2;
  sc2.materials.add(m);
  sc2.finalize();
  EXPECT_EQ(trickle.insert_rain(*sc2.system, z0, z1, 300, Vec3::Zero(), 5), 5u);
  EXPECT_EQ(trickle.insert_rain(*sc2.system, z1, z1 + 0.01, 300, Vec3::Zero(), 5), 5u);
  EXPECT_EQ(trickle.inserted(), 10u);
  EXPECT_EQ(sc2.system->n_clumps(), 10u);
}

// The VBD skeleton's feed with the 30-sphere coke library (meshes/coke/-4+8): 10 g of -4+8
// rained into the 37 mm cylinder's release slot (40-90 mm, the vbd defaults) goes in one release;
// no member sphere of one grain overlaps a member of another, every member lies inside the
// cylinder wall and the slot, and the released mass equals the recipe mass within 1 %.
TEST(VerificationGrainFeed, CokeSkeletonRainsInOneReleaseWithoutOverlapAndWithTheRecipeMass) {
  const std::filesystem::path reference = ANODE_REFERENCE_DIR;
  const std::filesystem::path shapes = reference.parent_path().parent_path() / "meshes" / "coke" / "-4+8";
  if (!std::filesystem::exists(shapes / "clumps.csv")) GTEST_SKIP() << "no coke library at " << shapes;
  const ClumpLibrary lib = read_clump_library(shapes);
  ASSERT_GE(lib.shapes.size(), 60u);
  const std::vector<ClumpTemplate> library = lib.templates();
  ASSERT_GE(library[0].members.size(), 30u);
  const GrainCatalogue catalogue = read_grain_catalogue(reference);
  PopulationOptions o;
  o.sample_mass = 0.010;
  o.seed = 1;
  o.shapes.n_shapes = std::uint32_t(library.size());
  const Population pop = generate_population(mono_fraction_recipe("-4+8"), catalogue, o);
  test::Scene sc;
  Material m;
  m.name = "-4+8";
  m.density = pop.fractions[0].apparent_density;
  sc.materials.add(m);
  sc.finalize();
  std::vector<GrainSpec> grains;
  for (const auto& b : pop.bodies) grains.push_back({b.shape_index, b.diameter, 0, 0});
  FeedArea area;
  area.radius = 0.0185;
  GrainFeeder feeder(library, grains, area, 1);
  const real z0 = 0.040, z1 = 0.090;
  EXPECT_EQ(feeder.insert_rain(*sc.system, z0, z1, 300), grains.size());
  ASSERT_TRUE(feeder.done());
  EXPECT_NEAR(sc.system->total_mass(), 0.010, 0.01 * 0.010);
  EXPECT_NEAR(sc.system->total_mass(), pop.total_mass(), 1e-9 * pop.total_mass());
  const auto& s = sc.system->spheres;
  std::size_t overlaps = 0, outside = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i] > area.radius * (1 + 1e-12) ||
        s.position[i].z() - s.radius[i] < z0 - 1e-12 || s.position[i].z() + s.radius[i] > z1 + 1e-12)
      ++outside;
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (s.clump[i] != s.clump[j] &&
          (s.position[i] - s.position[j]).norm() < s.radius[i] + s.radius[j] - 1e-12)
        ++overlaps;
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(overlaps, 0u);
}

TEST(UnitGrainFeed, BadInputIsRejected) {
  std::vector<ClumpTemplate> library = {random_clump(4, 1e-3, 0.5e-3, 1, 40)};
  FeedArea area;
  area.radius = 0.0185;
  EXPECT_THROW(GrainFeeder({}, {{0, 1e-3, 0, 0}}, area, 1), InputError);
  EXPECT_THROW(GrainFeeder(library, {{1, 1e-3, 0, 0}}, area, 1), InputError);
  EXPECT_THROW(GrainFeeder(library, {{0, -1e-3, 0, 0}}, area, 1), InputError);
  area.radius = 1e-3;  // smaller than one grain
  EXPECT_THROW(GrainFeeder(library, {{0, 4e-3, 0, 0}}, area, 1), InputError);
}

}  // namespace
}  // namespace dem
