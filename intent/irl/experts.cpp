#include "intent/irl/experts.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/irl/hard_bellman.hpp"
#include "intent/irl/soft_bellman.hpp"

namespace intent::irl {
namespace {

constexpr std::array<EnumName<ExpertKind>, 2> kExpertNames{
    {{ExpertKind::Optimal, "optimal"}, {ExpertKind::Soft, "soft"}}};

}  // namespace

std::string to_string(ExpertKind kind) { return name_of(kExpertNames, kind); }

ExpertKind parse_expert_kind(const std::string& name, const std::string& field) {
  return value_of(kExpertNames, name, field);
}

std::string to_string(const Demonstrator& demonstrator) {
  if (demonstrator.kind == ExpertKind::Optimal) return "optimal";
  char beta[32];
  std::snprintf(beta, sizeof beta, "%g", demonstrator.rationality);
  return "soft:" + std::string(beta);
}

Demonstrator parse_demonstrator(const std::string& name, const std::string& field) {
  const std::size_t colon = name.find(':');
  Demonstrator d{parse_expert_kind(name.substr(0, colon), field), 1.0};
  if (colon == std::string::npos) return d;
  const std::string beta = name.substr(colon + 1);
  char* end = nullptr;
  d.rationality = std::strtod(beta.c_str(), &end);
  if (d.kind != ExpertKind::Soft || beta.empty() || *end != '\0' || !(d.rationality > 0) ||
      !std::isfinite(d.rationality))
    throw Error("", field, "expected optimal, soft or soft:β with a rationality β > 0, got '" + name + "'");
  return d;
}

worlds::Demonstrations sample_demonstrations(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward,
                                             ExpertKind kind, int count, const std::vector<int>& starts, Rng& rng,
                                             double rationality) {
  if (count < 1) throw Error("", "count", "expected at least 1 demonstration, got " + std::to_string(count));
  require_finite(rationality, "rationality");
  require_positive(rationality, "rationality");
  for (int s : starts)
    if (s < 0 || s >= mdp.n_states) throw Error("", "starts", "state " + std::to_string(s) + " does not exist");
  const int S = mdp.n_states, A = mdp.n_actions, T = mdp.horizon;

  GreedyPolicy greedy;
  std::vector<Eigen::MatrixXd> soft;  // π_t as [A × S] for each t
  if (kind == ExpertKind::Optimal) {
    greedy = optimal_policy(mdp, reward);
  } else {
    SoftBellmanSolver solver(mdp);
    solver.solve((rationality * reward).transpose(), mdp.start.transpose());
    for (int t = 0; t < T; ++t) soft.push_back(solver.policy(0, t));
  }

  worlds::Demonstrations demos;
  demos.n_states = S;
  demos.n_actions = A;
  const auto& P = mdp.transitions;
  for (int k = 0; k < count; ++k) {
    worlds::Trajectory traj;
    int s = starts.empty() ? static_cast<int>(rng.categorical(mdp.start.data(), S)) : starts[rng.below(starts.size())];
    for (int t = 0; t < T; ++t) {
      const int a = kind == ExpertKind::Optimal ? greedy.action(t, s)
                                                : static_cast<int>(rng.categorical(soft[t].col(s).data(), A));
      traj.states.push_back(s);
      traj.actions.push_back(a);
      if (t + 1 == T) break;
      const int row = mdp.row(s, a);
      const std::int64_t first = P.row_ptr[row];
      s = P.col[first + static_cast<std::int64_t>(rng.categorical(P.value.data() + first, P.row_ptr[row + 1] - first))];
    }
    demos.trajectories.push_back(std::move(traj));
  }
  return demos;
}

}  // namespace intent::irl
