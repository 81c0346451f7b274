#pragma once
// Synthetic datasets for the close-the-loop analysis (`anode loop-synth`): the project's own
// model of a family (models/loop/family.h) at documented "true" parameters, plus one catalog
// effect that dataset.json does not declare (or none: a null dataset), plus Gaussian noise at
// exactly the uncertainty dataset.json states. Deterministic for a seed (mt19937_64 and a
// Box-Muller transform written here, so the stream does not depend on the C++ library).
//
// Designs (docs/effects.md, "Synthetic datasets"):
//  - rheology:    6 frequencies 0.06-60 Hz x 4 temperatures 135-150 C x coke 0/15/30 wt%,
//                 pitch at 150 C of thesis table 8.4, |G*| with 3 % relative uncertainty;
//  - resistivity: `rows` beds: pressure 0.5-5 MPa (log-uniform), grain diameter 0.5/1/2/4 mm,
//                 temperature 20-200 C, solid fraction 0.50-0.65; 2 % relative uncertainty;
//  - packing:     `rows` mixtures of -4+6, -6+14, -14+30 (random mass fractions), sample mass
//                 10/30/100 g, cell diameter 25/37/50 mm; 0.003 g/cm3 absolute uncertainty.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "models/loop/dataset.h"

namespace models::loop {

struct SynthOptions {
  Family family = Family::rheology;
  std::string effect;        ///< catalog id, "" = null dataset (noise only)
  std::uint64_t seed = 1;
  int rows = 0;              ///< resistivity / packing rows (0 = 40); rheology uses its grid
  /// True values of the effect parameters (units as named); empty = the documented defaults.
  std::vector<double> effect_values;
  /// Effects generated at their default values AND declared in dataset.json (part of the
  /// baseline the loop fits), e.g. filler reinforcement, without which an instrument
  /// compliance is indistinguishable from the Maxwell spring (1/Km + J_i = 1/Km').
  std::vector<std::string> declared_effects;
};

struct SynthDataset {
  std::string csv;   ///< measured.csv text
  std::string json;  ///< dataset.json text (does not mention the effect)
  std::string effect;
  std::vector<std::string> parameter_names;  ///< effect parameters
  std::vector<double> parameter_values;      ///< true values
};

/// Default true values of an effect's parameters in the synthetic designs.
std::vector<double> synthetic_effect_values(Family family, const std::string& effect);

/// Builds the dataset. Throws dem::InputError for an unknown effect or bad options.
SynthDataset synthesize(const SynthOptions& options);

/// Writes measured.csv, dataset.json and truth.json (the undeclared effect and its values,
/// for checking; `anode loop` never reads it) into `directory` (created), atomically.
void write_synth(const SynthDataset& s, const std::filesystem::path& directory);

}  // namespace models::loop
