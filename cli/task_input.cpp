#include "cli/task_input.hpp"

#include <cmath>
#include <filesystem>

#include "intent/common/error.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::cli {

void TaskInput::add_options(CLI::App& verb) {
  auto* world = verb.add_option("--world", world_path, "World file (intent.world)");
  auto* mdp_opt = verb.add_option("--mdp", mdp_path, "Tabular MDP file (intent.mdp)");
  world->excludes(mdp_opt);
  mdp_opt->excludes(world);
}

void TaskInput::load() {
  if (world_path.empty() && mdp_path.empty()) throw Error("", "--world", "give a world (--world) or an MDP (--mdp)");
  if (!world_path.empty()) {
    scene = worlds::read_world(world_path);
    mdp = worlds::grid_mdp(*scene);
  } else {
    mdp = worlds::read_mdp(mdp_path);
  }
}

void add_counts_option(CLI::App& verb, worlds::ObjectCounts& counts) {
  verb.add_option_function<std::string>(
          "--counts", [&counts](const std::string& name) { counts = worlds::parse_counts(name, "--counts"); },
          "Object counts of the tasks: fixed (the goal once, each obstacle type N^2/20 times: a count\n"
          "names a role) or random (every role on 1-3 cells at N = 8, m..3m with m = N^2/60: counts say\n"
          "nothing of roles)")
      ->check(CLI::IsMember({"fixed", "random"}))
      ->default_str("fixed");
}

namespace {

CLI::Validator number_check(const char* name, const char* expected, bool (*holds)(double)) {
  return CLI::Validator(
      [expected, holds](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !holds(v))
          return std::string("expected ") + expected + ", got " + text;
        return "";
      },
      name);
}

}  // namespace

CLI::Validator positive_number() {
  return number_check("POSITIVE", "a number > 0", [](double v) { return v > 0 && std::isfinite(v); });
}

void check_output_path(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw Error("", option, "the directory " + parent.string() + " does not exist");
}

void create_output_directory(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir, option, "cannot create the directory: " + ec.message());
}

}  // namespace intent::cli
