// intent goal eval: the FLO meta-test protocol against the baselines.

#include <map>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "common/atomic_file.hpp"
#include "common/statistics.hpp"
#include "goals/evaluate.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"

namespace intent::cli {
namespace {

void write_results(const goals::GoalEvalConfig& config, const std::vector<goals::GoalEvalRow>& rows,
                   const std::string& dir) {
  std::ostringstream csv;
  csv << "method,family,shots,concept,spec,accuracy,roc_auc\n";
  for (const auto& r : rows)
    csv << r.method << "," << r.family << "," << r.shots << "," << r.concept_index << ",\"" << r.concept_spec << "\","
        << r.accuracy << "," << r.auc << "\n";
  write_file_atomic(dir + "/results.csv", csv.str());

  // (method, family, shots) -> accuracies, AUCs; family "all" pools the families.
  std::map<std::tuple<std::string, std::string, int>, std::pair<std::vector<double>, std::vector<double>>> groups;
  for (const auto& r : rows)
    for (const std::string& f : {r.family, std::string("all")}) {
      groups[{r.method, f, r.shots}].first.push_back(r.accuracy);
      groups[{r.method, f, r.shots}].second.push_back(r.auc);
    }
  std::vector<std::string> families = config.families;
  if (families.size() > 1) families.push_back("all");
  std::ostringstream md;
  md << "# FLO evaluation: " << config.split << " concepts, " << config.concepts << " per family\n\n"
     << "Accuracy and ROC-AUC on balanced query sets (" << config.query << " positives, " << config.query
     << " negatives: half hard, half random), mean ± 95% CI over concepts. Thresholds: flo and scratch at p = 0.5; "
        "pixel and embedding at the median query score (told the set is balanced); `all` pools the families.\n\n"
     << "| family | method | K | accuracy | ROC-AUC |\n|---|---|---:|---:|---:|\n";
  std::vector<cv::Mat> panels;
  for (const std::string& f : families) {
    std::vector<worlds::Series> series;
    for (const std::string& m : config.methods) {
      worlds::Series s{m, {}, {}, {}, {}};
      for (int k : config.shots) {
        const auto& g = groups[{m, f, k}];
        const auto [am, aci] = mean_ci(g.first);
        const auto [um, uci] = mean_ci(g.second);
        char line[200];
        std::snprintf(line, sizeof line, "| %s | %s | %d | %.3f ± %.3f | %.3f ± %.3f |\n", f.c_str(), m.c_str(), k, am,
                      aci, um, uci);
        md << line;
        s.x.push_back(k), s.y.push_back(am), s.lo.push_back(am - aci), s.hi.push_back(am + aci);
      }
      series.push_back(s);
    }
    panels.push_back(worlds::line_chart(series, "accuracy: " + f, "positives K", "accuracy", true, 560, 360));
  }
  write_file_atomic(dir + "/summary.md", md.str());
  // Panels two to a row.
  std::vector<cv::Mat> rows_of_panels;
  for (std::size_t i = 0; i < panels.size(); i += 2) {
    cv::Mat row = panels[i];
    const cv::Mat right = i + 1 < panels.size() ? panels[i + 1] : cv::Mat(row.size(), row.type(), cv::Scalar::all(255));
    cv::hconcat(row, right, row);
    rows_of_panels.push_back(row);
  }
  cv::Mat sheet;
  cv::vconcat(rows_of_panels, sheet);
  worlds::write_png(dir + "/accuracy.png", sheet);
}

}  // namespace

void add_goal_eval(CLI::App& goal) {
  struct Args {
    goals::GoalEvalConfig config;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "eval",
      "FLO meta-test: for each held-out concept, K positives; each method scores a balanced query set.\n"
      "Writes results.csv, summary.md (accuracy and ROC-AUC per method, family and K, with 95% CIs) and accuracy.png.");
  verb->add_option("--prior", c.prior, "The FLO prior (goal meta-train), for flo");
  verb->add_option("--autoencoder", c.autoencoder, "The autoencoder (goal autoencoder), for embedding");
  verb->add_option("--concepts", c.concepts, "Held-out concepts per family")->capture_default_str();
  verb->add_option("--shots", c.shots, "Positive counts K")->delimiter(',')->capture_default_str();
  verb->add_option("--families", c.families, "present, zone, near, offset")->delimiter(',')->capture_default_str();
  verb->add_option("--methods", c.methods, "flo, pixel, embedding, scratch, oracle")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--split", c.split, "Concept split: test (held-out) or train")->capture_default_str();
  verb->add_option("--query", c.query, "Query positives (and as many negatives) per concept")->capture_default_str();
  verb->add_option("--steps", c.steps, "FLO adaptation steps (default: as chosen in training)");
  verb->add_option("--seed", c.seed, "Seed of the concepts and their scenes")->capture_default_str();
  verb->add_option("--out", args->out, "Output directory (created if missing)")->required();
  verb->callback([args] {
    args->config.validate();
    create_output_directory(args->out, "--out");
    write_results(args->config, goals::evaluate_goals(args->config), args->out);
  });
}

}  // namespace intent::cli
