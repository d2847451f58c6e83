#include "solvers/partitioned_step_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

const Partition& checked(const Partition& p, int size) {
  std::vector<int> owner(static_cast<std::size_t>(size), 0);
  const auto mark = [&](const std::vector<int>& block, int id, const char* name) {
    for (std::size_t k = 0; k < block.size(); ++k) {
      const int i = block[k];
      if (i < 0 || i >= size || (k > 0 && i <= block[k - 1]) ||
          owner[static_cast<std::size_t>(i)] != 0) {
        std::ostringstream s;
        s << "Partition::" << name << ": unknown " << i
          << " is out of range, not increasing or in both blocks";
        throw std::invalid_argument(s.str());
      }
      owner[static_cast<std::size_t>(i)] = id;
    }
  };
  mark(p.first, 1, "first");
  mark(p.second, 2, "second");
  for (int i = 0; i < size; ++i)
    if (owner[static_cast<std::size_t>(i)] == 0)
      throw std::invalid_argument("Partition: unknown " + std::to_string(i) +
                                  " is in neither block");
  if (p.interface.empty() || p.interface.size() != p.interface_length_m.size())
    throw std::invalid_argument("Partition: one length per interface unknown, at least one");
  for (std::size_t k = 0; k < p.interface.size(); ++k) {
    const int i = p.interface[k];
    if (i < 0 || i >= size || owner[static_cast<std::size_t>(i)] != 2)
      throw std::invalid_argument("Partition::interface: unknown " + std::to_string(i) +
                                  " is not in the second block");
    if (!(p.interface_length_m[k] > 0.0) || !std::isfinite(p.interface_length_m[k]))
      throw std::invalid_argument("Partition::interface_length_m must be positive");
  }
  return p;
}

// Adds a sub-solve's counters and times to the step's.
void accumulate(const NewtonSummary& sub, NewtonSummary& total) {
  total.iterations += sub.iterations;
  total.residual_evaluations += sub.residual_evaluations;
  total.jacobian_evaluations += sub.jacobian_evaluations;
  total.factorizations += sub.factorizations;
  total.linear_solves += sub.linear_solves;
  total.krylov_solves += sub.krylov_solves;
  total.krylov_iterations += sub.krylov_iterations;
  total.backtracks += sub.backtracks;
  total.assembly_time_s += sub.assembly_time_s;
  total.analysis_time_s += sub.analysis_time_s;
  total.factorization_time_s += sub.factorization_time_s;
  total.solve_time_s += sub.solve_time_s;
  total.krylov_time_s += sub.krylov_time_s;
}

}  // namespace

void PartitionedOptions::validate() const {
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    std::ostringstream s;
    s << "PartitionedOptions::tolerance_m = " << tolerance_m << ": must be positive and finite";
    throw std::invalid_argument(s.str());
  }
  if (max_iterations < 1)
    throw std::invalid_argument("PartitionedOptions::max_iterations = " +
                                std::to_string(max_iterations) + ": must be >= 1");
  if (max_growing_iterations < 0)
    throw std::invalid_argument("PartitionedOptions::max_growing_iterations = " +
                                std::to_string(max_growing_iterations) + ": must be >= 0");
}

PartitionedStepSolver::PartitionedStepSolver(NonlinearSystem& system,
                                             const Partition& partition,
                                             const NewtonOptions& newton,
                                             const PartitionedOptions& options)
    : partition_(checked(partition, system.size())),
      options_(options),
      first_view_(system, partition.first),
      second_view_(system, partition.second),
      first_newton_(newton),
      second_newton_(newton) {
  options_.validate();
  first_newton_.bind(first_view_);
  second_newton_.bind(second_view_);
}

StepSolveSummary PartitionedStepSolver::solve(Eigen::VectorXd& x) {
  const auto start = std::chrono::steady_clock::now();
  StepSolveSummary step;
  NewtonSummary& total = step.newton;
  const std::size_t ni = partition_.interface.size();
  std::vector<double> guess(ni);

  const auto finish = [&](NewtonStatus status, const std::string& message) {
    total.status = status;
    total.criterion = status == NewtonStatus::kConverged ? ConvergenceCriterion::kStep
                                                         : ConvergenceCriterion::kNone;
    total.message = message;
    total.total_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return step;
  };
  // One block's Newton solve with the rest of x frozen; false (and the step's status) if it
  // failed.
  const auto solve_block = [&](SubsystemView& view, NewtonSolver& newton,
                               const std::string& name) {
    view.set_frozen_state(x);
    Eigen::VectorXd xb = view.gather(x);
    const NewtonSummary sub = newton.solve(xb);
    accumulate(sub, total);
    total.residual_norms = sub.residual_norms;
    total.step_norms = sub.step_norms;
    total.step_fractions = sub.step_fractions;
    if (!sub.converged()) {
      finish(sub.status, "partition iteration " + std::to_string(step.partition_iterations) +
                             ", " + name + " solve: " + to_string(sub.status) +
                             (sub.message.empty() ? "" : " (" + sub.message + ")"));
      return false;
    }
    view.scatter(xb, x);
    return true;
  };

  int growing = 0;  // consecutive iterations whose change exceeded the previous one's
  for (int k = 1; k <= options_.max_iterations; ++k) {
    step.partition_iterations = k;
    for (std::size_t i = 0; i < ni; ++i) guess[i] = x[partition_.interface[i]];
    if (!solve_block(first_view_, first_newton_, partition_.first_name)) return step;
    if (!solve_block(second_view_, second_newton_, partition_.second_name)) return step;
    double change = 0.0;
    for (std::size_t i = 0; i < ni; ++i)
      change = std::max(change, std::abs(x[partition_.interface[i]] - guess[i]) *
                                    partition_.interface_length_m[i]);
    step.interface_changes_m.push_back(change);
    if (change <= options_.tolerance_m) return finish(NewtonStatus::kConverged, "");
    const std::size_t n = step.interface_changes_m.size();
    growing = n >= 2 && change > step.interface_changes_m[n - 2] ? growing + 1 : 0;
    if (!std::isfinite(change) ||
        (options_.max_growing_iterations > 0 && growing >= options_.max_growing_iterations))
      break;
  }
  std::ostringstream s;
  s << "the partition iteration " << (growing > 0 ? "diverged" : "did not converge") << " in "
    << step.partition_iterations << " iterations: the interface changed by "
    << step.interface_changes_m.back() << " m in the last one (tolerance "
    << options_.tolerance_m << " m)";
  return finish(NewtonStatus::kMaxIterations, s.str());
}

}  // namespace opshock
