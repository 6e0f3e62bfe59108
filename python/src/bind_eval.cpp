// intent.eval_irl, eval_plan and goal_eval: the evaluation protocols, returning the rows and the summaries
// that `intent eval` writes.

#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/eval/goal_eval.hpp"
#include "intent/eval/goal_eval_summary.hpp"
#include "intent/eval/irl_eval.hpp"
#include "intent/eval/irl_eval_summary.hpp"
#include "intent/eval/plan_episodes.hpp"
#include "intent/eval/plan_eval.hpp"
#include "intent/planning/collision.hpp"
#include "intent/planning/ompl_planner.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"
#include "python/src/torch_bindings.hpp"

namespace intent::python {

namespace {

// [rows]: field(row) of each row, as a numpy column (the protocols' per-task rows for Python).
template <class Row, class Field>
py::array_t<double> column_of(const std::vector<Row>& rows, Field field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) v[static_cast<Eigen::Index>(i)] = field(rows[i]);
  return to_numpy(v);
}

// The family and grid size of the tasks: the prior's (or the pretrained model's), `size` overriding the size.
void tasks_of_models(eval::IrlEvalConfig& config, std::optional<int> size) {
  const std::string& model = !config.prior.empty() ? config.prior : config.pretrained;
  if (!model.empty()) {
    const eval::ModelTasks of = eval::model_tasks(model);
    config.family = of.family, config.grid = of.grid;
  }
  if (size) config.grid = *size;
}

// eval::summarize_irl_eval()'s tables as lists of dicts: "methods" ({method, shots, evd, success, obstacle_auc}, each
// metric {mean, ci, median}), "paired" ({baseline, shots, mean, lo, hi, median, mandril_better, tasks}) and
// "reference" (the method paired against).
py::dict summary_dict(const eval::IrlEvalSummary& summary) {
  const auto metric = [](const eval::MetricSummary& m) {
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
  out["methods"] = methods, out["paired"] = paired, out["reference"] = summary.reference;
  return out;
}

// The meta-test protocol (eval::evaluate_irl) as `intent eval irl` runs it: the family and grid
// size default to the models', the rows come back as columns (numpy arrays, methods as a list).
py::dict eval_irl(const std::string& prior, const std::string& pretrained, const std::string& setting,
                  const std::vector<int>& shots, std::optional<int> tasks, const std::vector<std::string>& methods,
                  const std::string& counts, std::optional<int> tuning_tasks, std::uint64_t seed,
                  std::optional<int> size, const std::string& demo_policy, double rationality, double slip,
                  const std::optional<std::string>& task_set) {
  eval::IrlEvalConfig config;
  config.prior = prior, config.pretrained = pretrained, config.setting = setting, config.shots = shots;
  config.methods = methods, config.seed = seed;
  if (tasks) config.tasks = *tasks;
  if (tuning_tasks) config.tuning_tasks = *tuning_tasks;
  config.counts = worlds::parse_counts(counts);
  config.demonstrator = irl::parse_expert_kind(demo_policy, "demo_policy");
  config.rationality = rationality, config.slip = slip;
  if (task_set) {
    if (size) throw Error("", "size", "a task set decides the size; leave size out");
    eval::adopt_task_set(config, *task_set, !tasks, !tuning_tasks);
  } else {
    tasks_of_models(config, size);
  }
  eval::IrlEvalReport report;
  {
    py::gil_scoped_release release;
    report = with_keywords({{"grid", "size"}}, [&] { return eval::evaluate_irl(config); });
  }
  const auto column = [&](auto field) { return column_of(report.rows, field); };
  using Row = eval::IrlEvalRow;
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
  out["summary"] = summary_dict(eval::summarize_irl_eval(config, report));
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
linear, tied-linear (a rival tuned per K), oracle-roles (a ceiling). counts: "fixed"
or "random". demo_policy: who demonstrates, "optimal" or "soft" (of rationality
beta: pi ~ exp(beta Q)); slip: of the tasks' worlds. tasks: 32 (None), or all
of a task set's test tasks. task_set: a task set's directory (Tasks.load):
its test tasks are evaluated, its validation tasks tune (tuning_tasks: 8, or
all of them), and it decides family and size (setting, counts and slip then
say nothing). Returns {"rows": {"method": list, "shots", "task", "evd",
"success", "obstacle_auc", "argmax", "sd_coverage", "sd_error_auc": numpy
arrays, one entry per method x K x task, in results.csv's order}, "tuning":
dict (the choices per method and K), "summary": {"methods": [per method and
K: evd, success, obstacle_auc, each {mean, ci (95% t), median}], "paired":
[per baseline and K: EVD(reference) - EVD(baseline) per task, mean, lo, hi
(95% bootstrap), median, mandril_better, tasks], "reference": mandril, else
mandril-map (empty: no pairs)} (summary.md's tables),
"family", "size"}. Releases the GIL.

Examples
--------
>>> out = intent.eval_irl(prior="data/priors/grid8.pt", methods=["mandril"], shots=[1], tasks=2, tuning_tasks=1)
>>> len(out["rows"]["evd"]), sorted(out)
(2, ['family', 'rows', 'size', 'summary', 'tuning']))doc";

// eval::summarize_goal_eval()'s tables as lists of dicts (the intervals {mean, lo, hi}).
py::dict goal_summary_dict(const eval::GoalEvalSummary& summary) {
  const auto interval = [](const eval::TypeInterval& v) {
    py::dict d;
    d["mean"] = v.mean, d["lo"] = v.lo, d["hi"] = v.hi;
    return d;
  };
  py::list cells, paired;
  for (const auto& c : summary.cells) {
    py::dict d;
    d["family"] = c.family, d["method"] = c.method, d["shots"] = c.shots, d["accuracy"] = interval(c.accuracy);
    d["roc_auc"] = interval(c.auc), d["roc_auc_hard"] = interval(c.auc_hard), d["median_roc_auc"] = c.median_auc;
    d["flagged"] = c.flagged, d["named"] = c.named, d["calibration_error"] = c.calibration_error;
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

// The goal-classifier protocol (eval::evaluate_goals) as `intent goal eval` runs it.
py::dict goal_eval(const std::string& prior, const std::string& posterior, const std::string& pretrained,
                   const std::string& autoencoder, const std::vector<std::string>& methods,
                   const std::vector<std::string>& families, const std::vector<int>& shots, int concepts,
                   const std::string& split, int query, int steps, int head_steps, double head_lr, std::uint64_t seed) {
  eval::GoalEvalConfig config;
  config.prior = prior, config.posterior = posterior, config.pretrained = pretrained, config.autoencoder = autoencoder;
  config.methods = methods, config.families = families, config.shots = shots, config.concepts = concepts;
  config.split = split, config.query = query, config.steps = steps, config.head_steps = head_steps;
  config.head_lr = head_lr, config.seed = seed;
  std::vector<eval::GoalEvalRow> report;
  {
    py::gil_scoped_release release;
    config.validate();
    report = eval::evaluate_goals(config);
  }
  using Row = eval::GoalEvalRow;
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
  rows["flagged"] = column([](const Row& r) { return r.flagged; });
  rows["named"] = column([](const Row& r) { return r.named; });
  rows["calibration_error"] = column([](const Row& r) { return r.calibration_error; });
  py::dict out;
  out["rows"] = rows;
  out["summary"] = goal_summary_dict(eval::summarize_goal_eval(config, report));
  return out;
}

// The planning protocol (eval::evaluate_plans) as `intent eval plan` runs it.
py::dict eval_plan(const std::string& prior, const std::string& setting, const std::string& counts, int tasks,
                   int shots, int walls, const std::vector<double>& risks, double prior_precision, int tuning_tasks,
                   std::uint64_t seed, const std::string& planner, double time, int iterations, bool refine,
                   const std::string& robot, std::optional<int> size) {
  eval::PlanEvalConfig config;
  eval::IrlEvalConfig& t = config.tasks;
  t.prior = prior, t.setting = setting, t.counts = worlds::parse_counts(counts), t.tasks = tasks;
  t.tuning_tasks = tuning_tasks, t.seed = seed;
  tasks_of_models(t, size);
  config.shots = shots, config.walls = walls, config.risks = risks, config.prior_precision = prior_precision;
  config.plan.planner = planning::parse_planner(planner), config.plan.time_s = time;
  config.plan.planner_iterations = iterations, config.plan.refine = refine;
  config.plan.robot = planning::Footprint::parse(robot);
  eval::PlanEvalReport report;
  {
    py::gil_scoped_release release;
    report = with_keywords({{"grid", "size"}, {"time_s", "time"}}, [&] { return eval::evaluate_plans(config); });
  }
  using Row = eval::PlanEvalRow;
  const auto column = [&](auto field) { return column_of(report.rows, field); };
  py::list failure, message;
  for (const Row& r : report.rows) failure.append(eval::describe(r.failure)), message.append(r.message);
  py::dict rows;
  rows["task"] = column([](const Row& r) { return r.task; });
  rows["truth"] = column([](const Row& r) { return r.truth; });
  rows["risk"] = column([](const Row& r) { return r.risk; });
  rows["solved"] = column([](const Row& r) { return r.solved; });
  rows["success"] = column([](const Row& r) { return r.success; });
  rows["feasible"] = column([](const Row& r) { return r.feasible; });
  rows["cost"] = column([](const Row& r) { return r.cost; });
  rows["unrefined_cost"] = column([](const Row& r) { return r.unrefined_cost; });
  rows["refine_iterations"] = column([](const Row& r) { return r.refine_iterations; });
  rows["refine_converged"] = column([](const Row& r) { return r.refine_converged; });
  rows["failure"] = failure, rows["message"] = message;
  py::list settings;
  for (const eval::PlanEvalSetting& st : report.settings) {
    py::dict d, outcomes;
    for (const auto& [f, n] : st.outcomes) outcomes[py::str(eval::describe(f))] = n;
    d["label"] = st.label, d["truth"] = st.truth, d["risk"] = st.risk, d["chosen"] = st.chosen;
    d["outcomes"] = outcomes, d["median_cost_ratio"] = st.median_cost_ratio;
    d["feasible_successes"] = st.feasible_successes;
    settings.append(d);
  }
  py::dict out;
  out["rows"] = rows, out["settings"] = settings, out["chosen_risk"] = report.chosen_risk;
  out["tuning"] = report.tuning, out["tasks"] = report.tasks, out["feasible_tasks"] = report.feasible_tasks;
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
touches no wall. A task is feasible when some start cell reaches the goal
through no obstacle cell and past the walls (no reward can succeed on the
others). Returns {"rows": {"task", "truth", "risk", "solved", "success",
"feasible", "cost", "unrefined_cost" (the planner's path before Ipopt),
"refine_iterations" (-1: not refined), "refine_converged": numpy arrays;
"failure", "message": lists; in results.csv's order}, "settings": [per setting: label, truth, risk, chosen,
outcomes {failure: tasks}, median_cost_ratio, feasible_successes],
"chosen_risk", "tuning": [(risk, successes)], "tasks", "feasible_tasks",
"family", "size"}. OMPL draws from one stream
per process, seeded by the process's first plan: a run reproduces a shipped
results.csv when it is the first planning of its process. Releases the GIL.

Examples
--------
>>> out = intent.eval_plan(prior="data/priors/grid8.pt", tasks=2, tuning_tasks=2, iterations=300)
>>> sorted(out["rows"])
['cost', 'failure', 'feasible', 'message', 'refine_converged', 'refine_iterations', 'risk', 'solved', 'success', 'task', 'truth', 'unrefined_cost'])doc";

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
"roc_auc_hard", "flagged", "named", "calibration_error": numpy arrays, in
results.csv's order (-1 where a method has no such number)}, "summary":
{"families", "cells": [per family (and "all"), method and K: accuracy,
roc_auc, roc_auc_hard as {mean, lo, hi} (95% over held-out types),
median_roc_auc, flagged, named, calibration_error (the query sets pooled;
NaN where a method has none)], "paired": [reference minus method, ROC-AUC,
per family and K]}} (summary.md's tables). Releases the GIL.

Examples
--------
>>> out = intent.goal_eval(posterior="data/goals/posterior.pt", methods=["posterior"], shots=[1], concepts=2,
...                       families=["near"])
>>> len(out["rows"]["roc_auc"]), sorted(out)
(2, ['rows', 'summary']))doc";

}  // namespace

// The evaluation protocols (intent_eval) as `intent eval irl`, `eval plan` and `goal eval` run them.
void bind_evaluation(py::module_& m) {
  m.def("eval_irl", &eval_irl, py::arg("prior") = "", py::arg("pretrained") = "", py::arg("setting") = "test-seen",
        py::arg("shots") = std::vector<int>{1, 2, 4, 8, 16}, py::arg("tasks") = py::none(),
        py::arg("methods") = std::vector<std::string>{"mandril", "scratch", "pretrain-all", "linear"},
        py::arg("counts") = "fixed", py::arg("tuning_tasks") = py::none(), py::arg("seed") = 1,
        py::arg("size") = py::none(), py::arg("demo_policy") = "optimal", py::arg("rationality") = 1.0,
        py::arg("slip") = 0.0, py::arg("task_set") = py::none(), kEvalIrlDoc);
  m.def("eval_plan", &eval_plan, py::arg("prior"), py::arg("setting") = "test-seen", py::arg("counts") = "fixed",
        py::arg("tasks") = 32, py::arg("shots") = 4, py::arg("walls") = 4, py::arg("risks") = std::vector<double>{0.0},
        py::arg("prior_precision") = 1.0, py::arg("tuning_tasks") = 8, py::arg("seed") = 1,
        py::arg("planner") = "bitstar", py::arg("time") = 1.0, py::arg("iterations") = 0, py::arg("refine") = true,
        py::arg("robot") = "disc:0.25", py::arg("size") = py::none(), kEvalPlanDoc);
  m.def("goal_eval", &goal_eval, py::arg("prior") = "", py::arg("posterior") = "", py::arg("pretrained") = "",
        py::arg("autoencoder") = "",
        py::arg("methods") =
            std::vector<std::string>{"flo", "trunk-distance", "trunk-head", "pixel", "embedding", "scratch", "oracle"},
        py::arg("families") = std::vector<std::string>{"present", "zone", "near", "offset"},
        py::arg("shots") = std::vector<int>{1, 5, 10}, py::arg("concepts") = 32, py::arg("split") = "test",
        py::arg("query") = 20, py::arg("steps") = -1, py::arg("head_steps") = 100, py::arg("head_lr") = 0.03,
        py::arg("seed") = 1, kGoalEvalDoc);
}

}  // namespace intent::python
