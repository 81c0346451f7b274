// @sect3{anode voids: void tracking of a packing (thesis chapter 6)}
//
// Reads a packing (the final state.h5 of a DEM scene such as `anode vbd`, or a CSV of spheres),
// fills its voids with the largest non-overlapping spheres, radius by radius from the largest
// (dem/geometry/void_tracking.h, docs/void-tracking.md), and writes the number of spheres per
// radius, the filling mass per sieve class (radius -> class by the sieve openings of
// size_fractions.csv, mass with that class's apparent density), a recipe proposed from it
// (skeleton + filling masses in weight percent), the filling spheres as VTK, and run.json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/geometry/void_tracking.h"
#include "dem/io/csv_reader.h"
#include "dem/io/csv_writer.h"
#include "dem/io/hdf5_file.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/io/vtk_writer.h"
#include "dem/particles/recipe.h"

namespace anode {

namespace {

using dealii::ParameterHandler;
namespace fs = std::filesystem;

// Radii of thesis Table 6.3 (mm), largest first.
const char* const default_radii = "1.19, 1.00, 0.84, 0.755, 0.595, 0.5, 0.4205, 0.3535, 0.2975, 0.25, 0.21, 0.177, 0.1485, 0.125, 0.105, 0.0885, 0.0745";

void declare(ParameterHandler& prm) {
  declare_output_directory(prm, "runs/voids", "Output directory.");
  prm.enter_subsection("Packing");
  declare_text(prm, "file", "runs/skel/state.h5",
               "The packing: an HDF5 state (state.h5 / checkpoint of any scene: all spheres, clump "
               "members included) or a CSV with columns x_mm, y_mm, z_mm, radius_mm.");
  declare_real(prm, "bed_height_mm", 0, 0, 1e5,
               "Height of the top plane above the floor [mm]: filling spheres stay below it. 0 = "
               "bed_height_mm of the summary.csv beside an HDF5 state (the VBD height measurement).");
  declare_choice(prm, "top_plane_column", "bed_height_mm",
                 "bed_height_mm|bed_height_mean_mm|bed_height_p10_mm|bed_height_min_mm",
                 "With bed_height_mm = 0: the column of that summary.csv that gives the top plane: "
                 "bed_height_mm (the VBD run's chosen plane), or the mean, 10th percentile or "
                 "minimum of its surface height map (docs/validation/packing.md, Bed analyses).");
  declare_text(prm, "skeleton_fraction", "-4+8", "Sieve fraction of the packing (for the recipe).");
  declare_real(prm, "skeleton_mass_g", 0, 0, 1e6,
               "Mass of the packing [g]; 0 = the sum of the body masses of an HDF5 state (a CSV "
               "input needs it).");
  prm.leave_subsection();
  prm.enter_subsection("Container");
  declare_real(prm, "diameter_mm", 37, 0, 1e5, "Inner diameter of the cylinder (axis x = y = 0) [mm]; 0 = no side wall.");
  declare_bool(prm, "floor", true,
               "A floor plane (z = 0, moved by the floor wall's displacement of an HDF5 state).");
  prm.leave_subsection();
  prm.enter_subsection("Filling");
  declare_text(prm, "radii_mm", default_radii, "Filling radii [mm], comma separated (filled largest first).");
  declare_text(prm, "size_fractions", std::string(ANODE_REFERENCE_DIR) + "/size_fractions.csv",
               "Sieve classes with apparent densities (fraction_mesh, d_min_mm, d_max_mm, "
               "apparent_density_g_cm3).");
  declare_int(prm, "max_per_radius", 0, 0, 1000000000, "Stop a radius after this many spheres (0 = no limit).");
  prm.leave_subsection();
}

std::vector<double> parse_list(const std::string& text, const std::string& entry) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) continue;
    const std::string s = item.substr(b, e - b + 1);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !(v > 0) || !std::isfinite(v))
      throw dem::InputError(entry + ": '" + s + "' is not a positive number");
    out.push_back(v);
  }
  if (out.empty()) throw dem::InputError(entry + ": no value given");
  return out;
}

struct Packing {
  std::vector<dem::geometry::Sphere> spheres;
  double floor_z = 0;      ///< floor displacement of the state [m]
  double mass = 0;         ///< body masses [kg] (HDF5)
  double bed_height = 0;   ///< from summary.csv [m], 0 if none
};

Packing read_packing(const fs::path& path, const std::string& height_column) {
  Packing p;
  if (!fs::exists(path)) throw dem::InputError("Packing/file: '" + path.string() + "' does not exist");
  const std::string ext = path.extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    const dem::io::Hdf5Reader h5(path);
    for (const char* name : {"spheres/position", "spheres/radius"})
      if (!h5.has(name)) throw dem::InputError(path.string() + ": no dataset '" + name + "' (not an anode state)");
    const auto x = h5.read_double("spheres/position");
    const auto r = h5.read_double("spheres/radius");
    if (x.size() != 3 * r.size()) throw dem::InputError(path.string() + ": spheres/position is not N x 3");
    for (std::size_t i = 0; i < r.size(); ++i) p.spheres.push_back({dem::Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]), r[i]});
    if (h5.has("walls/displacement")) {
      const auto d = h5.read_double("walls/displacement");
      if (d.size() >= 3) p.floor_z = d[2];
    }
    if (h5.has("clumps/mass"))
      for (double m : h5.read_double("clumps/mass")) p.mass += m;
    if (h5.has("spheres/clump") && h5.has("spheres/body_mass")) {
      const auto owner = h5.read_int64("spheres/clump");
      const auto bm = h5.read_double("spheres/body_mass");
      for (std::size_t i = 0; i < owner.size() && i < bm.size(); ++i)
        if (owner[i] < 0) p.mass += bm[i];  // free spheres
    }
    const fs::path summary = path.parent_path() / "summary.csv";
    if (fs::exists(summary)) {
      const dem::io::CsvFile csv(summary);
      if (csv.n_rows() > 0) {
        if (const auto c = csv.find_column(height_column)) p.bed_height = 1e-3 * csv.number(0, *c);
        else if (height_column != "bed_height_mm")
          throw dem::InputError(summary.string() + ": no column '" + height_column +
                                "' (Packing/top_plane_column; written by anode vbd since session 5)");
      }
    }
  } else if (ext == ".csv") {
    const dem::io::CsvFile csv(path);
    const std::size_t cx = csv.column("x_mm"), cy = csv.column("y_mm"), cz = csv.column("z_mm"),
                      cr = csv.column("radius_mm");
    for (std::size_t i = 0; i < csv.n_rows(); ++i) {
      const double r = csv.number(i, cr);
      if (!(r > 0)) throw dem::InputError(csv.where(i, cr) + "radius must be positive");
      p.spheres.push_back({1e-3 * dem::Vec3(csv.number(i, cx), csv.number(i, cy), csv.number(i, cz)), 1e-3 * r});
    }
  } else {
    throw dem::InputError("Packing/file: '" + path.string() + "': expected a .h5 state or a .csv of spheres");
  }
  if (p.spheres.size() < 4)
    throw dem::InputError(dem::cat("Packing/file: '", path.string(), "' holds ", p.spheres.size(),
                                   " spheres; void tracking needs at least 4"));
  return p;
}

int run(ParameterHandler& prm, const CommandContext& context) {
  const auto wall_start = std::chrono::steady_clock::now();
  // --- Read and validate everything before anything is written.
  const fs::path out_dir = read_output_directory(prm, context);
  prm.enter_subsection("Packing");
  const fs::path file = prm.get("file");
  double bed_height = 1e-3 * prm.get_double("bed_height_mm");
  const std::string height_column = prm.get("top_plane_column");
  const std::string skeleton_name = prm.get("skeleton_fraction");
  double skeleton_mass = 1e-3 * prm.get_double("skeleton_mass_g");
  prm.leave_subsection();
  prm.enter_subsection("Container");
  const double diameter = 1e-3 * prm.get_double("diameter_mm");
  const bool has_floor = prm.get_bool("floor");
  prm.leave_subsection();
  prm.enter_subsection("Filling");
  std::vector<double> radii = parse_list(prm.get("radii_mm"), "Filling/radii_mm");
  const fs::path fractions_file = prm.get("size_fractions");
  const std::size_t max_per_radius = std::size_t(prm.get_integer("max_per_radius"));
  prm.leave_subsection();
  for (auto& r : radii) r *= 1e-3;
  std::sort(radii.begin(), radii.end(), std::greater<>());
  if (std::adjacent_find(radii.begin(), radii.end()) != radii.end())
    throw dem::InputError("Filling/radii_mm: a radius is listed twice");

  const Packing packing = read_packing(file, height_column);
  const bool prm_bed_height_given = bed_height > 0;
  if (bed_height == 0) bed_height = packing.bed_height;
  if (!(bed_height > 0))
    throw dem::InputError("Packing/bed_height_mm = 0 and no summary.csv with bed_height_mm beside '" +
                          file.string() + "': give the height of the top plane");
  if (skeleton_mass == 0) skeleton_mass = packing.mass;
  if (!(skeleton_mass > 0))
    throw dem::InputError("Packing/skeleton_mass_g = 0 and the packing file holds no body masses: give the mass");

  // Sieve classes of the filling: every fraction but the skeleton's, coarsest first; a sphere of
  // diameter 2r belongs to the coarsest class whose lower opening d_min is <= 2r.
  const auto all_fractions = dem::read_size_fractions(fractions_file);
  std::vector<dem::SizeFraction> classes;
  bool skeleton_found = false;
  for (const auto& f : all_fractions) {
    if (f.name == skeleton_name) skeleton_found = true;
    else classes.push_back(f);
  }
  if (!skeleton_found)
    throw dem::InputError("Packing/skeleton_fraction: '" + skeleton_name + "' is not a fraction of " + fractions_file.string());
  std::sort(classes.begin(), classes.end(), [](const auto& a, const auto& b) { return a.d_min > b.d_min; });
  std::vector<std::size_t> class_of(radii.size());
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const double d = 2 * radii[k];
    std::size_t c = classes.size();
    for (std::size_t j = 0; j < classes.size(); ++j)
      if (classes[j].d_min <= d * (1 + 1e-9)) {
        c = j;
        break;
      }
    if (c == classes.size())
      throw dem::InputError(dem::cat("Filling/radii_mm: radius ", radii[k] * 1e3, " mm (diameter ", d * 1e3,
                                     " mm) is finer than every sieve class of ", fractions_file.string()));
    if (!(classes[c].apparent_density > 0))
      throw dem::InputError(dem::cat("Filling/radii_mm: radius ", radii[k] * 1e3, " mm falls into ",
                                     classes[c].name, ", which has no apparent density in ", fractions_file.string()));
    class_of[k] = c;
  }

  dem::geometry::VoidContainer box;
  box.has_floor = has_floor;
  box.floor_z = packing.floor_z;
  box.has_top = true;
  box.top_z = packing.floor_z + bed_height;
  box.has_cylinder = diameter > 0;
  box.cylinder_radius = 0.5 * diameter;
  dem::geometry::VoidTrackingOptions options;
  options.radii = radii;
  options.max_per_radius = max_per_radius;

  if (stop_for_check(context, dem::cat(packing.spheres.size(), " spheres in ", file.string(), ", ", radii.size(),
                                      " radii")))
    return 0;

  // --- Output directory and record.
  dem::io::RunDirectory dir(out_dir, "voids");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.record("packing_spheres", packing.spheres.size());
  dir.record("skeleton_mass_g", skeleton_mass * 1e3);
  dir.record("top_plane_height_mm", bed_height * 1e3);
  dir.record("top_plane", prm_bed_height_given ? std::string("Packing/bed_height_mm") : "summary.csv " + height_column);
  dir.record("floor_z_mm", packing.floor_z * 1e3);

  dir.start_phase("track");
  dem::io::Progress progress("voids", double(radii.size()), context.quiet);
  const bool log_lines = !context.quiet && !dem::io::Progress::stderr_is_terminal();
  const auto track_start = std::chrono::steady_clock::now();
  std::size_t logged_level = radii.size();
  const auto result = dem::geometry::track_voids(
      packing.spheres, box, options, [&](std::size_t level, std::size_t placed) {
        std::ostringstream s;
        s << "r = " << radii[level] * 1e3 << " mm: " << placed;
        progress.update(double(level), s.str());
        if (log_lines && level != logged_level) {
          const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - track_start).count();
          std::cerr << "voids: radius " << level + 1 << " / " << radii.size() << " (" << radii[level] * 1e3
                    << " mm), elapsed " << dem::io::Progress::format_duration(t) << std::endl;
          logged_level = level;
        }
      });
  progress.finish();
  const double track_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - track_start).count();
  dir.end_phase();

  // --- Tables.
  dir.start_phase("output");
  std::vector<double> class_mass(classes.size(), 0), class_count(classes.size(), 0);
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const auto& c = classes[class_of[k]];
    const double m = double(result.count[k]) * 4.0 / 3.0 * dem::pi * std::pow(radii[k], 3) * c.apparent_density;
    class_mass[class_of[k]] += m;
    class_count[class_of[k]] += double(result.count[k]);
  }
  dem::io::CsvTable counts_named({"fraction_mesh", "radius_mm", "count", "mass_g", "seconds"});
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const auto& c = classes[class_of[k]];
    const double m = double(result.count[k]) * 4.0 / 3.0 * dem::pi * std::pow(radii[k], 3) * c.apparent_density;
    counts_named.add_row({c.name}, {radii[k] * 1e3, double(result.count[k]), m * 1e3, result.seconds[k]});
  }
  double filling_total = 0;
  for (double m : class_mass) filling_total += m;
  dem::io::CsvTable mass({"fraction_mesh", "d_min_mm", "d_max_mm", "apparent_density_g_cm3", "spheres",
                          "filling_mass_g", "wt_pct_of_skeleton"});
  for (std::size_t j = 0; j < classes.size(); ++j) {
    bool used = false;
    for (std::size_t k = 0; k < radii.size(); ++k) used = used || class_of[k] == j;
    if (!used) continue;
    mass.add_row({classes[j].name}, {classes[j].d_min * 1e3, classes[j].d_max * 1e3, classes[j].apparent_density * 1e-3,
                                     class_count[j], class_mass[j] * 1e3, 100 * class_mass[j] / skeleton_mass});
  }
  const double total = skeleton_mass + filling_total;
  dem::io::CsvTable recipe({"fraction_mesh", "mass_g", "wt_pct"});
  recipe.add_row({skeleton_name}, {skeleton_mass * 1e3, 100 * skeleton_mass / total});
  for (std::size_t j = 0; j < classes.size(); ++j) {
    bool used = false;
    for (std::size_t k = 0; k < radii.size(); ++k) used = used || class_of[k] == j;
    if (used) recipe.add_row({classes[j].name}, {class_mass[j] * 1e3, 100 * class_mass[j] / total});
  }
  const std::string source = "anode voids: " + file.string();
  counts_named.write(dir.file("counts.csv"), {source, "filling spheres per radius, largest first; mass with the class's apparent density; seconds = wall time of that radius"});
  mass.write(dir.file("filling_mass.csv"), {source, "class of a sphere: the coarsest non-skeleton fraction with d_min <= 2 r"});
  recipe.write(dir.file("recipe.csv"), {source, "proposed recipe: the skeleton plus the filling mass of each class (weight %)"});
  std::vector<dem::Vec3> centres;
  std::vector<double> radius;
  std::vector<int> level, cls;
  for (std::size_t i = 0; i < result.filling.size(); ++i) {
    centres.push_back(result.filling[i].centre);
    radius.push_back(result.filling[i].radius);
    level.push_back(int(result.radius_index[i]));
    cls.push_back(int(class_of[result.radius_index[i]]));
  }
  dem::io::VtuWriter vtu(centres);
  vtu.add_point_scalar("radius", radius);
  vtu.add_point_integer("radius_index", level);
  vtu.add_point_integer("class_index", cls);
  vtu.write(dir.file("filling.vtu"));
  for (const char* f : {"counts.csv", "filling_mass.csv", "recipe.csv", "filling.vtu"}) dir.add_output(f);
  const double wall_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  dir.record("filling_spheres", result.filling.size());
  dir.record("filling_mass_g", filling_total * 1e3);
  dir.record("holes_tested", result.holes_tested);
  dir.record("placements_tested", result.placements_tested);
  dir.record("track_wall_time_s", track_seconds);
  dir.record("wall_time_s", wall_total);
  dir.finish();

  std::cout << std::setprecision(4) << "anode voids: " << packing.spheres.size() << " packing spheres, "
            << skeleton_mass * 1e3 << " g of " << skeleton_name << ", top plane " << bed_height * 1e3
            << " mm above the floor\n  radius_mm  count  class\n";
  for (std::size_t k = 0; k < radii.size(); ++k)
    std::cout << "  " << std::setw(8) << radii[k] * 1e3 << ' ' << std::setw(8) << result.count[k] << "  "
              << classes[class_of[k]].name << '\n';
  std::cout << "  filling mass per class [g]:";
  for (std::size_t j = 0; j < classes.size(); ++j)
    if (class_count[j] > 0 || class_mass[j] > 0) std::cout << ' ' << classes[j].name << ' ' << class_mass[j] * 1e3;
  std::cout << "\n  proposed recipe [wt %]: " << skeleton_name << ' ' << 100 * skeleton_mass / total;
  for (std::size_t j = 0; j < classes.size(); ++j)
    if (class_mass[j] > 0) std::cout << ", " << classes[j].name << ' ' << 100 * class_mass[j] / total;
  std::cout << "\n  " << result.filling.size() << " filling spheres in " << std::setprecision(3) << track_seconds
            << " s wall time\n  output: " << dir.path().string() << '\n';
  return 0;
}

}  // namespace

Command voids_command() {
  return {"voids", "void tracking: fill a packing's voids with the largest spheres, radius by radius",
          "Reads a packing (state.h5 of a DEM scene, e.g. the VBD skeleton, or a CSV of spheres), "
          "fills its voids inside the cylinder below the top plane with the largest non-overlapping "
          "spheres, largest radius first (thesis chapter 6; candidate holes from CGAL's regular "
          "triangulation and the Apollonius problem, see docs/void-tracking.md), and writes "
          "counts.csv (spheres per radius), filling_mass.csv (mass per sieve class with its "
          "apparent density), recipe.csv (skeleton + filling in weight %), filling.vtu and run.json.",
          declare, run};
}

}  // namespace anode
