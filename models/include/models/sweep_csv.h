#pragma once
// Reading a measured frequency sweep (dynamic shear rheometry) from CSV.
//
// Format: lines starting with '#' are comments; the first other line is the header; one row
// per frequency. Recognised columns (others, e.g. `material`, `source`, are kept as text):
//   frequency_Hz        f [Hz]                                     (required)
//   G_storage_Pa        G' [Pa]     } either both of these ...
//   G_loss_Pa           G'' [Pa]    }
//   G_star_Pa           |G*| [Pa]   } ... or both of these, per row
//   phase_angle_deg     delta [deg] }
//   temperature_C       T [C]                                      (optional)
// An empty cell is a missing value. Where a row has all four, G' and G'' are used.
// Every error names the file, the line and the column (dem::InputError).
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "models/burgers_fit.h"

namespace models {

struct SweepRow {
  int line = 0;                     ///< line number in the file (1-based)
  SweepPoint point;                 ///< G', G'' (from |G*|, delta where needed)
  double temperature = std::numeric_limits<double>::quiet_NaN();  ///< [C], NaN if absent
  std::string material;             ///< the `material` column, "" if absent
};

struct SweepFilter {
  std::string material;  ///< keep only rows of this material ("" = all)
  double temperature = std::numeric_limits<double>::quiet_NaN();  ///< keep only this T [C] (NaN = all)
};

/// Reads and checks every row of `path` (values finite, f > 0, moduli > 0, 0 < delta < 90
/// deg), keeps the rows passing `filter`, and checks that what is left is one temperature
/// (and one material). Throws dem::InputError with "<file>:<line>: ..." on bad input.
std::vector<SweepRow> read_sweep_csv(const std::filesystem::path& path, const SweepFilter& filter = {});

/// The points of `rows`, in file order.
std::vector<SweepPoint> points(const std::vector<SweepRow>& rows);

}  // namespace models
