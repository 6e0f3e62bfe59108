// The concept posterior read by a person and by a file: the summary's
// readable groups, the explanation of the positives, and the JSON table.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "intent/common/error.hpp"
#include "intent/goals/concept_grammar.hpp"
#include "intent/goals/concept_posterior.hpp"

namespace intent::goals {

using worlds::Concept;
using worlds::ConceptFamily;

namespace {

using grammar::key_of;
using grammar::kMaxHypotheses;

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

// The posterior moments of one atom's continuous parameters over a group.
struct AtomMoments {
  double mass = 0, m1 = 0, m2 = 0, x1 = 0, y1 = 0, x2 = 0, y2 = 0, t1 = 0;
  Concept first;
  void add(const Concept& c, double w) {
    if (mass == 0) first = c;
    mass += w;
    m1 += w * c.distance, m2 += w * c.distance * c.distance;
    x1 += w * c.dx, y1 += w * c.dy, x2 += w * c.dx * c.dx, y2 += w * c.dy * c.dy;
    t1 += w * c.tolerance;
  }
  // The mean concept, its spread (px) and its text, e.g. "near: red cross within 16.5 px ± 1.1 of the cyan ring".
  std::string text(Concept& mean, double& spread) const {
    mean = first;
    spread = 0;
    const std::string A = worlds::describe_descriptor(first.a);
    switch (first.family) {
      case ConceptFamily::Present:
        return "present: " + A;
      case ConceptFamily::Zone:
        return "zone: " + A + " inside the " + worlds::zone_colour_name(first.zone) + " zone";
      case ConceptFamily::Near:
        mean.distance = m1 / mass;
        spread = std::sqrt(std::max(0.0, m2 / mass - mean.distance * mean.distance));
        return "near: " + A + " within " + fixed(mean.distance, "%.1f") + " px ± " + fixed(spread, "%.1f") +
               " of the " + worlds::describe_descriptor(first.b);
      case ConceptFamily::Offset: {
        mean.dx = x1 / mass, mean.dy = y1 / mass, mean.tolerance = t1 / mass;
        const double vx = x2 / mass - mean.dx * mean.dx, vy = y2 / mass - mean.dy * mean.dy;
        spread = std::sqrt(std::max(0.0, 0.5 * (vx + vy)));
        return "offset: " + A + " at (" + signed_px(mean.dx) + ", " + signed_px(mean.dy) + ") px ± " +
               fixed(spread, "%.1f") + " from the " + worlds::describe_descriptor(first.b) + " (τ " +
               fixed(mean.tolerance, "%.1f") + " px)";
      }
    }
    return "";
  }
};

// "positive 2", "positives 2 and 4", "positives 1, 3 and 4" of the positives (1-based) where `flag` is false.
std::string positives_without(const std::vector<bool>& flag) {
  std::vector<std::string> which;
  for (std::size_t k = 0; k < flag.size(); ++k)
    if (!flag[k]) which.push_back(std::to_string(k + 1));
  std::string out = which.size() == 1 ? "positive " : "positives ";
  for (std::size_t k = 0; k < which.size(); ++k)
    out += (k == 0 ? "" : k + 1 == which.size() ? " and " : ", ") + which[k];
  return out;
}

}  // namespace

int Explanation::explained_count() const {
  return static_cast<int>(std::count(explained.begin(), explained.end(), true));
}

bool Explanation::warns() const {
  return explained_count() < static_cast<int>(explained.size()) ||
         std::count(detected.begin(), detected.end(), false) > 0 || confidence < 0.5;
}

std::string Explanation::text() const {
  const int n = static_cast<int>(explained.size()), k = explained_count();
  std::string out = "explains " + std::to_string(k) + "/" + std::to_string(n) + (k == n ? " positives" : "");
  if (k < n) {
    out += ": " + positives_without(explained) + (n - k == 1 ? " is" : " are") + " not explained by the top hypothesis";
    std::string why;
    for (std::size_t i = 0; i < reasons.size(); ++i)
      if (!reasons[i].empty()) why += (why.empty() ? " (" : "; ") + std::to_string(i + 1) + ": " + reasons[i];
    if (!why.empty()) out += why + ")";
  }
  if (std::count(detected.begin(), detected.end(), false) > 0)
    out += "; no object was confidently detected in " + positives_without(detected);
  if (confidence < 0.5) out += "; confidence " + fixed(confidence) + " that the goal is one the grammar can state";
  return out;
}

nlohmann::json Explanation::to_json() const {
  nlohmann::json j = {{"explained", explained}, {"detected", detected}, {"confidence", confidence}, {"text", text()}};
  if (!reasons.empty()) j["reasons"] = reasons;  // a record read from a file written before reasons has none
  return j;
}

Explanation Explanation::from_json(const JsonField& f) {
  const auto flags = [&](const char* name) {
    const JsonField list = f.at(name);
    std::vector<bool> out;
    for (std::size_t k = 0; k < list.array_size(); ++k) out.push_back(list.at(k).boolean());
    return out;
  };
  Explanation e;
  e.explained = flags("explained");
  e.detected = flags("detected");
  if (e.detected.size() != e.explained.size()) f.at("detected").fail("one flag per positive, as explained has");
  if (f.has("reasons")) {
    const JsonField list = f.at("reasons");
    list.expect_array_size(e.explained.size());
    for (std::size_t k = 0; k < list.array_size(); ++k) {
      e.reasons.push_back(list.at(k).string());
      if (e.reasons.back().empty() != e.explained[k])
        list.at(k).fail(e.explained[k] ? "no reason for an explained positive" : "why the positive is not explained");
    }
  }
  e.confidence = f.at("confidence").number_in(0.0, 1.0);
  return e;
}

std::vector<HypothesisSummary> ConceptPosterior::summary(std::size_t top) const {
  std::map<grammar::HypothesisKey, std::pair<AtomMoments, AtomMoments>> groups;
  for (const Hypothesis& h : hypotheses_) {
    auto& g = groups[key_of(h)];
    const double w = std::exp(h.log_posterior);
    g.first.add(h.concept, w);
    if (h.also) g.second.add(*h.also, w);
  }
  std::vector<HypothesisSummary> out;
  for (const auto& [key, g] : groups) {
    HypothesisSummary s;
    s.mass = g.first.mass;
    s.text = g.first.text(s.mean, s.spread_px);
    if (g.second.mass > 0) {
      Concept also;
      double spread = 0;
      s.text += " and " + g.second.text(also, spread);
      s.also_mean = also;
      s.spread_px = std::max(s.spread_px, spread);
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
    table.push_back({{"concept", grammar::spec_of(h)}, {"log_size", h.log_size}, {"log_posterior", h.log_posterior}});
  nlohmann::json summaries = nlohmann::json::array();
  for (const HypothesisSummary& s : summary()) summaries.push_back(s.text);
  return {{"scalars", scalars_.to_json()},
          {"positives", positives_},
          {"summary", summaries},
          {"explanation", explanation_.to_json()},
          {"hypotheses", table}};
}

ConceptPosterior ConceptPosterior::from_json(const JsonField& f) {
  ConceptPosterior p;
  p.scalars_ = PosteriorScalars::from_json(f.at("scalars"));
  p.positives_ = static_cast<int>(f.at("positives").integer(1, 1 << 20));
  if (f.has("explanation")) {
    p.explanation_ = Explanation::from_json(f.at("explanation"));
    if (static_cast<int>(p.explanation_.explained.size()) != p.positives_)
      f.at("explanation").at("explained").fail("one flag per positive (" + std::to_string(p.positives_) + ")");
  } else {
    p.explanation_.explained.assign(static_cast<std::size_t>(p.positives_), true);
    p.explanation_.detected.assign(static_cast<std::size_t>(p.positives_), true);
  }
  const JsonField table = f.at("hypotheses");
  const std::size_t n = table.array_size();
  if (n == 0 || n > kMaxHypotheses) table.fail("1 to " + std::to_string(kMaxHypotheses) + " hypotheses");
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField row = table.at(i);
    Hypothesis h;
    const JsonField spec = row.at("concept");
    try {
      grammar::parse_spec(spec.string(), spec.path(), h);
    } catch (const Error& e) {
      throw Error(f.file(), e.field(), e.message());
    }
    h.log_size = row.at("log_size").number_in(-100.0, 0.0);
    if (std::abs(h.log_size - grammar::log_size(h)) > 1e-9)
      row.at("log_size").fail("the size of " + spec.string() + " (" + std::to_string(grammar::log_size(h)) + ")");
    h.log_posterior = row.at("log_posterior").number_in(-1e6, 1e-9, "a log probability");
    total += std::exp(h.log_posterior);
    p.hypotheses_.push_back(h);
  }
  if (std::abs(std::log(total)) > 1e-6) table.fail("posterior probabilities that sum to 1");
  p.finish();
  return p;
}

}  // namespace intent::goals
