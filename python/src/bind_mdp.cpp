// intent.MDP and intent.Demos: tabular MDPs from numpy, scipy.sparse or files, and demonstrations.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::TabularMdp;

namespace {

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

}  // namespace

Demonstrations demos_from_pairs(const py::iterable& pairs) {
  Demonstrations demos;
  for (const py::handle item : pairs) {
    const auto pair = item.cast<std::pair<std::vector<int>, std::vector<int>>>();
    demos.trajectories.push_back({pair.first, pair.second});
  }
  if (demos.trajectories.empty()) throw Error("", "demos", "expected at least one trajectory");
  return demos;
}

Demonstrations coerce_demos(const py::object& demos) {
  if (py::isinstance<Demonstrations>(demos)) return demos.cast<Demonstrations>();
  if (py::isinstance<py::str>(demos)) return worlds::read_demos(demos.cast<std::string>());
  return demos_from_pairs(demos);
}

Demonstrations to_demos(const py::object& demos, const TabularMdp& mdp, const std::string& what) {
  Demonstrations d = coerce_demos(demos);
  if (d.n_states == 0) d.n_states = mdp.n_states, d.n_actions = mdp.n_actions;
  worlds::check_demos_fit(d, mdp, what);
  return d;
}

namespace {

// Demos: demonstrations from files or (states, actions) pairs.
void bind_demos(py::module_& m) {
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

}  // namespace

// MDP: tabular MDPs from numpy, scipy.sparse or files (and Demos, bind_demos).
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

  bind_demos(m);
}

// The soft-Bellman solver and the MaxEnt loss.

}  // namespace intent::python
