// Coupling fields: coarse-grained solid fraction and stress, phase images, sigma(phi).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/fe_transfer.h"
#include "coupling/fields.h"
#include "fem/conduction/conduction_solver.h"
#include "dem/core/error.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/material.h"
#include "dem/particles/particle_system.h"
#include "dem/scenes/container.h"

namespace coupling {
namespace {

constexpr double pi = 3.14159265358979323846;

double image_volume(const std::vector<double>& f, const Grid& g) {
  double s = 0;
  for (const double x : f) s += x;
  return s * g.cell_volume();
}

TEST(VerificationPhaseImage, SphereVolumeConvergesWithSubsampling) {
  // R = 1 mm at an arbitrary position on 0.4 mm voxels: centre-point sampling (depth 0) is off
  // by about a percent; octree sub-sampling converges to 4/3 pi R^3.
  const double r = 1e-3;
  const std::vector<SolidSphere> s = {{dem::Vec3(1.13e-3, 0.97e-3, 1.21e-3), r, 0}};
  Grid g;
  g.lower = dem::Vec3::Zero();
  g.upper = dem::Vec3::Constant(2.4e-3);
  g.n = {{6, 6, 6}};
  const double exact = 4.0 / 3.0 * pi * r * r * r;
  double previous = 1;
  for (int depth : {1, 3, 5}) {
    const auto f = phase_image(s, g, depth);
    for (const double x : f) ASSERT_TRUE(x >= 0 && x <= 1);
    const double err = std::abs(image_volume(f, g) / exact - 1);
    EXPECT_LT(err, previous) << "depth " << depth;
    previous = err;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(VerificationPhaseImage, SphereCutByCellFaceGivesSphericalCaps) {
  // Two cells stacked in z, interface at z = 2 mm; the sphere (R = 1 mm) pokes t = 0.3 mm
  // through it: the lower cell holds the cap pi t^2 (3R - t) / 3, the upper cell the rest.
  const double r = 1e-3, t = 0.3e-3;
  const std::vector<SolidSphere> s = {{dem::Vec3(1.5e-3, 1.5e-3, 2e-3 + r - t), r, 0}};
  Grid g;
  g.lower = dem::Vec3::Zero();
  g.upper = dem::Vec3(3e-3, 3e-3, 4e-3);
  g.n = {{1, 1, 2}};
  const auto f = phase_image(s, g, 7);
  const double cap = pi * t * t * (3 * r - t) / 3;
  const double sphere = 4.0 / 3.0 * pi * r * r * r;
  const double v = g.cell_volume();
  EXPECT_NEAR(f[0] * v / cap, 1, 5e-3);
  EXPECT_NEAR(f[1] * v / (sphere - cap), 1, 1e-3);
}

TEST(VerificationPhaseImage, OverlappingSpheresCountTheUnionOnce) {
  // Two spheres R at distance d: union = 2 V - lens, lens = pi (4R + d)(2R - d)^2 / 12.
  const double r = 1e-3, d = 1.2e-3;
  const std::vector<SolidSphere> s = {{dem::Vec3(1.6e-3, 1.5e-3, 1.5e-3), r, 0},
                                      {dem::Vec3(1.6e-3 + d, 1.5e-3, 1.5e-3), r, 0}};
  Grid g;
  g.upper = dem::Vec3(4.4e-3, 3e-3, 3e-3);
  g.n = {{11, 8, 8}};
  const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double exact = 2 * 4.0 / 3.0 * pi * r * r * r - lens;
  EXPECT_NEAR(image_volume(phase_image(s, g, 5), g) / exact, 1, 2e-3);
}

TEST(VerificationCoarseGraining, VolumeIsConservedForEveryKernelWidth) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<SolidSphere> s;
  double total = 0;
  for (int k = 0; k < 400; ++k) {
    const double r = 0.2e-3 + 0.3e-3 * u(rng);
    // Some centres right at the grid faces: their kernels are cut by the boundary.
    const dem::Vec3 x(10e-3 * u(rng), 8e-3 * u(rng), k % 10 == 0 ? 0.0 : 6e-3 * u(rng));
    s.push_back({x, r, 4.0 / 3.0 * pi * r * r * r});
    total += s.back().volume;
  }
  Grid g;
  g.upper = dem::Vec3(10e-3, 8e-3, 6e-3);
  g.n = {{20, 16, 12}};
  for (const double w : {0.1e-3, 0.5e-3, 2e-3}) {
    const CoarseGrainedFields f = coarse_grain(s, g, {w, 3.0});
    EXPECT_EQ(f.lost_volume, 0.0);
    EXPECT_NEAR(f.grid_volume() / total, 1, 1e-6) << "w = " << w;
  }
}

TEST(VerificationCoarseGraining, SimpleCubicLatticeGivesPiOverSix) {
  // Touching spheres on a simple cubic lattice (spacing 2R): phi = pi/6 in the bulk once the
  // kernel is as wide as the lattice spacing, to the ripple of the truncated kernel (~1e-3),
  // in the cells farther than the cutoff reach from the grid faces.
  const double r = 0.5e-3, a = 2 * r;
  std::vector<SolidSphere> s;
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i)
        s.push_back({dem::Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r,
                     4.0 / 3.0 * pi * r * r * r});
  Grid g;
  g.upper = dem::Vec3::Constant(16 * a);
  g.n = {{40, 40, 40}};
  const CoarseGrainedFields f = coarse_grain(s, g, {a, 4.0});
  const dem::Vec3 lo = dem::Vec3::Constant(5.5 * a), hi = dem::Vec3::Constant(10.5 * a);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const dem::Vec3 c = g.centre(i, j, k);
        if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
        ASSERT_NEAR(f.solid_fraction[g.index(i, j, k)], pi / 6, 3e-3 * pi / 6);
      }
}

TEST(VerificationCoarseGraining, ColumnStressIntegratesToForceTimesLength) {
  // Five spheres between a floor and a plunger, every contact at force F: the contact stress
  // integrates to int sigma_zz dV = F L (L = plate distance) and the clump volumes are kept.
  dem::MaterialTable materials;
  dem::Material grain;
  grain.name = "coke";
  grain.normal_stiffness = 2e4;
  grain.tangential_stiffness = 2e4;
  materials.add(grain);
  materials.finalize();
  dem::ParticleSystem system(materials);
  const double r = 1e-3, overlap = 1e-6;
  const int n = 5;
  for (int k = 0; k < n; ++k)
    system.add_sphere(dem::Vec3(0, 0, r - overlap + k * (2 * r - overlap)), r, 0);
  const double top = (n - 1) * (2 * r - overlap) + 2 * r - 2 * overlap;
  std::vector<dem::Wall> walls;
  walls.emplace_back("floor", dem::PlaneGeometry{dem::Vec3::Zero(), dem::Vec3::UnitZ()}, 0);
  walls.emplace_back("plunger", dem::PlaneGeometry{dem::Vec3(0, 0, top), -dem::Vec3::UnitZ()}, 0);
  dem::SimulationSettings settings;
  settings.gravity = dem::Vec3::Zero();
  dem::Simulation sim(system, std::move(walls), settings);
  sim.setup();
  ASSERT_EQ(sim.contacts().size(), std::size_t(n + 1));
  Grid g;
  g.lower = dem::Vec3(-3e-3, -3e-3, -1e-3);
  g.upper = dem::Vec3(3e-3, 3e-3, top + 1e-3);
  g.n = {{12, 12, 24}};
  const CoarseGrainedFields f = coarse_grain(sim, g, {0.6e-3, 3.0});
  double szz = 0, sxx = 0;
  for (const auto& s : f.stress) {
    szz += s[2];
    sxx += s[0];
  }
  const double force = 1e4 * overlap;
  EXPECT_NEAR(szz * g.cell_volume() / (force * top), 1, 1e-9);
  EXPECT_NEAR(sxx * g.cell_volume(), 0, 1e-12 * force * top);
  EXPECT_NEAR(f.grid_volume() / (n * 4.0 / 3.0 * pi * r * r * r), 1, 1e-9);
}

TEST(UnitFields, ConductivityImageMixingAndLaw) {
  const std::vector<double> f = {0, 0.25, 1};
  const auto ar = conductivity_image(f, 100, 1);
  EXPECT_DOUBLE_EQ(ar[1], 25.75);
  const auto hr = conductivity_image(f, 100, 1, VoxelMixing::harmonic);
  EXPECT_DOUBLE_EQ(hr[1], 1 / (0.25 / 100 + 0.75));
  const auto th = conductivity_image(f, 100, 1, VoxelMixing::threshold);
  EXPECT_EQ(th[1], 1);
  EXPECT_EQ(th[2], 100);
  EXPECT_THROW(conductivity_image(f, 100, 0), dem::InputError);
  EXPECT_THROW(conductivity_image({1.5}, 100, 1), dem::InputError);

  DensityConductivityLaw law;
  law.reference_conductivity = 50;
  law.reference_fraction = 0.6;
  law.critical_fraction = 0.3;
  law.exponent = 2;
  EXPECT_DOUBLE_EQ(law(0.6), 50);
  EXPECT_DOUBLE_EQ(law(0.45), 12.5);
  EXPECT_EQ(law(0.2), law.floor_conductivity);
  law.critical_fraction = 0.7;
  EXPECT_THROW(law.validate(), dem::InputError);

  Grid bad;
  bad.upper = dem::Vec3(1, 1, -1);
  EXPECT_THROW(phase_image({}, bad), dem::InputError);
  EXPECT_THROW(coarse_grain(std::vector<SolidSphere>{}, Grid{}, {0.0, 3}), dem::InputError);
}


// Trilinear interpolation between cell centres reproduces a linear field exactly; beyond the
// outermost centres it keeps the nearest centre plane's value on that axis.
TEST(VerificationCoarseGraining, InterpolationIsExactForALinearFieldAndClampsOutside) {
  CoarseGrainedFields f;
  f.grid.lower = dem::Vec3(0, 0, -1);
  f.grid.upper = dem::Vec3(1, 2, 2);
  f.grid.n = {{5, 4, 6}};
  const auto linear = [](const dem::Vec3& x) { return 0.2 + 0.01 * x[0] + 0.02 * x[1] - 0.03 * x[2]; };
  f.solid_fraction.resize(f.grid.size());
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) f.solid_fraction[f.grid.index(i, j, k)] = linear(f.grid.centre(i, j, k));
  const dem::Vec3 first = f.grid.centre(0, 0, 0), last = f.grid.centre(4, 3, 5);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 200; ++t) {
    dem::Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = first[d] + u(rng) * (last[d] - first[d]);
    EXPECT_NEAR(f.solid_fraction_at(x), linear(x), 1e-14);
  }
  // Below the first centre in x (but inside the grid) and beyond the grid in z.
  EXPECT_NEAR(f.solid_fraction_at(dem::Vec3(0.02, 1.1, 0.3)), linear(dem::Vec3(first[0], 1.1, 0.3)), 1e-14);
  EXPECT_NEAR(f.solid_fraction_at(dem::Vec3(0.5, 1.1, 7)), linear(dem::Vec3(0.5, 1.1, last[2])), 1e-14);
  // Sampling on the fields' own grid returns the cell values.
  const std::vector<double> again = sample_solid_fraction(f, f.grid);
  for (std::size_t c = 0; c < again.size(); ++c) EXPECT_NEAR(again[c], f.solid_fraction[c], 1e-15);
}

// The continuum model on a bed whose coarse-grained density varies along the current only:
// the layers are in series, so the four-probe resistivity between two layer faces is the mean
// of 1/sigma(phi_k) over the layers between them, and sigma_eff = H / sum(h / sigma_k).
TEST(VerificationContinuumConduction, LayeredDensityFieldGivesTheSeriesSumOfTheLaw) {
  CoarseGrainedFields f;
  f.grid.lower = dem::Vec3(-5e-3, -5e-3, 0);
  f.grid.upper = dem::Vec3(5e-3, 5e-3, 2e-2);
  f.grid.n = {{3, 3, 8}};
  f.solid_fraction.resize(f.grid.size());
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) f.solid_fraction[f.grid.index(i, j, k)] = 0.40 + 0.03 * k;
  DensityConductivityLaw law;
  law.reference_conductivity = 2e4;  // 50 uOhm m at the mean solid fraction
  law.reference_fraction = 0.505;
  law.critical_fraction = 0.3;
  law.exponent = 2;
  std::vector<double> phi;
  const fem::conduction::VoxelConductivity sigma = density_conductivity(f, f.grid, law, &phi);
  ASSERT_EQ(phi.size(), f.grid.size());
  fem::conduction::ConductionParameters cp;
  cp.box_size = fe_box_size(f.grid);
  cp.n_cells = {{3, 3, 8}};
  cp.conductivity_at_cell_centres = true;
  cp.probe_z1 = 0.5e-2;  // faces of layers 2 and 6
  cp.probe_z2 = 1.5e-2;
  fem::conduction::ConductionSolver solver(MPI_COMM_WORLD, cp, sigma);
  const auto r = solver.run().back();
  double series_probe = 0, series_all = 0;
  for (int k = 0; k < 8; ++k) {
    const double rho_k = 1 / law(0.40 + 0.03 * k);
    series_all += rho_k / 8;
    if (k >= 2 && k < 6) series_probe += rho_k / 4;
  }
  EXPECT_NEAR(r.four_probe_resistivity / series_probe, 1, 1e-9);
  EXPECT_NEAR(r.effective_conductivity * series_all, 1, 1e-9);
  // Denser layers conduct better: the law's bed is not the uniform bed at the mean density.
  EXPECT_GT(series_all * law.reference_conductivity, 1.0);
}

}  // namespace
}  // namespace coupling
