#include "intent/worlds/mdp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "intent/common/digest.hpp"
#include "intent/common/error.hpp"

namespace intent::worlds {

SparseRows SparseRows::transposed() const {
  SparseRows t;
  t.n_rows = n_cols;
  t.n_cols = n_rows;
  t.row_ptr.assign(static_cast<std::size_t>(n_cols) + 1, 0);
  for (std::int32_t c : col) ++t.row_ptr[static_cast<std::size_t>(c) + 1];
  for (int r = 0; r < n_cols; ++r) t.row_ptr[r + 1] += t.row_ptr[r];
  t.col.resize(col.size());
  t.value.resize(value.size());
  std::vector<std::int64_t> cursor(t.row_ptr.begin(), t.row_ptr.end() - 1);
  // Visiting source rows in increasing order leaves each transposed row sorted.
  for (int r = 0; r < n_rows; ++r) {
    for (std::int64_t k = row_ptr[r]; k < row_ptr[r + 1]; ++k) {
      const std::int64_t dst = cursor[col[k]]++;
      t.col[dst] = r;
      t.value[dst] = value[k];
    }
  }
  return t;
}

SparseRowsBuilder::SparseRowsBuilder(int n_rows, int n_cols, std::int64_t reserve_nnz) {
  m_.n_rows = n_rows;
  m_.n_cols = n_cols;
  m_.row_ptr.reserve(static_cast<std::size_t>(n_rows) + 1);
  m_.row_ptr.push_back(0);
  m_.col.reserve(reserve_nnz);
  m_.value.reserve(reserve_nnz);
}

void SparseRowsBuilder::add(int column, double value) { row_.emplace_back(column, value); }

void SparseRowsBuilder::end_row() {
  std::sort(row_.begin(), row_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < row_.size();) {
    const std::int32_t c = row_[i].first;
    double sum = 0.0;
    for (; i < row_.size() && row_[i].first == c; ++i) sum += row_[i].second;
    if (sum != 0.0) {
      m_.col.push_back(c);
      m_.value.push_back(sum);
    }
  }
  row_.clear();
  m_.row_ptr.push_back(static_cast<std::int64_t>(m_.col.size()));
}

SparseRows SparseRowsBuilder::finish() {
  if (m_.row_ptr.size() != static_cast<std::size_t>(m_.n_rows) + 1)
    throw std::logic_error("SparseRowsBuilder: " + std::to_string(m_.row_ptr.size() - 1) + " rows closed, " +
                           std::to_string(m_.n_rows) + " declared");
  return std::move(m_);
}

double TabularMdp::probability(int state, int action, int next) const {
  const int r = row(state, action);
  const auto first = transitions.col.begin() + transitions.row_ptr[r];
  const auto last = transitions.col.begin() + transitions.row_ptr[r + 1];
  const auto it = std::lower_bound(first, last, next);
  return (it != last && *it == next) ? transitions.value[it - transitions.col.begin()] : 0.0;
}

void validate_mdp(const TabularMdp& mdp, const std::string& file) {
  const int S = mdp.n_states;
  const int A = mdp.n_actions;
  if (S < 1) throw Error(file, "n_states", "expected an integer >= 1, got " + std::to_string(S));
  if (A < 1) throw Error(file, "n_actions", "expected an integer >= 1, got " + std::to_string(A));
  if (static_cast<std::int64_t>(S) * A > INT32_MAX)
    throw Error(file, "n_states", "n_states * n_actions must stay below 2^31");
  const SparseRows& P = mdp.transitions;
  if (P.n_rows != S * A || P.n_cols != S || P.row_ptr.size() != static_cast<std::size_t>(S) * A + 1)
    throw Error(file, "transitions", "expected rows for all " + std::to_string(S * A) + " state-action pairs");
  for (int a = 0; a < A; ++a) {
    for (int s = 0; s < S; ++s) {
      const int r = mdp.row(s, a);
      double sum = 0.0;
      for (std::int64_t k = P.row_ptr[r]; k < P.row_ptr[r + 1]; ++k) {
        const double p = P.value[k];
        if (P.col[k] < 0 || P.col[k] >= S)
          throw Error(file, "transitions",
                      "successor " + std::to_string(P.col[k]) + " of (state " + std::to_string(s) + ", action " +
                          std::to_string(a) + ") is outside [0, " + std::to_string(S - 1) + "]");
        if (!(p >= 0.0 && p <= 1.0))
          throw Error(file, "transitions",
                      "probability " + std::to_string(p) + " of (state " + std::to_string(s) + ", action " +
                          std::to_string(a) + ") is outside [0, 1]");
        sum += p;
      }
      if (std::abs(sum - 1.0) > 1e-6)
        throw Error(file, "transitions",
                    "probabilities of (state " + std::to_string(s) + ", action " + std::to_string(a) + ") sum to " +
                        std::to_string(sum) + ", expected 1 (±1e-6); every state-action pair needs its successors");
    }
  }
  if (mdp.start.size() != S)
    throw Error(file, "start",
                "expected " + std::to_string(S) + " probabilities, got " + std::to_string(mdp.start.size()));
  if (!mdp.start.allFinite() || (mdp.start.array() < 0).any())
    throw Error(file, "start", "expected non-negative finite probabilities");
  if (std::abs(mdp.start.sum() - 1.0) > 1e-6)
    throw Error(file, "start", "expected probabilities summing to 1 (±1e-6), got " + std::to_string(mdp.start.sum()));
  // The bound of world files: a solver keeps (T + 1) values per state, so a larger horizon is a mistake, not a task.
  if (mdp.horizon < 1 || mdp.horizon > kMaxHorizon)
    throw Error(file, "horizon",
                "expected an integer in [1, " + std::to_string(kMaxHorizon) + "], got " + std::to_string(mdp.horizon));
  if (!(mdp.discount >= 0.0 && mdp.discount <= 1.0))
    throw Error(file, "discount", "expected a number in [0, 1], got " + std::to_string(mdp.discount));
  if (mdp.features.size() > 0 && (mdp.features.rows() != S || !mdp.features.allFinite()))
    throw Error(file, "features", "expected " + std::to_string(S) + " rows of finite numbers");
  if (!mdp.feature_names.empty() && mdp.feature_names.size() != static_cast<std::size_t>(mdp.features.cols()))
    throw Error(file, "feature_names", "expected one name per feature column");
  if (mdp.reward.size() > 0 && (mdp.reward.size() != S || !mdp.reward.allFinite()))
    throw Error(file, "reward", "expected " + std::to_string(S) + " finite numbers");
  if (!mdp.action_names.empty() && mdp.action_names.size() != static_cast<std::size_t>(A))
    throw Error(file, "action_names", "expected one name per action");
  if ((mdp.grid_rows > 0 || mdp.grid_cols > 0) && static_cast<std::int64_t>(mdp.grid_rows) * mdp.grid_cols != S)
    throw Error(file, "grid", "expected rows * cols == n_states");
}

std::string state_digest(const TabularMdp& mdp) {
  return state_digest(mdp.n_states, mdp.grid_rows, mdp.grid_cols, mdp.features, mdp.transitions);
}

std::string state_digest(int n_states, int grid_rows, int grid_cols, const Eigen::MatrixXd& features,
                         const SparseRows& p) {
  Fnv1a h;
  const std::int64_t shape[] = {n_states, grid_rows, grid_cols, features.rows(), features.cols()};
  h.add(shape, sizeof shape);
  h.add(features.data(), static_cast<std::size_t>(features.size()) * sizeof(double));
  if (features.cols() == 0) {
    h.add(p.row_ptr.data(), p.row_ptr.size() * sizeof(std::int64_t));
    h.add(p.col.data(), p.col.size() * sizeof(std::int32_t));
    h.add(p.value.data(), p.value.size() * sizeof(double));
  }
  return h.hex();
}

}  // namespace intent::worlds
