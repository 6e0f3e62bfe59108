#include "intent/eval/goal_calibration.hpp"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"
#include "intent/eval/goal_eval.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

void GoalCalibrationConfig::validate() const {
  if (prior.empty()) throw Error("", "prior", "expected a flo prior (goal meta-train)");
  worlds::parse_concept_split(split);
  if (concepts < 1) throw Error("", "concepts", "expected an integer >= 1");
  if (query < 1) throw Error("", "query", "expected an integer >= 1");
  if (shots.empty()) throw Error("", "shots", "expected at least one shot count");
  std::vector<int> sorted = shots;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    if (sorted[i] < 1 || sorted[i] > 50 || (i > 0 && sorted[i] == sorted[i - 1]))
      throw Error("", "shots", "expected distinct shot counts in 1..50");
}

namespace {

struct Scores {
  std::vector<double> log_odds;
  std::vector<int> labels;
};

// Accuracy at p = 0.5 and the expected calibration error of `log_odds` mapped by `map`.
std::pair<double, double> accuracy_and_error(const Scores& s, const goals::LogisticCalibration& map) {
  std::vector<double> z, p;
  for (double v : s.log_odds) z.push_back(map(v)), p.push_back(logistic(z.back()));
  goals::CalibrationBins bins;
  bins.add(p, s.labels);
  return {goals::accuracy(z, s.labels, 0.0), bins.expected_calibration_error()};  // p >= 0.5 where z >= 0
}

}  // namespace

std::vector<ShotCalibration> fit_goal_calibration(const GoalCalibrationConfig& config) {
  config.validate();
  const goals::GoalClassifier prior = goals::GoalClassifier::load(config.prior);
  if (prior.method() != "flo")
    throw Error(config.prior, "method", "expected a flo prior: a posterior prior's log-odds are its fitted scalars'");
  const goals::CalibrationTable applied =
      goals::read_calibration(JsonField(prior.metadata(), config.prior, "metadata")).first;
  GoalEvalConfig eval;
  eval.prior = config.prior;
  eval.methods = {"flo"};
  eval.split = config.split;
  eval.concepts = config.concepts;
  eval.shots = config.shots;
  eval.query = config.query;
  eval.seed = config.seed;
  std::map<int, Scores> by_shots;
  eval.on_scores = [&](const std::string&, int shots, const std::vector<double>& scores,
                       const std::vector<int>& labels) {
    Scores& s = by_shots[shots];
    s.log_odds.insert(s.log_odds.end(), scores.begin(), scores.end());
    s.labels.insert(s.labels.end(), labels.begin(), labels.end());
  };
  evaluate_goals(eval);
  std::vector<ShotCalibration> out;
  for (const auto& [shots, s] : by_shots) {
    const goals::LogisticCalibration fit = goals::fit_logistic_calibration(s.log_odds, s.labels);
    const goals::LogisticCalibration before =
        applied.shots.empty() ? goals::LogisticCalibration{} : applied.for_shots(shots).second;
    ShotCalibration c;
    c.shots = shots;
    c.map = {fit.scale * before.scale, fit.scale * before.offset + fit.offset};
    c.items = static_cast<int>(s.log_odds.size());
    std::tie(c.accuracy_before, c.calibration_error_before) = accuracy_and_error(s, {});
    std::tie(c.accuracy_after, c.calibration_error_after) = accuracy_and_error(s, fit);
    out.push_back(c);
  }
  return out;
}

goals::CalibrationTable calibration_table(const std::vector<ShotCalibration>& fits) {
  goals::CalibrationTable table;
  for (const ShotCalibration& f : fits) table.shots.push_back(f.shots), table.maps.push_back(f.map);
  return table;
}

}  // namespace intent::eval
