// The concept posterior: what it infers from hand-built and generated
// positives, how it treats object types, its numerics and its file form.

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/common/statistics.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/concept_posterior_fit.hpp"

namespace intent::goals {
namespace {

using worlds::ConceptFamily;

// Types: A a red cross, B a cyan ring, distractors a green star and a blue square.
constexpr int kA = 5 * 8 + 0, kB = 1 * 8 + 5, kStar = 7 * 8 + 1, kSquare = 2 * 8 + 2;

// A scene with B at (bx, by), A at B + (dx, dy), and one distractor.
worlds::TabletopScene pair_scene(double bx, double by, double dx, double dy, int distractor, double ox, double oy) {
  worlds::TabletopScene s;
  s.objects = {{kB, bx, by}, {kA, bx + dx, by + dy}, {distractor, ox, oy}};
  return s;
}

// Five positives of "A 17 px right of B", A within 2 px of the target.
std::vector<SceneDetections> offset_positives() {
  const double jitter[5][2] = {{0.5, -1.0}, {-1.5, 0.5}, {1.0, 1.5}, {-0.5, -1.5}, {0.8, 0.2}};
  const double where[5][2] = {{15, 20}, {30, 40}, {20, 48}, {12, 30}, {25, 15}};
  std::vector<SceneDetections> out;
  for (int k = 0; k < 5; ++k)
    out.push_back(exact_detections(pair_scene(where[k][0], where[k][1], 17 + jitter[k][0], jitter[k][1],
                                              k % 2 ? kStar : kSquare, 50, 10 + 8 * k)));
  return out;
}

TEST(ConceptPosterior, FindsAnOffsetFromFiveHandBuiltPositivesAndRejectsItsMirror) {
  const ConceptPosterior p = ConceptPosterior::fit(offset_positives(), PosteriorScalars{});
  const std::vector<HypothesisSummary> top = p.summary(3);
  ASSERT_FALSE(top.empty());
  EXPECT_EQ(top[0].mean.family, ConceptFamily::Offset) << top[0].text;
  EXPECT_GT(top[0].mass, 0.9) << top[0].text;
  // A < B in the table: the hypothesis may read "B at -c from A". Either way the displacement of A from B is +17, 0.
  const double sign = top[0].mean.a == kA ? 1.0 : -1.0;
  EXPECT_LT(std::hypot(sign * top[0].mean.dx - 17.0, sign * top[0].mean.dy), 1.0) << top[0].text;
  // The most probable single hypothesis agrees with the pooled one.
  const worlds::Concept& map = p.hypotheses().front().concept;
  EXPECT_LT(std::hypot(sign * map.dx - 17.0, sign * map.dy), 1.0) << map.spec();

  double lowest_positive = 1e300;
  for (const SceneDetections& d : offset_positives()) lowest_positive = std::min(lowest_positive, p.log_odds(d));
  // Fresh scenes: the mirrored and the turned offset, the right offset 6 px too long, and the right one.
  const double mirrored = p.log_odds(exact_detections(pair_scene(40, 30, -17, 0, kStar, 12, 12)));
  const double turned = p.log_odds(exact_detections(pair_scene(30, 20, 0, 17, kStar, 12, 50)));
  const double too_long = p.log_odds(exact_detections(pair_scene(15, 30, 23, 0, kStar, 50, 50)));
  const double right = p.log_odds(exact_detections(pair_scene(18, 35, 17.5, 0.5, kStar, 50, 12)));
  EXPECT_LT(mirrored, lowest_positive);
  EXPECT_LT(turned, lowest_positive);
  EXPECT_LT(too_long, lowest_positive);
  EXPECT_GT(right, std::max({mirrored, turned, too_long}) + 5.0);
}

TEST(ConceptPosterior, ConsistentPositivesConcentrateItAndABreakingPositiveRemovesAHypothesis) {
  const std::vector<SceneDetections> all = offset_positives();
  // The size principle: each further positive at the same offset narrows the target displacement.
  double previous_spread = 1e9, previous_mass = 0;
  for (std::size_t k = 2; k <= all.size(); ++k) {
    const ConceptPosterior p =
        ConceptPosterior::fit(std::vector<SceneDetections>(all.begin(), all.begin() + k), PosteriorScalars{});
    const HypothesisSummary top = p.summary(1).front();
    ASSERT_EQ(top.mean.family, ConceptFamily::Offset) << k << ": " << top.text;
    EXPECT_LE(top.spread_px, previous_spread + 1e-9) << k;
    EXPECT_GE(top.mass, previous_mass - 1e-9) << k;
    previous_spread = top.spread_px, previous_mass = top.mass;
  }
  // Two positives with the distractor star in both, 14 px from A: "A near the star" is a live hypothesis ...
  std::vector<SceneDetections> two;
  two.push_back(exact_detections(pair_scene(15, 20, 17, 0, kStar, 32, 34)));
  two.push_back(exact_detections(pair_scene(30, 40, 17, 0, kStar, 47, 26)));
  auto mass_with_star = [](const ConceptPosterior& p) {
    double m = 0;
    for (const Hypothesis& h : p.hypotheses())
      if (h.concept.family != ConceptFamily::Present && h.concept.family != ConceptFamily::Zone &&
          (h.concept.a == kStar || h.concept.b == kStar))
        m += std::exp(h.log_posterior);
    return m;
  };
  const double before = mass_with_star(ConceptPosterior::fit(two, PosteriorScalars{}));
  // ... until a positive without the star: every relation to it loses (nearly) all its mass.
  two.push_back(exact_detections(pair_scene(20, 30, 17, 0, kSquare, 50, 50)));
  const double after = mass_with_star(ConceptPosterior::fit(two, PosteriorScalars{}));
  EXPECT_GT(before, 1e-3);
  EXPECT_LT(after, 0.05 * before);
}

// Relabels every object type by `perm` (a permutation of the 64 types).
SceneDetections relabelled(const SceneDetections& scene, const std::vector<int>& perm) {
  SceneDetections out = scene;
  for (std::size_t i = 0; i < scene.size(); ++i)
    for (int t = 0; t < worlds::kTabletopTypes; ++t)
      out[i].type[static_cast<std::size_t>(perm[static_cast<std::size_t>(t)])] =
          scene[i].type[static_cast<std::size_t>(t)];
  return out;
}

TEST(ConceptPosterior, RelabellingObjectTypesLeavesEveryScoreUnchanged) {
  // Exchangeable in shapes and in colours: a type never seen in training is treated as any other. Generated
  // concepts of every family, scored before and after relabelling the 8 shapes and the 8 colours, each by a random
  // permutation, in positives and queries alike (what keeps the colour and shape descriptors whole).
  Rng rng(11);
  std::vector<int> shapes(worlds::kTabletopShapes), colours(worlds::kTabletopColours);
  std::iota(shapes.begin(), shapes.end(), 0);
  std::iota(colours.begin(), colours.end(), 0);
  rng.shuffle(shapes);
  rng.shuffle(colours);
  std::vector<int> perm;
  for (int t = 0; t < worlds::kTabletopTypes; ++t)
    perm.push_back(shapes[static_cast<std::size_t>(t / worlds::kTabletopColours)] * worlds::kTabletopColours +
                   colours[static_cast<std::size_t>(t % worlds::kTabletopColours)]);
  for (ConceptFamily f : worlds::kConceptFamilies) {
    const worlds::Concept c = worlds::sample_concept(f, worlds::ConceptSplit::Test, rng);
    std::vector<SceneDetections> positives, moved;
    for (int k = 0; k < 4; ++k) {
      positives.push_back(exact_detections(worlds::sample_positive(c, worlds::ConceptSplit::Test, rng)));
      moved.push_back(relabelled(positives.back(), perm));
    }
    const ConceptPosterior p = ConceptPosterior::fit(positives, PosteriorScalars{});
    const ConceptPosterior q = ConceptPosterior::fit(moved, PosteriorScalars{});
    for (int k = 0; k < 6; ++k) {
      const SceneDetections scene =
          exact_detections(k % 2 ? worlds::sample_positive(c, worlds::ConceptSplit::Test, rng)
                                 : worlds::sample_negative(c, worlds::ConceptSplit::Test, rng));
      EXPECT_NEAR(p.log_odds(scene), q.log_odds(relabelled(scene, perm)), 1e-9) << c.spec();
    }
  }
}

TEST(ConceptPosterior, OnTheGeneratorsOwnObjectsItSeparatesHardNegativesOfEveryFamily) {
  // The falsifier of the design: with a perfect detector and untuned scalars, held-out concepts from 5 positives.
  // 8 concepts per family, 10 positives against 10 hard negatives each; the mean hard-negative AUC over 8 concepts
  // must reach 0.95 (measured: near 1.00, offset 0.99 on 32 concepts), far above chance and above the 0.5 FLO's
  // learned head gets on near and offset hard negatives.
  for (ConceptFamily f : worlds::kConceptFamilies) {
    double auc = 0;
    for (int c = 0; c < 8; ++c) {
      Rng rng = Rng(3).split(static_cast<std::uint64_t>(f)).split(static_cast<std::uint64_t>(c));
      const worlds::Concept concept = worlds::sample_concept(f, worlds::ConceptSplit::Test, rng);
      std::vector<SceneDetections> positives;
      for (int k = 0; k < 5; ++k)
        positives.push_back(exact_detections(worlds::sample_positive(concept, worlds::ConceptSplit::Test, rng)));
      const ConceptPosterior p = ConceptPosterior::fit(positives, PosteriorScalars{});
      std::vector<double> scores;
      std::vector<int> labels;
      for (int q = 0; q < 20; ++q) {
        const bool positive = q < 10;
        scores.push_back(p.log_odds(
            exact_detections(positive ? worlds::sample_positive(concept, worlds::ConceptSplit::Test, rng)
                                      : worlds::sample_hard_negative(concept, worlds::ConceptSplit::Test, rng))));
        labels.push_back(positive);
      }
      auc += roc_auc(scores, labels) / 8;
    }
    EXPECT_GE(auc, 0.95) << worlds::to_string(f);
  }
}

TEST(ConceptPosterior, ScoresStayFiniteAndOrderedWhereProbabilitiesSaturate) {
  // Ten positives of a tight offset: log-odds of the right scene are far beyond float32's σ(z) = 1 (z > 17), yet
  // a scene 0.5 px closer to the target still scores higher, and a scene with nothing on it stays finite.
  std::vector<SceneDetections> positives = offset_positives();
  const std::vector<SceneDetections> more = offset_positives();
  positives.insert(positives.end(), more.begin(), more.end());
  PosteriorScalars s;
  s.scale = 5;
  const ConceptPosterior p = ConceptPosterior::fit(positives, s);
  const double at = p.log_odds(exact_detections(pair_scene(20, 30, 17.0, 0.0, kStar, 50, 50)));
  const double off = p.log_odds(exact_detections(pair_scene(20, 30, 19.0, 0.0, kStar, 50, 50)));
  const double further = p.log_odds(exact_detections(pair_scene(20, 30, 19.5, 0.0, kStar, 50, 50)));
  EXPECT_GT(at, 17.0);
  EXPECT_TRUE(std::isfinite(at));
  EXPECT_GT(at, off);
  EXPECT_GT(off, further);
  EXPECT_TRUE(std::isfinite(p.log_odds({})));
  EXPECT_LT(p.log_odds({}), further);
}

TEST(ConceptPosterior, ReloadsToIdenticalScoresAndRefusesABrokenTable) {
  const ConceptPosterior p = ConceptPosterior::fit(offset_positives(), PosteriorScalars{});
  const nlohmann::json saved = nlohmann::json::parse(p.to_json().dump());
  const ConceptPosterior q = ConceptPosterior::from_json(JsonField(saved, "m.pt", "posterior"));
  ASSERT_EQ(q.hypotheses().size(), p.hypotheses().size());
  for (const SceneDetections& d : offset_positives()) EXPECT_EQ(q.log_odds(d), p.log_odds(d));
  auto refused_at = [&](nlohmann::json broken) {
    try {
      ConceptPosterior::from_json(JsonField(broken, "m.pt", "posterior"));
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), "m.pt");
      return e.field();
    }
    return std::string("accepted");
  };
  nlohmann::json broken = saved;
  broken["hypotheses"][0]["concept"] = "offset(5,13,2,0,4)";  // an offset of 2 px: no such concept
  EXPECT_EQ(refused_at(broken), "posterior.hypotheses[0].concept");
  broken = saved;
  broken["hypotheses"][1]["log_posterior"] = 3.0;
  EXPECT_EQ(refused_at(broken), "posterior.hypotheses[1].log_posterior");
  broken = saved;
  broken["hypotheses"][0]["log_size"] = -1.0;  // not the size of its hypothesis
  EXPECT_EQ(refused_at(broken), "posterior.hypotheses[0].log_size");
  broken = saved;
  broken["scalars"]["noise"] = 0.9;
  EXPECT_EQ(refused_at(broken), "posterior.scalars.noise");
  broken = saved;
  broken["hypotheses"].erase(0);  // the rest no longer sums to 1
  EXPECT_EQ(refused_at(broken), "posterior.hypotheses");
}

// A detector's view of `scene`: centres off by up to ±1.5 px, types and zones blurred, weights 0.9, so that
// queries are not perfectly separable.
SceneDetections noisy_detections(const worlds::TabletopScene& scene, Rng& rng) {
  SceneDetections d = exact_detections(scene);
  for (Detection& x : d) {
    x.x += 3 * (rng.uniform() - 0.5), x.y += 3 * (rng.uniform() - 0.5), x.weight = 0.9;
    for (double& t : x.type) t = 0.7 * t + 0.3 / worlds::kTabletopTypes;
    for (double& z : x.zone) z = 0.8 * z + 0.2 / kDetectionZones;
  }
  return d;
}

// Noisy detections of `per_family` training concepts per family, `shots` positives each, 4 + 4 queries.
std::vector<PosteriorTask> noisy_training_tasks(int per_family, int shots) {
  std::vector<PosteriorTask> tasks;
  for (int i = 0; i < 4 * per_family; ++i) {
    Rng rng = Rng(9).split(static_cast<std::uint64_t>(i));
    const worlds::Concept c = worlds::sample_concept(worlds::kConceptFamilies[i % 4], worlds::ConceptSplit::Train, rng);
    PosteriorTask t;
    for (int k = 0; k < shots; ++k)
      t.support.push_back(noisy_detections(worlds::sample_positive(c, worlds::ConceptSplit::Train, rng), rng));
    for (int q = 0; q < 8; ++q) {
      t.query.push_back(noisy_detections(q < 4 ? worlds::sample_positive(c, worlds::ConceptSplit::Train, rng)
                                               : worlds::sample_negative(c, worlds::ConceptSplit::Train, rng),
                                         rng));
      t.labels.push_back(q < 4);
    }
    tasks.push_back(t);
  }
  return tasks;
}

TEST(PosteriorFit, MetaLearningTheScalarsLowersTheQueryCrossEntropyOfTrainingConcepts) {
  // From a deliberately poor start (noise 0.4, everything offset-averse): the fitted scalars must score the
  // queries better than the start and than a constant 0.5.
  const std::vector<PosteriorTask> tasks = noisy_training_tasks(4, 5);
  PosteriorScalars start;
  start.noise = 0.4;
  start.family_log_prior = {0, 0, 0, -8};
  PosteriorFitOptions options;
  options.rounds = 2;
  const PosteriorFitResult r = fit_posterior_scalars(tasks, start, options);
  EXPECT_LT(r.query_cross_entropy, r.start_cross_entropy - 0.01);
  EXPECT_LT(r.query_cross_entropy, 0.5 * std::log(2.0));
  EXPECT_FALSE(r.log.empty());
  // The result is what it claims: its own log-odds give its cross-entropy.
  const std::vector<std::vector<double>> z = query_log_odds(tasks, r.scalars, 1);
  double ce = 0, n = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t q = 0; q < z[i].size(); ++q, ++n)
      ce += tasks[i].labels[q] ? std::log1p(std::exp(-z[i][q])) : std::log1p(std::exp(z[i][q]));
  EXPECT_NEAR(ce / n, r.query_cross_entropy, 1e-9);
}

TEST(PosteriorFit, ATaskWhosePositivesShowNothingIsAnErrorOnEveryThread) {
  // The last task's positives have no detection: the posterior of that task throws on whichever thread
  // fits it, and the caller gets the error (not std::terminate), with one thread or two.
  std::vector<PosteriorTask> tasks = noisy_training_tasks(3, 5);
  tasks.back().support.assign(5, SceneDetections{});
  for (int threads : {1, 2}) {
    PosteriorFitOptions options;
    options.rounds = 1, options.threads = threads;
    try {
      fit_posterior_scalars(tasks, PosteriorScalars{}, options);
      ADD_FAILURE() << "a task with nothing detected was fitted, threads " << threads;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("no object was detected"), std::string::npos) << e.what();
    }
    EXPECT_THROW(query_log_odds(tasks, PosteriorScalars{}, threads), Error);
  }
}

TEST(PosteriorFit, TheSearchRunsToConvergenceFromEitherSideOfTheNoise) {
  // A search stopped by its round limit still moves (the shipped noise once fell one step a round until the
  // rounds ran out); run to convergence, starts on either side of the best noise meet at one cross-entropy.
  const std::vector<PosteriorTask> tasks = noisy_training_tasks(2, 5);
  PosteriorFitOptions options;
  options.rounds = 60;
#ifdef INTENT_SANITIZED_BUILD
  // Instrumented, each side takes ~150 s: the sanitizers look at the code paths, which one side covers.
  constexpr int kSides = 1;
#else
  constexpr int kSides = 2;
#endif
  double ce[2] = {0, 0};
  for (int side = 0; side < kSides; ++side) {
    PosteriorScalars start;
    start.noise = side == 0 ? 0.4 : 1e-3;
    const PosteriorFitResult r = fit_posterior_scalars(tasks, start, options);
    EXPECT_TRUE(r.converged) << "side " << side;
    EXPECT_LT(r.rounds, options.rounds);
    ce[side] = r.query_cross_entropy;
  }
  if (kSides == 2) {
    EXPECT_NEAR(ce[0], ce[1], 0.01);
  }
}

}  // namespace
}  // namespace intent::goals
