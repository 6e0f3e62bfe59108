#pragma once
// The tabular MDP that every solver, metric and reader in intent shares.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace intent::worlds {

/// Compressed sparse rows. Row r holds entries [row_ptr[r], row_ptr[r+1]) of
/// `col` / `value`, with columns strictly increasing within a row.
struct SparseRows {
  int n_rows = 0;
  int n_cols = 0;
  std::vector<std::int64_t> row_ptr;  ///< n_rows + 1
  std::vector<std::int32_t> col;
  std::vector<double> value;

  std::int64_t nnz() const { return row_ptr.empty() ? 0 : row_ptr.back(); }
  /// The transpose (n_cols rows), entries sorted the same way.
  SparseRows transposed() const;
};

/// Appends rows in order. Entries of one row may come in any order; repeated
/// columns are summed and zero values dropped.
class SparseRowsBuilder {
 public:
  SparseRowsBuilder(int n_rows, int n_cols, std::int64_t reserve_nnz = 0);
  /// Adds (column, value) to the row being built.
  void add(int column, double value);
  /// Closes the current row and opens the next; call once per row, n_rows times.
  void end_row();
  /// Throws std::logic_error if not exactly n_rows rows were closed.
  SparseRows finish();

 private:
  SparseRows m_;
  std::vector<std::pair<std::int32_t, double>> row_;
};

/// A finite-horizon, discounted tabular MDP.
///
/// Transitions P(s'|s,a) sit in one CSR matrix of n_actions * n_states rows:
/// row `a * n_states + s` lists the successors s' of taking a in s. This
/// action-major order keeps Q_t(·, a) contiguous over states, which is what the
/// solver vectorises over. Every row sums to 1 (absorbing states loop on themselves).
struct TabularMdp {
  int n_states = 0;
  int n_actions = 0;
  SparseRows transitions;
  Eigen::VectorXd start;                   ///< [S] distribution p0
  int horizon = 1;                         ///< T >= 1: states s_0 .. s_{T-1}
  double discount = 1.0;                   ///< γ in [0, 1] (0: only the first step counts)
  Eigen::MatrixXd features;                ///< [S × F] per-state features; F = 0 when none
  std::vector<std::string> feature_names;  ///< F names, or empty
  Eigen::VectorXd reward;                  ///< [S] true state reward when known, else empty
  std::vector<std::string> action_names;   ///< A names, or empty
  int grid_rows = 0;                       ///< > 0 when state = row * grid_cols + col
  int grid_cols = 0;

  int row(int state, int action) const { return action * n_states + state; }
  /// P(next | state, action); 0 when `next` is not a successor.
  double probability(int state, int action, int next) const;
};

/// The largest horizon an MDP may have (as world files, intent/worlds/world_io.hpp).
inline constexpr int kMaxHorizon = 1000000;

/// Throws intent::Error naming `file` and the field when `mdp` is inconsistent:
/// sizes that disagree, probabilities outside [0,1] or rows not summing to 1
/// (±1e-6), columns out of range, start not a distribution, horizon outside
/// [1, kMaxHorizon], discount outside [0, 1], non-finite features or reward.
void validate_mdp(const TabularMdp& mdp, const std::string& file);

/// 16 hex digits naming the states a per-state reward describes: FNV-1a 64
/// over S, the grid shape and the features (with no features, the
/// transitions, the only thing that tells the states apart). Two MDPs with
/// equal digests read a feature reward, and index a tabular one, alike; a
/// world rearranged (objects moved) has another digest.
std::string state_digest(const TabularMdp& mdp);
/// The same digest from its parts: S, the grid shape (0 × 0 when none), the
/// features [S × F] and the transitions (read only when F = 0).
std::string state_digest(int n_states, int grid_rows, int grid_cols, const Eigen::MatrixXd& features,
                         const SparseRows& transitions);

}  // namespace intent::worlds
