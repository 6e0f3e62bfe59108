// intent goal calibrate: fit a FLO prior's calibration table on concepts it is not tested on.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/eval/goal_calibration.hpp"
#include "intent/goals/flo.hpp"

namespace intent::cli {

void add_goal_calibrate(CLI::App& goal) {
  struct Args {
    eval::GoalCalibrationConfig config;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "calibrate",
      "Fit how a FLO prior's adapted models should map their log-odds so that p(success) means what it says:\n"
      "per number of positives K, a Platt map (scale · z + offset) fitted to the query log-odds of concepts\n"
      "it is not tested on (goal eval's protocol). A model adapted to K positives applies the map of the\n"
      "nearest fitted K. Rankings within a concept do not change; accuracy at p = 0.5 and calibration do.\n"
      "Prints, per K, the map and the fitting concepts' calibration error and accuracy before and after.");
  verb->add_option("--prior", c.prior, "FLO prior (goal meta-train)")->required();
  verb->add_option("--concepts", c.concepts, "Concepts per family")->capture_default_str();
  verb->add_option("--split", c.split,
                   "train (training types), or test with a --seed other than goal eval's 1 (held-out types)")
      ->capture_default_str();
  verb->add_option("--shots", c.shots, "Positive counts K to fit a map for")->delimiter(',')->capture_default_str();
  verb->add_option("--query", c.query, "Query positives (and as many negatives) per concept")->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the training concepts drawn")->capture_default_str();
  verb->add_option("--out", args->out, "Output prior (may be --prior itself)")->required();
  verb->callback([args] {
    check_output_path(args->out, "--out");
    const eval::GoalCalibrationConfig& config = args->config;
    const std::vector<eval::ShotCalibration> fits = eval::fit_goal_calibration(config);
    const nlohmann::json info{
        {"method", "platt"},           {"split", "train"},      {"families", {"present", "zone", "near", "offset"}},
        {"concepts", config.concepts}, {"query", config.query}, {"seed", config.seed}};
    goals::GoalClassifier::load(config.prior).with_calibration(eval::calibration_table(fits), info).save(args->out, {});
    nlohmann::json out{{"out", args->out}, {"fits", nlohmann::json::array()}};
    for (const eval::ShotCalibration& f : fits)
      out["fits"].push_back({{"shots", f.shots},
                             {"scale", f.map.scale},
                             {"offset", f.map.offset},
                             {"items", f.items},
                             {"calibration_error_before", f.calibration_error_before},
                             {"calibration_error_after", f.calibration_error_after},
                             {"accuracy_before", f.accuracy_before},
                             {"accuracy_after", f.accuracy_after}});
    std::printf("%s\n", out.dump(1).c_str());
  });
}

}  // namespace intent::cli
