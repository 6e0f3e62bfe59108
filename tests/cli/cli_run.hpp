#pragma once
// Running the `intent` executable from the CLI tests: its exit status and what it printed.

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tests/support/temp_dir.hpp"

namespace intent {

struct Outcome {
  int code;
  std::string output;  // stdout and stderr together
};

/// `binary args`, stdin empty, stdout and stderr together.
inline Outcome run_binary(const std::string& binary, const std::string& args) {
  const std::string command = binary + " " + args + " 2>&1 </dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

/// The build's `intent` with `args`.
inline Outcome intent(const std::string& args) { return run_binary(INTENT_BINARY, args); }

inline bool is_png(const std::string& path) { return testing::slurp(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

}  // namespace intent
