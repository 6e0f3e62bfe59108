#include "intent/goals/concept_posterior.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"

namespace intent::goals {

using worlds::Concept;
using worlds::ConceptFamily;

namespace {

// The sizes |h| (DESIGN §5.1): the probability that a given object type is
// on a random table (about 3 objects of some 60 types), that it lies in a
// given zone, and the area objects are placed in; a relation's size is the
// share of that area its displacements cover. The family priors, which are
// meta-learned, absorb what these constants get wrong.
constexpr double kPresence = 0.05;
constexpr double kInZone = 0.15;
constexpr double kPlacementArea =
    (worlds::kTabletopPx - 2 * worlds::kPlacementMargin) * (worlds::kTabletopPx - 2 * worlds::kPlacementMargin);
constexpr double kMinLength = worlds::kObjectSeparation;  // no two objects are closer
constexpr double kMaxOffset = 30.0;                       // offsets: lengths in [12, 30] px (worlds::parse_concept)
constexpr double kNearFirst = 13.0, kNearLast = 40.0;     // near: ρ = 13, 14, ..., 40 px
const double kTolerances[] = {1, 2, 3, 4, 5, 6, 8, 10};   // offset: τ, px
constexpr double kGridPx = 0.5;                           // offset: the target displacement's grid
constexpr int kGridHalf = 24;                             // ... ±12 px around the positives' median
constexpr int kMaxTypes = 4;                              // candidate objects (scenes hold at most 4)
constexpr double kDropBelow = 16.0;                       // hypotheses below e^-16 of the best are dropped
constexpr std::size_t kMaxHypotheses = 4096;
constexpr double kNegligible = 1e-3;  // detections and pairs whose type weight is below this count as absent

// Soft "value <= limit".
double soft_at_most(double value, double limit, double softness) { return logistic((limit - value) / softness); }

double log_sum_exp(const std::vector<double>& v) {
  if (v.empty()) return -std::numeric_limits<double>::infinity();
  const double m = *std::max_element(v.begin(), v.end());
  double s = 0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

double log_size_of(const Concept& c) {
  switch (c.family) {
    case ConceptFamily::Present:
      return std::log(kPresence);
    case ConceptFamily::Zone:
      return std::log(kPresence * kInZone);
    case ConceptFamily::Near:
      return std::log(
          kPresence * kPresence *
          std::clamp(M_PI * (c.distance * c.distance - kMinLength * kMinLength) / kPlacementArea, 1e-3, 1.0));
    case ConceptFamily::Offset:
      return std::log(kPresence * kPresence * std::min(1.0, M_PI * c.tolerance * c.tolerance / kPlacementArea));
  }
  return 0.0;
}

// What a scene offers a hypothesis's objects: the type weight of each
// detection of A (unary) or of each ordered pair (A, B) with A's displacement
// from B.
struct Candidate {
  double weight;  // w_i t_i[A] (· z_i[zone]) or w_i t_i[A] w_j t_j[B]
  double dx, dy;  // pairs: x_i - x_j, px
};

std::vector<Candidate> unary_candidates(const SceneDetections& scene, int a, int zone) {
  std::vector<Candidate> out;
  for (const Detection& d : scene) {
    const double w =
        d.weight * d.type[static_cast<std::size_t>(a)] * (zone < 0 ? 1.0 : d.zone[static_cast<std::size_t>(zone + 1)]);
    if (w > kNegligible) out.push_back({w, 0, 0});
  }
  return out;
}

std::vector<Candidate> pair_candidates(const SceneDetections& scene, int a, int b) {
  std::vector<Candidate> out;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const double wa = scene[i].weight * scene[i].type[static_cast<std::size_t>(a)];
    if (wa <= kNegligible) continue;
    for (std::size_t j = 0; j < scene.size(); ++j) {
      const double w = i == j ? 0.0 : wa * scene[j].weight * scene[j].type[static_cast<std::size_t>(b)];
      if (w > kNegligible) out.push_back({w, scene[i].x - scene[j].x, scene[i].y - scene[j].y});
    }
  }
  return out;
}

std::vector<Candidate> candidates_for(const SceneDetections& scene, const Concept& c) {
  switch (c.family) {
    case ConceptFamily::Present:
      return unary_candidates(scene, c.a, -1);
    case ConceptFamily::Zone:
      return unary_candidates(scene, c.a, c.zone);
    default:
      return pair_candidates(scene, c.a, c.b);
  }
}

// m_h: how well the scene's best candidate satisfies h, in [0, 1].
double membership(const Concept& c, const std::vector<Candidate>& candidates, double softness) {
  double m = 0;
  for (const Candidate& k : candidates) {
    double g = 1.0;
    if (c.family == ConceptFamily::Near)
      g = soft_at_most(std::hypot(k.dx, k.dy), c.distance, softness);
    else if (c.family == ConceptFamily::Offset)
      g = soft_at_most(std::hypot(k.dx - c.dx, k.dy - c.dy), c.tolerance, softness);
    m = std::max(m, k.weight * g);
  }
  return m;
}

// log p(scene | h) / p(scene): the size principle with a noise floor.
double log_likelihood_ratio(double m, double log_size, double noise) {
  return std::log((1.0 - noise) * m * std::exp(-log_size) + noise);
}

// Hypotheses grouped by everything but their continuous parameters, for
// scoring (one candidate list per group) and for the summary.
using GroupKey = std::tuple<int, int, int, int>;  // family, a, b, zone
GroupKey key_of(const Concept& c) { return {static_cast<int>(c.family), c.a, c.b, c.zone}; }

// Scores hypotheses of one group against each positive's candidates.
struct GroupScorer {
  const std::vector<std::vector<Candidate>>& per_positive;
  const PosteriorScalars& s;
  double log_prior;  // family prior and the prior of the discrete choices
  std::vector<Hypothesis>& out;
  void operator()(const Concept& c, double log_param_prior) const {
    const double log_size = log_size_of(c);
    double lp = log_prior + log_param_prior;
    for (const std::vector<Candidate>& k : per_positive)
      lp += log_likelihood_ratio(membership(c, k, s.softness_px), log_size, s.noise);
    out.push_back({c, log_size, lp});
  }
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  double m = v[v.size() / 2];
  if (v.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2)));
  return m;
}

std::string signed_px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f", v);
  return buf;
}

std::string fixed(double v, const char* format = "%.2f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

SceneDetections exact_detections(const worlds::TabletopScene& scene) {
  SceneDetections out;
  for (const worlds::TableObject& o : scene.objects) {
    Detection d;
    d.x = o.x, d.y = o.y;
    d.type[static_cast<std::size_t>(o.type)] = 1.0;
    int zone = 0;
    for (const worlds::TableZone& z : scene.zones)
      if (z.contains(o.x, o.y)) zone = 1 + z.colour;
    d.zone[static_cast<std::size_t>(zone)] = 1.0;
    out.push_back(d);
  }
  return out;
}

void PosteriorScalars::validate() const {
  if (!(noise > 0 && noise <= 0.5)) throw Error("", "noise", "expected a probability in (0, 0.5]");
  if (!(softness_px >= 0.05 && softness_px <= 5)) throw Error("", "softness_px", "expected [0.05, 5] px");
  for (double v : family_log_prior)
    if (!std::isfinite(v)) throw Error("", "family_log_prior", "expected finite numbers");
  if (!(scale > 0 && scale <= 100)) throw Error("", "scale", "expected a number in (0, 100]");
  if (!(relative >= -2 && relative <= 2)) throw Error("", "relative", "expected a number in [-2, 2]");
  if (!std::isfinite(bias)) throw Error("", "bias", "expected a finite number");
}

nlohmann::json PosteriorScalars::to_json() const {
  return {{"noise", noise}, {"softness_px", softness_px}, {"family_log_prior", family_log_prior},
          {"scale", scale}, {"relative", relative},       {"bias", bias}};
}

PosteriorScalars PosteriorScalars::from_json(const JsonField& f) {
  PosteriorScalars s;
  s.noise = f.at("noise").number_in(1e-12, 0.5, "a probability in (0, 0.5]");
  s.softness_px = f.at("softness_px").number_in(0.05, 5.0);
  const std::vector<double> prior = f.at("family_log_prior").numbers(4);
  std::copy(prior.begin(), prior.end(), s.family_log_prior.begin());
  s.scale = f.at("scale").number_in(1e-12, 100.0, "a number in (0, 100]");
  s.relative = f.at("relative").number_in(-2.0, 2.0);
  s.bias = f.at("bias").number();
  return s;
}

namespace {

// The (at most kMaxTypes) types the positives share best: each positive's
// strongest detection of the type, under the noise floor.
std::vector<int> shared_types(const std::vector<SceneDetections>& positives, double noise) {
  std::vector<std::pair<double, int>> shared;
  for (int t = 0; t < worlds::kTabletopTypes; ++t) {
    double score = 0, total = 0;
    for (const SceneDetections& scene : positives) {
      double best = 0;
      for (const Detection& d : scene) best = std::max(best, d.weight * d.type[static_cast<std::size_t>(t)]);
      score += std::log(noise + (1 - noise) * best);
      total += best;
    }
    if (total >= 0.5) shared.push_back({score, t});
  }
  std::sort(shared.begin(), shared.end(), std::greater<>());
  std::vector<int> out;
  for (std::size_t i = 0; i < shared.size() && i < kMaxTypes; ++i) out.push_back(shared[i].second);
  return out;
}

std::vector<std::vector<Candidate>> candidates_per_positive(const std::vector<SceneDetections>& positives,
                                                            const Concept& c) {
  std::vector<std::vector<Candidate>> out;
  for (const SceneDetections& scene : positives) out.push_back(candidates_for(scene, c));
  return out;
}

const double kLogType = -std::log(static_cast<double>(worlds::kTabletopTypes));
const double kLogSecondType = -std::log(static_cast<double>(worlds::kTabletopTypes - 1));

double family_prior(const PosteriorScalars& s, ConceptFamily f) {
  return s.family_log_prior[static_cast<std::size_t>(f)];
}

// present(a) and zone(a, z) for every zone colour.
void add_unary(int a, const std::vector<SceneDetections>& positives, const PosteriorScalars& s,
               std::vector<Hypothesis>& all) {
  Concept c;
  c.a = a;
  c.family = ConceptFamily::Present;
  GroupScorer{candidates_per_positive(positives, c), s, family_prior(s, c.family) + kLogType, all}(c, 0.0);
  c.family = ConceptFamily::Zone;
  for (int z = 0; z < worlds::kZoneColours; ++z) {
    c.zone = z;
    GroupScorer{candidates_per_positive(positives, c), s,
                family_prior(s, c.family) + kLogType - std::log(worlds::kZoneColours), all}(c, 0.0);
  }
}

// near(a, b, ρ) on ρ's grid, and offset(a, b, c, τ) with the target on a
// 0.5-px grid around the positives' median displacement (each positive's
// strongest pair), uniform in prior over the lengths an offset may have.
void add_relations(int a, int b, const std::vector<SceneDetections>& positives, const PosteriorScalars& s,
                   std::vector<Hypothesis>& all) {
  Concept r;
  r.a = a, r.b = b;
  r.family = ConceptFamily::Near;
  const std::vector<std::vector<Candidate>> pairs = candidates_per_positive(positives, r);
  const double log_pair = kLogType + kLogSecondType;
  const GroupScorer near{pairs, s, family_prior(s, ConceptFamily::Near) + log_pair, all};
  const double log_rho = -std::log(kNearLast - kNearFirst + 1);
  for (double rho = kNearFirst; rho <= kNearLast; rho += 1) {
    r.distance = rho;
    near(r, log_rho);
  }
  std::vector<double> xs, ys;
  for (const std::vector<Candidate>& k : pairs) {
    if (k.empty()) continue;
    const Candidate& best = *std::max_element(
        k.begin(), k.end(), [](const Candidate& u, const Candidate& v) { return u.weight < v.weight; });
    xs.push_back(best.dx), ys.push_back(best.dy);
  }
  if (xs.empty()) return;
  const double cx = std::round(median(xs) / kGridPx) * kGridPx, cy = std::round(median(ys) / kGridPx) * kGridPx;
  r.family = ConceptFamily::Offset;
  r.distance = 0;
  const GroupScorer offset{pairs, s, family_prior(s, ConceptFamily::Offset) + log_pair, all};
  const double log_target = std::log(kGridPx * kGridPx / (M_PI * (kMaxOffset * kMaxOffset - kMinLength * kMinLength)));
  const double log_tau = -std::log(static_cast<double>(std::size(kTolerances)));
  for (int u = -kGridHalf; u <= kGridHalf; ++u)
    for (int v = -kGridHalf; v <= kGridHalf; ++v) {
      r.dx = cx + u * kGridPx + 0.0, r.dy = cy + v * kGridPx + 0.0;  // + 0.0: no -0
      const double length = std::hypot(r.dx, r.dy);
      if (length < kMinLength || length > kMaxOffset) continue;
      for (double tau : kTolerances) {
        r.tolerance = tau;
        offset(r, log_target + log_tau);
      }
    }
}

// The kMaxHypotheses most probable within e^-kDropBelow of the best, normalised.
void keep_and_normalise(std::vector<Hypothesis>& all) {
  std::sort(all.begin(), all.end(),
            [](const Hypothesis& u, const Hypothesis& v) { return u.log_posterior > v.log_posterior; });
  const double best = all.front().log_posterior;
  std::size_t keep = 0;
  while (keep < all.size() && keep < kMaxHypotheses && all[keep].log_posterior >= best - kDropBelow) ++keep;
  all.resize(keep);
  std::vector<double> lp;
  for (const Hypothesis& h : all) lp.push_back(h.log_posterior);
  const double z = log_sum_exp(lp);
  for (Hypothesis& h : all) h.log_posterior -= z;
}

}  // namespace

ConceptPosterior ConceptPosterior::fit(const std::vector<SceneDetections>& positives, const PosteriorScalars& s) {
  if (positives.empty()) throw Error("", "positives", "expected at least one positive scene");
  s.validate();
  const std::vector<int> types = shared_types(positives, s.noise);
  std::vector<Hypothesis> all;
  for (int a : types) {
    add_unary(a, positives, s, all);
    // near(A, B, ρ) is near(B, A, ρ) and offset(A, B, c, τ) is offset(B, A, -c, τ): one of each pair, A < B.
    for (int b : types)
      if (a < b) add_relations(a, b, positives, s, all);
  }
  if (all.empty()) throw Error("", "positives", "no object was detected in the positive scenes");
  keep_and_normalise(all);
  ConceptPosterior p;
  p.scalars_ = s;
  p.hypotheses_ = std::move(all);
  p.positives_ = static_cast<int>(positives.size());
  p.finish();
  return p;
}

void ConceptPosterior::finish() {
  std::vector<double> terms;
  for (const Hypothesis& h : hypotheses_)
    terms.push_back(h.log_posterior + log_likelihood_ratio(1.0, h.log_size, scalars_.noise));
  log_ratio_max_ = log_sum_exp(terms);
  std::map<GroupKey, int> index;
  group_.clear(), group_concept_.clear();
  for (const Hypothesis& h : hypotheses_) {
    const auto [it, added] = index.emplace(key_of(h.concept), static_cast<int>(group_concept_.size()));
    if (added) group_concept_.push_back(h.concept);
    group_.push_back(it->second);
  }
}

double ConceptPosterior::log_predictive_ratio(const SceneDetections& scene) const {
  // Σ_h p(h | positives) · p(scene | h) / p(scene), one candidate list per group of hypotheses.
  std::vector<std::vector<Candidate>> candidates;
  for (const Concept& c : group_concept_) candidates.push_back(candidates_for(scene, c));
  std::vector<double> terms(hypotheses_.size());
  for (std::size_t i = 0; i < hypotheses_.size(); ++i) {
    const Hypothesis& h = hypotheses_[i];
    const double m = membership(h.concept, candidates[static_cast<std::size_t>(group_[i])], scalars_.softness_px);
    terms[i] = h.log_posterior + log_likelihood_ratio(m, h.log_size, scalars_.noise);
  }
  return log_sum_exp(terms);
}

double ConceptPosterior::log_odds(const SceneDetections& scene) const {
  return scalars_.scale * (log_predictive_ratio(scene) - scalars_.relative * log_ratio_max_) + scalars_.bias;
}

std::vector<HypothesisSummary> ConceptPosterior::summary(std::size_t top) const {
  struct Acc {
    double mass = 0, m1 = 0, m2 = 0, x1 = 0, y1 = 0, x2 = 0, y2 = 0, t1 = 0;
    Concept first;
  };
  std::map<GroupKey, Acc> groups;
  for (const Hypothesis& h : hypotheses_) {
    Acc& g = groups[key_of(h.concept)];
    if (g.mass == 0) g.first = h.concept;
    const double w = std::exp(h.log_posterior);
    const Concept& c = h.concept;
    g.mass += w;
    g.m1 += w * c.distance, g.m2 += w * c.distance * c.distance;
    g.x1 += w * c.dx, g.y1 += w * c.dy, g.x2 += w * c.dx * c.dx, g.y2 += w * c.dy * c.dy;
    g.t1 += w * c.tolerance;
  }
  std::vector<HypothesisSummary> out;
  for (const auto& [key, g] : groups) {
    HypothesisSummary s;
    s.mass = g.mass;
    s.mean = g.first;
    const std::string A = worlds::describe_object_type(g.first.a);
    switch (g.first.family) {
      case ConceptFamily::Present:
        s.text = "present: " + A;
        break;
      case ConceptFamily::Zone:
        s.text = "zone: " + A + " inside the " + worlds::zone_colour_name(g.first.zone) + " zone";
        break;
      case ConceptFamily::Near: {
        s.mean.distance = g.m1 / g.mass;
        s.spread_px = std::sqrt(std::max(0.0, g.m2 / g.mass - s.mean.distance * s.mean.distance));
        s.text = "near: " + A + " within " + fixed(s.mean.distance, "%.1f") + " px ± " + fixed(s.spread_px, "%.1f") +
                 " of the " + worlds::describe_object_type(g.first.b);
        break;
      }
      case ConceptFamily::Offset: {
        s.mean.dx = g.x1 / g.mass, s.mean.dy = g.y1 / g.mass, s.mean.tolerance = g.t1 / g.mass;
        const double vx = g.x2 / g.mass - s.mean.dx * s.mean.dx, vy = g.y2 / g.mass - s.mean.dy * s.mean.dy;
        s.spread_px = std::sqrt(std::max(0.0, 0.5 * (vx + vy)));
        s.text = "offset: " + A + " at (" + signed_px(s.mean.dx) + ", " + signed_px(s.mean.dy) + ") px ± " +
                 fixed(s.spread_px, "%.1f") + " from the " + worlds::describe_object_type(g.first.b) + " (τ " +
                 fixed(s.mean.tolerance, "%.1f") + " px)";
        break;
      }
    }
    s.text += ": " + fixed(s.mass);
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(),
            [](const HypothesisSummary& u, const HypothesisSummary& v) { return u.mass > v.mass; });
  if (out.size() > top) out.resize(top);
  return out;
}

nlohmann::json ConceptPosterior::to_json() const {
  nlohmann::json table = nlohmann::json::array();
  for (const Hypothesis& h : hypotheses_)
    table.push_back({{"concept", h.concept.spec()}, {"log_size", h.log_size}, {"log_posterior", h.log_posterior}});
  nlohmann::json summaries = nlohmann::json::array();
  for (const HypothesisSummary& s : summary()) summaries.push_back(s.text);
  return {{"scalars", scalars_.to_json()}, {"positives", positives_}, {"summary", summaries}, {"hypotheses", table}};
}

ConceptPosterior ConceptPosterior::from_json(const JsonField& f) {
  ConceptPosterior p;
  p.scalars_ = PosteriorScalars::from_json(f.at("scalars"));
  p.positives_ = static_cast<int>(f.at("positives").integer(1, 1 << 20));
  const JsonField table = f.at("hypotheses");
  const std::size_t n = table.array_size();
  if (n == 0 || n > kMaxHypotheses) table.fail("1 to " + std::to_string(kMaxHypotheses) + " hypotheses");
  std::vector<double> lp;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField row = table.at(i);
    Hypothesis h;
    const JsonField spec = row.at("concept");
    try {
      h.concept = worlds::parse_concept(spec.string(), spec.path());
    } catch (const Error& e) {
      throw Error(f.file(), e.field(), e.message());
    }
    h.log_size = row.at("log_size").number_in(-100.0, 0.0);
    if (std::abs(h.log_size - log_size_of(h.concept)) > 1e-9)
      row.at("log_size").fail("the size of " + spec.string() + " (" + std::to_string(log_size_of(h.concept)) + ")");
    h.log_posterior = row.at("log_posterior").number_in(-1e6, 1e-9, "a log probability");
    lp.push_back(h.log_posterior);
    p.hypotheses_.push_back(h);
  }
  if (std::abs(log_sum_exp(lp)) > 1e-6) table.fail("posterior probabilities that sum to 1");
  p.finish();
  return p;
}

}  // namespace intent::goals
