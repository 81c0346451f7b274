// @sect3{anode vbd-predict: VBD of multi-fraction recipes from DEM mono-fraction runs + CPM}
//
// The prediction protocol of docs/validation/packing.md ("Multi-fraction recipes: the
// prediction protocol"). Input: `anode vbd` runs of the coarse fraction -4+8 in the 37 mm
// cylinder (several seeds, at least two sample masses). From them models::mono_fraction_inputs
// measures the end deficit, the side-wall ratio and the unbounded packing density phi_inf per
// run; every recipe class gets phi_inf (same shapes and relative size distribution), and
//   - method "dem_cpm": CPM (K = 4.75) with the 100 g test's side-wall and end effects put back,
//   - method "cpm": CPM with the same phi_inf, no container effects,
// each evaluated per run; the CSV gives the mean and the sample standard deviation over runs.
// The S5 skeleton (100 % -4+8, measured 0.786 g/cm3) is evaluated the same way as the check.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <sstream>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/atomic_file.h"
#include "dem/io/csv_reader.h"
#include "dem/io/run_directory.h"
#include "dem/particles/recipe.h"
#include "models/vbd_prediction.h"

namespace anode {

namespace {

using dealii::ParameterHandler;

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/vbd-predict", "Run directory (run.json, inputs.csv, all rows).");
  prm.enter_subsection("Output");
  declare_text(prm, "predictions", "predictions/vbd_recipes.csv",
               "The prediction file (recipe,vbd_g_cm3,vbd_std_g_cm3,method); refused if it exists, "
               "unless append is set.");
  declare_text(prm, "method_suffix", "",
               "Appended to the method names (dem_cpm<suffix>, cpm<suffix>): a later model, e.g. "
               "DEM runs with other settings, gets methods of its own.");
  declare_bool(prm, "append", false,
               "Add the rows to an existing prediction file instead of creating it. The existing "
               "bytes are kept as they are; refused if the file is missing, has another header, or "
               "already holds a row of one of the new method names.");
  prm.leave_subsection();
  prm.enter_subsection("Input");
  declare_text(prm, "runs", "", "Comma-separated `anode vbd` run directories of the reference fraction.");
  declare_text(prm, "fraction", "-4+8", "Sieve fraction of those runs.");
  declare_text(prm, "reference_directory", ANODE_REFERENCE_DIR,
               "Directory with recipes.csv and size_fractions.csv.");
  prm.leave_subsection();
  prm.enter_subsection("Prediction");
  declare_text(prm, "recipes", "S1, S2, S3, S4, Standard", "Recipes of recipes.csv to predict.");
  declare_real(prm, "sample_mass_g", 100, 1e-3, 1e5, "Laboratory test mass [g] (ASTM D4292: 100 g).");
  declare_real(prm, "container_diameter_mm", 37, 1, 1e4, "Cylinder inner diameter [mm] (runs and test).");
  declare_real(prm, "compaction_index", 4.75, 0.1, 1e3, "De Larrard's K (vibration: 4.75).");
  prm.leave_subsection();
}

struct Stat {
  double mean = 0, sd = 0;
};
Stat stat(const std::vector<double>& v) {
  Stat s;
  for (double x : v) s.mean += x;
  s.mean /= double(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / double(v.size() - 1)) : 0;
  return s;
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const std::filesystem::path out_dir = read_output_directory(prm, context);
  prm.enter_subsection("Output");
  const std::filesystem::path prediction_file = prm.get("predictions");
  const std::string suffix = prm.get("method_suffix");
  const bool append = prm.get_bool("append");
  prm.leave_subsection();
  const std::string method_dem_cpm = "dem_cpm" + suffix, method_cpm = "cpm" + suffix;
  prm.enter_subsection("Input");
  const std::vector<std::string> run_dirs = split_list(prm.get("runs"));
  const std::string fraction = prm.get("fraction");
  const std::filesystem::path ref = prm.get("reference_directory");
  prm.leave_subsection();
  prm.enter_subsection("Prediction");
  const std::vector<std::string> recipe_names = split_list(prm.get("recipes"));
  models::PredictionSettings settings;
  settings.sample_mass = 1e-3 * prm.get_double("sample_mass_g");
  settings.container_diameter = 1e-3 * prm.get_double("container_diameter_mm");
  settings.compaction_index = prm.get_double("compaction_index");
  prm.leave_subsection();

  // --- Read and validate everything before anything is written.
  if (run_dirs.size() < 3)
    throw dem::InputError(dem::cat("Input/runs: ", run_dirs.size(), " run directories; the protocol needs at least 3"));
  const std::string header = "recipe,vbd_g_cm3,vbd_std_g_cm3,method";
  std::string existing;  // the prediction file's bytes when appending
  if (!prediction_file.empty() && !append && std::filesystem::exists(prediction_file))
    throw dem::InputError(dem::cat("Output/predictions: ", prediction_file.string(),
                                   " exists; a prediction file is written once and never replaced "
                                   "(a new model adds rows: Output/append = true with a new method_suffix)"));
  if (append) {
    if (prediction_file.empty() || !std::filesystem::exists(prediction_file))
      throw dem::InputError(dem::cat("Output/append: the prediction file '", prediction_file.string(),
                                     "' does not exist"));
    const dem::io::CsvFile f(prediction_file);
    const std::vector<std::string> expected = {"recipe", "vbd_g_cm3", "vbd_std_g_cm3", "method"};
    if (f.header() != expected)
      throw dem::InputError(dem::cat(prediction_file.string(), ": expected the header '", header, "'"));
    const std::size_t m = f.column("method");
    for (std::size_t k = 0; k < f.n_rows(); ++k)
      if (f.text(k, m) == method_dem_cpm || f.text(k, m) == method_cpm)
        throw dem::InputError(dem::cat(f.where(k, m), "method '", f.text(k, m),
                                       "' is already predicted; its rows are never replaced (choose "
                                       "another Output/method_suffix)"));
    std::ifstream in(prediction_file, std::ios::binary);
    existing.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!existing.empty() && existing.back() != '\n') existing += '\n';
  }
  const dem::GrainCatalogue catalogue = dem::read_grain_catalogue(ref);
  const dem::SizeFraction& ref_fraction = catalogue.fraction(fraction);
  const double d_ref = std::sqrt(ref_fraction.d_min * ref_fraction.d_max);
  std::vector<models::VbdRun> runs;
  for (const auto& d : run_dirs) {
    const dem::io::CsvFile f(std::filesystem::path(d) / "summary.csv");
    if (f.n_rows() != 1) throw dem::InputError(dem::cat(f.path().string(), ": expected one row, found ", f.n_rows()));
    const double scale = f.number(0, f.column("diameter_scale"));
    if (scale != 1) throw dem::InputError(dem::cat(f.where(0, f.column("diameter_scale")), "expected 1 (a run at true size)"));
    models::VbdRun r;
    r.sample_mass = 1e-3 * f.number(0, f.column("sample_mass_g"));
    r.bed_height = 1e-3 * f.number(0, f.column("bed_height_mm"));
    r.solid_fraction_whole = f.number(0, f.column("solid_fraction_whole"));
    r.solid_fraction_inner = f.number(0, f.column("solid_fraction_inner"));
    r.apparent_density = ref_fraction.apparent_density;
    r.container_diameter = settings.container_diameter;
    runs.push_back(r);
  }
  const models::MonoFractionInputs inputs = models::mono_fraction_inputs(runs, d_ref);
  const auto recipes = dem::read_recipes(ref / "recipes.csv");
  std::vector<models::RecipeClasses> classes;
  std::vector<std::string> names = recipe_names;
  names.push_back("S5");  // the skeleton check (measured)
  for (const auto& name : names) {
    const dem::Recipe& r = dem::find_recipe(recipes, name);
    models::RecipeClasses c;
    c.name = name;
    double sum = 0;
    for (const auto& comp : r.components) sum += comp.mass_fraction;
    for (const auto& comp : r.components) {
      const dem::SizeFraction& f = catalogue.fraction(comp.fraction);
      if (!(f.apparent_density > 0))
        throw dem::InputError(dem::cat("recipe ", name, ": fraction ", f.name, " has no apparent density"));
      c.fraction.push_back(f.name);
      c.mass_fraction.push_back(comp.mass_fraction / sum);
      c.apparent_density.push_back(f.apparent_density);
      c.diameter.push_back(std::sqrt(f.d_min * f.d_max));
    }
    classes.push_back(c);
  }

  if (stop_for_check(context, dem::cat(runs.size(), " vbd runs, ", recipe_names.size(), " recipe(s)"))) return 0;

  // --- Evaluate per run.
  struct Row {
    std::string recipe, method;
    Stat vbd;
    std::vector<double> per_run;
  };
  std::vector<Row> rows;
  for (const auto& c : classes) {
    Row a{c.name, method_dem_cpm, {}, {}}, b{c.name, method_cpm, {}, {}};
    for (std::size_t k = 0; k < runs.size(); ++k) {
      a.per_run.push_back(1e-3 * models::predict_vbd_dem_cpm(c, inputs.unbounded_density[k], inputs.wall_ratio[k],
                                                             inputs.end_deficit, d_ref, settings));
      b.per_run.push_back(1e-3 * models::predict_vbd_cpm(c, inputs.unbounded_density[k], settings));
    }
    a.vbd = stat(a.per_run);
    b.vbd = stat(b.per_run);
    rows.push_back(a);
    rows.push_back(b);
  }
  std::vector<double> skeleton_direct;
  for (std::size_t k = 0; k < runs.size(); ++k)
    skeleton_direct.push_back(1e-3 * models::mono_fraction_test_vbd(inputs.bulk_density[k], inputs.end_deficit,
                                                                    ref_fraction.apparent_density, settings));
  const Stat skel = stat(skeleton_direct);

  // --- Output.
  dem::io::RunDirectory dir(out_dir, "vbd-predict");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.record("end_deficit_mm", inputs.end_deficit * 1e3);
  dir.record("reference_diameter_mm", d_ref * 1e3);
  dem::io::write_atomically(dir.file("inputs.csv"), [&](std::ostream& o) {
    o << "# anode vbd-predict: mono-fraction inputs per run (" << fraction << "), end deficit delta = "
      << std::setprecision(6) << inputs.end_deficit * 1e3 << " mm\n";
    o << "run,sample_mass_g,bed_height_mm,phi_whole,phi_inner,phi_b,wall_ratio,phi_inf,skeleton_test_vbd_g_cm3\n";
    for (std::size_t k = 0; k < runs.size(); ++k)
      o << run_dirs[k] << ',' << runs[k].sample_mass * 1e3 << ',' << runs[k].bed_height * 1e3 << ','
        << runs[k].solid_fraction_whole << ',' << runs[k].solid_fraction_inner << ',' << inputs.bulk_density[k]
        << ',' << inputs.wall_ratio[k] << ',' << inputs.unbounded_density[k] << ',' << skeleton_direct[k] << '\n';
  });
  dem::io::write_atomically(dir.file("all_rows.csv"), [&](std::ostream& o) {
    o << "# anode vbd-predict: every recipe incl. the S5 skeleton check; per-run values\n";
    o << "recipe,method,vbd_g_cm3,vbd_std_g_cm3";
    for (std::size_t k = 0; k < runs.size(); ++k) o << ",run" << k;
    o << '\n' << std::setprecision(6);
    for (const auto& r : rows) {
      o << r.recipe << ',' << r.method << ',' << r.vbd.mean << ',' << r.vbd.sd;
      for (double v : r.per_run) o << ',' << v;
      o << '\n';
    }
    o << "S5,dem_direct," << skel.mean << ',' << skel.sd;
    for (double v : skeleton_direct) o << ',' << v;
    o << '\n';
  });
  dir.add_output("inputs.csv");
  dir.add_output("all_rows.csv");
  if (!prediction_file.empty()) {
    if (prediction_file.has_parent_path()) std::filesystem::create_directories(prediction_file.parent_path());
    dem::io::write_atomically(prediction_file, [&](std::ostream& o) {
      if (append)
        o << existing;
      else
        o << header << '\n';
      o << std::fixed << std::setprecision(4);
      for (const auto& r : rows)
        if (r.recipe != "S5") o << r.recipe << ',' << r.vbd.mean << ',' << r.vbd.sd << ',' << r.method << '\n';
    });
    dir.record("predictions", prediction_file.string());
  }
  dir.finish();

  std::cout << std::setprecision(4) << "anode vbd-predict: " << runs.size() << " runs of " << fraction
            << ", end deficit " << inputs.end_deficit * 1e3 << " mm\n";
  for (std::size_t k = 0; k < runs.size(); ++k)
    std::cout << "  " << run_dirs[k] << ": phi_b " << inputs.bulk_density[k] << ", wall ratio "
              << inputs.wall_ratio[k] << ", phi_inf " << inputs.unbounded_density[k] << '\n';
  std::cout << "  S5 skeleton at " << settings.sample_mass * 1e3 << " g: direct " << skel.mean << " +- " << skel.sd
            << " g/cm3 (measured 0.786)\n";
  for (const auto& r : rows)
    std::cout << "  " << std::setw(9) << std::left << r.recipe << std::setw(8) << r.method << std::right << ' '
              << r.vbd.mean << " +- " << r.vbd.sd << " g/cm3\n";
  std::cout << "  output: " << dir.path().string();
  if (!prediction_file.empty()) std::cout << ", " << prediction_file.string();
  std::cout << '\n';
  return 0;
}

}  // namespace

Command vbd_predict_command() {
  return {"vbd-predict", "VBD of multi-fraction recipes from DEM mono-fraction runs and de Larrard's CPM",
          "Reads `anode vbd` runs of the coarse fraction (several seeds, two or more sample masses), "
          "measures the end deficit, side-wall ratio and unbounded packing density, and predicts the "
          "100 g VBD test of each recipe with the compressible packing model (methods dem_cpm: with "
          "the container effects of the test; cpm: without). Writes the prediction file once "
          "(refused if it exists), inputs.csv, all_rows.csv and run.json.",
          declare, run};
}

}  // namespace anode
