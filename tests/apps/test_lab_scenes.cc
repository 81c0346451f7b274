// The dry-packing laboratory scenes through the command line: a small VBD run (the mass of the
// generated sample closes within 1 %, VBD = mass / (area x height) as defined, a physical
// porosity, readable bed fields) and bad sample input rejected before anything is written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <cstdlib>
#include <utility>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "anode_runner.h"
#include "calibrate/inversion.h"
#include "dem/core/error.h"

namespace {

namespace fs = std::filesystem;

// One scratch directory per test process, removed when the program ends (also after a failure).
const fs::path& scratch() {
  static const anode_test::ScratchDir dir("anode_lab");
  return dir.path();
}

using anode_test::Result;
using anode_test::csv_rows;
Result anode(const std::string& args) { return anode_test::run_anode(args); }

// The one data row of a CSV with '#' comments, by column name.
std::map<std::string, double> csv_row(const fs::path& p) {
  const auto rows = csv_rows(p);
  return rows.empty() ? std::map<std::string, double>{} : rows.front();
}

// A VTK unstructured grid read back from a .vtu file (kept alive by the returned reader).
vtkSmartPointer<vtkXMLUnstructuredGridReader> read_vtu(const fs::path& p) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(p.c_str());
  reader->Update();
  return reader;
}

/// The first number after "key": in a run directory's run.json (-1e300 and a failure if absent).
double run_json_number(const fs::path& dir, const std::string& key) {
  const std::string json = anode_test::slurp_file(dir / "run.json");
  const auto at = json.find("\"" + key + "\": ");
  EXPECT_NE(at, std::string::npos) << key << " in " << (dir / "run.json");
  return at == std::string::npos ? -1e300 : std::atof(json.c_str() + at + key.size() + 4);
}

std::string reference_option() {
  const char* env = std::getenv("ANODE_REFERENCE_DIR");
  return std::string(" --set Sample/reference_directory=") + (env ? env : ANODE_REFERENCE_DIR);
}

TEST(VerificationLabScenes, SmallVbdRunClosesMassAndMeasuresTheBed) {
  const fs::path out = scratch() / "vbd_small";
  fs::remove_all(out);
  const Result r = anode("vbd --quiet --out " + out.string() + reference_option() +
                         " --set Sample/fraction=-4+8 --set Sample/sample_mass_g=1"
                         " --set Feed/feed_time_s=0.05 --set Feed/settle_time_s=0.1"
                         " --set Vibration/duration_s=0.05 --set Vibration/settle_time_s=0.05"
                         " --set Feed/release_height_mm=15 --set Feed/slot_height_mm=10");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(anode_test::slurp_file(out / "run.json").find("\"status\": \"complete\""), std::string::npos);
  auto summary = csv_row(out / "summary.csv");
  EXPECT_NEAR(summary["sample_mass_g"], 1.0, 0.01);  // mass closure of the population, all in the cylinder
  const double area_cm2 = 3.14159265358979 * 1.85 * 1.85;
  EXPECT_NEAR(summary["vbd_g_cm3"], summary["sample_mass_g"] / (area_cm2 * 0.1 * summary["bed_height_mm"]), 1e-6);
  EXPECT_LE(summary["bed_height_mm"], summary["max_height_mm"]);
  // The default top plane is the mean of the height map; the p10 and min planes lie below the
  // envelope, ordered, and each VBD column is the mass over its own plane.
  EXPECT_EQ(summary["bed_height_mm"], summary["bed_height_mean_mm"]);
  EXPECT_LE(summary["bed_height_min_mm"], summary["bed_height_p10_mm"]);
  EXPECT_LE(summary["bed_height_p10_mm"], summary["max_height_mm"]);
  for (const std::string plane : {"mean", "p10", "min"})
    EXPECT_NEAR(summary["vbd_" + plane + "_plane_g_cm3"],
                summary["sample_mass_g"] / (area_cm2 * 0.1 * summary["bed_height_" + plane + "_mm"]), 1e-6)
        << plane;
  EXPECT_GT(summary["interparticle_porosity"], 0.2);  // a poured bed of grains, not a solid
  EXPECT_LT(summary["interparticle_porosity"], 0.9);
  const auto reader = read_vtu(out / "bed.vtu");
  vtkUnstructuredGrid* grid = reader->GetOutput();
  EXPECT_EQ(grid->GetNumberOfPoints(), vtkIdType(summary["spheres"]));
  for (const char* name : {"class", "body_coordination", "layer_solid_fraction", "wall_contacts"})
    EXPECT_NE(grid->GetPointData()->GetArray(name), nullptr) << name;
  fs::remove_all(out);
}

// The lab feeds the vibrating cylinder (ASTM D4292): Vibration/start = with_feed shakes the table
// from the first release on, and Feed/grains_per_release trickles the rain feed. Table kinematics
// z(t) = A sin(2 pi f t) from t = 0: during the feed the floor reaches +-A (a history row every
// 1 ms is 0.06 cycle at 60 Hz, so over 3 cycles and more the rows fall on every 0.02 cycle of the
// phase, and the sampled peak lies within 1 - cos(2 pi 0.01) = 0.2 % of A), the vibration stops at a whole
// number of cycles counted from t = 0 (the floor back at rest to within A pi f dt: the step that
// ends it is the one nearest the cycle's end; after the feed, where the start too is the step
// nearest the planned time, within A 2 pi f dt), at least duration_s after
// the settling; the trickle makes ceil(grains / 3) releases and the mass still closes. The
// default (after_feed) keeps the floor still until the feed has settled.
TEST(VerificationLabScenes, VbdVibratingFeedShakesTheTableFromTheStartAndStopsAtAWholeCycle) {
  const double amplitude_mm = 0.2, f = 60;
  for (const bool with_feed : {true, false}) {
    const fs::path out = scratch() / (with_feed ? "vbd_with_feed" : "vbd_after_feed");
    fs::remove_all(out);
    const Result r = anode("vbd --quiet --out " + out.string() + reference_option() +
                           " --set Sample/fraction=-4+8 --set Sample/sample_mass_g=1"
                           " --set Feed/feed_time_s=0.1 --set Feed/settle_time_s=0.05 --set Feed/grains_per_release=3"
                           " --set Vibration/duration_s=0.05 --set Vibration/settle_time_s=0.02"
                           " --set Feed/release_height_mm=15 --set Feed/slot_height_mm=10"
                           " --set Analysis/history_interval_s=0.001" +
                           std::string(with_feed ? " --set Vibration/start=with_feed" : ""));
    ASSERT_EQ(r.code, 0) << r.err;
    auto summary = csv_row(out / "summary.csv");
    EXPECT_NEAR(summary["sample_mass_g"], 1.0, 0.01);
    const double grains = summary["grains"];
    ASSERT_GE(grains, 4);
    EXPECT_EQ(run_json_number(out, "feed_releases"), std::ceil(grains / 3));
    const double dt = run_json_number(out, "time_step_s");
    double peak_feed = 0, end_settle = 0, last_vibrating = 0;
    const auto rows = csv_rows(out / "history.csv");
    for (const auto& h : rows) {
      const double z = std::abs(h.at("floor_displacement_mm"));
      if (h.at("phase") == 0) peak_feed = std::max(peak_feed, z);
      if (h.at("phase") == 1) end_settle = h.at("time_s");
      if (h.at("phase") == 3) {  // at rest to within the step nearest the cycle's end (see above)
        EXPECT_LE(z, amplitude_mm * (with_feed ? 1 : 2) * M_PI * f * dt * 1.0001)
            << "settling after the vibration at t = " << h.at("time_s");
      }
      if (h.at("phase") == 2) last_vibrating = h.at("time_s");
    }
    const double cycles = run_json_number(out, "vibration_cycles");
    EXPECT_EQ(cycles, std::round(cycles));
    if (with_feed) {
      EXPECT_NEAR(peak_feed, amplitude_mm, 0.003 * amplitude_mm);
      EXPECT_GE(cycles / f, end_settle + 0.05 - 1e-3);  // duration_s after the settling (to a row)
      EXPECT_LE(cycles / f, end_settle + 0.05 + 1 / f + 1e-3);
      EXPECT_LE(last_vibrating, cycles / f + 1e-9);
    } else {
      EXPECT_EQ(peak_feed, 0);
      EXPECT_EQ(cycles, std::round(0.05 * f));
    }
    std::cout << "vbd, vibration " << (with_feed ? "with" : "after") << " the feed: " << grains << " grains in "
              << run_json_number(out, "feed_releases") << " releases, floor peak during the feed " << peak_feed
              << " mm, " << cycles << " cycles, settling ended at " << end_settle << " s\n";
    fs::remove_all(out);
  }
}

// anode repose with the rain feed: the whole sample goes into the funnel in one free-space
// release (the layer lattice of session 2 admitted 41 of 274 coke grains), and every grain
// passes through the outlet: at the end all spheres lie between the floor and the outlet
// height and none is left in the funnel.
TEST(VerificationLabScenes, ReposeRainFeedPassesEveryGrainThroughTheFunnel) {
  const fs::path out = scratch() / "repose_small";
  fs::remove_all(out);
  const Result r = anode("repose --quiet --out " + out.string() + reference_option() +
                         " --set Sample/sample_mass_g=0.3 --set Funnel/run_time_s=0.5"
                         " --set Shapes/spheres_per_clump=4");
  ASSERT_EQ(r.code, 0) << r.err;
  auto summary = csv_row(out / "summary.csv");
  const double population = run_json_number(out, "grains");
  EXPECT_GE(population, 3);
  EXPECT_EQ(summary["grains"], population);  // every grain of the sample was fed
  EXPECT_EQ(summary["spheres_left_in_funnel"], 0);
  EXPECT_NE(anode_test::slurp_file(out / "run.json").find("\"funnel_jammed\": false"), std::string::npos);
  const auto reader = read_vtu(out / "spheres.vtu");
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_GT(grid->GetNumberOfPoints(), 0);
  for (vtkIdType k = 0; k < grid->GetNumberOfPoints(); ++k) {
    const double z = grid->GetPoint(k)[2];
    EXPECT_GT(z, 0.0) << "sphere " << k << " below the floor";
    EXPECT_LT(z, 0.030) << "sphere " << k << " above the 30 mm outlet";
  }
  fs::remove_all(out);
}

// anode repose with a gate under the outlet (Funnel/gate_open_time_s): 24 grains (4-sphere
// clumps) are fed and held in the funnel, so no sphere reaches below the gate before it opens
// (the lowest sphere bottom while closed is the gate height, less a contact overlap < 0.25 mm;
// a grain through the outlet would be a grain diameter, > 3 mm, lower); after it slides away
// the sample drains (none left in the funnel, all spheres between the floor and the outlet).
// Opened before the feed is done, the run stops with a simulation error (exit code 3). A refit of
// the finished run (Fit/only_from) reproduces its fits, from spheres.vtu and from profile.csv.
TEST(VerificationLabScenes, ReposeGateHoldsTheSampleUntilItOpens) {
  const fs::path out = scratch() / "repose_gate";
  fs::remove_all(out);
  const std::string scene = " --set Sample/sample_mass_g=1.0 --set Shapes/spheres_per_clump=4"
                            " --set Funnel/slot_height_mm=15 --set Funnel/run_time_s=0.2"
                            " --set Funnel/gate_speed_m_s=1";
  const Result r = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                         " --set Funnel/gate_open_time_s=0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto number = [&](const std::string& key) { return run_json_number(out, key); };
  const double gate_mm = number("height_mm");
  EXPECT_LT(gate_mm, 30.0);  // just under the 30 mm outlet
  EXPECT_GT(gate_mm, 29.0);
  EXPECT_GT(number("lowest_sphere_bottom_while_closed_mm"), gate_mm - 0.25);
  EXPECT_LT(number("rms_speed_at_open_m_s"), 0.05);
  EXPECT_GT(number("gate_cleared_time_s"), 0.3);
  auto summary = csv_row(out / "summary.csv");
  EXPECT_GE(summary["grains"], 20);
  EXPECT_EQ(summary["spheres_left_in_funnel"], 0);
  const auto reader = read_vtu(out / "spheres.vtu");
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_GE(grid->GetNumberOfPoints(), vtkIdType(summary["grains"]));
  for (vtkIdType k = 0; k < grid->GetNumberOfPoints(); ++k) {
    EXPECT_GT(grid->GetPoint(k)[2], 0.0) << "sphere " << k;
    EXPECT_LT(grid->GetPoint(k)[2], 0.030) << "sphere " << k << " above the outlet";
  }
  // Fit/only_from: the refit of the run's profile.csv, without simulating, gives the same fits.
  const fs::path again = scratch() / "repose_gate_refit";
  fs::remove_all(again);
  const Result refit = anode("repose --quiet --out " + again.string() + reference_option() + scene +
                             " --set Fit/only_from=" + out.string());
  ASSERT_EQ(refit.code, 0) << refit.err;
  auto refitted = csv_row(again / "summary.csv");
  for (const char* column : {"angle_of_repose_deg", "lab_angle_deg", "window_angle_deg", "grains"})
    EXPECT_NEAR(refitted[column], summary[column], 1e-9) << column;  // from spheres.vtu: the same spheres
  EXPECT_FALSE(fs::exists(again / "spheres.vtu"));
  fs::remove_all(again);
  // Without spheres.vtu the refit reads profile.csv (10 digits), with the same fits.
  fs::remove(out / "spheres.vtu");
  const Result from_profile = anode("repose --quiet --out " + again.string() + reference_option() + scene +
                                    " --set Fit/only_from=" + out.string());
  ASSERT_EQ(from_profile.code, 0) << from_profile.err;
  EXPECT_NE(from_profile.out.find("profile.csv"), std::string::npos) << from_profile.out;
  refitted = csv_row(again / "summary.csv");
  for (const char* column : {"angle_of_repose_deg", "lab_angle_deg", "window_angle_deg"})
    EXPECT_NEAR(refitted[column], summary[column], 1e-6) << column;
  fs::remove_all(again);
  fs::remove_all(out);
  // The gate opening before the sample is fed and settled: refused.
  const Result early = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                             " --set Funnel/gate_open_time_s=0.01");
  EXPECT_EQ(early.code, 3) << early.err;
  EXPECT_NE(early.err.find("gate_open_time_s"), std::string::npos) << early.err;
  fs::remove_all(out);
}

// A funnel whose orifice is barely wider than one grain jams: an arch of 4-sphere clumps over a
// 7 mm outlet (1.1 largest grains) holds most of a 1 g sample. The jam watch sees the spheres above
// the outlet stop draining and come to rest, and stops the run after jam_time (0.2 s) of it, long
// before the set run time: exit 3, the reason in run.json ("failed", funnel_jam) with the heap as it
// stood, and the spheres it reports above the outlet are those the fit leaves out as still in the
// funnel.
TEST(VerificationLabScenes, ReposeFunnelJamIsDetectedAndStopsTheRun) {
  const fs::path out = scratch() / "repose_jam";
  fs::remove_all(out);
  const Result r = anode("repose --quiet --out " + out.string() + reference_option() +
                         " --set Sample/sample_mass_g=1.0 --set Shapes/spheres_per_clump=4"
                         " --set Funnel/slot_height_mm=15 --set Funnel/orifice_diameter_mm=7"
                         " --set Funnel/run_time_s=2.0");
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("the funnel jammed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Funnel/orifice_diameter_mm"), std::string::npos) << r.err;
  const std::string record = anode_test::slurp_file(out / "run.json");
  EXPECT_NE(record.find("\"status\": \"failed\""), std::string::npos);
  EXPECT_NE(record.find("\"funnel_jammed\": true"), std::string::npos);
  const auto number = [&](const std::string& key) { return run_json_number(out, key); };
  EXPECT_NEAR(number("stopped_at_s") - number("stalled_since_s"), 0.2, 0.011);  // jam_time, checked every 0.01 s
  EXPECT_LT(number("stopped_at_s"), 1.0);  // well before the 2 s run time
  EXPECT_LT(number("rms_speed_m_s"), 0.01);
  EXPECT_NEAR(number("orifice_in_largest_grains"), 1.1, 0.3);
  auto summary = csv_row(out / "summary.csv");
  EXPECT_GT(summary["spheres_left_in_funnel"], 0.5 * 4 * summary["grains"]);
  EXPECT_EQ(number("spheres_above_outlet"), summary["spheres_left_in_funnel"]);
  EXPECT_TRUE(fs::exists(out / "spheres.vtu"));
  fs::remove_all(out);
}

// Funnel/grains_per_release: the sample is rained in batches of at most that many grains, the
// releases spread over feed_time_s (a release may wait for the slot to clear, never start early),
// and every grain still reaches the floor.
TEST(VerificationLabScenes, ReposeTrickleReleasesBatchesOverTheFeedTime) {
  const fs::path out = scratch() / "repose_trickle";
  fs::remove_all(out);
  const Result r = anode("repose --quiet --out " + out.string() + reference_option() +
                         " --set Sample/sample_mass_g=1.0 --set Shapes/spheres_per_clump=4"
                         " --set Funnel/slot_height_mm=15 --set Funnel/grains_per_release=5"
                         " --set Funnel/feed_time_s=0.2 --set Funnel/run_time_s=0.25");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto number = [&](const std::string& key) { return run_json_number(out, key); };
  auto summary = csv_row(out / "summary.csv");
  const double grains = summary["grains"];
  ASSERT_GE(grains, 20);
  EXPECT_EQ(number("grains_fed"), grains);
  EXPECT_EQ(number("releases"), std::ceil(grains / 5));
  EXPECT_LE(number("largest_release_grains"), 5);
  EXPECT_GE(number("last_release_time_s"), 0.2 - 1e-6);  // never earlier than the schedule
  EXPECT_LT(number("last_release_time_s"), 0.3);         // a wait for the slot, not a stall
  EXPECT_EQ(summary["spheres_left_in_funnel"], 0);
  fs::remove_all(out);
}

// Heap/method = lifted_cylinder: the column is released only once settled, the cylinder rises
// at its set speed until its rim is above every grain, and the grains then lie on the floor,
// spread beyond the cylinder's footprint and no higher than the settled column was.
TEST(VerificationLabScenes, ReposeLiftedCylinderReleasesTheSettledColumn) {
  const fs::path out = scratch() / "repose_lift";
  fs::remove_all(out);
  const std::string scene = " --set Sample/sample_mass_g=1.0 --set Shapes/spheres_per_clump=4"
                            " --set Heap/method=lifted_cylinder --set Cylinder/diameter_mm=20"
                            " --set Cylinder/height_mm=40 --set Cylinder/lift_speed_mm_s=100"
                            " --set Funnel/run_time_s=0.2";
  const Result r = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                         " --set Cylinder/lift_time_s=0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto number = [&](const std::string& key) { return run_json_number(out, key); };
  EXPECT_LT(number("rms_speed_at_lift_m_s"), 0.05);
  const double column_top = 1e-3 * number("column_top_mm"), cleared = number("cylinder_cleared_time_s");
  EXPECT_GT(column_top, 0.004);  // a column of 24 grains of about 3.6 mm in a 20 mm cylinder
  // Cleared once the rim (lifted by v (t - t_lift)) is above the grains: at least the column top.
  EXPECT_GE(0.1 * (cleared - 0.3), column_top);
  EXPECT_LT(0.1 * (cleared - 0.3), 0.040);  // and before it had lifted its own height
  auto summary = csv_row(out / "summary.csv");
  EXPECT_GE(summary["grains"], 20);
  const auto reader = read_vtu(out / "spheres.vtu");
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_GE(grid->GetNumberOfPoints(), vtkIdType(4 * summary["grains"]));
  double r_max = 0;
  for (vtkIdType k = 0; k < grid->GetNumberOfPoints(); ++k) {
    const double* x = grid->GetPoint(k);
    EXPECT_GT(x[2], 0.0) << "sphere " << k;
    EXPECT_LT(x[2], column_top) << "sphere " << k << " above the settled column";
    r_max = std::max(r_max, std::hypot(x[0], x[1]));
  }
  EXPECT_GT(r_max, 0.010) << "the column did not spread beyond the cylinder";
  // The column as it stood at the lift (the start of a peer code's rerun): every sphere inside
  // the cylinder (within a contact overlap) and under the recorded column top, and the bodies
  // carry the sample's mass.
  {
    const auto col = read_vtu(out / "column_spheres.vtu");
    vtkUnstructuredGrid* g = col->GetOutput();
    vtkDataArray* radius = g->GetPointData()->GetArray("radius");
    ASSERT_NE(radius, nullptr);
    ASSERT_EQ(g->GetNumberOfPoints(), grid->GetNumberOfPoints());
    for (vtkIdType k = 0; k < g->GetNumberOfPoints(); ++k) {
      const double* x = g->GetPoint(k);
      const double rk = radius->GetTuple1(k);
      EXPECT_LT(std::hypot(x[0], x[1]) + rk, 0.010 + 0.1 * rk) << "column sphere " << k << " outside the cylinder";
      EXPECT_LT(x[2] + rk, column_top + 1e-9) << "column sphere " << k << " above the column top";
    }
    const auto bodies = read_vtu(out / "column_clumps.vtu");
    vtkDataArray* mass = bodies->GetOutput()->GetPointData()->GetArray("mass");
    ASSERT_NE(mass, nullptr);
    ASSERT_NE(bodies->GetOutput()->GetPointData()->GetArray("principal_inertia"), nullptr);
    double total = 0;
    for (vtkIdType k = 0; k < mass->GetNumberOfTuples(); ++k) total += mass->GetTuple1(k);
    EXPECT_NEAR(total, 1.0e-3, 0.01e-3) << "the bodies of the column do not carry the 1 g sample";
    EXPECT_TRUE(fs::exists(out / "column.json"));
  }
  // The heap's state at the reading: warned about (and recorded) exactly when it still moves.
  const auto warned = [](const Result& run) { return run.err.find("still moving") != std::string::npos; };
  const auto recorded_at_rest = [&] {
    return anode_test::slurp_file(out / "run.json").find("\"heap_at_rest\": true") != std::string::npos;
  };
  const double moving_grains = number("grains_moving_at_end");
  const bool moving = moving_grains > 2 && moving_grains > 0.05 * summary["grains"];
  EXPECT_EQ(warned(r), moving) << r.err;
  EXPECT_EQ(recorded_at_rest(), !moving);
  fs::remove_all(out);
  // Read as soon as a fast rim (1 m/s) has cleared the grains (run_time_s 0), the released column is
  // still flowing: a warning, not an error.
  const Result flowing = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                               " --set Cylinder/lift_time_s=0.3 --set Cylinder/lift_speed_mm_s=1000"
                               " --set Funnel/run_time_s=0");
  ASSERT_EQ(flowing.code, 0) << flowing.err;
  EXPECT_GT(number("grains_moving_at_end"), std::max(2.0, 0.05 * csv_row(out / "summary.csv")["grains"]));
  EXPECT_TRUE(warned(flowing)) << flowing.err;
  EXPECT_FALSE(recorded_at_rest());
  fs::remove_all(out);
  // Lifting before the column has settled is refused; the funnel's gate does not apply.
  const Result early = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                             " --set Cylinder/lift_time_s=0.01");
  EXPECT_EQ(early.code, 3) << early.err;
  EXPECT_NE(early.err.find("lift_time_s"), std::string::npos) << early.err;
  fs::remove_all(out);
  const Result gate = anode("repose --quiet --out " + out.string() + reference_option() + scene +
                            " --set Funnel/gate_open_time_s=0.5");
  EXPECT_EQ(gate.code, 2) << gate.err;
  EXPECT_FALSE(fs::exists(out));
}

// anode tilt with a grain that can only slide: a flat clump of four equal spheres in a 2 x 2
// square (radius r, centres at (+-r, +-r, 0)) lies on the plate on its four spheres; its centre is
// r above the plate and at least r from every edge of its support square, so it tips only at
// tan(theta) >= 1, and it cannot roll. On a plate turning at omega it slips where
// tan(theta0) = mu_w; the scene then counts the slip once the grain has moved d = slip_distance
// relative to the plate. In the plate frame, t after theta0, the grain accelerates down the slope
// at a = g (sin theta - mu cos theta) = g sqrt(1 + mu^2) sin(omega t) (exact for Coulomb sliding),
// ~ g c omega t with c = cos theta0 + mu sin theta0 = sqrt(1 + mu^2), so it has moved
// g c omega t^3 / 6 and the measured angle is theta0 + omega t*, t* = (6 d / (g c omega))^(1/3)
// (the next term of the series, s = g c (omega t - sin omega t) / omega^2, changes t* by a factor
// 1 + (omega t*)^2 / 60: < 2e-4 here). The elastic creep of the tangential springs before the
// slip, m g sin(theta) / k_t ~ 1e-8 m, is 1e-5 of d.
namespace flat_clump {

// The shape library folder <root>/-4+8/clumps.csv with the one flat 2 x 2 clump, or (sphere =
// true) with a clump of one sphere.
fs::path write_library(const fs::path& root, bool sphere = false) {
  const fs::path folder = root / "-4+8";
  fs::create_directories(folder);
  std::ofstream csv(folder / "clumps.csv");
  csv << "shape,name,sphere,x_m,y_m,z_m,radius_m\n";
  const double r = 0.5e-3;
  if (sphere) {
    csv << "0,ball,0,0,0,0," << r << '\n';
    return root;
  }
  int k = 0;
  for (const double x : {-r, r})
    for (const double y : {-r, r}) csv << "0,flat4,"<< k++ << ',' << x << ',' << y << ",0," << r << '\n';
  return root;
}

// The tilt options of the tests with this grain (library: write_library's root).
std::string scene(const fs::path& library) {
  return " --set Shapes/library=directory --set Shapes/directory=" + library.string() +
         " --set Sample/fraction=-4+8 --set Sample/sample_mass_g=0.1 --set Plate/side_mm=30"
         " --set Plate/settle_time_s=0.15 --set Plate/tilt_rate_deg_s=60 --set Plate/max_angle_deg=40"
         " --set Time/density_scale=10";
}

// theta0 + omega t* [deg] for friction mu, tilt rate [deg/s], slip distance [m].
double slip_angle_deg(double mu, double rate_deg_s, double slip_distance_m, double g = 9.81) {
  const double omega = rate_deg_s * M_PI / 180, c = std::sqrt(1 + mu * mu);
  const double t = std::cbrt(6 * slip_distance_m / (g * c * omega));
  return (std::atan(mu) + omega * t) * 180 / M_PI;
}

}  // namespace flat_clump

// The tilt scene with that grain: 0.1 g of -4+8 (2 grains) on a 30 mm plate, 0.15 s of
// settling (after 0.1 s, the session-9 value, one grain was still landing 10 deg off its face: it
// fell flat, 0.26 mm on, just after the tilt began, as its recorded rotation showed), 60 deg/s, slip distance 1 mm, masses x 10 (Time/density_scale: sliding on the plate
// does not depend on the mass; the static overlap and the pre-slip creep grow to ~1e-7 m, still
// 1e-4 of d; the time step grows x 3.2). At that rate the lag omega t* is 4.9 deg (mu_w = 0.3)
// and 4.9 deg (0.45), so the measured angle must match theta0 + omega t* and not the bare
// atan(mu_w). Tolerance 0.3 deg: the neglected terms above are < 0.1 deg (centrifugal
// omega^2 x < 0.013 m/s^2 for grains within 12 mm of the axis: tan(theta0) +- 0.0014, +-0.08 deg,
// the sign set by the grain's side of the axis); the plate turns 60 deg/s x dt = 3e-4 deg per
// step; the rest is the onset noise of a settled grain. 0.3 deg is 6 % of the lag: a criterion
// without the lag, or with half or twice its distance (lag x 2^(-1/3), x 2^(1/3): -1.0 / +1.3 deg),
// fails. Printed (session 9): slip 21.65 deg (expected 21.64) for 0.3, 29.09 deg (29.09) for 0.45;
// the last grain 0.10 and 0.13 deg later (with real masses: 21.66 and 29.09 deg).
void check_flat_clump_slip(double mu) {
  const fs::path library = flat_clump::write_library(scratch() / ("flat_clump_library_" + std::to_string(mu)));
  const fs::path out = scratch() / ("tilt_flat_" + std::to_string(mu));
  fs::remove_all(out);
  const Result r = anode("tilt --quiet --out " + out.string() + reference_option() + flat_clump::scene(library) +
                         " --set 'Wall material/friction=" + std::to_string(mu) + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto summary = csv_row(out / "summary.csv");
  const double expected = flat_clump::slip_angle_deg(mu, 60, 1e-3);
  const double bare = std::atan(mu) * 180 / M_PI;
  ASSERT_GE(summary["grains"], 2) << mu;
  EXPECT_NEAR(summary["slip_angle_deg"], expected, 0.3) << "mu_w = " << mu << ", atan(mu_w) = " << bare;
  EXPECT_NEAR(summary["first_slip_deg"], expected, 0.3) << mu;  // every grain alike: it slides
  EXPECT_NEAR(summary["last_slip_deg"], expected, 0.3) << mu;
  EXPECT_GT(summary["slip_angle_deg"] - bare, 4.0) << mu;  // the lag is really there
  // It slid: every grain counts as sliding, so the sliding slip angle is the same.
  EXPECT_EQ(summary["sliding_grains"], summary["grains"]) << mu;
  EXPECT_NEAR(summary["sliding_slip_angle_deg"], expected, 0.3) << mu;
  auto grain = csv_row(out / "grains.csv");
  EXPECT_LT(grain["rotation_at_slip_deg"], 0.1 * grain["sliding_limit_deg"]) << mu;
  fs::remove_all(out);
  fs::remove_all(library);
}

TEST(VerificationLabScenes, TiltFlatClumpSlipsAtTheFrictionAngleWithTheLagAtMu030) { check_flat_clump_slip(0.3); }

// The same scene with a ball (a clump of one sphere): it rolls without slipping from the first
// tilt on (mu_w >= (2/7) tan theta). In the plate frame (downhill s), s'' = (5/7) g sin(omega t),
// and it starts rolling uphill: to turn with the plate its centre, r above the axis plane, would
// need the velocity omega r downhill and the spin omega, and it has neither at t = 0, which in
// the plate frame is rolling uphill at s' = -omega r. So s = (5/7) g omega t^3 / 6 - omega r t, and
// it has moved d at the root t* of s = d: 5.98 deg at 60 deg/s, d = 1 mm, r = 1.72 mm, whatever
// mu_w (without the uphill start: 5.61 deg, which fails the tolerance). Rolling without slipping,
// it has turned by d / r then, twice the sliding limit d / (2 b) (b = r), so the scene must count
// it as rolled, not slid: no sliding grain, sliding slip angle -1. Tolerance 0.3 deg as for the
// flat clump (the centrifugal term, omega^2 x over (5/7) g omega t for grains within 12 mm of the
// axis, moves t* by up to 1.5 %: 0.09 deg).
TEST(VerificationLabScenes, TiltBallRollsAtTheRollingLagAndIsNotCountedAsSliding) {
  const fs::path library = flat_clump::write_library(scratch() / "ball_library", true);
  const fs::path out = scratch() / "tilt_ball";
  fs::remove_all(out);
  const Result r = anode("tilt --quiet --out " + out.string() + reference_option() + flat_clump::scene(library) +
                         " --set 'Wall material/friction=0.45'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto summary = csv_row(out / "summary.csv");
  auto grain = csv_row(out / "grains.csv");
  const double omega = 60 * M_PI / 180, d = 1e-3;
  const double radius = 0.5 * d / (grain["sliding_limit_deg"] * M_PI / 180);  // the scaled ball
  double t = std::cbrt(6 * d / (5.0 / 7.0 * 9.81 * omega));  // Newton from the start at rest
  for (int i = 0; i < 20; ++i) {
    const double s = 5.0 / 7.0 * 9.81 * omega * t * t * t / 6 - omega * radius * t - d;
    t -= s / (5.0 / 7.0 * 9.81 * omega * t * t / 2 - omega * radius);
  }
  const double expected = omega * t * 180 / M_PI;
  ASSERT_GE(summary["grains"], 2);
  EXPECT_NEAR(summary["slip_angle_deg"], expected, 0.3);
  EXPECT_NEAR(summary["last_slip_deg"], expected, 0.3);
  EXPECT_EQ(summary["sliding_grains"], 0);
  EXPECT_EQ(summary["sliding_slip_angle_deg"], -1);
  EXPECT_NEAR(grain["rotation_at_slip_deg"] / (2 * grain["sliding_limit_deg"]), 1.0, 0.02);
  EXPECT_EQ(grain["sliding"], 0);
  std::cout << "ball on the tilting plate (r = " << radius * 1e3 << " mm): slip " << summary["slip_angle_deg"]
            << " deg (expected " << expected
            << "), rotation at slip " << grain["rotation_at_slip_deg"] << " deg (d / r = "
            << 2 * grain["sliding_limit_deg"] << " deg), sliding grains " << summary["sliding_grains"] << '\n';
  fs::remove_all(out);
  fs::remove_all(library);
}
TEST(VerificationLabScenes, TiltFlatClumpSlipsAtTheFrictionAngleWithTheLagAtMu045) { check_flat_clump_slip(0.45); }

// A grain that slides freely on the plate, whatever its shape, slips at theta0 + omega t* of the
// flat clump above (Coulomb friction sums to mu_w N over its contacts). On the coke-10 shapes (the
// default tilt: 0.4 g of -4+8, 20 deg/s, d = 1 mm, mu_w = 0.45: 26.57 deg), seeds 1 and 2, the
// grains that tip or roll knock others, and a knocked grain can be pushed over d while hardly
// turning (session 16: seed 1 had one pushed at 22.6 deg, seed 2 one at 17.4 deg, both counted as
// sliding before). A neighbour can also push a grain through a contact they had from the start:
// seed 15 had grain 11 counted as sliding at 25.47 deg while grain 6, touching it since the start,
// tipped (session 17). So: every grain that counts as sliding slips within 0.3 deg of 26.57 deg,
// and every grain that hardly turned yet slipped outside that band was knocked by another grain
// or touched one at its slip.
TEST(VerificationLabScenes, TiltGrainsKnockedByTheirNeighboursAreNotCountedAsSliding) {
  const fs::path coke10 = fs::path(ANODE_REFERENCE_DIR).parent_path().parent_path() / "meshes" / "coke-10";
  const double expected = flat_clump::slip_angle_deg(0.45, 20, 1e-3);
  for (const int seed : {1, 2, 15}) {
    const fs::path out = scratch() / ("tilt_knock_" + std::to_string(seed));
    fs::remove_all(out);
    const Result r = anode("tilt --quiet --out " + out.string() + reference_option() +
                           " --set Shapes/library=directory --set Shapes/directory=" + coke10.string() +
                           " --set Random/seed=" + std::to_string(seed));
    ASSERT_EQ(r.code, 0) << r.err;
    int sliding = 0, knocked_slow_turners = 0, touching_slow_turners = 0, touching = 0;
    for (const auto& g : csv_rows(out / "grains.csv")) {
      if (g.at("slip_angle_deg") < 0) continue;
      const bool turned_little = g.at("rotation_at_slip_deg") < g.at("sliding_limit_deg");
      const bool off_band = std::abs(g.at("slip_angle_deg") - expected) > 0.3;
      if (g.at("sliding") == 1) {
        ++sliding;
        EXPECT_FALSE(off_band) << "seed " << seed << ", grain " << g.at("grain") << ": slid at "
                               << g.at("slip_angle_deg") << " deg, expected " << expected;
      }
      touching += g.at("touching_a_grain_at_slip") == 1;
      if (turned_little && off_band) {
        const bool knocked = g.at("knocked_before_slip") == 1, touched = g.at("touching_a_grain_at_slip") == 1;
        EXPECT_TRUE(knocked || touched) << "seed " << seed << ", grain " << g.at("grain");
        knocked_slow_turners += knocked;
        touching_slow_turners += touched && !knocked;
      }
    }
    EXPECT_GE(sliding, 2) << "seed " << seed;
    auto summary = csv_row(out / "summary.csv");
    EXPECT_EQ(summary["sliding_grains"], sliding);
    EXPECT_EQ(summary["touching_grains"], touching);
    if (seed == 15) {
      EXPECT_GE(touching_slow_turners, 1);  // the case the touching rule is for
    }
    std::cout << "tilt, coke-10, seed " << seed << ": " << sliding << " sliding grains, "
              << knocked_slow_turners << " knocked and " << touching_slow_turners
              << " touching grain(s) moved over d off the Coulomb angle " << expected << " deg\n";
    fs::remove_all(out);
  }
}

// calibrate/inversion.h: a known increasing function sampled on a grid is inverted within the
// error of linear interpolation of its inverse; a non-monotone sample gets a non-decreasing fit
// that keeps the mean; a target outside the fitted range is not reachable.
TEST(UnitFrictionCalibration, InvertsASampledIncreasingFunctionWithinTheInterpolationError) {
  // f(x) = exp(x) on x = 0, 0.1, ..., 1: the inverse g(y) = ln(y), |g''| = 1 / y^2; linear
  // interpolation between the knots y_k, y_k+1 errs by at most (y_k+1 - y_k)^2 / 8 / y_k^2.
  std::vector<double> x, y;
  for (int k = 10; k >= 0; --k) {  // given in falling order: the fit sorts by x
    x.push_back(0.1 * k);
    y.push_back(std::exp(0.1 * k));
  }
  const anode::IncreasingFit fit = anode::fit_increasing(x, y);
  ASSERT_EQ(fit.knot_x.size(), 11u);  // increasing already: nothing pooled
  for (std::size_t k = 0; k < fit.x.size(); ++k) EXPECT_EQ(fit.fitted[k], fit.y[k]);
  for (double target = 1.0; target <= std::exp(1.0); target += 0.0173) {
    const anode::Inversion r = anode::invert(fit, target);
    ASSERT_TRUE(r.reachable) << target;
    const double lo = std::floor(10 * std::log(target)) / 10;
    const double dy = std::exp(lo + 0.1) - std::exp(lo);
    const double bound = dy * dy / 8 / (std::exp(lo) * std::exp(lo));
    EXPECT_NEAR(r.value, std::log(target), bound + 1e-12) << target;
  }
  EXPECT_NEAR(anode::invert(fit, std::exp(0.5)).value, 0.5, 1e-12);  // a knot is exact
}

TEST(UnitFrictionCalibration, NonMonotoneSampleIsPooledIntoANonDecreasingFitWithTheSameMean) {
  // Session 8's repose grid for rising rolling friction: 0.74, 9.73, 3.21, 7.27, 9.99 deg.
  const std::vector<double> x = {0, 0.1, 0.2, 0.4, 0.8}, y = {0.74, 9.73, 3.21, 7.27, 9.99};
  const anode::IncreasingFit fit = anode::fit_increasing(x, y);
  double sum_y = 0, sum_fit = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    sum_y += y[k];
    sum_fit += fit.fitted[k];
    if (k > 0) {
      EXPECT_LE(fit.fitted[k - 1], fit.fitted[k]) << k;
    }
  }
  EXPECT_NEAR(sum_fit, sum_y, 1e-12);  // the mean is kept
  // Pool-adjacent-violators: 9.73 and 3.21 pool to their mean 6.47, the rest stays.
  const std::vector<double> expected = {0.74, 6.47, 6.47, 7.27, 9.99};
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(fit.fitted[k], expected[k], 1e-12) << k;
  ASSERT_EQ(fit.knot_x.size(), 4u);
  EXPECT_NEAR(fit.knot_x[1], 0.15, 1e-12);  // the pooled point sits at the block's mean x
  // 7 deg lies between the pooled point (0.15, 6.47) and (0.4, 7.27).
  const anode::Inversion r = anode::invert(fit, 7.0);
  ASSERT_TRUE(r.reachable);
  EXPECT_NEAR(r.value, 0.15 + 0.25 * (7.0 - 6.47) / (7.27 - 6.47), 1e-12);
  // Any violation pools: a falling sample is one block at its mean.
  const anode::IncreasingFit falling = anode::fit_increasing({0.2, 0.3, 0.4}, {3, 2, 1});
  ASSERT_EQ(falling.knot_y.size(), 1u);
  EXPECT_EQ(falling.knot_y[0], 2.0);
  EXPECT_TRUE(anode::invert(falling, 2.0).reachable);
  EXPECT_FALSE(anode::invert(falling, 2.5).reachable);
}

TEST(UnitFrictionCalibration, TargetOutsideTheFittedRangeIsNotReachable) {
  const anode::IncreasingFit fit = anode::fit_increasing({0.3, 0.45, 0.6}, {20, 25, 30});
  for (const double target : {19.9, 30.1}) {
    const anode::Inversion r = anode::invert(fit, target);
    EXPECT_FALSE(r.reachable) << target;  // no extrapolation
    EXPECT_EQ(r.figure_min, 20);
    EXPECT_EQ(r.figure_max, 30);
    EXPECT_EQ(r.x_min, 0.3);
    EXPECT_EQ(r.x_max, 0.6);
  }
  EXPECT_TRUE(anode::invert(fit, 20).reachable);  // the ends are in
  EXPECT_NEAR(anode::invert(fit, 30).value, 0.6, 1e-12);
  EXPECT_THROW(anode::fit_increasing({0.3, 0.4}, {1}), dem::InputError);
}

// anode calibrate-friction, step A with the flat clump of the tilt tests: the target is the
// analytic slip angle (with the lag) of mu_w = 0.45 at 60 deg/s, 29.09 deg, on the grid 0.3, 0.6
// (two tilt runs, in-process). With exact figures the command returns the linear interpolation
// of the analytic curve between the two grid points, mu_lin = 0.4588 (the curve is concave:
// the interpolation error of the grid spacing 0.3 is mu_lin - 0.45 = 0.0088); the DEM figures
// carry the 0.3 deg tolerance of the tilt test, which moves the result by 0.3 deg / slope
// (slope of the chord: 14.1 deg per unit mu): 0.0064. So the calibrated mu_w lies within 0.0064
// of mu_lin and within 0.0088 + 0.0064 = 0.015 of 0.45.
TEST(VerificationFrictionCalibration, CalibratesTheWallFrictionFromTheSlipAngleOfAFlatClump) {
  const fs::path library = flat_clump::write_library(scratch() / "flat_clump_library_calibrate");
  const fs::path out = scratch() / "calibrate_tilt";
  fs::remove_all(out);
  const double target = flat_clump::slip_angle_deg(0.45, 60, 1e-3);
  std::ostringstream t;
  t.precision(10);
  t << target;
  std::string overrides = flat_clump::scene(library) + reference_option();
  for (std::size_t at; (at = overrides.find(" --set ")) != std::string::npos;) overrides.replace(at, 7, ";");
  const Result r = anode("calibrate-friction --quiet --out " + out.string() + " --set Target/slip_angle_deg=" +
                         t.str() + " --set Grid/wall_friction=0.3,0.6 --set 'Scenes/overrides=" + overrides + "'");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const double lo = flat_clump::slip_angle_deg(0.3, 60, 1e-3), hi = flat_clump::slip_angle_deg(0.6, 60, 1e-3);
  const double mu_lin = 0.3 + 0.3 * (target - lo) / (hi - lo);
  const double noise = 0.3 / ((hi - lo) / 0.3);
  auto result = csv_row(out / "result.csv");  // the numeric cells (text cells read as 0)
  EXPECT_NE(anode_test::slurp_file(out / "result.csv").find(",yes,"), std::string::npos);
  const double mu = result["calibrated_friction"];
  EXPECT_NEAR(result["target_deg"], target, 1e-6);
  EXPECT_NEAR(mu, mu_lin, noise + 1e-6);
  EXPECT_NEAR(mu, 0.45, (mu_lin - 0.45) + noise + 1e-6);
  EXPECT_NEAR(run_json_number(out, "calibrated_friction"), mu, 1e-6);
  EXPECT_EQ(run_json_number(out, "seed"), 1);  // the sub-runs' Random/seed (the default)
  for (const char* sub : {"tilt_mu0.3", "tilt_mu0.6"}) {
    EXPECT_TRUE(fs::exists(out / sub / "summary.csv")) << sub;
    EXPECT_NE(anode_test::slurp_file(out / sub / "run.json").find("\"status\": \"complete\""), std::string::npos) << sub;
  }
  EXPECT_TRUE(fs::exists(out / "calibration.csv"));
  EXPECT_NE(r.out.find("wall friction"), std::string::npos) << r.out;
  fs::remove_all(out);
  fs::remove_all(library);
}

// A slip angle that the grid cannot give (45 deg: the flat clump slides by 35.7 deg at mu_w = 0.6)
// is not extrapolated: the outputs are written, reachable = no, and the exit code is 3 with the
// span in the message. It matches Target/slip_figure = sliding (the flat clump slides, so both
// figures are the same here): the sub-runs' sliding_slip_angle_deg is what is read.
TEST(VerificationFrictionCalibration, UnreachableSlipAngleExitsThreeWithTheSpan) {
  const fs::path library = flat_clump::write_library(scratch() / "flat_clump_library_unreachable");
  const fs::path out = scratch() / "calibrate_unreachable";
  fs::remove_all(out);
  std::string overrides = flat_clump::scene(library) + reference_option();
  for (std::size_t at; (at = overrides.find(" --set ")) != std::string::npos;) overrides.replace(at, 7, ";");
  const std::string scene = " --set Grid/wall_friction=0.3,0.6 --set 'Scenes/overrides=" + overrides + "'";
  const Result r = anode("calibrate-friction --quiet --out " + out.string() +
                         " --set Target/slip_angle_deg=45 --set Target/slip_figure=sliding" + scene);
  EXPECT_EQ(r.code, 3) << r.err << r.out;
  EXPECT_NE(r.err.find("not reachable on this grid: angles span"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over mu in [0.3, 0.6]"), std::string::npos) << r.err;
  const std::string result = anode_test::slurp_file(out / "result.csv");
  EXPECT_NE(result.find("\ntilt,45,,no,"), std::string::npos) << result;
  EXPECT_TRUE(fs::exists(out / "calibration.csv"));
  EXPECT_NE(anode_test::slurp_file(out / "run.json").find("\"status\": \"complete\""), std::string::npos);
  EXPECT_NE(anode_test::slurp_file(out / "run.json").find("sliding_slip_angle_deg"), std::string::npos);
  fs::remove_all(out);
  fs::remove_all(library);
}

/// Step B of calibrate-friction on the tiny heap (0.3 g of four-sphere grains, 0.15 s), lab
/// figure, target 20 deg: `grid` are the Grid settings, `scene` further `--set` overrides of the
/// repose runs. Exit 0 or 3: whether the tiny heaps reach the target is not the point.
void run_tiny_repose_calibration(const fs::path& out, const std::string& grid, const std::string& scene = "") {
  fs::remove_all(out);
  std::string overrides = reference_option() +
                          " --set Sample/sample_mass_g=0.3 --set Funnel/run_time_s=0.15 --set Shapes/spheres_per_clump=4" +
                          scene;
  for (std::size_t at; (at = overrides.find(" --set ")) != std::string::npos;) overrides.replace(at, 7, ";");
  const Result r = anode("calibrate-friction --quiet --out " + out.string() +
                         " --set Target/repose_angle_deg=20 --set Target/repose_figure=lab " + grid +
                         " --set 'Scenes/overrides=" + overrides + "'");
  EXPECT_TRUE(r.code == 0 || r.code == 3) << r.code << ": " << r.err << r.out;
}

// Step B's plumbing on a tiny heap (0.3 g, 6 four-sphere grains, 0.15 s: far too small for an angle
// of repose, so this checks the wiring only): without step A the repose runs get
// Grid/repose_wall_friction as Wall material/friction and each grid value as Particle
// material/friction, each in repose_mu<value>/, and calibration.csv and result.csv hold their lab
// figures.
TEST(VerificationFrictionCalibration, ReposeStepRunsTheGridWithTheGivenWallFriction) {
  const fs::path out = scratch() / "calibrate_repose";
  run_tiny_repose_calibration(out, "--set Grid/particle_friction=0.2,0.45 --set Grid/repose_wall_friction=0.5");
  const std::string calibration = anode_test::slurp_file(out / "calibration.csv");
  for (const std::string mu : {"0.2", "0.45"}) {
    const fs::path sub = out / ("repose_mu" + mu);
    const std::string json = anode_test::slurp_file(sub / "run.json");
    EXPECT_NE(json.find("\"status\": \"complete\""), std::string::npos) << sub;
    const auto wall = json.find("\"Wall material\"");
    ASSERT_NE(wall, std::string::npos) << sub;
    EXPECT_EQ(json.find("\"friction\": \"0.5\"", wall), json.find("\"friction\"", wall)) << sub;
    auto summary = csv_row(sub / "summary.csv");
    EXPECT_NEAR(summary["friction"], std::atof(mu.c_str()), 1e-12) << sub;
    EXPECT_NE(calibration.find("repose," + mu + ","), std::string::npos) << calibration;
  }
  EXPECT_NE(anode_test::slurp_file(out / "result.csv").find("\nrepose,20,"), std::string::npos);
  fs::remove_all(out);
}

// Step B with Grid/repose_varies = rolling_friction (session 11) on the same tiny heap: each repose
// run gets the rolling torque switched on and the grid value as mu_r for particle-particle and
// particle-wall contacts alike, keeps the scene's particle friction (0.27, the thesis' value), runs
// in repose_mur<value>/, and calibration.csv and result.csv name the varied entry.
TEST(VerificationFrictionCalibration, ReposeStepCanVaryTheRollingFrictionAtAFixedParticleFriction) {
  const fs::path out = scratch() / "calibrate_rolling";
  run_tiny_repose_calibration(out, "--set Grid/repose_varies=rolling_friction --set Grid/rolling_friction=0.1,0.6",
                              " --set Particle material/friction=0.27");
  const std::string calibration = anode_test::slurp_file(out / "calibration.csv");
  for (const std::string mu_r : {"0.1", "0.6"}) {
    const fs::path sub = out / ("repose_mur" + mu_r);
    const std::string json = anode_test::slurp_file(sub / "run.json");
    EXPECT_NE(json.find("\"status\": \"complete\""), std::string::npos) << sub;
    EXPECT_NE(json.find("\"rolling_resistance\": \"true\""), std::string::npos) << sub;
    for (const std::string section : {"\"Particle material\"", "\"Wall material\""}) {
      const auto at = json.find(section);
      ASSERT_NE(at, std::string::npos) << sub << " " << section;
      EXPECT_EQ(json.find("\"rolling_friction\": \"" + mu_r + "\"", at), json.find("\"rolling_friction\"", at))
          << sub << " " << section;
    }
    auto summary = csv_row(sub / "summary.csv");
    EXPECT_NEAR(summary["friction"], 0.27, 1e-12) << sub;  // the particle friction is kept
    EXPECT_NE(calibration.find("repose," + mu_r + ","), std::string::npos) << calibration;
  }
  EXPECT_NE(calibration.find(",Particle material/rolling_friction\n"), std::string::npos) << calibration;
  EXPECT_FALSE(fs::exists(out / "repose_mu0.1"));
  const std::string result = anode_test::slurp_file(out / "result.csv");
  EXPECT_NE(result.find("\nrepose,20,"), std::string::npos) << result;
  EXPECT_NE(result.find(",Particle material/rolling_friction\n"), std::string::npos) << result;
  fs::remove_all(out);
}

// Bad input is refused before anything is written (exit 2, a message): nothing to calibrate, an
// override that the tilt scene does not have, a grid of one value, a grid value that is not a
// number. In-process: no sub-run starts.
TEST(UnitFrictionCalibration, BadInputIsRefusedBeforeWriting) {
  const fs::path out = scratch() / "calibrate_bad";
  fs::remove_all(out);
  const std::vector<std::vector<std::string>> cases = {
      {"--set", "Target/slip_angle_deg=0"},
      {"--set", "Target/slip_angle_deg=30", "--set", "Scenes/overrides=Plate/no_such_entry=1"},
      {"--set", "Target/slip_angle_deg=30", "--set", "Grid/wall_friction=0.3"},
      {"--set", "Target/repose_angle_deg=31", "--set", "Grid/particle_friction=0.2,x"}};
  for (const auto& bad : cases) {
    std::vector<std::string> args = {"calibrate-friction", "--quiet", "--out", out.string()};
    args.insert(args.end(), bad.begin(), bad.end());
    const Result b = anode_test::anode_in_process(args);
    EXPECT_EQ(b.code, 2) << bad.back() << ": " << b.err;
    EXPECT_FALSE(b.err.empty()) << bad.back();
    EXPECT_FALSE(fs::exists(out)) << bad.back();
  }
  // A sub-run that fails at run time (no grain fits the feed area of a 5 mm plate) stops the
  // calibration with its exit code, and run.json says "failed" and names the sub-run.
  const Result failed = anode_test::anode_in_process(
      {"calibrate-friction", "--quiet", "--out", out.string(), "--set", "Target/slip_angle_deg=30", "--set",
       "Scenes/tilt_overrides=Plate/side_mm=5;Sample/reference_directory=" + std::string(ANODE_REFERENCE_DIR)});
  EXPECT_EQ(failed.code, 2) << failed.err;
  const std::string json = anode_test::slurp_file(out / "run.json");
  EXPECT_NE(json.find("\"status\": \"failed\""), std::string::npos) << json;
  EXPECT_NE(json.find("tilt sub-run at Wall material/friction = 0.3"), std::string::npos) << json;
  fs::remove_all(out);
}

TEST(UnitLabScenes, BadSampleIsRejectedBeforeWriting) {
  const fs::path out = scratch() / "vbd_bad";
  fs::remove_all(out);
  // An unknown recipe, a fraction whose apparent density is not given (-100+200), an unknown
  // top plane.
  for (const std::string bad : {" --set Sample/recipe=S9", " --set Sample/fraction=-100+200",
                                " --set Analysis/top_plane=lowest",
                                " --set Feed/mode=layers --set Feed/grains_per_release=3"}) {
    const Result r = anode("vbd --quiet --out " + out.string() + reference_option() + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
}

// anode compact / penetrate (thesis 8.6.3): a Burger's set that the table does not have, or a
// malformed case, is refused before anything is written (exit 2, the message names it).
TEST(UnitLabScenes, CompactionAndPenetrationRefuseUnknownBinderSets) {
  const fs::path out = scratch() / "compact_bad";
  fs::remove_all(out);
  const fs::path library = fs::path(ANODE_REFERENCE_DIR).parent_path().parent_path() / "meshes" / "coke" / "-14+30";
  const std::pair<std::string, std::string> cases[] = {
      {"compact", "'Binder/cases=pitch 160'"}, {"compact", "'Binder/cases=pitch'"}, {"penetrate", "'Binder/cases=tar 150'"}};
  for (const auto& [command, bad] : cases) {
    const Result r = anode(command + " --quiet --out " + out.string() + " --set Coke/clump_library=" + library.string() +
                           " --set " + bad);
    EXPECT_EQ(r.code, 2) << command << " " << bad << ": " << r.err;
    EXPECT_NE(r.err.find("Binder"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
}

// anode dsr: a negative (tensile) normal preload is refused before anything is written (exit 2,
// the message names the entry).
TEST(UnitLabScenes, DsrRefusesNegativeNormalPreload) {
  const fs::path out = scratch() / "dsr_bad_preload";
  fs::remove_all(out);
  const Result r = anode("dsr --quiet --out " + out.string() + " --set Test/normal_preload_Pa=-5");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("normal_preload_Pa"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// anode penetrate, stress push (Protocol/push = stress) on the tiny sample of dem_tests: a negative
// stress or an unknown push mode is refused (exit 2, nothing written); 80 kPa with an approach of
// 0.02 s (the plate 2 mm up, the grains from 6 mm) is not reached: exit 3, the message names it.
TEST(UnitLabScenes, PenetrationStressPushRefusesBadOrUnreachableTargets) {
  const fs::path out = scratch() / "penetrate_stress_bad";
  fs::remove_all(out);
  const fs::path library = fs::path(ANODE_REFERENCE_DIR).parent_path().parent_path() / "meshes" / "coke" / "-14+30";
  const std::string tiny =
      " --quiet --out " + out.string() + " --set Coke/clump_library=" + library.string() +
      " --set Box/size_x_mm=12 --set Box/size_y_mm=6 --set Box/size_z_mm=10 --set Box/grains=3"
      " --set Box/grain_layer_centre_mm=7.5 --set Box/grain_layer_thickness_mm=3 --set Coke/diameter_min_mm=1.5"
      " --set Coke/diameter_max_mm=2 --set 'Pitch layer/thickness_mm=4.8' --set 'Binder/cases=pitch 150'"
      " --set Protocol/push=stress --set Protocol/max_plate_speed_m_per_s=0.1";
  for (const std::string bad : {" --set Protocol/stress_kPa=-80", " --set Protocol/push=force"}) {
    const Result r = anode("penetrate" + tiny + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const Result r = anode("penetrate" + tiny + " --set Protocol/stress_kPa=80 --set Protocol/duration_s=0.02");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("did not reach 80 kPa"), std::string::npos) << r.err;
  fs::remove_all(out);
}

}  // namespace
