// `anode vbd-predict` as a user runs it on three synthetic mono-fraction runs (summary.csv rows of
// two sample masses): the prediction file is written once; a later model adds rows of its own
// methods with Output/append and a method suffix, leaving every existing byte as it was; a method
// that is already predicted, a missing file and a second plain write are refused with exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../scratch_dir.h"
#include "anode_runner.h"
#include "dem/io/csv_reader.h"

namespace {

namespace fs = std::filesystem;

void write_summary(const fs::path& dir, double mass_g, double height_mm) {
  fs::create_directories(dir);
  std::ofstream o(dir / "summary.csv");
  o << "sample_mass_g,bed_height_mm,solid_fraction_whole,solid_fraction_inner,diameter_scale\n"
    << mass_g << ',' << height_mm << ",0.56,0.585,1\n";
}

TEST(UnitVbdPredictCommand, AppendAddsRowsOfANewMethodAndNeverRewritesOldOnes) {
  const anode_test::ScratchDir scratch("anode_vbd_predict_cli");
  write_summary(scratch / "m10_s1", 10, 12.0);
  write_summary(scratch / "m10_s2", 10, 11.9);
  write_summary(scratch / "m15_s3", 15, 17.6);
  const std::string runs = (scratch / "m10_s1").string() + "," + (scratch / "m10_s2").string() + "," +
                           (scratch / "m15_s3").string();
  const fs::path file = scratch / "predictions" / "vbd.csv";
  const std::string base = "vbd-predict --quiet --set Input/runs=" + runs +
                           " --set Output/predictions=" + file.string();
  const auto first = anode_test::run_anode(base + " --out " + (scratch / "a").string());
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string original = anode_test::slurp_file(file);
  const dem::io::CsvFile a(file);
  ASSERT_EQ(a.n_rows(), 10u);  // 5 recipes x {dem_cpm, cpm}

  // Written once: a second plain run is refused and leaves the file alone.
  const auto again = anode_test::run_anode(base + " --out " + (scratch / "b").string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("written once"), std::string::npos) << again.err;
  EXPECT_EQ(anode_test::slurp_file(file), original);

  // A new method: appended; the old bytes are the new file's prefix, the rows are the same
  // numbers (same inputs) under the new names.
  const auto add = anode_test::run_anode(base + " --set Output/append=true --set Output/method_suffix=_x --out " +
                                         (scratch / "c").string());
  ASSERT_EQ(add.code, 0) << add.err;
  const std::string appended = anode_test::slurp_file(file);
  EXPECT_EQ(appended.substr(0, original.size()), original);
  const dem::io::CsvFile b(file);
  ASSERT_EQ(b.n_rows(), 20u);
  const std::size_t m = b.column("method"), v = b.column("vbd_g_cm3");
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(b.text(10 + k, m), b.text(k, m) + "_x");
    EXPECT_EQ(b.text(10 + k, v), b.text(k, v));
    EXPECT_GT(b.number(k, v), 0.5);  // a packing of coke: between 0.5 and 1.5 g/cm3
    EXPECT_LT(b.number(k, v), 1.5);
  }

  // The same suffix again: refused, nothing changed.
  const auto twice = anode_test::run_anode(base + " --set Output/append=true --set Output/method_suffix=_x --out " +
                                           (scratch / "d").string());
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("already predicted"), std::string::npos) << twice.err;
  EXPECT_EQ(anode_test::slurp_file(file), appended);

  // Appending to a file that does not exist is refused.
  const auto missing = anode_test::run_anode(base + "_none --set Output/append=true --set Output/method_suffix=_y --out " +
                                             (scratch / "e").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_FALSE(fs::exists(file.string() + "_none"));
}

}  // namespace
