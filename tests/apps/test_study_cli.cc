// `anode study` through the command line: a small bed (a few -4+8 grains, shortened phases), then
// its re-analysis from state.h5 (Analysis/reanalyse_state). The same state analysed with the same
// conduction model gives the run's network resistivity again (the analysis is a function of the
// state), a bulk path in series (beta > 0) can only raise it, the overlap radius model sees the
// same contacts (plus those its dashpots pull into tension) with other radii, and a state that is
// not the input's sample, or was made in another cell, is rejected (exit 2, nothing written).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../scratch_dir.h"
#include "anode_runner.h"

namespace {

namespace fs = std::filesystem;

using anode_test::Result;
using anode_test::csv_rows;
Result anode(const std::string& args) { return anode_test::run_anode(args); }

std::string reference_option() {
  const char* env = std::getenv("ANODE_REFERENCE_DIR");
  return std::string(" --set Sample/reference_directory=") + (env ? env : ANODE_REFERENCE_DIR);
}

// A few coarse grains in a narrow tube, phases cut to the minimum, one stress level.
std::string small_bed(std::uint64_t seed) {
  return reference_option() + " --set Sample/recipe=S5 --set Sample/sample_mass_g=0.6 --set Cell/diameter_mm=16" +
         " --set Cell/height_mm=60 --set Feed/feed_time_s=0.02 --set Feed/settle_time_s=0.05" +
         " --set Vibration/duration_s=0 --set Vibration/settle_time_s=0.02 --set Compression/approach_time_s=0.03" +
         " --set \"Compression/stress_levels_MPa=3\" --set Compression/ramp_time_s=0.01" +
         " --set Compression/hold_time_s=0.01 --set Compression/max_hold_time_s=0.02 --set Time/density_scale=4" +
         " --set Conduction/finite_elements=false --set Analysis/plots=false --set Random/seed=" + std::to_string(seed);
}

TEST(VerificationStudy, ReanalysisOfTheSavedStateReproducesTheRunAndSeparatesModelEffects) {
  const anode_test::ScratchDir root("anode_study");  // removed at the end, also after a failure
  const Result run = anode("study --quiet --out " + (root / "run").string() + small_bed(1));
  ASSERT_EQ(run.code, 0) << run.err;
  const auto ran = csv_rows(root / "run" / "summary.csv");
  ASSERT_EQ(ran.size(), 1u);
  const std::string state = " --set Analysis/reanalyse_state=" + (root / "run" / "state.h5").string();
  // The same model on the same state: the same network.
  const Result same = anode("study --quiet --out " + (root / "same").string() + small_bed(1) + state);
  ASSERT_EQ(same.code, 0) << same.err;
  const auto again = csv_rows(root / "same" / "summary.csv");
  ASSERT_EQ(again.size(), 1u);
  // The stress is the run's hold mean at the level (stored in state.h5), not the plunger's last step.
  for (const char* c : {"grain_contacts", "bed_height_mm", "bulk_density_g_cm3", "mean_contact_radius_um",
                        "rho_network_over_rho_coke", "rho_network_two_probe_uohm_m", "stress_MPa", "hold_time_s"})
    EXPECT_NEAR(again[0].at(c) / ran[0].at(c), 1, 1e-5) << c;  // csv written to 6 digits
  EXPECT_EQ(again[0].at("target_reached"), ran[0].at("target_reached"));
  EXPECT_EQ(again[0].at("target_MPa"), 3);
  EXPECT_NE(same.out.find("the saved run's hold at the 3 MPa level"), std::string::npos) << same.out;
  EXPECT_FALSE(fs::exists(root / "same" / "state.h5"));       // a re-analysis writes the analysis only
  EXPECT_TRUE(fs::exists(root / "same" / "network.vtu"));
  // No bulk path: each contact's resistance loses its series term, so the bed conducts better;
  // overlap radii: the same contacts, other radii.
  const Result bare = anode("study --quiet --out " + (root / "bare").string() + small_bed(1) + state +
                            " --set Conduction/bulk_coefficient=0");
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_LT(csv_rows(root / "bare" / "summary.csv")[0].at("rho_network_two_probe_uohm_m"),
            ran[0].at("rho_network_two_probe_uohm_m"));
  const Result overlap = anode("study --quiet --out " + (root / "overlap").string() + small_bed(1) + state +
                               " --set Conduction/contact_radius_model=overlap");
  ASSERT_EQ(overlap.code, 0) << overlap.err;
  const auto ov = csv_rows(root / "overlap" / "summary.csv");
  // Every Hertz contact has a positive overlap; a touching pair pulled into tension by its
  // dashpot has none of the force but keeps its overlap, so it conducts in the overlap model only.
  EXPECT_GE(ov[0].at("grain_contacts"), ran[0].at("grain_contacts"));
  EXPECT_LE(ov[0].at("grain_contacts"), 1.05 * ran[0].at("grain_contacts"));
  EXPECT_NE(ov[0].at("mean_contact_radius_um"), ran[0].at("mean_contact_radius_um"));
  // Another seed is another sample: rejected before anything is written; so is a missing file.
  for (const std::string& bad : {small_bed(2) + state, small_bed(1) + " --set Analysis/reanalyse_state=" +
                                                          (root / "none.h5").string()}) {
    const Result r = anode("study --quiet --out " + (root / "bad").string() + bad);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("reanalyse_state"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(root / "bad"));
  }
  // The state stores the plunger's displacement, not the cell: in another cell the plunger would
  // be elsewhere (pushed into the bed or lifted off it). Another Cell, stress scale or last level
  // is refused, naming the entry and both values, before anything is written.
  const std::pair<std::string, std::vector<std::string>> other_runs[] = {
      {" --set Cell/height_mm=70", {"Cell/height_mm = 60;", "Cell/height_mm = 70 "}},
      {" --set Cell/height_mm=60.5", {"Cell/height_mm = 60;", "Cell/height_mm = 60.5 "}},
      {" --set Cell/diameter_mm=17", {"Cell/diameter_mm = 16;", "Cell/diameter_mm = 17 "}},
      {" --set Compression/stress_scale=100", {"Compression/stress_scale = 300;", "stress_scale = 100 "}},
      {" --set Compression/stress_levels_MPa=2", {"stress_levels_MPa = 3;", "stress_levels_MPa = 2 "}}};
  for (const auto& [set, names] : other_runs) {
    const Result r = anode("study --quiet --out " + (root / "moved").string() + small_bed(1) + state + set);
    EXPECT_EQ(r.code, 2) << set << ": " << r.err;
    for (const auto& name : names) EXPECT_NE(r.err.find(name), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(root / "moved")) << set;
  }
  // A state written before the study stored its cell: a warning, and the cell is the input's.
  // The same cell reproduces the network; a cell 10 mm taller leaves the plunger 10 mm above the
  // bed, more than a -4+8 grain (sieve opening 4.76 mm) is long, so no path of touching grains
  // joins the electrodes: the analysis says so and writes nothing.
  const fs::path old = root / "old_state.h5";
  fs::copy_file(root / "run" / "state.h5", old);
  {
    const hid_t file = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    EXPECT_GE(H5Ldelete(file, "study", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  const std::string old_state = " --set Analysis/reanalyse_state=" + old.string();
  const Result legacy = anode("study --quiet --out " + (root / "legacy").string() + small_bed(1) + old_state);
  ASSERT_EQ(legacy.code, 0) << legacy.err;
  EXPECT_NE(legacy.err.find("does not record the cell"), std::string::npos) << legacy.err;
  EXPECT_NE(legacy.out.find("plunger at save time"), std::string::npos) << legacy.out;
  EXPECT_NEAR(csv_rows(root / "legacy" / "summary.csv")[0].at("rho_network_over_rho_coke") /
                  ran[0].at("rho_network_over_rho_coke"), 1, 1e-5);
  const Result open = anode("study --quiet --out " + (root / "open").string() + small_bed(1) + old_state +
                            " --set Cell/height_mm=70");
  EXPECT_EQ(open.code, 2) << open.err;
  EXPECT_NE(open.err.find("no percolating path"), std::string::npos) << open.err;
  EXPECT_FALSE(fs::exists(root / "open"));
}

// --quiet silences progress only: a level that is not reached is still reported. The tolerance
// (the smallest allowed, 1e-4) is not met within the 20 ms hold, so summary.csv marks the level
// not reached; stderr then holds the warning, with the window mean that summary.csv records, and
// nothing else (no per-level or progress lines).
TEST(UnitStudy, QuietKeepsTheTargetNotReachedWarning) {
  const anode_test::ScratchDir root("anode_study_quiet");
  const Result run = anode("study --quiet --out " + (root / "run").string() + small_bed(1) +
                           " --set Compression/stress_tolerance=0.0001");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto rows = csv_rows(root / "run" / "summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].at("target_reached"), 0);
  const std::string warning = "study: warning: 3 MPa not reached within 0.02 s of hold (window mean ";
  const std::size_t at = run.err.find(warning);
  ASSERT_NE(at, std::string::npos) << run.err;
  EXPECT_NEAR(std::atof(run.err.c_str() + at + warning.size()) / rows[0].at("stress_MPa"), 1, 1e-5) << run.err;
  std::stringstream lines(run.err);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("study: warning: ", 0), 0u) << "not a warning: " << line;
}

}  // namespace
