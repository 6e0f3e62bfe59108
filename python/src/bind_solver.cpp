// intent.Solver, maxent_loss and maxent_hvp: the soft-Bellman solver and the MaxEnt loss, its gradient
// and exact Hessian-vector products, batched.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::TabularMdp;

namespace {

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
  py::array_t<double> visitation() const {
    require_solved("visitation");
    return to_numpy(RowMatrix(solver_.visitation()));
  }
  py::array_t<double> log_partition() const {
    require_solved("log_partition");
    return to_numpy(Eigen::VectorXd(solver_.start_value()));
  }
  py::array_t<double> values() const {
    require_solved("values");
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
  // Before any solve the solver's arrays hold no solution: reading one is a caller's error, as hvp's is.
  void require_solved(const char* what) const {
    if (!solver_.solved())
      throw Error("", "solve", std::string(what) + " needs a solve first (call solve, then read it)");
  }
  static irl::SolverOptions options(int batch, int threads, irl::RewardKind reward) {
    irl::SolverOptions o;  // the solver validates it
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

}  // namespace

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

}  // namespace intent::python
