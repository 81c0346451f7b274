// @sect3{anode calibrate-friction: the thesis' friction calibration as one command}
//
// Thesis 5.6: the particle-wall friction mu_w was set from the slip angle of the tilting plate
// and then the particle-particle friction mu from the angle of repose (31 deg <-> mu = 0.27,
// slip <-> mu_w = 0.45), by hand. Here:
//   step A (Target/slip_angle_deg > 0): `anode tilt` at each Grid/wall_friction value, each in
//     <out>/tilt_mu<value>/, its slip angle read from summary.csv;
//   step B (Target/repose_angle_deg > 0): `anode repose` at each Grid/particle_friction value with
//     Wall material/friction = step A's result (or Grid/repose_wall_friction without step A), in
//     <out>/repose_mu<value>/, its angle (flank fit or lab estimate) read from summary.csv; or,
//     with Grid/repose_varies = rolling_friction, at each Grid/rolling_friction value mu_r (the
//     rolling torque switched on, the same mu_r for particle-particle and particle-wall contacts)
//     with the particle friction of the scene kept, in <out>/repose_mur<value>/: the calibration of
//     a missing rolling resistance on the measured angle with the thesis' mu kept (session 11);
// each grid is fitted by an increasing function (isotonic regression, calibrate/inversion.h) and
// inverted at the target. A target outside the fitted range is "not reachable on this grid"
// (no extrapolation): the outputs are written and the exit code is 3.
//
// The sub-runs go through the same command line as `anode tilt ...` (anode::run_command_line,
// in-process: no second MPI start, the same binary and version; their stdout goes to
// <sub-run>/stdout.txt), with the user's scene file (Scenes/*_parameters), the common overrides
// (Scenes/overrides), the scene's own (Scenes/tilt_overrides, Scenes/repose_overrides) and then
// the grid value.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "calibrate/inversion.h"
#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/atomic_file.h"
#include "dem/io/csv_reader.h"
#include "dem/io/csv_writer.h"
#include "dem/io/run_directory.h"

namespace anode {

namespace {

using dealii::ParameterHandler;
namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, separator)) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<double> friction_list(const std::string& entry, const std::string& text) {
  std::vector<double> values;
  for (const std::string& item : split(text, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(v >= 0) || !std::isfinite(v))
      throw dem::InputError(dem::cat(entry, ": '", item, "' is not a friction coefficient >= 0"));
    values.push_back(v);
  }
  if (values.size() < 2)
    throw dem::InputError(dem::cat(entry, ": give at least two friction values (got '", text, "')"));
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (values[i] == values[j]) throw dem::InputError(dem::cat(entry, ": ", values[i], " is listed twice"));
  return values;
}

std::string number(double v, int digits = 6) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/calibrate-friction",
                           "Run directory: calibration.csv, result.csv, run.json and one folder per sub-run.");
  prm.enter_subsection("Target");
  declare_real(prm, "slip_angle_deg", 0, 0, 89,
               "Measured slip angle of the tilting plate [deg]; > 0 runs step A (`anode tilt` over "
               "Grid/wall_friction), 0 skips it.");
  declare_choice(prm, "slip_figure", "all", "all|sliding",
                 "Which tilt figure is matched: all = the angle at which half of the grains slipped "
                 "(summary.csv slip_angle_deg), sliding = the same over the grains that slid rather than "
                 "tipped or rolled (sliding_slip_angle_deg; it follows mu_w, the other also depends on the shape).");
  declare_real(prm, "repose_angle_deg", 0, 0, 89,
               "Measured angle of repose [deg]; > 0 runs step B (`anode repose` over "
               "Grid/particle_friction), 0 skips it.");
  declare_choice(prm, "repose_figure", "angle", "angle|lab",
                 "Which repose figure is matched: angle = the flank fit above the skirt "
                 "(summary.csv angle_of_repose_deg), lab = the lab estimate atan((h_max - s) / r_base) "
                 "(lab_angle_deg).");
  prm.leave_subsection();
  prm.enter_subsection("Grid");
  declare_text(prm, "wall_friction", "0.3,0.45,0.6",
               "Step A: Wall material/friction values of the tilt runs (comma-separated, >= 2).");
  declare_text(prm, "particle_friction", "0.2,0.27,0.35,0.45",
               "Step B: Particle material/friction values of the repose runs (comma-separated, >= 2).");
  declare_real(prm, "repose_wall_friction", 0.45, 0, 10,
               "Step B without step A: the Wall material/friction of the repose runs.");
  declare_choice(prm, "repose_varies", "particle_friction", "particle_friction|rolling_friction",
                 "What step B varies: particle_friction = Particle material/friction over "
                 "Grid/particle_friction (the thesis' calibration); rolling_friction = the rolling "
                 "torque mu_r over Grid/rolling_friction (Contact/rolling_resistance on, the same mu_r "
                 "in Particle material and Wall material), the particle friction of the scene kept.");
  declare_text(prm, "rolling_friction", "0.2,0.4,0.8",
               "Step B with repose_varies = rolling_friction: the mu_r values of the repose runs "
               "(comma-separated, >= 2).");
  prm.leave_subsection();
  prm.enter_subsection("Scenes");
  declare_text(prm, "tilt_parameters", "",
               "Parameter file (.prm or .json) of the tilt runs; empty = the tilt defaults.");
  declare_text(prm, "repose_parameters", "",
               "Parameter file of the repose runs; empty = the repose defaults.");
  declare_text(prm, "overrides", "",
               "SECTION/ENTRY=VALUE overrides applied to both scenes after their file (as --set), "
               "separated by ';' (values may hold commas), e.g. 'Shapes/library=directory; "
               "Shapes/directory=meshes/coke; Random/seed=2'. The grid value is applied last.");
  declare_text(prm, "tilt_overrides", "",
               "Overrides for the tilt runs only (after Scenes/overrides), e.g. 'Plate/settle_time_s=1'.");
  declare_text(prm, "repose_overrides", "",
               "Overrides for the repose runs only (after Scenes/overrides), e.g. 'Funnel/run_time_s=1.5'.");
  prm.leave_subsection();
}

const Command& find_command(const std::string& name) {
  for (const auto& c : commands())
    if (c.name == name) return c;
  throw std::logic_error("calibrate-friction: no command " + name);
}

/// The command line of one sub-run, checked (the file and the overrides parse) by a dry
/// declare-read-override of the scene's own parameters before anything runs.
std::vector<std::string> sub_run_arguments(const std::string& scene, const std::string& parameter_file,
                                           const std::vector<std::string>& overrides, bool quiet,
                                           std::uint64_t* seed) {
  ParameterHandler prm;
  find_command(scene).declare_parameters(prm);
  if (!parameter_file.empty()) read_parameter_file(prm, parameter_file);
  std::vector<std::string> args = {"anode", scene};
  if (!parameter_file.empty()) args.push_back(parameter_file);
  for (const auto& o : overrides) {
    try {
      apply_override(prm, o);
    } catch (const dem::InputError& e) {
      throw dem::InputError(dem::cat("Scenes/overrides or Scenes/", scene, "_overrides: ", e.what()));
    }
    args.insert(args.end(), {"--set", o});
  }
  if (quiet) args.push_back("--quiet");
  prm.enter_subsection("Random");
  *seed = std::uint64_t(prm.get_integer("seed"));  // the scene's seed, for run.json
  prm.leave_subsection();
  return args;
}

struct Step {
  std::string name;      ///< "tilt" or "repose"
  std::string entry;     ///< the varied entry, "Wall material/friction"
  std::vector<std::string> also_set;  ///< further entries set to the grid value (mu_r: the wall's too)
  std::vector<std::string> switches;  ///< fixed settings that the varied entry needs
  std::string folder = "_mu";         ///< sub-run folder: <name><folder><value>
  std::string quantity;               ///< what the grid varies, in words: "wall friction"
  std::string symbol = "mu";          ///< its symbol in the printed ranges
  std::string column;    ///< the summary.csv column read
  double target = 0;
  std::vector<double> grid;
  std::vector<double> figure;  ///< per grid value; < 0: the scene measured none
  IncreasingFit fit;
  Inversion inversion;
  bool fitted = false;
};

/// The folder of one grid point's sub-run: <out>/<name><folder><value>.
fs::path sub_run_folder(const Step& step, const fs::path& out, double mu) {
  return out / (step.name + step.folder + number(mu));
}

/// The command line of one grid point's sub-run.
std::vector<std::string> grid_point_arguments(const Step& step, const std::vector<std::string>& base_args,
                                              const fs::path& sub, const std::vector<std::string>& extra_sets,
                                              double mu) {
  std::vector<std::string> args = base_args;
  args.insert(args.end(), {"--out", sub.string()});
  for (const auto& s : extra_sets) args.insert(args.end(), {"--set", s});
  for (const auto& s : step.switches) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", step.entry + "=" + number(mu, 10)});
  for (const auto& e : step.also_set) args.insert(args.end(), {"--set", e + "=" + number(mu, 10)});
  return args;
}

/// Runs a sub-command in-process with its standard output captured into `output` (nullptr:
/// discarded); its errors go to stderr.
int run_captured(const std::vector<std::string>& args, std::string* output = nullptr) {
  std::ostringstream captured;
  std::streambuf* saved = std::cout.rdbuf(captured.rdbuf());
  int code = 1;
  try {
    code = run_command_line(args, true);
  } catch (...) {
    std::cout.rdbuf(saved);
    throw;
  }
  std::cout.rdbuf(saved);
  if (output) *output = captured.str();
  return code;
}

/// --check: every grid point's scene is built by the sub-command's own --check (nothing runs).
void check_grid(const Step& step, const std::vector<std::string>& base_args, const fs::path& out,
                const std::vector<std::string>& extra_sets) {
  for (const double mu : step.grid) {
    std::vector<std::string> args = grid_point_arguments(step, base_args, sub_run_folder(step, out, mu), extra_sets, mu);
    args.push_back("--check");
    if (run_captured(args) != 0)
      throw dem::InputError(dem::cat("the ", step.name, " scene at ", step.entry, " = ", mu,
                                     " does not build (its message above)"));
  }
}

/// Runs the scene at every grid value (in-process, stdout to <sub-run>/stdout.txt) and reads
/// its figure. Throws if a sub-run fails.
void run_grid(Step& step, const std::vector<std::string>& base_args, const fs::path& out,
              const std::vector<std::string>& extra_sets) {
  for (const double mu : step.grid) {
    const fs::path sub = sub_run_folder(step, out, mu);
    std::string captured;
    const int code = run_captured(grid_point_arguments(step, base_args, sub, extra_sets, mu), &captured);
    if (fs::is_directory(sub))
      dem::io::write_atomically(sub / "stdout.txt", [&](std::ostream& o) { o << captured; });
    if (code != 0) {
      const std::string what = dem::cat("the ", step.name, " sub-run at ", step.entry, " = ", mu, " (",
                                        sub.string(), ") exited with code ", code, " (its message above)");
      if (code == 2) throw dem::InputError(what);
      throw dem::SimulationError(what);
    }
    const dem::io::CsvFile summary(sub / "summary.csv");
    if (summary.n_rows() != 1)
      throw dem::SimulationError(dem::cat(summary.path().string(), ": expected one row, found ", summary.n_rows()));
    step.figure.push_back(summary.number(0, summary.column(step.column)));
  }
  std::vector<double> x, y;
  for (std::size_t k = 0; k < step.grid.size(); ++k)
    if (step.figure[k] >= 0) {  // -1: no slip by max_angle_deg / no heap fitted
      x.push_back(step.grid[k]);
      y.push_back(step.figure[k]);
    }
  if (!x.empty()) {
    step.fit = fit_increasing(x, y);
    step.inversion = invert(step.fit, step.target);
    step.fitted = true;
  }
}

std::string range_text(const Step& s) {
  if (!s.fitted) return dem::cat("no ", s.name, " run measured an angle");
  return dem::cat("angles span ", number(s.inversion.figure_min, 4), "..", number(s.inversion.figure_max, 4),
                  " deg over ", s.symbol, " in [",
                  number(s.inversion.x_min, 4), ", ", number(s.inversion.x_max, 4), "]");
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const fs::path out = read_output_directory(prm, context);
  Step tilt, repose;
  tilt.name = "tilt";
  tilt.entry = "Wall material/friction";
  tilt.quantity = "wall friction";
  tilt.column = "slip_angle_deg";
  repose.name = "repose";
  repose.entry = "Particle material/friction";
  repose.quantity = "particle friction";
  repose.column = "angle_of_repose_deg";
  prm.enter_subsection("Target");
  tilt.target = prm.get_double("slip_angle_deg");
  repose.target = prm.get_double("repose_angle_deg");
  const std::string figure = prm.get("repose_figure");
  if (prm.get("slip_figure") == "sliding") tilt.column = "sliding_slip_angle_deg";
  prm.leave_subsection();
  if (figure == "lab") repose.column = "lab_angle_deg";
  prm.enter_subsection("Grid");
  const bool do_tilt = tilt.target > 0, do_repose = repose.target > 0;
  if (do_tilt) tilt.grid = friction_list("Grid/wall_friction", prm.get("wall_friction"));
  const bool rolling = prm.get("repose_varies") == "rolling_friction";
  if (do_repose && rolling) {
    repose.grid = friction_list("Grid/rolling_friction", prm.get("rolling_friction"));
    repose.entry = "Particle material/rolling_friction";
    repose.also_set = {"Wall material/rolling_friction"};
    repose.switches = {"Contact/rolling_resistance=true"};
    repose.folder = "_mur";
    repose.quantity = "rolling friction mu_r";
    repose.symbol = "mu_r";
  } else if (do_repose) {
    repose.grid = friction_list("Grid/particle_friction", prm.get("particle_friction"));
  }
  double wall_friction = prm.get_double("repose_wall_friction");
  prm.leave_subsection();
  prm.enter_subsection("Scenes");
  const std::string tilt_file = prm.get("tilt_parameters"), repose_file = prm.get("repose_parameters");
  std::vector<std::string> tilt_overrides = split(prm.get("overrides"), ';');
  std::vector<std::string> repose_overrides = tilt_overrides;
  for (const auto& o : split(prm.get("tilt_overrides"), ';')) tilt_overrides.push_back(o);
  for (const auto& o : split(prm.get("repose_overrides"), ';')) repose_overrides.push_back(o);
  prm.leave_subsection();
  if (!do_tilt && !do_repose)
    throw dem::InputError("nothing to calibrate: set Target/slip_angle_deg and/or Target/repose_angle_deg > 0");

  // Every sub-run's command line is checked before the first one runs.
  std::vector<std::string> tilt_args, repose_args;
  std::uint64_t tilt_seed = 0, repose_seed = 0;
  if (do_tilt) tilt_args = sub_run_arguments("tilt", tilt_file, tilt_overrides, context.quiet, &tilt_seed);
  if (do_repose) repose_args = sub_run_arguments("repose", repose_file, repose_overrides, context.quiet, &repose_seed);
  if (context.check_only) {
    // The repose grid is checked at the wall friction it would get if the tilt step is skipped.
    if (do_tilt) check_grid(tilt, tilt_args, out, {});
    if (do_repose) check_grid(repose, repose_args, out, {"Wall material/friction=" + number(wall_friction, 10)});
  }
  if (stop_for_check(context, dem::cat(tilt.grid.size(), " tilt and ", repose.grid.size(), " repose scenes")))
    return 0;

  dem::io::RunDirectory dir(out, "calibrate-friction");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(do_tilt ? tilt_seed : repose_seed);  // Random/seed of the sub-runs (each run.json has its own)
  if (do_tilt && do_repose) dir.record("repose_seed", repose_seed);
  dem::io::Json scenes = dem::io::Json::object();
  bool reachable = true;
  try {
    if (do_tilt) {
      dir.start_phase("tilt grid");
      run_grid(tilt, tilt_args, out, {});
      dir.end_phase();
      reachable = tilt.fitted && tilt.inversion.reachable;
      if (reachable) wall_friction = tilt.inversion.value;
    }
    if (do_repose && reachable) {
      dir.start_phase("repose grid");
      run_grid(repose, repose_args, out, {"Wall material/friction=" + number(wall_friction, 10)});
      dir.end_phase();
      reachable = repose.fitted && repose.inversion.reachable;
    }
  } catch (const std::exception& e) {
    dir.fail(e.what());  // run.json says which sub-run failed; the finished sub-runs stay
    throw;
  }

  dir.start_phase("output");
  // "friction" holds the varied coefficient, "parameter" names it (the entry the grid set).
  dem::io::CsvTable calibration({"scene", "friction", "figure_deg", "fitted_deg", "parameter"});
  dem::io::CsvTable result({"scene", "target_deg", "calibrated_friction", "reachable", "fitted_min_deg",
                            "fitted_max_deg", "friction_min", "friction_max", "wall_friction", "parameter"});
  std::ostringstream line, unreachable;
  line << "anode calibrate-friction:";
  for (const Step* s : {&tilt, &repose}) {
    if (s->grid.empty()) continue;
    for (std::size_t k = 0; k < s->figure.size(); ++k) {
      std::string fitted;
      if (s->fitted)
        for (std::size_t j = 0; j < s->fit.x.size(); ++j)
          if (s->fit.x[j] == s->grid[k]) fitted = number(s->fit.fitted[j], 8);
      calibration.add_row({s->name, number(s->grid[k], 10), number(s->figure[k], 8), fitted, s->entry}, {});
    }
    const bool ok = s->fitted && s->inversion.reachable;
    const bool ran = !s->figure.empty();
    result.add_row({s->name, number(s->target, 8), ok ? number(s->inversion.value, 8) : "",
                    ran ? (ok ? "yes" : "no") : "not run",
                    s->fitted ? number(s->inversion.figure_min, 8) : "", s->fitted ? number(s->inversion.figure_max, 8) : "",
                    s->fitted ? number(s->inversion.x_min, 8) : "", s->fitted ? number(s->inversion.x_max, 8) : "",
                    s->name == "repose" ? number(wall_friction, 8) : "", s->entry},
                   {});
    dem::io::Json j = dem::io::Json::object();
    j.set("target_deg", s->target);
    j.set("figure", s->column);
    j.set("varied", s->entry);
    j.set("ran", ran);
    j.set("reachable", ok);
    if (ok) j.set("calibrated_friction", s->inversion.value);
    scenes.set(s->name, j);
    const std::string what = s->name == "tilt" ? "slip angle" : "repose angle";
    if (!ran)
      line << " " << what << " " << number(s->target, 4) << " deg: not run (step A not reachable);";
    else if (ok)
      line << " " << what << " " << number(s->target, 4) << " deg -> " << s->quantity << " "
           << number(s->inversion.value, 4) << " (" << range_text(*s) << ");";
    else {
      unreachable << "anode calibrate-friction: " << what << " " << number(s->target, 4)
                  << " deg: not reachable on this grid: " << range_text(*s) << "\n";
      line << " " << what << " " << number(s->target, 4) << " deg: not reachable on this grid: " << range_text(*s)
           << ";";
    }
  }
  calibration.write(dir.file("calibration.csv"),
                    {"anode calibrate-friction: figure per sub-run and its increasing fit (isotonic "
                     "regression; empty = the run measured no angle)"});
  result.write(dir.file("result.csv"),
               {"calibrated friction = linear interpolation between the pooled points of the fit; "
                "empty if the target lies outside the fitted range (no extrapolation)"});
  dir.add_output("calibration.csv");
  dir.add_output("result.csv");
  dir.record("steps", scenes);
  dir.finish();
  std::cout << line.str() << " output: " << out.string() << '\n';
  if (!reachable) {
    std::cerr << unreachable.str();
    return 3;
  }
  return 0;
}

}  // namespace

Command calibrate_friction_command() {
  return {"calibrate-friction", "friction calibration: tilt and repose grids inverted at measured angles",
          "Step A: runs `anode tilt` over Grid/wall_friction and finds the particle-wall friction "
          "whose slip angle is Target/slip_angle_deg; step B: runs `anode repose` over "
          "Grid/particle_friction (with step A's wall friction) and finds the particle friction "
          "whose angle of repose is Target/repose_angle_deg (or, with Grid/repose_varies = "
          "rolling_friction, the rolling friction mu_r over Grid/rolling_friction at the scene's "
          "particle friction). Each grid is fitted by an increasing "
          "function (isotonic regression) and interpolated linearly; a target outside the fitted "
          "range is reported as not reachable (exit code 3), never extrapolated. Writes "
          "calibration.csv, result.csv, run.json and one folder per sub-run.",
          declare, run};
}

}  // namespace anode
