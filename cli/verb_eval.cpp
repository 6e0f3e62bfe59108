// intent eval irl: the MandRIL meta-test protocol against the baselines.

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"
#include "intent/eval/irl_eval.hpp"
#include "intent/eval/irl_eval_summary.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::cli {
namespace {

// On sprites "linear" reads the identities the pixel models must discover: a
// reference of what perfect features give, not a baseline to beat. On grids
// every model reads the same one-hot features.
// The role oracle knows the generator's reward values: a ceiling, labelled so.
std::string method_label(const std::string& method, irl::mandril::TaskFamily family) {
  if (method == "oracle-roles") return "oracle-roles (ceiling)";
  if (method == "tied-linear") return "tied-linear (rival, exact identities)";
  if (method != "linear") return method;
  return family == irl::mandril::TaskFamily::Sprite ? "linear (oracle features)" : "linear (on the features)";
}

// "sprite" or "object": what the family calls an object type.
std::string object_word(const worlds::GridScene& scene) { return scene.family == "sprite" ? "sprite" : "object"; }

// What a cell of B holds, for the table of catastrophic tasks.
std::string cell_content(const worlds::GridScene& b, int cell) {
  const int o = b.object[cell];
  std::string what = o < 0 ? "empty" : object_word(b) + " " + std::to_string(o);
  if (b.task && o == b.task->goal_type) what += " (the goal)";
  if (b.task && (o == b.task->obstacle_types[0] || o == b.task->obstacle_types[1])) what += " (an obstacle)";
  return what + " on " + b.terrain_names[b.terrain[cell]] + " at (" + std::to_string(cell / b.size) + ", " +
         std::to_string(cell % b.size) + ")";
}

// The calibration table of mandril-risk's σ: how well it predicts the point
// estimate's error (nothing when no row has a posterior).
void write_calibration(std::ostream& md, const eval::IrlEvalConfig& config, const eval::IrlEvalReport& report) {
  char line[320];
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> calibration;
  for (const auto& r : report.rows)
    if (r.sd_coverage >= 0)
      calibration[r.shots].first.push_back(r.sd_coverage), calibration[r.shots].second.push_back(r.sd_error_auc);
  if (!calibration.empty()) {
    md << "\n## Calibration of the posterior σ (mandril-risk: risk " << config.risk << ", prior precision "
       << config.prior_precision << ")\n\n"
       << "After an affine alignment r_true ≈ a·r + b of the estimate (least squares over B's cells): the fraction of\n"
       << "cells whose true reward lies within ±2aσ, and the AUC with which σ ranks the cells of above-median\n"
       << "aligned error over the others (0.5: σ says nothing of where the estimate is wrong).\n\n"
       << "| K | within ±2aσ, mean | median | error AUC, mean | median |\n|---:|---:|---:|---:|---:|\n";
    for (const auto& [k, values] : calibration) {
      std::snprintf(line, sizeof line, "| %d | %.3f | %.3f | %.3f | %.3f |\n", k, mean_ci(values.first).first,
                    quantile(values.first, 0.5), mean_ci(values.second).first, quantile(values.second, 0.5));
      md << line;
    }
  }
}

void write_rows(const eval::IrlEvalReport& report, const std::string& dir) {
  std::ostringstream csv;
  csv << "method,shots,task,evd,success,obstacle_auc,argmax,sd_coverage,sd_error_auc\n";
  for (const auto& r : report.rows)
    csv << r.method << "," << r.shots << "," << r.task << "," << r.evd << "," << r.success << "," << r.obstacle_auc
        << "," << r.argmax << "," << r.sd_coverage << "," << r.sd_error_auc << "\n";
  write_file_atomic(dir + "/results.csv", csv.str());
}

// The table of methods × K, and its three charts.
// ", soft demonstrators (β = 3), slip 0.1": what differs from the optimal demonstrator in slip-free worlds
// (nothing for those, so that every table made before reads as it did).
std::string demonstrator_text(const eval::IrlEvalConfig& config) {
  char text[96] = "";
  if (config.demonstrator == irl::ExpertKind::Soft)
    std::snprintf(text, sizeof text, ", soft demonstrators (β = %g)", config.rationality);
  std::string out = text;
  if (config.slip != 0.0) std::snprintf(text, sizeof text, ", slip %g", config.slip), out += text;
  return out;
}

void write_method_table(std::ostream& md, const eval::IrlEvalConfig& config, const eval::IrlEvalSummary& summary,
                        const std::string& dir) {
  char line[320];
  const std::string tasks =
      config.task_set.empty()
          ? config.setting + ", " + std::to_string(config.tasks) + " tasks, " + worlds::to_string(config.counts) +
                " object counts"
          : "the test tasks of task set " + config.task_set + " (" + std::to_string(config.tasks) + ")";
  const bool mdps = config.family == irl::mandril::TaskFamily::Mdp;
  const std::string size = std::to_string(config.grid) + "×" + std::to_string(config.grid);
  md << "# MandRIL evaluation: " << (mdps ? "MDPs" : irl::mandril::to_string(config.family) + " " + size) << ", "
     << tasks << demonstrator_text(config) << "\n\n"
     << "In the rearranged environment B, over tasks: EVD (lower is better), success of the greedy policy, and the\n"
     << "obstacle-ranking AUC (1: the reward puts every obstacle below every free cell); mean ± 95% t-interval and\n"
     << (config.family == irl::mandril::TaskFamily::Sprite
             ? "median. `linear` is handed the sprite identities (oracle features): a reference, not a baseline.\n\n"
         : mdps
             ? "median. MDPs have no goal or obstacle cells: success and the obstacle AUC are not measured (nan).\n"
               "Every method reads the MDPs' per-state features.\n\n"
             : "median. Grid tasks (" + size +
                   "): every method reads the same one-hot terrain and object-type features; the true reward is\n"
                   "linear in them, so `linear` is the exactly specified model: a reference, not a deep baseline.\n\n")
     << "| method | K | EVD mean | EVD median | success mean | success median | obstacle AUC mean | AUC median |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  std::map<std::string, std::array<worlds::Series, 3>> series;  // per method: EVD, success, obstacle AUC
  for (const eval::MethodSummary& c : summary.methods) {
    const std::string label = method_label(c.method, config.family);
    std::snprintf(line, sizeof line, "| %s | %d | %.3f ± %.3f | %.3f | %.3f ± %.3f | %.3f | %.3f ± %.3f | %.3f |\n",
                  label.c_str(), c.shots, c.evd.mean, c.evd.ci, c.evd.median, c.success.mean, c.success.ci,
                  c.success.median, c.obstacle_auc.mean, c.obstacle_auc.ci, c.obstacle_auc.median);
    md << line;
    auto [it, fresh] = series.try_emplace(c.method);
    const eval::MetricSummary* metrics[3] = {&c.evd, &c.success, &c.obstacle_auc};
    for (int i = 0; i < 3; ++i) {
      worlds::Series& line_of = it->second[i];
      if (fresh) line_of.name = label;
      const eval::MetricSummary& m = *metrics[i];
      line_of.x.push_back(c.shots), line_of.y.push_back(m.mean);
      line_of.lo.push_back(m.mean - m.ci), line_of.hi.push_back(m.mean + m.ci);
    }
  }
  std::vector<worlds::Series> charts[3];
  for (const std::string& m : config.methods)
    for (int i = 0; i < 3; ++i) charts[i].push_back(series[m][i]);
  const std::string setting = " (" + config.setting + ")";
  worlds::write_png(dir + "/evd.png", worlds::line_chart(charts[0], "EVD in B vs demonstrations" + setting,
                                                         "demonstrations K", "EVD (lower is better)", true));
  if (mdps) return;  // no success or obstacle ranking to draw
  worlds::write_png(dir + "/success.png", worlds::line_chart(charts[1], "success in B vs demonstrations" + setting,
                                                             "demonstrations K", "success rate", true));
  worlds::write_png(dir + "/obstacle_auc.png",
                    worlds::line_chart(charts[2], "obstacle ranking in B vs demonstrations" + setting,
                                       "demonstrations K", "obstacle-ranking AUC", true));
}

// Paired per task: the same task's EVD under MandRIL minus under each baseline.
void write_paired(std::ostream& md, const eval::IrlEvalConfig& config, const eval::IrlEvalSummary& summary) {
  if (summary.reference.empty()) return;
  char line[320];
  const std::string ours = method_label(summary.reference, config.family);
  md << "\n## Paired differences, EVD of " << ours << " − EVD of the baseline (per task; < 0: " << ours
     << " better)\n\n"
     << "| baseline | K | mean | 95% bootstrap CI | median | tasks " << ours
     << " better |\n|---|---:|---:|---|---:|---:|\n";
  for (const eval::PairedEvd& p : summary.paired) {
    std::snprintf(line, sizeof line, "| %s | %d | %.3f | [%.3f, %.3f] | %.3f | %d / %d |\n",
                  method_label(p.baseline, config.family).c_str(), p.shots, p.mean, p.lo, p.hi, p.median,
                  p.mandril_better, p.tasks);
    md << line;
  }
}

// The catastrophic tasks: what the adapted reward ranked highest instead of the goal.
void write_catastrophes(std::ostream& md, const eval::IrlEvalConfig& config, const eval::IrlEvalReport& report) {
  char line[320];
  const std::vector<worlds::MetaTask> envs = eval::evaluated_environments(config);
  md << "\n## Tasks with EVD > 20\n\n";
  int listed = 0;
  for (const auto& r : report.rows) {
    if (r.evd <= 20) continue;
    if (listed++ == 0)
      md << "| method | K | task | EVD | goal | obstacles | the reward's argmax in B "
            "|\n|---|---:|---:|---:|---|---|---|\n";
    const worlds::GridScene& b = envs[static_cast<std::size_t>(r.task)].query;
    const std::string word = object_word(b);
    std::snprintf(line, sizeof line, "| %s | %d | %d | %.2f | %s %d | %ss %d, %d | %s |\n",
                  method_label(r.method, config.family).c_str(), r.shots, r.task, r.evd, word.c_str(),
                  b.task->goal_type, word.c_str(), b.task->obstacle_types[0], b.task->obstacle_types[1],
                  cell_content(b, r.argmax).c_str());
    md << line;
  }
  if (listed == 0) md << "None.\n";
}

// results.csv, summary.md and the charts; the numbers are eval::summarize_irl_eval()'s.
void write_results(const eval::IrlEvalConfig& config, const eval::IrlEvalReport& report, const std::string& dir) {
  write_rows(report, dir);
  const eval::IrlEvalSummary summary = eval::summarize_irl_eval(config, report);
  std::ostringstream md;
  write_method_table(md, config, summary, dir);
  write_paired(md, config, summary);
  write_calibration(md, config, report);
  write_catastrophes(md, config, report);
  md << "\n## Chosen on the tuning tasks (training split, or a task set's validation tasks: never a test task), per "
        "method and K\n\n```\n"
     << report.tuning.dump(1) << "\n```\n";
  write_file_atomic(dir + "/summary.md", md.str());
}

}  // namespace

void add_demonstrator_options(CLI::App& verb, eval::IrlEvalConfig& config) {
  verb.add_option_function<std::string>(
          "--demo-policy",
          [&config](const std::string& name) { config.demonstrator = irl::parse_expert_kind(name, "--demo-policy"); },
          "Who demonstrates the tasks: optimal (greedy) or soft (sampled from pi ~ exp(beta Q))")
      ->type_name("optimal|soft")
      ->default_str("optimal");
  verb.add_option("--rationality", config.rationality, "With --demo-policy soft: beta (1: the MaxEnt model)")
      ->capture_default_str();
  verb.add_option("--slip", config.slip, "Probability that a move of the tasks' worlds slips to a random neighbour")
      ->capture_default_str();
}

void select_tasks(eval::IrlEvalConfig& config, const std::string& family, int size) {
  const std::string& model = !config.prior.empty() ? config.prior : config.pretrained;
  eval::ModelTasks tasks;
  if (!model.empty()) tasks = eval::model_tasks(model);
  if (!family.empty()) {
    const irl::mandril::TaskFamily chosen = irl::mandril::parse_task_family(family);
    if (!model.empty() && chosen != tasks.family)
      throw Error(model, "--family",
                  "was meta-trained on " + irl::mandril::to_string(tasks.family) + " tasks, not " + family + " tasks");
    tasks.family = chosen;
  }
  config.family = tasks.family;
  config.grid = size > 0 ? size : tasks.grid;
}

void add_task_set_option(CLI::App& verb, std::string& directory) {
  CLI::Option* task_set =
      verb.add_option("--task-set", directory,
                      "Evaluate on this task set's test tasks and tune on its validation tasks (a directory with\n"
                      "tasks.json: docs/formats.md) instead of the family's streams; --tasks and --tuning-tasks\n"
                      "default to all of them, and demonstrations recorded in A are used")
          ->check(CLI::ExistingDirectory);
  for (const char* decided : {"--family", "--size", "--setting", "--counts", "--slip"})
    task_set->excludes(verb.get_option(decided));
}

void choose_tasks(eval::IrlEvalConfig& config, const std::string& task_set, const std::string& family, int size,
                  const CLI::App& verb) {
  if (task_set.empty())
    select_tasks(config, family, size);
  else
    eval::adopt_task_set(config, task_set, verb.count("--tasks") == 0, verb.count("--tuning-tasks") == 0);
}

void add_eval_verb(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Evaluation protocols that write tables and plots");
  eval->require_subcommand(1);
  struct Args {
    eval::IrlEvalConfig config;
    std::string family;  // empty: the models' (parsed into the config's enum in the callback)
    int size = 0;        // 0: the models'
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* irl = eval->add_subcommand(
      "irl",
      "MandRIL meta-test: for each held-out task, K demonstrations in A, adapt, score EVD, success and\n"
      "obstacle ranking in the rearranged B. The baselines' Adam step size, proximal weight and step count,\n"
      "and MandRIL's step count, are chosen per K on training-split tuning tasks. Writes results.csv,\n"
      "summary.md (means, medians, paired differences with bootstrap CIs, the catastrophic tasks), evd.png,\n"
      "success.png and obstacle_auc.png (worlds only: an MDP has no goal cells) into --out.");
  irl->add_option("--family", args->family,
                  "Task family, sprite or grid (default: the one --prior or --pretrained was meta-trained on)");
  irl->add_option("--size", args->size, "Grid size N of the tasks (default: the models'; 8 without one)");
  irl->add_option("--prior", c.prior, "The MandRIL prior (from meta-train)");
  irl->add_option("--pretrained", c.pretrained, "The pretrain-all model (from meta-train --pretrain-all)");
  irl->add_option("--setting", c.setting,
                  "test-seen, test-unseen, or validation (training-split tasks apart from the tuning tasks:\n"
                  "where choices are made before a test run)")
      ->capture_default_str();
  add_counts_option(*irl, c.counts);
  add_demonstrator_options(*irl, c);
  irl->add_option("--shots", c.shots, "Demonstration counts K")->delimiter(',')->capture_default_str();
  irl->add_option("--tasks", c.tasks, "Held-out tasks")->capture_default_str();
  irl->add_option("--methods", c.methods,
                  "mandril, mandril-risk (the same adaptation scored on r - risk*sd, with calibration of sd),\n"
                  "mandril-map (typed priors: MAP under the prior's learned precision, or the implicit prior of\n"
                  "n gradient steps, n tuned), scratch, pretrain-all, linear, tied-linear (a rival: MAP linear\n"
                  "IRL on [terrain, objectness, type] with every type alike in the prior, tuned per K on the\n"
                  "tuning tasks), oracle-roles (a\n"
                  "ceiling: the posterior over the generator's role assignments given the demonstrations)")
      ->delimiter(',')
      ->capture_default_str();
  irl->add_option("--steps", c.prior_steps, "MandRIL adaptation steps (default: chosen per K on the tuning tasks)");
  irl->add_option("--tuning-tasks", c.tuning_tasks, "Training-split tasks that choose each method's adaptation per K")
      ->capture_default_str();
  irl->add_option("--seed", c.seed, "Seed of the test tasks and their demonstrations")->capture_default_str();
  irl->add_option("--risk", c.risk, "mandril-risk: the k of r - k*sd")->capture_default_str();
  irl->add_option("--prior-precision", c.prior_precision,
                  "mandril-risk: the posterior's prior precision (0: the implicit prior of the prior's own\n"
                  "gradient steps, K / (n * alpha) per parameter)")
      ->capture_default_str();
  irl->add_option("--out", args->out, "Output directory (created if missing)")->required();
  irl->add_flag("--resume", c.resume, "Continue a killed run from OUT/eval.ckpt.json (same options)");
  auto task_set = std::make_shared<std::string>();
  add_task_set_option(*irl, *task_set);
  irl->callback([args, irl, task_set] {
    choose_tasks(args->config, *task_set, args->family, args->size, *irl);
    args->config.validate();
    create_output_directory(args->out, "--out");
    // Every run keeps its rows in the checkpoint until the results are written.
    args->config.checkpoint = args->out + "/eval.ckpt.json";
    write_results(args->config, eval::evaluate_irl(args->config), args->out);
    std::error_code ignored;
    std::filesystem::remove(args->config.checkpoint, ignored);
  });
  add_plan_evals(*eval);
  add_deep_irl_eval(*eval);
}

}  // namespace intent::cli
