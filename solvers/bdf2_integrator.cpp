#include "solvers/bdf2_integrator.hpp"

#include "core/option_check.hpp"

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

// The accepted past: states, storages and times, newest first (three for the quadratic
// predictor), the storage's rate dS/dt at the newest (kept only for a trapezoidal weight, and
// empty at the initial state) and the system's memory after it.
struct Past {
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> s;
  std::vector<double> t;
  Eigen::VectorXd rate;
  std::vector<double> memory;
  void push(double time, const Eigen::VectorXd& state, Eigen::VectorXd storage,
            Eigen::VectorXd new_rate, std::vector<double> new_memory) {
    x.insert(x.begin(), state);
    s.insert(s.begin(), std::move(storage));
    t.insert(t.begin(), time);
    rate = std::move(new_rate);
    memory = std::move(new_memory);
    if (x.size() > 3) {
      x.pop_back();
      s.pop_back();
      t.pop_back();
    }
  }
  std::size_t size() const { return x.size(); }
};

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

// The predictor at t_new: the quadratic through the last three accepted states, the line
// through two, or the one state.
Eigen::VectorXd predict(const Past& past, double t_new) {
  if (past.size() >= 3) {
    const double times[3] = {past.t[0], past.t[1], past.t[2]};
    const Eigen::Vector3d w = quadratic_weights(times, t_new);
    return w[0] * past.x[0] + w[1] * past.x[1] + w[2] * past.x[2];
  }
  if (past.size() == 2) {
    const double f = (t_new - past.t[0]) / (past.t[0] - past.t[1]);
    return past.x[0] + f * (past.x[0] - past.x[1]);
  }
  return past.x[0];
}

// Milne's estimate of a step's local error (three accepted states needed): the largest
// |e_i| / (atol_i + rtol |x_i|) over the controlled unknowns, e = E / (E + P) (x_new - x_pred).
double local_error_norm(const Past& past, double step, const Bdf2Coefficients& c,
                        const Eigen::VectorXd& x_new, const Eigen::VectorXd& x_pred,
                        const Eigen::VectorXd& tolerance, const Eigen::VectorXd& cap,
                        double rtol) {
  const double h1 = past.t[0] - past.t[1], h2 = past.t[1] - past.t[2];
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

}  // namespace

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

Bdf2Summary Bdf2Integrator::integrate(double t0, double t_end, Eigen::VectorXd& x,
                                      const std::vector<double>& breakpoints,
                                      const Observer& on_accept, const StopRequest& stop) {
  if (!(t_end > t0)) throw std::invalid_argument("Bdf2Integrator: t_end must exceed t0");
  const std::vector<double> stops = step_stops(t0, t_end, breakpoints);
  const TransientSystem& system = step_.system();
  const Eigen::VectorXd tolerance = system.error_tolerance();
  const Eigen::VectorXd cap = system.error_scale_cap();
  Bdf2Summary summary;
  Past past;
  past.push(t0, x, system.storage(x), Eigen::VectorXd(), system.initial_memory());
  double t = t0;
  double h = options_.initial_step_s;
  double h_previous = 0.0;
  std::size_t next_stop = 0;
  bool after_stop = false;  // the last accepted step landed on a breakpoint
  int rejected_here = 0;

  while (next_stop < stops.size()) {
    const double remaining = stops[next_stop] - t;
    const double step = step_toward_stop(h, remaining);
    const bool lands = step == remaining;
    const double t_new = lands ? stops[next_stop] : t + step;

    // The time level: BDF2 (backward Euler on the first step; blended with the trapezoidal
    // rule from the third, whose past rate is a BDF2 one, except right after a breakpoint)
    // over the accepted past.
    const int accepted = summary.steps;
    const bool blend = accepted >= 2 && !after_stop;
    const Bdf2Coefficients c =
        bdf2_coefficients(step, accepted == 0 ? 0.0 : step / h_previous,
                          blend ? options_.trapezoidal_weight : 0.0);
    TimeLevel level;
    level.time_s = t_new;
    level.c0_per_s = c.c0;
    level.history_per_s = c.c1 * past.s[0];
    if (accepted > 0) level.history_per_s += c.c2 * past.s[1];
    if (c.d1 != 0.0) level.history_per_s += c.d1 * past.rate;
    level.memory = past.memory;
    step_.set_level(std::move(level));

    // Solve from the predictor.
    const Eigen::VectorXd x_pred = predict(past, t_new);
    Eigen::VectorXd x_new = x_pred;
    system.project(x_new);
    const StepSolveSummary solved = step_solver_.solve(x_new);
    const NewtonSummary& newton = solved.newton;
    summary.newton_iterations += newton.iterations;
    summary.factorizations += newton.factorizations;
    summary.linear_solves += newton.linear_solves;
    summary.krylov_iterations += newton.krylov_iterations;
    summary.assembly_time_s += newton.assembly_time_s;
    summary.factorization_time_s += newton.factorization_time_s;
    summary.solve_time_s += newton.solve_time_s;
    summary.newton_time_s += newton.total_time_s;
    summary.partition_iterations += solved.partition_iterations;

    // A rejected step is retried at step * factor, unless that is below the smallest step.
    const auto retry = [&](double factor, const std::string& why) {
      h = step * factor;
      ++rejected_here;
      if (h >= options_.min_step_s) return true;
      std::ostringstream s;
      s << "step rejected at t = " << t << " s (" << why << ") and the next step " << h
        << " s would be below Bdf2Options.min_step_s = " << options_.min_step_s << " s";
      summary.message = s.str();
      return false;
    };
    if (!newton.converged()) {
      ++summary.rejected_newton;
      summary.last_newton_failure = newton.message;
      if (!retry(options_.newton_failure_shrink, "Newton: " + newton.message)) break;
      continue;
    }
    double error_norm = std::numeric_limits<double>::quiet_NaN();
    if (!options_.fixed_step && past.size() >= 3) {
      error_norm = local_error_norm(past, step, c, x_new, x_pred, tolerance, cap, options_.rtol);
      if (!(error_norm <= 1.0)) {
        ++summary.rejected_error;
        if (!retry(error_shrink(error_norm), "local error")) break;
        continue;
      }
    }

    // Accept: the state, its storage, their rate and the system's memory after the step join
    // the past.
    x = x_new;
    Eigen::VectorXd storage = system.storage(x_new);
    Eigen::VectorXd rate;
    if (options_.trapezoidal_weight > 0.0)
      rate = step_.level().c0_per_s * storage + step_.level().history_per_s;
    past.push(t_new, x_new, std::move(storage), std::move(rate),
              system.accepted_memory(step_.level(), x_new));
    h_previous = step;
    t = t_new;
    ++summary.steps;
    if (lands) ++next_stop;
    after_stop = lands;
    if (on_accept) {
      Bdf2StepInfo info;
      info.time_s = t;
      info.step_s = step;
      info.order = accepted == 0 ? 1 : 2;
      info.error_norm = error_norm;
      info.newton_iterations = newton.iterations;
      info.partition_iterations = solved.partition_iterations;
      info.rejected_before = rejected_here;
      info.memory = &past.memory;
      on_accept(info, x);
    }
    rejected_here = 0;
    h = next_step_size(step, error_norm, past.size());
    if (stop && next_stop < stops.size() && stop()) {
      summary.stopped_on_request = true;
      std::ostringstream s;
      s << "stopped on request at t = " << t << " s";
      summary.message = s.str();
      break;
    }
  }
  summary.final_time_s = t;
  summary.completed = next_stop == stops.size();
  if (summary.completed) summary.message = "reached the final time";
  return summary;
}

std::string Bdf2Summary::report() const {
  std::ostringstream s;
  s << (completed ? "completed" : "stopped") << " at t = " << final_time_s << " s: " << steps
    << " steps, " << rejected_error << " rejected by the error test and " << rejected_newton
    << " by Newton; " << newton_iterations << " Newton iterations, " << factorizations
    << " factorizations, " << linear_solves << " linear solves";
  if (partition_iterations > 0) s << ", " << partition_iterations << " partition iterations";
  if (!completed) s << " (" << message << ")";
  return s.str();
}

}  // namespace opshock
