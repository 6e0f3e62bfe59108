#include "intent/planning/refine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/planning/fine_grid.hpp"

namespace intent::planning {
namespace {

constexpr double kDelta2 = 1e-12;  // δ² of the smoothed segment length

// Ipopt's view of a RefinementProblem. The variables are bounded to the plane
// and to the trust boxes; the constraint rows are the problem's (clearance
// rows, then segment rows), whose sparsity is fixed at construction.
class IpoptAdapter : public Ipopt::TNLP {
 public:
  explicit IpoptAdapter(const RefinementProblem& problem) : problem_(problem), best_(problem.initial()) {
    problem.jacobian_structure(rows_, cols_);
    problem.hessian_structure(hessian_rows_, hessian_cols_);
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = problem_.variables(), m = problem_.constraint_rows(), nnz_jac = static_cast<Ipopt::Index>(rows_.size());
    nnz_h = static_cast<Ipopt::Index>(hessian_rows_.size()), style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    Eigen::VectorXd zl, zu, gl, gu;
    problem_.bounds(zl, zu, gl, gu);
    Eigen::Map<Eigen::VectorXd>(x_l, n) = zl, Eigen::Map<Eigen::VectorXd>(x_u, n) = zu;
    Eigen::Map<Eigen::VectorXd>(g_l, m) = gl, Eigen::Map<Eigen::VectorXd>(g_u, m) = gu;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    Eigen::Map<Eigen::VectorXd>(x, n) = problem_.initial();
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::VectorXd g(n);
    problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n), &g);
    Eigen::Map<Eigen::VectorXd>(grad, n) = g;
    return g.allFinite();
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, m) = problem_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!values) {
      std::copy(rows_.begin(), rows_.end(), rows), std::copy(cols_.begin(), cols_.end(), cols);
      return true;
    }
    problem_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), &jacobian_);
    std::copy(jacobian_.begin(), jacobian_.end(), values);
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (!values) {
      std::copy(hessian_rows_.begin(), hessian_rows_.end(), rows);
      std::copy(hessian_cols_.begin(), hessian_cols_.end(), cols);
      return true;
    }
    problem_.lagrangian_hessian(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor, lambda, hessian_);
    std::copy(hessian_.begin(), hessian_.end(), values);
    return std::all_of(hessian_.begin(), hessian_.end(), [](double v) { return std::isfinite(v); });
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Eigen::VectorXd& solution() const { return best_; }

 private:
  const RefinementProblem& problem_;
  Eigen::VectorXd best_;
  std::vector<int> rows_, cols_, hessian_rows_, hessian_cols_;
  std::vector<double> jacobian_, hessian_;
};

// The outcome of an Ipopt status whose iterate is a candidate; none for a failure.
std::optional<RefineStatus> accepted_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return RefineStatus::Converged;
    case Ipopt::Solved_To_Acceptable_Level:
      return RefineStatus::AcceptableLevel;
    case Ipopt::Maximum_Iterations_Exceeded:
      return RefineStatus::IterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return RefineStatus::TimeLimit;
    default:
      return std::nullopt;
  }
}

std::string ipopt_failure_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Infeasible_Problem_Detected:
      return "Ipopt found the constraints infeasible";
    case Ipopt::Restoration_Failed:
      return "Ipopt's restoration phase failed";
    case Ipopt::Error_In_Step_Computation:
      return "Ipopt could not compute a step";
    default:
      return "Ipopt stopped with status " + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

RefinementProblem::RefinementProblem(const CostField& field, const CollisionWorld& world, std::vector<Pose> path,
                                     double smoothness, double margin, double trust_radius, double max_segment)
    : field_(field),
      world_(world),
      path_(std::move(path)),
      smoothness_(smoothness),
      margin_(margin),
      trust_radius_(trust_radius),
      max_segment_(max_segment) {
  if (path_.size() < 2) throw Error("", "path", "expected at least 2 waypoints");
  const double reach = std::sqrt(2.0) * trust_radius + margin;  // the furthest a box corner moves, plus the margin
  for (int i = 1; i + 1 < static_cast<int>(path_.size()); ++i)
    for (int k = 0; k < world.obstacle_count(); ++k)
      if (world.distance_to(k, path_[i]) <= reach) pairs_.emplace_back(i, k);
}

void RefinementProblem::bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
                               Eigen::VectorXd& g_upper) const {
  const Eigen::VectorXd z0 = initial();
  z_lower = (z0.array() - trust_radius_).max(0.0);
  z_upper = (z0.array() + trust_radius_).min(static_cast<double>(world_.size()));
  g_lower.resize(constraint_rows()), g_upper.resize(constraint_rows());
  g_lower.head(clearance_rows()).setConstant(margin_);
  g_upper.head(clearance_rows()).setConstant(2e19);  // >= Ipopt's nlp_upper_bound_inf: no upper bound
  g_lower.tail(segments()).setZero();
  g_upper.tail(segments()).setConstant(max_segment_ * max_segment_);
}

Eigen::VectorXd RefinementProblem::initial() const {
  Eigen::VectorXd z(variables());
  for (int i = 0; i < interior(); ++i) z[2 * i] = path_[i + 1].x, z[2 * i + 1] = path_[i + 1].y;
  return z;
}

Eigen::Vector2d RefinementProblem::point(const Eigen::VectorXd& z, int i) const {
  if (i == 0 || i == static_cast<int>(path_.size()) - 1) return {path_[i].x, path_[i].y};
  return {z[2 * (i - 1)], z[2 * (i - 1) + 1]};
}

double RefinementProblem::objective(const Eigen::VectorXd& z, Eigen::VectorXd* gradient) const {
  const int m = static_cast<int>(path_.size());
  std::vector<Eigen::Vector2d> x(m), dc(m);
  std::vector<double> c(m);
  for (int i = 0; i < m; ++i) x[i] = point(z, i), c[i] = field_.cost(x[i].x(), x[i].y(), gradient ? &dc[i] : nullptr);
  // ∂f/∂x_i for every waypoint; the endpoints' entries are dropped at the end.
  std::vector<Eigen::Vector2d> d(m, Eigen::Vector2d::Zero());
  double f = 0.0;
  for (int i = 0; i + 1 < m; ++i) {
    const Eigen::Vector2d step = x[i + 1] - x[i];
    const double length = std::sqrt(step.squaredNorm() + kDelta2), mean_cost = 0.5 * (c[i] + c[i + 1]);
    f += mean_cost * length;
    if (gradient) {
      d[i] += 0.5 * length * dc[i] - mean_cost * step / length;
      d[i + 1] += 0.5 * length * dc[i + 1] + mean_cost * step / length;
    }
  }
  for (int i = 1; i + 1 < m; ++i) {
    const Eigen::Vector2d bend = x[i + 1] - 2.0 * x[i] + x[i - 1];
    f += smoothness_ * bend.squaredNorm();
    if (gradient) {
      const Eigen::Vector2d g = 2.0 * smoothness_ * bend;
      d[i - 1] += g, d[i] -= 2.0 * g, d[i + 1] += g;
    }
  }
  if (gradient) {
    gradient->resize(variables());
    for (int i = 0; i < interior(); ++i) gradient->segment<2>(2 * i) = d[i + 1];
  }
  return f;
}

void RefinementProblem::jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
  rows.clear(), cols.clear();
  auto entry = [&](int row, int waypoint) {  // both coordinates of an interior waypoint
    for (int c = 0; c < 2; ++c) rows.push_back(row), cols.push_back(2 * (waypoint - 1) + c);
  };
  for (int r = 0; r < clearance_rows(); ++r) entry(r, pairs_[r].first);
  for (int i = 0; i < segments(); ++i) {
    if (i > 0) entry(clearance_rows() + i, i);
    if (i + 1 <= interior()) entry(clearance_rows() + i, i + 1);
  }
}

Eigen::VectorXd RefinementProblem::constraints(const Eigen::VectorXd& z, std::vector<double>* jacobian) const {
  Eigen::VectorXd g(constraint_rows());
  if (jacobian) jacobian->clear();
  for (int r = 0; r < clearance_rows(); ++r) {
    const auto [i, k] = pairs_[r];
    const Eigen::Vector2d p = point(z, i);
    Eigen::Vector2d normal;
    g[r] = world_.distance_to(k, {p.x(), p.y(), path_[i].theta}, jacobian ? &normal : nullptr);
    if (jacobian) jacobian->insert(jacobian->end(), {normal.x(), normal.y()});
  }
  for (int i = 0; i < segments(); ++i) {
    const Eigen::Vector2d step = point(z, i + 1) - point(z, i);
    g[clearance_rows() + i] = step.squaredNorm();
    if (!jacobian) continue;
    if (i > 0) jacobian->insert(jacobian->end(), {-2 * step.x(), -2 * step.y()});
    if (i + 1 <= interior()) jacobian->insert(jacobian->end(), {2 * step.x(), 2 * step.y()});
  }
  return g;
}

namespace {

// The Lagrangian's Hessian over all waypoints, endpoints included, by 2 × 2
// blocks: diagonal[i], before[i] (row i, column i − 1), two_before[i] (row i, column i − 2).
struct HessianBlocks {
  std::vector<Eigen::Matrix2d> diagonal, before, two_before;
  explicit HessianBlocks(int waypoints)
      : diagonal(waypoints, Eigen::Matrix2d::Zero()),
        before(waypoints, Eigen::Matrix2d::Zero()),
        two_before(waypoints, Eigen::Matrix2d::Zero()) {}
};

}  // namespace

void RefinementProblem::hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
  rows.clear(), cols.clear();
  for (int p = 0; p < interior(); ++p) {
    for (const auto& [r, c] : {std::pair{0, 0}, {1, 0}, {1, 1}}) rows.push_back(2 * p + r), cols.push_back(2 * p + c);
    for (int back = 1; back <= 2 && p - back >= 0; ++back)
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) rows.push_back(2 * p + r), cols.push_back(2 * (p - back) + c);
  }
}

void RefinementProblem::lagrangian_hessian(const Eigen::VectorXd& z, double sigma, const double* lambda,
                                           std::vector<double>& values) const {
  const int m = static_cast<int>(path_.size());
  std::vector<Eigen::Vector2d> x(m), dc(m);
  std::vector<Eigen::Matrix2d> ddc(m);
  std::vector<double> c(m);
  for (int i = 0; i < m; ++i) x[i] = point(z, i), c[i] = field_.cost(x[i].x(), x[i].y(), &dc[i], &ddc[i]);
  HessianBlocks h(m);
  const Eigen::Matrix2d identity = Eigen::Matrix2d::Identity();
  for (int i = 0; i + 1 < m; ++i) {
    // ½(c_i + c_{i+1}) ℓ_i: ∂ℓ/∂x_{i+1} = u, ∂u/∂x_{i+1} = P = (I − s sᵀ/ℓ²)/ℓ.
    const Eigen::Vector2d step = x[i + 1] - x[i];
    const double length = std::sqrt(step.squaredNorm() + kDelta2), mean_cost = 0.5 * (c[i] + c[i + 1]);
    const Eigen::Vector2d u = step / length;
    const Eigen::Matrix2d P = (identity - u * u.transpose()) / length;
    const Eigen::Matrix2d at_i = dc[i] * u.transpose(), at_next = dc[i + 1] * u.transpose();
    h.diagonal[i] += sigma * (0.5 * length * ddc[i] - 0.5 * (at_i + at_i.transpose()) + mean_cost * P);
    h.diagonal[i + 1] += sigma * (0.5 * length * ddc[i + 1] + 0.5 * (at_next + at_next.transpose()) + mean_cost * P);
    h.before[i + 1] += sigma * (-0.5 * at_next + 0.5 * at_i.transpose() - mean_cost * P);
    // The segment row |x_{i+1} − x_i|².
    const double mu = lambda[clearance_rows() + i];
    h.diagonal[i] += 2 * mu * identity, h.diagonal[i + 1] += 2 * mu * identity, h.before[i + 1] -= 2 * mu * identity;
  }
  const double bend = 2.0 * sigma * smoothness_;  // λ|x_{i+1} − 2x_i + x_{i−1}|²: 2λ a aᵀ, a = (1, −2, 1)
  for (int i = 1; i + 1 < m; ++i) {
    h.diagonal[i - 1] += bend * identity, h.diagonal[i] += 4 * bend * identity, h.diagonal[i + 1] += bend * identity;
    h.before[i] -= 2 * bend * identity, h.before[i + 1] -= 2 * bend * identity, h.two_before[i + 1] += bend * identity;
  }
  values.clear();
  for (int p = 0; p < interior(); ++p) {
    const Eigen::Matrix2d& d = h.diagonal[p + 1];
    values.insert(values.end(), {d(0, 0), d(1, 0), d(1, 1)});
    for (int back = 1; back <= 2 && p - back >= 0; ++back) {
      const Eigen::Matrix2d& b = back == 1 ? h.before[p + 1] : h.two_before[p + 1];
      values.insert(values.end(), {b(0, 0), b(0, 1), b(1, 0), b(1, 1)});
    }
  }
}

std::vector<Pose> RefinementProblem::path(const Eigen::VectorXd& z) const {
  std::vector<Pose> out = path_;
  for (int i = 0; i < interior(); ++i) out[i + 1].x = z[2 * i], out[i + 1].y = z[2 * i + 1];
  return out;
}

std::vector<Eigen::Vector2d> positions(const std::vector<Pose>& path) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(path.size());
  for (const Pose& p : path) out.emplace_back(p.x, p.y);
  return out;
}

bool path_valid(const CollisionWorld& world, const std::vector<Pose>& path, double step) {
  if (path.size() == 1) return world.valid(path.front());
  for (std::size_t k = 1; k < path.size(); ++k)
    if (!world.motion_valid(path[k - 1], path[k], step)) return false;
  return true;
}

std::vector<Pose> resample(const std::vector<Pose>& path, double spacing, int max_poses) {
  if (path.size() < 2) return path;
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    length += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
  const int budget = max_poses - static_cast<int>(path.size());
  if (budget > 0 && length / spacing > budget) spacing = length / budget;
  std::vector<Pose> out{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Pose& a = path[k - 1];
    const Pose& b = path[k];
    const int pieces =
        budget > 0 ? std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / spacing - 1e-9))) : 1;
    const double turn = std::remainder(b.theta - a.theta, 2 * M_PI);
    for (int j = 1; j < pieces; ++j) {
      const double s = static_cast<double>(j) / pieces;
      out.push_back({a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.theta + s * turn});
    }
    out.push_back(b);
  }
  return out;
}

void RefineOptions::validate() const {
  for (const auto& [value, field] :
       {std::pair{spacing, "spacing"}, {trust_radius, "trust_radius"}, {check_step, "check_step"}}) {
    require_finite(value, field);
    require_positive(value, field);
  }
  require_at_least(max_waypoints, 3, "max_waypoints");
  require_finite_at_least(margin, 0.0, "margin");
  require_finite_at_least(smoothness, 0.0, "smoothness");
  require_finite_at_least(max_segment, 1.0, "max_segment");
  require_at_least(max_iterations, 1, "max_iterations");
}

RefineResult refine_path(const CostField& field, const CollisionWorld& world, const std::vector<Pose>& path,
                         const RefineOptions& options) {
  if (path.size() < 2) throw Error("", "path", "expected at least 2 waypoints to refine");
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  RefineResult result;
  result.path = path;
  result.cost = path_cost(field, positions(path));
  auto finish = [&](RefineStatus status) {
    result.status = status;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  const std::vector<Pose> dense = resample(path, options.spacing, options.max_waypoints);
  double longest = 0.0;  // the resampled spacing (it grows when max_waypoints binds)
  for (std::size_t k = 1; k < dense.size(); ++k)
    longest = std::max(longest, std::hypot(dense[k].x - dense[k - 1].x, dense[k].y - dense[k - 1].y));
  if (dense.size() < 3) return finish(RefineStatus::NothingToRefine);

  // A segment between two waypoints that each keep the margin can still clip a
  // corner; each retry doubles the margin before giving up.
  double margin = options.margin;
  for (int attempt = 0; attempt < 3; ++attempt, margin = std::max(2.0 * margin, 0.05)) {
    const RefinementProblem problem(field, world, dense, options.smoothness, margin, options.trust_radius,
                                    options.max_segment * std::max(longest, options.spacing));
    Ipopt::SmartPtr<IpoptAdapter> nlp = new IpoptAdapter(problem);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetStringValue("hessian_approximation", "exact");
    app->Options()->SetIntegerValue("max_iter", options.max_iterations);
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");  // no banner
    app->Options()->SetNumericValue("tol", 1e-5);
    app->Options()->SetNumericValue("acceptable_tol", 1e-3);
    app->Options()->SetIntegerValue("acceptable_iter", 5);
    if (app->Initialize() != Ipopt::Solve_Succeeded) return finish(RefineStatus::IpoptUnavailable);
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    result.ipopt_status = static_cast<int>(status);
    if (IsValid(app->Statistics())) result.iterations += app->Statistics()->IterationCount();
    // An iterate at the iteration or time limit is still a candidate: the dense
    // re-verification and the cost comparison below decide whether it is used.
    const std::optional<RefineStatus> accepted = accepted_status(status);
    if (!accepted) return finish(RefineStatus::IpoptFailed);
    std::vector<Pose> refined = problem.path(nlp->solution());
    if (!path_valid(world, refined, options.check_step)) continue;
    const double cost = path_cost(field, positions(refined));
    if (!(cost <= result.cost)) return finish(RefineStatus::NoCostGain);
    result.path = std::move(refined);
    result.cost = cost;
    return finish(*accepted);
  }
  return finish(RefineStatus::TouchesObstacle);
}

bool RefineResult::refined() const {
  return status == RefineStatus::Converged || status == RefineStatus::AcceptableLevel ||
         status == RefineStatus::IterationLimit || status == RefineStatus::TimeLimit;
}

std::string RefineResult::message() const {
  switch (status) {
    case RefineStatus::Converged:
      return "converged";
    case RefineStatus::AcceptableLevel:
      return "converged to an acceptable level";
    case RefineStatus::IterationLimit:
      return "Ipopt reached its iteration limit";
    case RefineStatus::TimeLimit:
      return "Ipopt reached its time limit";
    case RefineStatus::NothingToRefine:
      return "nothing to refine: the path has no interior waypoints";
    case RefineStatus::IpoptUnavailable:
      return "Ipopt failed to initialise; kept the unrefined path";
    case RefineStatus::IpoptFailed:
      return ipopt_failure_text(static_cast<Ipopt::ApplicationReturnStatus>(ipopt_status)) +
             "; kept the unrefined path";
    case RefineStatus::TouchesObstacle:
      return "the refined path touches an obstacle between waypoints; kept the unrefined path";
    case RefineStatus::NoCostGain:
      return "refinement did not lower the cost; kept the unrefined path";
    case RefineStatus::NotRun:
      return "refinement not run";
  }
  return "unknown refinement status";
}

}  // namespace intent::planning
