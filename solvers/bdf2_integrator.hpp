#pragma once
// Variable-step BDF2 (backward Euler start) for a TransientSystem, every step one solve of a
// StepSolver (DESIGN.md 3): the one Newton solver on the whole system, or the partitioned
// iteration (solvers/partitioned_step_solver.hpp). With step h = t_{n+1} - t_n and ratio
// w = h / h_{n-1},
//   dS/dt (t_{n+1}) = [ (1 + 2w)/(1 + w) S_{n+1} - (1 + w) S_n + w^2/(1 + w) S_{n-1} ] / h.
// With a trapezoidal weight theta > 0 (Bdf2Options::trapezoidal_weight) the derivative is
// blended with the trapezoidal rule's from the third step on,
//   dS/dt (t_{n+1}) = (1 - theta) [BDF2 above] + theta [2 (S_{n+1} - S_n) / h - dS/dt (t_n)],
// dS/dt (t_n) the previous step's; not in the step after a breakpoint, where the forcing may
// jump and dS/dt (t_n) is its left limit (that step is BDF2's). Both parts are exact for
// quadratics at any step ratio, so the blend is a two-step method of order 2; at constant
// steps it is
//   y_{n+1} - (1 + a) y_n + a y_{n-1} = h [(1 + a)/2 f_{n+1} + (1 - 3a)/2 f_n],
//   a = (1 - theta) / (3 + theta),
// A-stable for theta in [0, 1] at constant steps (BDF2 at theta = 0, the trapezoidal rule at
// 1; at step ratios up to max_growth no growth was found either), with the root
// -theta at h lambda -> -infinity (a stiff component is damped by theta a step, alternating,
// where BDF2 removes it) and the local error constant (1 + 5a) / 12 (BDF2 2/9), global
// (1 + 5a) / (12 (1 - a)) (BDF2 1/3; 1/6 at theta = 1/2). Dahlquist's barrier: no A-stable
// linear multistep method has order above 2, and none of order 2 has a smaller global error
// constant than the trapezoidal rule's 1/12.
// Local error: the quadratic predictor through the last three accepted states is compared with
// the corrector, e = E / (E + P) (x_{n+1} - x_pred), E and P the two formulas' error constants
// for the current step ratios (Milne's device), so e estimates the local error E x'''.
// A step is accepted when |e_i| <= atol_i + rtol min(|x_i|, cap_i) for every
// controlled unknown (TransientSystem::error_tolerance and error_scale_cap); the next step is
// h * clamp(0.9 err^(-1/3), 0.2, 2), within [min_step, max_step].
// A step whose Newton (or partition) solve fails is retried at a quarter of its size. The first
// two steps (backward Euler, then BDF2 with only two past states) have no error estimate and
// are taken at the initial step. Breakpoints (the shock pulse's start, kinks and end) and the
// final time are step boundaries; a step that would stop just short of one is shortened to land
// on it in two.
// Events (TransientSystem::event_functions): the event values g_k are evaluated at every
// accepted state and at each converged trial state. An event is armed while g_k > tol_k at the
// newest accepted state; a trial step (accepted by the error test or not) that ends with an
// armed g_k < -tol_k crossed it, and its onset is the root of the quadratic through g_k at the
// two newest accepted states and the trial state (the line through two at the start), found
// by bisection to rounding. The step is retried to end there (or at the error test's shorter
// step, when that is shorter), up to event_landing_attempts times per event; an accepted state
// with |g_k| <= tol_k that was armed is the landing (Bdf2StepInfo::event), after which the next
// step is at most restart_change_k / |dg_k/dt|, the rate from the same quadratic. A landing
// attempt that ends early (g_k > tol_k) is an ordinary accepted step, and one that ends inside
// again (g_k < -tol_k) is located again from its own state; past the attempts the step is taken
// through the event. Events are not landed with fixed_step.

#include "core/transient_system.hpp"
#include "solvers/newton_solver.hpp"
#include "solvers/step_solver.hpp"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace opshock {

struct Bdf2Options {
  double rtol = 1e-4;
  double initial_step_s = 1e-7;
  double max_step_s = 2e-5;
  double min_step_s = 1e-12;
  // Fixed steps of initial_step_s (no error control; breakpoints still land): for measuring
  // the order of convergence.
  bool fixed_step = false;
  // Weight theta of the trapezoidal rule in the derivative (header comment), in [0, 1];
  // 0: BDF2.
  double trapezoidal_weight = 0.0;
  double safety = 0.9;
  double max_growth = 2.0;   // <= 1 + sqrt(2), BDF2's zero-stability bound on step ratios
                             // (the blend's parasitic root is smaller than BDF2's)
  double min_shrink = 0.2;
  double newton_failure_shrink = 0.25;
  // Attempts to land on one event before the step is taken through it (header comment).
  int event_landing_attempts = 4;
  void validate() const;  // std::invalid_argument naming the bad field and value
};

struct Bdf2StepInfo {
  double time_s = 0.0;       // end of the accepted step
  double step_s = 0.0;
  int order = 1;             // 1: backward Euler, 2: BDF2
  double error_norm = 0.0;   // max_i |e_i| / tol_i; NaN where no estimate exists
  int newton_iterations = 0;
  int partition_iterations = 0;  // 0 for a monolithic step
  int rejected_before = 0;   // attempts of this step that were rejected (error or Newton) or
                             // retried to land on an event
  // The system's memory after the step (TransientSystem::accepted_memory); valid during the
  // observer's call.
  const std::vector<double>* memory = nullptr;
  // The event values at the state (TransientSystem::event_values; empty without events), valid
  // during the observer's call, and the event function the step landed on (-1: none).
  const Eigen::VectorXd* event_values = nullptr;
  int event = -1;
};

struct Bdf2Summary {
  bool completed = false;
  std::string message;
  double final_time_s = 0.0;
  int steps = 0;
  int rejected_error = 0;    // steps rejected by the error test
  int rejected_newton = 0;   // steps whose Newton (or partition) solve failed
  int newton_iterations = 0;  // every attempt's, summed over sub-solves when partitioned
  int factorizations = 0;
  int linear_solves = 0;
  int krylov_iterations = 0;  // GMRES iterations (= preconditioner applications), every attempt's
  // Every attempt's Newton time (s): residual and Jacobian evaluations, numeric factorizations,
  // direct solves and preconditioner applications, and the whole of the Newton solves.
  double assembly_time_s = 0.0;
  double factorization_time_s = 0.0;
  double solve_time_s = 0.0;
  double newton_time_s = 0.0;
  int partition_iterations = 0;  // every attempt's; 0 for monolithic steps
  int event_landings = 0;  // accepted steps that landed on an event
  // Trial steps that crossed an event and were retried to land on it (not counted as rejected,
  // unless the error test's own step was the shorter retry).
  int event_retries = 0;
  std::string last_newton_failure;  // the message of the last failed Newton solve, if any
  bool stopped_on_request = false;  // ended by the StopRequest before the final time
  int rejected() const { return rejected_error + rejected_newton; }
  // Adds one attempt's solver counters and times (accepted or not); the step and rejection
  // counts are the integrator's.
  void add(const StepSolveSummary& attempt);
  std::string report() const;  // one line: outcome, steps, rejections, iterations, solves
};

// What became of one attempt of a step.
enum class Bdf2StepOutcome {
  kAccepted,
  kRejectedByNewton,     // the Newton (or partition) solve did not converge
  kRejectedByErrorTest,  // the local error estimate exceeded the tolerance
};
std::string to_string(Bdf2StepOutcome outcome);

// The coefficients of a step h after a step h / ratio: dS/dt (t_{n+1}) = c0 S_{n+1} + c1 S_n +
// c2 S_{n-1} + d1 dS/dt (t_n); BDF2 blended with the trapezoidal rule at weight theta (header
// comment; d1 = -theta), backward Euler when ratio = 0 (c2 = d1 = 0, whatever theta).
struct Bdf2Coefficients {
  double c0, c1, c2;
  double d1 = 0.0;
};
Bdf2Coefficients bdf2_coefficients(double step_s, double ratio, double trapezoidal_weight = 0.0);

class Bdf2Integrator {
 public:
  using Observer = std::function<void(const Bdf2StepInfo&, const Eigen::VectorXd& x)>;
  // Asked after each accepted step (e.g. whether the user interrupted the run): true ends the
  // integration there, not completed, with Bdf2Summary::stopped_on_request set.
  using StopRequest = std::function<bool()>;

  // `step` must already be bound to `newton` (NewtonSolver::bind): monolithic steps.
  Bdf2Integrator(TransientStep& step, NewtonSolver& newton, const Bdf2Options& options);
  // Steps solved by `step_solver`, which solves `step` and must outlive the integrator.
  Bdf2Integrator(TransientStep& step, StepSolver& step_solver, const Bdf2Options& options);

  // Integrates from (t0, x) to t_end; x is updated to the state at the last accepted step.
  // x must be a consistent initial state (the algebraic rows satisfied); the system's memory
  // starts as its initial_memory(). Before each solve the integrator sets `step`'s time level;
  // `on_accept` is called after each accepted step.
  Bdf2Summary integrate(double t0_s, double t_end_s, Eigen::VectorXd& x,
                        const std::vector<double>& breakpoints_s, const Observer& on_accept,
                        const StopRequest& stop = {});

 private:
  // The accepted states the next step builds on (defined in the .cpp): the last three states,
  // storages and times, the storage's rate at the newest, the system's memory after it, the
  // number of accepted steps, the last one's size and whether it landed on a breakpoint.
  struct AcceptedStates;
  // Where a step goes: to time_s, step_s after the newest accepted state; `lands` when time_s
  // is the next step boundary (breakpoint or final time) itself.
  struct StepPlan {
    double time_s = 0.0;
    double step_s = 0.0;
    bool lands = false;
  };
  // Where a trial step crossed an event: the event function's index (-1: none crossed) and the
  // onset's time on the step's polynomial.
  struct EventCrossing {
    int index = -1;
    double time_s = 0.0;
  };
  // One attempt of a step: its coefficients, predictor, solved state, the solve's summary and
  // the error estimate (NaN where none is made).
  struct StepAttempt {
    Bdf2Coefficients coefficients{0.0, 0.0, 0.0};
    Eigen::VectorXd x_pred;
    Eigen::VectorXd x_new;
    StepSolveSummary solved;
    double error_norm = 0.0;
    Eigen::VectorXd events;  // the event values at x_new once the solve converged
  };

  // The step's coefficients: backward Euler on the first step, BDF2 at the ratio to the last
  // step, blended with the trapezoidal rule from the third step on (whose past rate is then a
  // BDF2 one) except right after a breakpoint.
  Bdf2Coefficients step_coefficients(const AcceptedStates& past, const StepPlan& plan) const;
  // The time level of the step: at plan.time_s, c0 and the history term c1 S_n + c2 S_{n-1} +
  // d1 dS/dt (t_n) of `c` over the accepted states, and the system's memory after the newest.
  static TimeLevel make_time_level(const AcceptedStates& past, const StepPlan& plan,
                                   const Bdf2Coefficients& c);
  // One attempt: sets the step's time level, solves from the predictor (projected by the
  // system), adds the solve's counters to `summary` and, once the solve converged, makes the
  // error test (from the third step on, unless fixed_step). `attempt` keeps what the outcome
  // was decided on. Changes neither `past` nor the step counts.
  Bdf2StepOutcome try_step(const AcceptedStates& past, const StepPlan& plan,
                           Bdf2Summary& summary, StepAttempt& attempt);
  // A rejected attempt: counts it and sets h to the retry step (the attempt's step times
  // newton_failure_shrink, or the error shrink). False, with summary.message set, when h falls
  // below min_step_s: the integration ends.
  bool reject_step(Bdf2StepOutcome outcome, const StepAttempt& attempt, const StepPlan& plan,
                   const AcceptedStates& past, double& h, Bdf2Summary& summary) const;
  // An accepted attempt: x becomes its state, which joins `past` with its storage, its rate
  // (kept only for a trapezoidal weight) and the system's memory after the step.
  void accept_step(const StepAttempt& attempt, const StepPlan& plan, Eigen::VectorXd& x,
                   AcceptedStates& past) const;
  // Calls on_accept (if any) with the step just accepted into `past` and its state x.
  static void report_step(const StepAttempt& attempt, const StepPlan& plan, int rejected_before,
                          int event, const AcceptedStates& past, const Eigen::VectorXd& x,
                          const Observer& on_accept);
  // The earliest armed event (g > tol at the newest accepted state) the converged `attempt`
  // crossed (g < -tol at its state), located on the quadratic of g (header comment).
  EventCrossing locate_event(const AcceptedStates& past, const StepPlan& plan,
                             const StepAttempt& attempt) const;
  // After an accepted step: arms, disarms and lands the events on the newest state; returns
  // the event landed on (-1: none) and, for one, limits h to its restart step.
  int note_events(AcceptedStates& past, double& h) const;
  // The step after an accepted one: error_norm^(-1/3) with safety, within the growth limits
  // and max_step_s (the same step while fewer than three states give no estimate).
  double next_step_size(double step, double error_norm, std::size_t past_states) const;
  // The factor of a step rejected by the error test.
  double error_shrink(double error_norm) const;

  TransientStep& step_;
  std::unique_ptr<StepSolver> owned_step_solver_;  // the monolithic adapter, if constructed so
  StepSolver& step_solver_;
  Bdf2Options options_;
  // The system's error_tolerance() and error_scale_cap(), read as integrate() starts.
  Eigen::VectorXd error_tolerance_;
  Eigen::VectorXd error_scale_cap_;
  std::vector<EventFunction> events_;  // the system's event_functions(), read likewise
};

}  // namespace opshock
