#pragma once
// Writing the outcome of the close-the-loop analysis: report.json (machine-readable, keys
// listed in docs/effects.md), report.md (for people), residuals.csv (per row: features,
// measured, predictions and normalised residuals before/after) and a matplotlib script that
// draws the residual against the traced feature before and after the correction.
#include <filesystem>
#include <string>

#include "dem/io/json_writer.h"
#include "models/loop/analysis.h"

namespace models::loop {

dem::io::Json report_json(const Dataset& d, const LoopResult& r, const LoopOptions& o);
std::string report_markdown(const Dataset& d, const LoopResult& r, const LoopOptions& o);
/// Writes residuals.csv into `directory` (atomically).
void write_residuals(const Dataset& d, const LoopResult& r, const std::filesystem::path& directory);
/// Python 3 + matplotlib script: `python3 plot_residuals.py DIR` reads DIR/residuals.csv and
/// DIR/report.json and writes DIR/residual_vs_<feature>.png (before and after panels).
std::string plot_script();

}  // namespace models::loop
