#include "intent/eval/goal_eval_summary.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>

#include "intent/common/statistics.hpp"

namespace intent::eval {

namespace {

using Group = std::vector<const GoalEvalRow*>;

std::vector<double> column(const Group& g, double GoalEvalRow::*field) {
  std::vector<double> v;
  for (const GoalEvalRow* r : g) v.push_back(r->*field);
  return v;
}

std::vector<int> clusters(const Group& g) {
  std::vector<int> c;
  for (const GoalEvalRow* r : g) c.push_back(r->held_out_type);
  return c;
}

// The mean of `field` over the rows where it is >= 0; NaN where none is.
double rate(const Group& g, double GoalEvalRow::*field) {
  double sum = 0, n = 0;
  for (const GoalEvalRow* r : g)
    if (r->*field >= 0) sum += r->*field, n += 1;
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// The group's query sets pooled: empty where the method only ranks.
goals::CalibrationBins pooled_calibration(const Group& g) {
  goals::CalibrationBins pooled;
  for (const GoalEvalRow* r : g) pooled += r->calibration;
  return pooled;
}

TypeInterval interval(const std::vector<double>& values, const std::vector<int>& types) {
  double mean = 0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  const auto [lo, hi] = cluster_bootstrap_mean_ci(values, types);
  return {mean, lo, hi};
}

}  // namespace

GoalEvalSummary summarize_goal_eval(const GoalEvalConfig& config, const std::vector<GoalEvalRow>& rows) {
  // (method, family, shots) -> the rows, in concept order: family "all" pools the families.
  std::map<std::tuple<std::string, std::string, int>, Group> groups;
  for (const GoalEvalRow& r : rows)
    for (const std::string& f : {r.family, std::string("all")}) groups[{r.method, f, r.shots}].push_back(&r);
  GoalEvalSummary summary;
  summary.families = config.families;
  if (!config.image_set.empty()) {  // the image set's concepts, in the order they were evaluated
    summary.families.clear();
    for (const GoalEvalRow& r : rows)
      if (std::find(summary.families.begin(), summary.families.end(), r.family) == summary.families.end())
        summary.families.push_back(r.family);
  }
  if (summary.families.size() > 1) summary.families.push_back("all");
  for (const std::string& f : summary.families)
    for (const std::string& m : config.methods)
      for (int k : config.shots) {
        const Group& g = groups[{m, f, k}];
        summary.cells.push_back({f, m, k, interval(column(g, &GoalEvalRow::accuracy), clusters(g)),
                                 interval(column(g, &GoalEvalRow::auc), clusters(g)),
                                 interval(column(g, &GoalEvalRow::auc_hard), clusters(g)),
                                 quantile(column(g, &GoalEvalRow::auc), 0.5), rate(g, &GoalEvalRow::flagged),
                                 rate(g, &GoalEvalRow::named), pooled_calibration(g)});
        summary.cells.back().calibration_error = summary.cells.back().calibration.expected_calibration_error();
      }
  if (config.methods.size() < 2) return summary;
  const std::string& reference = config.methods.front();
  for (const std::string& f : summary.families)
    for (int k : config.shots) {
      const Group& ours = groups[{reference, f, k}];
      for (const std::string& m : config.methods) {
        if (m == reference) continue;
        const Group& other = groups[{m, f, k}];
        std::vector<double> diff;
        for (std::size_t i = 0; i < ours.size() && i < other.size(); ++i) diff.push_back(ours[i]->auc - other[i]->auc);
        summary.paired.push_back({f, reference, m, k, interval(diff, clusters(ours))});
      }
    }
  return summary;
}

}  // namespace intent::eval
