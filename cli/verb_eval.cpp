// intent eval irl: the MandRIL meta-test protocol against the baselines.

#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/statistics.hpp"
#include "irl/mandril/evaluate.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"

namespace intent::cli {
namespace {

void write_results(const irl::mandril::EvalConfig& config, const irl::mandril::EvalReport& report,
                   const std::string& dir) {
  std::ostringstream csv;
  csv << "method,shots,task,evd,success\n";
  for (const auto& r : report.rows)
    csv << r.method << "," << r.shots << "," << r.task << "," << r.evd << "," << r.success << "\n";
  write_file_atomic(dir + "/results.csv", csv.str());

  std::map<std::pair<std::string, int>, std::pair<std::vector<double>, std::vector<double>>> groups;
  for (const auto& r : report.rows) {
    groups[{r.method, r.shots}].first.push_back(r.evd);
    groups[{r.method, r.shots}].second.push_back(r.success);
  }
  std::ostringstream md;
  md << "# MandRIL evaluation: " << config.setting << ", " << config.tasks << " tasks\n\n"
     << "EVD (lower is better) and success rate in the rearranged environment B, mean ± 95% CI over tasks.\n\n"
     << "| method | K | EVD | success |\n|---|---:|---:|---:|\n";
  std::vector<worlds::Series> evd_series, success_series;
  for (const std::string& m : config.methods) {
    worlds::Series e{m, {}, {}, {}, {}}, s{m, {}, {}, {}, {}};
    for (int k : config.shots) {
      const auto& g = groups[{m, k}];
      const auto [em, eci] = mean_ci(g.first);
      const auto [sm, sci] = mean_ci(g.second);
      char line[160];
      std::snprintf(line, sizeof line, "| %s | %d | %.3f ± %.3f | %.3f ± %.3f |\n", m.c_str(), k, em, eci, sm, sci);
      md << line;
      e.x.push_back(k), e.y.push_back(em), e.lo.push_back(em - eci), e.hi.push_back(em + eci);
      s.x.push_back(k), s.y.push_back(sm), s.lo.push_back(sm - sci), s.hi.push_back(sm + sci);
    }
    evd_series.push_back(e);
    success_series.push_back(s);
  }
  md << "\nChosen on validation tasks (training split, K = 4): `" << report.tuning.dump() << "`\n";
  write_file_atomic(dir + "/summary.md", md.str());
  worlds::write_png(dir + "/evd.png",
                    worlds::line_chart(evd_series, "EVD in B vs demonstrations (" + config.setting + ")",
                                       "demonstrations K", "EVD (lower is better)", true));
  worlds::write_png(dir + "/success.png",
                    worlds::line_chart(success_series, "success in B vs demonstrations (" + config.setting + ")",
                                       "demonstrations K", "success rate", true));
}

}  // namespace

void add_eval_verb(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Evaluation protocols that write tables and plots");
  eval->require_subcommand(1);
  struct Args {
    irl::mandril::EvalConfig config;
    std::string family = "sprite";  // parsed into the config's enum in the callback
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* irl = eval->add_subcommand(
      "irl",
      "MandRIL meta-test: for each held-out task, K demonstrations in A, adapt, score EVD and success in the\n"
      "rearranged B. Writes results.csv, summary.md, evd.png and success.png into --out.");
  irl->add_option("--family", args->family, "Task family")->capture_default_str();
  irl->add_option("--prior", c.prior, "The MandRIL prior (from meta-train)");
  irl->add_option("--pretrained", c.pretrained, "The pretrain-all model (from meta-train --pretrain-all)");
  irl->add_option("--setting", c.setting, "test-seen or test-unseen")->capture_default_str();
  irl->add_option("--shots", c.shots, "Demonstration counts K")->delimiter(',')->capture_default_str();
  irl->add_option("--tasks", c.tasks, "Held-out tasks")->capture_default_str();
  irl->add_option("--methods", c.methods, "mandril, scratch, pretrain-all, linear")
      ->delimiter(',')
      ->capture_default_str();
  irl->add_option("--steps", c.prior_steps, "MandRIL adaptation steps (default: as in meta-training)");
  irl->add_option("--tuning-tasks", c.tuning_tasks, "Validation tasks for the baselines' lr and steps")
      ->capture_default_str();
  irl->add_option("--seed", c.seed, "Seed of the test tasks and their demonstrations")->capture_default_str();
  irl->add_option("--out", args->out, "Output directory (created if missing)")->required();
  irl->add_flag("--resume", c.resume, "Continue a killed run from OUT/eval.ckpt.json (same options)");
  irl->callback([args] {
    args->config.family = irl::mandril::parse_task_family(args->family);
    args->config.validate();
    create_output_directory(args->out, "--out");
    // Every run keeps its rows in the checkpoint until the results are written.
    args->config.checkpoint = args->out + "/eval.ckpt.json";
    write_results(args->config, irl::mandril::evaluate_irl(args->config), args->out);
    std::error_code ignored;
    std::filesystem::remove(args->config.checkpoint, ignored);
  });
  add_plan_evals(*eval);
}

}  // namespace intent::cli
