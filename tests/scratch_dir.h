#pragma once
// A scratch directory under the system's temporary directory that is removed when its guard is
// destroyed: at the end of the test for a local guard, at the end of the test program for a
// function-local static one. A failed ASSERT_* returns from the test body, so the directory goes
// also when a test fails. The name carries the process id (ctest runs test processes in parallel).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace anode_test {

class ScratchDir {
 public:
  /// Creates (empty) <tmp>/<stem>_<pid>.
  explicit ScratchDir(const std::string& stem)
      : path_(std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()))) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace anode_test
