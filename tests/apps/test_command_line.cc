// The `anode` command line as a user meets it: help, parameter templates, bad input, and a real
// run whose VTK output is read back with VTK's own XML reader (what ParaView uses). The help and
// templates of every subcommand also run in-process, through the command line the binary runs
// (apps/command_line.cc): a start of the binary costs about 1 s.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "../scratch_dir.h"
#include "anode_runner.h"
#include "common/command.h"
#include "dem/io/hdf5_file.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using anode_test::Result;
Result anode(const std::string& args) { return anode_test::run_anode(args); }

using anode_test::anode_in_process;

std::vector<std::string> command_names() {
  const Result r = anode("--help");
  std::vector<std::string> names;
  bool in_list = false;
  std::istringstream s(r.out);
  for (std::string line; std::getline(s, line);) {
    if (line == "commands:") {
      in_list = true;
      continue;
    }
    if (in_list && line.rfind("  ", 0) == 0) {
      std::istringstream l(line);
      std::string name;
      l >> name;
      names.push_back(name);
    } else if (in_list) {
      break;
    }
  }
  return names;
}

// One scratch directory per test process, removed when the program ends (also after a failure).
const fs::path& scratch() {
  static const anode_test::ScratchDir dir("anode_command_line");
  return dir.path();
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

// `anode --help` lists the registry; every command in it has --help (exit 0, its usage) and prm and
// JSON templates. The binary runs the listing, one command's help and an unknown command; the
// help and templates of every command run in-process (48 starts of the binary took ~50 s).
TEST(UnitCommandLine, HelpListsCommandsAndEachHasHelpAndTemplate) {
  const auto names = command_names();
  ASSERT_FALSE(names.empty());
  EXPECT_NE(std::find(names.begin(), names.end(), "pour"), names.end());
  std::vector<std::string> registry;
  for (const auto& c : anode::commands()) registry.push_back(c.name);
  EXPECT_EQ(names, registry);
  const Result pour = anode("pour --help");
  EXPECT_EQ(pour.code, 0);
  EXPECT_NE(pour.out.find("usage: anode pour"), std::string::npos) << pour.out;
  EXPECT_EQ(anode("no-such-command").code, 2);
  for (const auto& name : names) {
    const Result help = anode_in_process({name, "--help"});
    EXPECT_EQ(help.code, 0) << name << "\n" << help.err;
    EXPECT_NE(help.out.find("usage: anode " + name), std::string::npos) << name;
    const Result prm = anode_in_process({name, "--print-parameters"});
    EXPECT_EQ(prm.code, 0) << name << "\n" << prm.err;
    EXPECT_NE(prm.out.find("subsection Output"), std::string::npos) << name << "\n" << prm.out;
    EXPECT_NE(prm.out.find("set directory"), std::string::npos) << name;
    const Result json = anode_in_process({name, "--print-parameters", "json"});
    EXPECT_EQ(json.code, 0) << name << "\n" << json.err;
    EXPECT_EQ(json.out.find_first_not_of(" \n"), json.out.find('{')) << name;
  }
  const Result two_words = anode_in_process({"shapes", "generate", "--help"});
  EXPECT_EQ(two_words.code, 0);
  EXPECT_NE(two_words.out.find("usage: anode shapes-generate"), std::string::npos);
  EXPECT_EQ(anode_in_process({"no-such-command"}).code, 2);
}

// The examples are what a new user runs first, so they must not rot as entries are renamed:
// every parameter file under examples/ (data folders of `anode loop` aside) is listed in
// examples/README.md with its command, and `anode <command> <file> --check`, run from the
// repository root as the README says, reads it, resolves the inputs it names and builds its scene.
// The check must fail on a bad entry (exit 2, file:line), on a missing input and on a scene that
// cannot be built, and it must not run or write anything.
TEST(UnitCommandLine, EveryExampleIsListedAndItsSceneBuildsUnderCheck) {
  const fs::path examples = ANODE_EXAMPLES_DIR;
  std::map<std::string, std::string> listed;  // file (relative to examples/) -> command
  std::istringstream readme(anode_test::slurp_file(examples / "README.md"));
  const std::regex row("^\\| `([^`]+\\.(prm|json))` \\| `([a-z-]+)` \\|");
  for (std::string line; std::getline(readme, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) listed[m[1].str()] = m[3].str();
  }
  const fs::path dir = scratch() / "check_examples";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // voids_skeleton.prm reads the state of a vbd run made before it (runs/skel): given a packing here.
  {
    std::ofstream lattice(dir / "lattice.csv");
    lattice << "x_mm,y_mm,z_mm,radius_mm\n";
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) lattice << 2 * i << ',' << 2 * j << ",1,1\n";
  }
  const std::map<std::string, std::vector<std::string>> earlier_run = {
      {"voids_skeleton.prm", {"--set", "Packing/file=" + (dir / "lattice.csv").string(), "--set", "Packing/bed_height_mm=2",
                              "--set", "Packing/skeleton_mass_g=10"}}};
  struct InDirectory {  // the examples name their inputs relative to the repository root
    fs::path previous = fs::current_path();
    explicit InDirectory(const fs::path& d) { fs::current_path(d); }
    ~InDirectory() { fs::current_path(previous); }
  };
  std::size_t checked = 0;
  {
    const InDirectory root(examples.parent_path());
    for (const auto& entry : fs::recursive_directory_iterator(examples)) {
      const fs::path rel = fs::relative(entry.path(), examples);
      if (!entry.is_regular_file() || *rel.begin() == "loop") continue;  // loop/: datasets, not parameters
      const std::string ext = rel.extension().string();
      if (ext != ".prm" && ext != ".json") continue;
      const auto it = listed.find(rel.generic_string());
      ASSERT_NE(it, listed.end()) << rel << " is not listed in examples/README.md";
      std::vector<std::string> args = {it->second, (fs::path("examples") / rel).string(), "--check",
                                       "--out", (dir / "out_example").string()};
      if (const auto e = earlier_run.find(rel.generic_string()); e != earlier_run.end())
        args.insert(args.end(), e->second.begin(), e->second.end());
      const Result r = anode_in_process(args);
      EXPECT_EQ(r.code, 0) << rel << " (" << it->second << "): " << r.err;
      EXPECT_NE(r.out.find("the parameters parse and the set-up succeeds"), std::string::npos) << rel << ": " << r.out;
      EXPECT_FALSE(fs::exists(dir / "out_example")) << rel << ": --check wrote its output directory";
      ++checked;
    }
  }
  EXPECT_EQ(checked, listed.size()) << "examples/README.md lists a file that does not exist";
  EXPECT_GE(checked, 13u);
  // A bad entry: exit 2, file:line, and --check writes nothing even with --out.
  {
    std::ofstream bad(dir / "bad.prm");
    bad << "subsection Output\n  set directory = " << (dir / "out").string() << "\nend\nsubsection Vibration\n"
        << "  set frequency_Hz = sixty\nend\n";
  }
  const Result bad = anode_in_process({"vbd", (dir / "bad.prm").string(), "--check"});
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.err.find((dir / "bad.prm").string() + ":5:"), std::string::npos) << bad.err;
  const Result good = anode_in_process({"vbd", "--check", "--out", (dir / "out2").string()});
  EXPECT_EQ(good.code, 0) << good.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out2"));
  // What only the scene can tell. A missing input file:
  const Result missing = anode_in_process({"voids", "--check", "--set", "Packing/file=" + (dir / "none.h5").string()});
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.err.find("none.h5' does not exist"), std::string::npos) << missing.err;
  // A lifted cylinder too short for the sample (10 g of -4+8 needs a column about 30 mm high):
  const Result short_cylinder = anode_in_process({"repose", "--check", "--set", "Heap/method=lifted_cylinder",
                                                  "--set", "Cylinder/height_mm=15"});
  EXPECT_EQ(short_cylinder.code, 2) << short_cylinder.out;
  EXPECT_NE(short_cylinder.err.find("grains fit in one release"), std::string::npos) << short_cylinder.err;
  // A grid point of calibrate-friction whose sub-scene cannot be built (the same cylinder):
  const Result grid = anode_in_process({"calibrate-friction", "--check", "--set", "Target/slip_angle_deg=0",
                                        "--set", "Target/repose_angle_deg=31", "--set",
                                        "Scenes/repose_overrides=Heap/method=lifted_cylinder; Cylinder/height_mm=15"});
  EXPECT_EQ(grid.code, 2) << grid.out;
  EXPECT_NE(grid.err.find("does not build"), std::string::npos) << grid.err;
  EXPECT_NE(grid.err.find("grains fit in one release"), std::string::npos) << grid.err;
  fs::remove_all(dir);
}

// Every command stops at its --check point: on its embedded defaults it either builds its scene
// or names the input it lacks (exit 2), and it never creates its output directory.
TEST(UnitCommandLine, CheckStopsEveryCommandBeforeItRunsOrWrites) {
  const fs::path dir = scratch() / "check_commands";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& c : anode::commands()) {
    const fs::path out = dir / c.name;
    const Result r = anode_in_process({c.name, "--check", "--out", out.string(), "--quiet"});
    EXPECT_TRUE(r.code == 0 || r.code == 2) << c.name << ": exit " << r.code << "\n" << r.err;
    if (r.code == 0)
      EXPECT_NE(r.out.find("anode " + c.name + ": embedded defaults: the parameters parse and the set-up succeeds ("),
                std::string::npos) << c.name << ": " << r.out;
    else
      EXPECT_NE(r.err.find("anode " + c.name + ": error: "), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": --check wrote " << out;
  }
  fs::remove_all(dir);
}

// A malformed file must give one line naming the file and the entry, exit code 2, and leave
// no output behind.
void expect_rejected(const std::string& file_name, const std::string& text,
                     const std::string& entry) {
  const fs::path out = scratch() / ("out_" + file_name);
  fs::remove_all(out);
  const fs::path prm = write_file(file_name, text);
  const Result r = anode("pour " + prm.string() + " --out " + out.string() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(prm.filename().string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(entry), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line:\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
}

TEST(UnitCommandLine, UnknownEntryIsRejected) {
  expect_rejected("unknown.prm", "subsection Particles\n  set colour = red\nend\n", "colour");
}
TEST(UnitCommandLine, BadNumberIsRejected) {
  expect_rejected("bad_number.prm", "subsection Particles\n  set count = many\nend\n", "count");
}
TEST(UnitCommandLine, OutOfRangeIsRejected) {
  expect_rejected("range.prm", "subsection Particle material\n  set restitution = 1.5\nend\n",
                  "restitution");
}
TEST(UnitCommandLine, BadJsonValueIsRejected) {
  expect_rejected("bad.json", R"({"Particle material": {"friction": "-3"}})", "friction");
}
TEST(UnitCommandLine, TimeStepAboveCriticalIsRejectedBeforeWriting) {
  expect_rejected("dt.prm", "subsection Time\n  set time_step_s = 1e-3\nend\n", "time_step");
}

// A state that turns NaN in the middle of a run (Testing/nan_after_step = 250; the state is
// checked every 100 steps) stops the run at the next check with exit code 3 and a message that
// names the step and the body; the checkpoint of step 200 (one every 100 steps) is kept and
// readable, and run.json records the failure.
TEST(UnitCommandLine, NanInTheStateStopsTheRunAndKeepsTheLastCheckpoint) {
  const fs::path out = scratch() / "nan";
  fs::remove_all(out);
  const Result r = anode("pour --quiet --out " + out.string() +
                         " --set Particles/count=100 --set Time/time_step_s=2e-6 --set Time/duration_s=0.002"
                         " --set Output/checkpoint_interval_s=2e-4 --set Output/snapshot_interval_s=0"
                         " --set Testing/nan_after_step=250");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("step 300"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sphere 0 has a non-finite"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_EQ(dem::io::Hdf5Reader(out / "checkpoint.h5").attribute_int64("step"), 200);
  EXPECT_FALSE(fs::exists(out / "state.h5"));  // no final state of a failed run
  EXPECT_NE(slurp(out / "run.json").find("failed"), std::string::npos);
  fs::remove_all(out);
}

TEST(VerificationCommandLine, PourRunWritesReadableVtkAndRunRecord) {
  const fs::path out = scratch() / "pour_run";
  fs::remove_all(out);
  const Result r = anode(
      "pour --quiet --out " + out.string() +
      " --set Particles/count=200 --set Time/duration_s=0.02 --set Output/snapshot_interval_s=0.01"
      " --set Particles/diameter_ratio=1.5 --set Time/time_step_s=0");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string run = slurp(out / "run.json");
  for (const char* key : {"\"status\": \"complete\"", "\"git_revision\"", "\"seed\": 1",
                          "\"threads\"", "\"wall_time_s\"", "\"inputs\""})
    EXPECT_NE(run.find(key), std::string::npos) << key;
  EXPECT_TRUE(fs::exists(out / "spheres.pvd"));
  EXPECT_TRUE(fs::exists(out / "state.h5"));

  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName((out / "spheres_0002.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfPoints(), 200);
  vtkDataArray* radius = grid->GetPointData()->GetArray("radius");
  ASSERT_NE(radius, nullptr);
  double range[2];
  radius->GetRange(range);
  EXPECT_GE(range[0], 1e-3 / 1.5 - 1e-12);  // diameters in [2/1.5, 2] mm
  EXPECT_LE(range[1], 1e-3 + 1e-12);
  for (const char* name : {"velocity", "body_id", "coordination", "material"})
    EXPECT_NE(grid->GetPointData()->GetArray(name), nullptr) << name;

  auto contacts = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  contacts->SetFileName((out / "contacts.vtu").c_str());
  contacts->Update();
  EXPECT_GT(contacts->GetOutput()->GetNumberOfCells(), 0);
  EXPECT_NE(contacts->GetOutput()->GetCellData()->GetArray("normal_force"), nullptr);
}

}  // namespace
