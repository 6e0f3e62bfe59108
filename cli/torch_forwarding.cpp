// `intent` without LibTorch: what needs it runs in intent-torch, on the same arguments.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/torch_seams.hpp"

namespace intent::cli {
namespace {

std::vector<char*> g_arguments;

// The directory of this executable, from /proc (argv[0] may be a bare name found on PATH).
std::string own_directory() {
  std::vector<char> path(4096);
  const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return ".";
  const std::string self(path.data(), static_cast<std::size_t>(n));
  const std::size_t slash = self.rfind('/');
  return slash == std::string::npos ? "." : self.substr(0, slash);
}

}  // namespace

void remember_arguments(int argc, char** argv) {
  g_arguments.assign(argv, argv + argc);
  g_arguments.push_back(nullptr);
}

void run_in_torch_binary() {
  const std::string dir = own_directory();
  std::fflush(stdout);
  std::fflush(stderr);
  std::string tried;
  for (const std::string& candidate : {dir + "/intent-torch", dir + "/../libexec/intent/intent-torch"}) {
    if (::access(candidate.c_str(), X_OK) == 0) {
      ::execv(candidate.c_str(), g_arguments.data());
      std::fprintf(stderr, "intent: error: %s: cannot run it: %s\n", candidate.c_str(), std::strerror(errno));
      std::exit(1);
    }
    tried += (tried.empty() ? "" : ", ") + candidate;
  }
  std::fprintf(stderr,
               "intent: error: this needs LibTorch, which runs in intent-torch, and intent-torch is not installed "
               "(looked for %s)\n",
               tried.c_str());
  std::exit(1);
}

std::string learned_reward(InferArgs&, const worlds::Demonstrations&, worlds::RewardFile&) { run_in_torch_binary(); }

LoadedGoal load_goal(const std::string&) { run_in_torch_binary(); }

}  // namespace intent::cli
