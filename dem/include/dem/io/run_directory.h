#pragma once
// Every run writes into one output directory and records there, in run.json, what it read
// (parameters as parsed), which code made it (version, git revision), the seed, thread and rank
// counts, and wall times per phase. run.json is written atomically when the run finishes, with
// "status": "complete"; a run that fails writes "status": "failed" and the error.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/io/json_writer.h"

namespace dem::io {

class RunDirectory {
 public:
  /// Creates `path` (and parents) if needed. Throws InputError if it cannot.
  RunDirectory(std::filesystem::path path, std::string command);

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

  void set_inputs(Json parameters, const std::string& parameter_file);
  void set_seed(std::uint64_t seed) { seed_ = seed; }
  void set_ranks(int ranks) { ranks_ = ranks; }
  /// Extra facts for the record (e.g. density scaling, number of particles).
  void record(const std::string& key, Json value) { extra_.set(key, std::move(value)); }
  /// Records that a result file was produced (listed in run.json).
  void add_output(const std::string& name) { outputs_.push_back(name); }

  /// Starts / stops a named wall-clock phase.
  void start_phase(const std::string& name);
  void end_phase();

  /// Writes run.json with status "complete".
  void finish();
  /// Writes run.json with status "failed" and the message (results already written stay).
  void fail(const std::string& message);

 private:
  void write(const std::string& status, const std::string& message);
  std::filesystem::path path_;
  std::string command_;
  Json inputs_ = Json::object();
  std::string parameter_file_;
  std::uint64_t seed_ = 0;
  int ranks_ = 1;
  Json extra_ = Json::object();
  std::vector<std::string> outputs_;
  std::vector<std::pair<std::string, double>> phases_;
  std::string open_phase_;
  std::chrono::steady_clock::time_point start_, phase_start_;
};

/// Number of OpenMP threads in use (1 without OpenMP).
int thread_count();

}  // namespace dem::io
