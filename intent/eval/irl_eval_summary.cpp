#include "intent/eval/irl_eval_summary.hpp"

#include <algorithm>
#include <map>
#include <utility>

#include "intent/common/statistics.hpp"

namespace intent::eval {

namespace {

MetricSummary metric(const std::vector<double>& values) {
  const auto [mean, ci] = mean_ci(values);
  return {mean, ci, quantile(values, 0.5)};
}

struct Metrics {
  std::vector<double> evd, success, auc;
};

}  // namespace

IrlEvalSummary summarize_irl_eval(const IrlEvalConfig& config, const IrlEvalReport& report) {
  std::map<std::pair<std::string, int>, Metrics> groups;  // rows come task by task: the vectors are paired
  for (const IrlEvalRow& r : report.rows) {
    Metrics& g = groups[{r.method, r.shots}];
    g.evd.push_back(r.evd), g.success.push_back(r.success), g.auc.push_back(r.obstacle_auc);
  }
  IrlEvalSummary summary;
  for (const std::string& m : config.methods)
    for (int k : config.shots) {
      const Metrics& g = groups[{m, k}];
      summary.methods.push_back({m, k, metric(g.evd), metric(g.success), metric(g.auc)});
    }
  const auto uses = [&](const char* m) {
    return std::find(config.methods.begin(), config.methods.end(), m) != config.methods.end();
  };
  summary.reference = uses("mandril") ? "mandril" : uses("mandril-map") ? "mandril-map" : "";
  if (summary.reference.empty()) return summary;
  for (const std::string& m : config.methods) {
    if (m == summary.reference) continue;
    for (int k : config.shots) {
      const std::vector<double>& ours = groups[{summary.reference, k}].evd;
      const std::vector<double>& theirs = groups[{m, k}].evd;
      std::vector<double> d;
      int better = 0;
      for (std::size_t j = 0; j < ours.size() && j < theirs.size(); ++j)
        d.push_back(ours[j] - theirs[j]), better += ours[j] < theirs[j];
      const auto [lo, hi] = bootstrap_mean_ci(d, 10000, config.seed);
      summary.paired.push_back({m, k, mean_ci(d).first, lo, hi, quantile(d, 0.5), better, static_cast<int>(d.size())});
    }
  }
  return summary;
}

}  // namespace intent::eval
