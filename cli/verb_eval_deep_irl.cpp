// intent eval deep-irl: tabular, linear and mlp MaxEnt IRL on a reward that is
// nonlinear in the features (ObjectWorld), EVD against the number of demonstrations.

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "common/atomic_file.hpp"
#include "common/progress.hpp"
#include "common/statistics.hpp"
#include "irl/nonlinear_benchmark.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"

namespace intent::cli {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// evd[method][K] and transfer[method][K] in world order (the rows come world by world), and each method's L2.
struct DeepIrlTables {
  using Table = std::map<std::string, std::map<int, std::vector<double>>>;
  Table evd, transfer;
  std::map<std::string, std::map<int, double>> l2;
};

// results.csv, and the tables the summary and the charts read.
DeepIrlTables write_deep_irl_rows(const std::vector<irl::NonlinearBenchmarkResult>& rows, const std::string& out) {
  std::ostringstream csv;
  csv << "method,demos,world,l2,evd,transfer_evd\n";
  DeepIrlTables t;
  for (const auto& r : rows) {
    csv << r.method << ',' << r.demos << ',' << r.world << ',' << r.l2 << ',' << format("%.6f", r.evd) << ','
        << (std::isnan(r.transfer_evd) ? std::string() : format("%.6f", r.transfer_evd)) << '\n';
    t.evd[r.method][r.demos].push_back(r.evd);
    if (!std::isnan(r.transfer_evd)) t.transfer[r.method][r.demos].push_back(r.transfer_evd);
    t.l2[r.method][r.demos] = r.l2;
  }
  write_file_atomic(out + "/results.csv", csv.str());
  return t;
}

std::string deep_irl_summary(const irl::NonlinearBenchmarkConfig& config, DeepIrlTables& t) {
  using Table = DeepIrlTables::Table;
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
  for (int k : config.demos)
    for (const std::string& m : irl::nonlinear_benchmark_methods()) {
      if (!t.evd[m].count(k)) continue;
      const auto [mean, half] = mean_ci(t.evd[m][k]);
      md << "| " << k << " | " << m << " | " << format("%.3f (%.3f)", mean, half) << " | "
         << format("%.3f", quantile(t.evd[m][k], 0.5)) << " | ";
      if (t.transfer[m].count(k)) {
        const auto [t_mean, t_half] = mean_ci(t.transfer[m][k]);
        md << format("%.3f (%.3f)", t_mean, t_half) << " | " << format("%.3f", quantile(t.transfer[m][k], 0.5));
      } else {
        md << "n/a | n/a";
      }
      md << " | " << t.l2[m][k] << " |\n";
    }
  md << "\nPaired differences of EVD per test world (negative: the first is better), mean and 95% bootstrap CI:\n\n"
     << "| K | comparison | mean | 95% CI |\n|---:|---|---:|---|\n";
  const auto paired = [&](const Table& table, const std::string& a, const std::string& b, int k,
                          const std::string& label) {
    const auto ia = table.find(a), ib = table.find(b);
    if (ia == table.end() || ib == table.end() || !ia->second.count(k) || !ib->second.count(k)) return;
    const std::vector<double>& x = ia->second.at(k);
    const std::vector<double>& y = ib->second.at(k);
    std::vector<double> d;
    for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
    const auto [lo, hi] = bootstrap_mean_ci(d, 10000, config.seed);
    md << "| " << k << " | " << label << " | " << format("%.3f", mean_ci(d).first) << " | "
       << format("[%.3f, %.3f]", lo, hi) << " |\n";
  };
  for (int k : config.demos) {
    for (const auto& [a, b] : {std::pair{"mlp", "linear"}, {"mlp", "tabular"}, {"mlp+val", "mlp"}})
      paired(t.evd, a, b, k, std::string(a) + " - " + b);
    paired(t.transfer, "mlp", "linear", k, "transferred: mlp - linear");
  }
  return md.str();
}

// evd.png and transfer.png: mean EVD with its interval against K, per method.
void write_deep_irl_charts(const DeepIrlTables& t, const std::string& out) {
  const auto chart = [&](const DeepIrlTables::Table& table, const std::string& title, const std::string& file) {
    std::vector<worlds::Series> series;
    for (const std::string& m : irl::nonlinear_benchmark_methods()) {
      const auto it = table.find(m);
      if (it == table.end()) continue;
      worlds::Series s{m, {}, {}, {}, {}};
      for (const auto& [k, values] : it->second) {
        const auto [mean, half] = mean_ci(values);
        s.x.push_back(k), s.y.push_back(mean), s.lo.push_back(mean - half), s.hi.push_back(mean + half);
      }
      series.push_back(std::move(s));
    }
    worlds::write_png(out + "/" + file,
                      worlds::line_chart(series, title, "demonstrations K", "EVD (mean, 95% CI)", true));
  };
  chart(t.evd, "Deep MaxEnt IRL on ObjectWorld: EVD vs demonstrations", "evd.png");
  chart(t.transfer, "The same rewards in a new layout: EVD vs demonstrations", "transfer.png");
}

void write_deep_irl_results(const irl::NonlinearBenchmarkConfig& config,
                            const std::vector<irl::NonlinearBenchmarkResult>& rows, const std::string& out) {
  DeepIrlTables tables = write_deep_irl_rows(rows, out);
  const std::string md = deep_irl_summary(config, tables);
  write_file_atomic(out + "/summary.md", md);
  write_deep_irl_charts(tables, out);
  std::fputs(md.c_str(), stdout);
}

}  // namespace

void add_deep_irl_eval(CLI::App& eval) {
  struct Args {
    irl::NonlinearBenchmarkConfig config;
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
  verb->add_option("--size", c.size, "ObjectWorld size N")->check(CLI::Range(4, 64))->capture_default_str();
  verb->add_option("--objects", c.objects, "Objects per world")->check(CLI::Range(2, 4096))->capture_default_str();
  verb->add_option("--worlds", c.test_worlds, "Test worlds")->check(CLI::Range(1, 10000))->capture_default_str();
  verb->add_option("--train-worlds", c.train_worlds, "Training worlds for tuning the L2 penalty")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  verb->add_option("--demos", c.demos, "Numbers of demonstrations K")->delimiter(',')->capture_default_str();
  verb->add_option("--l2-grid", c.l2_grid, "L2 penalties to tune over")->delimiter(',')->capture_default_str();
  verb->add_option("--hidden", c.hidden, "mlp hidden layer widths")->delimiter(',')->capture_default_str();
  verb->add_option("--steps", c.max_iterations, "L-BFGS iterations per fit")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the worlds, the demonstrations and the mlp weights")
      ->capture_default_str();
  verb->add_option("--out", args->out, "Output directory (created if missing)")->required();
  verb->callback([args] {
    create_output_directory(args->out, "--out");
    std::unique_ptr<Progress> progress;
    const auto rows = irl::run_nonlinear_benchmark(args->config, [&](int done, int total) {
      if (!progress) progress = std::make_unique<Progress>("deep-irl", total, "fits");
      progress->update(done);
    });
    if (progress) progress->finish("done");
    write_deep_irl_results(args->config, rows, args->out);
  });
}

}  // namespace intent::cli
