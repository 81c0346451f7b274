// Unit tests of the output helpers: atomic writes, JSON, CSV, HDF5 round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dem/core/error.h"
#include "dem/io/atomic_file.h"
#include "dem/io/csv_writer.h"
#include "dem/io/hdf5_file.h"
#include "dem/io/json_writer.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_reader.h"
#include "dem/io/vtk_writer.h"

#include "../scratch_dir.h"

namespace dem::io {
namespace {

// Files in one scratch directory per test process, removed when the program ends (also after a
// failure).
std::filesystem::path scratch(const std::string& name) {
  static const anode_test::ScratchDir dir("anode_io_tests");
  return dir / name;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(UnitIo, AtomicWriteLeavesNothingOnFailure) {
  const auto path = scratch("atomic.txt");
  std::filesystem::remove(path);
  EXPECT_THROW(write_atomically(path,
                                [](std::ostream& out) {
                                  out << "half a result";
                                  throw std::runtime_error("crash while writing");
                                }),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(temporary_name(path)));
  write_atomically(path, [](std::ostream& out) { out << "done"; });
  EXPECT_EQ(slurp(path), "done");
}

TEST(UnitIo, JsonEscapesAndNests) {
  Json j = Json::object();
  j.set("name", "a \"quoted\"\nline").set("n", 3).set("ok", true).set("nan", std::nan(""));
  Json arr = Json::array();
  arr.push(1.5).push("x");
  j.set("list", arr);
  const std::string s = j.dump();
  EXPECT_NE(s.find(R"("name": "a \"quoted\"\nline")"), std::string::npos) << s;
  EXPECT_NE(s.find(R"("nan": null)"), std::string::npos) << s;
  EXPECT_NE(s.find("1.5"), std::string::npos);
}

TEST(UnitIo, CsvRowsMatchColumns) {
  CsvTable t({"recipe", "vbd_g_cm3"});
  t.add_row({"S1"}, {0.75});
  EXPECT_THROW(t.add_row({1.0, 2.0, 3.0}), std::logic_error);
  const auto path = scratch("t.csv");
  t.write(path, {"made by a test"});
  EXPECT_EQ(slurp(path), "# made by a test\nrecipe,vbd_g_cm3\nS1,0.75\n");
}

TEST(UnitIo, Hdf5RoundTrip) {
  const auto path = scratch("round.h5");
  std::filesystem::remove(path);
  {
    Hdf5Writer h5(path);
    h5.write("group/values", std::vector<double>{1, 2, 3, 4, 5, 6}, 3);
    h5.write("ids", std::vector<std::uint32_t>{7, 8});
    h5.attribute("time", 0.25);
    h5.attribute("label", std::string("test"));
    EXPECT_FALSE(std::filesystem::exists(path)) << "visible only after commit";
    h5.commit();
  }
  Hdf5Reader r(path);
  EXPECT_EQ(r.read_double("group/values"), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r.read_uint32("ids"), (std::vector<std::uint32_t>{7, 8}));
  EXPECT_EQ(r.attribute_double("time"), 0.25);
  EXPECT_EQ(r.attribute_string("label"), "test");
  EXPECT_FALSE(r.has("missing/dataset"));
  EXPECT_THROW(r.read_double("missing"), InputError);
}

TEST(UnitIo, UncommittedHdf5IsDiscarded) {
  const auto path = scratch("discard.h5");
  std::filesystem::remove(path);
  {
    Hdf5Writer h5(path);
    h5.write("x", std::vector<double>{1});
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(UnitIo, RunDirectoryRecordsTheRun) {
  const auto dir = scratch("run");
  std::filesystem::remove_all(dir);
  RunDirectory run(dir, "test");
  run.set_seed(17);
  run.record("bodies", 10);
  run.start_phase("simulate");
  run.finish();
  const std::string s = slurp(dir / "run.json");
  for (const char* key : {"\"status\": \"complete\"", "\"seed\": 17", "\"git_revision\"",
                          "\"project_version\"", "\"threads\"", "\"simulate\"", "\"bodies\": 10"})
    EXPECT_NE(s.find(key), std::string::npos) << key << " missing in\n" << s;
}

// What VtuWriter writes, read_vtu_points reads back bit for bit (points and a point array, also
// after integer and vector arrays); a missing array or a file that is not a VTU is an InputError.
TEST(UnitIo, VtuPointsRoundTrip) {
  std::vector<Vec3> points = {{0.1, -2.5e-3, 7}, {1.0 / 3, 2, -1e-300}, {4, 5, 6}};
  VtuWriter w(points);
  w.add_point_integer("id", {3, 1, 2});
  w.add_point_vector("velocity", {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
  w.add_point_scalar("radius", {1e-3, 2.0 / 7, 3e-3});
  const auto path = scratch("points.vtu");
  w.write(path);
  const VtuPoints back = read_vtu_points(path, "radius");
  ASSERT_EQ(back.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(back.points[i], points[i]) << i;
  EXPECT_EQ(back.array, (std::vector<double>{1e-3, 2.0 / 7, 3e-3}));
  EXPECT_EQ(read_vtu_points(path, "velocity", 3).array[5], 6.0);
  EXPECT_THROW(read_vtu_points(path, "mass"), InputError);
  EXPECT_THROW(read_vtu_points(path, "id"), InputError);  // Int32, not Float64
  write_atomically(scratch("not.vtu"), [](std::ostream& out) { out << "<VTKFile/>"; });
  EXPECT_THROW(read_vtu_points(scratch("not.vtu"), "radius"), InputError);
  EXPECT_THROW(read_vtu_points(scratch("absent.vtu"), "radius"), InputError);
}

TEST(UnitIo, DurationFormat) {
  EXPECT_EQ(Progress::format_duration(5), "5s");
  EXPECT_EQ(Progress::format_duration(125), "2m05s");
  EXPECT_EQ(Progress::format_duration(3720), "1h02m");
}

}  // namespace
}  // namespace dem::io
