// @sect3{anode shapes generate / anode shapes convert: the coke grain shape library}
//
// `anode shapes generate` writes a library of irregular, crushed-grain-like closed meshes with a
// prescribed (uniform) sphericity distribution as binary STL, one folder per sieve fraction
// (meshes/coke/<fraction>/grain_NNN.stl, millimetres), with a table of each grain's sphericity,
// elongation and size. `anode shapes convert` turns a mesh or a folder of meshes (the user's own
// scans) into sphere clumps with a chosen number of spheres or a volume tolerance and reports per
// shape the volume error, the Wadell sphericity of mesh and clump and the sphere count; its
// clumps.csv / shapes.csv load with dem::read_clump_library (see docs/shapes.md). The commands are
// registered as shapes-generate and shapes-convert; main.cc also accepts the two-word form.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/geometry/clump_fit.h"
#include "dem/geometry/grain_shapes.h"
#include "dem/geometry/mesh_io.h"
#include "dem/io/csv_writer.h"
#include "dem/io/progress.h"
#include "dem/io/run_directory.h"
#include "dem/particles/recipe.h"

namespace anode {

namespace {

using dealii::ParameterHandler;
namespace fs = std::filesystem;

std::filesystem::path output_directory(ParameterHandler& prm, const CommandContext& context) {
  prm.enter_subsection("Output");
  const std::string dir = prm.get("directory");
  prm.leave_subsection();
  return context.output.empty() ? fs::path(dir) : context.output;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

struct Stats {
  double mean = 0, sd = 0, min = 0, p10 = 0, median = 0, p90 = 0, max = 0;
};

Stats statistics(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x / v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / (v.size() - 1)) : 0;
  auto q = [&](double p) {  // linear interpolation between order statistics
    const double r = p * (v.size() - 1);
    const std::size_t k = std::size_t(std::floor(r));
    return k + 1 < v.size() ? v[k] + (r - k) * (v[k + 1] - v[k]) : v.back();
  };
  s.min = v.front(), s.p10 = q(0.1), s.median = q(0.5), s.p90 = q(0.9), s.max = v.back();
  return s;
}

// @sect4{shapes generate}

void declare_generate(ParameterHandler& prm) {
  prm.enter_subsection("Output");
  declare_text(prm, "directory", "meshes/coke", "Library root; one folder per fraction.");
  prm.leave_subsection();
  prm.enter_subsection("Library");
  declare_text(prm, "fractions", "-4+8, -8+14, -14+30, -30+50, -50+100",
               "Sieve fractions (US mesh, comma separated); one folder each.");
  declare_int(prm, "shapes_per_fraction", 60, 1, 100000, "Grains per fraction (thesis: 60).");
  declare_real(prm, "sphericity_min", 0.60, 0.3, 1, "Lower end of the uniform target range.");
  declare_real(prm, "sphericity_max", 0.90, 0.3, 1, "Upper end of the uniform target range.");
  declare_choice(prm, "size", "fraction", "fraction|unit",
                 "fraction: volume-equivalent diameter = geometric mean of the sieve openings "
                 "[mm]; unit: 1 mm. Clumps are resized per body at run time either way.");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the library.");
  prm.leave_subsection();
  const dem::geometry::GrainShapeParameters d;
  prm.enter_subsection("Shape");
  declare_int(prm, "vertices", d.n_vertices, 12, 100000, "Mesh vertices; triangles = 2 n - 4.");
  declare_int(prm, "min_cuts", d.min_cuts, 0, 1000, "Fewest fracture planes.");
  declare_int(prm, "max_cuts", d.max_cuts, 0, 1000, "Most fracture planes.");
  declare_real(prm, "cut_depth_min", d.cut_depth_min, 0.01, 1, "Plane distance / ball radius, lower bound.");
  declare_real(prm, "cut_depth_max", d.cut_depth_max, 0.01, 1, "Plane distance / ball radius, upper bound.");
  declare_real(prm, "roughness", d.roughness, 0, 0.49, "Relative amplitude of the surface bumps.");
  declare_int(prm, "bumps", d.n_bumps, 0, 1000, "Number of bumps.");
  declare_real(prm, "bump_width", d.bump_width, 0.01, 3.14, "Angular width of a bump [rad].");
  declare_real(prm, "flatness_min", d.flatness_min, 0, 1, "Middle axis = s^gamma, gamma lower bound.");
  declare_real(prm, "flatness_max", d.flatness_max, 0, 1, "gamma upper bound.");
  declare_real(prm, "max_elongation", d.max_elongation, 1, 100, "Largest stretch s tried.");
  prm.leave_subsection();
}

int run_generate(ParameterHandler& prm, const CommandContext& context) {
  // --- Read and check everything before writing.
  const fs::path root = output_directory(prm, context);
  prm.enter_subsection("Library");
  const auto names = split_list(prm.get("fractions"));
  const int n = int(prm.get_integer("shapes_per_fraction"));
  const double psi_min = prm.get_double("sphericity_min"), psi_max = prm.get_double("sphericity_max");
  const bool unit_size = prm.get("size") == "unit";
  const std::uint64_t seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();
  dem::geometry::GrainShapeParameters p;
  prm.enter_subsection("Shape");
  p.n_vertices = int(prm.get_integer("vertices"));
  p.min_cuts = int(prm.get_integer("min_cuts"));
  p.max_cuts = int(prm.get_integer("max_cuts"));
  p.cut_depth_min = prm.get_double("cut_depth_min");
  p.cut_depth_max = prm.get_double("cut_depth_max");
  p.roughness = prm.get_double("roughness");
  p.n_bumps = int(prm.get_integer("bumps"));
  p.bump_width = prm.get_double("bump_width");
  p.flatness_min = prm.get_double("flatness_min");
  p.flatness_max = prm.get_double("flatness_max");
  p.max_elongation = prm.get_double("max_elongation");
  prm.leave_subsection();
  if (names.empty()) throw dem::InputError("Library/fractions: no fraction given");
  if (psi_min > psi_max)
    throw dem::InputError(dem::cat("Library/sphericity_min = ", psi_min, " exceeds sphericity_max = ", psi_max));
  if (p.min_cuts > p.max_cuts) throw dem::InputError("Shape/min_cuts exceeds Shape/max_cuts");
  if (p.cut_depth_min > p.cut_depth_max) throw dem::InputError("Shape/cut_depth_min exceeds cut_depth_max");
  if (p.flatness_min > p.flatness_max) throw dem::InputError("Shape/flatness_min exceeds flatness_max");
  std::vector<dem::SizeFraction> fractions;
  for (const auto& name : names) {
    try {
      fractions.push_back(dem::fraction_from_sieves(name, 0));
    } catch (const dem::InputError& e) {
      throw dem::InputError("Library/fractions: '" + name + "': " + e.what());
    }
  }

  if (stop_for_check(context, dem::cat(n, " shapes for each of ", fractions.size(), " fraction(s)"))) return 0;

  // --- Generate all grains first (nothing is written if any fails).
  dem::io::Progress progress("shapes generate", double(n) * fractions.size(), context.quiet);
  std::vector<std::vector<dem::geometry::GrainShape>> libraries;
  for (std::size_t f = 0; f < fractions.size(); ++f) {
    libraries.push_back(dem::geometry::generate_grain_library(n, psi_min, psi_max,
                                                              seed * 7919 + f + 1, p));
    progress.update(double(n) * (f + 1));
  }
  progress.finish();

  dem::io::RunDirectory dir(root, "shapes-generate");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(seed);
  dir.start_phase("write");
  dem::io::CsvTable summary({"fraction", "n_shapes", "equivalent_diameter_mm", "triangles",
                             "psi_mean", "psi_sd", "psi_min", "psi_p10", "psi_median",
                             "psi_p90", "psi_max", "elongation_mean", "n_target_missed"});
  std::cout << "anode shapes generate: " << n << " grains per fraction, target sphericity uniform in ["
            << psi_min << ", " << psi_max << "]\n"
            << "  fraction   d_eq [mm]  psi mean   sd     min    median  max    s mean  missed\n";
  std::size_t total_bytes = 0;
  for (std::size_t f = 0; f < fractions.size(); ++f) {
    const auto& frac = fractions[f];
    const double d_mm = unit_size ? 1.0 : 1e3 * std::sqrt(frac.d_min * frac.d_max);
    const fs::path folder = root / frac.name;
    fs::create_directories(folder);
    dem::io::CsvTable table({"index", "file", "target_sphericity", "sphericity", "elongation",
                             "flatness_exponent", "cuts", "triangles", "volume_mm3", "area_mm2",
                             "equivalent_diameter_mm", "feature_draws"});
    std::vector<double> psi, elongation;
    int missed = 0;
    for (int i = 0; i < n; ++i) {
      const auto& g = libraries[f][std::size_t(i)];
      char file[32];
      std::snprintf(file, sizeof file, "grain_%03d.stl", i);
      dem::geometry::TriangleMesh mesh = g.mesh;
      mesh.scale(d_mm);
      dem::geometry::write_binary_stl(mesh, folder / file);
      total_bytes += std::size_t(fs::file_size(folder / file));
      table.add_row({std::to_string(i), file},
                    {g.target_sphericity, g.sphericity, g.elongation, g.flatness_exponent,
                     double(g.n_cuts), double(mesh.n_triangles()), mesh.volume(), mesh.area(),
                     mesh.equivalent_diameter(), double(g.attempts)});
      psi.push_back(g.sphericity);
      elongation.push_back(g.elongation);
      missed += !g.reached;
    }
    table.write(folder / "grains.csv",
                {"anode shapes generate: grains of " + frac.name + " (binary STL, millimetres)",
                 "sphericity = pi^(1/3) (6V)^(2/3) / A of the mesh; elongation = stretch s"});
    const Stats s = statistics(psi), e = statistics(elongation);
    summary.add_row({frac.name},
                    {double(n), d_mm, double(libraries[f][0].mesh.n_triangles()), s.mean, s.sd,
                     s.min, s.p10, s.median, s.p90, s.max, e.mean, double(missed)});
    std::cout << std::fixed << std::setprecision(3) << "  " << std::left << std::setw(10)
              << frac.name << std::right << std::setw(8) << d_mm << "   " << s.mean << "   "
              << s.sd << "  " << s.min << "  " << s.median << "   " << s.max << "  "
              << std::setw(6) << e.mean << "  " << missed << '\n';
    dir.add_output(frac.name + "/grains.csv");
  }
  summary.write(root / "sphericity.csv", {"anode shapes generate: sphericity distribution per fraction"});
  dir.add_output("sphericity.csv");
  dir.record("fractions", double(fractions.size()));
  dir.record("shapes_per_fraction", n);
  dir.record("stl_bytes_total", double(total_bytes));
  dir.finish();
  std::cout << "  " << n * fractions.size() << " STL files, " << total_bytes / 1024
            << " KiB in total; output: " << root.string() << '\n';
  return 0;
}

// @sect4{shapes convert}

void declare_convert(ParameterHandler& prm) {
  prm.enter_subsection("Output");
  declare_text(prm, "directory", "runs/shapes-convert", "Where clumps.csv and shapes.csv go.");
  prm.leave_subsection();
  prm.enter_subsection("Input");
  declare_text(prm, "meshes", "meshes/coke/-4+8",
               "A mesh file (STL, OBJ, PLY, OFF) or a directory of them.");
  declare_real(prm, "unit_mm", 1, 1e-9, 1e9, "Length of one mesh coordinate unit [mm].");
  prm.leave_subsection();
  const dem::geometry::ClumpFitOptions d;
  prm.enter_subsection("Fit");
  declare_choice(prm, "mode", "count", "count|tolerance",
                 "count: exactly 'spheres' spheres; tolerance: add spheres until the volume "
                 "deficit is at most 'tolerance' (or max_spheres is reached).");
  declare_int(prm, "spheres", d.n_spheres, 1, 100000, "Spheres per clump (count mode).");
  declare_real(prm, "tolerance", d.tolerance, 1e-4, 0.99, "Allowed relative volume deficit.");
  declare_int(prm, "max_spheres", d.max_spheres, 1, 100000, "Cap in tolerance mode.");
  declare_int(prm, "volume_samples", d.volume_samples, 100, 10000000, "Interior sample points.");
  declare_int(prm, "candidates", d.candidates, 1, 10000000, "Candidate sphere centres.");
  declare_int(prm, "area_points", d.area_points, 10, 10000000, "Points per sphere for the union area.");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the sample jitter.");
  prm.leave_subsection();
}

int run_convert(ParameterHandler& prm, const CommandContext& context) {
  const fs::path root = output_directory(prm, context);
  prm.enter_subsection("Input");
  const fs::path input = prm.get("meshes");
  const double unit = 1e-3 * prm.get_double("unit_mm");
  prm.leave_subsection();
  dem::geometry::ClumpFitOptions o;
  prm.enter_subsection("Fit");
  o.mode = prm.get("mode") == "count" ? dem::geometry::ClumpFitOptions::Mode::count
                                      : dem::geometry::ClumpFitOptions::Mode::tolerance;
  o.n_spheres = int(prm.get_integer("spheres"));
  o.tolerance = prm.get_double("tolerance");
  o.max_spheres = int(prm.get_integer("max_spheres"));
  o.volume_samples = int(prm.get_integer("volume_samples"));
  o.candidates = int(prm.get_integer("candidates"));
  o.area_points = int(prm.get_integer("area_points"));
  o.seed = std::uint64_t(prm.get_integer("seed"));
  prm.leave_subsection();

  // --- Collect and check the inputs, fit everything, then write.
  std::vector<fs::path> files;
  if (fs::is_directory(input)) {
    for (const auto& e : fs::directory_iterator(input)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (e.is_regular_file() && (ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".off"))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw dem::InputError("Input/meshes = " + input.string() + ": no *.stl, *.obj, *.ply or *.off files");
  } else if (fs::is_regular_file(input)) {
    files.push_back(input);
  } else {
    throw dem::InputError("Input/meshes = " + input.string() + ": no such file or directory");
  }
  std::vector<dem::geometry::TriangleMesh> meshes;
  for (const auto& f : files) meshes.push_back(dem::geometry::read_mesh(f, unit));
  if (stop_for_check(context, dem::cat(files.size(), " mesh(es) read from ", input.string()))) return 0;

  dem::io::Progress progress("shapes convert", double(files.size()), context.quiet);
  dem::ClumpLibrary library;
  std::vector<dem::geometry::ClumpFit> fits;
  for (std::size_t k = 0; k < files.size(); ++k) {
    fits.push_back(dem::geometry::fit_clump(meshes[k], o, files[k].string()));
    fits.back().record.name = files[k].stem().string();
    library.shapes.push_back(fits.back().record);
    progress.update(double(k + 1));
  }
  progress.finish();

  dem::io::RunDirectory dir(root, "shapes-convert");
  dir.set_inputs(parameters_as_json(prm), context.parameter_file);
  dir.set_seed(o.seed);
  dir.start_phase("write");
  dem::write_clump_library(library, dir.path());
  std::cout << "anode shapes convert: " << files.size() << " meshes from " << input.string() << " ("
            << (o.mode == dem::geometry::ClumpFitOptions::Mode::count
                    ? dem::cat(o.n_spheres, " spheres each")
                    : dem::cat("volume tolerance ", o.tolerance))
            << ")\n  shape          spheres  volume error  psi mesh  psi clump\n";
  std::vector<double> err, psi_mesh, psi_clump, count;
  int missed = 0;
  for (const auto& f : fits) {
    const auto& r = f.record;
    err.push_back(r.volume_error());
    psi_mesh.push_back(r.mesh_sphericity);
    psi_clump.push_back(r.clump_sphericity);
    count.push_back(double(f.n_spheres()));
    missed += !f.tolerance_met;
    std::cout << "  " << std::left << std::setw(14) << r.name << std::right << std::setw(7)
              << f.n_spheres() << std::fixed << std::setprecision(4) << std::setw(13)
              << r.volume_error() << std::setw(10) << r.mesh_sphericity << std::setw(10)
              << r.clump_sphericity << '\n';
  }
  const Stats e = statistics(err), pm = statistics(psi_mesh), pc = statistics(psi_clump),
              c = statistics(count);
  std::cout << std::setprecision(4) << "  mean: " << c.mean << " spheres, volume error " << e.mean
            << " (min " << e.min << ", max " << e.max << "), psi mesh " << pm.mean
            << ", psi clump " << pc.mean << '\n';
  if (missed) std::cout << "  " << missed << " shapes did not meet the tolerance within max_spheres\n";
  std::cout << "  output: " << dir.path().string() << '\n';
  dir.record("shapes", double(fits.size()));
  dir.record("mean_spheres", c.mean);
  dir.record("mean_volume_error", e.mean);
  dir.record("mean_mesh_sphericity", pm.mean);
  dir.record("mean_clump_sphericity", pc.mean);
  dir.record("tolerance_missed", missed);
  dir.add_output("clumps.csv");
  dir.add_output("shapes.csv");
  dir.finish();
  return missed ? 4 : 0;
}

}  // namespace

Command shapes_generate_command() {
  return {"shapes-generate", "write the coke grain shape library (binary STL per fraction)",
          "Generates irregular, crushed-grain-like closed meshes (a rough ball cut by random "
          "fracture planes and stretched) whose Wadell sphericities are uniform in a chosen "
          "range, as binary STL in <directory>/<fraction>/grain_NNN.stl (millimetres), with "
          "grains.csv per fraction and sphericity.csv (the distribution per fraction). "
          "Deterministic for a seed.",
          declare_generate, run_generate};
}

Command shapes_convert_command() {
  return {"shapes-convert", "STL (or OBJ/PLY/OFF) grain meshes -> sphere clumps, with a fit report",
          "Approximates each closed mesh by inscribed spheres (greedy maximal coverage of "
          "medial-axis candidates), with a fixed number of spheres or until a volume tolerance "
          "is met, and writes clumps.csv (members in the principal frame, metres) and shapes.csv "
          "(mass properties, volume error, Wadell sphericity of mesh and clump, sphere count), "
          "loadable with dem::read_clump_library. Exit code 4 if a tolerance was not met.",
          declare_convert, run_convert};
}

}  // namespace anode
