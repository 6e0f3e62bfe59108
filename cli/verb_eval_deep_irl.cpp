// intent eval deep-irl: tabular, linear and mlp MaxEnt IRL on a reward that is
// nonlinear in the features (ObjectWorld), EVD against the number of demonstrations.

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/statistics.hpp"
#include "intent/eval/deep_irl_eval.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::cli {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

void write_deep_irl_rows(const std::vector<eval::DeepIrlEvalResult>& rows, const std::string& out) {
  std::ostringstream csv;
  csv << "method,demos,world,l2,evd,transfer_evd\n";
  for (const auto& r : rows)
    csv << r.method << ',' << r.demos << ',' << r.world << ',' << r.l2 << ',' << format("%.6f", r.evd) << ','
        << (std::isnan(r.transfer_evd) ? std::string() : format("%.6f", r.transfer_evd)) << '\n';
  write_file_atomic(out + "/results.csv", csv.str());
}

std::string deep_irl_summary(const eval::DeepIrlEvalConfig& config, const eval::DeepIrlEvalSummary& s) {
  std::ostringstream md;
  md << "# Deep MaxEnt IRL on a nonlinear reward (ObjectWorld)\n\n"
     << config.size << "x" << config.size << " ObjectWorlds with " << config.objects
     << " objects; features: the distance to the nearest object of each colour; true reward +1 within 3 of "
        "colour 0 and 2 of colour 1, -1 within 3 of colour 0 alone, 0 elsewhere. Optimal-expert demonstrations "
        "from uniform starts. "
     << config.test_worlds << " test worlds; each method's L2 penalty chosen per K from {";
  for (std::size_t i = 0; i < config.l2_grid.size(); ++i) md << (i ? ", " : "") << config.l2_grid[i];
  md << "} on " << config.train_worlds << " training worlds (other seeds). mlp: tanh, hidden " << config.hidden.size()
     << " layers of " << (config.hidden.empty() ? 0 : config.hidden.front())
     << "; mlp+val holds a quarter of the K demos out and stops early on them (K >= 4). EVD from the uniform "
        "start distribution, lower is better. Transferred: the parameters fitted in test world i applied to the "
        "features of test world i + 1 (a layout no demonstration showed) and scored there; a tabular reward has "
        "nothing to carry.\n\n"
     << "| K | method | mean EVD (95% CI) | median EVD | transferred: mean EVD (95% CI) | median | L2 |\n"
     << "|---:|---|---:|---:|---:|---:|---:|\n";
  for (const eval::DeepIrlEvalCell& c : s.cells) {
    md << "| " << c.demos << " | " << c.method << " | " << format("%.3f (%.3f)", c.evd.mean, c.evd.ci) << " | "
       << format("%.3f", c.evd.median) << " | ";
    if (c.has_transfer)
      md << format("%.3f (%.3f)", c.transfer.mean, c.transfer.ci) << " | " << format("%.3f", c.transfer.median);
    else
      md << "n/a | n/a";
    md << " | " << c.l2 << " |\n";
  }
  md << "\nPaired differences of EVD per test world (negative: the first is better), mean and 95% bootstrap CI:\n\n"
     << "| K | comparison | mean | 95% CI |\n|---:|---|---:|---|\n";
  for (const eval::DeepIrlEvalPaired& p : s.paired)
    md << "| " << p.demos << " | " << p.label << " | " << format("%.3f", p.mean) << " | "
       << format("[%.3f, %.3f]", p.lo, p.hi) << " |\n";
  return md.str();
}

// evd.png and transfer.png: mean EVD with its interval against K, per method.
void write_deep_irl_charts(const eval::DeepIrlEvalSummary& s, const std::string& out) {
  for (const bool transferred : {false, true}) {
    std::vector<worlds::Series> series;
    for (const std::string& m : eval::deep_irl_eval_methods()) {
      // Every method that ran has a series in both charts (tabular's transferred one empty), so that a
      // method keeps its colour from one chart to the other.
      std::map<int, eval::WorldsMetric> by_k;  // K ascending, whatever order --demos gave
      bool ran = false;
      for (const eval::DeepIrlEvalCell& c : s.cells) {
        if (c.method != m) continue;
        ran = true;
        if (!transferred || c.has_transfer) by_k[c.demos] = transferred ? c.transfer : c.evd;
      }
      if (!ran) continue;
      worlds::Series line{m, {}, {}, {}, {}};
      for (const auto& [k, v] : by_k)
        line.x.push_back(k), line.y.push_back(v.mean), line.lo.push_back(v.mean - v.ci),
            line.hi.push_back(v.mean + v.ci);
      series.push_back(std::move(line));
    }
    worlds::write_png(out + (transferred ? "/transfer.png" : "/evd.png"),
                      worlds::line_chart(series,
                                         transferred ? "The same rewards in a new layout: EVD vs demonstrations"
                                                     : "Deep MaxEnt IRL on ObjectWorld: EVD vs demonstrations",
                                         "demonstrations K", "EVD (mean, 95% CI)", true));
  }
}

void write_deep_irl_results(const eval::DeepIrlEvalConfig& config, const std::vector<eval::DeepIrlEvalResult>& rows,
                            const std::string& out) {
  write_deep_irl_rows(rows, out);
  const eval::DeepIrlEvalSummary summary = eval::summarize_deep_irl_eval(config, rows);
  const std::string md = deep_irl_summary(config, summary);
  write_file_atomic(out + "/summary.md", md);
  write_deep_irl_charts(summary, out);
  std::fputs(md.c_str(), stdout);
}

}  // namespace

void add_deep_irl_eval(CLI::App& eval) {
  struct Args {
    eval::DeepIrlEvalConfig config;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = eval.add_subcommand(
      "deep-irl",
      "Deep MaxEnt IRL on a reward that is nonlinear in the features (ObjectWorld, Levine et al. 2011):\n"
      "tabular, linear and mlp rewards (and mlp early-stopped on held-out demos), EVD against the number\n"
      "of demonstrations, each method's L2 penalty tuned per K on training worlds, and each fit also scored\n"
      "in another test world (a new layout, through its features). Writes results.csv, summary.md (means\n"
      "with CIs, medians, paired differences with bootstrap CIs), evd.png and transfer.png into --out.");
  verb->add_option("--size", c.size, "ObjectWorld size N")->capture_default_str();
  verb->add_option("--objects", c.objects, "Objects per world")->capture_default_str();
  verb->add_option("--worlds", c.test_worlds, "Test worlds")->capture_default_str();
  verb->add_option("--train-worlds", c.train_worlds, "Training worlds for tuning the L2 penalty")
      ->capture_default_str();
  verb->add_option("--demos", c.demos, "Numbers of demonstrations K")->delimiter(',')->capture_default_str();
  verb->add_option("--l2-grid", c.l2_grid, "L2 penalties to tune over")->delimiter(',')->capture_default_str();
  verb->add_option("--hidden", c.hidden, "mlp hidden layer widths")->delimiter(',')->capture_default_str();
  verb->add_option("--steps", c.max_iterations, "L-BFGS iterations per fit")->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the worlds, the demonstrations and the mlp weights")
      ->capture_default_str();
  verb->add_option("--out", args->out, "Output directory (created if missing)")->required();
  verb->callback([args] {
    args->config.validate();  // before anything is written
    create_output_directory(args->out, "--out");
    std::unique_ptr<Progress> progress;
    const auto rows = eval::evaluate_deep_irl(args->config, [&](int done, int total) {
      if (!progress) progress = std::make_unique<Progress>("deep-irl", total, "fits");
      progress->update(done);
    });
    if (progress) progress->finish("done");
    write_deep_irl_results(args->config, rows, args->out);
  });
}

}  // namespace intent::cli
