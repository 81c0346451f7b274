// Reading frequency sweeps: every malformed file is refused with its line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dem/core/error.h"
#include "models/sweep_csv.h"

#include "../scratch_dir.h"

namespace {

namespace fs = std::filesystem;

// The files go to one scratch directory per test process, removed when the program ends (also
// after a failure).
fs::path write(const std::string& name, const std::string& text) {
  static const anode_test::ScratchDir dir("anode_sweep_csv");
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string refusal(const fs::path& file, const models::SweepFilter& filter = {}) {
  try {
    models::read_sweep_csv(file, filter);
  } catch (const dem::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(UnitSweepCsv, ReadsCartesianAndPolarColumns) {
  const auto rows = models::read_sweep_csv(write("ok.csv",
                                                 "# comment\nfrequency_Hz,G_storage_Pa,G_loss_Pa,G_star_Pa,phase_angle_deg,temperature_C\n"
                                                 "1,3,4,,,150\n2,,,10,30,150\n"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 3);
  EXPECT_DOUBLE_EQ(rows[0].point.storage_modulus, 3);
  EXPECT_NEAR(rows[1].point.storage_modulus, 10 * std::sqrt(3.0) / 2, 1e-12);  // |G*| cos 30 deg
  EXPECT_NEAR(rows[1].point.loss_modulus, 5, 1e-12);
  EXPECT_DOUBLE_EQ(rows[1].temperature, 150);
}

TEST(UnitSweepCsv, BadFilesNameLineAndColumn) {
  const std::string missing = refusal(write("m.csv", "frequency_Hz,G_star_Pa\n1,10\n"));
  EXPECT_NE(missing.find("m.csv:1: missing columns"), std::string::npos) << missing;
  EXPECT_NE(missing.find("phase_angle_deg"), std::string::npos) << missing;
  const std::string negative = refusal(write("n.csv", "frequency_Hz,G_storage_Pa,G_loss_Pa\n1,3,4\n2,-3,4\n"));
  EXPECT_NE(negative.find("n.csv:3: G_storage_Pa = -3 Pa: moduli must be > 0"), std::string::npos) << negative;
  const std::string text = refusal(write("t.csv", "frequency_Hz,G_storage_Pa,G_loss_Pa\n1,3,abc\n"));
  EXPECT_NE(text.find("t.csv:2: column 'G_loss_Pa': 'abc' is not a finite number"), std::string::npos) << text;
  const std::string phase = refusal(write("p.csv", "frequency_Hz,G_star_Pa,phase_angle_deg\n1,3,95\n"));
  EXPECT_NE(phase.find("p.csv:2: phase_angle_deg = 95"), std::string::npos) << phase;
  const std::string two_t = refusal(write("T.csv", "frequency_Hz,G_storage_Pa,G_loss_Pa,temperature_C\n1,3,4,140\n2,3,4,150\n"));
  EXPECT_NE(two_t.find("2 temperatures"), std::string::npos) << two_t;
  models::SweepFilter only150;
  only150.temperature = 150;
  EXPECT_EQ(models::read_sweep_csv(write("T2.csv", "frequency_Hz,G_storage_Pa,G_loss_Pa,temperature_C\n1,3,4,140\n2,3,4,150\n"),
                                   only150).size(), 1u);
  EXPECT_NE(refusal("/nonexistent/sweep.csv").find("cannot open"), std::string::npos);
}

TEST(UnitSweepCsv, ReferenceTablesAreNotSweeps) {
  // dsr_points.csv: three single points of different materials; the pitch row has |G*| but
  // no phase angle. burgers_parameters.csv: parameters, no frequencies.
  const fs::path ref = ANODE_REFERENCE_DIR;
  models::SweepFilter pitch;
  pitch.material = "pitch";
  EXPECT_NE(refusal(ref / "dsr_points.csv", pitch).find("dsr_points.csv:3: f = 60 Hz has neither"), std::string::npos);
  models::SweepFilter binder;
  binder.material = "binder_matrix";
  const auto rows = models::read_sweep_csv(ref / "dsr_points.csv", binder);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_THROW(models::validate_sweep(models::points(rows)), dem::InputError);  // one frequency
  EXPECT_NE(refusal(ref / "burgers_parameters.csv").find("missing column 'frequency_Hz'"), std::string::npos);
}

}  // namespace
