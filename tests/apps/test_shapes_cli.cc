// `anode shapes generate` and `anode shapes convert` as a user runs them: a small library is
// written deterministically, converts to clumps that load with dem::read_clump_library and whose
// report matches the loaded shapes; bad input exits with 2 and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/particles/clump_library.h"

#include "../scratch_dir.h"
#include "anode_runner.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using anode_test::Result;
Result anode(const std::string& args) { return anode_test::run_anode(args); }

TEST(VerificationShapesCommand, GenerateIsDeterministicAndConvertLoads) {
  const anode_test::ScratchDir root("anode_shapes_lib");  // removed at the end, also after a failure
  const std::string set = " --quiet --set Library/fractions=-8+14 --set Library/shapes_per_fraction=3";
  Result r = anode("shapes generate --out " + (root / "a").string() + set);
  ASSERT_EQ(r.code, 0) << r.err;
  r = anode("shapes-generate --out " + (root / "b").string() + set);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"grain_000.stl", "grain_001.stl", "grain_002.stl"}) {
    const std::string a = slurp(root / "a" / "-8+14" / f);
    EXPECT_GT(a.size(), 84u + 50u * 200u) << f;  // binary STL: 84-byte header + 50 per triangle
    EXPECT_EQ(a, slurp(root / "b" / "-8+14" / f)) << "same seed, same bytes: " << f;
  }
  EXPECT_TRUE(fs::exists(root / "a" / "-8+14" / "grains.csv"));
  EXPECT_TRUE(fs::exists(root / "a" / "sphericity.csv"));
  EXPECT_TRUE(fs::exists(root / "a" / "run.json"));

  r = anode("shapes convert --quiet --set Input/meshes=" + (root / "a" / "-8+14").string() +
            " --set Fit/spheres=8 --set Fit/volume_samples=3000 --set Fit/candidates=400 --out " +
            (root / "clumps").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("grain_002"), std::string::npos) << r.out;
  const dem::ClumpLibrary lib = dem::read_clump_library(root / "clumps");
  ASSERT_EQ(lib.shapes.size(), 3u);
  for (const auto& s : lib.shapes) {
    EXPECT_EQ(s.shape.members.size(), 8u);
    // Inscribed spheres: the clump is smaller than the grain, its sphericity near the grain's.
    EXPECT_LT(s.volume_error(), 0);
    EXPECT_GT(s.mesh_sphericity, 0.55);
    EXPECT_LT(s.mesh_sphericity, 0.95);
    EXPECT_NEAR(s.clump_sphericity, s.mesh_sphericity, 0.15);
    // mm grains of -8+14: volume-equivalent diameter sqrt(1.41 * 2.38) mm.
    EXPECT_NEAR(std::cbrt(6 * s.mesh_volume / M_PI), std::sqrt(1.41e-3 * 2.38e-3), 1e-8);
  }
}

TEST(UnitShapesCommand, BadInputExitsWithTwoAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("anode_shapes_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  Result r = anode("shapes generate --quiet --out " + out.string() + " --set Library/fractions=-4+7");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("-4+7"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = anode("shapes convert --quiet --out " + out.string() + " --set Input/meshes=/nonexistent/x.stl");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/x.stl"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = anode("shapes generate --quiet --out " + out.string() +
            " --set Library/sphericity_min=0.9 --set Library/sphericity_max=0.7");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
