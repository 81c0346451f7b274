// The `anode` command line: one subcommand per study. Each subcommand reads a parameter file
// (.prm or .json) through deal.II's ParameterHandler, or runs on its embedded defaults.
// apps/main.cc calls it once MPI is up; a function of its own so that tests/apps can run the help
// and templates of every subcommand in-process (a start of the binary costs about 1 s: the MPI
// singleton and some 200 shared libraries).
//
// Exit codes: 0 success, 1 internal error, 2 bad input (usage, parameters, scene),
//             3 the simulation failed at run time (e.g. NaN) or a calibration target is not
//             reachable (calibrate-friction), 4 partial result (see message).
#include <deal.II/base/mpi.h>

#include <iostream>
#include <string>
#include <vector>

#include "common/command.h"
#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/core/version.h"

namespace {

void print_usage() {
  std::cout << "anode " << dem::project_version << " (" << dem::git_revision
            << "): DEM + FEM virtual laboratory for carbon anode raw materials\n\n"
            << "usage: anode <command> [PARAMETER_FILE] [--out DIR] [--set SECTION/ENTRY=VALUE]... "
               "[--quiet]\n"
            << "       anode <command> [PARAMETER_FILE] [--set SECTION/ENTRY=VALUE]... --check\n"
            << "       anode <command> --help | --print-parameters [prm|json]\n"
            << "       anode --help | --version\n\n"
            << "commands:\n";
  for (const auto& c : anode::commands())
    std::cout << "  " << c.name << std::string(c.name.size() < 16 ? 16 - c.name.size() : 1, ' ')
              << c.summary << '\n';
  std::cout << "\nWithout PARAMETER_FILE a command runs on its embedded defaults (print them with\n"
               "--print-parameters). Units are SI unless the parameter name says otherwise\n"
               "(e.g. diameter_mm). Threads: OMP_NUM_THREADS; MPI commands: mpirun -np N anode ...\n"
               "Exit codes: 0 ok, 1 internal error, 2 bad input, 3 simulation failed (or calibration\n"
               "target not reachable).\n";
}

void print_command_help(const anode::Command& c) {
  std::cout << "anode " << c.name << ": " << c.summary << "\n\n"
            << c.description << "\n\n"
            << "usage: anode " << c.name
            << " [PARAMETER_FILE.prm|.json] [--out DIR] [--set SECTION/ENTRY=VALUE]... [--quiet]\n"
            << "       anode " << c.name << " --print-parameters [prm|json]   (documented template)\n\n"
            << "options:\n"
            << "  --out DIR        output directory (overrides 'Output/directory')\n"
            << "  --set S/E=V      override one parameter after reading the file\n"
            << "  --check          read the file, the overrides and the inputs they name, build the\n"
            << "                   scene, report the first problem (a bad entry as file:line) and\n"
            << "                   exit (0 = it would run); nothing runs or is written\n"
            << "  --quiet          no progress line\n";
}

}  // namespace

namespace anode {

bool root_process() {
  return !dealii::Utilities::MPI::job_supports_mpi() || dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
}

bool stop_for_check(const CommandContext& context, const std::string& built) {
  if (!context.check_only) return false;
  if (root_process())
    std::cout << "anode " << context.command_name << ": " << context.source
              << ": the parameters parse and the set-up succeeds (" << built << "); nothing was run or written\n";
  return true;
}

int run_command_line(const std::vector<std::string>& argv, bool root) {
  const std::vector<std::string> args(argv.begin() + (argv.empty() ? 0 : 1), argv.end());
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    if (root) print_usage();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    if (root) std::cout << "anode " << dem::project_version << " " << dem::git_revision << '\n';
    return 0;
  }
  const anode::Command* command = nullptr;
  std::size_t first_option = 1;  // "anode shapes generate" is "anode shapes-generate"
  for (const auto& c : anode::commands())
    if (c.name == args[0]) command = &c;
  if (!command && args.size() > 1)
    for (const auto& c : anode::commands())
      if (c.name == args[0] + "-" + args[1]) command = &c, first_option = 2;
  if (!command) {
    std::cerr << "anode: unknown command '" << args[0] << "' (see anode --help)\n";
    return 2;
  }

  anode::CommandContext context;
  context.argv = argv;
  std::vector<std::string> overrides;
  try {
    dealii::ParameterHandler prm;
    command->declare_parameters(prm);
    for (std::size_t k = first_option; k < args.size(); ++k) {
      const std::string& a = args[k];
      if (a == "--help" || a == "-h") {
        if (root) print_command_help(*command);
        return 0;
      } else if (a == "--print-parameters") {
        const std::string style = k + 1 < args.size() ? args[k + 1] : "prm";
        if (style != "prm" && style != "json")
          throw dem::InputError("--print-parameters takes 'prm' or 'json', not '" + style + "'");
        if (root)
          prm.print_parameters(std::cout, style == "json" ? dealii::ParameterHandler::JSON
                                                          : dealii::ParameterHandler::PRM);
        return 0;
      } else if (a == "--out") {
        if (++k >= args.size()) throw dem::InputError("--out needs a directory");
        context.output = args[k];
      } else if (a == "--data") {
        // Input data directory of commands with a Data/directory entry (anode loop).
        if (++k >= args.size()) throw dem::InputError("--data needs a directory");
        overrides.push_back("Data/directory=" + args[k]);
      } else if (a == "--set") {
        if (++k >= args.size()) throw dem::InputError("--set needs SECTION/ENTRY=VALUE");
        overrides.push_back(args[k]);
      } else if (a == "--quiet" || a == "-q") {
        context.quiet = true;
      } else if (a == "--check") {  // read the input and build the scene, run nothing
        context.check_only = true;
      } else if (!a.empty() && a[0] == '-') {
        throw dem::InputError("unknown option '" + a + "' (see anode " + command->name + " --help)");
      } else if (context.parameter_file.empty()) {
        context.parameter_file = a;
      } else {
        throw dem::InputError("more than one parameter file given ('" + context.parameter_file +
                              "' and '" + a + "')");
      }
    }
    if (!context.parameter_file.empty()) anode::read_parameter_file(prm, context.parameter_file);
    for (const auto& o : overrides) anode::apply_override(prm, o);
    // Where the parameters came from, for --check and for the errors of the scene built from them.
    context.source = context.parameter_file.empty() ? std::string("embedded defaults") : context.parameter_file;
    if (!overrides.empty()) context.source += " with " + std::to_string(overrides.size()) + " command-line override(s)";
    context.command_name = command->name;
    try {
      return command->run(prm, context);
    } catch (const dem::InputError& e) {
      // The scene built from the file is invalid: say which file it came from.
      throw dem::InputError(context.source + ": " + e.what());
    }
  } catch (const dem::InputError& e) {
    if (root) std::cerr << "anode " << command->name << ": error: " << e.what() << '\n';
    return 2;
  } catch (const dem::SimulationError& e) {
    if (root) std::cerr << "anode " << command->name << ": simulation failed: " << e.what() << '\n';
    return 3;
  } catch (const dealii::ExceptionBase& e) {
    if (root) std::cerr << "anode " << command->name << ": error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    if (root) std::cerr << "anode " << command->name << ": internal error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace anode
