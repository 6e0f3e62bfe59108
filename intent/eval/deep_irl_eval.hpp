#pragma once
// The nonlinear-reward benchmark of `intent eval deep-irl`: MaxEnt IRL with
// tabular, linear and mlp rewards on ObjectWorld (intent/worlds/objectworld.hpp),
// whose true reward is a nonlinear function of the features, scored by EVD as
// the number of demonstrations grows. Every method's L2 penalty is tuned on
// training worlds (seeds disjoint from the test worlds') per number of
// demonstrations; the test worlds only score. A reward on features also
// carries to a world it has never seen: each fit is scored in the next test
// world as well, with that world's features.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace intent::eval {

struct DeepIrlEvalConfig {
  int size = 16;     ///< ObjectWorld N
  int objects = 12;  ///< objects per world
  int test_worlds = 16;
  int train_worlds = 4;  ///< for tuning the L2 penalty only
  std::vector<int> demos = {1, 2, 4, 8, 16, 32};
  std::vector<double> l2_grid = {1e-3, 1e-2, 1e-1, 1.0};
  std::vector<int> hidden = {64, 64};  ///< mlp widths
  int max_iterations = 200;            ///< L-BFGS iterations per fit
  std::uint64_t seed = 0;

  /// Throws intent::Error naming the first field out of range: size outside [4, 64], objects as
  /// ObjectWorldConfig checks them, test_worlds or train_worlds outside [1, 10000], demos empty or a
  /// count < 1, l2_grid empty or a value negative or not finite, a hidden width < 1, max_iterations
  /// outside [1, 100000].
  void validate() const;
};

/// The methods, in report order. "mlp+val" holds a quarter of the K
/// demonstrations out (K >= 4 only) and stops early on their loss.
const std::vector<std::string>& deep_irl_eval_methods();

struct DeepIrlEvalResult {
  std::string method;
  int demos = 0;
  int world = 0;    ///< test world index
  double l2 = 0.0;  ///< the tuned penalty
  double evd = 0.0;
  /// The same fit's parameters applied to the next test world's features
  /// (a new layout, never demonstrated), scored there; NaN for tabular, and
  /// with a single test world.
  double transfer_evd = 0.0;
};

/// Runs the benchmark: for each method and K, the L2 of the lowest mean EVD
/// over the training worlds, then one fit per test world with it.
/// `on_fit(done, total)` reports progress. Throws intent::Error for an empty
/// or non-positive demos list, no test worlds or an empty L2 grid.
std::vector<DeepIrlEvalResult> evaluate_deep_irl(const DeepIrlEvalConfig& config,
                                                 const std::function<void(int, int)>& on_fit = {});

/// One metric over the test worlds: the mean with its 95% Student-t half-width, and the median.
struct WorldsMetric {
  double mean = 0.0, ci = 0.0, median = 0.0;
};

/// A (K, method) row of the benchmark's table.
struct DeepIrlEvalCell {
  int demos = 0;
  std::string method;
  double l2 = 0.0;  ///< the tuned penalty
  WorldsMetric evd;
  bool has_transfer = false;  ///< false for tabular (nothing carries) and with one test world
  WorldsMetric transfer;      ///< the fits applied to the next world's features
};

/// EVD(first) − EVD(second) paired on the test worlds: mean and 95% bootstrap interval.
struct DeepIrlEvalPaired {
  int demos = 0;
  std::string label;  ///< "mlp - linear", ..., "transferred: mlp - linear"
  double mean = 0.0, lo = 0.0, hi = 0.0;
};

struct DeepIrlEvalSummary {
  std::vector<DeepIrlEvalCell> cells;     ///< config.demos × deep_irl_eval_methods(), those that ran
  std::vector<DeepIrlEvalPaired> paired;  ///< per K: mlp − linear, mlp − tabular, mlp+val − mlp, transferred
};

/// The aggregates of `rows` (evaluate_deep_irl(config)'s): what the
/// CLI's tables and charts show. The bootstrap is seeded with config.seed.
DeepIrlEvalSummary summarize_deep_irl_eval(const DeepIrlEvalConfig& config, const std::vector<DeepIrlEvalResult>& rows);

}  // namespace intent::eval
