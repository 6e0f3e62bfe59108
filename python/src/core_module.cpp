// intent._intent: the LibTorch-free core for Python — tabular MDPs, the
// soft-Bellman solver, the MaxEnt loss, its gradient and exact HVP, MaxEnt IRL
// (tabular, linear, mlp), worlds and planning. Every long call releases the GIL.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "common/error.hpp"
#include "common/rng.hpp"
#include "common/version.hpp"
#include "irl/experts.hpp"
#include "irl/feature_reward.hpp"
#include "irl/laplace.hpp"
#include "irl/maxent.hpp"
#include "irl/maxent_irl.hpp"
#include "irl/soft_bellman.hpp"
#include "planning/world_plan.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/grid_world.hpp"
#include "worlds/mdp_io.hpp"
#include "worlds/reward_io.hpp"
#include "worlds/world_io.hpp"

namespace intent::python {
namespace {

using worlds::Demonstrations;
using worlds::GridScene;
using worlds::TabularMdp;
using MdpPtr = std::shared_ptr<TabularMdp>;  // the MDP class holder: Solvers keep theirs alive

// ---- MDP ---------------------------------------------------------------

// The rows a·S + s of P from a dense [S, A, S] array (imitation's layout).
worlds::SparseRows rows_from_dense(const py::array_t<double, py::array::c_style | py::array::forcecast>& p) {
  if (p.ndim() != 3 || p.shape(0) != p.shape(2))
    throw Error("", "transitions", "expected a dense array of shape (S, A, S), got " + shape_text(p));
  const int S = static_cast<int>(p.shape(0)), A = static_cast<int>(p.shape(1));
  const auto P = p.unchecked<3>();
  worlds::SparseRowsBuilder builder(A * S, S);
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      for (int next = 0; next < S; ++next)
        if (P(s, a, next) != 0.0) builder.add(next, P(s, a, next));
      builder.end_row();
    }
  return builder.finish();
}

// The rows from a scipy.sparse matrix of shape (A·S, S), row a·S + s.
worlds::SparseRows rows_from_sparse(const py::object& m) {
  const py::object csr = m.attr("tocsr")();
  const auto shape = csr.attr("shape").cast<std::pair<long, long>>();
  if (shape.second <= 0 || shape.first % shape.second != 0)
    throw Error("", "transitions",
                "expected a sparse matrix of shape (A*S, S), row a*S + s, got (" + std::to_string(shape.first) + ", " +
                    std::to_string(shape.second) + ")");
  csr.attr("sort_indices")();
  const auto indptr = csr.attr("indptr").cast<py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>>();
  const auto indices = csr.attr("indices").cast<py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>>();
  const auto data = csr.attr("data").cast<Array>();
  const int rows = static_cast<int>(shape.first), S = static_cast<int>(shape.second);
  worlds::SparseRowsBuilder builder(rows, S, data.size());
  for (int r = 0; r < rows; ++r) {
    for (std::int64_t k = indptr.at(r); k < indptr.at(r + 1); ++k)
      builder.add(static_cast<int>(indices.at(k)), data.at(k));
    builder.end_row();
  }
  return builder.finish();
}

// The rows from entries [nnz, 4] of (s, a, s', p), as in an intent.mdp file's
// "transitions"; S and A are one more than the largest s and a (every (s, a)
// has entries, since each row sums to 1).
worlds::SparseRows rows_from_entries(const Array& entries) {
  if (entries.ndim() != 2 || entries.shape(1) != 4 || entries.shape(0) == 0)
    throw Error("", "transitions", "expected entries of shape (nnz, 4): s, a, s', p; got " + shape_text(entries));
  const auto e = entries.unchecked<2>();
  int S = 0, A = 0;
  for (py::ssize_t k = 0; k < e.shape(0); ++k) {
    for (int j : {0, 1, 2})
      if (!(e(k, j) >= 0 && e(k, j) < (1 << 30) && e(k, j) == static_cast<int>(e(k, j))))
        throw Error("", "transitions", "entry " + std::to_string(k) + ": s, a and s' must be integers >= 0");
    S = std::max({S, static_cast<int>(e(k, 0)) + 1, static_cast<int>(e(k, 2)) + 1});
    A = std::max(A, static_cast<int>(e(k, 1)) + 1);
  }
  std::vector<std::vector<std::pair<int, double>>> rows(static_cast<std::size_t>(A) * S);
  for (py::ssize_t k = 0; k < e.shape(0); ++k)
    rows[static_cast<std::size_t>(e(k, 1)) * S + static_cast<std::size_t>(e(k, 0))].push_back(
        {static_cast<int>(e(k, 2)), e(k, 3)});
  worlds::SparseRowsBuilder builder(A * S, S, e.shape(0));
  for (const auto& row : rows) {
    for (const auto& [next, p] : row) builder.add(next, p);
    builder.end_row();
  }
  return builder.finish();
}

MdpPtr make_mdp(const py::object& transitions, const Array& start, int horizon, double discount,
                const std::optional<Array>& features, const std::optional<Array>& reward) {
  auto mdp = std::make_shared<TabularMdp>();
  if (py::hasattr(transitions, "tocsr")) {
    mdp->transitions = rows_from_sparse(transitions);
  } else {
    const auto dense = transitions.cast<Array>();
    mdp->transitions = dense.ndim() == 2 ? rows_from_entries(dense) : rows_from_dense(dense);
  }
  mdp->n_states = mdp->transitions.n_cols;
  mdp->n_actions = mdp->transitions.n_rows / std::max(1, mdp->n_states);
  mdp->start = vector_view(start, mdp->n_states, "start");
  mdp->horizon = horizon;
  mdp->discount = discount;
  if (features) mdp->features = matrix_view(*features, mdp->n_states, -1, "features");
  if (reward) mdp->reward = vector_view(*reward, mdp->n_states, "reward");
  worlds::validate_mdp(*mdp, "MDP");
  return mdp;
}

py::array_t<double> dense_transitions(const TabularMdp& mdp) {
  const int S = mdp.n_states, A = mdp.n_actions;
  py::array_t<double> out({S, A, S});
  auto P = out.mutable_unchecked<3>();
  std::fill(out.mutable_data(), out.mutable_data() + out.size(), 0.0);
  const worlds::SparseRows& m = mdp.transitions;
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s)
      for (std::int64_t k = m.row_ptr[a * S + s]; k < m.row_ptr[a * S + s + 1]; ++k) P(s, a, m.col[k]) = m.value[k];
  return out;
}

// ---- Demonstrations ------------------------------------------------------

Demonstrations demos_from_pairs(const py::iterable& pairs) {
  Demonstrations demos;
  for (const py::handle item : pairs) {
    const auto pair = item.cast<std::pair<std::vector<int>, std::vector<int>>>();
    demos.trajectories.push_back({pair.first, pair.second});
  }
  if (demos.trajectories.empty()) throw Error("", "demos", "expected at least one trajectory");
  return demos;
}

// `demos` as Demos, the path of an intent.demos file, or (states, actions) pairs (Demos.coerce).
Demonstrations coerce_demos(const py::object& demos) {
  if (py::isinstance<Demonstrations>(demos)) return demos.cast<Demonstrations>();
  if (py::isinstance<py::str>(demos)) return worlds::read_demos(demos.cast<std::string>());
  return demos_from_pairs(demos);
}

// coerce_demos, checked against `mdp`.
Demonstrations to_demos(const py::object& demos, const TabularMdp& mdp, const std::string& what = "demos") {
  Demonstrations d = coerce_demos(demos);
  if (d.n_states == 0) d.n_states = mdp.n_states, d.n_actions = mdp.n_actions;
  worlds::check_demos_fit(d, mdp, what);
  return d;
}

// ---- Solver --------------------------------------------------------------

Eigen::Index reward_width(const TabularMdp& mdp, irl::RewardKind kind) {
  return kind == irl::RewardKind::State ? mdp.n_states : static_cast<Eigen::Index>(mdp.n_states) * mdp.n_actions;
}

// [B, n] from a [B, n] or [n] array (B = 1).
irl::BatchMatrix batch_of(const Array& a, Eigen::Index n, const std::string& what) {
  if (a.ndim() == 1) return vector_view(a, n, what).transpose();
  return matrix_view(a, -1, n, what);
}

class Solver {
 public:
  Solver(MdpPtr mdp, int batch, int threads, const std::string& reward)
      : mdp_(std::move(mdp)), solver_(*mdp_, options(batch, threads, irl::parse_reward_kind(reward))) {}

  void solve(const Array& rewards, const std::optional<Array>& start) {
    const irl::BatchMatrix r = batch_of(rewards, solver_.reward_size(), "rewards");
    if (r.rows() != solver_.batch())
      throw Error("", "rewards",
                  "expected " + std::to_string(solver_.batch()) + " rewards (the solver's batch), got " +
                      std::to_string(r.rows()));
    irl::BatchMatrix p0 = start ? batch_of(*start, mdp_->n_states, "start")
                                : irl::BatchMatrix(mdp_->start.transpose().replicate(solver_.batch(), 1));
    if (p0.rows() == 1 && solver_.batch() > 1) p0 = p0.replicate(solver_.batch(), 1).eval();
    py::gil_scoped_release release;
    solver_.solve(r, p0);
  }
  py::array_t<double> visitation() const { return to_numpy(RowMatrix(solver_.visitation())); }
  py::array_t<double> log_partition() const { return to_numpy(Eigen::VectorXd(solver_.start_value())); }
  py::array_t<double> values() const {
    const int B = solver_.batch(), T = solver_.horizon(), S = solver_.n_states();
    py::array_t<double> out({B, T + 1, S});
    auto v = out.mutable_unchecked<3>();
    for (int b = 0; b < B; ++b)
      for (int t = 0; t <= T; ++t)
        for (int s = 0; s < S; ++s) v(b, t, s) = solver_.value(b, t, s);
    return out;
  }
  py::array_t<double> policy(int b, int t) const {
    if (b < 0 || b >= solver_.batch() || t < 0 || t >= solver_.horizon())
      throw Error("", "policy", "batch item or step out of range");
    return to_numpy(RowMatrix(solver_.policy(b, t)));
  }
  py::array_t<double> hvp(const Array& tangents) {
    const irl::BatchMatrix v = batch_of(tangents, solver_.reward_size(), "tangents");
    irl::BatchMatrix out;
    {
      py::gil_scoped_release release;
      solver_.hvp(v, &out);
    }
    return to_numpy(RowMatrix(std::move(out)));
  }
  int batch() const { return solver_.batch(); }

 private:
  static irl::SolverOptions options(int batch, int threads, irl::RewardKind reward) {
    if (batch < 1) throw Error("", "batch", "expected an integer >= 1");
    if (threads < 1) throw Error("", "threads", "expected an integer >= 1");
    irl::SolverOptions o;
    o.batch = batch;
    o.threads = threads;
    o.reward = reward;
    return o;
  }
  MdpPtr mdp_;
  irl::SoftBellmanSolver solver_;
};

// The MaxEnt objective of one demonstration set, replicated over a batch of B rewards of one kind.
struct BatchedObjective {
  BatchedObjective(const TabularMdp& mdp, const py::object& demos, Eigen::Index batch, irl::RewardKind kind)
      : objective(
            mdp,
            std::vector<irl::DemoStatistics>(batch, irl::demo_statistics(mdp, to_demos(demos, mdp), kind, "demos")),
            options(kind)) {}
  static irl::SolverOptions options(irl::RewardKind kind) {
    irl::SolverOptions o;
    o.reward = kind;
    return o;
  }
  irl::MaxEntObjective objective;
};

py::tuple maxent_loss(const MdpPtr& mdp, const py::object& demos, const Array& rewards, const std::string& reward) {
  const irl::RewardKind kind = irl::parse_reward_kind(reward);
  const irl::BatchMatrix r = batch_of(rewards, reward_width(*mdp, kind), "rewards");
  BatchedObjective f(*mdp, demos, r.rows(), kind);
  Eigen::VectorXd loss;
  irl::BatchMatrix gradient;
  {
    py::gil_scoped_release release;
    f.objective.evaluate(r, &loss, &gradient);
  }
  if (rewards.ndim() == 1) return py::make_tuple(loss[0], to_numpy(Eigen::VectorXd(gradient.row(0).transpose())));
  return py::make_tuple(to_numpy(std::move(loss)), to_numpy(RowMatrix(std::move(gradient))));
}

py::array_t<double> maxent_hvp(const MdpPtr& mdp, const py::object& demos, const Array& rewards, const Array& tangents,
                               const std::string& reward) {
  const irl::RewardKind kind = irl::parse_reward_kind(reward);
  const irl::BatchMatrix r = batch_of(rewards, reward_width(*mdp, kind), "rewards");
  const irl::BatchMatrix v = batch_of(tangents, reward_width(*mdp, kind), "tangents");
  if (v.rows() != r.rows()) throw Error("", "tangents", "expected one tangent per reward");
  BatchedObjective f(*mdp, demos, r.rows(), kind);
  irl::BatchMatrix out;
  {
    py::gil_scoped_release release;
    f.objective.evaluate(r, nullptr, nullptr);
    f.objective.hvp(v, &out);
  }
  if (rewards.ndim() == 1) return to_numpy(Eigen::VectorXd(out.row(0).transpose()));
  return to_numpy(RowMatrix(std::move(out)));
}

// ---- MaxEnt IRL --------------------------------------------------------

irl::IrlOptions irl_options(const std::string& model, double l2, const std::string& reward) {
  irl::IrlOptions options;
  options.model = irl::parse_reward_model(model, "model");
  options.l2 = l2;
  options.reward = irl::parse_reward_kind(reward);
  return options;
}

irl::IrlResult maxent_irl(const MdpPtr& mdp, const py::object& demos, const std::string& model, double l2, int steps,
                          std::vector<int> hidden, std::uint64_t seed, const py::object& validation, int patience,
                          int threads, const std::string& reward) {
  irl::IrlOptions options = irl_options(model, l2, reward);
  options.max_iterations = steps, options.hidden = std::move(hidden), options.seed = seed;
  options.patience = patience, options.threads = threads;
  if (threads < 1) throw Error("", "threads", "expected an integer >= 1");
  const Demonstrations d = to_demos(demos, *mdp);
  std::optional<Demonstrations> held_out;
  if (!validation.is_none()) held_out = to_demos(validation, *mdp, "validation");
  py::gil_scoped_release release;
  return with_keywords({{"max_iterations", "steps"}}, [&] {
    return irl::maxent_irl(*mdp, d, options, "demos", held_out ? &*held_out : nullptr, "validation");
  });
}

py::array_t<double> reward_sd(const MdpPtr& mdp, const py::object& demos, const Array& reward, const std::string& model,
                              double l2, double prior_precision) {
  const irl::IrlOptions options = irl_options(model, l2, "state");
  const Demonstrations d = to_demos(demos, *mdp);
  const Eigen::VectorXd r = vector_view(reward, mdp->n_states, "reward");
  py::gil_scoped_release release;
  return to_numpy(irl::maxent_reward_sd(*mdp, d, r, options, prior_precision, "demos"));
}

// ---- Planning ----------------------------------------------------------

struct Plan {
  py::array_t<double> waypoints;  // [N, 3]: x, y (cells), theta
  double cost;
  bool solved;
  std::string message, planner;
};

Plan plan(const GridScene& world, const Array& reward, const std::string& planner, double time, bool refine,
          const std::optional<std::pair<double, double>>& start, const std::optional<std::pair<double, double>>& goal,
          std::uint64_t seed, const std::string& robot, int iterations, double tolerance) {
  planning::WorldPlanOptions options;
  options.planner = planning::parse_planner(planner, "planner");
  options.time_s = time, options.refine = refine, options.seed = seed, options.planner_iterations = iterations;
  options.goal_tolerance = tolerance;
  options.robot = planning::Footprint::parse(robot, "robot");
  if (start) options.start = Eigen::Vector2d(start->first, start->second);
  if (goal) options.goal = Eigen::Vector2d(goal->first, goal->second);
  const Eigen::VectorXd r = vector_view(reward, world.cells(), "reward");
  planning::WorldPlan result;
  {
    py::gil_scoped_release release;
    result = with_keywords({{"time_s", "time"}}, [&] { return planning::plan_in_world(world, r, options); });
  }
  RowMatrix points(static_cast<Eigen::Index>(result.path().size()), 3);
  for (std::size_t i = 0; i < result.path().size(); ++i)
    points.row(static_cast<Eigen::Index>(i)) << result.path()[i].x, result.path()[i].y, result.path()[i].theta;
  return {to_numpy(std::move(points)), result.cost(), result.plan.solved(), result.plan.message(),
          planning::to_string(result.plan.planner)};
}

// IntentError: every intent::Error, with its parts.
void bind_errors(py::module_& m) {
  // Bad input raises ValueError with the message the CLI prints after
  // "intent: error: " (the field a keyword, not a flag), and its parts.
  static py::exception<Error> error(m, "IntentError", PyExc_ValueError);
  error.doc() = R"doc(Bad input: a ValueError whose str() is the CLI's message; .file (empty for an
argument), .field (the keyword, or the field of the file; may be empty) and .message (what was found and
expected) are its parts.

Examples
--------
>>> import numpy as np
>>> try:
...     intent.MDP(np.zeros((2, 1, 2)), start=[1, 0], horizon=3)  # rows that sum to 0
... except intent.IntentError as e:
...     print(e.field)
transitions)doc";
  for (const char* part : {"file", "field", "message"}) error.attr(part) = "";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object instance = py::handle(error.ptr())(e.what());
      instance.attr("file") = e.file();
      instance.attr("field") = e.field();
      instance.attr("message") = e.message();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
}

// MDP and Demos.
void bind_mdps(py::module_& m) {
  py::class_<TabularMdp, MdpPtr>(m, "MDP", R"doc(
A finite-horizon, discounted tabular MDP: MDP(transitions, start, horizon, discount=1.0,
features=None, reward=None).

Parameters
----------
transitions
    A dense array [S, A, S] with P[s, a, s'] (the layout of imitation's tabular models); sparse
    rows, an array [nnz, 4] of (s, a, s', p) entries as in an intent.mdp file; or a scipy.sparse
    matrix of shape (A*S, S) whose row a*S + s holds P(. | s, a). Every (s, a) must sum to 1.
start
    [S], the start distribution.
horizon
    T >= 1 steps.
discount
    In [0, 1] (0: a myopic expert).
features
    [S, F] per-state features (for linear and mlp rewards), or None.
reward
    [S], a known true reward, or None.

Raises
------
IntentError
    A ValueError naming the field when the MDP is inconsistent.

Examples
--------
>>> import numpy as np
>>> P = np.zeros((3, 2, 3))  # a corridor: action 0 left, action 1 right
>>> for s in range(3):
...     P[s, 0, max(s - 1, 0)] = P[s, 1, min(s + 1, 2)] = 1.0
>>> mdp = intent.MDP(P, start=np.full(3, 1 / 3), horizon=4, discount=0.9)
>>> mdp
<intent.MDP S=3 A=2 T=4>)doc")
      .def(py::init(&make_mdp), py::arg("transitions"), py::arg("start"), py::arg("horizon"), py::arg("discount") = 1.0,
           py::arg("features") = py::none(), py::arg("reward") = py::none())
      .def_static(
          "load", [](const std::string& path) { return MdpPtr(std::make_shared<TabularMdp>(worlds::read_mdp(path))); },
          py::arg("path"), "Reads an intent.mdp file; ValueError naming the file and field when it is malformed.")
      .def(
          "save", [](const TabularMdp& mdp, const std::string& path) { worlds::write_mdp(path, mdp); }, py::arg("path"),
          "Writes the MDP as an intent.mdp file (atomically: temporary name, then rename).")
      .def_readonly("n_states", &TabularMdp::n_states, "S")
      .def_readonly("n_actions", &TabularMdp::n_actions, "A")
      .def_readonly("horizon", &TabularMdp::horizon, "T")
      .def_readonly("discount", &TabularMdp::discount, "gamma")
      .def_property_readonly(
          "start", [](const TabularMdp& mdp) { return to_numpy(Eigen::VectorXd(mdp.start)); }, "[S] start distribution")
      .def_property_readonly(
          "features", [](const TabularMdp& mdp) { return to_numpy(RowMatrix(mdp.features)); },
          "[S, F] per-state features (F = 0 when there are none)")
      .def_property_readonly(
          "reward",
          [](const TabularMdp& mdp) -> py::object {
            if (mdp.reward.size() == 0) return py::none();
            return to_numpy(Eigen::VectorXd(mdp.reward));
          },
          "[S] the true reward when the MDP carries one, else None")
      .def("dense_transitions", &dense_transitions, "P as a dense array [S, A, S] (S*A*S doubles: small MDPs only)")
      .def("__repr__", [](const TabularMdp& mdp) {
        return "<intent.MDP S=" + std::to_string(mdp.n_states) + " A=" + std::to_string(mdp.n_actions) +
               " T=" + std::to_string(mdp.horizon) + ">";
      });

  py::class_<Demonstrations>(m, "Demos", R"doc(
Demonstrations: trajectories of states and actions.

Demos(trajectories): trajectories as a list of (states, actions) pairs of integer
sequences; a trajectory of L states has L or L - 1 actions.

Examples
--------
>>> demos = intent.Demos([([0, 1, 2, 2], [1, 1, 1, 1]), ([1, 2, 2, 2], [1, 1, 1, 1])])
>>> len(demos)
2)doc")
      .def(py::init([](const py::iterable& pairs) { return demos_from_pairs(pairs); }), py::arg("trajectories"))
      .def_static("load", &worlds::read_demos, py::arg("path"), "Reads an intent.demos file.")
      .def_static("coerce", &coerce_demos, py::arg("demos"),
                  "Demos from a Demos, the path of an intent.demos file, or (states, actions) pairs.")
      .def(
          "save", [](const Demonstrations& d, const std::string& path) { worlds::write_demos(path, d); },
          py::arg("path"), "Writes an intent.demos file (atomically).")
      .def(
          "__len__", [](const Demonstrations& d) { return d.trajectories.size(); }, "The number of trajectories")
      .def_property_readonly(
          "trajectories",
          [](const Demonstrations& d) {
            py::list out;
            for (const auto& t : d.trajectories)
              out.append(py::make_tuple(py::array(py::cast(t.states)), py::array(py::cast(t.actions))));
            return out;
          },
          "The trajectories as (states, actions) pairs of int arrays");
}

// The soft-Bellman solver and the MaxEnt loss.
void bind_solver(py::module_& m) {
  py::class_<Solver>(m, "Solver", R"doc(
The soft-Bellman solver for one MDP: soft value iteration and expected
visitation for a batch of B state rewards at once, and the exact
Hessian-vector product of the MaxEnt loss.

Solver(mdp, batch=1, threads=1, reward="state"). reward: "state" (rewards
[B, S]) or "state-action" (rewards [B, A*S], index a*S + s: r.reshape(A, S)
is r(s, a) by action; visitation is then of (state, action) pairs, same
layout). Not thread-safe: one solver per thread.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> solver = intent.Solver(mdp, batch=2)
>>> solver.solve(np.zeros((2, 5)))
>>> solver.visitation.shape
(2, 5)
>>> bool(np.allclose(solver.visitation.sum(axis=1), sum(0.95**t for t in range(10))))  # sum of gamma^t
True)doc")
      .def(py::init<MdpPtr, int, int, const std::string&>(), py::arg("mdp"), py::arg("batch") = 1,
           py::arg("threads") = 1, py::arg("reward") = "state")
      .def("solve", &Solver::solve, py::arg("rewards"), py::arg("start") = py::none(),
           "Backward and forward passes for rewards [B, S] (or [S] when B = 1) from start [B, S] or [S] "
           "(default: the MDP's). Releases the GIL.")
      .def_property_readonly("visitation", &Solver::visitation, "[B, S]: the discounted expected state visitation")
      .def_property_readonly("log_partition", &Solver::log_partition, "[B]: sum_s start(s) V_0(s)")
      .def("values", &Solver::values, "[B, T+1, S]: the soft values V_t (V_T = 0)")
      .def("policy", &Solver::policy, py::arg("b"), py::arg("t"), "[A, S]: pi_t(a|s) of batch item b")
      .def("hvp", &Solver::hvp, py::arg("tangents"),
           "H v for tangents [B, S] at the last solve: d/de mu(r + e v), exactly. Releases the GIL.")
      .def_property_readonly("batch", &Solver::batch, "B: the rewards solved together");

  m.def("maxent_loss", &maxent_loss, py::arg("mdp"), py::arg("demos"), py::arg("rewards"), py::arg("reward") = "state",
        R"doc(
The MaxEnt IRL loss of `demos` and its gradient mu - mu_D at each reward.
rewards: [B, S] (returns losses [B] and gradients [B, S]) or [S] (a float and [S]);
with reward="state-action", [B, A*S] or [A*S] (index a*S + s).
demos: Demos, a path to an intent.demos file, or (states, actions) pairs. Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> loss, gradient = intent.maxent_loss(mdp, demos, np.zeros(5))
>>> int(gradient.argmin())  # raising the reward where the demonstrations went lowers the loss most
4)doc");
  m.def("maxent_hvp", &maxent_hvp, py::arg("mdp"), py::arg("demos"), py::arg("rewards"), py::arg("tangents"),
        py::arg("reward") = "state",
        R"doc(The exact Hessian-vector products of the MaxEnt loss at rewards [B, S] (or [S]; state-action:
[B, A*S] or [A*S]) with tangents of the same shape. Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> hv = intent.maxent_hvp(mdp, demos, np.zeros(5), np.ones(5))
>>> bool(np.abs(hv).max() < 1e-12)  # a constant shift of the reward changes nothing: H 1 = 0
True)doc");
}

// MaxEnt IRL, its posterior and rewards applied elsewhere.
void bind_irl(py::module_& m) {
  py::class_<irl::IrlResult>(m, "IrlResult", R"doc(What maxent_irl returns.

Examples
--------
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # features: mud, charger
>>> fit = intent.maxent_irl(mdp, "data/examples/corridor-demos.json", model="linear")
>>> fit.parameters.shape, fit.loss_curve[-1] < fit.loss_curve[0]  # one weight per feature; the loss fell
((2,), True)
>>> len(fit.loss_curve) == fit.iterations + 1  # at the start and after each iteration
True)doc")
      .def_property_readonly(
          "reward", [](const irl::IrlResult& r) { return to_numpy(Eigen::VectorXd(r.reward)); },
          "[S] the inferred reward")
      .def_property_readonly(
          "parameters", [](const irl::IrlResult& r) { return to_numpy(Eigen::VectorXd(r.parameters)); },
          "theta: [S] (tabular), [F] (linear) or the mlp's weights")
      .def_readonly("loss_curve", &irl::IrlResult::loss_curve, "Regularised loss at the start and after each iteration")
      .def_readonly("iterations", &irl::IrlResult::iterations, "L-BFGS iterations run")
      .def_property_readonly(
          "stop_reason", [](const irl::IrlResult& r) { return irl::describe(r.stop); }, "Why the fit stopped")
      .def_property_readonly("converged", &irl::IrlResult::converged,
                             "A tolerance was met (not the iteration limit, a failed line search or early stopping)")
      .def_readonly("visitation_gap", &irl::IrlResult::visitation_gap, "||mu - mu_D||_inf at the result")
      .def_readonly("validation_curve", &irl::IrlResult::validation_curve,
                    "With validation demos: their MaxEnt loss at the start and after each iteration")
      .def_readonly("best_iteration", &irl::IrlResult::best_iteration,
                    "With validation demos: the iteration whose parameters are returned");
  m.def("maxent_irl", &maxent_irl, py::arg("mdp"), py::arg("demos"), py::arg("model") = "tabular", py::arg("l2") = 0.01,
        py::arg("steps") = 200, py::arg("hidden") = std::vector<int>{64, 64}, py::arg("seed") = 0,
        py::arg("validation") = py::none(), py::arg("patience") = 10, py::arg("threads") = 1,
        py::arg("reward") = "state", R"doc(
MaxEnt IRL from scratch: minimises ``L(r(theta)) + (l2/2) |theta|^2`` with L-BFGS.
model: "tabular" (a value per state), "linear" (weights on mdp.features) or
"mlp" (deep MaxEnt IRL: a tanh MLP on the features, widths `hidden`, initial
weights from `seed`). validation: held-out demos for early stopping (patience
iterations without improvement; the best parameters are returned).
reward: "state" (r [S]) or, tabular only, "state-action" (r [A*S], index a*S + s).
demos and validation: Demos, a path, or (states, actions) pairs. Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> fit = intent.maxent_irl(mdp, demos, model="tabular")
>>> int(fit.reward.argmax())  # where the demonstrations went
4
>>> fit.stop_reason
'gradient norm below tolerance')doc");

  m.def("reward_sd", &reward_sd, py::arg("mdp"), py::arg("demos"), py::arg("reward"), py::arg("model") = "tabular",
        py::arg("l2") = 0.01, py::arg("prior_precision") = 1.0, R"doc(
[S]: the Laplace posterior standard deviation of each state's reward, for a
tabular or linear `reward` [S] that maxent_irl fitted to `demos` with `model`
and `l2` (as `intent infer --uncertainty`): large where the demonstrations
say little. prior_precision > 0: the Gaussian prior on the values or weights
(the fit's L2 penalty over all K demonstrations is added). Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> fit = intent.maxent_irl(mdp, demos)
>>> sd = intent.reward_sd(mdp, demos, fit.reward)
>>> sd.shape
(5,))doc");
  m.def(
      "risk_averse_reward",
      [](const Array& reward, const Array& sd, double kappa) {
        const Eigen::VectorXd r = vector_view(reward, -1, "reward");
        return to_numpy(irl::risk_averse_reward(r, vector_view(sd, r.size(), "sd"), kappa));
      },
      py::arg("reward"), py::arg("sd"), py::arg("kappa"), R"doc(
[S]: ``r - kappa * sd`` everywhere but at the point estimate's argmax (the goal,
which keeps r): what `intent plan --risk kappa` plans with, so that a plan
avoids the cells the demonstrations left uncertain. kappa >= 0.

Examples
--------
>>> import numpy as np
>>> intent.risk_averse_reward(np.array([0.0, 1.0, 2.0]), np.array([1.0, 1.0, 1.0]), kappa=2.0)
array([-2., -1.,  2.]))doc");

  m.def(
      "apply_reward",
      [](const std::string& path, const MdpPtr& mdp) {
        return to_numpy(irl::apply_feature_reward(worlds::read_reward(path), *mdp, path));
      },
      py::arg("path"), py::arg("mdp"), R"doc(
[S]: the linear or mlp reward of an intent.reward file (`intent infer --model
linear|mlp`) recomputed on mdp's per-state features: a reward inferred in one
world, applied to another (a rearranged one, another size) with the same
features. IntentError naming the file for any other model (a tabular reward's
values describe only the states they were inferred on) or other features.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> reward = intent.apply_reward("data/examples/grid8-reward-linear.json", world.mdp())
>>> bool(reward.argmax() == world.true_reward().argmax())
True)doc");
}

// Grid worlds and planning.
void bind_worlds_and_planning(py::module_& m) {
  py::class_<GridScene>(m, "World", R"doc(A grid world (intent.world): scene, task and true reward.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> world.size, world.mdp().n_states
(8, 64)
>>> len(world.expert_demos(count=4))
4)doc")
      .def_static("load", &worlds::read_world, py::arg("path"), "Reads an intent.world file.")
      .def_static(
          "generate",
          [](int size, std::uint64_t seed) {
            worlds::GridWorldConfig config;
            config.size = size, config.seed = seed;
            return worlds::generate_grid_world(config);
          },
          py::arg("size") = 8, py::arg("seed") = 0, "A grid world as `intent world --size N --seed K` makes it.")
      .def(
          "save", [](const GridScene& w, const std::string& path) { worlds::write_world(path, w); }, py::arg("path"))
      .def_readonly("size", &GridScene::size, "N: the world has N x N cells, state = row * N + col")
      .def(
          "mdp", [](const GridScene& w) { return MdpPtr(std::make_shared<TabularMdp>(worlds::grid_mdp(w))); },
          "The world's tabular MDP (features, true reward included)")
      .def(
          "true_reward", [](const GridScene& w) { return to_numpy(worlds::true_reward(w)); }, "[N*N]")
      .def(
          "expert_demos",
          [](const GridScene& w, int count, std::uint64_t seed) {
            const TabularMdp mdp = worlds::grid_mdp(w);
            Rng rng(seed);
            return irl::sample_demonstrations(mdp, mdp.reward, irl::ExpertKind::Optimal, count, worlds::start_cells(w),
                                              rng);
          },
          py::arg("count") = 8, py::arg("seed") = 0,
          "Optimal-expert demonstrations of the true reward from the world's start cells");

  py::class_<Plan>(m, "Plan", R"doc(What plan returns.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> path = intent.plan(world, world.true_reward(), planner="grid-optimal")
>>> path.solved, path.planner, path.waypoints.shape[1]
(True, 'grid-optimal', 3))doc")
      .def_readonly("waypoints", &Plan::waypoints, "[N, 3]: x, y (cells) and theta of each waypoint")
      .def_readonly("cost", &Plan::cost, "The path's cost: the integral of the reward's cost field along it")
      .def_readonly("solved", &Plan::solved, "Whether a path was found")
      .def_readonly("message", &Plan::message, "Why not solved (or \"solved\"), with the budget where it ran out")
      .def_readonly("planner", &Plan::planner, "The planner that ran");
  m.def("plan", &plan, py::arg("world"), py::arg("reward"), py::arg("planner") = "bitstar", py::arg("time") = 1.0,
        py::arg("refine") = true, py::arg("start") = py::none(), py::arg("goal") = py::none(), py::arg("seed") = 0,
        py::arg("robot") = "disc:0.25", py::arg("iterations") = 0, py::arg("tolerance") = 0.25, R"doc(
A collision-free path in `world` over the cost field of `reward` [N*N] (as
`intent plan`): OMPL's `planner` (rrtstar, informed-rrtstar, bitstar, prmstar,
fmtstar; grid-optimal, grid-soft) for `time` seconds (or `iterations`), then
Ipopt refinement when `refine`. start and goal: (x, y) in cells (defaults: as
the CLI chooses). An unreachable goal is a plan with solved False, not an
error. Releases the GIL.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> path = intent.plan(world, world.true_reward(), planner="bitstar", iterations=500)
>>> path.solved
True)doc");
}

}  // namespace
}  // namespace intent::python

PYBIND11_MODULE(_intent, m) {
  using namespace intent;
  using namespace intent::python;
  m.doc() = "intent's C++ core: tabular MDPs, the soft-Bellman solver, MaxEnt IRL, worlds and planning.";
  m.attr("__version__") = kVersion;
  m.attr("__march__") = INTENT_MARCH_NAME;
  bind_errors(m);
  bind_mdps(m);
  bind_solver(m);
  bind_irl(m);
  bind_worlds_and_planning(m);
}
