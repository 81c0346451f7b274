#include "dem/io/run_directory.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <ctime>

#include "dem/core/error.h"
#include "dem/core/version.h"
#include "dem/io/atomic_file.h"

namespace dem::io {

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

RunDirectory::RunDirectory(std::filesystem::path path, std::string command)
    : path_(std::move(path)), command_(std::move(command)), start_(std::chrono::steady_clock::now()) {
  std::error_code ec;
  std::filesystem::create_directories(path_, ec);
  if (ec || !std::filesystem::is_directory(path_))
    throw InputError(cat("cannot create output directory ", path_, ": ", ec.message()));
}

void RunDirectory::set_inputs(Json parameters, const std::string& parameter_file) {
  inputs_ = std::move(parameters);
  parameter_file_ = parameter_file;
}

void RunDirectory::start_phase(const std::string& name) {
  if (!open_phase_.empty()) end_phase();
  open_phase_ = name;
  phase_start_ = std::chrono::steady_clock::now();
}

void RunDirectory::end_phase() {
  if (open_phase_.empty()) return;
  phases_.emplace_back(open_phase_, std::chrono::duration<double>(
                                        std::chrono::steady_clock::now() - phase_start_)
                                        .count());
  open_phase_.clear();
}

void RunDirectory::finish() { write("complete", ""); }
void RunDirectory::fail(const std::string& message) { write("failed", message); }

void RunDirectory::write(const std::string& status, const std::string& message) {
  end_phase();
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  Json times = Json::object();
  for (const auto& [name, seconds] : phases_) times.set(name, seconds);
  times.set("total", total);
  Json outputs = Json::array();
  for (const auto& o : outputs_) outputs.push(o);

  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));

  Json run = Json::object();
  run.set("command", command_)
      .set("status", status)
      .set("project_version", project_version)
      .set("git_revision", git_revision)
      .set("finished_utc", std::string(date))
      .set("parameter_file", parameter_file_)
      .set("seed", static_cast<unsigned long long>(seed_))
      .set("threads", thread_count())
      .set("mpi_ranks", ranks_)
      .set("wall_time_s", times)
      .set("outputs", outputs)
      .set("facts", extra_)
      .set("inputs", inputs_);
  if (!message.empty()) run.set("error", message);
  write_atomically(path_ / "run.json", [&](std::ostream& out) {
    run.write(out);
    out << '\n';
  });
}

}  // namespace dem::io
