// intent eval plan | goal-plan: the end-to-end figures of planning with an
// inferred objective. `plan`: rewards adapted by the MandRIL prior from K
// demonstrations of held-out tasks, applied to the rearranged worlds with
// walls added, planned with OMPL + Ipopt; success = the path ends in the true
// goal cell and passes through no obstacle cell. `goal-plan`: goal classifiers
// adapted from K positives of held-out concepts move an object in a scene
// where the concept does not hold; success = the oracle says it holds after.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cli/planner_options.hpp"
#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"
#include "common/statistics.hpp"
#include "goals/flo.hpp"
#include "irl/laplace.hpp"
#include "irl/mandril/evaluate.hpp"
#include "irl/mandril/plan_eval.hpp"
#include "planning/fine_grid.hpp"
#include "planning/goal_search.hpp"
#include "planning/plan_episodes.hpp"
#include "planning/refine.hpp"
#include "planning/render_plan.hpp"
#include "worlds/nav2d.hpp"
#include "worlds/png.hpp"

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
  irl::mandril::PlanEvalConfig config;
  std::string family;  ///< "": the prior's
  int size = 0;        ///< 0: the prior's grid
  PlannerArgs planner_args;
  std::string out;
};

// results.csv: a row per plan, in the order planned.
void write_plan_rows(const irl::mandril::PlanEvalReport& report, const std::string& dir) {
  std::ostringstream csv;
  csv << "task,reward,risk,solved,failure,success,cost,message\n";
  for (const irl::mandril::PlanEvalRow& r : report.rows)
    csv << r.task << "," << (r.truth ? "true" : "inferred") << "," << r.risk << "," << r.solved << ","
        << planning::describe(r.failure) << "," << r.success << "," << r.cost << ",\"" << r.message << "\"\n";
  write_file_atomic(dir + "/results.csv", csv.str());
}

// summary.md: the protocol in a paragraph, then a row per setting.
std::string plan_summary(const PlanEvalArgs& args, const irl::mandril::PlanEvalReport& report) {
  const irl::mandril::EvalConfig& c = args.config.tasks;
  const std::vector<double>& risks = args.config.risks;
  const bool several = std::set<double>(risks.begin(), risks.end()).size() > 1;
  std::ostringstream md;
  md << "# Planning with MandRIL-inferred rewards\n\n"
     << "Held-out " << irl::mandril::to_string(c.family) << " " << c.grid << "×" << c.grid << " " << c.setting
     << " tasks (" << worlds::to_string(c.counts) << " object counts): " << args.config.shots
     << " demonstrations in A, the prior `" << c.prior << "` adapted, applied to the rearranged B with "
     << args.config.walls << " walls; " << planning::to_string(args.config.plan.planner) << " for "
     << args.config.plan.time_s << " s, refine " << args.planner_args.refine << ", robot " << args.planner_args.robot
     << ", from the start cell farthest from the true goal "
     << "to the argmax of the reward. Success: the path ends in the true goal cell, passes through no obstacle cell, "
        "and touches no "
     << "wall; a failure is counted under the first of these it breaks. Success with its 95% Wilson interval.";
  if (*std::max_element(risks.begin(), risks.end()) > 0)
    md << " `risk κ` plans on r − κσ (σ: the Laplace posterior over the adapted head, prior precision "
       << args.config.prior_precision
       << "), the goal kept at the point estimate's best cell; κ = " << report.chosen_risk
       << (several ? " was chosen on " + std::to_string(c.tuning_tasks) +
                         " training-split tuning tasks (most successes, ties to the smaller κ)."
                   : ".");
  const std::vector<planning::PlanFailure> causes{planning::PlanFailure::NoPath, planning::PlanFailure::WrongGoal,
                                                  planning::PlanFailure::ObstacleCell,
                                                  planning::PlanFailure::Collision};
  md << " The cost ratio: the path's cost under the true reward's cost field over the true reward's own plan, "
        "median over the tasks both solved.\n\n| reward | success |";
  for (planning::PlanFailure f : causes) md << " " << planning::describe(f) << " |";
  md << " cost ratio |\n|---|---:|";
  for (std::size_t k = 0; k <= causes.size(); ++k) md << "---:|";
  md << "\n";
  for (const irl::mandril::PlanEvalSetting& s : report.settings) {
    std::map<planning::PlanFailure, int> outcomes = s.outcomes;
    md << "| " << s.label << (s.chosen && several ? " (chosen)" : "") << " | "
       << percent(outcomes[planning::PlanFailure::None], report.tasks) << " |";
    for (planning::PlanFailure f : causes) md << " " << outcomes[f] << " |";
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, " %.3f |", s.median_cost_ratio);
    md << (s.truth ? " 1 |" : ratio) << "\n";
  }
  return md.str();
}

void run_plan_eval(PlanEvalArgs& args) {
  select_tasks(args.config.tasks, args.family, args.size);
  create_output_directory(args.out, "--out");
  args.config.plan = args.planner_args.applied_to(args.config.plan);
  // Pictures of the first tasks: the true reward's plan and the chosen κ's.
  const auto draw = [&](int j, const irl::mandril::PlanEvalSetting& setting, const worlds::GridScene& scene,
                        const Eigen::VectorXd& reward, const planning::PlanEpisode& episode) {
    if (j >= kPictures || !(setting.truth || setting.chosen)) return;
    const planning::WorldPlan& plan = episode.plan;
    const std::string title = "task " + std::to_string(j) + ", " + setting.label +
                              " reward: " + planning::describe(episode.failure) +
                              (plan.plan.solved() ? "" : " (" + plan.plan.message() + ")");
    worlds::write_png(args.out + "/plan-" + std::to_string(j) + "-" + (setting.truth ? "true" : "inferred") + ".png",
                      planning::render_plan(planning::world_cost_field(reward, scene.size), scene, plan,
                                            args.config.plan.robot, title));
  };
  const irl::mandril::PlanEvalReport report = irl::mandril::evaluate_plans(args.config, draw);
  write_plan_rows(report, args.out);
  const std::string md = plan_summary(args, report);
  write_file_atomic(args.out + "/summary.md", md);
  std::printf("%s", md.c_str());
}

struct GoalPlanEvalArgs {
  std::string prior = "data/goals/posterior.pt", split = "test", out;
  std::vector<std::string> families{"zone", "near", "offset"};
  int concepts = 32, shots = 5, steps = -1;
  std::uint64_t seed = 1;
  planning::GoalSearchOptions search;
};

// What a goal-plan evaluation counts, for one family or all.
struct GoalPlanTally {
  int started = 0, collisions = 0, success[3] = {0, 0, 0};
  std::vector<double> errors, placement_aucs;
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
std::string goal_plan_summary(const GoalPlanEvalArgs& args, const std::map<std::string, GoalPlanTally>& by_family,
                              const GoalPlanTally& all, int unstarted) {
  std::ostringstream md;
  md << "# Classifier-driven goals\n\n"
     << args.concepts << " held-out (" << args.split << ") concepts; the prior `" << args.prior << "` adapted from "
     << args.shots
     << " positives; in a positive scene of each concept with the concept's object moved to a random free place where "
        "the concept no longer holds, CEM ("
     << args.search.population << " candidates, " << args.search.elites << " elites, " << args.search.iterations
     << " iterations, objective the mean log p (from the log-odds) over " << args.search.perturbations
     << " renderings with moves of up to " << args.search.jitter_px
     << " px; 4x as many uniform candidates first) and local refinements around the last elites' mean and the best "
        "candidate choose where the concept's object goes, "
     << planning::to_string(args.search.planner) << " for " << args.search.time_s
     << " s carries it. Judged where the executed path ends: success at 4 px is a collision-free path and the oracle "
        "(an offset's target within its 4-px tolerance); at 6 and 8 px the object may be 2 and 4 px further from "
        "where the concept holds. Placement error: how far it is from there (0 where the concept holds). Placement "
        "AUC: in each start "
        "scene, the classifier's log-odds at every free place of the object on a 1-px grid, the places where the "
        "concept holds against the rest (the ranking the search needs).\n\n"
     << "| family | started | success at 4 px | at 6 px | at 8 px | median placement error px | mean | collisions "
        "| placement AUC mean | median |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const GoalPlanTally& t) {
    md << "| " << name << " | " << t.started << " | " << percent(t.success[0], t.started) << " | "
       << percent(t.success[1], t.started) << " | " << percent(t.success[2], t.started) << " | "
       << two_averages(t.errors, "%.2f | %.2f", "0.00 | 0.00", false) << " | " << t.collisions << " | "
       << two_averages(t.placement_aucs, "%.3f | %.3f", "– | –", true) << " |\n";
  };
  for (const auto& [name, t] : by_family) row(name, t);
  row("all", all);
  if (unstarted > 0)
    md << "\n"
       << unstarted << " concept" << (unstarted == 1 ? "" : "s")
       << " had no start scene (no place for the object where the concept does not hold): skipped, not counted.\n";
  return md.str();
}

void run_goal_plan_eval(GoalPlanEvalArgs& args) {
  create_output_directory(args.out, "--out");
  std::vector<worlds::ConceptFamily> families;
  for (const std::string& f : args.families) families.push_back(worlds::parse_family(f));
  const worlds::ConceptSplit split = worlds::parse_concept_split(args.split);
  const goals::GoalClassifier prior = goals::GoalClassifier::load(args.prior);
  // Success at 4, 6 and 8 px: the object's centre within 0, 2, 4 px of where the concept holds (an offset's
  // target within 4, 6, 8 px, its tolerance being 4).
  constexpr double kJudgedAtPx[] = {4, 6, 8};
  constexpr double kTolerancePx = 4;
  std::ostringstream csv;
  csv << "concept,spec,started,score,objective,solved,collision_free,placement_error_px,success_4px,success_6px,"
         "success_8px,placement_auc\n";
  std::map<std::string, GoalPlanTally> by_family;
  GoalPlanTally all;
  int unstarted = 0;
  Progress progress("eval goal-plan", args.concepts, "concept");
  for (int j = 0; j < args.concepts; ++j) {
    Rng rng = Rng(args.seed).split(0x90a1).split(static_cast<std::uint64_t>(j));
    const worlds::Concept concept = worlds::sample_concept(families[j % families.size()], split, rng);
    std::vector<cv::Mat> positives;
    for (int k = 0; k < args.shots; ++k)
      positives.push_back(worlds::render_tabletop(worlds::sample_positive(concept, split, rng)));
    const goals::GoalClassifier classifier = prior.adapted(positives, args.steps);
    planning::GoalSearchOptions search = args.search;
    search.seed = args.seed * 7919 + static_cast<std::uint64_t>(j);
    const planning::GoalPlanEpisode episode = planning::goal_plan_episode(
        concept, split, [&](const std::vector<cv::Mat>& images) { return classifier.log_odds(images); }, search, rng,
        true);
    csv << j << ",\"" << concept.spec() << "\"," << bool(episode.start);
    if (!episode.start) {
      ++unstarted;
      csv << ",,,,,,,,,\n";
      progress.update(j + 1, "skipped");
      continue;
    }
    bool ok[3];
    for (int k = 0; k < 3; ++k) ok[k] = episode.success(kJudgedAtPx[k] - kTolerancePx);
    for (GoalPlanTally* t : {&by_family[worlds::to_string(concept.family)], &all}) {
      ++t->started;
      t->collisions += episode.found.solved() && !episode.collision_free;
      for (int k = 0; k < 3; ++k) t->success[k] += ok[k];
      t->errors.push_back(episode.placement_error);
      if (!std::isnan(episode.placement_auc)) t->placement_aucs.push_back(episode.placement_auc);
    }
    csv << "," << episode.found.score << "," << episode.found.objective << "," << episode.found.solved() << ","
        << episode.collision_free << "," << episode.placement_error << "," << ok[0] << "," << ok[1] << "," << ok[2]
        << "," << episode.placement_auc << "\n";
    if (j < kPictures)
      worlds::write_png(args.out + "/goal-plan-" + std::to_string(j) + ".png",
                        planning::render_goal_search(*episode.start, episode.found));
    progress.update(j + 1, "success " + std::to_string(all.success[0]));
  }
  progress.finish();
  write_file_atomic(args.out + "/results.csv", csv.str());
  const std::string md = goal_plan_summary(args, by_family, all, unstarted);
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
  plan->add_option("--size", args->size, "Grid size N of the tasks (default: the prior's)")->check(CLI::Range(3, 64));
  plan->add_option("--setting", c.setting, "test-seen or test-unseen")->capture_default_str();
  add_counts_option(*plan, c.counts);
  plan->add_option("--tasks", c.tasks, "Held-out tasks")->check(CLI::Range(2, 10000))->capture_default_str();
  plan->add_option("--shots", args->config.shots, "Demonstrations K")->check(CLI::Range(1, 16))->capture_default_str();
  plan->add_option("--walls", args->config.walls, "Walls added to each rearranged world")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  add_planner_options(*plan, args->planner_args);
  plan->add_option("--seed", c.seed, "Seed of the tasks (as intent eval irl) and of the walls")->capture_default_str();
  plan->add_option("--risk", args->config.risks,
                   "Risk levels k: plan on r - k*sd (Laplace posterior sd of the adapted reward); several: each is\n"
                   "reported, and the one with the most successes on training-split tuning tasks is marked chosen")
      ->delimiter(',')
      ->check(non_negative_number())
      ->capture_default_str();
  plan->add_option("--prior-precision", args->config.prior_precision,
                   "With --risk: the posterior's prior precision (0: the implicit prior of the prior's own\n"
                   "gradient steps, K / (n * alpha) per parameter)")
      ->check(non_negative_number())
      ->capture_default_str();
  plan->add_option("--tuning-tasks", c.tuning_tasks, "Training-split tasks that choose the adaptation and the risk")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  plan->add_option("--out", args->out, "Output directory")->required();
  plan->callback([args] { run_plan_eval(*args); });

  auto goal = std::make_shared<GoalPlanEvalArgs>();
  CLI::App* goal_plan = eval.add_subcommand(
      "goal-plan",
      "Classifier-driven goals on held-out concepts: adapt the FLO prior from K positives, move the concept's object\n"
      "in a scene where the concept does not hold (CEM + planning), judge by the oracle. Writes results.csv,\n"
      "summary.md and pictures of the first concepts into --out.");
  goal_plan->add_option("--prior", goal->prior, "The goal prior (goal meta-train or goal posterior-prior)")
      ->capture_default_str();
  goal_plan->add_option("--concepts", goal->concepts, "Held-out concepts")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  goal_plan->add_option("--shots", goal->shots, "Positives K")->check(CLI::Range(1, 100))->capture_default_str();
  goal_plan->add_option("--families", goal->families, "Concept families (a movable object can satisfy)")
      ->delimiter(',')
      ->capture_default_str();
  goal_plan->add_option("--split", goal->split, "Concept split")->capture_default_str();
  goal_plan->add_option("--steps", goal->steps, "Adaptation steps (-1: as chosen on validation concepts in training)")
      ->check(CLI::Range(-1, 1000))
      ->capture_default_str();
  add_cem_options(*goal_plan, goal->search);
  goal_plan->add_option("--time", goal->search.time_s, "Planning time, seconds")
      ->check(positive_number())
      ->capture_default_str();
  goal_plan->add_option("--seed", goal->seed, "Seed")->capture_default_str();
  goal_plan->add_option("--out", goal->out, "Output directory")->required();
  goal_plan->callback([goal] { run_goal_plan_eval(*goal); });
}

}  // namespace intent::cli
