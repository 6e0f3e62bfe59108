#include "cli/error_flags.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace intent::cli {
namespace {

// Parameters whose flag is not their own name: the library keeps the name its
// callers read in code, the CLI the name its users type.
struct Alias {
  const char* parameter;
  const char* flag;
};
constexpr Alias kAliases[] = {
    {"grid", "--size"},
    {"max_iterations", "--steps"},
    {"at_steps", "--steps"},
    {"kappa", "--risk"},
    {"time_s", "--time"},
    {"iterations", "--planner-iterations"},
    {"test_worlds", "--worlds"},
    {"size", "--sizes"},
    {"validation_every", "--validate-every"},
    {"family", "--families"},
    {"goal_tolerance", "--tolerance"},
    {"demonstrator", "--demo-policy"},
};

// The verb that ran, innermost first, up to the program.
std::vector<const CLI::App*> running_verbs(const CLI::App& app) {
  std::vector<const CLI::App*> chain{&app};
  for (;;) {
    const std::vector<CLI::App*> parsed = chain.back()->get_subcommands();
    if (parsed.empty()) break;
    chain.push_back(parsed.front());
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

}  // namespace

Error with_flag(const CLI::App& app, const Error& error) {
  const std::string& field = error.field();
  if (!error.file().empty() || field.empty() || field[0] == '-') return error;
  std::string own = "--" + field;
  std::replace(own.begin(), own.end(), '_', '-');
  std::vector<std::string> candidates{own};
  for (const Alias& alias : kAliases)
    if (field == alias.parameter) candidates.emplace_back(alias.flag);
  for (const CLI::App* verb : running_verbs(app))
    for (const std::string& flag : candidates)
      if (verb->get_option_no_throw(flag) != nullptr) return Error("", flag, error.message());
  return error;
}

}  // namespace intent::cli
