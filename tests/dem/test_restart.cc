// Restart and determinism: a run continued from a checkpoint matches the uninterrupted run
// bit for bit; the same run repeated gives identical numbers.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "../scratch_dir.h"
#include "dem/io/checkpoint.h"
#include "dem/particles/clump_shapes.h"
#include "dem/particles/insertion.h"
#include "dem/scenes/container.h"
#include "scene_helpers.h"

namespace dem {
namespace {

// A small vibrated bed of spheres and clumps: exercises pair and wall history, clumps, motion.
struct Bed {
  test::Scene scene;
  std::unique_ptr<Simulation> sim;
  /// `n_materials` = 2: spheres alternate between two grain materials (several pair
  /// parameter sets); `vector_contacts`: SimulationSettings::vector_contacts.
  explicit Bed(bool clumps, std::size_t spheres = 300, int n_materials = 1, bool vector_contacts = true) {
    Material m;
    m.name = "grain";
    m.normal_stiffness = 2e4;
    m.tangential_stiffness = 1e4;
    m.friction = 0.4;
    m.restitution = 0.4;
    scene.materials.add(m);
    if (n_materials > 1) {
      m.name = "grain2";
      m.normal_stiffness = 3e4;
      m.friction = 0.25;
      m.restitution = 0.6;
      scene.materials.add(m);
    }
    scene.finalize();
    LatticeInsertion how;
    how.count = clumps ? 60 : spheres;
    how.seed = 42;
    const real height = 0.04 * std::max<real>(1, real(how.count) / 300);
    const InsertionBox box{Vec3::Zero(), Vec3(0.012, 0.012, height)};
    if (clumps)
      insert_clumps(*scene.system, box, how, {random_clump(5, 0.8e-3, 0.6e-3, 9, 80)}, 0);
    else if (spheres > 300) {  // a dense start: every sphere has neighbours within the skin
      how.spacing_factor = 1.0;
      how.jitter_fraction = 0.0;
      insert_spheres(*scene.system, box, how, 0.97e-3, 1.0e-3, 0);
    } else {
      insert_spheres(*scene.system, box, how, 0.6e-3, 1.0e-3, 0);
    }
    std::vector<Wall> walls = make_box(0.012, 0.012, height, 0, false);
    walls[0].motion().kind = WallMotion::Kind::sinusoidal;
    walls[0].motion().amplitude = 0.2e-3;
    walls[0].motion().frequency = 60;
    if (n_materials > 1)
      for (std::size_t i = 0; i < scene.system->n_spheres(); ++i)
        scene.system->spheres.material[i] = std::uint16_t(i % 2);
    SimulationSettings s;
    s.time_step = 2e-6;
    s.vector_contacts = vector_contacts;
    sim = std::make_unique<Simulation>(*scene.system, std::move(walls), s);
  }
};

void expect_identical(const ParticleSystem& a, const ParticleSystem& b) {
  ASSERT_EQ(a.n_spheres(), b.n_spheres());
  for (std::size_t i = 0; i < a.n_spheres(); ++i) {
    ASSERT_EQ(a.spheres.position[i], b.spheres.position[i]) << "sphere " << i;
    ASSERT_EQ(a.spheres.velocity[i], b.spheres.velocity[i]) << "sphere " << i;
    ASSERT_EQ(a.spheres.angular_velocity[i], b.spheres.angular_velocity[i]) << "sphere " << i;
  }
  for (std::size_t c = 0; c < a.n_clumps(); ++c) {
    ASSERT_EQ(a.clumps.orientation[c].coeffs(), b.clumps.orientation[c].coeffs());
    ASSERT_EQ(a.clumps.angular_momentum[c], b.clumps.angular_momentum[c]);
  }
}

void restart_is_bit_identical(bool clumps, std::size_t spheres = 300) {
  const std::size_t n = spheres > 300 ? 600 : 6000, half = n / 2;
  Bed straight(clumps, spheres);
  straight.sim->run(n);

  const anode_test::ScratchDir dir("anode_restart");  // removed at the end, also after a failure
  const auto path = dir / ("restart_" + std::to_string(clumps) + ".h5");
  {
    Bed first(clumps, spheres);
    first.sim->run(half);
    io::save_checkpoint(*first.sim, path);
  }
  Bed resumed(clumps, spheres);
  io::load_checkpoint(*resumed.sim, path);
  EXPECT_EQ(resumed.sim->step_count(), half);
  resumed.sim->run(n - half);
  expect_identical(*straight.scene.system, *resumed.scene.system);
  EXPECT_EQ(straight.sim->walls()[0].force, resumed.sim->walls()[0].force);
}

TEST(VerificationRestart, SpheresContinueBitIdentically) { restart_is_bit_identical(false); }
TEST(VerificationRestart, ClumpsContinueBitIdentically) { restart_is_bit_identical(true); }
TEST(VerificationRestart, MultiThreadedBedContinuesBitIdentically) {
  restart_is_bit_identical(false, 4000);  // above the parallel threshold
}

TEST(VerificationDeterminism, RepeatedRunIsIdentical) {
  Bed a(false), b(false);
  a.sim->run(3000);
  b.sim->run(3000);
  expect_identical(*a.scene.system, *b.scene.system);
}

TEST(VerificationDeterminism, RepeatedMultiThreadedRunIsIdentical) {
  // 4000 spheres: above the parallel threshold, so the threaded force loop and its
  // per-thread buffers are exercised.
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
#endif
  Bed a(false, 4000), b(false, 4000);
  a.sim->run(300);
  b.sim->run(300);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  ASSERT_GT(a.sim->neighbors().n_pairs(), std::size_t(parallel_threshold));
  expect_identical(*a.scene.system, *b.scene.system);
}

TEST(VerificationDeterminism, ThreadCountChangesOnlyRoundOff) {
  // Results are bit-identical for a fixed thread count; across thread counts the force sums are
  // added in another order, so states agree to round-off at first and diverge slowly (chaos).
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  Bed one(false, 4000), two(false, 4000);
  omp_set_num_threads(1);
  one.sim->run(500);
  omp_set_num_threads(2);
  two.sim->run(500);
  omp_set_num_threads(threads);
  real worst = 0;
  for (std::size_t i = 0; i < one.scene.system->n_spheres(); ++i)
    worst = std::max(worst, (one.scene.system->spheres.position[i] - two.scene.system->spheres.position[i]).norm());
  ASSERT_GT(one.sim->neighbors().n_pairs(), std::size_t(parallel_threshold));
  EXPECT_LT(worst, 1e-12);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(UnitCheckpoint, RejectsAnotherScene) {
  Bed a(false);
  a.sim->run(10);
  const anode_test::ScratchDir dir("anode_other_scene");
  const auto path = dir / "other_scene.h5";
  io::save_checkpoint(*a.sim, path);
  Bed b(false);
  b.sim->walls().pop_back();
  EXPECT_THROW(io::load_checkpoint(*b.sim, path), InputError);
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {
// The SIMD kernel of the linear law (SimulationSettings::vector_contacts, the default) against
// the scalar force loop: a dense bed of 4000 spheres shaken with random velocities and spins
// (colliding, sliding and separating pairs; walls), on the thread count of the run, gives the
// same positions, velocities, spins and tangential springs bit for bit. Without FMA only: with
// -march=native the two paths contract differently and agree to round-off.
void vector_kernel_matches_scalar_loop(int n_materials) {
  Bed vec(false, 4000, n_materials, true), scalar(false, 4000, n_materials, false);
  for (Bed* bed : {&vec, &scalar}) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<real> u(-0.3, 0.3);
    for (auto& v : bed->scene.system->spheres.velocity) v = Vec3(u(rng), u(rng), u(rng));
    for (auto& w : bed->scene.system->spheres.angular_velocity) w = Vec3(u(rng), u(rng), u(rng)) * 300;
    bed->sim->run(300);
  }
  ASSERT_GT(vec.sim->neighbors().n_pairs(), std::size_t(parallel_threshold));
  std::size_t sliding = 0, touching = 0;
  for (const auto& c : vec.sim->contacts()) {
    ++touching;
    sliding += c.tangential_force.norm() >= 0.2 * c.normal_force * (1 - 1e-9);  // mu >= 0.25 (mixed)
  }
  EXPECT_GT(touching, 1000u);
  EXPECT_GT(sliding, 10u);
#ifndef __FMA__
  expect_identical(*vec.scene.system, *scalar.scene.system);
  EXPECT_EQ(vec.sim->neighbors().history(), scalar.sim->neighbors().history());
#else
  real worst = 0;
  for (std::size_t i = 0; i < vec.scene.system->n_spheres(); ++i)
    worst = std::max(worst, (vec.scene.system->spheres.position[i] - scalar.scene.system->spheres.position[i]).norm());
  EXPECT_LT(worst, 1e-12);
#endif
}

TEST(VerificationDeterminism, SimdContactKernelGivesTheScalarLoopBitForBit) {
  vector_kernel_matches_scalar_loop(1);
}
TEST(VerificationDeterminism, SimdContactKernelGivesTheScalarLoopWithTwoMaterials) {
  vector_kernel_matches_scalar_loop(2);
}
}  // namespace
}  // namespace dem
