#pragma once
// One `anode` subcommand: a thin driver (style G13) that declares its parameters, reads them
// through deal.II's ParameterHandler and composes library objects.
#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace anode {

struct CommandContext {
  std::string parameter_file;        ///< "" = embedded defaults
  std::filesystem::path output;      ///< --out, overrides the file's output directory if set
  bool quiet = false;                ///< --quiet: no progress line
  std::vector<std::string> argv;     ///< the full command line, for run.json
};

struct Command {
  std::string name;
  std::string summary;       ///< one line for `anode --help`
  std::string description;   ///< paragraph for `anode <cmd> --help`
  std::function<void(dealii::ParameterHandler&)> declare_parameters;
  /// Runs with parsed parameters; returns the exit code. Throws dem::InputError for bad input.
  std::function<int(dealii::ParameterHandler&, const CommandContext&)> run;
};

/// All subcommands, in the order `anode --help` lists them (defined in apps/commands.cc).
const std::vector<Command>& commands();

/// `anode ARGS...` (argv[0] the program name) after MPI is up: prints help, templates and errors
/// (only where `root`) and returns the exit code; defined in apps/command_line.cc.
int run_command_line(const std::vector<std::string>& argv, bool root);

}  // namespace anode
