#pragma once
// Progress reporting for long work: a bar with rate and ETA on a terminal,
// periodic log lines otherwise (CI logs, pipes), nothing when quiet.

#include <chrono>
#include <cstdint>
#include <string>

namespace intent {

class Progress {
 public:
  /// Reports on stderr. `total` is the planned number of steps (> 0); `unit`
  /// names one step ("it", "task"). A bar is drawn when stderr is a terminal;
  /// otherwise a line is logged at most every `log_every_s` seconds. `first`
  /// steps were done before this process began (a resumed run): the rate and
  /// the ETA count only this process's steps.
  Progress(std::string label, std::int64_t total, std::string unit = "it", double log_every_s = 10.0,
           std::int64_t first = 0);
  ~Progress();

  /// Process-wide switch, set by the CLI's --quiet.
  static void set_quiet(bool quiet);

  /// `done` steps of `total` are finished; `status` (e.g. "loss 1.23") is shown beside.
  void update(std::int64_t done, const std::string& status = "");
  /// Ends the report with a final line; called by the destructor if not before.
  void finish(const std::string& status = "");

 private:
  void draw(std::int64_t done, const std::string& status, bool final);

  std::string label_;
  std::string unit_;
  std::int64_t total_;
  double log_every_s_;
  bool terminal_;
  bool finished_ = false;
  std::int64_t first_ = 0;
  std::int64_t last_done_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace intent
