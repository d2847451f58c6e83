#pragma once
// How a time stepper solves the nonlinear system of one step (DESIGN.md 3): one interface for
// the monolithic Newton solve of the whole system (MonolithicStepSolver, the main path) and the
// reference study's partitioned iteration (solvers/partitioned_step_solver.hpp), so the two
// are compared on the same problem by the same integrator.

#include "solvers/newton_solver.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

struct StepSolveSummary {
  // Monolithic: the Newton solve. Partitioned: the counters and times summed over every
  // sub-solve, status and message of the step as a whole, the norms of the last sub-solve.
  NewtonSummary newton;
  int partition_iterations = 0;             // 0 for a monolithic solve
  std::vector<double> interface_changes_m;  // per partition iteration (partitioned only)
  bool converged() const { return newton.converged(); }
};

class StepSolver {
 public:
  virtual ~StepSolver() = default;
  // Solves the step system (its time level already set) from the initial guess x, updated in
  // place. A non-converged summary is a failed step the caller retries (e.g. smaller).
  virtual StepSolveSummary solve(Eigen::VectorXd& x) = 0;
};

// The whole step system in one Newton solve; the NewtonSolver must already be bound to it.
class MonolithicStepSolver final : public StepSolver {
 public:
  explicit MonolithicStepSolver(NewtonSolver& newton) : newton_(newton) {}
  StepSolveSummary solve(Eigen::VectorXd& x) override {
    StepSolveSummary s;
    s.newton = newton_.solve(x);
    return s;
  }

 private:
  NewtonSolver& newton_;
};

}  // namespace opshock
