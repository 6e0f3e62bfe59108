#pragma once
// Summaries of repeated measurements (per task, per concept) for reports.

#include <cstdint>
#include <utility>
#include <vector>

namespace intent {

/// Mean and 95% CI half-width of `values`: t_{0.975, n−1} · sd / sqrt(n),
/// with the sample sd and Student's t quantile (1.96 only in the limit).
/// NaN, NaN when empty; half-width 0 for one value (no spread to estimate).
std::pair<double, double> mean_ci(const std::vector<double>& values);

/// The p-quantile of Student's t distribution with `df` > 0 degrees of
/// freedom, p in (0, 1); accurate to ~1e-10. NaN outside those ranges.
double student_t_quantile(double p, double df);

/// The q-quantile (q in [0, 1], clamped) of `values` by linear interpolation
/// between order statistics; NaN when empty.
double quantile(std::vector<double> values, double q);

/// The probability that a random positive scores above a random negative
/// (ties count 1/2): the area under the ROC curve. `labels` are 0 or 1, same
/// length as `scores`; 0.5 when either class is empty.
double roc_auc(const std::vector<double>& scores, const std::vector<int>& labels);

/// Wilson score 95% interval of a proportion: `successes` of `trials` (z =
/// 1.96), which stays inside [0, 1] and is not degenerate at 0 or n
/// successes. NaN, NaN for no trials.
std::pair<double, double> proportion_ci(int successes, int trials);

/// Percentile-bootstrap 95% CI (2.5% and 97.5% quantiles) of the mean of
/// `values`, from `resamples` resamples drawn with `seed` (deterministic).
/// NaN, NaN when empty.
std::pair<double, double> bootstrap_mean_ci(const std::vector<double>& values, int resamples = 10000,
                                            std::uint64_t seed = 0);

/// The same when the values come in clusters that are not independent (e.g.
/// concepts about one object type): whole clusters are resampled, as many as
/// there are, and the mean is taken over the values they hold. `clusters[i]`
/// labels values[i]; same length as `values`. NaN, NaN when empty.
std::pair<double, double> cluster_bootstrap_mean_ci(const std::vector<double>& values, const std::vector<int>& clusters,
                                                    int resamples = 10000, std::uint64_t seed = 0);

}  // namespace intent
