// Bed analyses on lattices with known answers: bed height and bulk density of a simple cubic
// packing (solid fraction pi/6), exact sphere-slab volumes, layer solid fractions, coordination
// (6 (n-1)/n on an n^3 cubic lattice), contact radius sqrt(R* delta), class-pair counts, and the
// union volume of overlapping clumps split over layers without double counting; the heap
// profile fits (angle of repose) on lattice cones of known angle with and without a skirt.
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../scratch_dir.h"
#include "dem/analysis/bed.h"
#include "dem/analysis/heap_profile.h"
#include "dem/particles/clump_shapes.h"
#include "scene_helpers.h"

namespace dem {
namespace {

using analysis::BedRegion;

// n x n x n simple cubic lattice of spheres of diameter d (gap = -overlap between neighbours),
// lower corner of the bounding box at the origin.
void cubic_lattice(ParticleSystem& ps, int n, real d, real overlap, std::uint16_t material) {
  const real a = d - overlap;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ps.add_sphere(Vec3(0.5 * d + i * a, 0.5 * d + j * a, 0.5 * d + k * a), 0.5 * d, material);
}

test::Scene lattice_scene() {
  test::Scene sc;
  Material m;
  m.name = "grain";
  m.density = 1500;
  sc.materials.add(m);
  sc.finalize();
  return sc;
}

TEST(VerificationBedAnalysis, SphereSlabVolumeIsExact) {
  const real r = 1.3, z = 0.4;
  EXPECT_NEAR(analysis::sphere_slab_volume(z, r, -10, 10), sphere_volume(r), 1e-12);
  EXPECT_NEAR(analysis::sphere_slab_volume(z, r, z, 10), 0.5 * sphere_volume(r), 1e-12);
  // A cap of height h: pi h^2 (3r - h) / 3.
  const real h = 0.5;
  EXPECT_NEAR(analysis::sphere_slab_volume(z, r, z + r - h, 10), pi * h * h * (3 * r - h) / 3, 1e-12);
  // A central slab of half-thickness c: pi (2 r^2 c - 2 c^3 / 3).
  const real c = 0.3;
  EXPECT_NEAR(analysis::sphere_slab_volume(z, r, z - c, z + c), pi * (2 * r * r * c - 2 * c * c * c / 3),
              1e-12);
  EXPECT_EQ(analysis::sphere_slab_volume(z, r, z + r, z + r + 1), 0);
}

TEST(VerificationBedAnalysis, CubicLatticeHeightDensityAndLayers) {
  auto sc = lattice_scene();
  const int n = 6;
  const real d = 2e-3;
  cubic_lattice(*sc.system, n, d, 0, 0);
  const auto region = BedRegion::box(0, n * d, 0, n * d);
  // Cells of one diameter, also when shifted by a fraction of a cell (every cell holds one column).
  const auto h = analysis::measure_bed_height(*sc.system, region, d);
  EXPECT_EQ(h.cells, std::size_t(n * n));
  EXPECT_NEAR(h.mean_top_height, n * d, 1e-12);
  EXPECT_NEAR(h.max_height, n * d, 1e-12);
  const real mass = analysis::bed_mass(*sc.system, region);
  EXPECT_NEAR(mass, n * n * n * 1500 * sphere_volume(0.5 * d), 1e-12 * mass);
  const real density = mass / (region.area() * h.mean_top_height);
  EXPECT_NEAR(density / 1500, pi / 6, 1e-12);
  // Layers of one diameter, and of half a diameter: pi/6 each by symmetry of the cubic cell.
  for (const real t : {d, 0.5 * d}) {
    const auto layers = analysis::layer_solid_fraction(*sc.system, region, t, int(std::lround(n * d / t)));
    for (const auto& l : layers) EXPECT_NEAR(l.solid_fraction, pi / 6, 1e-12);
  }
  // 3 mm layers (not commensurate with d = 2 mm): the sum over layers is the total volume, and
  // the first layer holds a full row plus the lower half of the second: (1 + 1/2) x row volume.
  const auto layers = analysis::layer_solid_fraction(*sc.system, region, 3e-3, 4);
  real total = 0;
  for (const auto& l : layers) total += l.solid_volume;
  EXPECT_NEAR(total, n * n * n * sphere_volume(0.5 * d), 1e-12 * total);
  const real row = n * n * sphere_volume(0.5 * d);
  EXPECT_NEAR(layers[0].solid_volume, 1.5 * row, 1e-12 * row);
}

TEST(VerificationBedAnalysis, PartialTopLayerRaisesTheMeanSurfaceProportionally) {
  auto sc = lattice_scene();
  const int n = 5;
  const real d = 1e-3;
  cubic_lattice(*sc.system, n, d, 0, 0);
  // 10 of the 25 columns get one more sphere: mean top = n d + (10/25) d; envelope = (n+1) d.
  int added = 0;
  for (int j = 0; j < n && added < 10; ++j)
    for (int i = 0; i < n && added < 10; i += 2, ++added)
      sc.system->add_sphere(Vec3(0.5 * d + i * d, 0.5 * d + j * d, 0.5 * d + n * d), 0.5 * d, 0);
  ASSERT_EQ(added, 10);
  // Cells shifted by a third of a cell relative to the lattice still see one column each.
  auto region = BedRegion::box(-d / 3, n * d - d / 3, -d / 3, n * d - d / 3);
  const auto h = analysis::measure_bed_height(*sc.system, region, d);
  EXPECT_EQ(h.cells, std::size_t(n * n));
  EXPECT_NEAR(h.mean_top_height, n * d + 0.4 * d, 1e-12);
  EXPECT_NEAR(h.max_height, (n + 1) * d, 1e-12);
  // Top planes of the same map: 15 cells at n d, 10 at (n+1) d (sorted). The lowest cell, a low
  // percentile and the median see the full lattice (n d); the 60th percentile (rank 14.4 of
  // 0..24) lies 0.4 of the way from the 15th to the 16th cell; the 100th is the highest cell.
  ASSERT_EQ(h.cell_heights.size(), std::size_t(n * n));
  using analysis::TopPlane;
  EXPECT_NEAR(h.percentile(0), n * d, 1e-12);
  EXPECT_NEAR(analysis::top_plane_height(h, TopPlane::parse("percentile", 10)), n * d, 1e-12);
  EXPECT_NEAR(h.percentile(50), n * d, 1e-12);
  EXPECT_NEAR(h.percentile(60), n * d + 0.4 * d, 1e-12);
  EXPECT_NEAR(h.percentile(100), (n + 1) * d, 1e-12);
  EXPECT_NEAR(analysis::top_plane_height(h, TopPlane::parse("mean", 10)), h.mean_top_height, 0);
  // The mean plane is the volume-equivalent plane of the map: the map's volume above it equals
  // the empty volume below it.
  real above = 0, below = 0;
  for (const real c : h.cell_heights) (c > h.mean_top_height ? above : below) += std::abs(c - h.mean_top_height);
  EXPECT_NEAR(above, below, 1e-15);
  // The bulk density with the lowest cell as top plane is the full lattice's pi/6 x rho over n d
  // plus the extra mass of the 10 spheres.
  const real mass = analysis::bed_mass(*sc.system, region);
  EXPECT_NEAR(mass / (region.area() * h.percentile(0)) / 1500, pi / 6 * (n * n * n + 10) / (n * n * n), 1e-12);
  EXPECT_THROW(h.percentile(101), InputError);
  EXPECT_THROW(TopPlane::parse("lowest", 10), InputError);
  EXPECT_THROW(TopPlane::parse("percentile", -1), InputError);
}

TEST(VerificationBedAnalysis, CylinderRegionCountsOnlyGrainsInside) {
  auto sc = lattice_scene();
  const real d = 1e-3;
  sc.system->add_sphere(Vec3(0, 0, 0.5 * d), 0.5 * d, 0);
  sc.system->add_sphere(Vec3(0.02, 0, 0.5 * d), 0.5 * d, 0);  // outside a 37 mm cylinder
  const auto region = BedRegion::cylinder(0.037);
  EXPECT_NEAR(region.area(), pi * 0.0185 * 0.0185, 1e-15);
  EXPECT_NEAR(analysis::bed_mass(*sc.system, region), 1500 * sphere_volume(0.5 * d), 1e-15);
}

TEST(VerificationBedAnalysis, OverlappingClumpVolumeIsCountedOnce) {
  auto sc = lattice_scene();
  // Dumbbell of two spheres of radius r with centres 2h apart along z (they overlap: h < r).
  const real r = 1e-3, hd = 0.5e-3;
  const ClumpTemplate t = dumbbell(r, hd, 400);
  // Exact union volume: two spheres minus the lens, 2 V - 2 cap(r - h).
  const real lens = 2 * pi * (r - hd) * (r - hd) * (3 * r - (r - hd)) / 3;
  const real exact = 2 * sphere_volume(r) - lens;
  ASSERT_NEAR(t.volume, exact, 2e-4 * exact);
  // Orientation: template x axis -> world z. Centre at z = 3 mm, layers of 1 mm: 0..6 mm.
  const Quat q(Eigen::AngleAxisd(-pi / 2, Vec3::UnitY()));
  sc.system->add_clump(t, 0, Vec3(0, 0, 3e-3), q, 0);
  ASSERT_NEAR(std::abs(sc.system->spheres.position[0].z() - sc.system->spheres.position[1].z()), 2 * hd, 1e-12);
  const auto region = BedRegion::box(-5e-3, 5e-3, -5e-3, 5e-3);
  const auto layers = analysis::layer_solid_fraction(*sc.system, region, 1e-3, 6, 48);
  real total = 0;
  for (const auto& l : layers) total += l.solid_volume;
  EXPECT_NEAR(total, sc.system->clumps.mass[0] / 1500, 1e-12 * total);  // conserved exactly
  // Symmetric about z = 3 mm: layer 2 (2-3 mm) and layer 3 (3-4 mm) hold the same volume; the
  // outermost part of each sphere (1.5-2 mm from the centre) is a single cap of height 0.5 mm
  // (no overlap there): compare with the exact cap within the quadrature error.
  EXPECT_NEAR(layers[2].solid_volume, layers[3].solid_volume, 1e-3 * layers[2].solid_volume);
  const real cap = pi * 0.5e-3 * 0.5e-3 * (3 * r - 0.5e-3) / 3;
  EXPECT_NEAR(layers[1].solid_volume, cap, 3e-2 * cap);
  EXPECT_NEAR(layers[4].solid_volume, cap, 3e-2 * cap);
  EXPECT_EQ(layers[0].solid_volume, 0);
  // Summing member spheres would over-count by the lens: the analysis must not.
  EXPECT_LT(total, 2 * sphere_volume(r) - 0.9 * lens);
}

TEST(VerificationBedAnalysis, CubicLatticeContactsCoordinationAndClasses) {
  auto sc = lattice_scene();
  const int n = 5;
  const real d = 1e-3, overlap = 1e-7;
  cubic_lattice(*sc.system, n, d, overlap, 0);
  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  settings.time_step = 1e-7;
  Simulation sim(*sc.system, {}, settings);
  sim.setup();
  const auto contacts = sim.contacts();
  const std::size_t expected = 3 * n * n * (n - 1);
  ASSERT_EQ(contacts.size(), expected);
  // Checkerboard classes: every contact joins class 0 and class 1.
  std::vector<int> cls(sc.system->n_bodies());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) cls[std::size_t((k * n + j) * n + i)] = (i + j + k) % 2;
  const real volume = std::pow(n * d, 3);
  const auto st = analysis::contact_statistics(*sc.system, contacts, cls, 2, volume);
  EXPECT_EQ(st.body_contacts, expected);
  EXPECT_NEAR(st.mean_coordination, 6.0 * (n - 1) / n, 1e-12);
  EXPECT_NEAR(st.mean_contact_radius, std::sqrt(0.25 * d * overlap), 1e-12 * d);
  EXPECT_NEAR(st.contact_density, expected / volume, 1e-9 * expected / volume);
  EXPECT_EQ(st.pair_contacts[0][0], 0u);
  EXPECT_EQ(st.pair_contacts[1][1], 0u);
  EXPECT_EQ(st.pair_contacts[0][1], expected);
  EXPECT_EQ(st.per_particle[0][0], 0);
  // Class 0 has 63 bodies (even parity of 125), class 1 has 62; each row sums to its mean Z.
  EXPECT_EQ(st.class_count[0] + st.class_count[1], std::size_t(n * n * n));
  EXPECT_NEAR(st.per_particle[0][1] * st.class_count[0], real(expected), 1e-9);
  EXPECT_NEAR(st.per_particle[1][0] * st.class_count[1], real(expected), 1e-9);
  // Interior bodies have 6 neighbours, corners 3.
  EXPECT_EQ(st.coordination[std::size_t((2 * n + 2) * n + 2)], 6);
  EXPECT_EQ(st.coordination[0], 3);
  // Layered classes (z-layer parity): contacts in x and y join equal classes.
  for (int k = 0; k < n; ++k)
    for (int m = 0; m < n * n; ++m) cls[std::size_t(k * n * n + m)] = k % 2;
  const auto layered = analysis::contact_statistics(*sc.system, contacts, cls, 2, volume);
  const std::size_t in_plane = 2 * n * (n - 1);  // contacts inside one z layer
  EXPECT_EQ(layered.pair_contacts[0][0] + layered.pair_contacts[1][1], std::size_t(n) * in_plane);
  EXPECT_EQ(layered.pair_contacts[0][1], std::size_t(n * n * (n - 1)));
}

TEST(VerificationBedAnalysis, TwoSphereContactsBetweenTwoClumpsAreOneBodyContact) {
  auto sc = lattice_scene();
  const real r = 1e-3, overlap = 1e-7;
  const ClumpTemplate t = dumbbell(r, 0.8e-3, 100);
  // Two parallel dumbbells side by side (along x), touching in y through both sphere pairs.
  sc.system->add_clump(t, 0, Vec3(0, 0, 0), Quat::Identity(), 0);
  sc.system->add_clump(t, 0, Vec3(0, 2 * r - overlap, 0), Quat::Identity(), 0);
  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  settings.time_step = 1e-8;
  Simulation sim(*sc.system, {}, settings);
  sim.setup();
  const auto contacts = sim.contacts();
  ASSERT_EQ(contacts.size(), 2u);
  const auto st = analysis::contact_statistics(*sc.system, contacts, {0, 0}, 1, 1.0);
  EXPECT_EQ(st.sphere_contacts, 2u);
  EXPECT_EQ(st.body_contacts, 1u);
  EXPECT_NEAR(st.mean_coordination, 1.0, 1e-15);
  EXPECT_EQ(st.coordination[0], 1);
  EXPECT_EQ(st.coordination[1], 1);
}

TEST(UnitBedAnalysis, ReportFilesAndBadClassLabels) {
  auto sc = lattice_scene();
  cubic_lattice(*sc.system, 3, 1e-3, 1e-8, 0);
  SimulationSettings settings;
  settings.gravity = Vec3::Zero();
  settings.time_step = 1e-7;
  Simulation sim(*sc.system, {}, settings);
  sim.setup();
  const auto region = BedRegion::box(0, 3e-3, 0, 3e-3);
  std::vector<int> cls(27, 0);
  analysis::BedAnalysisSettings as;
  as.layer_thickness = 1e-3;
  as.n_layers = 3;
  const auto report = analysis::analyse_bed(sim, region, cls, {"coarse"}, as);
  EXPECT_NEAR(report.bulk_density / 1500, pi / 6, 1e-4);  // lattice spacing d - 1e-8
  const anode_test::ScratchDir dir("anode_bed_report_test");  // removed at the end, also after a failure
  const auto files = analysis::write_bed_report(report, sim, cls, dir.path());
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream layers(dir / "bed_layers.csv");
  std::string line;
  int rows = 0;
  while (std::getline(layers, line))
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 4);  // header + 3 layers
  cls[3] = 2;
  EXPECT_THROW(analysis::contact_statistics(sim.system(), sim.contacts(), cls, 1, 1.0), InputError);
}

// A synthetic heap: spheres of diameter d on a cubic lattice of spacing a (a < d: the spheres
// overlap, so that the surface is resolved finer than a grain) fill a cone of height H and
// angle theta standing on the floor z = 0 (every centre with r <= z <= H - rho tan(theta)), and,
// with a skirt, a one-grain layer (centres at z = d/2) out to three times the cone's radius.
struct SyntheticHeap {
  std::vector<Vec3> centre;
  std::vector<real> radius;
};
SyntheticHeap synthetic_heap(real theta, real height, real d, real a, bool skirt) {
  SyntheticHeap heap;
  const real r = 0.5 * d, t = std::tan(theta), base = height / t;
  const real reach = skirt ? 3 * base : base;
  const int n = int(reach / a) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const real x = i * a, y = j * a, rho = std::hypot(x, y);
      if (rho > reach) continue;
      const real top = std::max(height - rho * t, skirt ? r : real(-1));
      for (real z = r; z <= top + 1e-12; z += a) {
        heap.centre.emplace_back(x, y, z);
        heap.radius.push_back(r);
      }
    }
  return heap;
}

analysis::HeapFit fit_synthetic(real theta_deg, bool skirt) {
  const real d = 2e-3, a = 0.25e-3, height = 8e-3;
  const auto heap = synthetic_heap(theta_deg * pi / 180, height, d, a, skirt);
  analysis::HeapProfileSettings settings;
  settings.sectors = 8;
  settings.bin = a;
  return analysis::fit_heap(analysis::heap_profile(heap.centre, heap.radius, settings), 1.5 * d);
}

// The flank fit above the skirt returns the cone angle within 1.5 deg with and without a
// one-grain skirt spread out to three cone radii; the window fit (0.2-0.8 h_max over all bins)
// gives the same on the bare cone but is pulled flat by the skirt (the skirt's height, one
// grain, lies inside the window of a heap less than five grains high); the lab estimate
// atan((h_peak - s) / r_base) finds the cone angle within 2 deg. Skirt level s = 1.5 d, cone
// height 8 mm = 4 d (the coke heaps of session 6 were ~1.5 d high), bins of a = d / 8.
TEST(VerificationHeapProfile, FlankFitAboveTheSkirtFindsTheConeAngle) {
  const real deg = 180 / pi;
  for (const real theta : {20.0, 31.0, 40.0}) {
    const auto bare = fit_synthetic(theta, false);
    const auto skirted = fit_synthetic(theta, true);
    SCOPED_TRACE(theta);
    ASSERT_EQ(bare.flank.sectors, 8u);
    ASSERT_EQ(skirted.flank.sectors, 8u);
    std::printf("theta %g: bare flank %.2f window %.2f lab %.2f | skirt flank %.2f window %.2f lab %.2f\n", theta,
                bare.flank.mean * deg, bare.window.mean * deg, bare.lab.mean * deg, skirted.flank.mean * deg,
                skirted.window.mean * deg, skirted.lab.mean * deg);
    EXPECT_NEAR(bare.flank.mean * deg, theta, 1.5);
    EXPECT_NEAR(skirted.flank.mean * deg, theta, 1.5);
    EXPECT_NEAR(bare.window.mean * deg, theta, 1.5);
    EXPECT_NEAR(bare.window.mean * deg, bare.flank.mean * deg, 1.5);
    EXPECT_GT(std::abs(skirted.window.mean * deg - theta), 5.0);  // the old fit fails on the skirt
    // The lab estimate within 2 deg: in most sectors the peak bin lies off the axis, below the apex.
    EXPECT_NEAR(skirted.lab.mean * deg, theta, 2.0);
    EXPECT_NEAR(bare.lab.mean * deg, theta, 2.0);
  }
}

// One sector by hand: a straight flank h = 10 - k (bins of 1) over a skirt of height 1 at the
// skirt level s = 1.5: the flank bins are those between s + 0.2 (10 - s) and s + 0.8 (10 - s)
// from the peak up to the first bin below s; a bump of the skirt beyond does not count.
TEST(UnitHeapProfile, SectorFitStopsAtTheFirstBinBelowTheSkirt) {
  std::vector<real> h = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 1, 1, 5, 1, 1};
  const auto f = analysis::fit_heap_sector(h, 1.0, 1.5);
  EXPECT_EQ(f.peak_height, 10);
  EXPECT_EQ(f.flank_bins, 5u);  // 3.2 < h < 8.3 from the peak to bin 8: h = 8, 7, 6, 5, 4
  EXPECT_NEAR(f.flank_angle, pi / 4, 1e-12);
  // The surface drops to 1.5 between bin 8 (h = 2, r = 8.5) and bin 9 (h = 1, r = 9.5).
  EXPECT_NEAR(f.base_radius, 9.0, 1e-12);
  EXPECT_NEAR(f.lab_angle, std::atan(8.5 / 9.0), 1e-12);
  // The window fit takes 2 < h < 8 everywhere: 7, 6, 5, 4, 3 and the bump 5 at r = 12.5.
  EXPECT_EQ(f.window_bins, 6u);
  // No heap above the skirt: nothing fitted but the window.
  const auto flat = analysis::fit_heap_sector({1, 1, 1}, 1.0, 1.5);
  EXPECT_TRUE(std::isnan(flat.flank_angle));
  EXPECT_TRUE(std::isnan(flat.lab_angle));
  EXPECT_EQ(analysis::angle_statistics({flat.flank_angle}).sectors, 0u);
  EXPECT_THROW(analysis::heap_profile({Vec3::Zero()}, {1.0}, analysis::HeapProfileSettings{}), InputError);
}

}  // namespace
}  // namespace dem
