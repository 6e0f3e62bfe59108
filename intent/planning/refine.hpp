#pragma once
// Trajectory refinement by Ipopt (DESIGN §7): the waypoints of a planned path
// move to lower the integrated cost, held clear of every obstacle by FCL
// signed-distance constraints, and the result is re-verified densely before it
// is trusted. Headings (θ) stay as planned: only positions are optimised.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/planning/collision.hpp"
#include "intent/planning/cost_field.hpp"

namespace intent::planning {

struct RefineOptions {
  double spacing = 0.25;      ///< cells between the resampled waypoints (at most; at most max_waypoints of them)
  int max_waypoints = 240;    ///< start and goal included
  double margin = 0.06;       ///< cells: every interior waypoint keeps d(x_i) >= margin (doubled on each of 2 retries);
                              // with max_segment 1.25 a disc of radius >= 0.2 cannot clip a corner between waypoints
  double max_segment = 1.25;  ///< × the resampled spacing: the longest segment allowed
  double trust_radius = 1.0;  ///< cells each waypoint may move, per axis
  double smoothness = 0.05;   ///< λ of the second-difference term
  int max_iterations = 150;   ///< Ipopt iterations per attempt; the last iterate is still a candidate
  /// Cells between the poses of the dense re-verification (at most 0.02 is used: CollisionWorld::motion_valid);
  /// converged paths keep the margin at their waypoints and may pass within a hundredth of a cell between them.
  double check_step = 0.01;

  /// Throws intent::Error naming the first field out of range: spacing, trust_radius or check_step
  /// not positive and finite, max_waypoints < 3, margin or smoothness negative or not finite,
  /// max_segment < 1 or not finite, max_iterations < 1.
  void validate() const;
};

/// The nonlinear program of DESIGN §7 over the interior waypoints
/// z = (x_1, y_1, ..., x_{M-1}, y_{M-1}) of a path x_0 .. x_M whose endpoints are fixed:
///   f(z) = Σ_i ½(c(x_i) + c(x_{i+1})) ℓ_i + λ Σ_i |x_{i+1} − 2x_i + x_{i−1}|²,
///   ℓ_i = sqrt(|x_{i+1} − x_i|² + δ²),  δ = 1e-6 (smooth where two waypoints meet).
/// Each waypoint stays in a box of half-width `trust_radius` around where it
/// started (and on the plane). Constraints, rows in this order, their number
/// and sparsity fixed for the problem:
///   clearance rows: d_k(x_i, θ_i) >= margin, FCL signed distance to obstacle k,
///     one row per (waypoint, obstacle) pair that the trust box can bring within
///     the margin (d_k is 1-Lipschitz in translation, so the others never bind);
///     per obstacle, not the minimum over obstacles, so each row is C¹;
///   segment rows: |x_{i+1} − x_i|² <= max_segment², i = 0 .. M−1, so that
///     waypoints cannot bunch up in cheap regions and leave long segments
///     through obstacles.
/// The trapezoid rule (rather than DESIGN's c(x_i)|x_{i+1} − x_i|) keeps f the
/// same quadrature as the planners' path_cost.
class RefinementProblem {
 public:
  /// `path` has at least 2 poses; its first and last positions are the fixed endpoints.
  /// Keeps references to `field` and `world`, which must outlive the problem.
  RefinementProblem(const CostField& field, const CollisionWorld& world, std::vector<Pose> path, double smoothness,
                    double margin, double trust_radius, double max_segment);

  int variables() const { return 2 * interior(); }
  int interior() const { return static_cast<int>(path_.size()) - 2; }
  int segments() const { return static_cast<int>(path_.size()) - 1; }
  int clearance_rows() const { return static_cast<int>(pairs_.size()); }
  int constraint_rows() const { return clearance_rows() + segments(); }
  /// The interior positions of the path given at construction.
  Eigen::VectorXd initial() const;
  /// Variable bounds (the trust box, clipped to the plane) and constraint bounds.
  void bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
              Eigen::VectorXd& g_upper) const;
  /// f(z), and ∇f into `gradient` (size variables()) when not null.
  double objective(const Eigen::VectorXd& z, Eigen::VectorXd* gradient = nullptr) const;
  /// (row, column) of each structurally non-zero Jacobian entry, in the order
  /// constraints() writes their values.
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const;
  /// g(z) (size constraint_rows()), and the Jacobian's values in
  /// jacobian_structure() order into `jacobian` when not null.
  Eigen::VectorXd constraints(const Eigen::VectorXd& z, std::vector<double>* jacobian = nullptr) const;
  /// (row, column), row >= column, of each structurally non-zero entry of the
  /// lower triangle of the Lagrangian's Hessian, in the order
  /// lagrangian_hessian() writes them: for each interior waypoint, its own
  /// 2 × 2 block's (x, x), (y, x), (y, y), then its blocks with the waypoints
  /// one and two before it (x-x, x-y, y-x, y-y), where those are interior.
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const;
  /// The lower triangle of sigma · ∇²f(z) + Σ_r lambda[r] · ∇²g_r(z), lambda
  /// one multiplier per constraint row, into `values` in hessian_structure()
  /// order. Exact for f and the segment rows; the clearance rows' curvature
  /// is left out (it is zero while a waypoint's nearest obstacle feature is a
  /// face, and Ipopt needs only a Hessian good enough for Newton steps).
  void lagrangian_hessian(const Eigen::VectorXd& z, double sigma, const double* lambda,
                          std::vector<double>& values) const;
  /// The full path for z: the fixed endpoints around z's waypoints, headings as given.
  std::vector<Pose> path(const Eigen::VectorXd& z) const;

 private:
  Eigen::Vector2d point(const Eigen::VectorXd& z, int i) const;
  const CostField& field_;
  const CollisionWorld& world_;
  std::vector<Pose> path_;
  double smoothness_, margin_, trust_radius_, max_segment_;
  std::vector<std::pair<int, int>> pairs_;  ///< (waypoint, obstacle) of each clearance row
};

/// How a refinement ended. The first four accept Ipopt's last iterate (the
/// path is refined); the others keep the input path.
enum class RefineStatus {
  Converged,         ///< Ipopt met its tolerance
  AcceptableLevel,   ///< Ipopt stopped at an acceptable point
  IterationLimit,    ///< Ipopt's iteration limit; the iterate passed the checks
  TimeLimit,         ///< Ipopt's time limit; the iterate passed the checks
  NothingToRefine,   ///< the resampled path has no interior waypoints
  IpoptUnavailable,  ///< Ipopt failed to initialise
  IpoptFailed,       ///< Ipopt stopped with another status (RefineResult::ipopt_status)
  TouchesObstacle,   ///< every attempt's iterate failed the dense collision check
  NoCostGain,        ///< the iterate was not cheaper than the input
  NotRun,            ///< no refinement has filled this result
};

struct RefineResult {
  RefineStatus status = RefineStatus::NotRun;
  std::vector<Pose> path;  ///< the refined path, or the input path unchanged
  double cost = 0.0;       ///< path_cost of `path`
  int iterations = 0;      ///< Ipopt's, over every attempt
  double seconds = 0.0;
  int ipopt_status = 0;  ///< Ipopt's ApplicationReturnStatus of the last attempt
  /// Whether `path` is Ipopt's (true) or the input (false).
  bool refined() const;
  /// For the user: what Ipopt or the re-verification said.
  std::string message() const;
};

/// `path` resampled at `options.spacing`, then optimised by Ipopt (the
/// Lagrangian's Hessian, RefinementProblem::lagrangian_hessian; exact sparse Jacobian). Ipopt's last iterate is
/// accepted when Ipopt converged, stopped at an acceptable point, or reached its iteration or time limit, and the
/// iterate passes a dense FCL check at `options.check_step` of every segment and has a path_cost no higher than the
/// input's; a failed collision check retries with a doubled margin (3 attempts in all). Otherwise the input path is
/// returned with the status saying why. Throws intent::Error for a path of fewer than 2 poses or out-of-range options;
/// never for an optimisation that fails.
RefineResult refine_path(const CostField& field, const CollisionWorld& world, const std::vector<Pose>& path,
                         const RefineOptions& options = {});

/// Poses at most `spacing` apart along `path` (straight segments, θ interpolated
/// the short way), keeping every original pose; at most `max_poses` in all (the
/// spacing grows when needed).
std::vector<Pose> resample(const std::vector<Pose>& path, double spacing, int max_poses);

/// The positions of `path`.
std::vector<Eigen::Vector2d> positions(const std::vector<Pose>& path);

/// True when every segment of `path` is valid under FCL checks at most `step` apart.
bool path_valid(const CollisionWorld& world, const std::vector<Pose>& path, double step = 0.05);

}  // namespace intent::planning
