#include "solvers/analysis/steady_flying.hpp"

#include <cmath>
#include <stdexcept>

namespace opshock {

void SteadyOptions::validate() const {
  newton.validate();
  if (max_continuation_stages < 0)
    throw std::invalid_argument("SteadyOptions.max_continuation_stages must be >= 0, got " +
                                std::to_string(max_continuation_stages));
}

Attitude attitude_from_nominal(const ReynoldsModel& reynolds, double nominal_fly_height_m,
                               double pitch_rad, double roll_rad) {
  const Eigen::Vector2d n = reynolds.slider().params().nominal_point_m;
  const double at_zero = reynolds.gap_at_m(n.x(), n.y(), {0.0, pitch_rad, roll_rad});
  return {nominal_fly_height_m - at_zero, pitch_rad, roll_rad};
}

namespace {

// The load continuation's stages, as fractions of the way from the start's load to the gram
// load: the first stage, the growth after a converged stage, the cut after a failed one, and
// the smallest stage tried before the continuation gives up.
constexpr double kFirstStageFraction = 0.25;
constexpr double kStageGrowth = 2.0;
constexpr double kStageCut = 0.5;
constexpr double kSmallestStageFraction = 1e-3;

void accumulate(SteadySolution& s, const NewtonSummary& summary) {
  s.newton_iterations += summary.iterations;
  s.factorizations += summary.factorizations;
  s.solves.push_back(summary);
}

// Loads, fly heights and stiffness of a converged pressure field at attitude a.
void finish(const ReynoldsModel& reynolds, const HeadDiskContact* contact, const Attitude& a,
            const Eigen::VectorXd& pressure, const NewtonOptions& newton_options,
            SteadySolution& s) {
  const int n = reynolds.cells();
  const ReynoldsModel::Offsets at{0, n};
  Eigen::VectorXd full(n + 3);
  full.head(n) = pressure;
  full.tail(3) << a.z_m, a.pitch_rad, a.roll_rad;
  s.attitude = a;
  s.pressure = pressure;
  s.loads = reynolds.loads(full, at);
  const Eigen::Vector2d np = reynolds.slider().params().nominal_point_m;
  s.nominal_fly_height_m = reynolds.gap_at_m(np.x(), np.y(), a);
  s.poi_gap_m.clear();
  for (const Eigen::Vector2d& q : reynolds.slider().params().points_of_interest_m)
    s.poi_gap_m.push_back(reynolds.gap_at_m(q.x(), q.y(), a));
  s.min_gap = reynolds.min_gap(a);
  // To (nominal fly height, pitch, roll): z = fh - g(np) + pitch (x_n - x_c) - roll (y_n - y_c).
  const Eigen::Vector2d c = reynolds.slider().center_m();
  Eigen::Matrix3d dz;  // d(z, pitch, roll) / d(fh, pitch, roll)
  dz << 1.0, np.x() - c.x(), -(np.y() - c.y()), 0.0, 1.0, 0.0, 0.0, 0.0, 1.0;
  if (contact) {
    Eigen::Matrix3d dc;
    s.contact = contact->loads(a, &dc);
    s.contact_stiffness = -dc * dz;
  }

  // Stiffness: with R(P, q) = 0, dP/dq = -R_P^-1 R_q and dL/dq = G dP/dq (G = dL/dP).
  SteadyAirBearingSystem fixed(reynolds, AttitudeMode::kFixed, a, SuspensionStatics{});
  CscMatrix jpp = build_jacobian_pattern(fixed);
  Eigen::VectorXd r(n);
  fixed.evaluate(pressure, r, &jpp);
  std::vector<double> values;
  Eigen::VectorXd r_full(n + 3);
  reynolds.evaluate(full, at, nullptr, r_full, &values);
  const JacobianEntries entries = reynolds.jacobian_entries(at);
  Eigen::MatrixXd rq = Eigen::MatrixXd::Zero(n, 3);
  for (std::size_t k = 0; k < entries.size(); ++k)
    if (entries[k].second >= n) rq(entries[k].first, entries[k].second - n) += values[k];
  auto lu = make_linear_solver(newton_options.linear_solver);
  if (lu->factorize(jpp) != FactorizationStatus::kSuccess) {
    s.message += " (stiffness not computed: " + lu->last_error() + ")";
    return;
  }
  AirBearingLoadJacobian dl;
  reynolds.loads(full, at, &dl);
  Eigen::Matrix3d dl_dq = dl.d_attitude;  // columns: z, pitch, roll
  for (int col = 0; col < 3; ++col) {
    Eigen::VectorXd dp;
    lu->solve(-rq.col(col), dp);
    dl_dq.col(col) += dl.d_pressure * dp;
  }
  s.stiffness = -dl_dq * dz;
}

}  // namespace

SteadySolution solve_fixed_attitude(const ReynoldsModel& reynolds, const Attitude& attitude,
                                    const SteadyOptions& options, const HeadDiskContact* contact) {
  options.validate();
  SteadySolution s;
  SteadyAirBearingSystem system(reynolds, AttitudeMode::kFixed, attitude, SuspensionStatics{});
  NewtonSolver newton(options.newton);
  newton.bind(system);
  Eigen::VectorXd x = system.initial_guess(attitude);
  const NewtonSummary summary = newton.solve(x);
  accumulate(s, summary);
  s.converged = summary.converged();
  s.message = summary.converged() ? "converged" : summary.report();
  finish(reynolds, contact, attitude, x, options.newton, s);
  return s;
}

SteadySolution solve_flying_attitude(const ReynoldsModel& reynolds,
                                     const SuspensionStatics& suspension, const Attitude& start,
                                     const SteadyOptions& options,
                                     const HeadDiskContact* contact) {
  options.validate();
  SteadySolution s;
  const int n = reynolds.cells();

  // 1. The pressure at the start attitude: a consistent start for the coupled system.
  const SteadySolution at_start = solve_fixed_attitude(reynolds, start, options, contact);
  for (const auto& sum : at_start.solves) accumulate(s, sum);
  Eigen::VectorXd x(n + 3);
  x.head(n) = at_start.converged ? at_start.pressure : Eigen::VectorXd::Ones(n);
  x.tail(3) << start.z_m, start.pitch_rad, start.roll_rad;

  // 2. The coupled solve; on failure, continuation in the gram load from the start force.
  auto coupled = [&](const SuspensionStatics& statics, Eigen::VectorXd& guess) {
    SteadyAirBearingSystem system(reynolds, AttitudeMode::kFlying, start, statics, contact);
    NewtonSolver newton(options.newton);
    newton.bind(system);
    const NewtonSummary summary = newton.solve(guess);
    accumulate(s, summary);
    return summary;
  };
  Eigen::VectorXd trial = x;
  bool at_target = coupled(suspension, trial).converged();
  if (!at_target && options.max_continuation_stages > 0 && at_start.converged) {
    // The start's load: air bearing plus contact (if the start touches).
    const double f0 = at_start.loads.force_N + at_start.contact.total()[0];
    const double w = suspension.gram_load_N;
    Eigen::VectorXd stage_x = x;  // the last converged stage (or the start)
    double done = 0.0;            // fraction of the way from f0 to w reached
    double step = kFirstStageFraction;
    while (done < 1.0 && s.continuation_stages < options.max_continuation_stages &&
           step >= kSmallestStageFraction) {
      const double target = std::min(1.0, done + step);
      SuspensionStatics staged = suspension;
      staged.gram_load_N = target < 1.0 ? f0 + target * (w - f0) : w;  // the last stage: w itself
      trial = stage_x;
      ++s.continuation_stages;
      if (coupled(staged, trial).converged()) {
        stage_x = trial;
        done = target;
        step = std::min(kStageGrowth * step, 1.0);
      } else {
        step *= kStageCut;
      }
    }
    at_target = done >= 1.0;
    trial = stage_x;  // the target's solution, or the last load level that converged
    if (!at_target)
      s.message = "the load continuation reached " + std::to_string(f0 + done * (w - f0)) +
                  " N of the gram load " + std::to_string(w) + " N";
  }
  s.converged = at_target;
  if (s.converged) s.message = "converged";
  else if (s.message.empty()) s.message = s.solves.back().report();
  const Attitude a{trial[n], trial[n + 1], trial[n + 2]};
  finish(reynolds, contact, a, trial.head(n), options.newton, s);
  return s;
}

Attitude generic_start_attitude(const ReynoldsModel& reynolds) {
  return attitude_from_nominal(reynolds, kGenericStartFlyHeight_m, kGenericStartPitch_rad, 0.0);
}

}  // namespace opshock
