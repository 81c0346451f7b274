#pragma once
// Parameter sections shared by the dry-packing laboratory scenes (vbd, tilt, repose, study): the
// sample (recipe or sieve fraction, mass, size distribution inside a fraction), the grain shape
// library, the grain and wall materials; and the contact, time and seed sections that follow the
// scene's own. read_grain_sample() turns the first into a population, one material per sieve
// fraction (its apparent density), a wall material with the particle-wall friction as a pair
// override, and the GrainSpec list for dem::GrainFeeder.
#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

#include "dem/io/json_writer.h"
#include "dem/particles/clump_template.h"
#include "dem/particles/material.h"
#include "dem/particles/recipe.h"
#include "dem/scenes/grain_feed.h"

namespace anode {

/// Sections "Sample", "Shapes", "Particle material", "Wall material".
void declare_grain_sample(dealii::ParameterHandler& prm, double sample_mass_g,
                          const std::string& default_recipe, const std::string& default_fraction);

/// Sections "Contact", "Time" (no default time step or duration: the scene derives them) and
/// "Random" (Random/seed: the population, shapes and insertion), declared after the scene's own.
void declare_grain_scene_controls(dealii::ParameterHandler& prm);

struct GrainSample {
  dem::Population population;
  dem::MaterialTable materials;            ///< one per fraction, then "wall"
  std::uint16_t wall_material = 0;
  std::vector<dem::ClumpTemplate> library;  ///< the shape library (template per shape index)
  std::vector<dem::GrainSpec> grains;       ///< one per body of the population
  std::vector<std::string> class_names;     ///< fraction names (class = fraction index)
  std::string shape_source;                 ///< what the library is, for run.json
  double solid_volume = 0;                  ///< sum of grain volumes [m^3]
  double mass = 0;                          ///< [kg]
  double diameter_scale = 1;                ///< Sample/diameter_scale (coarse-equivalent runs)
  dem::io::Json record() const;             ///< population summary for run.json
};

/// Reads the sections (and the reference tables); throws dem::InputError on bad input.
/// `seed` seeds the population and the random shape library.
GrainSample read_grain_sample(dealii::ParameterHandler& prm, std::uint64_t seed);

}  // namespace anode
