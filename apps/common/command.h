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
  /// --check: the command reads its inputs and builds its scene as for a run, then stops at
  /// stop_for_check() before it computes or writes anything.
  bool check_only = false;
  std::string command_name;          ///< e.g. "vbd", for messages
  std::string source;                ///< "embedded defaults" or the file, with the override count
};

/// Rank 0 of MPI_COMM_WORLD, or true where MPI is not started (the in-process tests of --check).
bool root_process();

/// Every command calls this once its inputs are read and its scene is built, just before the
/// first step of the computation and before its output directory is created. With --check it
/// prints what was built (`built`, one short phrase) and returns true: the command then returns 0.
bool stop_for_check(const CommandContext& context, const std::string& built);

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
