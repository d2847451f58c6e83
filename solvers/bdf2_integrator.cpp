#include "solvers/bdf2_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace opshock {

namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream s;
  s << "Bdf2Options::" << field << " = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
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

// The accepted past: states, storages and times, newest first.
struct Past {
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> s;
  std::vector<double> t;
  void push(double time, const Eigen::VectorXd& state, Eigen::VectorXd storage) {
    x.insert(x.begin(), state);
    s.insert(s.begin(), std::move(storage));
    t.insert(t.begin(), time);
    if (x.size() > 3) {
      x.pop_back();
      s.pop_back();
      t.pop_back();
    }
  }
};

}  // namespace

void Bdf2Options::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(rtol) && rtol < 1.0, "rtol", rtol, "must be in (0, 1)");
  require(positive(min_step_s), "min_step_s", min_step_s, "must be positive and finite");
  require(positive(initial_step_s) && initial_step_s >= min_step_s, "initial_step_s",
          initial_step_s, "must be >= min_step_s");
  require(positive(max_step_s) && max_step_s >= initial_step_s, "max_step_s", max_step_s,
          "must be >= initial_step_s");
  require(positive(safety) && safety <= 1.0, "safety", safety, "must be in (0, 1]");
  require(max_growth > 1.0 && max_growth <= 1.0 + std::sqrt(2.0), "max_growth", max_growth,
          "must be in (1, 1 + sqrt(2)] (BDF2 zero stability)");
  require(positive(min_shrink) && min_shrink < 1.0, "min_shrink", min_shrink,
          "must be in (0, 1)");
  require(positive(newton_failure_shrink) && newton_failure_shrink < 1.0,
          "newton_failure_shrink", newton_failure_shrink, "must be in (0, 1)");
}

Bdf2Coefficients bdf2_coefficients(double h, double w) {
  if (w == 0.0) return {1.0 / h, -1.0 / h, 0.0};
  return {(1.0 + 2.0 * w) / ((1.0 + w) * h), -(1.0 + w) / h, w * w / ((1.0 + w) * h)};
}

Bdf2Integrator::Bdf2Integrator(TransientSystem& system, NewtonSolver& newton,
                               const Bdf2Options& options)
    : system_(system),
      owned_step_solver_(std::make_unique<MonolithicStepSolver>(newton)),
      step_solver_(*owned_step_solver_),
      options_(options) {
  options_.validate();
}

Bdf2Integrator::Bdf2Integrator(TransientSystem& system, StepSolver& step_solver,
                               const Bdf2Options& options)
    : system_(system), step_solver_(step_solver), options_(options) {
  options_.validate();
}

Bdf2Summary Bdf2Integrator::integrate(double t0, double t_end, Eigen::VectorXd& x,
                                      const std::vector<double>& breakpoints,
                                      const Observer& on_accept) {
  if (!(t_end > t0)) throw std::invalid_argument("Bdf2Integrator: t_end must exceed t0");
  std::vector<double> stops;
  for (double b : breakpoints)
    if (b > t0 && b < t_end) stops.push_back(b);
  stops.push_back(t_end);
  std::sort(stops.begin(), stops.end());

  const Eigen::VectorXd tolerance = system_.error_tolerance();
  Bdf2Summary summary;
  Past past;
  past.push(t0, x, system_.storage(x));
  double t = t0;
  double h = options_.initial_step_s;
  double h_previous = 0.0;
  std::size_t next_stop = 0;
  int rejected_here = 0;
  Eigen::VectorXd history(system_.storage_size());

  while (next_stop < stops.size()) {
    const double stop = stops[next_stop];
    const double remaining = stop - t;
    // Land on the stop: take it whole if this step reaches it, in two halves if a step would
    // leave less than half a step before it.
    double step = h;
    if (step >= remaining * (1.0 - 1e-12)) {
      step = remaining;
    } else if (step > 0.5 * remaining) {
      step = 0.5 * remaining;
    }
    const bool lands = step == remaining;
    const double t_new = lands ? stop : t + step;

    const int accepted = summary.steps;
    const double ratio = accepted == 0 ? 0.0 : step / h_previous;
    const Bdf2Coefficients c = bdf2_coefficients(step, ratio);
    history = c.c1 * past.s[0];
    if (accepted > 0) history += c.c2 * past.s[1];
    system_.set_time_level(t_new, c.c0, history);

    // Predictor: extrapolation through the accepted past.
    Eigen::VectorXd x_pred;
    if (past.x.size() >= 3) {
      const double times[3] = {past.t[0], past.t[1], past.t[2]};
      const Eigen::Vector3d w = quadratic_weights(times, t_new);
      x_pred = w[0] * past.x[0] + w[1] * past.x[1] + w[2] * past.x[2];
    } else if (past.x.size() == 2) {
      const double f = (t_new - past.t[0]) / (past.t[0] - past.t[1]);
      x_pred = past.x[0] + f * (past.x[0] - past.x[1]);
    } else {
      x_pred = past.x[0];
    }
    Eigen::VectorXd x_new = x_pred;
    system_.project(x_new);
    const StepSolveSummary solved = step_solver_.solve(x_new);
    const NewtonSummary& newton = solved.newton;
    summary.newton_iterations += newton.iterations;
    summary.factorizations += newton.factorizations;
    summary.linear_solves += newton.linear_solves;
    summary.partition_iterations += solved.partition_iterations;

    const auto shrink_or_fail = [&](double factor, const std::string& why) {
      h = step * factor;
      ++rejected_here;
      if (h < options_.min_step_s) {
        std::ostringstream s;
        s << "step rejected at t = " << t << " s (" << why << ") and the next step " << h
          << " s would be below solver.min_step_s = " << options_.min_step_s << " s";
        summary.message = s.str();
        return false;
      }
      return true;
    };

    if (!newton.converged()) {
      ++summary.rejected_newton;
      summary.last_newton_failure = newton.message;
      if (!shrink_or_fail(options_.newton_failure_shrink, "Newton: " + newton.message)) break;
      continue;
    }

    // Error estimate (needs three accepted states for the quadratic predictor).
    double error_norm = std::numeric_limits<double>::quiet_NaN();
    if (!options_.fixed_step && past.x.size() >= 3) {
      const double h1 = past.t[0] - past.t[1], h2 = past.t[1] - past.t[2];
      // Error constants per unit x''': the corrector's E (applied to t^3/6 with exact past
      // values) and the predictor's P = h (h + h1) (h + h1 + h2) / 6.
      const double y_n = -std::pow(step, 3) / 6.0, y_nm1 = -std::pow(step + h1, 3) / 6.0;
      const double e_corr = -(c.c1 * y_n + c.c2 * y_nm1) / c.c0;
      const double p_pred = step * (step + h1) * (step + h1 + h2) / 6.0;
      const double factor = e_corr / (e_corr + p_pred);
      error_norm = 0.0;
      for (Eigen::Index i = 0; i < x_new.size(); ++i) {
        if (tolerance[i] <= 0.0) continue;
        const double e = factor * std::abs(x_new[i] - x_pred[i]);
        error_norm = std::max(error_norm,
                              e / (tolerance[i] + options_.rtol * std::abs(x_new[i])));
      }
      if (!(error_norm <= 1.0)) {
        ++summary.rejected_error;
        const double f = std::isfinite(error_norm)
                             ? std::max(options_.min_shrink,
                                        options_.safety * std::cbrt(1.0 / error_norm))
                             : options_.min_shrink;
        if (!shrink_or_fail(f, "local error")) break;
        continue;
      }
    }

    // Accept.
    x = x_new;
    past.push(t_new, x_new, system_.storage(x_new));
    h_previous = step;
    t = t_new;
    ++summary.steps;
    if (lands) ++next_stop;
    system_.accept_step(t, x);
    if (on_accept) {
      Bdf2StepInfo info;
      info.time_s = t;
      info.step_s = step;
      info.order = accepted == 0 ? 1 : 2;
      info.error_norm = error_norm;
      info.newton_iterations = newton.iterations;
      info.partition_iterations = solved.partition_iterations;
      info.rejected_before = rejected_here;
      on_accept(info, x);
    }
    rejected_here = 0;

    // Next step size.
    if (options_.fixed_step || past.x.size() < 3) {
      h = options_.fixed_step ? options_.initial_step_s : step;
    } else {
      const double grow = error_norm > 0.0
                              ? options_.safety * std::cbrt(1.0 / error_norm)
                              : options_.max_growth;
      h = step * std::clamp(grow, options_.min_shrink, options_.max_growth);
    }
    h = std::min(h, options_.max_step_s);
  }
  summary.final_time_s = t;
  summary.completed = next_stop == stops.size();
  if (summary.completed) summary.message = "reached the final time";
  return summary;
}

}  // namespace opshock
