#pragma once
// The reference study's partitioned coupling scheme (Bhargava & Bogy, section 2.2.3, figure
// 10) as a step solver, kept to be measured against the monolithic solve (DESIGN.md 3). In
// each step, from the predictor:
//   1. the first block (the air bearing: pressures and the loads they and the contact put on
//      the slider) is solved with the interface unknowns (the relative attitude the gap sees,
//      and its rate) frozen at their current guess;
//   2. the second block (the structures: modal coordinates and velocities, slider and disk
//      attitudes, relative attitude and rate) is solved with the first block's result (the
//      loads) frozen;
//   3. if the interface unknowns changed by less than the tolerance (max over them of
//      |change| times its length, so metres: z as is, angles times the slider's half length)
//      the step is solved, otherwise back to 1 with the new guess.
// Both blocks are SubsystemViews of the one step system, each solved by its own instance of
// the one NewtonSolver (each view's pattern built and analysed once). No convergence within
// max_iterations, a diverging iteration or a failed sub-solve is a failed step: the integrator
// retries smaller. The iteration contracts only for small steps (the air bearing's stiffness
// and squeeze damping against the slider's inertia, roughly (k h^2 + c h) / m < 1).

#include "solvers/newton_solver.hpp"
#include "solvers/step_solver.hpp"
#include "solvers/subsystem_view.hpp"

#include <string>
#include <vector>

namespace opshock {

struct PartitionedOptions {
  double tolerance_m = 1e-12;  // on the weighted interface change (solver.partition_tolerance_m)
  int max_iterations = 50;     // solver.partition_max_iterations
  // The step fails early once the change has grown this many iterations in a row (the
  // iteration diverges: the step is beyond its contraction); 0 never stops early.
  int max_growing_iterations = 3;
  void validate() const;       // std::invalid_argument naming the bad field and value
};

// The two blocks of the unknowns (disjoint, together all of them, each strictly increasing)
// and the interface: unknowns of the second block the first one sees frozen, whose change
// decides convergence, each weighted by a length (1 for a displacement in m, the lever arm
// in m for an angle).
struct Partition {
  std::vector<int> first;
  std::vector<int> second;
  std::vector<int> interface;
  std::vector<double> interface_length_m;
  std::string first_name = "first block", second_name = "second block";  // for messages
};

class PartitionedStepSolver final : public StepSolver {
 public:
  // `system` must outlive the solver. `newton` configures both sub-solves.
  PartitionedStepSolver(NonlinearSystem& system, const Partition& partition,
                        const NewtonOptions& newton, const PartitionedOptions& options);

  StepSolveSummary solve(Eigen::VectorXd& x) override;

  const SubsystemView& first_view() const { return first_view_; }
  const SubsystemView& second_view() const { return second_view_; }

 private:
  Partition partition_;
  PartitionedOptions options_;
  SubsystemView first_view_, second_view_;
  NewtonSolver first_newton_, second_newton_;
};

}  // namespace opshock
