// The `anode` executable: MPI up, then the command line of apps/command_line.cc (subcommands,
// options, errors and exit codes: 0 success, 1 internal error, 2 bad input, 3 the simulation
// failed at run time, 4 partial result).
#include <deal.II/base/mpi.h>

#include <string>
#include <vector>

#include "common/command.h"

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  return anode::run_command_line(std::vector<std::string>(argv, argv + argc), root);
}
