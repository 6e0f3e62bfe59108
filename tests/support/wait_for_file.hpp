#pragma once
// Waiting for a child process to write a file (a checkpoint) before acting on it.

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

namespace intent::testing {

/// Why `wait_for_file` returned.
enum class FileWait {
  Appeared,    ///< `path` exists; the child may still be running
  ChildEnded,  ///< the child ended (and was reaped: its status is in `status`), whether or not `path` exists
  TimedOut,    ///< neither within the ceiling; the child is still running
};

/// Polls every 20 ms until `path` exists or the child `pid` ends, for at most `ceiling_s` seconds. The
/// ceiling only keeps a hung child from hanging the suite: how long the first checkpoint takes depends
/// on the load (instrumented, beside another heavy test, a launch has taken over 30 s).
inline FileWait wait_for_file(const std::string& path, pid_t pid, int& status, double ceiling_s = 600.0) {
  const auto started = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() < ceiling_s) {
    if (std::filesystem::exists(path)) return FileWait::Appeared;
    if (::waitpid(pid, &status, WNOHANG) == pid) return FileWait::ChildEnded;
    ::usleep(20000);
  }
  return std::filesystem::exists(path) ? FileWait::Appeared : FileWait::TimedOut;
}

}  // namespace intent::testing
