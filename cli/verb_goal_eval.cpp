// intent goal eval: the FLO meta-test protocol against the baselines.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/statistics.hpp"
#include "intent/eval/goal_eval.hpp"
#include "intent/eval/goal_eval_summary.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::cli {
namespace {

// "0.912 [0.880, 0.940]": the mean and its 95% CI over held-out object types.
std::string text(const eval::TypeInterval& v) {
  char out[64];
  std::snprintf(out, sizeof out, "%.3f [%.3f, %.3f]", v.mean, v.lo, v.hi);
  return out;
}

void write_rows(const std::vector<eval::GoalEvalRow>& rows, const std::string& dir) {
  std::ostringstream csv;
  csv << "method,family,shots,concept,spec,held_out_type,accuracy,roc_auc,roc_auc_hard,flagged,named,"
         "calibration_error\n";
  for (const auto& r : rows)
    csv << r.method << "," << r.family << "," << r.shots << "," << r.concept_index << ",\"" << r.concept_spec << "\","
        << r.held_out_type << "," << r.accuracy << "," << r.auc << "," << r.auc_hard << "," << r.flagged << ","
        << r.named << "," << r.calibration_error << "\n";
  write_file_atomic(dir + "/results.csv", csv.str());
}

void write_tables(const eval::GoalEvalConfig& config, const eval::GoalEvalSummary& summary, const std::string& dir) {
  std::ostringstream md;
  if (!config.image_set.empty())
    md << "# Goal classifier evaluation: the " << config.split << " concepts of the image set " << config.image_set
       << ", " << config.episodes << " episodes each\n\n"
       << "Accuracy and ROC-AUC on query sets of " << config.query
       << " positives and as many of the concept's negatives per episode, mean [95% CI] over episodes; the CIs "
          "resample concepts (the family column), and ROC-AUC hard equals ROC-AUC (an image set's negatives are "
          "not split into hard and random). ";
  else
    md << "# Goal classifier evaluation: " << config.split << " concepts, " << config.concepts << " per family\n\n"
       << "Accuracy, ROC-AUC and ROC-AUC against the hard negatives alone on balanced query sets (" << config.query
       << " positives, " << config.query / 2 << " hard and " << config.query - config.query / 2
       << " random negatives), mean [95% CI] over concepts; the CIs resample held-out object types (concepts about "
          "one type are not independent). ";
  md << "Scores are log-odds where a method has them (posterior, flo, trunk-head). "
        "posterior-exact is the posterior on the generator's own objects: a ceiling, not a method. Thresholds: "
        "posterior, flo, trunk-head and scratch at p = 0.5; trunk-distance, pixel and "
        "embedding at the median query score (told the set is balanced); `all` pools the families. flagged: the "
        "share of goals goal learn warns about (the posterior cannot explain its positives, or, from pictures, "
        "the positives do not look like the prior's training pictures: its familiarity record); named: "
        "the share whose top hypothesis names the goal's objects, family and zone (parameters aside); ECE: the "
        "expected calibration error of p(success) over the cell's query sets pooled (10 equal bins; – for "
        "the methods that only rank).\n\n"
     << "| family | method | K | accuracy | ROC-AUC | ROC-AUC hard | median ROC-AUC | flagged | named | ECE "
        "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto share = [](double v) {
    char out[16];
    std::snprintf(out, sizeof out, "%.3f", v);
    return std::isnan(v) ? std::string("–") : std::string(out);
  };
  for (const eval::GoalEvalCell& c : summary.cells)
    md << "| " << c.family << " | " << c.method << " | " << c.shots << " | " << text(c.accuracy) << " | " << text(c.auc)
       << " | " << text(c.auc_hard) << " | " << share(c.median_auc) << " | " << share(c.flagged) << " | "
       << share(c.named) << " | " << share(c.calibration_error) << " |\n";
  // Paired by concept: the same concepts and query sets for every method; the first method is the reference.
  if (!summary.paired.empty()) {
    const std::string& reference = config.methods.front();
    md << "\n## " << reference
       << " minus each method, ROC-AUC, paired by concept (mean [95% CI over held-out types])\n\n| family | K "
          "|";
    for (const std::string& m : config.methods)
      if (m != reference) md << " " << m << " |";
    md << "\n|---|---:|";
    for (std::size_t i = 1; i < config.methods.size(); ++i) md << "---:|";
    std::string row;  // paired holds the other methods of each (family, K) in turn
    for (std::size_t i = 0; i < summary.paired.size(); ++i) {
      const eval::GoalPairedAuc& p = summary.paired[i];
      if (i % (config.methods.size() - 1) == 0) md << "\n| " << p.family << " | " << p.shots << " |";
      md << " " << text(p.difference) << " |";
    }
    md << "\n";
  }
  write_file_atomic(dir + "/summary.md", md.str());
}

// accuracy.png: a panel per family, accuracy against K per method with its interval, two panels to a row.
void write_accuracy_chart(const eval::GoalEvalConfig& config, const eval::GoalEvalSummary& summary,
                          const std::string& dir) {
  std::vector<cv::Mat> panels;
  for (const std::string& f : summary.families) {
    std::vector<worlds::Series> series;
    for (const std::string& m : config.methods) {
      worlds::Series s{m, {}, {}, {}, {}};
      for (const eval::GoalEvalCell& c : summary.cells)
        if (c.family == f && c.method == m)
          s.x.push_back(c.shots), s.y.push_back(c.accuracy.mean), s.lo.push_back(c.accuracy.lo),
              s.hi.push_back(c.accuracy.hi);
      series.push_back(s);
    }
    panels.push_back(worlds::line_chart(series, "accuracy: " + f, "positives K", "accuracy", true, 560, 360));
  }
  std::vector<cv::Mat> rows_of_panels;
  for (std::size_t i = 0; i < panels.size(); i += 2) {
    cv::Mat row = panels[i];
    const cv::Mat right = i + 1 < panels.size() ? panels[i + 1] : cv::Mat(row.size(), row.type(), cv::Scalar::all(255));
    cv::hconcat(row, right, row);
    rows_of_panels.push_back(row);
  }
  cv::Mat sheet;
  cv::vconcat(rows_of_panels, sheet);
  worlds::write_png(dir + "/accuracy.png", sheet);
}

// calibration.png: a reliability diagram per K, pooled over the families ("all", or the one family):
// per method that predicts probabilities, each bin's success rate against its mean probability, beside
// the diagonal a calibrated classifier follows. Nothing is written when no method predicts probabilities.
void write_calibration_chart(const eval::GoalEvalConfig& config, const eval::GoalEvalSummary& summary,
                             const std::string& dir) {
  const std::string& pooled = summary.families.back();
  std::vector<cv::Mat> panels;
  for (int k : config.shots) {
    std::vector<worlds::Series> series{{"calibrated", {0.0, 1.0}, {0.0, 1.0}, {}, {}}};
    for (const eval::GoalEvalCell& c : summary.cells) {
      if (c.family != pooled || c.shots != k || c.calibration.total() == 0) continue;
      worlds::Series s{c.method, {}, {}, {}, {}};
      for (int b = 0; b < goals::CalibrationBins::kCalibrationBins; ++b)
        if (const int n = c.calibration.count[b]; n > 0)
          s.x.push_back(c.calibration.probability[b] / n), s.y.push_back(c.calibration.successes[b] / n);
      series.push_back(s);
    }
    if (series.size() == 1) return;
    panels.push_back(worlds::line_chart(series, "calibration: " + pooled + ", K = " + std::to_string(k),
                                        "predicted p(success)", "share of successes", false, 480, 400));
  }
  cv::Mat sheet;
  cv::hconcat(panels, sheet);
  worlds::write_png(dir + "/calibration.png", sheet);
}

// results.csv, summary.md, accuracy.png and calibration.png; the numbers are eval::summarize_goal_eval()'s.
void write_results(const eval::GoalEvalConfig& config, const std::vector<eval::GoalEvalRow>& rows,
                   const std::string& dir) {
  write_rows(rows, dir);
  const eval::GoalEvalSummary summary = eval::summarize_goal_eval(config, rows);
  write_tables(config, summary, dir);
  write_accuracy_chart(config, summary, dir);
  write_calibration_chart(config, summary, dir);
}

}  // namespace

void add_goal_eval(CLI::App& goal) {
  struct Args {
    eval::GoalEvalConfig config;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "eval",
      "FLO meta-test: for each held-out concept, K positives; each method scores a balanced query set.\n"
      "Writes results.csv, summary.md (accuracy, ROC-AUC and calibration per method, family and K, with 95% CIs),\n"
      "accuracy.png and calibration.png (reliability diagrams of the methods that predict probabilities).");
  verb->add_option("--prior", c.prior, "The FLO prior (goal meta-train), for flo");
  verb->add_option("--posterior", c.posterior,
                   "The posterior prior (goal posterior-prior), for posterior and posterior-exact");
  verb->add_option(
      "--pretrained", c.pretrained,
      "The prior's net before meta-training, for trunk-distance and trunk-head (default: PRIOR.pretrained.pt)");
  verb->add_option("--autoencoder", c.autoencoder, "The autoencoder (goal autoencoder), for embedding");
  verb->add_option("--concepts", c.concepts, "Held-out concepts per family")->capture_default_str();
  verb->add_option("--shots", c.shots, "Positive counts K")->delimiter(',')->capture_default_str();
  verb->add_option("--families", c.families,
                   "present, zone, near, offset (A a type); FAMILY-colour, FAMILY-shape (A any object of a colour\n"
                   "or shape, e.g. zone-colour); near-and-zone (near(A,B) and A in a zone); between (A between B and\n"
                   "C), left-of (A left of B at any distance), pair (two objects of type A near each other): outside\n"
                   "the posterior's grammar; noise (uniform-noise positives); blurred, recoloured (a goal's\n"
                   "positives Gaussian-blurred or with their colour channels permuted: pictures from elsewhere)")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option(
          "--methods", c.methods,
          "posterior (the concept posterior, needs --posterior); posterior-types (the same with types alone: no\n"
          "categories, no conjunctions); posterior-exact (the same on the generator's own\n"
          "objects: a ceiling); flo; trunk-distance (nearest positive in the pretrained net's embedding); trunk-head "
          "(the pretrained\n"
          "net's head fitted on the positives against random scenes); pixel; embedding; scratch; oracle")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--split", c.split, "Concept split: test (held-out) or train (a diagnostic: training concepts)")
      ->capture_default_str();
  verb->add_option("--head-steps", c.head_steps, "trunk-head: Adam steps")->capture_default_str();
  verb->add_option("--head-lr", c.head_lr, "trunk-head: Adam step size")->capture_default_str();
  verb->add_option("--query", c.query, "Query positives (and as many negatives) per concept")->capture_default_str();
  verb->add_option("--steps", c.steps, "FLO adaptation steps (default: as chosen in training)");
  verb->add_option("--seed", c.seed, "Seed of the concepts and their scenes")->capture_default_str();
  verb->add_option("--conjunction-prior", c.conjunction_log_prior,
                   "The posterior methods' log prior of a conjunction's second atom, in [-30, 0], instead of the\n"
                   "prior's (to choose it on training-split goals)");
  CLI::Option* image_set = verb->add_option(
      "--image-set", c.image_set,
      "Evaluate the concepts of --split in this image set (DIR/images.json) instead of generated goals:\n"
      "flo, trunk-distance, trunk-head, pixel and scratch; --split train, validation or test");
  for (const char* generated : {"--families", "--concepts", "--posterior", "--autoencoder", "--conjunction-prior"})
    image_set->excludes(verb->get_option(generated));
  verb->add_option("--episodes", c.episodes, "With --image-set: draws of K positives and a query per concept")
      ->capture_default_str()
      ->needs(image_set);
  verb->add_option("--out", args->out, "Output directory (created if missing)")->required();
  verb->callback([args, verb] {
    // The generated goals' methods are not an image set's: its own default, unless --methods says otherwise.
    if (!args->config.image_set.empty() && verb->count("--methods") == 0)
      args->config.methods = {"flo", "trunk-distance", "trunk-head", "pixel", "scratch"};
    args->config.validate();
    create_output_directory(args->out, "--out");
    write_results(args->config, eval::evaluate_goals(args->config), args->out);
  });
}

}  // namespace intent::cli
