#pragma once
// A first-order system in conservation form (DESIGN.md 3),
//   d S(x)/dt + G(x, t) = 0  for the differential rows,  G(x, t) = 0  for the algebraic ones,
// whose implicit time step the stepper (solvers/bdf2_integrator.hpp) solves. The system is
// const over a run: everything that changes from step to step is a TimeLevel the stepper
// owns and hands to every evaluation (as Drake keeps state in a Context beside a const System,
// and as SUNDIALS passes c_j into each Jacobian call):
//   - the new time and the discrete derivative dS/dt (t_new) = c0 S(x_new) + history, with c0
//     and history from the stepper's multistep formula;
//   - the system's memory: discrete state that changes only when a step is accepted (e.g. the
//     impact speeds of a contact), which the stepper keeps with its record of accepted steps,
//     so a rejected step or a restart reproduces it exactly.
// S is the list of "storage" quantities (P H of every Reynolds cell, modal coordinates and
// velocities, ...), in an order the system defines.
// TransientStep is the NonlinearSystem of one step: the system at a time level.
//
// Events: a system may name event functions g_k(x) of the state (e.g. the lowest gap between a
// slider's surface and the disk), continuous in x, each with a tolerance. An event of g_k is
// its fall from clear (g_k > tolerance_k) to below -tolerance_k; the stepper locates the time
// on its step's polynomial and retries the step to land on it (|g_k| <= tolerance_k), then
// takes the next step small (EventFunction::restart_change). The stepper evaluates g only at
// accepted states and at the solved states of trial steps, never inside a Newton solve, and
// knows nothing of what g means.

#include "core/csc_matrix.hpp"
#include "core/nonlinear_system.hpp"
#include "core/sparsity_pattern.hpp"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace opshock {

struct TimeLevel {
  double time_s = 0.0;
  double c0_per_s = 0.0;          // 0 with a zero history: the steady rows
  Eigen::VectorXd history_per_s;  // storage_size() values
  std::vector<double> memory;     // the system's memory after the last accepted step
};

// One event function's description (TransientSystem::event_functions).
struct EventFunction {
  std::string name;
  // A state with |g| <= tolerance is on the event (g's unit, > 0).
  double tolerance = 0.0;
  // How far g should move in the step after the stepper landed on the event (g's unit, > 0):
  // that step is at most restart_change / |dg/dt| at the landing.
  double restart_change = 0.0;
};

class TransientSystem {
 public:
  virtual ~TransientSystem() = default;

  // As NonlinearSystem's, for the rows of one step.
  virtual int size() const = 0;
  virtual void declare_pattern(SparsityPatternBuilder& pattern) const = 0;
  virtual void bind_jacobian(const CscMatrix& jacobian) { (void)jacobian; }
  // The residual (and Jacobian) of the step to `level`.
  virtual void evaluate(const TimeLevel& level, const Eigen::VectorXd& x,
                        Eigen::VectorXd& residual, CscMatrix* jacobian) const = 0;
  virtual Eigen::VectorXd residual_scale() const { return Eigen::VectorXd::Ones(size()); }
  virtual Eigen::VectorXd unknown_scale() const { return Eigen::VectorXd::Ones(size()); }
  virtual int dense_border_size() const { return 0; }
  virtual bool project(Eigen::VectorXd& x) const {
    (void)x;
    return false;
  }

  // Number of storage quantities S.
  virtual int storage_size() const = 0;
  // S(x), sized storage_size().
  virtual Eigen::VectorXd storage(const Eigen::VectorXd& x) const = 0;

  // Absolute local-error tolerance of each unknown (its unit); 0 leaves the unknown out of
  // the step-size control. The stepper accepts a step when every controlled unknown's error
  // estimate e_i satisfies |e_i| <= atol_i + rtol min(|x_i|, cap_i) (error_scale_cap below).
  virtual Eigen::VectorXd error_tolerance() const = 0;
  // The largest |x_i| the relative tolerance scales with: |e_i| <= atol_i + rtol min(|x_i|,
  // cap_i). Default: no cap (+infinity).
  virtual Eigen::VectorXd error_scale_cap() const {
    return Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::infinity());
  }

  // The memory at the start of a run (default: none).
  virtual std::vector<double> initial_memory() const { return {}; }
  // The memory after a step to `level` is accepted at state x (default: unchanged).
  virtual std::vector<double> accepted_memory(const TimeLevel& level,
                                              const Eigen::VectorXd& x) const {
    (void)x;
    return level.memory;
  }

  // The event functions (header comment; default: none).
  virtual std::vector<EventFunction> event_functions() const { return {}; }
  // g_k(x) in event_functions()'s order. Called at accepted and solved trial states only, so
  // it may cost more than a residual row but should stay cheap beside a step's solve.
  virtual Eigen::VectorXd event_values(const Eigen::VectorXd& x) const {
    (void)x;
    return {};
  }
};

// One implicit step of a TransientSystem as the NonlinearSystem a Newton solver solves: the
// system at the time level the stepper sets before each solve (a steady level, c0 = 0 with a
// zero history and the initial memory, until then). Binds the system's Jacobian slots.
class TransientStep final : public NonlinearSystem {
 public:
  explicit TransientStep(TransientSystem& system);

  const TransientSystem& system() const { return system_; }
  const TimeLevel& level() const { return level_; }
  void set_level(TimeLevel level);

  int size() const override { return system_.size(); }
  void declare_pattern(SparsityPatternBuilder& pattern) const override {
    system_.declare_pattern(pattern);
  }
  void bind_jacobian(const CscMatrix& jacobian) override { system_.bind_jacobian(jacobian); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                CscMatrix* jacobian) const override {
    system_.evaluate(level_, x, residual, jacobian);
  }
  Eigen::VectorXd residual_scale() const override { return system_.residual_scale(); }
  Eigen::VectorXd unknown_scale() const override { return system_.unknown_scale(); }
  int dense_border_size() const override { return system_.dense_border_size(); }
  bool project(Eigen::VectorXd& x) const override { return system_.project(x); }

 private:
  TransientSystem& system_;
  TimeLevel level_;
};

}  // namespace opshock
