// The suspension's own contacts (models/suspension_contacts.hpp,
// tests/support/structure_contact_system.hpp): the no-tension dashpot's restitution against an
// integrated impact, the smooth ramp, and a lumped two-mass drive (load-beam tip on its spring,
// slider on the dimple and on an air-bearing spring, with and without a limiter) through the
// modal rows, BDF2 and Newton against an independent integration of the same masses in
// physical coordinates with the exact unilateral laws and located events.

#include "core/transient_system.hpp"
#include "models/modal_import.hpp"
#include "models/modal_structure.hpp"
#include "models/shock_pulse.hpp"
#include "models/suspension_contacts.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "solvers/newton_solver.hpp"
#include "support/structure_contact_system.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

namespace opshock {
namespace {

using test_support::StructureContactSystem;

constexpr double kG = 9.80665;

// Classic RK4 on y' = f(t, y), with each step that crosses a sign change of event(t, y) cut
// at the crossing (bisection of the step), so a law that is not smooth there keeps RK4's order.
template <int N>
struct EventRk4 {
  using State = std::array<double, N>;
  std::function<State(double, const State&)> f;
  std::function<double(const State&)> event;

  State step(double t, const State& y, double h) const {
    const auto axpy = [](const State& a, double s, const State& b) {
      State r;
      for (int i = 0; i < N; ++i) r[i] = a[i] + s * b[i];
      return r;
    };
    const State k1 = f(t, y), k2 = f(t + h / 2, axpy(y, h / 2, k1));
    const State k3 = f(t + h / 2, axpy(y, h / 2, k2)), k4 = f(t + h, axpy(y, h, k3));
    State r;
    for (int i = 0; i < N; ++i) r[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return r;
  }
  // Advances (t, y) by h, landing on an event inside the step first; true if it did.
  bool advance(double& t, State& y, double h) const {
    const double e0 = event(y);
    State y1 = step(t, y, h);
    if ((e0 >= 0.0) == (event(y1) >= 0.0)) {
      t += h;
      y = y1;
      return false;
    }
    double lo = 0.0, hi = h;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((event(step(t, y, mid)) >= 0.0) == (e0 >= 0.0) ? lo : hi) = mid;
    }
    y = step(t, y, hi);
    t += hi;
    return true;
  }
};

TEST(SuspensionContacts, RestitutionOfTheNoTensionDashpotMatchesAnIntegratedImpact) {
  // A unit mass at 1 m/s onto k = 1 N/m with N = max(k x + d x', 0): rebound speed / 1 m/s.
  for (const double e : {0.2, 0.5, 0.8, 0.95}) {
    const double zeta = restitution_damping_ratio(e);
    EXPECT_NEAR(no_tension_restitution(zeta), e, 1e-12);
    const double d = 2.0 * zeta;
    EventRk4<2> rk;
    rk.f = [&](double, const std::array<double, 2>& y) {
      return std::array<double, 2>{y[1], -std::max(y[0] + d * y[1], 0.0)};
    };
    rk.event = [&](const std::array<double, 2>& y) { return y[0] + d * y[1]; };
    std::array<double, 2> y{0.0, 1.0};
    double t = 0.0;
    // The force starts at d x' > 0 and the contact ends where it returns to zero.
    while (!rk.advance(t, y, 1e-4) && t < 10.0) {}
    EXPECT_NEAR(-y[1], e, 1e-8) << "restitution " << e;
  }
  EXPECT_EQ(restitution_damping_ratio(1.0), 0.0);
  EXPECT_THROW(restitution_damping_ratio(0.1), std::invalid_argument);  // below exp(-2)
  EXPECT_THROW(restitution_damping_ratio(0.0), std::invalid_argument);
  EXPECT_THROW(restitution_damping_ratio(1.5), std::invalid_argument);
}

TEST(SuspensionContacts, RampIsTheLinearLawAwayFromZeroWithAContinuousSlope) {
  const double e = 1e-4;
  double slope = 0.0;
  EXPECT_EQ(contact_ramp(40 * e, e, &slope), 40 * e);
  EXPECT_EQ(slope, 1.0);
  EXPECT_LT(contact_ramp(-40 * e, e, &slope), 1e-17 * e);
  EXPECT_LT(slope, 1e-17);
  EXPECT_NEAR(contact_ramp(0.0, e, &slope), e * std::log(2.0), 1e-18);
  EXPECT_EQ(slope, 0.5);
  for (const double s : {-3 * e, -0.5 * e, 0.2 * e, 2 * e}) {
    const double h = 1e-6 * e;
    const double fd = (contact_ramp(s + h, e) - contact_ramp(s - h, e)) / (2 * h);
    contact_ramp(s, e, &slope);
    EXPECT_NEAR(slope, fd, 1e-7) << s / e;
  }
}

// A stiff contact (k = 1e10 N/m, 1 nm clearance) carries no force worth the name while apart: its
// smoothing width is capped (kSuspensionContactMaxSmoothing_N), so the force at a gap of 0.27 nm
// is nil (it was 64 mN, four gram loads, with the width k times 0.1 nm), and at the gap's close
// at most e ln 2; it touches exactly where its force reaches e ln 2.
TEST(SuspensionContacts, AStiffContactCarriesNoForceApartAndTouchesWhereItsForceDoes) {
  SuspensionContactParams limiter;
  limiter.name = "limiter stiff";
  limiter.point_weights = {{0, 1.0}};
  limiter.closure_at_rest_m = -1e-9;
  limiter.stiffness_N_per_m = 1e10;
  limiter.effective_mass_kg = 1.6e-6;
  const SuspensionContacts contacts({limiter}, Eigen::MatrixXd::Identity(1, 1));
  const double e = contacts.smoothing_width_N(0);
  EXPECT_EQ(e, kSuspensionContactMaxSmoothing_N);
  const auto at_gap = [&](double gap_m) {
    Eigen::VectorXd q(1), v = Eigen::VectorXd::Zero(1);
    q << 1e-9 - gap_m;  // closure = -1 nm + q
    return contacts.state(0, q, v);
  };
  const SuspensionContacts::State apart = at_gap(0.27e-9);
  EXPECT_FALSE(apart.touching);
  EXPECT_LT(apart.force_N, 1e-12);
  const SuspensionContacts::State edge = at_gap(0.0);
  EXPECT_TRUE(edge.touching);
  EXPECT_NEAR(edge.force_N, e * std::log(2.0), 1e-18);
  const SuspensionContacts::State just_apart = at_gap(1e-18);
  EXPECT_FALSE(just_apart.touching);
  EXPECT_LE(just_apart.force_N, e * std::log(2.0));
  const SuspensionContacts::State closed = at_gap(-1e-9);
  EXPECT_TRUE(closed.touching);
  EXPECT_NEAR(closed.force_N, 1e10 * 1e-9, 1e-15);
  // A soft contact keeps its width of k times 0.1 nm (the default dimple's 50 uN).
  limiter.stiffness_N_per_m = 5e5;
  EXPECT_EQ(SuspensionContacts({limiter}, Eigen::MatrixXd::Identity(1, 1)).smoothing_width_N(0),
            5e5 * kSuspensionContactSmoothing_m);
}

// The lumped drive: the load-beam tip M on its spring K to the casing, the slider m on an
// air-bearing spring k_a to the disk and on the dimple k_d with preload F_p between them;
// displacements from the loaded equilibrium, the shock a body force +m a(t).
struct LumpedDrive {
  double M = 4e-6, m = 1.6e-6;
  double K = 4e-6 * std::pow(2 * M_PI * 800.0, 2), k_air = 1e5;
  double k_dimple = 5e5, preload = 15e-3, restitution = 0.5;
  double amplitude_G = 400.0, width_s = 1e-3;
  // Modal damping of the closed-dimple modes (the pulse's onset rings the slider's 100 kHz mode
  // on the dimple; undamped, that ringing would decide the separation time to a few per cent).
  double modal_damping_ratio = 0.02;
  // A limiter between tip and slider (none when its stiffness is 0): catches the slider once
  // it hangs `clearance` below the tip (u_tip - u_slider > clearance).
  double limiter_stiffness = 0.0, limiter_clearance = 0.6e-6, limiter_restitution = 0.5;

  double damping() const {
    return 2.0 * restitution_damping_ratio(restitution) * std::sqrt(k_dimple * m);
  }
  // The closed-dimple linear model's modes, points dimple_z (the tip) and slider_z.
  Eigen::Matrix2d mass() const { return Eigen::Vector2d(M, m).asDiagonal(); }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eigen() const {
    Eigen::Matrix2d k;
    k << K + k_dimple, -k_dimple, -k_dimple, k_dimple + k_air;
    return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d>(k, mass());
  }
  ModalStructure structure() const {
    const auto eig = eigen();
    std::vector<ModalStructureMode> modes;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d phi = eig.eigenvectors().col(i);
      modes.push_back({std::sqrt(eig.eigenvalues()[i]), modal_damping_ratio,
                       phi.dot(mass() * Eigen::Vector2d(1, 1))});
    }
    // The slider's attitude is not a DOF here (zero rows); the limiter acts at the tip.
    Eigen::MatrixXd values = Eigen::MatrixXd::Zero(5, 2);
    values.topRows(2) = eig.eigenvectors();
    values.row(4) = values.row(0);
    return ModalStructure(modes, values,
                          {"dimple_z", "slider_z", "slider_pitch", "slider_roll",
                           load_beam_column("tab")});
  }
  // The physical damping matrix of that modal damping: M Phi diag(2 zeta omega) Phi' M.
  Eigen::Matrix2d damping_matrix() const {
    const auto eig = eigen();
    const Eigen::Vector2d c = 2.0 * modal_damping_ratio * eig.eigenvalues().cwiseSqrt();
    return mass() * eig.eigenvectors() * c.asDiagonal() * eig.eigenvectors().transpose() *
           mass();
  }
  SuspensionContactsParams contacts(bool separation) const {
    SuspensionContactsParams p;
    p.dimple_separation = separation;
    p.dimple_stiffness_N_per_m = k_dimple;
    p.dimple_restitution = restitution;
    p.preload_N = preload;
    p.slider_mass_kg = m;
    if (limiter_stiffness > 0.0)
      p.limiters = {{"tab", 0.0, 0.0, limiter_clearance, limiter_stiffness, limiter_restitution}};
    return p;
  }
};

// The dimple's closure c (m) over time, with the slider's displacement and the limiter's
// closure and force (0 without one).
struct ClosureHistory {
  std::vector<double> t, closure, slider, limiter_closure, limiter_force;
};

// Intervals where c < 0 (open), from linear interpolation between samples.
std::vector<std::pair<double, double>> open_intervals(const ClosureHistory& h) {
  std::vector<std::pair<double, double>> open;
  for (std::size_t i = 1; i < h.t.size(); ++i) {
    const double c0 = h.closure[i - 1], c1 = h.closure[i];
    if ((c0 < 0.0) == (c1 < 0.0)) continue;
    const double at = h.t[i - 1] + (h.t[i] - h.t[i - 1]) * c0 / (c0 - c1);
    if (c1 < 0.0) open.emplace_back(at, NAN);
    else if (!open.empty()) open.back().second = at;
  }
  return open;
}

ClosureHistory reference_history(const LumpedDrive& d, double t_end) {
  const double cd = d.damping(), c_rest = d.preload / d.k_dimple;
  const Eigen::Matrix2d c = d.damping_matrix();
  const double dl = d.limiter_stiffness > 0.0
                        ? 2.0 * restitution_damping_ratio(d.limiter_restitution) *
                              std::sqrt(d.limiter_stiffness * d.m)
                        : 0.0;
  // The limiter: L = max(k_l c_l + d_l c_l', 0), c_l = u_tip - u_slider - clearance.
  const auto limiter_arg = [&](const std::array<double, 4>& y) {
    return d.limiter_stiffness * (y[0] - y[1] - d.limiter_clearance) + dl * (y[2] - y[3]);
  };
  const ShockPulse pulse(ShockShape::kHalfSine, d.amplitude_G, d.width_s);
  // y = (u_tip, u_slider, v_tip, v_slider); N = max(F_p + k_d (u_s - u_t) + d (v_s - v_t), 0).
  EventRk4<4> rk;
  const auto force_arg = [&](const std::array<double, 4>& y) {
    return d.preload + d.k_dimple * (y[1] - y[0]) + cd * (y[3] - y[2]);
  };
  rk.f = [&](double t, const std::array<double, 4>& y) {
    const double n = std::max(force_arg(y), 0.0) - d.preload;
    const double l = d.limiter_stiffness > 0.0 ? std::max(limiter_arg(y), 0.0) : 0.0;
    const double a = pulse.acceleration_m_per_s2(t);
    const Eigen::Vector2d damping = c * Eigen::Vector2d(y[2], y[3]);
    return std::array<double, 4>{y[2], y[3], (-d.K * y[0] + n - l - damping[0]) / d.M + a,
                                 (-d.k_air * y[1] - n + l - damping[1]) / d.m + a};
  };
  // Events: the force's kink, the closure's sign (the measured quantity), the pulse's end.
  std::array<double, 4> y{0, 0, 0, 0};
  double t = 0.0;
  ClosureHistory h;
  const auto record = [&] {
    h.t.push_back(t);
    h.closure.push_back(c_rest + y[1] - y[0]);
    h.slider.push_back(y[1]);
    h.limiter_closure.push_back(y[0] - y[1] - d.limiter_clearance);
    h.limiter_force.push_back(d.limiter_stiffness > 0.0 ? std::max(limiter_arg(y), 0.0) : 0.0);
  };
  record();
  const double dt = 2e-8;
  while (t < t_end - 1e-15) {
    const double step = std::min(dt, t_end - t);
    const double to_pulse_end = d.width_s - t;
    // Either law's kink: their product changes sign where one of them does.
    rk.event = [&](const std::array<double, 4>& state) {
      return d.limiter_stiffness > 0.0 ? force_arg(state) * limiter_arg(state) : force_arg(state);
    };
    if (to_pulse_end > 1e-15 && to_pulse_end < step) {
      rk.advance(t, y, to_pulse_end);
    } else {
      rk.advance(t, y, step);
    }
    record();
  }
  return h;
}

ClosureHistory opshock_history(const LumpedDrive& d, double t_end, double tolerance_m,
                               int* steps = nullptr) {
  const ModalStructure structure = d.structure();
  const SuspensionContacts contacts = suspension_contacts(d.contacts(true), structure);
  const ShockPulse pulse(ShockShape::kHalfSine, d.amplitude_G, d.width_s);
  StructureContactSystem system(structure, contacts, pulse, tolerance_m);
  TransientStep step(system);
  NewtonSolver newton;
  newton.bind(step);
  Bdf2Options o;
  o.initial_step_s = 1e-8;
  o.max_step_s = 2e-6;
  o.rtol = 1e-12;
  Bdf2Integrator integrator(step, newton, o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(system.size());
  ClosureHistory h;
  const auto record = [&](double t, const Eigen::VectorXd& state) {
    h.t.push_back(t);
    h.closure.push_back(system.contact_state(0, state).closure_m);
    h.slider.push_back(system.point_displacements(state)[structure.point_index("slider_z")]);
    const bool limiter = contacts.size() > 1;
    h.limiter_closure.push_back(limiter ? system.contact_state(1, state).closure_m : 0.0);
    h.limiter_force.push_back(limiter ? system.contact_state(1, state).force_N : 0.0);
  };
  record(0.0, x);
  const Bdf2Summary s = integrator.integrate(
      0.0, t_end, x, pulse.step_boundaries_s(),
      [&](const Bdf2StepInfo& info, const Eigen::VectorXd& state) { record(info.time_s, state); },
      nullptr);
  EXPECT_TRUE(s.completed) << s.message;
  if (steps) *steps = s.steps;
  return h;
}

TEST(SuspensionContacts, LumpedDimpleSeparationAndFlightMatchAnIndependentIntegration) {
  const LumpedDrive drive;
  const double t_end = 0.9e-3;
  const ClosureHistory ref = reference_history(drive, t_end);
  int steps = 0;
  // The step control at 1e-12 m, a millionth of the opening: at 1e-11 m the separation comes
  // 1 % early (the error estimate lets the dashpot's transition through), at 1e-13 m it is
  // within 0.3 % of the reference, the smoothing's own offset.
  const ClosureHistory run = opshock_history(drive, t_end, 1e-12, &steps);
  const auto ref_open = open_intervals(ref), run_open = open_intervals(run);
  ASSERT_GE(ref_open.size(), 1u);
  ASSERT_GE(run_open.size(), 1u);
  // The first separation is the slider's long flight while the load beam swings away.
  const auto [ref_sep, ref_close] = ref_open.front();
  const auto [run_sep, run_close] = run_open.front();
  ASSERT_TRUE(std::isfinite(ref_close) && std::isfinite(run_close));
  const auto max_opening = [](const ClosureHistory& h, double from, double to) {
    double opening = 0.0;
    for (std::size_t i = 0; i < h.t.size(); ++i)
      if (h.t[i] >= from && h.t[i] <= to) opening = std::max(opening, -h.closure[i]);
    return opening;
  };
  const double ref_opening = max_opening(ref, ref_sep, ref_close);
  const double run_opening = max_opening(run, run_sep, run_close);
  std::printf("lumped dimple: separation %.5f / %.5f ms, closes %.5f / %.5f ms, opening "
              "%.4f / %.4f um (reference / opshock, %d steps)\n",
              ref_sep * 1e3, run_sep * 1e3, ref_close * 1e3, run_close * 1e3,
              ref_opening * 1e6, run_opening * 1e6, steps);
  EXPECT_GT(ref_close - ref_sep, 0.5 * drive.width_s * 0.5);  // a real flight, not a chatter
  EXPECT_NEAR(run_sep, ref_sep, 0.01 * ref_sep);
  EXPECT_NEAR(run_close - run_sep, ref_close - ref_sep, 0.01 * (ref_close - ref_sep));
  EXPECT_NEAR(run_opening, ref_opening, 0.01 * ref_opening);
  // The slider's flight: its displacement over the open interval, sampled on the reference's
  // points, within 1 % of its range.
  double range = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < ref.t.size(); ++i)
    if (ref.t[i] >= ref_sep && ref.t[i] <= ref_close) range = std::max(range, std::abs(ref.slider[i]));
  for (std::size_t i = 0, j = 1; i < ref.t.size(); ++i) {
    if (ref.t[i] < ref_sep || ref.t[i] > ref_close) continue;
    while (j + 1 < run.t.size() && run.t[j] < ref.t[i]) ++j;
    const double w = (ref.t[i] - run.t[j - 1]) / (run.t[j] - run.t[j - 1]);
    const double u = run.slider[j - 1] + w * (run.slider[j] - run.slider[j - 1]);
    worst = std::max(worst, std::abs(u - ref.slider[i]));
  }
  EXPECT_LT(worst, 0.01 * range) << "slider's flight: worst " << worst << " m of " << range;
}

// Modes whose dimple never deforms (an FE with a rigid dimple) cannot open it: refused, unless
// the dimple is the bilateral spring; contacts of another structure are refused by the step.
TEST(SuspensionContacts, RigidDimpleAndForeignContactsAreRefused) {
  const LumpedDrive drive;
  const ModalStructure lumped = drive.structure();
  Eigen::MatrixXd values = lumped.point_values();
  values.row(1) = values.row(0);  // slider_z = dimple_z in every mode
  std::vector<ModalStructureMode> modes;
  for (int i = 0; i < lumped.modes(); ++i) modes.push_back(lumped.mode(i));
  const ModalStructure rigid(modes, values,
                             {"dimple_z", "slider_z", "slider_pitch", "slider_roll",
                              load_beam_column("tab")});
  try {
    suspension_contacts(drive.contacts(true), rigid);
    ADD_FAILURE() << "a rigid dimple was taken as one that can open";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the FE model's dimple is rigid"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(suspension_contacts(drive.contacts(false), rigid));
  const ModalStructure one_point({modes[0]}, Eigen::MatrixXd::Ones(2, 1), {"dimple_z", "slider_z"});
  const SuspensionContacts contacts = suspension_contacts(drive.contacts(true), lumped);
  const ShockPulse pulse(ShockShape::kHalfSine, 1.0, 1e-3);
  EXPECT_THROW(StructureContactSystem(one_point, contacts, pulse, 1e-12), std::invalid_argument);
}

// The same drive with a limiter 0.6 um below the tip (1e4 N/m, e = 0.5): it catches the slider
// during the flight, which ends sooner.
TEST(SuspensionContacts, LumpedLimiterCatchMatchesAnIndependentIntegration) {
  LumpedDrive drive;
  drive.limiter_stiffness = 1e4;
  const double t_end = 0.9e-3;
  const ClosureHistory ref = reference_history(drive, t_end);
  int steps = 0;
  const ClosureHistory run = opshock_history(drive, t_end, 1e-12, &steps);
  const auto first_catch = [](const ClosureHistory& h) {
    for (std::size_t i = 1; i < h.t.size(); ++i)
      if (h.limiter_closure[i - 1] < 0.0 && h.limiter_closure[i] >= 0.0)
        return h.t[i - 1] + (h.t[i] - h.t[i - 1]) * h.limiter_closure[i - 1] /
                                (h.limiter_closure[i - 1] - h.limiter_closure[i]);
    return std::numeric_limits<double>::quiet_NaN();
  };
  const auto peak = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const double ref_catch = first_catch(ref), run_catch = first_catch(run);
  const auto ref_open = open_intervals(ref), run_open = open_intervals(run);
  ASSERT_FALSE(ref_open.empty());
  ASSERT_FALSE(run_open.empty());
  const double ref_flight = ref_open.front().second - ref_open.front().first;
  const double run_flight = run_open.front().second - run_open.front().first;
  std::printf("lumped limiter: catches at %.5f / %.5f ms, peak force %.4f / %.4f mN, flight "
              "%.5f / %.5f ms (reference / opshock, %d steps)\n",
              ref_catch * 1e3, run_catch * 1e3, peak(ref.limiter_force) * 1e3,
              peak(run.limiter_force) * 1e3, ref_flight * 1e3, run_flight * 1e3, steps);
  ASSERT_TRUE(std::isfinite(ref_catch));
  // The limiter shortens the flight the same drive has without it.
  const auto free_open = open_intervals(reference_history(LumpedDrive{}, t_end));
  ASSERT_FALSE(free_open.empty());
  EXPECT_LT(ref_flight, 0.9 * (free_open.front().second - free_open.front().first));
  EXPECT_NEAR(run_catch, ref_catch, 0.01 * (ref_catch - ref_open.front().first));
  EXPECT_NEAR(peak(run.limiter_force), peak(ref.limiter_force), 0.01 * peak(ref.limiter_force));
  EXPECT_NEAR(run_flight, ref_flight, 0.01 * ref_flight);
}

}  // namespace
}  // namespace opshock
