#pragma once
// Summaries of repeated measurements (per task, per concept) for reports.

#include <utility>
#include <vector>

namespace intent {

/// Mean and 95% CI half-width (1.96 · sd / sqrt(n), sample sd) of `values`;
/// NaN, NaN when empty; half-width 0 for one value.
std::pair<double, double> mean_ci(const std::vector<double>& values);

/// The q-quantile (q in [0, 1]) of `values` by linear interpolation between
/// order statistics; NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace intent
