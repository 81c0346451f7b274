#include "common/grain_sample.h"

#include "common/parameters.h"
#include "common/scene_parameters.h"
#include "dem/core/error.h"
#include <filesystem>
#include <map>

#include "dem/particles/clump_library.h"
#include "dem/particles/clump_shapes.h"

namespace anode {

using dealii::ParameterHandler;

void declare_grain_sample(ParameterHandler& prm, double sample_mass_g,
                          const std::string& default_recipe, const std::string& default_fraction) {
  prm.enter_subsection("Sample");
  declare_text(prm, "reference_directory", ANODE_REFERENCE_DIR,
               "Directory with recipes.csv, size_fractions.csv and psd_within_fraction_ch5.csv (default: the copy shipped in data/reference).");
  declare_text(prm, "recipe", default_recipe, "Recipe name in recipes.csv (used if fraction is empty).");
  declare_text(prm, "fraction", default_fraction,
               "A sieve fraction (e.g. -4+6, -6+14, -4+8) for a mono-fraction sample; overrides recipe.");
  declare_real(prm, "sample_mass_g", sample_mass_g, 1e-6, 1e4, "Sample mass [g].");
  declare_choice(prm, "diameter_model", "uniform_number", "uniform_number|uniform_mass",
                 "Diameters inside a fraction without a measured distribution: uniform by number "
                 "or uniform by mass between the sieve openings.");
  declare_bool(prm, "use_measured_distributions", true,
               "Use the measured within-fraction distributions (table 5.1) where given.");
  declare_real(prm, "diameter_scale", 1, 1e-3, 1e3,
               "Every grain diameter is multiplied by this factor (a coarse-equivalent run of a "
               "fine fraction: same shapes and relative size distribution, larger grains); the "
               "sample mass stays sample_mass_g (the grain count drops by the cube).");
  prm.leave_subsection();

  prm.enter_subsection("Shapes");
  declare_choice(prm, "library", "random_clumps", "random_clumps|directory",
                 "Shape library: random_clumps = n equal spheres with centres uniform in a ball "
                 "(dem::random_clump); directory = converted clump libraries per fraction, "
                 "<directory>/<fraction>/clumps.csv (the coke library of meshes/coke).");
  declare_text(prm, "directory", "meshes/coke",
               "With library = directory: folder holding one clump library per sieve fraction.");
  declare_text(prm, "folder_map", "-4+6:-4+8,-6+14:-8+14",
               "With library = directory: fraction:folder pairs for fractions without their own "
               "folder (every library is resized per grain, so any folder can serve any fraction).");
  declare_int(prm, "count", 8, 1, 10000, "Number of shapes in the library.");
  declare_int(prm, "spheres_per_clump", 10, 1, 1000, "Member spheres per clump.");
  declare_real(prm, "spread", 0.8, 0, 100,
               "Member centres lie within spread x member radius of the clump centre.");
  declare_int(prm, "quadrature_columns", 120, 8, 2000,
               "Columns per axis for the union volume and inertia of each shape.");
  prm.leave_subsection();

  dem::Material coke;
  coke.name = "coke";
  coke.density = 1377;
  coke.normal_stiffness = 1e4;
  coke.tangential_stiffness = 1e4;
  coke.friction = 0.27;
  coke.restitution = 0.5;
  declare_material(prm, "Particle material", coke);
  dem::Material wall = coke;
  wall.friction = 0.45;
  declare_material(prm, "Wall material", wall);
}

void declare_grain_scene_controls(ParameterHandler& prm) {
  declare_contact(prm);
  declare_time(prm, 0, 0);
  prm.enter_subsection("Random");
  declare_int(prm, "seed", 1, 0, 2147483647, "Seed of the population, shapes and insertion.");
  prm.leave_subsection();
}

GrainSample read_grain_sample(ParameterHandler& prm, std::uint64_t seed) {
  GrainSample g;
  prm.enter_subsection("Sample");
  const std::string dir = prm.get("reference_directory");
  const std::string recipe_name = prm.get("recipe");
  const std::string fraction = prm.get("fraction");
  dem::PopulationOptions options;
  options.sample_mass = 1e-3 * prm.get_double("sample_mass_g");
  options.default_model = prm.get("diameter_model") == "uniform_mass"
                              ? dem::DiameterModel::uniform_mass
                              : dem::DiameterModel::uniform_number;
  options.use_measured_distributions = prm.get_bool("use_measured_distributions");
  const double diameter_scale = prm.get_double("diameter_scale");
  prm.leave_subsection();
  prm.enter_subsection("Shapes");
  const int n_shapes = int(prm.get_integer("count"));
  const int per_clump = int(prm.get_integer("spheres_per_clump"));
  const double spread = prm.get_double("spread");
  const int columns = int(prm.get_integer("quadrature_columns"));
  const bool from_directory = prm.get("library") == "directory";
  const std::string shape_directory = prm.get("directory");
  std::map<std::string, std::string> folder_map;
  {
    const std::string text = prm.get("folder_map");
    std::size_t start = 0;
    while (start < text.size()) {
      std::size_t end = text.find(',', start);
      if (end == std::string::npos) end = text.size();
      std::string item = text.substr(start, end - start);
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) {
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos || colon == 0 || colon + 1 == item.size())
          throw dem::InputError(dem::cat("Shapes/folder_map: entry '", item,
                                         "' is not of the form fraction:folder"));
        folder_map[item.substr(0, colon)] = item.substr(colon + 1);
      }
      start = end + 1;
    }
  }
  prm.leave_subsection();

  const dem::GrainCatalogue catalogue = dem::read_grain_catalogue(dir);
  dem::Recipe recipe;
  if (!fraction.empty()) {
    catalogue.fraction(fraction);  // throws with the known names
    recipe = dem::mono_fraction_recipe(fraction);
  } else {
    const auto recipes = dem::read_recipes(std::filesystem::path(dir) / "recipes.csv");
    recipe = dem::find_recipe(recipes, recipe_name);
  }
  options.seed = seed;
  options.shapes.n_shapes = std::uint32_t(n_shapes);
  // Per-fraction shape libraries: fraction f's shapes are library[offset[f] ...].
  std::map<std::string, std::size_t> offset;
  if (from_directory) {
    for (const auto& c : recipe.components) {
      std::filesystem::path folder = std::filesystem::path(shape_directory) / c.fraction;
      if (!std::filesystem::exists(folder) && folder_map.count(c.fraction))
        folder = std::filesystem::path(shape_directory) / folder_map.at(c.fraction);
      const auto lib = dem::read_clump_library(folder);
      if (lib.shapes.empty())
        throw dem::InputError(dem::cat("Shapes/directory: no shapes for fraction ", c.fraction, " in ", shape_directory));
      offset[c.fraction] = g.library.size();
      dem::ShapeSelection sel;
      sel.n_shapes = std::uint32_t(lib.shapes.size());
      options.shapes_per_fraction[c.fraction] = sel;
      for (const auto& t : lib.templates()) g.library.push_back(t);
    }
  }
  // Coarse-equivalent runs: draw the population for mass / s^3, then scale every diameter by s.
  options.sample_mass /= diameter_scale * diameter_scale * diameter_scale;
  g.population = dem::generate_population(recipe, catalogue, options);
  g.diameter_scale = diameter_scale;
  if (diameter_scale != 1) {
    const double s3 = diameter_scale * diameter_scale * diameter_scale;
    for (auto& b : g.population.bodies) {
      b.diameter *= diameter_scale;
      b.mass *= s3;
    }
    for (auto& s : g.population.summary) {
      s.target_mass *= s3;
      s.generated_mass *= s3;
      s.mean_diameter *= diameter_scale;
      s.min_diameter *= diameter_scale;
      s.max_diameter *= diameter_scale;
    }
  }
  if (g.population.bodies.empty())
    throw dem::InputError(dem::cat("Sample: ", options.sample_mass * 1e3,
                                   " g of this sample makes no grain; increase sample_mass_g"));

  const dem::Material base = read_material(prm, "Particle material", "coke");
  dem::Material wall = read_material(prm, "Wall material", "wall");
  for (const auto& f : g.population.fractions) {
    dem::Material m = base;
    m.name = f.name;
    m.density = f.apparent_density;  // the fraction's measured apparent density
    g.materials.add(m);
    g.class_names.push_back(f.name);
  }
  g.wall_material = g.materials.add(wall);
  for (const auto& f : g.population.fractions) {
    dem::PairOverride o;  // particle-wall friction is the wall material's (tilting plate)
    o.material_a = f.name;
    o.material_b = "wall";
    o.friction = wall.friction;
    g.materials.add_override(o);
  }
  g.materials.finalize();

  if (from_directory) {
    g.shape_source = dem::cat("directory ", shape_directory, ": ", g.library.size(), " shapes");
  } else {
    // The shape library: unit-size random clumps (member radius 1 mm), scaled per grain.
    for (int k = 0; k < n_shapes; ++k)
      g.library.push_back(dem::random_clump(per_clump, 1e-3, spread * 1e-3, seed * 7919 + std::uint64_t(k), columns));
    g.shape_source = dem::cat("random_clumps: ", n_shapes, " shapes of ", per_clump,
                              " spheres, spread ", spread, " member radii");
  }
  for (const auto& b : g.population.bodies) {
    const std::string& fname = g.population.fractions[b.fraction].name;
    const std::uint32_t shape =
        from_directory ? std::uint32_t(offset.at(fname) + b.shape_index)
                       : b.shape_index % std::uint32_t(n_shapes);
    g.grains.push_back({shape, b.diameter, std::uint16_t(b.fraction), int(b.fraction)});
    g.solid_volume += b.volume();
    g.mass += b.mass;
  }
  return g;
}

dem::io::Json GrainSample::record() const {
  using dem::io::Json;
  Json fractions = Json::array();
  for (const auto& s : population.summary) {
    Json f = Json::object();
    f.set("fraction", s.fraction);
    f.set("target_mass_g", s.target_mass * 1e3);
    f.set("generated_mass_g", s.generated_mass * 1e3);
    f.set("bodies", s.n_bodies);
    f.set("mean_diameter_mm", s.mean_diameter * 1e3);
    f.set("distribution", s.distribution);
    fractions.push(f);
  }
  Json r = Json::object();
  r.set("recipe", population.recipe);
  r.set("mass_g", mass * 1e3);
  r.set("grains", population.bodies.size());
  r.set("shapes", shape_source);
  r.set("diameter_scale", diameter_scale);
  r.set("fractions", fractions);
  return r;
}

}  // namespace anode
