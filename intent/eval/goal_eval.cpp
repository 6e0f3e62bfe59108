#include "intent/eval/goal_eval.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/progress.hpp"
#include "intent/eval/goal_families.hpp"
#include "intent/goals/baselines.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/familiarity.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/image_set.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

using goals::accuracy;
using goals::Autoencoder;
using goals::ConceptPosterior;
using goals::embedding_distance_scores;
using goals::exact_detections;
using goals::GoalClassifier;
using goals::median;
using goals::nearest_positive_scores;
using goals::pixel_distance_scores;
using goals::SceneDetections;
using goals::scratch_scores;
using goals::ScratchConfig;

namespace {

bool image_set_method(const std::string& m) {
  return m == "flo" || m == "trunk-distance" || m == "trunk-head" || m == "pixel" || m == "scratch";
}

}  // namespace

void GoalEvalConfig::validate() const {
  for (const std::string& m : methods)
    if (m != "posterior" && m != "posterior-exact" && m != "posterior-types" && m != "flo" && m != "trunk-distance" &&
        m != "trunk-head" && m != "pixel" && m != "embedding" && m != "scratch" && m != "oracle")
      throw Error("", "methods",
                  "expected posterior, posterior-exact, posterior-types, flo, trunk-distance, trunk-head, pixel, "
                  "embedding, scratch or oracle, got '" +
                      m + "'");
  auto uses = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  if ((uses("posterior") || uses("posterior-exact") || uses("posterior-types")) && posterior.empty())
    throw Error("", "posterior", "the posterior methods need a posterior prior (goal posterior-prior)");
  if (uses("flo") && prior.empty()) throw Error("", "prior", "the flo method needs a prior");
  if ((uses("trunk-distance") || uses("trunk-head")) && prior.empty() && pretrained.empty())
    throw Error("", "pretrained", "the trunk methods need the pretrained net (or a prior, beside which it lies)");
  if (head_steps < 1) throw Error("", "head_steps", "expected an integer >= 1");
  if (!(head_lr > 0)) throw Error("", "head_lr", "expected a positive number");
  if (uses("embedding") && autoencoder.empty())
    throw Error("", "autoencoder", "the embedding method needs an autoencoder");
  if (methods.empty()) throw Error("", "methods", "expected at least one method");
  if (!image_set.empty()) {
    for (const std::string& m : methods)
      if (!image_set_method(m))
        throw Error("", "methods",
                    "with an image set: flo, trunk-distance, trunk-head, pixel or scratch (the others need the "
                    "generator's scenes or a tabletop model), got '" +
                        m + "'");
    worlds::parse_task_set_split(split, "", "split");
    if (episodes < 1) throw Error("", "episodes", "expected an integer >= 1");
  } else {
    if (families.empty()) throw Error("", "families", "expected at least one family");
    for (const std::string& f : families) check_goal_family(f);
    worlds::parse_concept_split(split);
  }
  if (shots.empty()) throw Error("", "shots", "expected at least one shot count");
  for (int k : shots)
    if (k < 1 || k > 50) throw Error("", "shots", "expected shot counts in 1..50");
  if (concepts < 1) throw Error("", "concepts", "expected an integer >= 1");
  if (query < 1) throw Error("", "query", "expected an integer >= 1");
  if (scratch_negatives < 1) throw Error("", "scratch_negatives", "expected an integer >= 1");
  if (!std::isnan(conjunction_log_prior) && !(conjunction_log_prior >= -30 && conjunction_log_prior <= 0))
    throw Error("", "conjunction_log_prior", "expected a log probability in [-30, 0]");
}

namespace {

// The models the configured methods need, each loaded once.
struct Models {
  std::optional<GoalClassifier> prior, pretrained, posterior;
  std::optional<Autoencoder> encoder;
};

// The net the trunk methods read: --pretrained, else the one goal meta-train wrote beside the prior; on an
// image set whose prior had no trunk pretraining (so none was written), the prior's own meta-trained trunk.
std::string pretrained_path(const GoalEvalConfig& config) {
  if (!config.pretrained.empty()) return config.pretrained;
  const std::string beside = config.prior + ".pretrained.pt";
  std::error_code ec;
  return !config.image_set.empty() && !std::filesystem::exists(beside, ec) ? config.prior : beside;
}

Models load_models(const GoalEvalConfig& config) {
  Models m;
  for (const std::string& method : config.methods) {
    if (method == "flo" && !m.prior) m.prior = GoalClassifier::load(config.prior);
    if (method.rfind("posterior", 0) == 0 && !m.posterior) {
      m.posterior = GoalClassifier::load(config.posterior);
      if (m.posterior->method() != "posterior")
        throw Error(config.posterior, "metadata.posterior", "expected a posterior prior (goal posterior-prior)");
    }
    if ((method == "trunk-distance" || method == "trunk-head") && !m.pretrained)
      m.pretrained = GoalClassifier::load(pretrained_path(config));
    if (method == "embedding" && !m.encoder) m.encoder = Autoencoder::load(config.autoencoder);
  }
  return m;
}

// One held-out goal with its scenes, pictures and (for the posterior methods) detections.
struct EvalConcept {
  DrawnGoal goal;
  std::vector<worlds::TabletopScene> support_scenes, query_scenes;  // noise positives: empty scenes
  std::vector<cv::Mat> support, query, random_scenes;
  std::vector<int> labels, hard_labels;  // hard_labels: -1 for the random negatives, left out of auc_hard
  // The posterior's detections of every scene, once per concept; exact ones from the generator.
  std::vector<SceneDetections> detected_support, detected_query, exact_support, exact_query;
};

// Goal c of a family and its scenes: they depend only on (seed, family, c).
EvalConcept draw_concept(const GoalEvalConfig& config, const std::string& family, int c, int max_shots,
                         const Models& models) {
  const worlds::ConceptSplit split = worlds::parse_concept_split(config.split);
  Rng rng = Rng(config.seed).split(goal_family_stream(family)).split(static_cast<std::uint64_t>(c));
  EvalConcept t;
  t.goal = draw_goal(family, split, c, rng);
  auto positive = [&](std::vector<worlds::TabletopScene>& scenes, std::vector<cv::Mat>& pictures) {
    scenes.push_back(t.goal.positive(rng));
    pictures.push_back(t.goal.picture ? t.goal.picture(scenes.back(), rng) : worlds::render_tabletop(scenes.back()));
  };
  for (int k = 0; k < max_shots; ++k) positive(t.support_scenes, t.support);
  for (int k = 0; k < 2 * config.query; ++k) {
    const bool is_positive = k < config.query, hard = k < config.query + config.query / 2;
    if (is_positive) {
      positive(t.query_scenes, t.query);
    } else {
      t.query_scenes.push_back(hard ? t.goal.hard_negative(rng) : t.goal.random_negative(rng));
      t.query.push_back(worlds::render_tabletop(t.query_scenes.back()));
    }
    t.labels.push_back(is_positive);
    t.hard_labels.push_back(is_positive || hard ? is_positive : -1);
  }
  for (int k = 0; k < config.scratch_negatives; ++k)
    t.random_scenes.push_back(worlds::render_tabletop(worlds::sample_random_scene(split, rng)));
  if (models.posterior) {
    t.detected_support = models.posterior->detections(t.support);
    t.detected_query = models.posterior->detections(t.query);
    for (const worlds::TabletopScene& s : t.support_scenes) t.exact_support.push_back(exact_detections(s));
    for (const worlds::TabletopScene& s : t.query_scenes) t.exact_query.push_back(exact_detections(s));
  }
  return t;
}

// The side the models take: the FLO prior's, else the pretrained net's; 64 for pixel and scratch alone.
int image_px_of(const Models& m) {
  if (m.prior) return m.prior->image_px();
  if (m.pretrained) return m.pretrained->image_px();
  return worlds::kTabletopPx;
}

// Episode e of the image set's concept c: its support, query and the pictures scratch and trunk-head train
// against (drawn from `pool`, the train concepts' pictures); they depend only on (seed, c, e).
EvalConcept draw_image_concept(const GoalEvalConfig& config, const goals::ImageSet& set, std::size_t c, int e,
                               int max_shots, const std::vector<const cv::Mat*>& pool) {
  Rng rng = Rng(config.seed).split(c).split(static_cast<std::uint64_t>(e));
  goals::ConceptTask task = goals::image_task(set, c, max_shots, config.query, rng);
  EvalConcept t;
  t.goal.spec = set.concepts[c].name;
  t.goal.cluster = static_cast<int>(c);
  t.support = std::move(task.support), t.query = std::move(task.query);
  t.labels = task.labels, t.hard_labels = task.labels;
  for (int k = 0; k < config.scratch_negatives; ++k) t.random_scenes.push_back(*pool[rng.below(pool.size())]);
  return t;
}

struct Scored {
  std::vector<double> scores;
  // What the scores are: log-odds, probabilities, or only a ranking (the distance baselines), which has
  // no calibration to measure.
  enum class Scale { LogOdds, Probability, Ranking } scale = Scale::Ranking;
  double threshold = 0.5;  // of accuracy
  // flagged: whether goal learn would warn (the posterior's explanation check, and the prior's familiarity
  // record where it has one); named: whether the posterior's readable top hypothesis names the goal.
  double flagged = -1, named = -1;
};

// Whether goal learn would warn that `positives` do not look like the pictures `model`'s prior was trained
// on; false where the prior keeps no familiarity record.
bool unfamiliar(const GoalClassifier& model, const std::vector<cv::Mat>& positives) {
  const std::optional<goals::FamiliarityCheck> check = model.familiarity(positives);
  return check && check->warns();
}

// Whether two atoms name the same goal up to their continuous parameters (near and offset: in either order).
bool same_atom(const worlds::Concept& x, const worlds::Concept& y) {
  if (x.family != y.family || x.zone != y.zone) return false;
  return (x.a == y.a && x.b == y.b) || (x.b >= 0 && x.a == y.b && x.b == y.a);
}

// Whether the summary's atoms are `truth`'s, in either order.
bool names_goal(const goals::HypothesisSummary& top, const std::vector<worlds::Concept>& truth) {
  if (truth.size() != (top.also_mean ? 2u : 1u)) return false;
  if (truth.size() == 1) return same_atom(top.mean, truth[0]);
  return (same_atom(top.mean, truth[0]) && same_atom(*top.also_mean, truth[1])) ||
         (same_atom(top.mean, truth[1]) && same_atom(*top.also_mean, truth[0]));
}

// The posterior's scores of t's queries from its first `shots` positives, with its explanation check and
// whether its top hypothesis names the goal; positives without any detected object are flagged and score alike.
Scored posterior_scores(const std::vector<SceneDetections>& support, const std::vector<SceneDetections>& query,
                        int shots, const goals::PosteriorScalars& scalars, const goals::GrammarOptions& grammar,
                        const EvalConcept& t) {
  Scored s;
  s.threshold = 0.0;
  s.scale = Scored::Scale::LogOdds;
  const std::vector<SceneDetections> positives(support.begin(), support.begin() + shots);
  std::optional<ConceptPosterior> fitted;
  try {
    fitted = ConceptPosterior::fit(positives, scalars, grammar);
  } catch (const Error&) {  // no object detected in any positive: goal learn refuses, which counts as flagged
    s.scores.assign(query.size(), 0.0);
    s.flagged = 1;
    s.named = t.goal.truth.empty() ? -1 : 0;
    return s;
  }
  const ConceptPosterior& p = *fitted;
  for (const SceneDetections& q : query) s.scores.push_back(p.log_odds(q));
  s.flagged = p.explanation().warns() ? 1 : 0;
  if (!t.goal.truth.empty()) s.named = names_goal(p.summary(1).front(), t.goal.truth) ? 1 : 0;
  return s;
}

// `method`'s scores of t's queries from its first `shots` positives (concept index c seeds scratch).
Scored score_method(const std::string& method, int shots, int c, const GoalEvalConfig& config, const Models& m,
                    const EvalConcept& t) {
  const std::vector<cv::Mat> positives(t.support.begin(), t.support.begin() + shots);
  Scored s;
  if (method.rfind("posterior", 0) == 0) {
    const bool exact = method == "posterior-exact";
    const goals::GrammarOptions grammar =
        method == "posterior-types" ? goals::GrammarOptions{false, false} : goals::GrammarOptions{};
    goals::PosteriorScalars scalars = m.posterior->posterior_scalars();
    if (!std::isnan(config.conjunction_log_prior)) scalars.conjunction_log_prior = config.conjunction_log_prior;
    s = posterior_scores(exact ? t.exact_support : t.detected_support, exact ? t.exact_query : t.detected_query, shots,
                         scalars, grammar, t);
    // Exact objects skip the pictures, so only the pictures' methods hear the familiarity check.
    if (!exact && unfamiliar(*m.posterior, positives)) s.flagged = 1;
    return s;
  }
  if (method == "flo") {
    s.scores = m.prior->adapted(positives, config.steps).log_odds(t.query);
    s.threshold = 0.0;
    s.scale = Scored::Scale::LogOdds;
    if (m.prior->metadata().contains("familiarity")) s.flagged = unfamiliar(*m.prior, positives) ? 1 : 0;
  } else if (method == "trunk-distance") {
    s.scores = nearest_positive_scores(m.pretrained->embeddings(positives), m.pretrained->embeddings(t.query));
    s.threshold = median(s.scores);
  } else if (method == "trunk-head") {
    s.scores =
        m.pretrained->head_fitted(positives, t.random_scenes, config.head_steps, config.head_lr).log_odds(t.query);
    s.threshold = 0.0;
    s.scale = Scored::Scale::LogOdds;
  } else if (method == "pixel") {
    s.scores = pixel_distance_scores(positives, t.query);
    s.threshold = median(s.scores);
  } else if (method == "embedding") {
    s.scores = embedding_distance_scores(*m.encoder, positives, t.query);
    s.threshold = median(s.scores);
  } else if (method == "scratch") {
    ScratchConfig sc;
    sc.seed = config.seed + static_cast<std::uint64_t>(c);
    s.scores = scratch_scores(positives, t.random_scenes, t.query, sc);
    s.scale = Scored::Scale::Probability;
  } else {  // oracle
    for (const worlds::TabletopScene& q : t.query_scenes) s.scores.push_back(t.goal.holds(q) ? 1.0 : 0.0);
    s.scale = Scored::Scale::Probability;
  }
  return s;
}

}  // namespace

namespace {

// `method`'s row of concept t, from its first `shots` positives.
GoalEvalRow scored_row(const std::string& method, const std::string& family, int shots, int c,
                       const GoalEvalConfig& config, const Models& models, const EvalConcept& t) {
  const Scored s = score_method(method, shots, c, config, models, t);
  if (config.on_scores) config.on_scores(method, shots, s.scores, t.labels);
  std::vector<double> hard_scores;
  std::vector<int> hard_only;
  for (std::size_t q = 0; q < s.scores.size(); ++q)
    if (t.hard_labels[q] >= 0) hard_scores.push_back(s.scores[q]), hard_only.push_back(t.hard_labels[q]);
  GoalEvalRow row{method,
                  family,
                  t.goal.spec,
                  shots,
                  c,
                  t.goal.cluster,
                  accuracy(s.scores, t.labels, s.threshold),
                  roc_auc(s.scores, t.labels),
                  roc_auc(hard_scores, hard_only),
                  s.flagged,
                  s.named,
                  {},
                  -1};
  if (s.scale != Scored::Scale::Ranking) {
    std::vector<double> p = s.scores;
    if (s.scale == Scored::Scale::LogOdds)
      for (double& v : p) v = logistic(v);
    row.calibration.add(p, t.labels);
    row.calibration_error = row.calibration.expected_calibration_error();
  }
  return row;
}

// The protocol on an image set's concepts of config.split, `episodes` draws each.
std::vector<GoalEvalRow> evaluate_image_set(const GoalEvalConfig& config, const Models& models, int max_shots) {
  const goals::ImageSet set = goals::read_image_set(config.image_set, image_px_of(models), nullptr);
  const worlds::TaskSetSplit split = worlds::parse_task_set_split(config.split, "", "split");
  const std::vector<std::size_t> concepts = set.of(split);
  if (concepts.empty()) throw Error(set.index, "concepts", "expected at least one concept of split " + config.split);
  goals::require_positives(set, concepts, max_shots);
  std::vector<const cv::Mat*> pool;
  for (std::size_t c : set.of(worlds::TaskSetSplit::Train))
    for (const auto* folder : {&set.concepts[c].positives, &set.concepts[c].negatives})
      for (const cv::Mat& m : *folder) pool.push_back(&m);
  if (pool.empty()) throw Error(set.index, "concepts", "expected a train concept (scratch and trunk-head's negatives)");
  std::vector<GoalEvalRow> rows;
  Progress progress("goal eval", static_cast<std::int64_t>(concepts.size()) * config.episodes, "episode");
  std::int64_t done = 0;
  for (std::size_t c : concepts)
    for (int e = 0; e < config.episodes; ++e) {
      const EvalConcept t = draw_image_concept(config, set, c, e, max_shots, pool);
      for (int shots : config.shots)
        for (const std::string& method : config.methods)
          rows.push_back(scored_row(method, set.concepts[c].name, shots, e, config, models, t));
      progress.update(++done, set.concepts[c].name);
    }
  progress.finish();
  return rows;
}

}  // namespace

std::vector<GoalEvalRow> evaluate_goals(const GoalEvalConfig& config) {
  config.validate();
  const Models models = load_models(config);
  const int max_shots = *std::max_element(config.shots.begin(), config.shots.end());
  if (!config.image_set.empty()) return evaluate_image_set(config, models, max_shots);
  std::vector<GoalEvalRow> rows;
  Progress progress("goal eval", static_cast<std::int64_t>(config.families.size()) * config.concepts, "concept");
  std::int64_t done = 0;
  for (const std::string& family_name : config.families) {
    for (int c = 0; c < config.concepts; ++c) {
      const EvalConcept t = draw_concept(config, family_name, c, max_shots, models);
      for (int shots : config.shots)
        for (const std::string& method : config.methods)
          rows.push_back(scored_row(method, family_name, shots, c, config, models, t));
      progress.update(++done, family_name);
    }
  }
  progress.finish();
  return rows;
}

}  // namespace intent::eval
