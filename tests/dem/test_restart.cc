// Restart and determinism: a run continued from a checkpoint matches the uninterrupted run
// bit for bit; the same run repeated gives identical numbers.
#include <gtest/gtest.h>

#include <filesystem>

#ifdef _OPENMP
#include <omp.h>
#endif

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
  explicit Bed(bool clumps) {
    Material m;
    m.name = "grain";
    m.normal_stiffness = 2e4;
    m.tangential_stiffness = 1e4;
    m.friction = 0.4;
    m.restitution = 0.4;
    scene.materials.add(m);
    scene.finalize();
    LatticeInsertion how;
    how.count = clumps ? 60 : 300;
    how.seed = 42;
    const InsertionBox box{Vec3::Zero(), Vec3(0.012, 0.012, 0.04)};
    if (clumps)
      insert_clumps(*scene.system, box, how, {random_clump(5, 0.8e-3, 0.6e-3, 9, 80)}, 0);
    else
      insert_spheres(*scene.system, box, how, 0.6e-3, 1.0e-3, 0);
    std::vector<Wall> walls = make_box(0.012, 0.012, 0.04, 0, false);
    walls[0].motion().kind = WallMotion::Kind::sinusoidal;
    walls[0].motion().amplitude = 0.2e-3;
    walls[0].motion().frequency = 60;
    SimulationSettings s;
    s.time_step = 2e-6;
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

void restart_is_bit_identical(bool clumps) {
  const std::size_t n = 6000, half = 3000;
  Bed straight(clumps);
  straight.sim->run(n);

  const auto path = std::filesystem::temp_directory_path() /
                    ("anode_restart_" + std::to_string(clumps) + ".h5");
  {
    Bed first(clumps);
    first.sim->run(half);
    io::save_checkpoint(*first.sim, path);
  }
  Bed resumed(clumps);
  io::load_checkpoint(*resumed.sim, path);
  EXPECT_EQ(resumed.sim->step_count(), half);
  resumed.sim->run(n - half);
  expect_identical(*straight.scene.system, *resumed.scene.system);
  EXPECT_EQ(straight.sim->walls()[0].force, resumed.sim->walls()[0].force);
  std::filesystem::remove(path);
}

TEST(VerificationRestart, SpheresContinueBitIdentically) { restart_is_bit_identical(false); }
TEST(VerificationRestart, ClumpsContinueBitIdentically) { restart_is_bit_identical(true); }

TEST(VerificationDeterminism, RepeatedRunIsIdentical) {
  Bed a(false), b(false);
  a.sim->run(3000);
  b.sim->run(3000);
  expect_identical(*a.scene.system, *b.scene.system);
}

TEST(VerificationDeterminism, ThreadCountChangesOnlyRoundOff) {
  // Results are bit-identical for a fixed thread count; across thread counts the force sums are
  // added in another order, so states agree to round-off at first and diverge slowly (chaos).
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  Bed one(false), two(false);
  omp_set_num_threads(1);
  one.sim->run(500);
  omp_set_num_threads(2);
  two.sim->run(500);
  omp_set_num_threads(threads);
  real worst = 0;
  for (std::size_t i = 0; i < one.scene.system->n_spheres(); ++i)
    worst = std::max(worst, (one.scene.system->spheres.position[i] - two.scene.system->spheres.position[i]).norm());
  EXPECT_LT(worst, 1e-12);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(UnitCheckpoint, RejectsAnotherScene) {
  Bed a(false);
  a.sim->run(10);
  const auto path = std::filesystem::temp_directory_path() / "anode_other_scene.h5";
  io::save_checkpoint(*a.sim, path);
  Bed b(false);
  b.sim->walls().pop_back();
  EXPECT_THROW(io::load_checkpoint(*b.sim, path), InputError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dem
