// intent goal: goal classifiers (the concept posterior, FLO) — make a prior,
// learn a concept from a few positive images, score images, evaluate against
// baselines.

#include <cstdio>
#include <memory>
#include <sstream>

#include "cli/meta_options.hpp"
#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/distributed.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/logistic.hpp"
#include "intent/goals/baselines.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/images.hpp"
#include "intent/goals/posterior_prior.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/tabletop.hpp"

#include <opencv2/imgproc.hpp>

namespace intent::cli {
namespace {

// The images named on the command line or found in a directory, converted to
// the model's input with one notice per converted file.
std::vector<cv::Mat> read_images(const std::vector<std::string>& files, const std::string& dir, int px,
                                 const std::string& option, std::vector<std::string>* names = nullptr) {
  if (files.empty() == dir.empty()) throw Error("", option, "give image files or " + option + "-dir, one of the two");
  const std::vector<std::string> paths = dir.empty() ? files : goals::image_files(dir);
  std::vector<cv::Mat> images;
  for (const std::string& path : paths) {
    std::string notice;
    images.push_back(goals::read_model_image(path, px, &notice));
    if (!notice.empty()) std::fprintf(stderr, "intent: note: %s\n", notice.c_str());
  }
  if (names) *names = paths;
  return images;
}

// goal meta-train's options of the cells architecture: its read-out's losses, its head and its trunk.
void add_cells_options(CLI::App& verb, goals::FloConfig& c, std::string& head) {
  verb.add_option("--dense-weight", c.dense_weight,
                  "cells: weight of the read-out's supervised loss on the meta-training scenes (0: none)")
      ->capture_default_str();
  verb.add_option("--recolour-weight", c.recolour_weight,
                  "cells: weight of the read-out's shape, objectness and offset loss on recoloured copies of the\n"
                  "pretraining scenes (random channel mixing: shapes read alike in any colour; 0: none)")
      ->capture_default_str();
  verb.add_option("--recoloured-shapes-only", c.recoloured_shapes_only,
                  "cells: learn shapes from the recoloured copies alone (the palette's shape-colour pairs never\n"
                  "teach the shape read-out anything): true|false")
      ->capture_default_str();
  verb.add_option("--object-zone-weight", c.object_zone_weight,
                  "cells: weight of an extra zone loss over the cells objects own, in pretraining (0: none)")
      ->capture_default_str();
  verb.add_option("--head", head,
                  "cells: pooled (unary and all-pairs scores) or anchored (the pairs of the detection the adapted\n"
                  "unary scores pick; features centred on random scenes; per-step step sizes; a threshold\n"
                  "relative to the positives; the trunk is not meta-trained: needs --trunk or --pretrain-trunk)")
      ->check(CLI::IsMember({"pooled", "anchored"}))
      ->capture_default_str();
  verb.add_option("--trunk", c.trunk,
                  "cells: start from this cells goal model's trunk and read-out (goal meta-train or\n"
                  "posterior-prior) instead of pretraining one");
}

// goal meta-train's options of an image set: the set, the side its pictures become, its dihedral concepts.
void add_image_set_options(CLI::App& verb, goals::FloConfig& c) {
  CLI::Option* image_set = verb.add_option(
      "--image-set", c.image_set,
      "An image set (DIR/images.json: per concept a folder of positives/ and negatives/): meta-train on its\n"
      "train concepts, validate on its validation concepts (the convnet by default; no scenes, so no shifts\n"
      "or curriculum; --pretrain-trunk classifies the train concepts' positives)");
  for (const char* tabletop : {"--family", "--families", "--curriculum"})
    image_set->excludes(verb.get_option(tabletop));
  verb.add_option("--image-px", c.image_px, "With --image-set: the side images are converted to (16..512)")
      ->capture_default_str()
      ->needs(image_set);
  verb.add_flag("--dihedral-concepts", c.dihedral_concepts,
                "With --image-set: each train concept's quarter turns and mirror images are train concepts too\n"
                "(more concepts for a set of few; only where no transform of one is a held-out concept)")
      ->needs(image_set);
}

void add_meta_train(CLI::App& goal, const std::string& command_line) {
  struct Args {
    goals::FloConfig config;
    std::string family = "tabletop";
    std::string families = "present,zone,near,offset", curriculum = "none", architecture = "cells",
                head = "pooled";  // parsed below
    std::string out;
    bool resume = false;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "meta-train",
      "Meta-learn a goal-classifier prior (FLO: MAML with the inner loop on positives only). Each meta-iteration\n"
      "draws a batch of concepts, adapts to K positives and scores the adapted classifier on a balanced query set.\n"
      "Writes the prior, a checkpoint (OUT.ckpt; OUT.pretrain.ckpt during --pretrain-trunk) every few minutes\n"
      "and curves (OUT.curves.csv/png); --resume continues from the checkpoint. Warns when the query loss sits\n"
      "at ln 2 (the collapse to a constant 0.5).");
  verb->add_option("--architecture", args->architecture,
                   "cells (per-cell read-out, detections, a head over objects and pairs) or convnet (the reference\n"
                   "classifier: convolutions, soft-argmax keypoints, fully connected head)")
      ->check(CLI::IsMember({"cells", "convnet"}))
      ->capture_default_str();
  verb->add_option("--family", args->family, "Scene family")->check(CLI::IsMember({"tabletop"}))->capture_default_str();
  verb->add_option("--families", args->families, "Concept families, comma-separated")->capture_default_str();
  verb->add_option("--curriculum", args->curriculum, "none, or ladder (present first, then zone, near, offset)")
      ->capture_default_str();
  add_meta_learning_options(*verb, c, "concept", args->out, args->resume);
  verb->add_option("--shots", c.shots,
                   "K support positives per concept, comma-separated: the concepts take them in turn")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--query", c.query, "Query positives (and as many negatives) per concept")->capture_default_str();
  verb->add_option("--inner-lr", c.inner_lr,
                   "Inner step size (initial value when learned; 0: the architecture's, convnet 0.1, cells 10)")
      ->capture_default_str();
  verb->add_option("--learn-alpha", c.learn_alpha,
                   "Learn the step sizes (Meta-SGD; convnet one per entry, cells one per tensor): true|false")
      ->capture_default_str();
  verb->add_flag("--head-only", c.head_only, "convnet: adapt only the fully connected head (cells always do)");
  verb->add_option(
          "--augment", c.augment,
          "Brightness x[0.8, 1.2] and scene shifts of up to +-8 px that keep the objects on the table: true|false")
      ->capture_default_str();
  verb->add_flag("--coords", c.coords, "Append coordinate channels to the input");
  verb->add_flag("--pooled", c.pooled,
                 "convnet: the head reads each channel's mean activation beside the keypoints (what, not only where)");
  verb->add_option("--pretrain-trunk", c.pretrain_trunk,
                   "Iterations of supervised trunk pretraining first (what shapes, colours, zones are where)")
      ->capture_default_str();
  add_cells_options(*verb, c, args->head);
  verb->add_option("--channels", c.channels, "Filters per convolution")->capture_default_str();
  verb->add_option("--hidden", c.hidden, "Width of the fully connected layers")->capture_default_str();
  verb->add_option("--validation-concepts", c.validation_concepts,
                   "Validation tasks (tabletop concepts, or tasks of the image set's validation concepts in turn)")
      ->capture_default_str();
  add_image_set_options(*verb, c);
  verb->callback([args, command_line, verb] {
    check_output_path(args->out, "--out");
    if (!args->config.image_set.empty() && verb->count("--architecture") == 0) args->architecture = "convnet";
    args->config.families.clear();
    std::stringstream list(args->families);
    for (std::string f; std::getline(list, f, ',');) args->config.families.push_back(worlds::parse_family(f));
    args->config.curriculum = goals::parse_curriculum(args->curriculum);
    args->config.architecture = goals::parse_goal_architecture(args->architecture);
    args->config.head = goals::parse_cell_head(args->head);
    args->config.provenance = {{"command", command_line}};
    const goals::FloSummary s = goals::flo_meta_train(args->config, args->out, args->resume);
    std::printf(
        "{\"iterations\": %d, \"seconds\": %.1f, \"validation_auc\": %.4f, \"validation_accuracy\": %.4f, "
        "\"test_steps\": %d, \"collapse_warnings\": %d, \"ranks\": %d, \"communication_seconds\": %.3f}\n",
        s.iterations, s.seconds, s.validation_auc, s.validation_accuracy, s.test_steps, s.collapse_warnings,
        distributed::size(), distributed::communication_seconds());
  });
}

void add_posterior_prior(CLI::App& goal, const std::string& command_line) {
  struct Args {
    goals::PosteriorPriorConfig config;
    std::string trunk, out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "posterior-prior",
      "Make a concept-posterior prior: a cells net's trunk (whose detections the posterior reads) and the\n"
      "posterior's scalars (noise, softness, family priors, the log-odds' scale, threshold and bias) meta-learned on\n"
      "training concepts by the query cross-entropy. goal learn with it fits a posterior over readable hypotheses:\n"
      "present(A), zone(A, z), near(A, B, rho), offset(A, B, c, tau).");
  verb->add_option("--trunk", args->trunk, "A cells goal model (goal meta-train) whose trunk detects the objects")
      ->required();
  verb->add_option("--concepts", c.concepts, "Training concepts per family")->capture_default_str();
  verb->add_option("--shots", c.shots,
                   "K support positives, comma-separated: the concepts of a family take them in turn")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--query", c.query, "Query positives (and as many negatives, half hard) per concept")
      ->capture_default_str();
  verb->add_option("--rounds", c.fit.rounds,
                   "The most coordinate-search rounds (it stops sooner, converged, when a round moves nothing\n"
                   "and every step has been halved three times)")
      ->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the training concepts")->capture_default_str();
  verb->add_option("--threads", c.fit.threads, "Worker threads (0: all cores; results do not depend on it)")
      ->capture_default_str();
  verb->add_option("--out", args->out, "Output prior (LibTorch archive)")->required();
  verb->callback([args, command_line] {
    check_output_path(args->out, "--out");
    const goals::GoalClassifier trunk = goals::GoalClassifier::load(args->trunk);
    const goals::PosteriorPriorResult r = goals::make_posterior_prior(trunk, args->config);
    r.prior.save(args->out, {{"command", command_line}, {"trunk", args->trunk}});
    nlohmann::json out = r.prior.metadata().at("posterior");
    out["query_cross_entropy"] = r.fit.query_cross_entropy;
    out["start_cross_entropy"] = r.fit.start_cross_entropy;
    out["evaluations"] = r.fit.evaluations;
    out["rounds_run"] = r.fit.rounds;
    out["converged"] = r.fit.converged;
    std::printf("%s\n", out.dump().c_str());
  });
}

void add_learn(CLI::App& goal) {
  struct Args {
    std::string prior, dir, out;
    std::vector<std::string> positives;
    int steps = -1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = goal.add_subcommand(
      "learn",
      "Adapt a goal prior to a concept from a few images of success (positives only): a FLO prior by gradient\n"
      "steps, a posterior prior (goal posterior-prior) by fitting the concept posterior, whose most probable\n"
      "hypotheses it prints in words, with how many positives the top one explains. It warns (on stderr, exit 0)\n"
      "when a positive is not explained, when no object is confidently detected in one (noise, photographs,\n"
      "another renderer), when the positives look more like random scenes than any goal it can state, or\n"
      "when they do not look like the pictures the prior was trained on (its familiarity record).");
  verb->add_option("--prior", args->prior, "Goal prior (goal posterior-prior, or goal meta-train for FLO)")->required();
  verb->add_option("--positives", args->positives,
                   "Images of the goal reached (any size; converted to the model's input)");
  verb->add_option("--positives-dir", args->dir, "A directory of such images, instead");
  verb->add_option("--steps", args->steps, "Adaptation steps (default: as chosen on validation concepts in training)");
  verb->add_option("--out", args->out, "Output classifier (LibTorch archive)")->required();
  verb->callback([args] {
    check_output_path(args->out, "--out");
    const goals::GoalClassifier prior = goals::GoalClassifier::load(args->prior);
    std::vector<std::string> names;
    const std::vector<cv::Mat> images =
        read_images(args->positives, args->dir, prior.image_px(), "--positives", &names);
    // Whether the positives look like the prior's training images, judged by the prior's own trunk.
    const std::optional<goals::FamiliarityCheck> familiar = prior.familiarity(images);
    const goals::GoalClassifier model = prior.adapted(images, args->steps);
    nlohmann::json record{{"prior", args->prior}, {"positive_files", names}};
    if (familiar) record["support_familiarity"] = familiar->to_json();
    model.save(args->out, record);
    const std::vector<double> p = model.probabilities(images);
    double mean = 0;
    for (double v : p) mean += v / static_cast<double>(p.size());
    nlohmann::json out{{"method", model.method()},
                       {"positives", images.size()},
                       {"steps", model.metadata().at("adapted").at("steps").get<int>()},
                       {"mean_p_on_positives", mean}};
    // A calibrated FLO prior's map for this many positives (goal calibrate): what p above means.
    if (const nlohmann::json& adapted = model.metadata().at("adapted"); adapted.contains("calibration"))
      out["calibration"] = adapted.at("calibration");
    if (familiar) {
      out["familiarity"] = familiar->to_json();
      if (familiar->warns()) {
        std::string files;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (!familiar->familiar[k]) files += (files.empty() ? "" : ", ") + names[k];
        std::fprintf(stderr, "warning: %s%s; its goal is a guess%s\n", familiar->text().c_str(),
                     files.empty() ? "" : (" (" + files + ")").c_str(),
                     familiar->confidence < goals::kUnfamiliarConfidence ? "" : " for those");
      }
    }
    if (const goals::ConceptPosterior* posterior = model.posterior()) {
      // The hypotheses in words, most probable first: what the model believes the goal is.
      out["hypotheses"] = nlohmann::json::array();
      for (const goals::HypothesisSummary& h : posterior->summary(5)) out["hypotheses"].push_back(h.text);
      // What it cannot explain, with the files it means: a warning on stderr, the record in the model and here.
      const goals::Explanation& e = posterior->explanation();
      out["explanation"] = e.to_json();
      if (e.warns()) {
        std::string files;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (!e.explained[k] || !e.detected[k]) files += (files.empty() ? "" : ", ") + names[k];
        std::fprintf(stderr, "warning: the goal model %s (%s)\n", e.text().c_str(),
                     files.empty() ? "every positive" : files.c_str());
      }
    }
    std::printf("%s\n", out.dump(1).c_str());
  });
}

void add_score(CLI::App& goal) {
  struct Args {
    std::string model, dir;
    std::vector<std::string> images;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = goal.add_subcommand("score", "Success probability of each image under a goal classifier, as JSON.");
  verb->add_option("--model", args->model, "Goal classifier (goal learn) or prior")->required();
  verb->add_option("images", args->images, "Image files");
  verb->add_option("--images-dir", args->dir, "A directory of images, instead");
  verb->callback([args] {
    const goals::GoalClassifier model = goals::GoalClassifier::load(args->model);
    std::vector<std::string> names;
    const std::vector<cv::Mat> images = read_images(args->images, args->dir, model.image_px(), "--images", &names);
    const std::vector<double> z = model.log_odds(images);
    nlohmann::json out = new_document("intent.goal-scores", 1);
    out["model"] = args->model;
    // The model's own confidence that its positives show a goal it can state, and what it left unexplained.
    if (const goals::ConceptPosterior* posterior = model.posterior())
      out["explanation"] = posterior->explanation().to_json();
    // Whether goal learn found its positives like the prior's training images.
    if (model.metadata().contains("support_familiarity"))
      out["support_familiarity"] = model.metadata().at("support_familiarity");
    out["scores"] = nlohmann::json::array();
    // The log-odds beside p: p rounds to 1 long before the log-odds stop ranking.
    for (std::size_t i = 0; i < z.size(); ++i)
      out["scores"].push_back({{"image", names[i]}, {"p_success", logistic(z[i])}, {"log_odds", z[i]}});
    std::printf("%s\n", out.dump(1).c_str());
  });
}

void add_familiarity(CLI::App& goal) {
  struct Args {
    std::string prior, image_set, out;
    std::uint64_t seed = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = goal.add_subcommand(
      "familiarity",
      "Record in a goal prior how its training pictures look, the record goal learn checks positives against\n"
      "(goal meta-train writes it; this adds it to priors written before, such as a posterior prior). The\n"
      "parameters stay: the model digest is unchanged.");
  verb->add_option("--prior", args->prior, "Goal prior (goal meta-train or posterior-prior)")->required();
  verb->add_option("--image-set", args->image_set,
                   "The image set it was trained on (its train concepts' pictures); default: tabletop training scenes");
  verb->add_option("--seed", args->seed, "Seed of the pictures drawn")->capture_default_str();
  verb->add_option("--out", args->out, "Output prior (may be --prior itself)")->required();
  verb->callback([args] {
    check_output_path(args->out, "--out");
    const goals::GoalClassifier prior =
        goals::GoalClassifier::load(args->prior).with_familiarity(args->image_set, args->seed);
    prior.save(args->out,
               nlohmann::json{{"familiarity_source", args->image_set.empty() ? "tabletop" : args->image_set}});
    std::printf("{\"out\": \"%s\", \"reference_pictures\": %zu}\n", args->out.c_str(),
                prior.metadata().at("familiarity").at("trunk").at("reference").size());
  });
}

void add_autoencoder(CLI::App& goal) {
  struct Args {
    goals::AutoencoderConfig config;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "autoencoder",
      "Train the convolutional autoencoder of tabletop scenes whose latent space the embedding baseline uses.\n"
      "Writes the model, OUT.curves.png and OUT.recon.png (scenes above, reconstructions below).");
  verb->add_option("--iterations", c.iterations, "Adam steps")->capture_default_str();
  verb->add_option("--batch", c.batch, "Random training scenes per step")->capture_default_str();
  verb->add_option("--latent", c.latent, "Code width")->capture_default_str();
  verb->add_option("--lr", c.lr, "Adam step size")->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the initialisation and the scenes")->capture_default_str();
  verb->add_option("--threads", c.threads, "LibTorch threads")->capture_default_str();
  verb->add_option("--out", args->out, "Output model (LibTorch archive)")->required();
  verb->callback([args] {
    check_output_path(args->out, "--out");
    const goals::Autoencoder ae = goals::Autoencoder::train(args->config, args->out);
    Rng rng(args->config.seed ^ 0x5eeULL);
    std::vector<cv::Mat> scenes;
    for (int i = 0; i < 8; ++i)
      scenes.push_back(worlds::render_tabletop(worlds::sample_random_scene(worlds::ConceptSplit::Test, rng)));
    const std::vector<cv::Mat> recon = ae.reconstruct(scenes);
    cv::Mat top, bottom, sheet;
    cv::hconcat(scenes, top);
    cv::hconcat(recon, bottom);
    cv::vconcat(top, bottom, sheet);
    cv::resize(sheet, sheet, cv::Size(), 3, 3, cv::INTER_NEAREST);
    worlds::write_png(args->out + ".recon.png", sheet);
    std::printf("{\"iterations\": %d, \"final_mse\": %.6f}\n", args->config.iterations,
                ae.metadata().at("training").at("final_mse").get<double>());
  });
}

}  // namespace

void add_goal_verb(CLI::App& app, const std::string& command_line) {
  CLI::App* goal = app.add_subcommand(
      "goal",
      "Goal classifiers (the concept posterior, FLO): meta-train, posterior-prior, learn, score, familiarity,\n"
      "calibrate, eval, detect-eval");
  goal->require_subcommand(1);
  add_meta_train(*goal, command_line);
  add_posterior_prior(*goal, command_line);
  add_learn(*goal);
  add_score(*goal);
  add_familiarity(*goal);
  add_goal_calibrate(*goal);
  add_autoencoder(*goal);
  add_goal_eval(*goal);
  add_goal_detect_eval(*goal);
}

}  // namespace intent::cli
