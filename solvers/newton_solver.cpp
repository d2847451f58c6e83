#include "solvers/newton_solver.hpp"

#include "core/option_check.hpp"
#include "core/scoped_timer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace opshock {

namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  require_option(ok, "NewtonOptions", field, value, rule);
}

}  // namespace

void NewtonOptions::validate() const {
  require(max_iterations >= 1, "max_iterations", max_iterations, ">= 1");
  require(residual_tolerance > 0.0, "residual_tolerance", residual_tolerance, "> 0");
  require(min_iterations >= 0 && min_iterations <= max_iterations, "min_iterations",
          min_iterations, "in [0, max_iterations]");
  require(step_tolerance >= 0.0, "step_tolerance", step_tolerance, ">= 0");
  require(max_backtracks >= 0, "max_backtracks", max_backtracks, ">= 0");
  require(armijo >= 0.0 && armijo < 1.0, "armijo", armijo, "in [0, 1)");
  require(backtrack_factor > 0.0 && backtrack_factor < 1.0, "backtrack_factor",
          backtrack_factor, "in (0, 1)");
  require(max_reuse_iterations >= 1, "max_reuse_iterations", max_reuse_iterations, ">= 1");
  require(reuse_max_ratio > 0.0 && reuse_max_ratio < 1.0, "reuse_max_ratio", reuse_max_ratio,
          "in (0, 1)");
  require(krylov_restart >= 1, "krylov_restart", krylov_restart, ">= 1");
  require(krylov_max_iterations >= 1, "krylov_max_iterations", krylov_max_iterations, ">= 1");
  require(krylov_refactor_iterations >= 0, "krylov_refactor_iterations",
          krylov_refactor_iterations, ">= 0");
  require(krylov_absolute_fraction >= 0.0 && krylov_absolute_fraction < 1.0,
          "krylov_absolute_fraction", krylov_absolute_fraction, "in [0, 1)");
  require(krylov_forcing >= 0.0 && krylov_forcing < 1.0, "krylov_forcing", krylov_forcing,
          "in [0, 1)");
}

std::string to_string(NewtonStatus status) {
  switch (status) {
    case NewtonStatus::kConverged: return "converged";
    case NewtonStatus::kMaxIterations: return "maximum iterations reached";
    case NewtonStatus::kLinearSolverFailure: return "linear solver failure";
    case NewtonStatus::kLineSearchFailure: return "line search failure";
    case NewtonStatus::kNonFiniteResidual: return "non-finite residual";
  }
  return "unknown";
}

std::string to_string(ConvergenceCriterion criterion) {
  switch (criterion) {
    case ConvergenceCriterion::kNone: return "none";
    case ConvergenceCriterion::kResidual: return "residual";
    case ConvergenceCriterion::kStep: return "step";
  }
  return "unknown";
}

std::string NewtonSummary::report() const {
  std::ostringstream out;
  out << "Newton: " << to_string(status);
  if (converged()) out << " (" << to_string(criterion) << " criterion)";
  out << " after " << iterations << " iterations; " << factorizations << " factorizations, "
      << linear_solves << " solves (" << krylov_solves << " by GMRES, " << krylov_iterations
      << " GMRES iterations), " << jacobian_evaluations << " Jacobians, "
      << residual_evaluations << " residuals, " << backtracks << " backtracks\n";
  out << "  residual norms:";
  for (double r : residual_norms) out << ' ' << r;
  out << "\n  time: assembly " << assembly_time_s << " s, analysis " << analysis_time_s
      << " s, factorization " << factorization_time_s << " s, solve " << solve_time_s
      << " s, GMRES " << krylov_time_s << " s, total " << total_time_s << " s";
  if (!message.empty()) out << "\n  " << message;
  return out.str();
}

NewtonSolver::NewtonSolver(const NewtonOptions& options) : options_(options) {
  options_.validate();
  linear_solver_ = make_linear_solver(options_.linear_solver);
}

void NewtonSolver::set_options(const NewtonOptions& options) {
  options.validate();
  if (options.linear_solver != options_.linear_solver) {
    linear_solver_ = make_linear_solver(options.linear_solver, border_size_);
    have_factorization_ = false;
  }
  options_ = options;
}

void NewtonSolver::bind(NonlinearSystem& system) {
  system_ = &system;
  if (system.dense_border_size() != border_size_) {
    border_size_ = system.dense_border_size();
    linear_solver_ = make_linear_solver(options_.linear_solver, border_size_);
  }
  jacobian_ = build_jacobian_pattern(system);
  const Eigen::VectorXd rs = system.residual_scale();
  const Eigen::VectorXd us = system.unknown_scale();
  if (rs.size() != system.size() || us.size() != system.size() || (rs.array() <= 0.0).any() ||
      (us.array() <= 0.0).any())
    throw std::invalid_argument("NewtonSolver::bind: the system's scales must be positive");
  residual_scale_inverse_ = rs.cwiseInverse();
  unknown_scale_ = us;
  have_factorization_ = false;
}

double NewtonSolver::scaled_residual_norm(const Eigen::VectorXd& r) const {
  const double norm = r.cwiseProduct(residual_scale_inverse_).lpNorm<Eigen::Infinity>();
  return std::isfinite(norm) ? norm : std::numeric_limits<double>::infinity();
}

double NewtonSolver::scaled_step_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& dx) const {
  return dx.cwiseQuotient(unknown_scale_.cwiseMax(x.cwiseAbs())).lpNorm<Eigen::Infinity>();
}

void NewtonSolver::evaluate(const Eigen::VectorXd& p, Eigen::VectorXd& res, bool with_jacobian,
                            NewtonSummary& summary) {
  ScopedTimer timer(summary.assembly_time_s);
  system_->evaluate(p, res, with_jacobian ? &jacobian_ : nullptr);
  ++summary.residual_evaluations;
  if (with_jacobian) ++summary.jacobian_evaluations;
}

bool NewtonSolver::may_reuse_factorization(const Iterate& it) const {
  return options_.linear_iteration == LinearIteration::kDirect &&
         options_.reuse_factorization && have_factorization_ &&
         it.uses_of_factorization < options_.max_reuse_iterations;
}

GmresSummary NewtonSolver::krylov_direction(const Iterate& it, Eigen::VectorXd& dx,
                                    NewtonSummary& summary) {
  ScopedTimer timer(summary.krylov_time_s);
  GmresOptions g;
  g.restart = options_.krylov_restart;
  g.max_iterations = options_.krylov_max_iterations;
  const double r_norm_2 = it.r.cwiseProduct(residual_scale_inverse_).norm();
  g.absolute_tolerance = std::max(options_.krylov_absolute_fraction * options_.residual_tolerance,
                                  options_.krylov_forcing * r_norm_2);
  g.relative_tolerance = 0.0;
  dx.setZero();
  const GmresSummary s = gmres(
      [this](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = jacobian_.multiply(in); },
      [this](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
        return linear_solver_->precondition(in, out);
      },
      -it.r, residual_scale_inverse_, dx, g);
  ++summary.krylov_solves;
  summary.krylov_iterations += s.iterations;
  return s;
}

NewtonSolver::Direction NewtonSolver::newton_direction(Iterate& it, Eigen::VectorXd& dx,
                                                       NewtonSummary& summary) {
  Direction d;
  if (options_.linear_iteration == LinearIteration::kKrylov && have_factorization_) {
    if (!it.jacobian_current) evaluate(it.x, it.r, true, summary);
    it.jacobian_current = true;
    const GmresSummary g = krylov_direction(it, dx, summary);
    if (g.converged()) {
      ++it.uses_of_factorization;
      ++summary.linear_solves;
      // A slow GMRES solve: the preconditioner has gone stale; refactor for the next step.
      if (g.iterations > options_.krylov_refactor_iterations) have_factorization_ = false;
      d.ok = d.krylov = true;
      return d;
    }
    have_factorization_ = false;  // GMRES did not converge: refactor at x now
  }
  d.fresh = !may_reuse_factorization(it);
  if (d.fresh) {
    if (!it.jacobian_current) evaluate(it.x, it.r, true, summary);
    if (linear_solver_->factorize(jacobian_) != FactorizationStatus::kSuccess) {
      have_factorization_ = false;
      return d;
    }
    have_factorization_ = true;
    it.uses_of_factorization = 0;
  }
  if (!linear_solver_->solve(-it.r, dx)) {
    have_factorization_ = false;
    return d;
  }
  ++it.uses_of_factorization;
  ++summary.linear_solves;
  d.ok = true;
  return d;
}

NewtonSolver::LineSearch NewtonSolver::line_search(const Iterate& it, const Eigen::VectorXd& dx,
                                                   TrialJacobian jacobian, SearchStart start,
                                                   NewtonSummary& summary) {
  const bool within = start == SearchStart::kWithinTolerance;
  const bool with_jacobian = jacobian == TrialJacobian::kEvaluate;
  LineSearch ls;
  const auto sufficient = [&](double alpha, double norm) {
    return norm <= (1.0 - options_.armijo * alpha) * it.r_norm ||
           (within && norm <= options_.residual_tolerance);
  };
  for (;;) {
    x_trial_ = it.x + ls.alpha * dx;
    system_->project(x_trial_);
    evaluate(x_trial_, r_trial_, with_jacobian, summary);
    ls.trial_norm = scaled_residual_norm(r_trial_);
    if (within || sufficient(ls.alpha, ls.trial_norm) ||
        ls.backtracks == options_.max_backtracks)
      break;
    ++ls.backtracks;
    ls.alpha *= options_.backtrack_factor;
  }
  ls.accepted = sufficient(ls.alpha, ls.trial_norm);
  return ls;
}

NewtonSummary& NewtonSolver::finish(NewtonSummary& summary, NewtonStatus status,
                                    const std::string& message, const LinearSolverStats& before,
                                    std::chrono::steady_clock::time_point start) const {
  summary.status = status;
  summary.message = message;
  const LinearSolverStats& s = linear_solver_->stats();
  summary.factorizations = s.factorizations - before.factorizations;
  summary.analysis_time_s = s.analysis_time_s - before.analysis_time_s;
  summary.factorization_time_s = s.factorization_time_s - before.factorization_time_s;
  summary.solve_time_s = s.solve_time_s - before.solve_time_s;
  summary.total_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void NewtonSolver::start_iterate(const Eigen::VectorXd& x, Iterate& it, NewtonSummary& summary) {
  const auto n = x.size();
  it.x = x;
  it.r.resize(n);
  x_trial_.resize(n);
  r_trial_.resize(n);
  it.jacobian_current =
      !have_factorization_ || options_.linear_iteration == LinearIteration::kKrylov;
  evaluate(it.x, it.r, it.jacobian_current, summary);
  it.r_norm = scaled_residual_norm(it.r);
  summary.residual_norms.push_back(it.r_norm);
}

std::optional<NewtonSolver::Stop> NewtonSolver::test_point(SearchStart start,
                                                           const NewtonSummary& summary) const {
  if (start == SearchStart::kWithinTolerance && summary.iterations >= options_.min_iterations)
    return Stop{NewtonStatus::kConverged, ConvergenceCriterion::kResidual, ""};
  if (summary.iterations >= options_.max_iterations)
    return Stop{NewtonStatus::kMaxIterations, ConvergenceCriterion::kNone, ""};
  return std::nullopt;
}

std::optional<NewtonSolver::Stop> NewtonSolver::after_rejected_search(
    Iterate& it, const Eigen::VectorXd& dx, const Direction& d, const LineSearch& ls,
    SearchStart start, NewtonSummary& summary) {
  if (start == SearchStart::kWithinTolerance) {
    ++summary.iterations;
    return Stop{NewtonStatus::kConverged, ConvergenceCriterion::kResidual, ""};
  }
  if (d.fresh && scaled_step_norm(it.x, dx) <= options_.step_tolerance) {
    // At the round-off floor of the residual: the full step is negligible, x is the root.
    return Stop{NewtonStatus::kConverged, ConvergenceCriterion::kStep, ""};
  }
  if (!d.fresh) {
    // The stale factorization gave a poor direction: refactor at x and retry; the failed
    // attempt is not an iteration. A Krylov direction was computed with the Jacobian at x
    // (the line search evaluated residuals only), so it is still current; a reused LU's
    // Jacobian is not.
    have_factorization_ = false;
    it.jacobian_current = d.krylov;
    return std::nullopt;
  }
  have_factorization_ = have_factorization_ && options_.reuse_factorization;
  return Stop{NewtonStatus::kLineSearchFailure, ConvergenceCriterion::kNone,
              "no step fraction down to " + std::to_string(ls.alpha) +
                  " reduced the scaled residual norm " + std::to_string(it.r_norm)};
}

std::optional<NewtonSolver::Stop> NewtonSolver::accept_trial(Iterate& it,
                                                             const Eigen::VectorXd& dx,
                                                             const LineSearch& ls,
                                                             TrialJacobian trial_jacobian,
                                                             NewtonSummary& summary) {
  const double step_norm = scaled_step_norm(it.x, ls.alpha * dx);
  const double previous_norm = it.r_norm;
  it.x.swap(x_trial_);
  it.r.swap(r_trial_);
  it.r_norm = ls.trial_norm;
  it.jacobian_current = trial_jacobian == TrialJacobian::kEvaluate;
  ++summary.iterations;
  summary.residual_norms.push_back(it.r_norm);
  summary.step_norms.push_back(step_norm);
  summary.step_fractions.push_back(ls.alpha);

  // Convergence test on a full step.
  if (ls.alpha == 1.0 && step_norm <= options_.step_tolerance)
    return Stop{NewtonStatus::kConverged, ConvergenceCriterion::kStep, ""};
  // Slow convergence with a reused factorization (modified Newton): refactor next iteration.
  if (options_.linear_iteration != LinearIteration::kKrylov && options_.reuse_factorization &&
      it.r_norm > options_.reuse_max_ratio * previous_norm)
    have_factorization_ = false;
  return std::nullopt;
}

NewtonSummary NewtonSolver::solve(Eigen::VectorXd& x) {
  if (!system_) throw std::logic_error("NewtonSolver::solve called before bind()");
  const int n = system_->size();
  if (x.size() != n) throw std::invalid_argument("NewtonSolver::solve: x has the wrong size");

  NewtonSummary summary;
  const auto start = std::chrono::steady_clock::now();
  const LinearSolverStats before = linear_solver_->stats();
  Iterate it;
  // Ends the solve: x is the last accepted point.
  const auto stop = [&](const Stop& s) {
    x = it.x;
    summary.criterion = s.criterion;
    return finish(summary, s.status, s.message, before, start);
  };
  const bool krylov = options_.linear_iteration == LinearIteration::kKrylov;
  if (!options_.reuse_across_solves && !krylov) have_factorization_ = false;
  // Without reuse every iteration refactors at the accepted point: evaluate the Jacobian with
  // each line-search trial so it is at hand. The Krylov path evaluates it only when the next
  // iteration needs it (most time steps converge at the first trial point, whose Jacobian
  // would go unused), at the price of evaluating that point's residual again.
  const TrialJacobian trial_jacobian =
      !options_.reuse_factorization && !krylov ? TrialJacobian::kEvaluate : TrialJacobian::kSkip;

  start_iterate(x, it, summary);
  Eigen::VectorXd dx(n);
  if (!std::isfinite(it.r_norm))
    return stop({NewtonStatus::kNonFiniteResidual, ConvergenceCriterion::kNone,
                 "the residual at the initial guess is not finite"});

  for (;;) {
    const SearchStart at = it.r_norm <= options_.residual_tolerance
                               ? SearchStart::kWithinTolerance
                               : SearchStart::kOutsideTolerance;
    if (const auto s = test_point(at, summary)) return stop(*s);

    const Direction d = newton_direction(it, dx, summary);
    if (!d.ok)
      return stop({NewtonStatus::kLinearSolverFailure, ConvergenceCriterion::kNone,
                   linear_solver_->last_error()});
    const LineSearch ls = line_search(it, dx, trial_jacobian, at, summary);
    summary.backtracks += ls.backtracks;
    if (!ls.accepted) {
      if (const auto s = after_rejected_search(it, dx, d, ls, at, summary)) return stop(*s);
      continue;  // refactor at x and try again
    }
    if (const auto s = accept_trial(it, dx, ls, trial_jacobian, summary)) return stop(*s);
  }
}

}  // namespace opshock
