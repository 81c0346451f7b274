#pragma once
// Reading parameter files (.prm or .json) with deal.II's ParameterHandler, turning its
// exceptions into one-line messages: "<file>:<line>: entry 'x' in 'a/b': value '7' does not
// match [0, 1]" (thrown as dem::InputError, exit code 2).
#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <string>

#include "dem/io/json_writer.h"

namespace anode {

struct CommandContext;  // common/command.h

/// Parses `path` (by extension: .json, else .prm) into `prm`.
void read_parameter_file(dealii::ParameterHandler& prm, const std::string& path);
/// Applies "section/subsection/entry=value" overrides from the command line.
void apply_override(dealii::ParameterHandler& prm, const std::string& assignment);
/// The parameters as read (values only), as JSON for run.json.
dem::io::Json parameters_as_json(const dealii::ParameterHandler& prm);

/// Helpers for declaring entries with units in their names and documentation.
void declare_real(dealii::ParameterHandler& prm, const std::string& name, double value,
                  double lo, double hi, const std::string& doc);
void declare_int(dealii::ParameterHandler& prm, const std::string& name, long value, long lo,
                 long hi, const std::string& doc);
void declare_choice(dealii::ParameterHandler& prm, const std::string& name,
                    const std::string& value, const std::string& choices, const std::string& doc);
void declare_text(dealii::ParameterHandler& prm, const std::string& name, const std::string& value,
                  const std::string& doc);
void declare_bool(dealii::ParameterHandler& prm, const std::string& name, bool value,
                  const std::string& doc);

/// Section "Output" with its `directory` entry only (commands without snapshots or restarts;
/// scene_parameters.h has the full section).
void declare_output_directory(dealii::ParameterHandler& prm, const std::string& default_directory,
                              const std::string& help = "Output directory (created; run.json inside); --out overrides it.");
/// Output/directory, or --out if given; throws dem::InputError if it is empty.
std::filesystem::path read_output_directory(dealii::ParameterHandler& prm, const CommandContext& context);

}  // namespace anode
