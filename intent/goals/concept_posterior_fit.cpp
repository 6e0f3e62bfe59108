#include "intent/goals/concept_posterior_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <thread>

#include <Eigen/Dense>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"

namespace intent::goals {
namespace {

// Runs f(i) for i in [0, n) on `threads` threads (0: all cores), each index once.
template <class F>
void for_each_index(std::size_t n, int threads, F f) {
  const std::size_t t = std::max<std::size_t>(
      1,
      std::min<std::size_t>(n, threads > 0 ? static_cast<std::size_t>(threads) : std::thread::hardware_concurrency()));
  // A worker's exception is kept and rethrown after every thread has joined (the first worker's first), so
  // that a bad task is an intent::Error to the caller, not std::terminate.
  std::vector<std::exception_ptr> failures(t);
  auto work = [&](std::size_t w) {
    try {
      for (std::size_t i = w; i < n; i += t) f(i);
    } catch (...) {
      failures[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < t; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

// The log-odds model's inputs for one query scene: log R and the posterior's log R_max.
struct Ratio {
  double r, r_max;
};

// Mean cross-entropy of labels under σ(a·(r − γ·r_max) + b).
double cross_entropy(const std::vector<Ratio>& x, const std::vector<int>& y, double a, double gamma, double b) {
  double ce = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = a * (x[i].r - gamma * x[i].r_max) + b;
    ce += y[i] ? softplus(-z) : softplus(z);
  }
  return ce / static_cast<double>(x.size());
}

// Logistic regression of y on (r, r_max, 1), convex in (a, c = −a·γ, b):
// Newton's method with step halving from (1, 0, 0), then (a, γ, b) clamped
// to the scalars' ranges.
std::array<double, 3> fit_log_odds(const std::vector<Ratio>& x, const std::vector<int>& y) {
  Eigen::Vector3d w(1, 0, 0);
  auto ce_at = [&](const Eigen::Vector3d& v) { return cross_entropy(x, y, v[0], v[0] != 0 ? -v[1] / v[0] : 0, v[2]); };
  double ce = ce_at(w);
  for (int it = 0; it < 50; ++it) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d h = 1e-9 * Eigen::Matrix3d::Identity();
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Eigen::Vector3d f(x[i].r, x[i].r_max, 1.0);
      const double p = logistic(w.dot(f));
      g += (p - y[i]) * f;
      h += p * (1 - p) * f * f.transpose();
    }
    const Eigen::Vector3d step = h.ldlt().solve(g);
    bool moved = false;
    double t = 1;
    for (int half = 0; half < 30; ++half, t /= 2) {
      Eigen::Vector3d next = w - t * step;
      next[0] = std::clamp(next[0], 1e-3, 100.0);
      next[1] = std::clamp(next[1], -2 * next[0], 2 * next[0]);
      const double nce = ce_at(next);
      if (nce < ce) {
        moved = ce - nce > 1e-12;
        w = next, ce = nce;
        break;
      }
    }
    if (!moved) break;
  }
  return {w[0], -w[1] / w[0], w[2]};
}

// The searched coordinates: log ε, log softness, and the zone, near and
// offset log priors (present's is the reference, 0).
constexpr int kCoordinates = 5;
const char* const kCoordinateNames[kCoordinates] = {"log noise", "log softness", "prior zone", "prior near",
                                                    "prior offset"};

std::array<double, kCoordinates> coordinates_of(const PosteriorScalars& s) {
  return {std::log(s.noise), std::log(s.softness_px), s.family_log_prior[1] - s.family_log_prior[0],
          s.family_log_prior[2] - s.family_log_prior[0], s.family_log_prior[3] - s.family_log_prior[0]};
}

PosteriorScalars scalars_of(const std::array<double, kCoordinates>& c) {
  PosteriorScalars s;
  s.noise = std::clamp(std::exp(c[0]), 1e-6, 0.5);
  s.softness_px = std::clamp(std::exp(c[1]), 0.05, 5.0);
  s.family_log_prior = {0.0, c[2], c[3], c[4]};
  return s;
}

struct Scored {
  PosteriorScalars scalars;
  double ce;
};

// The scalars at `c` with their scale and bias fitted, and the query cross-entropy there.
Scored score(const std::vector<PosteriorTask>& tasks, const std::array<double, kCoordinates>& c, int threads) {
  PosteriorScalars s = scalars_of(c);
  std::vector<std::vector<Ratio>> ratio(tasks.size());
  for_each_index(tasks.size(), threads, [&](std::size_t i) {
    const ConceptPosterior p = ConceptPosterior::fit(tasks[i].support, s);
    for (const SceneDetections& q : tasks[i].query) ratio[i].push_back({p.log_predictive_ratio(q), p.log_ratio_max()});
  });
  std::vector<Ratio> x;
  std::vector<int> y;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    x.insert(x.end(), ratio[i].begin(), ratio[i].end());
    y.insert(y.end(), tasks[i].labels.begin(), tasks[i].labels.end());
  }
  const std::array<double, 3> fitted = fit_log_odds(x, y);
  s.scale = fitted[0], s.relative = fitted[1], s.bias = fitted[2];
  return {s, cross_entropy(x, y, s.scale, s.relative, s.bias)};
}

}  // namespace

std::vector<std::vector<double>> query_log_odds(const std::vector<PosteriorTask>& tasks,
                                                const PosteriorScalars& scalars, int threads) {
  std::vector<std::vector<double>> out(tasks.size());
  for_each_index(tasks.size(), threads, [&](std::size_t i) {
    const ConceptPosterior p = ConceptPosterior::fit(tasks[i].support, scalars);
    for (const SceneDetections& q : tasks[i].query) out[i].push_back(p.log_odds(q));
  });
  return out;
}

void PosteriorFitOptions::validate() const {
  require_at_least(rounds, 0, "rounds");
  require_at_least(threads, 0, "threads");
}

PosteriorFitResult fit_posterior_scalars(const std::vector<PosteriorTask>& tasks, const PosteriorScalars& start,
                                         const PosteriorFitOptions& options) {
  if (tasks.empty()) throw Error("", "tasks", "expected at least one training concept");
  for (const PosteriorTask& t : tasks)
    if (t.support.empty() || t.query.empty() || t.labels.size() != t.query.size())
      throw Error("", "tasks", "expected support scenes, query scenes and one label per query scene in every task");
  options.validate();
  start.validate();
  std::array<double, kCoordinates> at = coordinates_of(start);
  std::array<double, kCoordinates> step = {1.0, 0.7, 2.0, 2.0, 2.0};
  Progress progress("posterior scalars", 1 + 2 * kCoordinates * options.rounds, "setting");
  Scored best = score(tasks, at, options.threads);
  PosteriorFitResult result;
  result.start_cross_entropy = best.ce;
  result.evaluations = 1;
  const std::array<double, kCoordinates> first_step = step;
  for (int round = 0; round < options.rounds && !result.converged; ++round) {
    bool moved = false;
    for (int k = 0; k < kCoordinates; ++k) {
      bool improved = false;
      for (double sign : {+1.0, -1.0}) {
        std::array<double, kCoordinates> trial = at;
        trial[static_cast<std::size_t>(k)] += sign * step[static_cast<std::size_t>(k)];
        const Scored s = score(tasks, trial, options.threads);
        ++result.evaluations;
        progress.update(result.evaluations, "query CE " + std::to_string(std::min(best.ce, s.ce)));
        if (s.ce < best.ce - 1e-6) {
          char line[160];
          std::snprintf(line, sizeof line, "round %d: %s %+.3f -> %.3f, query CE %.4f -> %.4f", round + 1,
                        kCoordinateNames[k], at[static_cast<std::size_t>(k)], trial[static_cast<std::size_t>(k)],
                        best.ce, s.ce);
          result.log.push_back(line);
          best = s, at = trial, improved = true;
          break;
        }
      }
      // A compass search: a step that found an improvement grows (far optima are reached in a few rounds, not
      // one step a round), one that did not is halved.
      double& k_step = step[static_cast<std::size_t>(k)];
      k_step = improved ? std::min(2 * k_step, 4 * first_step[static_cast<std::size_t>(k)]) : k_step / 2;
      moved = moved || improved;
    }
    result.rounds = round + 1;
    bool small = true;
    for (int k = 0; k < kCoordinates; ++k)
      small = small && step[static_cast<std::size_t>(k)] <= first_step[static_cast<std::size_t>(k)] / 8;
    result.converged = !moved && small;
  }
  progress.finish("query CE " + std::to_string(best.ce));
  result.scalars = best.scalars;
  result.query_cross_entropy = best.ce;
  return result;
}

}  // namespace intent::goals
