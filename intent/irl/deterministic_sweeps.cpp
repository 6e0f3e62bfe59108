#include "intent/irl/deterministic_sweeps.hpp"

#include "intent/irl/sweep_loops.hpp"

namespace intent::irl::detail {

std::optional<DeterministicSweeps> DeterministicSweeps::build(const worlds::SparseRows& m, int n_states,
                                                              int n_actions) {
  if (n_actions > kMaxActions || m.n_rows != n_states * n_actions) return std::nullopt;
  DeterministicSweeps d;
  d.S_ = n_states;
  d.A_ = n_actions;
  d.successor_.resize(m.n_rows);
  for (int row = 0; row < m.n_rows; ++row) {
    if (m.row_ptr[row + 1] - m.row_ptr[row] != 1 || m.value[m.row_ptr[row]] != 1.0) return std::nullopt;
    d.successor_[row] = m.col[m.row_ptr[row]];
  }
  // Predecessors by counting sort over s' (rows in ascending s within each s').
  d.predecessor_ptr_.assign(n_states + 1, 0);
  for (std::int32_t next : d.successor_) ++d.predecessor_ptr_[next + 1];
  for (int s = 0; s < n_states; ++s) d.predecessor_ptr_[s + 1] += d.predecessor_ptr_[s];
  d.predecessor_.resize(d.successor_.size());
  std::vector<std::int32_t> fill(d.predecessor_ptr_.begin(), d.predecessor_ptr_.end() - 1);
  for (int s = 0; s < n_states; ++s)
    for (int a = 0; a < n_actions; ++a) d.predecessor_[fill[d.successor_[a * n_states + s]]++] = s;
  return d;
}

// The loops (deterministic_loops.cpp), in the variant chosen at load time.

void DeterministicSweeps::weighted_tangent_backup(const double* u, const double* x, const double* inv_z, int width,
                                                  double gamma, int begin, int end, double* dv) const {
  sweep_loops().deterministic->weighted_tangent_backup(view(), u, x, inv_z, width, gamma, begin, end, dv);
}

void DeterministicSweeps::weighted_tangent_forward(const double* y, const double* w, const double* dv_next, int width,
                                                   double gamma, int begin, int end, double* dd2_next) const {
  sweep_loops().deterministic->weighted_tangent_forward(view(), y, w, dv_next, width, gamma, begin, end, dd2_next);
}

void DeterministicSweeps::weighted_forward(const double* u, const double* w, int width, int begin, int end,
                                           double* d_next) const {
  sweep_loops().deterministic->weighted_forward(view(), u, w, width, begin, end, d_next);
}

void DeterministicSweeps::gather(const double* x, int width, double scale, const double* base, int base_rows, int begin,
                                 int end, double* y) const {
  sweep_loops().deterministic->gather(view(), x, width, scale, base, base_rows, begin, end, y);
}

void DeterministicSweeps::soft_backup(const double* r, int reward_rows, const double* v_next, int width, double gamma,
                                      int begin, int end, double* v, double* pi, std::size_t pi_stride) const {
  sweep_loops().deterministic->soft_backup(view(), r, reward_rows, v_next, width, gamma, begin, end, v, pi, pi_stride);
}

bool DeterministicSweeps::successor_weights(const double* v_next, int width, double gamma, double* shift,
                                            double* w) const {
  return sweep_loops().deterministic->successor_weights(view(), v_next, width, gamma, shift, w);
}

void DeterministicSweeps::weighted_backup(const double* r, const double* w, const double* shift, int width, int begin,
                                          int end, double* v, double* inv_z, double* pi, std::size_t pi_stride) const {
  sweep_loops().deterministic->weighted_backup(view(), r, w, shift, width, begin, end, v, inv_z, pi, pi_stride);
}

void DeterministicSweeps::weighted_policy(const double* w, const double* inv_z, int width, int begin, int end,
                                          double* pi, std::size_t pi_stride) const {
  sweep_loops().deterministic->weighted_policy(view(), w, inv_z, width, begin, end, pi, pi_stride);
}

void DeterministicSweeps::tangent_backup(const double* u, int reward_rows, const double* dv_next, int width,
                                         double gamma, int begin, int end, const double* pi, std::size_t pi_stride,
                                         double* dv, double* dpi, std::size_t dpi_stride) const {
  sweep_loops().deterministic->tangent_backup(view(), u, reward_rows, dv_next, width, gamma, begin, end, pi, pi_stride,
                                              dv, dpi, dpi_stride);
}

}  // namespace intent::irl::detail
