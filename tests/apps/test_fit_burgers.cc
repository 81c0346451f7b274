// `anode fit-burgers` as a user meets it: a synthetic sweep with noise is fitted back to the
// parameters that made it; bad sweeps exit with code 2, a message naming the cause, and no
// output directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>
#include <sstream>
#include <string>

#include "models/burgers_fit.h"

#include "../scratch_dir.h"
#include "anode_runner.h"

namespace {

namespace fs = std::filesystem;

// One scratch directory per test process, removed when the program ends (also after a failure).
const fs::path& scratch() {
  static const anode_test::ScratchDir dir("anode_fit_burgers");
  return dir.path();
}

using anode_test::Result;
Result anode(const std::string& args) { return anode_test::run_anode(args); }

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

// Pitch at 150 C, thesis table 8.4.
const models::BurgersParameters pitch150{1231, 721, 24.8, 11.85};

std::string noisy_sweep_csv(double noise, unsigned seed) {
  std::ostringstream csv;
  csv.precision(12);
  csv << "# synthetic\nmaterial,temperature_C,frequency_Hz,G_star_Pa,phase_angle_deg\n";
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  for (const auto& pt : models::synthetic_sweep(pitch150, models::log_spaced(0.06, 60, 16))) {
    const double g1 = pt.storage_modulus * (1 + noise * gauss(rng));
    const double g2 = pt.loss_modulus * (1 + noise * gauss(rng));
    csv << "pitch,150," << pt.frequency << "," << std::hypot(g1, g2) << "," << std::atan2(g2, g1) * 180 / M_PI << "\n";
  }
  return csv.str();
}

TEST(VerificationFitBurgersCommand, RecoversTheParametersOfANoisySyntheticSweep) {
  const fs::path sweep = write("sweep.csv", noisy_sweep_csv(0.02, 3));
  const fs::path out = scratch() / "fit";
  fs::remove_all(out);
  const Result r = anode("fit-burgers --set Sweep/file=" + sweep.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "run.json"));
  ASSERT_TRUE(fs::exists(out / "fit.csv"));
  // burgers_parameters.csv: comments, header, one row of values.
  std::ifstream in(out / "burgers_parameters.csv");
  std::string line, header, row;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') (header.empty() ? header : row) = line;
  ASSERT_FALSE(row.empty());
  std::istringstream cells(row);
  std::string cell;
  std::vector<std::string> v;
  while (std::getline(cells, cell, ',')) v.push_back(cell);
  ASSERT_EQ(v.size(), 13u) << header;
  EXPECT_EQ(v[0], "pitch");
  EXPECT_DOUBLE_EQ(std::stod(v[1]), 150);
  const double truth[4] = {pitch150.maxwell_stiffness, pitch150.maxwell_viscosity, pitch150.kelvin_stiffness,
                           pitch150.kelvin_viscosity};
  for (int k = 0; k < 4; ++k) {
    const double fitted = std::stod(v[2 + k]), sigma = std::stod(v[6 + k]);
    EXPECT_GT(sigma, 0);
    EXPECT_LT(std::abs(fitted - truth[k]), 4 * sigma) << header << "\n" << row;
    EXPECT_NEAR(fitted / truth[k], 1, 0.15) << k;
  }
}

void expect_refused(const std::string& what, const fs::path& sweep, const std::string& message,
                    const std::string& extra = "") {
  const fs::path out = scratch() / ("refused_" + what);
  fs::remove_all(out);
  const Result r = anode("fit-burgers --set Sweep/file=" + sweep.string() + " " + extra + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << what << ": " << r.err;
  EXPECT_FALSE(fs::exists(out)) << what << ": output written on error";
}

TEST(UnitFitBurgersCommand, BadSweepsExitWithCode2AndWriteNothing) {
  // Reader-level bad input (missing columns, negative moduli, the reference tables) is tested
  // in models_tests (UnitSweepCsv); here the command's contract: code 2, message, no output.
  expect_refused("single_frequency",
                 write("s.csv", "frequency_Hz,G_storage_Pa,G_loss_Pa\n1,10,20\n1,11,21\n1,10.5,20.5\n"),
                 "distinct frequenc");
  expect_refused("not_converged", write("c.csv", noisy_sweep_csv(0.02, 3)), "did not converge",
                 "--set Fit/max_iterations=1");
}

}  // namespace
