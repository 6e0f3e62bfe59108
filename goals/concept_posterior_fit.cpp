#include "goals/concept_posterior_fit.hpp"

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <cstdio>
#include <thread>

#include "common/error.hpp"
#include "common/progress.hpp"

namespace intent::goals {
namespace {

// Runs f(i) for i in [0, n) on `threads` threads (0: all cores), each index once.
template <class F>
void for_each_index(std::size_t n, int threads, F f) {
  const std::size_t t = std::max<std::size_t>(
      1, std::min<std::size_t>(n, threads > 0 ? static_cast<std::size_t>(threads) : std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < t; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += t) f(i);
    });
  for (std::size_t i = 0; i < n; i += t) f(i);
  for (std::thread& th : pool) th.join();
}

double log1p_exp(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

// Mean cross-entropy of labels under σ(a·r + b).
double cross_entropy(const std::vector<double>& r, const std::vector<int>& y, double a, double b) {
  double ce = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double z = a * r[i] + b;
    ce += y[i] ? log1p_exp(-z) : log1p_exp(z);
  }
  return ce / static_cast<double>(r.size());
}

// Logistic regression of y on r (two parameters, convex): Newton's method
// with step halving, from (1, 0). Returns (a, b), a clamped to the scalars' range.
std::pair<double, double> fit_scale_and_bias(const std::vector<double>& r, const std::vector<int>& y) {
  double a = 1, b = 0, ce = cross_entropy(r, y, a, b);
  for (int it = 0; it < 50; ++it) {
    double ga = 0, gb = 0, haa = 1e-9, hab = 0, hbb = 1e-9;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double z = a * r[i] + b, p = z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
      const double g = p - y[i], w = p * (1 - p);
      ga += g * r[i], gb += g, haa += w * r[i] * r[i], hab += w * r[i], hbb += w;
    }
    const double det = haa * hbb - hab * hab;
    if (!(det > 0)) break;
    const double da = (hbb * ga - hab * gb) / det, db = (haa * gb - hab * ga) / det;
    double step = 1;
    bool moved = false;
    for (int half = 0; half < 30; ++half, step /= 2) {
      const double na = std::clamp(a - step * da, 1e-3, 100.0), nb = b - step * db;
      const double nce = cross_entropy(r, y, na, nb);
      if (nce < ce) {
        moved = ce - nce > 1e-12;
        a = na, b = nb, ce = nce;
        break;
      }
    }
    if (!moved) break;
  }
  return {a, b};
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
  std::vector<std::vector<double>> ratio(tasks.size());
  for_each_index(tasks.size(), threads, [&](std::size_t i) {
    const ConceptPosterior p = ConceptPosterior::fit(tasks[i].support, s);
    for (const SceneDetections& q : tasks[i].query) ratio[i].push_back(p.log_predictive_ratio(q));
  });
  std::vector<double> r;
  std::vector<int> y;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    r.insert(r.end(), ratio[i].begin(), ratio[i].end());
    y.insert(y.end(), tasks[i].labels.begin(), tasks[i].labels.end());
  }
  std::tie(s.scale, s.bias) = fit_scale_and_bias(r, y);
  return {s, cross_entropy(r, y, s.scale, s.bias)};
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

PosteriorFitResult fit_posterior_scalars(const std::vector<PosteriorTask>& tasks, const PosteriorScalars& start,
                                         const PosteriorFitOptions& options) {
  if (tasks.empty()) throw Error("", "tasks", "expected at least one training concept");
  for (const PosteriorTask& t : tasks)
    if (t.support.empty() || t.query.empty() || t.labels.size() != t.query.size())
      throw Error("", "tasks", "expected support scenes, query scenes and one label per query scene in every task");
  if (options.rounds < 0) throw Error("", "rounds", "expected an integer >= 0");
  start.validate();
  std::array<double, kCoordinates> at = coordinates_of(start);
  std::array<double, kCoordinates> step = {1.0, 0.7, 2.0, 2.0, 2.0};
  Progress progress("posterior scalars", 1 + 2 * kCoordinates * options.rounds, "setting");
  Scored best = score(tasks, at, options.threads);
  PosteriorFitResult result;
  result.start_cross_entropy = best.ce;
  result.evaluations = 1;
  for (int round = 0; round < options.rounds; ++round) {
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
      if (!improved) step[static_cast<std::size_t>(k)] /= 2;
    }
  }
  progress.finish("query CE " + std::to_string(best.ce));
  result.scalars = best.scalars;
  result.query_cross_entropy = best.ce;
  return result;
}

}  // namespace intent::goals
