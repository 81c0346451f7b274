#pragma once
// Runs the `anode` binary as a user does (the path comes from ANODE_BINARY, which ctest sets) and
// captures its exit code, stdout and stderr; or runs the command line in-process (no start of
// the binary). Shared by the command-line tests in tests/apps.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/command.h"

namespace anode_test {

struct Result {
  int code;             ///< exit status (-1 if the process did not exit normally)
  std::string out, err;
};

inline std::string slurp_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The data rows of a CSV file with a header line ('#' comment lines skipped), by column name.
inline std::vector<std::map<std::string, double>> csv_rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string cell;
    if (names.empty()) {
      while (std::getline(cells, cell, ',')) names.push_back(cell);
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t c = 0; c < names.size() && std::getline(cells, cell, ','); ++c)
      row[names[c]] = std::atof(cell.c_str());
    rows.push_back(row);
  }
  return rows;
}

/// `anode <args>`; each call captures into a directory of its own (ctest runs test processes in
/// parallel), removed afterwards.
inline Result run_anode(const std::string& args) {
  namespace fs = std::filesystem;
  const char* binary = std::getenv("ANODE_BINARY");
  EXPECT_NE(binary, nullptr) << "ANODE_BINARY is not set (run through ctest)";
  static int call = 0;
  const fs::path dir = fs::temp_directory_path() /
                       ("anode_cli_" + std::to_string(::getpid()) + "_" + std::to_string(call++));
  fs::create_directories(dir);
  const std::string cmd = std::string(binary ? binary : "anode") + " " + args + " > " +
                          (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp_file(dir / "out.txt"),
           slurp_file(dir / "err.txt")};
  std::error_code ec;
  fs::remove_all(dir, ec);
  return r;
}

/// `anode ARGS...` in-process (no MPI: what the root process prints), its output captured.
inline Result anode_in_process(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  struct Capture {
    std::streambuf *out, *err;
    ~Capture() {
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  } capture{std::cout.rdbuf(out.rdbuf()), std::cerr.rdbuf(err.rdbuf())};
  std::vector<std::string> argv{"anode"};
  argv.insert(argv.end(), args.begin(), args.end());
  const int code = anode::run_command_line(argv, true);
  return {code, out.str(), err.str()};
}

}  // namespace anode_test
