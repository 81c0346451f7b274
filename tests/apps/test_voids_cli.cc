// `anode voids` as a user runs it: a simple cubic lattice given as a sphere CSV, filled at its
// hole radius, gives at least one sphere per cubic cell, and the mass tables follow from the counts
// and the class's apparent density; bad input exits with 2 and writes nothing. Packing/top_plane_column
// on a saved HDF5 packing with its summary.csv: the plane used is the column's value, and a lower
// plane never adds filling spheres; an unknown or missing column exits with 2 and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "anode_runner.h"
#include "dem/io/csv_reader.h"
#include "dem/io/hdf5_file.h"

namespace {

namespace fs = std::filesystem;

int anode(const std::string& args, const fs::path& scratch) {
  const char* binary = std::getenv("ANODE_BINARY");
  EXPECT_NE(binary, nullptr) << "ANODE_BINARY is not set (run through ctest)";
  const std::string cmd = std::string(binary ? binary : "anode") + " " + args + " > " +
                          (scratch / "out.txt").string() + " 2> " + (scratch / "err.txt").string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("anode_voids_cli_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

// 4 x 4 x 4 spheres of radius 1 mm, spacing 2 mm.
void write_lattice(const fs::path& path) {
  std::ofstream out(path);
  out << "# simple cubic lattice\nx_mm,y_mm,z_mm,radius_mm\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) out << 2 * i << ',' << 2 * j << ',' << 2 * k << ",1\n";
}

TEST(VerificationVoidsCommand, SimpleCubicCsvFillsEveryCellAndMassFollowsFromDensity) {
  Scratch s;
  write_lattice(s.dir / "lattice.csv");
  const double r = (std::sqrt(3.0) - 1) * (1 - 1e-6);  // mm, just below the cube-centre hole
  std::ostringstream args;
  args << "voids --quiet --out " << (s.dir / "run").string() << " --set Packing/file=" << (s.dir / "lattice.csv").string()
       << " --set Packing/bed_height_mm=100 --set Packing/skeleton_mass_g=10 --set Container/diameter_mm=0"
       << " --set Container/floor=false --set Filling/radii_mm=" << std::setprecision(12) << r;
  ASSERT_EQ(anode(args.str(), s.dir), 0);
  for (const char* f : {"counts.csv", "filling_mass.csv", "recipe.csv", "filling.vtu", "run.json"})
    EXPECT_TRUE(fs::exists(s.dir / "run" / f)) << f;
  const dem::io::CsvFile counts(s.dir / "run" / "counts.csv");
  ASSERT_EQ(counts.n_rows(), 1u);
  EXPECT_EQ(counts.text(0, counts.column("fraction_mesh")), "-8+14");  // 2 r = 1.46 mm
  const double n = counts.number(0, counts.column("count"));
  EXPECT_GE(n, 27);  // the 27 cube centres (spheres outside the lattice may add more)
  // mass = n * 4/3 pi r^3 * 1.532 g/cm3 (size_fractions.csv, -8+14)
  const double mass_g = n * 4.0 / 3.0 * M_PI * std::pow(r * 0.1, 3) * 1.532;
  EXPECT_NEAR(counts.number(0, counts.column("mass_g")), mass_g, 1e-6 * mass_g);
  const dem::io::CsvFile recipe(s.dir / "run" / "recipe.csv");
  ASSERT_EQ(recipe.n_rows(), 2u);
  EXPECT_NEAR(recipe.number(0, recipe.column("wt_pct")), 100 * 10 / (10 + mass_g), 1e-6);
  EXPECT_NEAR(recipe.number(0, recipe.column("wt_pct")) + recipe.number(1, recipe.column("wt_pct")), 100, 1e-7);  // CSV: 10 digits
}

TEST(UnitVoidsCommand, BadInputExitsWithTwoAndWritesNothing) {
  Scratch s;
  write_lattice(s.dir / "lattice.csv");
  const std::string out = " --quiet --out " + (s.dir / "run").string();
  EXPECT_EQ(anode("voids" + out + " --set Packing/file=" + (s.dir / "missing.h5").string(), s.dir), 2);
  EXPECT_FALSE(fs::exists(s.dir / "run"));
  // 0.01 mm is finer than every sieve class with a density.
  EXPECT_EQ(anode("voids" + out + " --set Packing/file=" + (s.dir / "lattice.csv").string() +
                      " --set Packing/bed_height_mm=10 --set Packing/skeleton_mass_g=1 --set Filling/radii_mm=0.01",
                  s.dir),
            2);
  EXPECT_FALSE(fs::exists(s.dir / "run"));
  // A CSV has no summary.csv: the top plane must be given.
  EXPECT_EQ(anode("voids" + out + " --set Packing/file=" + (s.dir / "lattice.csv").string() +
                      " --set Packing/skeleton_mass_g=1",
                  s.dir),
            2);
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

// Packing/top_plane_column on a saved packing (an HDF5 state with the summary.csv of a VBD run
// beside it, as `anode vbd` leaves them): the 4 x 4 x 4 lattice of write_lattice, standing on the
// floor (centres z = 1, 3, 5, 7 mm), has its 27 cube-centre holes at z = 2, 4, 6 mm; a filling
// sphere just smaller than the hole (r = (sqrt 3 - 1) mm) reaches 0.732 mm above its hole's centre.
// The summary's planes are 8 mm (mean), 6 mm (p10) and 4 mm (min); the test uses the first two.
void write_lattice_state(const fs::path& dir, bool with_percentile_columns) {
  fs::create_directories(dir);
  std::vector<double> x, r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        for (double v : {1e-3 * (2 * i - 3), 1e-3 * (2 * j - 3), 1e-3 * (2 * k + 1)}) x.push_back(v);
        r.push_back(1e-3);
      }
  dem::io::Hdf5Writer h5(dir / "state.h5");
  h5.write("spheres/position", x, 3);
  h5.write("spheres/radius", r);
  h5.commit();
  std::ofstream summary(dir / "summary.csv");
  summary << "# written by the test: planes of a lattice 8 mm high\n";
  if (with_percentile_columns)
    summary << "bed_height_mm,bed_height_mean_mm,bed_height_p10_mm,bed_height_min_mm\n8,8,6,4\n";
  else
    summary << "bed_height_mm\n8\n";  // a VBD run from before the top-plane columns
}

// The number after "key": in a run.json.
double json_number(const fs::path& file, const std::string& key) {
  const std::string text = anode_test::slurp_file(file);
  const auto at = text.find('"' + key + "\":");
  EXPECT_NE(at, std::string::npos) << key << " not in " << file;
  return at == std::string::npos ? NAN : std::atof(text.c_str() + at + key.size() + 3);
}

// Highest sphere top (z + r) and count of filling.vtu.
std::pair<double, std::size_t> filling_top(const fs::path& vtu) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(vtu.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  vtkDataArray* radius = grid->GetPointData()->GetArray("radius");
  double top = -1;
  if (radius == nullptr) {
    ADD_FAILURE() << "no radius in " << vtu;
    return {top, 0};
  }
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    top = std::max(top, grid->GetPoint(i)[2] + radius->GetTuple1(i));
  return {top, std::size_t(grid->GetNumberOfPoints())};
}

TEST(VerificationVoidsCommand, TopPlaneColumnSetsThePlaneAndALowerPlaneNeverAddsSpheres) {
  Scratch s;
  write_lattice_state(s.dir / "vbd", true);
  const double r = (std::sqrt(3.0) - 1) * (1 - 1e-6);  // mm
  std::ostringstream common;
  common << " --set Packing/file=" << (s.dir / "vbd" / "state.h5").string()
         << " --set Packing/skeleton_mass_g=10 --set Container/diameter_mm=0 --set Filling/radii_mm="
         << std::setprecision(12) << r;
  const struct {
    const char* column;
    double plane_mm;
    int cube_holes;  // cube-centre holes whose sphere lies below the plane: 9 per level z + r <= plane
  } planes[] = {{"bed_height_mean_mm", 8, 27}, {"bed_height_p10_mm", 6, 18}};
  double previous = 1e300;
  for (const auto& p : planes) {
    const fs::path out = s.dir / p.column;
    const auto res = anode_test::run_anode("voids --quiet --out " + out.string() + common.str() +
                                           " --set Packing/top_plane_column=" + p.column);
    ASSERT_EQ(res.code, 0) << p.column << ": " << res.err;
    // The plane used is the column's value, above the floor (z = 0), and run.json says where it came from.
    EXPECT_NEAR(json_number(out / "run.json", "top_plane_height_mm"), p.plane_mm, 1e-9) << p.column;
    EXPECT_NE(anode_test::slurp_file(out / "run.json").find(std::string("summary.csv ") + p.column), std::string::npos);
    const dem::io::CsvFile counts(out / "counts.csv");
    const double n = counts.number(0, counts.column("count"));
    EXPECT_GE(n, p.cube_holes) << p.column;  // every cube hole below the plane is found
    EXPECT_LE(n, previous) << p.column;      // a lower top plane never adds filling spheres
    previous = n;
    const auto [top, spheres] = filling_top(out / "filling.vtu");
    EXPECT_EQ(double(spheres), n);
    EXPECT_LE(top, 1e-3 * p.plane_mm * (1 + 1e-9)) << p.column;  // no filling sphere above the plane
    if (p.plane_mm == 8) {
      EXPECT_GT(top, 6e-3);  // the holes at z = 6 mm are used under the 8 mm plane only
    }
  }
}

TEST(UnitVoidsCommand, UnknownOrMissingTopPlaneColumnExitsWithTwoAndWritesNothing) {
  Scratch s;
  write_lattice_state(s.dir / "vbd", true);
  write_lattice_state(s.dir / "old", false);
  const std::string out = s.dir.string() + "/run";
  const std::string common = " --set Packing/skeleton_mass_g=10 --set Container/diameter_mm=0 --set Filling/radii_mm=0.7";
  // Not a column the option knows: refused with the allowed names.
  auto res = anode_test::run_anode("voids --quiet --out " + out + common + " --set Packing/file=" +
                                   (s.dir / "vbd" / "state.h5").string() + " --set Packing/top_plane_column=bed_height_max_mm");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("bed_height_max_mm"), std::string::npos) << res.err;
  EXPECT_NE(res.err.find("bed_height_p10_mm"), std::string::npos) << res.err;  // the allowed names are listed
  EXPECT_FALSE(fs::exists(out));
  // A known column that this summary.csv (from before the top-plane columns) lacks: named in the message.
  res = anode_test::run_anode("voids --quiet --out " + out + common + " --set Packing/file=" +
                              (s.dir / "old" / "state.h5").string() + " --set Packing/top_plane_column=bed_height_p10_mm");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("no column 'bed_height_p10_mm'"), std::string::npos) << res.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
