#pragma once
// Each verb of `intent` registers itself on the app; its callback throws
// intent::Error for bad input, which main() turns into one line and exit 2.

#include <string>

#include <CLI/CLI.hpp>

namespace intent::planning {
struct GoalSearchOptions;
}
namespace intent::eval {
struct IrlEvalConfig;
}

namespace intent::cli {

/// The verbs `intent` runs itself, without LibTorch (everything else is
/// intent-torch's): one list for the dispatch and its tests.
inline constexpr const char* kTorchFreeVerbs[] = {"world", "demos", "infer", "score", "plan", "sprites", "scenes"};

void add_world_verb(CLI::App& app);
void add_demos_verb(CLI::App& app);
void add_infer_verb(CLI::App& app);
void add_score_verb(CLI::App& app);
void add_bench_verb(CLI::App& app);
void add_sprites_verb(CLI::App& app);
void add_tasks_verb(CLI::App& app);
void add_scenes_verb(CLI::App& app);
/// `command_line` is recorded in the prior it writes.
void add_meta_train_verb(CLI::App& app, const std::string& command_line);
void add_eval_verb(CLI::App& app);
void add_model_verb(CLI::App& app);
void add_plan_verb(CLI::App& app);
/// `eval plan` and `eval goal-plan`, registered by add_eval_verb.
void add_plan_evals(CLI::App& eval);
/// `eval deep-irl`, registered by add_eval_verb.
void add_deep_irl_eval(CLI::App& eval);
/// Sets config.family and config.grid: `family` ("" for the one config.prior,
/// else config.pretrained, was meta-trained on; sprite without either) and
/// `size` (0 for the model's grid; 8 without one). Throws intent::Error when
/// `family` is not the model's.
void select_tasks(eval::IrlEvalConfig& config, const std::string& family, int size);
/// --task-set DIR of `eval irl` and `eval plan` into `directory`, refused beside the options the set decides
/// (--family, --size, --setting, --counts, --slip).
void add_task_set_option(CLI::App& verb, std::string& directory);
/// select_tasks without a task set; with one, eval::adopt_task_set, every test and validation task of it
/// unless `verb` was given --tasks or --tuning-tasks.
void choose_tasks(eval::IrlEvalConfig& config, const std::string& task_set, const std::string& family, int size,
                  const CLI::App& verb);
/// --demo-policy, --rationality and --slip of the evaluated tasks (`eval irl`, `eval plan`).
void add_demonstrator_options(CLI::App& verb, eval::IrlEvalConfig& config);
/// --population, --elites and --iterations of the cross-entropy goal search
/// (shared by `plan --scene` and `eval goal-plan`); `prefix` leads each help text.
void add_cem_options(CLI::App& verb, planning::GoalSearchOptions& search, const std::string& prefix = "");
/// `bench plan`, registered by add_bench_verb.
void add_plan_bench(CLI::App& bench);

/// The exit status main() returns after a verb that completed without an
/// error: 0 unless the verb set an expected failure (1: no path found).
int& exit_status();
/// `command_line` is recorded in the goal prior that `goal meta-train` writes.
void add_goal_verb(CLI::App& app, const std::string& command_line);
/// `goal eval`, registered by add_goal_verb.
void add_goal_eval(CLI::App& goal);
/// `goal detect-eval`, registered by add_goal_verb.
void add_goal_detect_eval(CLI::App& goal);
/// `goal calibrate`, registered by add_goal_verb.
void add_goal_calibrate(CLI::App& goal);

}  // namespace intent::cli
