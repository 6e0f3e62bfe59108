// intent eval plan | goal-plan: the end-to-end figures of planning with an
// inferred objective. `plan`: rewards adapted by the MandRIL prior from K
// demonstrations of held-out tasks, applied to the rearranged worlds with
// walls added, planned with OMPL + Ipopt; success = the path ends in the true
// goal cell and passes through no obstacle cell. `goal-plan`: goal classifiers
// adapted from K positives of held-out concepts move an object in a scene
// where the concept does not hold; success = the oracle says it holds after.

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "cli/planner_options.hpp"
#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"
#include "intent/eval/goal_plan_eval.hpp"
#include "intent/eval/irl_eval.hpp"
#include "intent/eval/plan_episodes.hpp"
#include "intent/eval/plan_eval.hpp"
#include "intent/planning/goal_search.hpp"
#include "intent/planning/render_plan.hpp"
#include "intent/worlds/png.hpp"

namespace intent::cli {
namespace {

constexpr int kPictures = 4;  // tasks / concepts drawn as PNGs

// "k/n (p%, 95% CI lo–hi%)", the Wilson interval.
std::string percent(int k, int n) {
  const auto [lo, hi] = proportion_ci(k, n);
  char text[80];
  std::snprintf(text, sizeof text, "%d/%d (%.0f%%, CI %.0f–%.0f%%)", k, n, n ? 100.0 * k / n : 0.0, 100 * lo, 100 * hi);
  return text;
}

struct PlanEvalArgs {
  eval::PlanEvalConfig config;
  std::string family;    ///< "": the prior's
  int size = 0;          ///< 0: the prior's grid
  std::string task_set;  ///< "": the streams; else a task set whose test worlds are planned in
  PlannerArgs planner_args;
  std::string out;
};

// results.csv: a row per plan, in the order planned.
void write_plan_rows(const eval::PlanEvalReport& report, const std::string& dir) {
  std::ostringstream csv;
  csv << "task,reward,risk,solved,failure,success,feasible,cost,unrefined_cost,refine_iterations,refine_converged,"
         "message\n";
  for (const eval::PlanEvalRow& r : report.rows)
    csv << r.task << "," << (r.truth ? "true" : "inferred") << "," << r.risk << "," << r.solved << ","
        << eval::describe(r.failure) << "," << r.success << "," << r.feasible << "," << r.cost << ","
        << r.unrefined_cost << "," << r.refine_iterations << "," << r.refine_converged << ",\"" << r.message << "\"\n";
  write_file_atomic(dir + "/results.csv", csv.str());
}

// What Ipopt did, over every refinement of the run: how often it converged, in how many iterations, and the
// share of the unrefined path's cost it saved (medians).
std::string refinement_summary(const eval::PlanEvalReport& report) {
  std::vector<double> iterations, saved;
  int converged = 0;
  for (const eval::PlanEvalRow& r : report.rows) {
    if (r.refine_iterations < 0) continue;
    iterations.push_back(r.refine_iterations);
    saved.push_back(r.unrefined_cost > 0 ? 1.0 - r.cost / r.unrefined_cost : 0.0);
    converged += r.refine_converged;
  }
  if (iterations.empty()) return "";
  char line[256];
  std::snprintf(line, sizeof line,
                "\nRefinement: Ipopt converged (its tolerance or its acceptable level) in %d of %zu refinements, in a "
                "median of %.0f iterations, and saved a median %.1f%% of the planner's path cost.\n",
                converged, iterations.size(), quantile(iterations, 0.5), 100.0 * quantile(saved, 0.5));
  return line;
}

// summary.md: the protocol in a paragraph, then a row per setting.
std::string plan_summary(const PlanEvalArgs& args, const eval::PlanEvalReport& report) {
  const eval::IrlEvalConfig& c = args.config.tasks;
  const bool several = report.settings.size() > 2;  // "true" and more than one κ
  std::ostringstream md;
  md << "# Planning with MandRIL-inferred rewards\n\n"
     << "Held-out " << irl::mandril::to_string(c.family) << " " << c.grid << "×" << c.grid << " "
     << (c.task_set.empty() ? c.setting + " tasks (" + worlds::to_string(c.counts) + " object counts)"
                            : "test tasks of task set " + c.task_set)
     << ": " << args.config.shots << " demonstrations in A, the prior `" << c.prior
     << "` adapted, applied to the rearranged B with " << args.config.walls << " walls; "
     << planning::to_string(args.config.plan.planner) << " for " << args.config.plan.time_s << " s, refine "
     << args.planner_args.refine << ", robot " << args.planner_args.robot
     << ", from the start cell farthest from the true goal "
     << "to the argmax of the reward. Success: the path ends in the true goal cell, passes through no obstacle cell, "
        "and touches no "
     << "wall; a failure is counted under the first of these it breaks. Success with its 95% Wilson interval.";
  if (report.settings.back().risk > 0)  // the settings' κ ascend
    md << " `risk κ` plans on r − κσ (σ: the Laplace posterior over the adapted head, prior precision "
       << args.config.prior_precision
       << "), the goal kept at the point estimate's best cell; κ = " << report.chosen_risk
       << (several ? " was chosen on " + std::to_string(c.tuning_tasks) +
                         " training-split tuning tasks (most successes, ties to the smaller κ)."
                   : ".");
  const std::vector<eval::PlanFailure> causes{eval::PlanFailure::NoPath, eval::PlanFailure::WrongGoal,
                                              eval::PlanFailure::ObstacleCell, eval::PlanFailure::Collision};
  md << " The cost ratio: the path's cost under the true reward's cost field over the true reward's own plan, "
        "median over the tasks both solved. Feasible: the "
     << report.feasible_tasks << " of " << report.tasks
     << " tasks where a route from a start cell to the goal enters no obstacle cell and passes the walls "
        "(no reward can succeed on the others).\n\n| reward | success | success on feasible |";
  for (eval::PlanFailure f : causes) md << " " << eval::describe(f) << " |";
  md << " cost ratio |\n|---|---:|---:|";
  for (std::size_t k = 0; k <= causes.size(); ++k) md << "---:|";
  md << "\n";
  for (const eval::PlanEvalSetting& s : report.settings) {
    std::map<eval::PlanFailure, int> outcomes = s.outcomes;
    md << "| " << s.label << (s.chosen && several ? " (chosen)" : "") << " | "
       << percent(outcomes[eval::PlanFailure::None], report.tasks) << " | "
       << percent(s.feasible_successes, report.feasible_tasks) << " |";
    for (eval::PlanFailure f : causes) md << " " << outcomes[f] << " |";
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, " %.3f |", s.median_cost_ratio);
    md << (s.truth ? " 1 |" : ratio) << "\n";
  }
  md << refinement_summary(report);
  return md.str();
}

void run_plan_eval(PlanEvalArgs& args, const CLI::App& verb) {
  choose_tasks(args.config.tasks, args.task_set, args.family, args.size, verb);
  args.config.plan = args.planner_args.applied_to(args.config.plan);
  args.config.validate();  // before anything is written
  create_output_directory(args.out, "--out");
  // Pictures of the first tasks: the true reward's plan and the chosen κ's.
  const auto draw = [&](int j, const eval::PlanEvalSetting& setting, const worlds::GridScene& scene,
                        const Eigen::VectorXd& reward, const eval::PlanEpisode& episode) {
    if (j >= kPictures || !(setting.truth || setting.chosen)) return;
    const planning::WorldPlan& plan = episode.plan;
    const std::string title = "task " + std::to_string(j) + ", " + setting.label +
                              " reward: " + eval::describe(episode.failure) +
                              (plan.plan.solved() ? "" : " (" + plan.plan.message() + ")");
    worlds::write_png(args.out + "/plan-" + std::to_string(j) + "-" + (setting.truth ? "true" : "inferred") + ".png",
                      planning::render_plan(planning::world_cost_field(reward, scene.size), scene, plan,
                                            args.config.plan.robot, title));
  };
  const eval::PlanEvalReport report = eval::evaluate_plans(args.config, draw);
  write_plan_rows(report, args.out);
  const std::string md = plan_summary(args, report);
  write_file_atomic(args.out + "/summary.md", md);
  std::printf("%s", md.c_str());
}

struct GoalPlanEvalArgs {
  eval::GoalPlanEvalConfig config;
  std::string split = "test", out;
  std::vector<std::string> families{"zone", "near", "offset"};  // parsed into the config in the callback
};

// The median and the mean of `values` (the mean first with `mean_first`) in
// `format`, which takes two numbers; `none` when there are none.
std::string two_averages(const std::vector<double>& values, const char* format, const char* none, bool mean_first) {
  if (values.empty()) return none;
  double mean = 0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  const double median = quantile(values, 0.5);
  char text[64];
  std::snprintf(text, sizeof text, format, mean_first ? mean : median, mean_first ? median : mean);
  return text;
}

// summary.md of a goal-plan evaluation.
std::string goal_plan_summary(const GoalPlanEvalArgs& args, const eval::GoalPlanReport& report) {
  const eval::GoalPlanEvalConfig& c = args.config;
  std::ostringstream md;
  md << "# Classifier-driven goals\n\n"
     << c.concepts << " held-out (" << args.split << ") concepts; the prior `" << c.prior << "` adapted from "
     << c.shots
     << " positives; in a positive scene of each concept with the concept's object moved to a random free place where "
        "the concept no longer holds, CEM ("
     << c.search.population << " candidates, " << c.search.elites << " elites, " << c.search.iterations
     << " iterations, objective the mean log p (from the log-odds) over " << c.search.perturbations
     << " renderings with moves of up to " << c.search.jitter_px
     << " px; 4x as many uniform candidates first) and local refinements around the last elites' mean and the best "
        "candidate choose where the concept's object goes, "
     << planning::to_string(c.search.planner) << " for " << c.search.time_s
     << " s carries it. Judged where the executed path ends: success at 4 px is a collision-free path and the oracle "
        "(an offset's target within its 4-px tolerance); at 6 and 8 px the object may be 2 and 4 px further from "
        "where the concept holds. Placement error: how far it is from there (0 where the concept holds). Placement "
        "AUC: in each start "
        "scene, the classifier's log-odds at every free place of the object on a 1-px grid, the places where the "
        "concept holds against the rest (the ranking the search needs). Model's choice: the object the adapted "
        "model's top hypothesis is about (what `plan --scene` moves by default; a FLO model names none), how often "
        "it is the concept's object, and the success at 4 px moving it.\n\n"
     << "| family | started | success at 4 px | at 6 px | at 8 px | median placement error px | mean | collisions "
        "| placement AUC mean | median | model's choice = concept's object | success at 4 px, model's choice "
        "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const eval::GoalPlanTally& t) {
    md << "| " << name << " | " << t.started << " | " << percent(t.success[0], t.started) << " | "
       << percent(t.success[1], t.started) << " | " << percent(t.success[2], t.started) << " | "
       << two_averages(t.errors, "%.2f | %.2f", "0.00 | 0.00", false) << " | " << t.collisions << " | "
       << two_averages(t.placement_aucs, "%.3f | %.3f", "– | –", true) << " | " << t.model_chose_oracle << "/"
       << t.started << " | " << percent(t.model_success[0], t.started) << " |\n";
  };
  for (const auto& [name, t] : report.by_family) row(name, t);
  row("all", report.all);
  if (report.unstarted > 0)
    md << "\n"
       << report.unstarted << " concept" << (report.unstarted == 1 ? "" : "s")
       << " had no start scene (no place for the object where the concept does not hold): skipped, not counted.\n";
  return md.str();
}

void run_goal_plan_eval(GoalPlanEvalArgs& args) {
  args.config.families.clear();
  for (const std::string& f : args.families) args.config.families.push_back(worlds::parse_family(f));
  args.config.split = worlds::parse_concept_split(args.split);
  args.config.validate();  // before anything is written
  create_output_directory(args.out, "--out");
  const eval::GoalPlanReport report =
      eval::evaluate_goal_plans(args.config, [&](int j, const eval::GoalPlanEpisode& episode) {
        if (j < kPictures)
          worlds::write_png(args.out + "/goal-plan-" + std::to_string(j) + ".png",
                            planning::render_goal_search(*episode.start, episode.found));
      });
  std::ostringstream csv;
  csv << "concept,spec,started,score,objective,solved,collision_free,placement_error_px,success_4px,success_6px,"
         "success_8px,placement_auc,model_movable,model_chose_oracle,model_success_4px\n";
  for (const eval::GoalPlanRow& r : report.rows) {
    csv << r.concept << ",\"" << r.spec << "\"," << r.started;
    if (!r.started) {
      csv << ",,,,,,,,,,,,\n";
      continue;
    }
    csv << "," << r.score << "," << r.objective << "," << r.solved << "," << r.collision_free << ","
        << r.placement_error_px << "," << r.success[0] << "," << r.success[1] << "," << r.success[2] << ","
        << r.placement_auc << "," << r.model_movable << "," << r.model_chose_oracle << "," << r.model_success[0]
        << "\n";
  }
  write_file_atomic(args.out + "/results.csv", csv.str());
  const std::string md = goal_plan_summary(args, report);
  write_file_atomic(args.out + "/summary.md", md);
  std::printf("%s", md.c_str());
}

}  // namespace

void add_plan_evals(CLI::App& eval) {
  auto args = std::make_shared<PlanEvalArgs>();
  auto& c = args->config.tasks;
  c.prior = "data/priors/sprite.pt";
  CLI::App* plan = eval.add_subcommand(
      "plan",
      "Plan with rewards inferred from K demonstrations of held-out tasks (MandRIL prior) in the rearranged worlds\n"
      "with walls; success = reaching the true goal cell through no obstacle cell. With --risk, also on the\n"
      "reward's lower confidence bound. Writes results.csv, summary.md and pictures of the first tasks into --out.");
  plan->add_option("--prior", c.prior, "The MandRIL prior (sprite or grid)")->capture_default_str();
  plan->add_option("--family", args->family, "Task family (default: the prior's)");
  plan->add_option("--size", args->size, "Grid size N of the tasks (default: the prior's)");
  plan->add_option("--setting", c.setting, "test-seen or test-unseen")->capture_default_str();
  add_counts_option(*plan, c.counts);
  add_demonstrator_options(*plan, c);
  plan->add_option("--tasks", c.tasks, "Held-out tasks")->capture_default_str();
  plan->add_option("--shots", args->config.shots, "Demonstrations K")->capture_default_str();
  plan->add_option("--walls", args->config.walls, "Walls added to each rearranged world")->capture_default_str();
  add_planner_options(*plan, args->planner_args);
  plan->add_option("--seed", c.seed, "Seed of the tasks (as intent eval irl) and of the walls")->capture_default_str();
  plan->add_option("--risk", args->config.risks,
                   "Risk levels k: plan on r - k*sd (Laplace posterior sd of the adapted reward); several: each is\n"
                   "reported, and the one with the most successes on training-split tuning tasks is marked chosen")
      ->delimiter(',')
      ->capture_default_str();
  plan->add_option("--prior-precision", args->config.prior_precision,
                   "With --risk: the posterior's prior precision (0: the implicit prior of the prior's own\n"
                   "gradient steps, K / (n * alpha) per parameter)")
      ->capture_default_str();
  plan->add_option("--tuning-tasks", c.tuning_tasks, "Training-split tasks that choose the adaptation and the risk")
      ->capture_default_str();
  plan->add_option("--out", args->out, "Output directory")->required();
  add_task_set_option(*plan, args->task_set);
  plan->callback([args, plan] { run_plan_eval(*args, *plan); });

  auto goal = std::make_shared<GoalPlanEvalArgs>();
  CLI::App* goal_plan = eval.add_subcommand(
      "goal-plan",
      "Classifier-driven goals on held-out concepts: adapt the FLO prior from K positives, move the concept's object\n"
      "in a scene where the concept does not hold (CEM + planning), judge by the oracle. Writes results.csv,\n"
      "summary.md and pictures of the first concepts into --out.");
  goal_plan->add_option("--prior", goal->config.prior, "The goal prior (goal meta-train or goal posterior-prior)")
      ->capture_default_str();
  goal_plan->add_option("--concepts", goal->config.concepts, "Held-out concepts")->capture_default_str();
  goal_plan->add_option("--shots", goal->config.shots, "Positives K")->capture_default_str();
  goal_plan->add_option("--families", goal->families, "Concept families (a movable object can satisfy)")
      ->delimiter(',')
      ->capture_default_str();
  goal_plan->add_option("--split", goal->split, "Concept split")->capture_default_str();
  goal_plan
      ->add_option("--steps", goal->config.steps, "Adaptation steps (-1: as chosen on validation concepts in training)")
      ->capture_default_str();
  add_cem_options(*goal_plan, goal->config.search);
  goal_plan->add_option("--time", goal->config.search.time_s, "Planning time, seconds")->capture_default_str();
  goal_plan->add_option("--seed", goal->config.seed, "Seed")->capture_default_str();
  goal_plan->add_option("--out", goal->out, "Output directory")->required();
  goal_plan->callback([goal] { run_goal_plan_eval(*goal); });
}

}  // namespace intent::cli
