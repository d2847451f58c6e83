#include "solvers/bdf2_integrator.hpp"

#include "core/option_check.hpp"
#include "core/quadratic_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace opshock {

namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  require_option(ok, "Bdf2Options", field, value, rule);
}

// Lagrange weights of the quadratic through t[0..2] evaluated at t_eval.
Eigen::Vector3d quadratic_weights(const double t[3], double t_eval) {
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) {
    double l = 1.0;
    for (int j = 0; j < 3; ++j)
      if (j != i) l *= (t_eval - t[j]) / (t[i] - t[j]);
    w[i] = l;
  }
  return w;
}

// The step boundaries after t0: the breakpoints inside (t0, t_end) and t_end, ascending.
std::vector<double> step_stops(double t0, double t_end, const std::vector<double>& breakpoints) {
  std::vector<double> stops;
  for (double b : breakpoints)
    if (b > t0 && b < t_end) stops.push_back(b);
  stops.push_back(t_end);
  std::sort(stops.begin(), stops.end());
  return stops;
}

// Relative shortfall under which a planned step counts as reaching the stop.
constexpr double kLandingSlack = 1e-12;

// The step taken toward a stop `remaining` ahead with planned step h: the whole rest when h
// reaches it, half of it when h would leave less than half a step before it, else h.
double step_toward_stop(double h, double remaining) {
  if (h >= remaining * (1.0 - kLandingSlack)) return remaining;
  if (h > 0.5 * remaining) return 0.5 * remaining;
  return h;
}

// The predictor at t_new: the quadratic through the accepted states x at times t (newest
// first; three or more), the line through two, or the one state.
Eigen::VectorXd predict(const std::vector<double>& t, const std::vector<Eigen::VectorXd>& x,
                        double t_new) {
  if (x.size() >= 3) {
    const double times[3] = {t[0], t[1], t[2]};
    const Eigen::Vector3d w = quadratic_weights(times, t_new);
    return w[0] * x[0] + w[1] * x[1] + w[2] * x[2];
  }
  if (x.size() == 2) {
    const double f = (t_new - t[0]) / (t[0] - t[1]);
    return x[0] + f * (x[0] - x[1]);
  }
  return x[0];
}

// Milne's estimate of a step's local error from the times t of three accepted states (newest
// first): the largest |e_i| / (atol_i + rtol min(|x_i|, cap_i)) over the controlled unknowns,
// e = E / (E + P) (x_new - x_pred).
double local_error_norm(const std::vector<double>& t, double step, const Bdf2Coefficients& c,
                        const Eigen::VectorXd& x_new, const Eigen::VectorXd& x_pred,
                        const Eigen::VectorXd& tolerance, const Eigen::VectorXd& cap,
                        double rtol) {
  const double h1 = t[0] - t[1], h2 = t[1] - t[2];
  // Error constants per unit x''': the corrector's E (applied to (t - t_{n+1})^3 / 6 with
  // exact past values and rate) and the predictor's P = h (h + h1) (h + h1 + h2) / 6.
  const double y_n = -std::pow(step, 3) / 6.0, y_nm1 = -std::pow(step + h1, 3) / 6.0;
  const double rate_n = step * step / 2.0;
  const double e_corr = -(c.c1 * y_n + c.c2 * y_nm1 + c.d1 * rate_n) / c.c0;
  const double p_pred = step * (step + h1) * (step + h1 + h2) / 6.0;
  const double factor = e_corr / (e_corr + p_pred);
  double norm = 0.0;
  for (Eigen::Index i = 0; i < x_new.size(); ++i) {
    if (tolerance[i] <= 0.0) continue;
    const double e = factor * std::abs(x_new[i] - x_pred[i]);
    norm = std::max(norm, e / (tolerance[i] + rtol * std::min(std::abs(x_new[i]), cap[i])));
  }
  return norm;
}

// The onset in (t[0], t_new) of an event function that is g[0] > 0 at the newest accepted
// state (time t[0]) and g_new < 0 at the trial state: the root of the quadratic through the
// trial state and the two newest accepted states (t[1], g[1] the older), or of the line through
// the trial state and the newest when `two_past` is false.
double event_onset(const double t[2], const double g[2], bool two_past, double t_new,
                   double g_new) {
  if (!two_past) return t[0] + g[0] / (g[0] - g_new) * (t_new - t[0]);
  return QuadraticThrough{{t_new, t[0], t[1]}, {g_new, g[0], g[1]}}.root(t[0], t_new);
}

}  // namespace

struct Bdf2Integrator::AcceptedStates {
  std::vector<Eigen::VectorXd> x;  // states, newest first (three for the quadratic predictor)
  std::vector<Eigen::VectorXd> s;  // their storages
  std::vector<double> t;           // their times (s)
  std::vector<Eigen::VectorXd> g;  // their event values
  Eigen::VectorXd rate;            // dS/dt at the newest; empty at the initial state or when
                                   // no trapezoidal weight asks for it
  std::vector<double> memory;      // the system's memory after the newest
  int steps = 0;                   // accepted steps
  double last_step_s = 0.0;        // the newest step's size
  bool after_breakpoint = false;   // the newest step landed on a step boundary
  std::vector<char> armed;         // per event: g > tol at the newest (an onset may follow)
  int landing_attempts = 0;        // attempts to land on the event being approached

  AcceptedStates(double t0, const Eigen::VectorXd& x0, Eigen::VectorXd storage,
                 std::vector<double> initial_memory, Eigen::VectorXd events)
      : x{x0}, s{std::move(storage)}, t{t0}, g{std::move(events)},
        memory(std::move(initial_memory)) {}
  void push(const StepPlan& plan, const Eigen::VectorXd& state, Eigen::VectorXd storage,
            Eigen::VectorXd new_rate, std::vector<double> new_memory, Eigen::VectorXd events) {
    x.insert(x.begin(), state);
    s.insert(s.begin(), std::move(storage));
    t.insert(t.begin(), plan.time_s);
    g.insert(g.begin(), std::move(events));
    rate = std::move(new_rate);
    memory = std::move(new_memory);
    if (x.size() > 3) {
      x.pop_back();
      s.pop_back();
      t.pop_back();
      g.pop_back();
    }
    ++steps;
    last_step_s = plan.step_s;
    after_breakpoint = plan.lands;
  }
  double time_s() const { return t.front(); }
  std::size_t size() const { return x.size(); }
};

void Bdf2Options::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(rtol) && rtol < 1.0, "rtol", rtol, "in (0, 1)");
  require(positive(min_step_s), "min_step_s", min_step_s, "positive and finite");
  require(positive(initial_step_s) && initial_step_s >= min_step_s, "initial_step_s",
          initial_step_s, ">= min_step_s");
  require(positive(max_step_s) && max_step_s >= initial_step_s, "max_step_s", max_step_s,
          ">= initial_step_s");
  require(positive(safety) && safety <= 1.0, "safety", safety, "in (0, 1]");
  require(max_growth > 1.0 && max_growth <= 1.0 + std::sqrt(2.0), "max_growth", max_growth,
          "in (1, 1 + sqrt(2)] (BDF2 zero stability)");
  require(positive(min_shrink) && min_shrink < 1.0, "min_shrink", min_shrink,
          "in (0, 1)");
  require(positive(newton_failure_shrink) && newton_failure_shrink < 1.0,
          "newton_failure_shrink", newton_failure_shrink, "in (0, 1)");
  require(trapezoidal_weight >= 0.0 && trapezoidal_weight <= 1.0, "trapezoidal_weight",
          trapezoidal_weight, "in [0, 1]");
  require(event_landing_attempts >= 1, "event_landing_attempts", event_landing_attempts,
          ">= 1");
}

Bdf2Coefficients bdf2_coefficients(double h, double w, double theta) {
  if (w == 0.0) return {1.0 / h, -1.0 / h, 0.0};
  const Bdf2Coefficients bdf2{(1.0 + 2.0 * w) / ((1.0 + w) * h), -(1.0 + w) / h,
                              w * w / ((1.0 + w) * h)};
  if (theta == 0.0) return bdf2;
  return {(1.0 - theta) * bdf2.c0 + theta * 2.0 / h, (1.0 - theta) * bdf2.c1 - theta * 2.0 / h,
          (1.0 - theta) * bdf2.c2, -theta};
}

Bdf2Integrator::Bdf2Integrator(TransientStep& step, NewtonSolver& newton,
                               const Bdf2Options& options)
    : step_(step),
      owned_step_solver_(std::make_unique<MonolithicStepSolver>(newton)),
      step_solver_(*owned_step_solver_),
      options_(options) {
  options_.validate();
}

Bdf2Integrator::Bdf2Integrator(TransientStep& step, StepSolver& step_solver,
                               const Bdf2Options& options)
    : step_(step), step_solver_(step_solver), options_(options) {
  options_.validate();
}

double Bdf2Integrator::next_step_size(double step, double error_norm,
                                      std::size_t past_states) const {
  double h;
  if (options_.fixed_step || past_states < 3) {
    h = options_.fixed_step ? options_.initial_step_s : step;
  } else {
    const double grow = error_norm > 0.0 ? options_.safety * std::cbrt(1.0 / error_norm)
                                         : options_.max_growth;
    h = step * std::clamp(grow, options_.min_shrink, options_.max_growth);
  }
  return std::min(h, options_.max_step_s);
}

double Bdf2Integrator::error_shrink(double error_norm) const {
  return std::isfinite(error_norm)
             ? std::max(options_.min_shrink, options_.safety * std::cbrt(1.0 / error_norm))
             : options_.min_shrink;
}

Bdf2Coefficients Bdf2Integrator::step_coefficients(const AcceptedStates& past,
                                                   const StepPlan& plan) const {
  const bool blend = past.steps >= 2 && !past.after_breakpoint;
  return bdf2_coefficients(plan.step_s, past.steps == 0 ? 0.0 : plan.step_s / past.last_step_s,
                           blend ? options_.trapezoidal_weight : 0.0);
}

TimeLevel Bdf2Integrator::make_time_level(const AcceptedStates& past, const StepPlan& plan,
                                          const Bdf2Coefficients& c) {
  TimeLevel level;
  level.time_s = plan.time_s;
  level.c0_per_s = c.c0;
  level.history_per_s = c.c1 * past.s[0];
  if (past.steps > 0) level.history_per_s += c.c2 * past.s[1];
  if (c.d1 != 0.0) level.history_per_s += c.d1 * past.rate;
  level.memory = past.memory;
  return level;
}

Bdf2StepOutcome Bdf2Integrator::try_step(const AcceptedStates& past, const StepPlan& plan,
                                         Bdf2Summary& summary, StepAttempt& attempt) {
  const TransientSystem& system = step_.system();
  attempt.coefficients = step_coefficients(past, plan);
  step_.set_level(make_time_level(past, plan, attempt.coefficients));
  attempt.x_pred = predict(past.t, past.x, plan.time_s);
  attempt.x_new = attempt.x_pred;
  system.project(attempt.x_new);
  attempt.solved = step_solver_.solve(attempt.x_new);
  summary.add(attempt.solved);
  attempt.error_norm = std::numeric_limits<double>::quiet_NaN();
  if (!attempt.solved.converged()) return Bdf2StepOutcome::kRejectedByNewton;
  if (!events_.empty()) attempt.events = system.event_values(attempt.x_new);
  if (options_.fixed_step || past.size() < 3) return Bdf2StepOutcome::kAccepted;
  attempt.error_norm = local_error_norm(past.t, plan.step_s, attempt.coefficients, attempt.x_new,
                                        attempt.x_pred, error_tolerance_, error_scale_cap_,
                                        options_.rtol);
  return attempt.error_norm <= 1.0 ? Bdf2StepOutcome::kAccepted
                                   : Bdf2StepOutcome::kRejectedByErrorTest;
}

bool Bdf2Integrator::reject_step(Bdf2StepOutcome outcome, const StepAttempt& attempt,
                                 const StepPlan& plan, const AcceptedStates& past, double& h,
                                 Bdf2Summary& summary) const {
  const bool newton_failed = outcome == Bdf2StepOutcome::kRejectedByNewton;
  if (newton_failed) {
    ++summary.rejected_newton;
    summary.last_newton_failure = attempt.solved.newton.message;
  } else {
    ++summary.rejected_error;
  }
  h = plan.step_s *
      (newton_failed ? options_.newton_failure_shrink : error_shrink(attempt.error_norm));
  if (h >= options_.min_step_s) return true;
  std::ostringstream s;
  s << "step rejected at t = " << past.time_s() << " s ("
    << (newton_failed ? "Newton: " + attempt.solved.newton.message : "local error")
    << ") and the next step " << h
    << " s would be below Bdf2Options.min_step_s = " << options_.min_step_s << " s";
  summary.message = s.str();
  return false;
}

void Bdf2Integrator::accept_step(const StepAttempt& attempt, const StepPlan& plan,
                                 Eigen::VectorXd& x, AcceptedStates& past) const {
  const TransientSystem& system = step_.system();
  x = attempt.x_new;
  Eigen::VectorXd storage = system.storage(x);
  Eigen::VectorXd rate;
  if (options_.trapezoidal_weight > 0.0)
    rate = step_.level().c0_per_s * storage + step_.level().history_per_s;
  past.push(plan, x, std::move(storage), std::move(rate),
            system.accepted_memory(step_.level(), x), attempt.events);
}

Bdf2Integrator::EventCrossing Bdf2Integrator::locate_event(const AcceptedStates& past,
                                                           const StepPlan& plan,
                                                           const StepAttempt& attempt) const {
  EventCrossing crossing;
  if (events_.empty() || options_.fixed_step) return crossing;
  for (std::size_t k = 0; k < events_.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    if (!past.armed[k] || !(attempt.events[i] < -events_[k].tolerance)) continue;
    const bool two_past = past.size() >= 2;
    const double t[2] = {past.t[0], two_past ? past.t[1] : 0.0};
    const double g[2] = {past.g[0][i], two_past ? past.g[1][i] : 0.0};
    const double onset = event_onset(t, g, two_past, plan.time_s, attempt.events[i]);
    if (crossing.index < 0 || onset < crossing.time_s) crossing = {static_cast<int>(k), onset};
  }
  return crossing;
}

int Bdf2Integrator::note_events(AcceptedStates& past, double& h) const {
  int landed = -1;
  for (std::size_t k = 0; k < events_.size(); ++k) {
    const double g = past.g[0][static_cast<Eigen::Index>(k)];
    const double tol = events_[k].tolerance;
    if (g > tol) {
      past.armed[k] = 1;
      continue;
    }
    if (past.armed[k] && g >= -tol && landed < 0 && !options_.fixed_step) {
      landed = static_cast<int>(k);
      if (past.size() >= 3) {
        const QuadraticThrough q{{past.t[0], past.t[1], past.t[2]},
                                 {g, past.g[1][static_cast<Eigen::Index>(k)],
                                  past.g[2][static_cast<Eigen::Index>(k)]}};
        const double rate = std::abs(q.slope(past.t[0]));
        if (rate > 0.0)
          h = std::max(std::min(h, events_[k].restart_change / rate), options_.min_step_s);
      }
    }
    past.armed[k] = 0;
  }
  return landed;
}

void Bdf2Integrator::report_step(const StepAttempt& attempt, const StepPlan& plan,
                                 int rejected_before, int event, const AcceptedStates& past,
                                 const Eigen::VectorXd& x, const Observer& on_accept) {
  if (!on_accept) return;
  Bdf2StepInfo info;
  info.time_s = past.time_s();
  info.step_s = plan.step_s;
  info.order = past.steps == 1 ? 1 : 2;
  info.error_norm = attempt.error_norm;
  info.newton_iterations = attempt.solved.newton.iterations;
  info.partition_iterations = attempt.solved.partition_iterations;
  info.rejected_before = rejected_before;
  info.memory = &past.memory;
  info.event_values = &past.g.front();
  info.event = event;
  on_accept(info, x);
}

Bdf2Summary Bdf2Integrator::integrate(double t0, double t_end, Eigen::VectorXd& x,
                                      const std::vector<double>& breakpoints,
                                      const Observer& on_accept, const StopRequest& stop) {
  if (!(t_end > t0)) throw std::invalid_argument("Bdf2Integrator: t_end must exceed t0");
  const std::vector<double> stops = step_stops(t0, t_end, breakpoints);
  const TransientSystem& system = step_.system();
  error_tolerance_ = system.error_tolerance();
  error_scale_cap_ = system.error_scale_cap();
  events_ = system.event_functions();
  for (const EventFunction& e : events_)
    if (!(e.tolerance > 0.0) || !(e.restart_change > 0.0))
      throw std::invalid_argument("Bdf2Integrator: event function '" + e.name +
                                  "' needs a positive tolerance and restart change");
  Bdf2Summary summary;
  AcceptedStates past(t0, x, system.storage(x), system.initial_memory(),
                      events_.empty() ? Eigen::VectorXd() : system.event_values(x));
  past.armed.assign(events_.size(), 0);
  for (std::size_t k = 0; k < events_.size(); ++k)
    past.armed[k] = past.g[0][static_cast<Eigen::Index>(k)] > events_[k].tolerance;
  double h = options_.initial_step_s;  // the next step planned
  bool to_event = false;               // h ends on a located event's onset
  std::size_t next_stop = 0;
  int rejected_here = 0;  // rejected attempts of the step being taken
  StepAttempt attempt;

  while (next_stop < stops.size()) {
    StepPlan plan;
    const double remaining = stops[next_stop] - past.time_s();
    plan.step_s = to_event ? (h >= remaining * (1.0 - kLandingSlack) ? remaining : h)
                           : step_toward_stop(h, remaining);
    plan.lands = plan.step_s == remaining;
    plan.time_s = plan.lands ? stops[next_stop] : past.time_s() + plan.step_s;
    to_event = false;

    const Bdf2StepOutcome outcome = try_step(past, plan, summary, attempt);
    if (outcome != Bdf2StepOutcome::kRejectedByNewton &&
        past.landing_attempts < options_.event_landing_attempts) {
      const EventCrossing crossing = locate_event(past, plan, attempt);
      const double to_onset = crossing.time_s - past.time_s();
      if (crossing.index >= 0 && to_onset >= options_.min_step_s) {
        ++rejected_here;
        const double error_step = outcome == Bdf2StepOutcome::kRejectedByErrorTest
                                      ? plan.step_s * error_shrink(attempt.error_norm)
                                      : to_onset;
        if (error_step < to_onset) {
          ++summary.rejected_error;
          h = error_step;
        } else {
          ++summary.event_retries;
          ++past.landing_attempts;
          h = to_onset;
          to_event = true;
        }
        continue;
      }
    }
    if (outcome != Bdf2StepOutcome::kAccepted) {
      ++rejected_here;
      if (!reject_step(outcome, attempt, plan, past, h, summary)) break;
      continue;
    }
    accept_step(attempt, plan, x, past);
    summary.steps = past.steps;
    if (plan.lands) ++next_stop;
    h = next_step_size(plan.step_s, attempt.error_norm, past.size());
    const int event = note_events(past, h);
    if (event >= 0) ++summary.event_landings;
    if (event >= 0 || !std::count(past.armed.begin(), past.armed.end(), 1))
      past.landing_attempts = 0;
    report_step(attempt, plan, rejected_here, event, past, x, on_accept);
    rejected_here = 0;
    if (stop && next_stop < stops.size() && stop()) {
      summary.stopped_on_request = true;
      std::ostringstream s;
      s << "stopped on request at t = " << past.time_s() << " s";
      summary.message = s.str();
      break;
    }
  }
  summary.final_time_s = past.time_s();
  summary.completed = next_stop == stops.size();
  if (summary.completed) summary.message = "reached the final time";
  return summary;
}

void Bdf2Summary::add(const StepSolveSummary& attempt) {
  const NewtonSummary& newton = attempt.newton;
  newton_iterations += newton.iterations;
  factorizations += newton.factorizations;
  linear_solves += newton.linear_solves;
  krylov_iterations += newton.krylov_iterations;
  assembly_time_s += newton.assembly_time_s;
  factorization_time_s += newton.factorization_time_s;
  solve_time_s += newton.solve_time_s;
  newton_time_s += newton.total_time_s;
  partition_iterations += attempt.partition_iterations;
}

std::string to_string(Bdf2StepOutcome outcome) {
  switch (outcome) {
    case Bdf2StepOutcome::kAccepted: return "accepted";
    case Bdf2StepOutcome::kRejectedByNewton: return "rejected by Newton";
    case Bdf2StepOutcome::kRejectedByErrorTest: return "rejected by the error test";
  }
  return "unknown";
}

std::string Bdf2Summary::report() const {
  std::ostringstream s;
  s << (completed ? "completed" : "stopped") << " at t = " << final_time_s << " s: " << steps
    << " steps, " << rejected_error << " rejected by the error test and " << rejected_newton
    << " by Newton; " << newton_iterations << " Newton iterations, " << factorizations
    << " factorizations, " << linear_solves << " linear solves";
  if (partition_iterations > 0) s << ", " << partition_iterations << " partition iterations";
  if (event_landings > 0 || event_retries > 0)
    s << "; " << event_landings << " event landings, " << event_retries << " retries to land";
  if (!completed) s << " (" << message << ")";
  return s.str();
}

}  // namespace opshock
