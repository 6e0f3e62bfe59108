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
#include "intent/goals/concept_grammar.hpp"

namespace intent::goals {

using worlds::Concept;
using worlds::ConceptFamily;

namespace {

using grammar::Candidate;
using grammar::GroupKey;
using grammar::HypothesisKey;
using grammar::key_of;
using grammar::kMaxHypotheses;

// Offsets and near distances: the grid the posterior searches (worlds::parse_concept's ranges).
constexpr double kMinLength = worlds::kObjectSeparation;
constexpr double kMaxOffset = 30.0;                      // offsets: lengths in [12, 30] px
constexpr double kNearFirst = 13.0, kNearLast = 40.0;    // near: ρ = 13, 14, ..., 40 px
const double kTolerances[] = {1, 2, 3, 4, 5, 6, 8, 10};  // offset: τ, px
constexpr double kGridPx = 0.5;                          // offset: the target displacement's grid
constexpr int kGridHalf = 24;                            // ... ±12 px around the positives' median
// Candidate objects: scenes hold at most 4 objects; a category competes with the types that fit it.
constexpr int kMaxTypes = 4, kMaxColours = 2, kMaxShapes = 2;
constexpr double kDropBelow = 16.0;  // hypotheses below e^-16 of the best are dropped
// Conjunctions pair the best kConjoinPerGroup hypotheses of each of the kConjoinGroups most probable groups.
constexpr int kConjoinGroups = 12, kConjoinPerGroup = 4;
// Priors: a colour or shape is a priori as probable as one type (the size
// principle alone makes five different yellow shapes "yellow"); a second
// atom costs its own prior and PosteriorScalars::conjunction_log_prior, and
// an object it shares with the first is not chosen twice; the background
// (no hypothesis of the grammar) has prior 0.01 against the family priors'
// scale.
const double kLogType = -std::log(static_cast<double>(worlds::kTabletopTypes));
const double kLogSecondType = -std::log(static_cast<double>(worlds::kTabletopTypes - 1));
const double kLogBackground = std::log(0.01);
constexpr double kConfident = 0.5;  // a detection's weight and top type probability
// A positive is explained when the top hypothesis gives it at least a tenth of the likelihood ratio of a scene
// that meets it fully: an object detected near a boundary still counts, one the hypothesis does not name not.
constexpr double kExplained = 0.1;

double log_sum_exp(const std::vector<double>& v) {
  if (v.empty()) return -std::numeric_limits<double>::infinity();
  const double m = *std::max_element(v.begin(), v.end());
  double s = 0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

// An atom's score during fitting, with its prior kept for conjunctions.
struct ScoredAtom {
  Hypothesis h;
  double log_prior;
};

// The atoms scored so far within e^-kDropBelow of the best so far: one
// below that is below the final best by as much, and would be dropped (the
// offsets' grids are most of the atoms, and most of them fall here).
struct Atoms {
  std::vector<ScoredAtom> list;
  double best = -std::numeric_limits<double>::infinity();
  void add(const ScoredAtom& a) {
    if (a.h.log_posterior < best - kDropBelow) return;
    best = std::max(best, a.h.log_posterior);
    list.push_back(a);
  }
};

// Scores atoms of one group against each positive's candidates.
struct GroupScorer {
  const std::vector<std::vector<Candidate>>& per_positive;
  const PosteriorScalars& s;
  double log_prior;  // family prior and the prior of the discrete choices
  Atoms& out;
  void operator()(const Concept& c, double log_param_prior) const {
    Hypothesis h;
    h.concept = c;
    h.log_size = grammar::log_atom_size(c);
    const double prior = log_prior + log_param_prior;
    // Σ_k log((1 − ε) m_k / |h| + ε) as the log of a product, one log per hypothesis (the hot loop of fit),
    // flushed before the product can leave double range.
    const double scaled = (1.0 - s.noise) * std::exp(-h.log_size);
    double product = 1.0;
    h.log_posterior = prior;
    for (const std::vector<Candidate>& k : per_positive) {
      product *= scaled * grammar::membership(c, k, s.softness_px) + s.noise;
      if (product > 1e150 || product < 1e-150) h.log_posterior += std::log(product), product = 1.0;
    }
    h.log_posterior += std::log(product);
    out.add({h, prior});
  }
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  double m = v[v.size() / 2];
  if (v.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2)));
  return m;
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
  if (!(conjunction_log_prior >= -30 && conjunction_log_prior <= 0))
    throw Error("", "conjunction_log_prior", "expected a log probability in [-30, 0]");
}

nlohmann::json PosteriorScalars::to_json() const {
  return {{"noise", noise},
          {"softness_px", softness_px},
          {"family_log_prior", family_log_prior},
          {"scale", scale},
          {"relative", relative},
          {"bias", bias},
          {"conjunction_log_prior", conjunction_log_prior}};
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
  // Files written before the open grammar have no conjunctions' prior: the default.
  if (f.has("conjunction_log_prior"))
    s.conjunction_log_prior = f.at("conjunction_log_prior").number_in(-30.0, 0.0, "a log probability in [-30, 0]");
  return s;
}

namespace {

// The descriptors the positives share best, at most `keep` of `level`: each
// positive's strongest detection of the descriptor, under the noise floor.
void add_shared(const std::vector<SceneDetections>& positives, double noise, worlds::DescriptorLevel level, int keep,
                std::vector<int>& out) {
  std::vector<std::pair<double, int>> shared;
  for (int d = 0; d < worlds::kObjectDescriptors; ++d) {
    if (worlds::level_of(d) != level) continue;
    double score = 0, total = 0;
    for (const SceneDetections& scene : positives) {
      double best = 0;
      for (const Detection& det : scene) best = std::max(best, grammar::descriptor_probability(det, d));
      score += std::log(noise + (1 - noise) * best);
      total += best;
    }
    if (total >= 0.5) shared.push_back({score, d});
  }
  std::sort(shared.begin(), shared.end(), std::greater<>());
  for (std::size_t i = 0; i < shared.size() && static_cast<int>(i) < keep; ++i) out.push_back(shared[i].second);
}

std::vector<int> shared_descriptors(const std::vector<SceneDetections>& positives, double noise, bool categories) {
  std::vector<int> out;
  add_shared(positives, noise, worlds::DescriptorLevel::Type, kMaxTypes, out);
  if (!categories) return out;
  add_shared(positives, noise, worlds::DescriptorLevel::Colour, kMaxColours, out);
  add_shared(positives, noise, worlds::DescriptorLevel::Shape, kMaxShapes, out);
  return out;
}

std::vector<std::vector<Candidate>> candidates_per_positive(const std::vector<SceneDetections>& positives,
                                                            const Concept& c) {
  std::vector<std::vector<Candidate>> out;
  for (const SceneDetections& scene : positives) out.push_back(grammar::candidates_for(scene, c));
  return out;
}

double family_prior(const PosteriorScalars& s, ConceptFamily f) {
  return s.family_log_prior[static_cast<std::size_t>(f)];
}

// present(a) and zone(a, z) for every zone colour.
void add_unary(int a, const std::vector<SceneDetections>& positives, const PosteriorScalars& s, Atoms& all) {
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

// offset(a, b, c, τ) with the target on a 0.5-px grid around the positives'
// median displacement (each positive's strongest pair), uniform in prior
// over the lengths an offset may have.
void add_offsets(Concept r, const std::vector<std::vector<Candidate>>& pairs, const PosteriorScalars& s, Atoms& all) {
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
  const GroupScorer offset{pairs, s, family_prior(s, ConceptFamily::Offset) + kLogType + kLogSecondType, all};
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

// near(a, b, ρ) on ρ's grid and the offsets of (a, b).
void add_relations(int a, int b, const std::vector<SceneDetections>& positives, const PosteriorScalars& s, Atoms& all) {
  Concept r;
  r.a = a, r.b = b;
  r.family = ConceptFamily::Near;
  const std::vector<std::vector<Candidate>> pairs = candidates_per_positive(positives, r);
  const GroupScorer near{pairs, s, family_prior(s, ConceptFamily::Near) + kLogType + kLogSecondType, all};
  const double log_rho = -std::log(kNearLast - kNearFirst + 1);
  for (double rho = kNearFirst; rho <= kNearLast; rho += 1) {
    r.distance = rho;
    near(r, log_rho);
  }
  add_offsets(r, pairs, s, all);
}

// The best kConjoinPerGroup atoms of each of the kConjoinGroups best groups,
// group by group, the best group first (ties: the first scored).
std::vector<std::vector<const ScoredAtom*>> conjoinable_atoms(const std::vector<ScoredAtom>& atoms) {
  std::map<GroupKey, std::size_t> index;
  std::vector<std::vector<const ScoredAtom*>> members;
  std::vector<double> best;
  for (const ScoredAtom& a : atoms) {
    const std::size_t g = index.emplace(key_of(a.h.concept), members.size()).first->second;
    if (g == members.size()) members.emplace_back(), best.push_back(-std::numeric_limits<double>::infinity());
    members[g].push_back(&a);
    best[g] = std::max(best[g], a.h.log_posterior);
  }
  std::vector<std::size_t> order(members.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t u, std::size_t v) { return best[u] > best[v]; });
  std::vector<std::vector<const ScoredAtom*>> groups;
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < kConjoinGroups; ++k) {
    std::vector<const ScoredAtom*> g = members[order[k]];
    const std::size_t keep = std::min<std::size_t>(g.size(), kConjoinPerGroup);
    std::partial_sort(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(keep), g.end(),
                      [](const ScoredAtom* u, const ScoredAtom* v) {
                        return u->h.log_posterior > v->h.log_posterior ||
                               (u->h.log_posterior == v->h.log_posterior && u < v);
                      });
    g.resize(keep);
    groups.push_back(g);
  }
  return groups;
}

// Two-atom conjunctions of the best atoms' groups (grammar::conjoinable).
void add_conjunctions(const std::vector<SceneDetections>& positives, const PosteriorScalars& s, Atoms& all) {
  const std::vector<std::vector<const ScoredAtom*>> groups = conjoinable_atoms(all.list);
  std::vector<std::vector<std::vector<Candidate>>> candidates;  // [group][positive]
  for (const std::vector<const ScoredAtom*>& g : groups)
    candidates.push_back(candidates_per_positive(positives, g.front()->h.concept));
  std::vector<ScoredAtom> conjunctions;
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::size_t h = g + 1; h < groups.size(); ++h) {
      if (!grammar::conjoinable(groups[g].front()->h.concept, groups[h].front()->h.concept)) continue;
      for (std::size_t i = 0; i < groups[g].size(); ++i)
        for (std::size_t j = 0; j < groups[h].size(); ++j) {
          ScoredAtom c{groups[g][i]->h, groups[g][i]->log_prior + groups[h][j]->log_prior + s.conjunction_log_prior};
          c.h.also = groups[h][j]->h.concept;
          c.h.log_size = grammar::log_size(c.h);
          // An object both atoms name is chosen once.
          c.log_prior -= kLogType * static_cast<double>(grammar::shared_objects(c.h.concept, *c.h.also).size());
          c.h.log_posterior = c.log_prior;
          for (std::size_t k = 0; k < positives.size(); ++k)
            c.h.log_posterior +=
                grammar::log_likelihood_ratio(grammar::conjunction_membership(c.h.concept, candidates[g][k], *c.h.also,
                                                                              candidates[h][k], s.softness_px),
                                              c.h.log_size, s.noise);
          conjunctions.push_back(c);
        }
    }
  for (const ScoredAtom& c : conjunctions) all.add(c);
}

// The kMaxHypotheses most probable within e^-kDropBelow of the best, normalised.
std::vector<Hypothesis> keep_and_normalise(const Atoms& all) {
  std::vector<Hypothesis> out;
  for (const ScoredAtom& a : all.list)
    if (a.h.log_posterior >= all.best - kDropBelow) out.push_back(a.h);
  std::stable_sort(out.begin(), out.end(),
                   [](const Hypothesis& u, const Hypothesis& v) { return u.log_posterior > v.log_posterior; });
  if (out.size() > kMaxHypotheses) out.resize(kMaxHypotheses);
  std::vector<double> lp;
  for (const Hypothesis& h : out) lp.push_back(h.log_posterior);
  const double z = log_sum_exp(lp);
  for (Hypothesis& h : out) h.log_posterior -= z;
  return out;
}

bool confidently_detected(const SceneDetections& scene) {
  for (const Detection& d : scene)
    if (d.weight >= kConfident && *std::max_element(d.type.begin(), d.type.end()) >= kConfident) return true;
  return false;
}

}  // namespace

ConceptPosterior ConceptPosterior::fit(const std::vector<SceneDetections>& positives, const PosteriorScalars& s,
                                       const GrammarOptions& options) {
  if (positives.empty()) throw Error("", "positives", "expected at least one positive scene");
  s.validate();
  const std::vector<int> objects = shared_descriptors(positives, s.noise, options.categories);
  Atoms all;
  for (int a : objects) {
    add_unary(a, positives, s, all);
    // near(A, B, ρ) is near(B, A, ρ) and offset(A, B, c, τ) is offset(B, A, -c, τ): one of each pair, A < B.
    for (int b : objects)
      if (a < b && worlds::descriptors_disjoint(a, b)) add_relations(a, b, positives, s, all);
  }
  if (all.list.empty()) throw Error("", "positives", "no object was detected in the positive scenes");
  if (options.conjunctions) add_conjunctions(positives, s, all);
  std::vector<double> lp;
  for (const ScoredAtom& a : all.list) lp.push_back(a.h.log_posterior);
  ConceptPosterior p;
  p.explanation_.confidence = logistic(log_sum_exp(lp) - kLogBackground);
  p.scalars_ = s;
  p.hypotheses_ = keep_and_normalise(all);
  p.positives_ = static_cast<int>(positives.size());
  p.finish();
  p.explain(positives);
  return p;
}

void ConceptPosterior::explain(const std::vector<SceneDetections>& positives) {
  // Each positive's membership averaged over the top group's hypotheses by their posterior: a positive the
  // group's most probable parameters leave just outside, its others include, is explained.
  const HypothesisSummary top = summary(1).front();
  const Hypothesis top_mean{top.mean, top.also_mean, 0, 0};  // the top group at its parameters' posterior mean
  const HypothesisKey top_key = key_of(top_mean);
  for (const SceneDetections& scene : positives) {
    std::vector<Candidate> first, second;
    double mass = 0, m = 0;
    for (const Hypothesis& h : hypotheses_) {
      if (key_of(h) != top_key) continue;
      if (mass == 0) {
        first = grammar::candidates_for(scene, h.concept);
        if (h.also) second = grammar::candidates_for(scene, *h.also);
      }
      const double w = std::exp(h.log_posterior);
      mass += w;
      m += w * (h.also ? grammar::conjunction_membership(h.concept, first, *h.also, second, scalars_.softness_px)
                       : grammar::membership(h.concept, first, scalars_.softness_px));
    }
    explanation_.explained.push_back(m >= kExplained * mass);
    explanation_.reasons.push_back(
        explanation_.explained.back() ? "" : grammar::unmet_reason(top_mean, scene, kExplained, scalars_.softness_px));
    explanation_.detected.push_back(confidently_detected(scene));
  }
}

std::vector<int> ConceptPosterior::subjects() const {
  const HypothesisSummary top = summary(1).front();
  std::vector<int> out;
  if (top.also_mean) {
    const std::vector<int> shared = grammar::shared_objects(top.mean, *top.also_mean);
    if (!shared.empty()) out.push_back(shared.front());
  }
  for (const worlds::Concept* atom : {&top.mean, top.also_mean ? &*top.also_mean : nullptr})
    if (atom)
      for (int object : {atom->a, atom->b})
        if (object >= 0 && std::find(out.begin(), out.end(), object) == out.end() && out.size() < 2)
          out.push_back(object);
  return out;
}

void ConceptPosterior::finish() {
  std::vector<double> terms;
  for (const Hypothesis& h : hypotheses_)
    terms.push_back(h.log_posterior + grammar::log_likelihood_ratio(1.0, h.log_size, scalars_.noise));
  log_ratio_max_ = log_sum_exp(terms);
  std::map<GroupKey, int> index;
  atom_group_.clear(), group_concept_.clear();
  auto group_of = [&](const Concept& c) {
    const auto [it, added] = index.emplace(key_of(c), static_cast<int>(group_concept_.size()));
    if (added) group_concept_.push_back(c);
    return it->second;
  };
  for (const Hypothesis& h : hypotheses_) atom_group_.push_back({group_of(h.concept), h.also ? group_of(*h.also) : -1});
}

double ConceptPosterior::log_predictive_ratio(const SceneDetections& scene) const {
  // Σ_h p(h | positives) · p(scene | h) / p(scene), one candidate list per group of atoms.
  std::vector<std::vector<Candidate>> candidates;
  for (const Concept& c : group_concept_) candidates.push_back(grammar::candidates_for(scene, c));
  std::vector<double> terms(hypotheses_.size());
  for (std::size_t i = 0; i < hypotheses_.size(); ++i) {
    const Hypothesis& h = hypotheses_[i];
    const std::vector<Candidate>& first = candidates[static_cast<std::size_t>(atom_group_[i][0])];
    const double m = h.also ? grammar::conjunction_membership(h.concept, first, *h.also,
                                                              candidates[static_cast<std::size_t>(atom_group_[i][1])],
                                                              scalars_.softness_px)
                            : grammar::membership(h.concept, first, scalars_.softness_px);
    terms[i] = h.log_posterior + grammar::log_likelihood_ratio(m, h.log_size, scalars_.noise);
  }
  return log_sum_exp(terms);
}

double ConceptPosterior::log_odds(const SceneDetections& scene) const {
  return scalars_.scale * (log_predictive_ratio(scene) - scalars_.relative * log_ratio_max_) + scalars_.bias;
}

}  // namespace intent::goals
