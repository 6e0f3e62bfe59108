#pragma once
// The logistic function and its log, in double precision and exact in both
// tails: log-odds of any size give finite, ordered results.

#include <cmath>

namespace intent {

/// softplus(z) = log(1 + e^z), without overflow for large |z|.
inline double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

/// σ(z) = 1 / (1 + e^−z).
inline double logistic(double z) { return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

/// log σ(z) = −softplus(−z).
inline double log_logistic(double z) { return -softplus(-z); }

}  // namespace intent
