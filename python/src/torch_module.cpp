// intent._intent_torch: the learned models for Python — MandRIL reward priors
// and FLO goal classifiers. A module of its own, imported on first use, so that
// `import intent` does not load LibTorch (~0.7 s).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <c10/util/Exception.h>
#include <pybind11/stl.h>
#include <opencv2/imgproc.hpp>

#include "common/error.hpp"
#include "goals/eval_summary.hpp"
#include "goals/evaluate.hpp"
#include "goals/flo.hpp"
#include "goals/images.hpp"
#include "irl/mandril/eval_summary.hpp"
#include "irl/mandril/evaluate.hpp"
#include "irl/mandril/mandril.hpp"
#include "irl/mandril/plan_eval.hpp"
#include "planning/collision.hpp"
#include "planning/ompl_planner.hpp"
#include "planning/plan_episodes.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/grid_world.hpp"

namespace intent::python {
namespace {

using goals::GoalClassifier;
using irl::mandril::RewardPrior;

// Images as the model's input: a uint8 array [N, H, W, 3] (or one [H, W, 3]), RGB, or a list of paths.
std::vector<cv::Mat> model_images(const py::object& images, int px) {
  std::vector<cv::Mat> out;
  std::string notice;
  if (py::isinstance<py::array>(images)) {
    // uint8 as it is; floats in [0, 1] scaled by 255 (a silent cast would turn them into black images); else refused.
    py::array raw = images.cast<py::array>();
    const char kind = raw.dtype().kind();
    if (kind == 'f') {
      const auto f = raw.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      const double* v = f.data();
      for (py::ssize_t i = 0; i < f.size(); ++i)
        if (!(v[i] >= 0.0 && v[i] <= 1.0))
          throw Error("", "images", "expected floating-point pixels in [0, 1] (or uint8), got " + std::to_string(v[i]));
      py::array_t<std::uint8_t> scaled(std::vector<py::ssize_t>(f.shape(), f.shape() + f.ndim()));
      for (py::ssize_t i = 0; i < f.size(); ++i)
        scaled.mutable_data()[i] = static_cast<std::uint8_t>(std::lround(255.0 * v[i]));
      raw = scaled;
    } else if (raw.dtype().kind() != 'u' || raw.dtype().itemsize() != 1) {
      throw Error("", "images",
                  std::string("expected uint8 pixels (or floats in [0, 1]), got dtype kind '") + kind + "'");
    }
    const auto a = raw.cast<py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>>();
    if ((a.ndim() != 4 && a.ndim() != 3) || a.shape(a.ndim() - 1) != 3)
      throw Error("", "images", "expected a uint8 array of shape (N, H, W, 3) or (H, W, 3), RGB; got " + shape_text(a));
    const bool one = a.ndim() == 3;
    const int n = one ? 1 : static_cast<int>(a.shape(0));
    const int h = static_cast<int>(a.shape(one ? 0 : 1)), w = static_cast<int>(a.shape(one ? 1 : 2));
    if (h == 0 || w == 0) throw Error("", "images", "expected images of at least 1 x 1 pixels; got " + shape_text(a));
    for (int i = 0; i < n; ++i) {
      const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(a.data()) + static_cast<std::size_t>(i) * h * w * 3);
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      out.push_back(goals::to_model_input(bgr, px, "images[" + std::to_string(i) + "]", &notice));
    }
  } else {
    for (const py::handle path : images) out.push_back(goals::read_model_image(path.cast<std::string>(), px, &notice));
  }
  if (out.empty()) throw Error("", "images", "expected at least one image");
  return out;
}

// [N]: `score` of `images` (converted to the model's input) computed with the GIL released.
py::array_t<double> per_image(const goals::GoalClassifier& c, const py::object& images,
                              std::vector<double> (goals::GoalClassifier::*score)(const std::vector<cv::Mat>&) const) {
  const std::vector<cv::Mat> input = model_images(images, c.image_px());
  std::vector<double> v;
  {
    py::gil_scoped_release release;
    v = (c.*score)(input);
  }
  return to_numpy(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()))));
}

// A posterior model's 10 most probable groups of hypotheses as dicts; [] for a FLO model.
py::list hypotheses_of(const goals::GoalClassifier& c) {
  py::list out;
  if (const goals::ConceptPosterior* p = c.posterior())
    for (const goals::HypothesisSummary& h : p->summary(10)) {
      py::dict d;
      d["text"] = h.text;
      d["family"] = worlds::to_string(h.mean.family);
      d["concept"] = h.mean.spec();
      d["mass"] = h.mass;
      d["spread_px"] = h.spread_px;
      out.append(d);
    }
  return out;
}

// [rows]: field(row) of each row, as a numpy column (the protocols' per-task rows for Python).
template <class Row, class Field>
py::array_t<double> column_of(const std::vector<Row>& rows, Field field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) v[static_cast<Eigen::Index>(i)] = field(rows[i]);
  return to_numpy(v);
}

py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// The family and grid size of the tasks: the prior's (or the pretrained model's), `size` overriding the size.
void tasks_of_models(irl::mandril::EvalConfig& config, std::optional<int> size) {
  const std::string& model = !config.prior.empty() ? config.prior : config.pretrained;
  if (!model.empty()) {
    const irl::mandril::ModelTasks of = irl::mandril::model_tasks(model);
    config.family = of.family, config.grid = of.grid;
  }
  if (size) config.grid = *size;
}

// summarize()'s tables as lists of dicts: "methods" ({method, shots, evd, success, obstacle_auc}, each metric
// {mean, ci, median}) and "paired" ({baseline, shots, mean, lo, hi, median, mandril_better, tasks}).
py::dict summary_dict(const irl::mandril::EvalSummary& summary) {
  const auto metric = [](const irl::mandril::MetricSummary& m) {
    py::dict d;
    d["mean"] = m.mean, d["ci"] = m.ci, d["median"] = m.median;
    return d;
  };
  py::list methods, paired;
  for (const auto& c : summary.methods) {
    py::dict d;
    d["method"] = c.method, d["shots"] = c.shots, d["evd"] = metric(c.evd), d["success"] = metric(c.success);
    d["obstacle_auc"] = metric(c.obstacle_auc);
    methods.append(d);
  }
  for (const auto& p : summary.paired) {
    py::dict d;
    d["baseline"] = p.baseline, d["shots"] = p.shots, d["mean"] = p.mean, d["lo"] = p.lo, d["hi"] = p.hi;
    d["median"] = p.median, d["mandril_better"] = p.mandril_better, d["tasks"] = p.tasks;
    paired.append(d);
  }
  py::dict out;
  out["methods"] = methods, out["paired"] = paired;
  return out;
}

// The meta-test protocol (irl::mandril::evaluate_irl) as `intent eval irl` runs it: the family and grid
// size default to the models', the rows come back as columns (numpy arrays, methods as a list).
py::dict eval_irl(const std::string& prior, const std::string& pretrained, const std::string& setting,
                  const std::vector<int>& shots, int tasks, const std::vector<std::string>& methods,
                  const std::string& counts, int tuning_tasks, std::uint64_t seed, std::optional<int> size) {
  irl::mandril::EvalConfig config;
  config.prior = prior, config.pretrained = pretrained, config.setting = setting, config.shots = shots;
  config.tasks = tasks, config.methods = methods, config.tuning_tasks = tuning_tasks, config.seed = seed;
  config.counts = worlds::parse_counts(counts);
  tasks_of_models(config, size);
  irl::mandril::EvalReport report;
  {
    py::gil_scoped_release release;
    report = with_keywords({{"grid", "size"}}, [&] { return irl::mandril::evaluate_irl(config); });
  }
  const auto column = [&](auto field) { return column_of(report.rows, field); };
  using Row = irl::mandril::EvalRow;
  py::dict rows;
  py::list method;
  for (const Row& r : report.rows) method.append(r.method);
  rows["method"] = method;
  rows["shots"] = column([](const Row& r) { return r.shots; });
  rows["task"] = column([](const Row& r) { return r.task; });
  rows["evd"] = column([](const Row& r) { return r.evd; });
  rows["success"] = column([](const Row& r) { return r.success; });
  rows["obstacle_auc"] = column([](const Row& r) { return r.obstacle_auc; });
  rows["argmax"] = column([](const Row& r) { return r.argmax; });
  rows["sd_coverage"] = column([](const Row& r) { return r.sd_coverage; });
  rows["sd_error_auc"] = column([](const Row& r) { return r.sd_error_auc; });
  py::dict out;
  out["rows"] = rows;
  out["tuning"] = json_to_python(report.tuning);
  out["summary"] = summary_dict(irl::mandril::summarize(config, report));
  out["family"] = irl::mandril::to_string(config.family);
  out["size"] = config.grid;
  return out;
}

// eval_irl's docstring.
constexpr const char* kEvalIrlDoc = R"doc(
The MandRIL meta-test protocol of `intent eval irl`: for each held-out task of
`setting` (test-seen, test-unseen), K = `shots` demonstrations in A, each
method adapted (baselines and MandRIL's step count tuned per K on
`tuning_tasks` training-split tasks), scored in the rearranged B. The family
and size are the prior's (or the pretrained model's); `size` overrides the
size. methods: mandril, mandril-risk, mandril-map, scratch, pretrain-all,
linear, tied-linear, oracle-roles (the last two are ceilings). counts: "fixed"
or "random". Returns {"rows": {"method": list, "shots", "task", "evd",
"success", "obstacle_auc", "argmax", "sd_coverage", "sd_error_auc": numpy
arrays, one entry per method x K x task, in results.csv's order}, "tuning":
dict (the choices per method and K), "summary": {"methods": [per method and
K: evd, success, obstacle_auc, each {mean, ci (95% t), median}], "paired":
[per baseline and K: EVD(mandril) - EVD(baseline) per task, mean, lo, hi
(95% bootstrap), median, mandril_better, tasks]} (summary.md's tables),
"family", "size"}. Releases the GIL.

Examples
--------
>>> out = intent.eval_irl(prior="data/priors/grid8.pt", methods=["mandril"], shots=[1], tasks=2, tuning_tasks=1)
>>> len(out["rows"]["evd"]), sorted(out)
(2, ['family', 'rows', 'size', 'summary', 'tuning']))doc";

// goals::summarize()'s tables as lists of dicts (the intervals {mean, lo, hi}).
py::dict goal_summary_dict(const goals::GoalEvalSummary& summary) {
  const auto interval = [](const goals::TypeInterval& v) {
    py::dict d;
    d["mean"] = v.mean, d["lo"] = v.lo, d["hi"] = v.hi;
    return d;
  };
  py::list cells, paired;
  for (const auto& c : summary.cells) {
    py::dict d;
    d["family"] = c.family, d["method"] = c.method, d["shots"] = c.shots, d["accuracy"] = interval(c.accuracy);
    d["roc_auc"] = interval(c.auc), d["roc_auc_hard"] = interval(c.auc_hard), d["median_roc_auc"] = c.median_auc;
    cells.append(d);
  }
  for (const auto& p : summary.paired) {
    py::dict d;
    d["family"] = p.family, d["reference"] = p.reference, d["method"] = p.method, d["shots"] = p.shots;
    d["roc_auc_difference"] = interval(p.difference);
    paired.append(d);
  }
  py::dict out;
  out["families"] = summary.families, out["cells"] = cells, out["paired"] = paired;
  return out;
}

// The goal-classifier protocol (goals::evaluate_goals) as `intent goal eval` runs it.
py::dict goal_eval(const std::string& prior, const std::string& posterior, const std::string& pretrained,
                   const std::string& autoencoder, const std::vector<std::string>& methods,
                   const std::vector<std::string>& families, const std::vector<int>& shots, int concepts,
                   const std::string& split, int query, int steps, int head_steps, double head_lr, std::uint64_t seed) {
  goals::GoalEvalConfig config;
  config.prior = prior, config.posterior = posterior, config.pretrained = pretrained, config.autoencoder = autoencoder;
  config.methods = methods, config.families = families, config.shots = shots, config.concepts = concepts;
  config.split = split, config.query = query, config.steps = steps, config.head_steps = head_steps;
  config.head_lr = head_lr, config.seed = seed;
  std::vector<goals::GoalEvalRow> report;
  {
    py::gil_scoped_release release;
    config.validate();
    report = goals::evaluate_goals(config);
  }
  using Row = goals::GoalEvalRow;
  const auto column = [&](auto field) { return column_of(report, field); };
  py::list method, family, spec;
  for (const Row& r : report) method.append(r.method), family.append(r.family), spec.append(r.concept_spec);
  py::dict rows;
  rows["method"] = method, rows["family"] = family, rows["spec"] = spec;
  rows["shots"] = column([](const Row& r) { return r.shots; });
  rows["concept"] = column([](const Row& r) { return r.concept_index; });
  rows["held_out_type"] = column([](const Row& r) { return r.held_out_type; });
  rows["accuracy"] = column([](const Row& r) { return r.accuracy; });
  rows["roc_auc"] = column([](const Row& r) { return r.auc; });
  rows["roc_auc_hard"] = column([](const Row& r) { return r.auc_hard; });
  py::dict out;
  out["rows"] = rows;
  out["summary"] = goal_summary_dict(goals::summarize(config, report));
  return out;
}

// The planning protocol (irl::mandril::evaluate_plans) as `intent eval plan` runs it.
py::dict eval_plan(const std::string& prior, const std::string& setting, const std::string& counts, int tasks,
                   int shots, int walls, const std::vector<double>& risks, double prior_precision, int tuning_tasks,
                   std::uint64_t seed, const std::string& planner, double time, int iterations, bool refine,
                   const std::string& robot, std::optional<int> size) {
  irl::mandril::PlanEvalConfig config;
  irl::mandril::EvalConfig& t = config.tasks;
  t.prior = prior, t.setting = setting, t.counts = worlds::parse_counts(counts), t.tasks = tasks;
  t.tuning_tasks = tuning_tasks, t.seed = seed;
  tasks_of_models(t, size);
  config.shots = shots, config.walls = walls, config.risks = risks, config.prior_precision = prior_precision;
  config.plan.planner = planning::parse_planner(planner), config.plan.time_s = time;
  config.plan.planner_iterations = iterations, config.plan.refine = refine;
  config.plan.robot = planning::Footprint::parse(robot);
  irl::mandril::PlanEvalReport report;
  {
    py::gil_scoped_release release;
    report =
        with_keywords({{"grid", "size"}, {"time_s", "time"}}, [&] { return irl::mandril::evaluate_plans(config); });
  }
  using Row = irl::mandril::PlanEvalRow;
  const auto column = [&](auto field) { return column_of(report.rows, field); };
  py::list failure, message;
  for (const Row& r : report.rows) failure.append(planning::describe(r.failure)), message.append(r.message);
  py::dict rows;
  rows["task"] = column([](const Row& r) { return r.task; });
  rows["truth"] = column([](const Row& r) { return r.truth; });
  rows["risk"] = column([](const Row& r) { return r.risk; });
  rows["solved"] = column([](const Row& r) { return r.solved; });
  rows["success"] = column([](const Row& r) { return r.success; });
  rows["cost"] = column([](const Row& r) { return r.cost; });
  rows["failure"] = failure, rows["message"] = message;
  py::list settings;
  for (const irl::mandril::PlanEvalSetting& st : report.settings) {
    py::dict d, outcomes;
    for (const auto& [f, n] : st.outcomes) outcomes[py::str(planning::describe(f))] = n;
    d["label"] = st.label, d["truth"] = st.truth, d["risk"] = st.risk, d["chosen"] = st.chosen;
    d["outcomes"] = outcomes, d["median_cost_ratio"] = st.median_cost_ratio;
    settings.append(d);
  }
  py::dict out;
  out["rows"] = rows, out["settings"] = settings, out["chosen_risk"] = report.chosen_risk;
  out["tuning"] = report.tuning, out["tasks"] = report.tasks;
  out["family"] = irl::mandril::to_string(t.family), out["size"] = t.grid;
  return out;
}

constexpr const char* kEvalPlanDoc = R"doc(
The planning protocol of `intent eval plan`: the prior adapted to K = `shots`
demonstrations of each held-out task in A, its reward applied to the
rearranged B with `walls` walls, planned from the start cell farthest from
the true goal (OMPL `planner` for `time` s or `iterations`, then Ipopt when
`refine`) with the true reward first and then each risk level k of `risks`
(plans on r - k*sd, the Laplace posterior's sd); several risks: the one with
the most successes on `tuning_tasks` training-split tasks is chosen first.
Success: the path ends in the true goal cell through no obstacle cell and
touches no wall. Returns {"rows": {"task", "truth", "risk", "solved",
"success", "cost": numpy arrays; "failure", "message": lists; in
results.csv's order}, "settings": [per setting: label, truth, risk, chosen,
outcomes {failure: tasks}, median_cost_ratio], "chosen_risk", "tuning":
[(risk, successes)], "tasks", "family", "size"}. OMPL draws from one stream
per process, seeded by the process's first plan: a run reproduces a shipped
results.csv when it is the first planning of its process. Releases the GIL.

Examples
--------
>>> out = intent.eval_plan(prior="data/priors/grid8.pt", tasks=2, tuning_tasks=2, iterations=300)
>>> sorted(out["rows"])
['cost', 'failure', 'message', 'risk', 'solved', 'success', 'task', 'truth'])doc";

constexpr const char* kGoalEvalDoc = R"doc(
The goal-classifier protocol of `intent goal eval`: for `concepts` held-out
concepts of each family (split "test"; "train" for training concepts), each
method learns from K = `shots` positives and is scored on a balanced query set
(`query` positives, half as many hard and half random negatives). methods:
posterior (needs `posterior`), posterior-exact (its ceiling on the
generator's objects), flo (needs `prior`), trunk-distance, trunk-head (the
prior's pretrained net: `pretrained`, default prior + ".pretrained.pt"),
pixel, embedding (needs `autoencoder`), scratch, oracle; the first is the
reference of the paired differences. Returns {"rows": {"method", "family",
"spec": lists; "shots", "concept", "held_out_type", "accuracy", "roc_auc",
"roc_auc_hard": numpy arrays, in results.csv's order}, "summary":
{"families", "cells": [per family (and "all"), method and K: accuracy,
roc_auc, roc_auc_hard as {mean, lo, hi} (95% over held-out types),
median_roc_auc], "paired": [reference minus method, ROC-AUC, per family and
K]}} (summary.md's tables). Releases the GIL.

Examples
--------
>>> out = intent.goal_eval(posterior="data/goals/posterior.pt", methods=["posterior"], shots=[1], concepts=2,
...                       families=["near"])
>>> len(out["rows"]["roc_auc"]), sorted(out)
(2, ['rows', 'summary']))doc";

// Registers eval_irl on `m`.
void def_eval_irl(py::module_& m) {
  m.def("eval_irl", &eval_irl, py::arg("prior") = "", py::arg("pretrained") = "", py::arg("setting") = "test-seen",
        py::arg("shots") = std::vector<int>{1, 2, 4, 8, 16}, py::arg("tasks") = 32,
        py::arg("methods") = std::vector<std::string>{"mandril", "scratch", "pretrain-all", "linear"},
        py::arg("counts") = "fixed", py::arg("tuning_tasks") = 8, py::arg("seed") = 1, py::arg("size") = py::none(),
        kEvalIrlDoc);
}

// MandRIL reward priors and the eval irl protocol.
void bind_reward_priors(py::module_& m) {
  py::class_<RewardPrior>(m, "RewardPrior", R"doc(
A MandRIL reward prior (from `intent meta-train`), or a model adapted from one.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> prior = intent.RewardPrior.load("data/priors/grid8.pt")
>>> reward = prior.adapt(world, world.expert_demos(count=4)).reward(world)
>>> bool(reward.argmax() == world.true_reward().argmax())  # the goal, from 4 demonstrations
True)doc")
      .def_static("load", &RewardPrior::load, py::arg("path"), "Reads a prior or adapted model (.pt).")
      .def(
          "adapt",
          [](const RewardPrior& prior, const worlds::GridScene& world, const py::object& demo_input,
             std::optional<int> steps) {
            const auto demos = py::module_::import("intent._intent")
                                   .attr("Demos")
                                   .attr("coerce")(demo_input)
                                   .cast<worlds::Demonstrations>();
            irl::mandril::Adaptation adaptation;
            adaptation.steps = steps ? *steps : -1;
            py::gil_scoped_release release;
            return prior.adapted(world, demos, adaptation);
          },
          py::arg("world"), py::arg("demos"), py::arg("steps") = py::none(),
          "The prior adapted to `demos` (Demos, a path, or (states, actions) pairs) in `world` (World), `steps` "
          "gradient steps (default: the prior's "
          "own). Releases the GIL.")
      .def(
          "reward", [](const RewardPrior& p, const worlds::GridScene& world) { return to_numpy(p.reward(world)); },
          py::arg("world"), "[N*N]: the model's reward in `world`")
      .def(
          "save", [](const RewardPrior& p, const std::string& path) { p.save(path, nlohmann::json::object()); },
          py::arg("path"), "Writes the model (.pt), atomically.")
      .def_property_readonly("inner_steps", &RewardPrior::inner_steps,
                             "The adaptation steps chosen in meta-training (adapt's default)")
      .def_property_readonly(
          "metadata", [](const RewardPrior& p) { return json_to_python(p.metadata()); },
          "The model file's metadata (architecture, training command and settings) as a dict");

  def_eval_irl(m);
  m.def("eval_plan", &eval_plan, py::arg("prior"), py::arg("setting") = "test-seen", py::arg("counts") = "fixed",
        py::arg("tasks") = 32, py::arg("shots") = 4, py::arg("walls") = 4, py::arg("risks") = std::vector<double>{0.0},
        py::arg("prior_precision") = 1.0, py::arg("tuning_tasks") = 8, py::arg("seed") = 1,
        py::arg("planner") = "bitstar", py::arg("time") = 1.0, py::arg("iterations") = 0, py::arg("refine") = true,
        py::arg("robot") = "disc:0.25", py::arg("size") = py::none(), kEvalPlanDoc);
}

// FLO goal classifiers.
void bind_goal_classifiers(py::module_& m) {
  py::class_<GoalClassifier>(m, "GoalClassifier", R"doc(
A FLO goal classifier: a meta-learned prior (from `intent goal meta-train`), or
a classifier learned from a few images of success with GoalClassifier.learn.

Examples
--------
>>> import glob
>>> positives = sorted(glob.glob("data/goals/examples/near/positives/*.png"))
>>> goal = intent.GoalClassifier.learn("data/goals/posterior.pt", positives)
>>> goal.method, goal.score(positives[:2]).shape
('posterior', (2,))
>>> goal.hypotheses[0]["family"]
'near')doc")
      .def_static("load", &GoalClassifier::load, py::arg("path"), "Reads a prior or classifier (.pt).")
      .def_static(
          "learn",
          [](const py::object& prior, const py::object& images, std::optional<int> steps) {
            const GoalClassifier p = py::isinstance<py::str>(prior) ? GoalClassifier::load(prior.cast<std::string>())
                                                                    : prior.cast<GoalClassifier>();
            const std::vector<cv::Mat> positives = model_images(images, p.image_px());
            py::gil_scoped_release release;
            return p.adapted(positives, steps ? *steps : -1);
          },
          py::arg("prior"), py::arg("images"), py::arg("steps") = py::none(), R"doc(
A classifier of the concept shown by `images` (positives only): uint8 [N, H, W, 3]
RGB (floats in [0, 1] are scaled by 255; other dtypes are refused), or a list of
image paths. prior: a GoalClassifier or the path of one.
steps: adaptation steps (default: the prior's). Releases the GIL.)doc")
      .def(
          "score",
          [](const GoalClassifier& c, const py::object& images) {
            return per_image(c, images, &GoalClassifier::probabilities);
          },
          py::arg("images"), "[N]: p(success) of each image (uint8 [N, H, W, 3] RGB, or paths). Releases the GIL.")
      .def(
          "log_odds",
          [](const GoalClassifier& c, const py::object& images) {
            return per_image(c, images, &GoalClassifier::log_odds);
          },
          py::arg("images"),
          "[N]: the log-odds of success of each image, finite where p(success) rounds to 0 or 1. Releases the GIL.")
      .def_property_readonly("method", &GoalClassifier::method,
                             "\"flo\" (a meta-learned head adapted by gradient steps) or \"posterior\" (the concept "
                             "posterior over detected objects)")
      .def_property_readonly(
          "hypotheses", &hypotheses_of,
          "A posterior model's most probable goal hypotheses (at most 10, most probable first) as dicts: text, "
          "family, concept (its spec at the posterior mean), mass, spread_px; [] for other models")
      .def(
          "save", [](const GoalClassifier& c, const std::string& path) { c.save(path, nlohmann::json::object()); },
          py::arg("path"), "Writes the classifier (.pt), atomically.")
      .def_property_readonly("image_px", &GoalClassifier::image_px, "The side of the square input images, in px")
      .def_property_readonly(
          "metadata", [](const GoalClassifier& c) { return json_to_python(c.metadata()); },
          "The model file's metadata as a dict");
  m.def("goal_eval", &goal_eval, py::arg("prior") = "", py::arg("posterior") = "", py::arg("pretrained") = "",
        py::arg("autoencoder") = "",
        py::arg("methods") =
            std::vector<std::string>{"flo", "trunk-distance", "trunk-head", "pixel", "embedding", "scratch", "oracle"},
        py::arg("families") = std::vector<std::string>{"present", "zone", "near", "offset"},
        py::arg("shots") = std::vector<int>{1, 5, 10}, py::arg("concepts") = 32, py::arg("split") = "test",
        py::arg("query") = 20, py::arg("steps") = -1, py::arg("head_steps") = 100, py::arg("head_lr") = 0.03,
        py::arg("seed") = 1, kGoalEvalDoc);
}

}  // namespace
}  // namespace intent::python

PYBIND11_MODULE(_intent_torch, m) {
  using namespace intent;
  using namespace intent::python;
  m.doc() = "intent's learned models: MandRIL reward priors and FLO goal classifiers (LibTorch).";
  py::module_::import("intent._intent");  // World and Demos, and the IntentError translation
  // LibTorch's and OpenCV's own errors (an archive it cannot read, a tensor of
  // another shape, an image it cannot convert) reach Python as what they are
  // for a caller: bad input.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const c10::Error& e) {
      const std::string what = e.what_without_backtrace();
      throw Error("", "", "a model or tensor could not be used: " + what.substr(0, what.find('\n')));
    } catch (const cv::Exception& e) {
      throw Error("", "images", "OpenCV could not use an image: " + e.err);
    }
  });
  bind_reward_priors(m);
  bind_goal_classifiers(m);
}
