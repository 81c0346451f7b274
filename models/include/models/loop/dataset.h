#pragma once
// A measured dataset for the close-the-loop analysis (`anode loop`, docs/effects.md):
//   DIR/measured.csv  one row per measurement ('#' lines are comments, one header row);
//   DIR/dataset.json  what the columns are:
//     {
//       "family": "rheology" | "resistivity" | "packing",
//       "inputs":  [{"column": "frequency_Hz", "quantity": "frequency", "unit": "Hz"}, ...],
//       "outputs": [{"column": "G_star_Pa", "quantity": "complex_modulus", "unit": "Pa",
//                    "uncertainty": {"relative": 0.03}}],      // or {"absolute": 50}
//       "calibratable": ["Km_Pa", ...],   // baseline parameters the fit may change
//       "parameters": {"Km_Pa": 1231, ...}, // values (or starts) of baseline parameters
//       "effects": []                      // catalog effects already in the baseline
//     }
//   Packing mass-fraction inputs also carry "diameter_mm" and "apparent_density_g_cm3".
// Every numeric column of the CSV that dataset.json does not declare is kept as an
// "other" column and enters the residual analysis. Values are converted to SI on reading.
// Every error names dataset.json's entry or the CSV file, line and column (dem::InputError).
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace models::loop {

enum class Family { rheology, resistivity, packing };
std::string family_name(Family f);

/// One column of measured.csv, in SI units.
struct Column {
  std::string name;      ///< CSV header
  std::string quantity;  ///< e.g. "frequency" (empty for undeclared columns)
  std::string unit;      ///< unit as declared (e.g. "MPa"); values below are SI
  std::vector<double> values;  ///< SI value per row
  // Packing size classes (mass_fraction inputs) only:
  double diameter = std::numeric_limits<double>::quiet_NaN();          ///< [m]
  double apparent_density = std::numeric_limits<double>::quiet_NaN();  ///< [kg/m^3]
  /// Declared SI value -> declared unit: value / factor - offset... (for writing back)
  double unit_factor = 1, unit_offset = 0;  ///< SI = factor * value + offset
};

/// Measurement uncertainty of one output: sigma_i = absolute, or relative * |y_i|.
struct Uncertainty {
  bool relative = true;
  double value = 0;  ///< relative: fraction; absolute: SI units of the output
  double sigma(double measured) const { return relative ? value * std::abs(measured) : value; }
};

struct Dataset {
  std::filesystem::path directory;
  Family family = Family::rheology;
  std::vector<Column> inputs;
  std::vector<Column> outputs;
  std::vector<Uncertainty> uncertainty;   ///< one per output
  std::vector<Column> others;             ///< undeclared numeric CSV columns (raw values)
  std::vector<std::string> calibratable;  ///< baseline parameter names
  std::map<std::string, double> parameters;  ///< baseline parameter values, units as named
  std::vector<std::string> effects;       ///< catalog effects already in the baseline
  std::vector<std::size_t> lines;         ///< CSV line of each row
  std::size_t n_rows() const { return lines.size(); }
  /// The first input of `quantity`, or nullptr.
  const Column* input(const std::string& quantity) const;
  /// All inputs of `quantity` (packing size classes).
  std::vector<const Column*> inputs_of(const std::string& quantity) const;
};

/// Allowed quantities of a family (inputs, outputs), with their units.
struct QuantitySpec {
  std::string quantity;
  bool output = false;
  bool required = false;
  std::vector<std::string> units;  ///< accepted units (first = SI)
};
const std::vector<QuantitySpec>& family_quantities(Family f);

/// Converts `value` in `unit` of `quantity` to SI; false if the unit is unknown for it.
bool unit_to_si(const std::string& quantity, const std::string& unit, double& factor, double& offset);

/// Reads DIR/measured.csv and DIR/dataset.json and checks everything (columns exist and are
/// numeric and finite in every row, units fit the family, required quantities present, at
/// least `n_parameters_min` + 1 rows is checked later by the loop). Throws dem::InputError.
Dataset read_dataset(const std::filesystem::path& directory);

}  // namespace models::loop
