#pragma once
// A one-line progress report for long runs: simulated time, rate and ETA. It redraws in place on
// a terminal (stderr) and stays silent when stderr is not a terminal or when quiet is set.
#include <chrono>
#include <string>

namespace dem::io {

class Progress {
 public:
  /// `total` is the end value of the progress variable (e.g. simulated end time in s).
  Progress(std::string label, double total, bool quiet = false);
  ~Progress();
  /// Reports the current value; redraws at most ~4 times a second.
  void update(double current, const std::string& extra = "");
  void finish();
  static bool stderr_is_terminal();
  /// Formats an ETA like "1h02m", "3m05s", "12s".
  static std::string format_duration(double seconds);

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace dem::io
