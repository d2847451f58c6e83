#pragma once
// The one Newton solver of opshock. It solves r(x) = 0 for any NonlinearSystem with the analytic
// Jacobian and a backtracking line search. Each step J dx = -r is solved either directly with a
// sparse LU factorization (refactored every iteration, or reused over several iterations and
// solves as a modified Newton with escalation reuse -> refactor when the residual stops falling
// fast enough), or by GMRES on the current Jacobian right-preconditioned by a kept, possibly
// stale, factorization that is refactored when GMRES needs too many iterations (as SUNDIALS
// CVODE/IDA lag their preconditioners; Brown & Saad 1990, SIAM J. Sci. Stat. Comput. 11(3)).

#include "core/nonlinear_system.hpp"
#include "solvers/gmres.hpp"
#include "solvers/linear_solver.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace opshock {

struct NewtonOptions {
  int max_iterations = 30;
  // Steps taken before the residual test may end a solve. A time step's Newton takes at least
  // one (case_setup): a predictor that happens to meet a loose tolerance is still corrected,
  // so the stepper's error estimate (corrector minus predictor) does not read zero. From a
  // point already within the tolerance the full step is taken without the line search's
  // decrease test, and kept when its residual is within the tolerance too.
  int min_iterations = 0;
  // Converged when max_i |r_i| / residual_scale_i <= residual_tolerance, ...
  double residual_tolerance = 1e-8;
  // ... or after a full (undamped) step with max_i |dx_i| / max(unknown_scale_i, |x_i|) below
  // step_tolerance.
  double step_tolerance = 1e-10;
  LinearSolverKind linear_solver = LinearSolverKind::kUmfpack;

  // Backtracking line search on the scaled residual norm: accept step fraction a when
  // ||r(x + a dx)|| <= (1 - armijo * a) ||r(x)||, else a *= backtrack_factor.
  int max_backtracks = 10;
  double armijo = 1e-4;
  double backtrack_factor = 0.5;

  // Factorization reuse: keep one factorization while every iteration achieves
  // ||r_new|| <= reuse_max_ratio ||r_old||, for at most max_reuse_iterations iterations;
  // otherwise (or when the stale step fails the line search) refactor at the current x.
  bool reuse_factorization = false;
  int max_reuse_iterations = 6;
  double reuse_max_ratio = 0.3;
  // Also start a solve with the previous solve's factorization (time stepping).
  bool reuse_across_solves = false;

  // kKrylov: every step is J dx = -r with J at the current x, solved by restarted GMRES
  // right-preconditioned by the kept factorization, which is kept across iterations and solves
  // (whatever reuse_factorization and reuse_across_solves say: a stale preconditioner costs
  // Krylov iterations, never accuracy) and refactored (a direct step at the current x) when
  //  - there is none (the first solve, after bind() or a failure),
  //  - GMRES does not converge within krylov_max_iterations (then at once),
  //  - a GMRES solve needed more than krylov_refactor_iterations (before the next step), or
  //  - a Krylov step fails the line search (then at once).
  // GMRES stops when ||W (J dx + r)||_2 <= max(krylov_absolute_fraction * residual_tolerance,
  // krylov_forcing * ||W r||_2), W the inverse residual scales: the linear residual left is
  // below the Newton tolerance, so Newton takes the direct path's iterations.
  LinearIteration linear_iteration = LinearIteration::kDirect;
  int krylov_restart = 10;
  int krylov_max_iterations = 30;
  int krylov_refactor_iterations = 8;
  double krylov_absolute_fraction = 0.1;
  double krylov_forcing = 1e-10;

  void validate() const;  // throws std::invalid_argument naming the bad field and value
};

enum class NewtonStatus {
  kConverged,
  kMaxIterations,
  kLinearSolverFailure,  // singular or failed factorization / solve
  kLineSearchFailure,    // no step fraction reduced the residual, even with a fresh Jacobian
  kNonFiniteResidual,    // r(x0) is not finite
};
std::string to_string(NewtonStatus status);

enum class ConvergenceCriterion { kNone, kResidual, kStep };
std::string to_string(ConvergenceCriterion criterion);

struct NewtonSummary {
  NewtonStatus status = NewtonStatus::kMaxIterations;
  ConvergenceCriterion criterion = ConvergenceCriterion::kNone;
  int iterations = 0;             // Newton steps taken
  int residual_evaluations = 0;
  int jacobian_evaluations = 0;
  int factorizations = 0;
  int linear_solves = 0;      // Newton steps J dx = -r solved (directly or by GMRES)
  int krylov_solves = 0;      // of which by GMRES (kKrylov), converged or not
  int krylov_iterations = 0;  // GMRES iterations (= preconditioner applications), summed
  int backtracks = 0;
  std::vector<double> residual_norms;  // scaled max norm at x0, x1, ...
  std::vector<double> step_norms;      // scaled max norm of each accepted step
  std::vector<double> step_fractions;  // line-search fraction of each accepted step
  double assembly_time_s = 0.0;        // residual and Jacobian evaluations
  double analysis_time_s = 0.0;
  double factorization_time_s = 0.0;
  double solve_time_s = 0.0;           // direct solves and preconditioner applications
  double krylov_time_s = 0.0;          // GMRES, its preconditioner applications included
  double total_time_s = 0.0;
  std::string message;                 // why it stopped, with the linear solver's words

  bool converged() const { return status == NewtonStatus::kConverged; }
  double final_residual_norm() const {
    return residual_norms.empty() ? 0.0 : residual_norms.back();
  }
  std::string report() const;  // multi-line, human-readable
};

class NewtonSolver {
 public:
  explicit NewtonSolver(const NewtonOptions& options = {});

  // Builds the system's Jacobian pattern (once) and keeps the system for solve(). Binding a
  // new system resets the pattern; the linear solver re-analyses only if the pattern differs.
  void bind(NonlinearSystem& system);

  // Solves from the initial guess x (updated in place). Requires bind().
  NewtonSummary solve(Eigen::VectorXd& x);

  // Drops any kept factorization (e.g. after the system's coefficients jumped).
  void invalidate_factorization() { have_factorization_ = false; }

  const NewtonOptions& options() const { return options_; }
  void set_options(const NewtonOptions& options);
  // Cumulative over every solve since construction.
  const LinearSolverStats& linear_solver_stats() const { return linear_solver_->stats(); }
  const CscMatrix& jacobian() const { return jacobian_; }

 private:
  // The state of one solve() between its steps.
  struct Iterate {
    Eigen::VectorXd x, r;         // the current point and r(x)
    double r_norm = 0.0;          // scaled_residual_norm(r)
    bool jacobian_current = false;  // jacobian_ holds dr/dx at x
    int uses_of_factorization = 0;  // linear solves with the kept factorization
  };
  // The outcome of newton_direction().
  struct Direction {
    bool ok = false;     // false: the factorization or solve failed (last_error() says why)
    bool fresh = false;  // solved with a factorization of the Jacobian at x
    bool krylov = false;  // solved by GMRES
  };
  // Whether each line-search trial evaluates the Jacobian at its point besides the residual.
  enum class TrialJacobian { kSkip, kEvaluate };
  // Where a line search starts: outside the residual tolerance (backtracking on the Armijo
  // test), or within it, where only min_iterations asks for the step (the full step alone,
  // accepted when it meets the tolerance too).
  enum class SearchStart { kOutsideTolerance, kWithinTolerance };
  // The outcome of line_search().
  struct LineSearch {
    bool accepted = false;  // the Armijo test held at alpha
    double alpha = 1.0;     // the last fraction tried
    double trial_norm = 0.0;
    int backtracks = 0;
  };

  double scaled_residual_norm(const Eigen::VectorXd& r) const;
  double scaled_step_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& dx) const;
  // r(p) into res, and dr/dp into jacobian_ when with_jacobian; counted and timed in summary.
  void evaluate(const Eigen::VectorXd& p, Eigen::VectorXd& res, bool with_jacobian,
                NewtonSummary& summary);
  // Whether the next direction may use the kept factorization instead of refactoring.
  bool may_reuse_factorization(const Iterate& it) const;
  // kKrylov: dx by GMRES on jacobian_ (current at it.x) preconditioned by the kept
  // factorization; dx is unusable unless the result converged.
  GmresSummary krylov_direction(const Iterate& it, Eigen::VectorXd& dx, NewtonSummary& summary);
  // dx with J dx = -r: by krylov_direction() when kKrylov keeps a factorization and GMRES
  // converges; else refactors at it.x (evaluating J there first if not current) unless the
  // kept factorization may be reused, then solves. On failure no factorization is kept.
  Direction newton_direction(Iterate& it, Eigen::VectorXd& dx, NewtonSummary& summary);
  // Backtracking from the full step: the first fraction alpha = backtrack_factor^k,
  // k <= max_backtracks, with ||r(x + alpha dx)|| <= (1 - armijo alpha) ||r(x)||, the trial
  // point projected; x_trial_ and r_trial_ hold the last trial (with its Jacobian in jacobian_
  // for TrialJacobian::kEvaluate). From SearchStart::kWithinTolerance: the full step alone,
  // accepted when it meets the tolerance too.
  LineSearch line_search(const Iterate& it, const Eigen::VectorXd& dx, TrialJacobian jacobian,
                         SearchStart start, NewtonSummary& summary);
  // Why a solve ends: its status, the criterion met (kNone unless converged) and the message.
  struct Stop {
    NewtonStatus status;
    ConvergenceCriterion criterion;
    std::string message;
  };
  // Sizes the work vectors and evaluates r at x into it (and J, unless a kept factorization
  // serves the direct path), with its scaled norm recorded in summary.
  void start_iterate(const Eigen::VectorXd& x, Iterate& it, NewtonSummary& summary);
  // The test at the current point, `start` saying whether its residual is within tolerance:
  // converged by the residual criterion once min_iterations are done, or stopped at
  // max_iterations; nullopt to take another step.
  std::optional<Stop> test_point(SearchStart start, const NewtonSummary& summary) const;
  // After a line search that met no sufficient decrease: converged within tolerance (the
  // step min_iterations asked for counts), converged by the step criterion when a fresh
  // direction's full step is negligible, a line-search failure, or nullopt when the direction
  // came from a kept factorization, which is dropped so the caller retries the iteration.
  std::optional<Stop> after_rejected_search(Iterate& it, const Eigen::VectorXd& dx,
                                            const Direction& d, const LineSearch& ls,
                                            SearchStart start, NewtonSummary& summary);
  // Moves it to the line search's trial point and records the step in summary; converged by
  // the step criterion on a full step below step_tolerance, else nullopt, after dropping a
  // reused factorization whose residual ratio exceeded reuse_max_ratio.
  std::optional<Stop> accept_trial(Iterate& it, const Eigen::VectorXd& dx, const LineSearch& ls,
                                   TrialJacobian trial_jacobian, NewtonSummary& summary);
  // Copies the summary's counters and times from the linear solver's since `before`.
  NewtonSummary& finish(NewtonSummary& summary, NewtonStatus status, const std::string& message,
                        const LinearSolverStats& before,
                        std::chrono::steady_clock::time_point start) const;

  NewtonOptions options_;
  std::unique_ptr<SparseLinearSolver> linear_solver_;
  NonlinearSystem* system_ = nullptr;
  CscMatrix jacobian_;
  Eigen::VectorXd residual_scale_inverse_;
  Eigen::VectorXd unknown_scale_;
  bool have_factorization_ = false;
  int border_size_ = 0;  // the bound system's dense border (see BorderedSolver)
  Eigen::VectorXd x_trial_, r_trial_;  // line-search work vectors
};

}  // namespace opshock
