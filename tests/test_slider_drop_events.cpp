// A free rigid slider dropped on its corner (the default's box and blend without recesses or
// crown, tilted 10 and -8 mrad so that the corner's sphere of the blend radius touches), under
// the head-disk contact alone (no air, no suspension, no gravity; the asperity summits made
// sparse, eta = 1e3 / m^2), integrated by the BDF2 integrator with the slider's lowest
// real-surface gap (HeadDiskContact::lowest_surface_gap) as its event function:
//  - the onset: the slider starts 20 nm above the disk and comes down at 0.1 m/s in free
//    flight, so the lowest point touches at t = 20 nm / 0.1 m/s = 200 ns; the step lands there
//    and the impact's start (solvers/analysis/impacts.hpp) is within 1e-3 of the contact's
//    duration of it;
//  - the energy balance through the drop: the slider's kinetic energy against the contact's
//    work (the trapezoidal rule on the accepted steps' power L . w) closes within the bound
//    derived as energy_balance.hpp's (the trapezoidal rule's h^3 |P''| / 12 and the energy of
//    each step's local error, Milne's estimate, times kEnergyBoundSafety), and the energy the
//    impact dissipated is (1 - e^2) of the normal kinetic energy it came in with, e the
//    configured restitution, to the rotation's share (the corner's contact point moves a
//    little over the impact: 3 %); the impact's impulse is the momentum it reversed.

#include "core/transient_system.hpp"
#include "models/gap.hpp"
#include "models/head_disk_contact.hpp"
#include "models/slider_geometry.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/energy_balance.hpp"
#include "solvers/analysis/impacts.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "solvers/newton_solver.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock {
namespace {

constexpr double kDropSpeed_m_per_s = 0.1;
constexpr double kStartGap_m = 20e-9;
constexpr double kEventTolerance_m = 1e-12;

// Unknowns: the attitude a (z, pitch, roll) and its rate w; rows c0 a + h_a - w = 0 and
// M (c0 w + h_w) - L(a, w; history) = 0, M = diag(m, I_pitch, I_roll), L the contact's loads.
// The memory: the contact's history.
class DroppedSlider final : public TransientSystem {
 public:
  DroppedSlider(const HeadDiskContact& contact, const SliderGeometry& slider)
      : contact_(contact),
        mass_(slider.mass_kg(), slider.pitch_inertia_kg_m2(), slider.roll_inertia_kg_m2()),
        half_length_m_(0.5 * slider.params().length_m) {}
  int size() const override { return 6; }
  void declare_pattern(SparsityPatternBuilder& p) const override {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) p.add(i, j);
  }
  void bind_jacobian(const CscMatrix& jacobian) override {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) slot_[i][j] = jacobian.required_slot(i, j);
  }
  void evaluate(const TimeLevel& level, const Eigen::VectorXd& x, Eigen::VectorXd& r,
                CscMatrix* jacobian) const override {
    Eigen::Matrix3d da, dw;
    const HeadDiskContact::Loads l =
        contact_.loads(attitude(x, 0), attitude(x, 3), ContactHistory::from_memory(level.memory),
                       jacobian ? &da : nullptr, jacobian ? &dw : nullptr);
    const double c0 = level.c0_per_s;
    const Eigen::VectorXd& h = level.history_per_s;
    r.head<3>() = c0 * x.head<3>() + h.head<3>() - x.tail<3>();
    r.tail<3>() = mass_.cwiseProduct(c0 * x.tail<3>() + h.tail<3>()) - l.total();
    if (!jacobian) return;
    jacobian->set_zero();
    for (int i = 0; i < 3; ++i) {
      value(*jacobian, i, i) = c0;
      value(*jacobian, i, 3 + i) = -1.0;
      for (int j = 0; j < 3; ++j) {
        value(*jacobian, 3 + i, j) = -da(i, j);
        value(*jacobian, 3 + i, 3 + j) = -dw(i, j) + (i == j ? mass_[i] * c0 : 0.0);
      }
    }
  }
  Eigen::VectorXd unknown_scale() const override {
    Eigen::VectorXd s(6);
    const double z = 1e-9, angle = z / half_length_m_;
    s << z, angle, angle, kDropSpeed_m_per_s, kDropSpeed_m_per_s / half_length_m_,
        kDropSpeed_m_per_s / half_length_m_;
    return s;
  }
  Eigen::VectorXd residual_scale() const override {
    Eigen::VectorXd s(6);
    const Eigen::VectorXd u = unknown_scale();
    const double force = 1e-3;  // N
    s << u[3], u[4], u[5], force, force * half_length_m_, force * half_length_m_;
    return s;
  }
  int storage_size() const override { return 6; }
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override { return x; }
  Eigen::VectorXd error_tolerance() const override {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(6);
    t[0] = 1e-13;
    t[1] = t[2] = 1e-13 / half_length_m_;
    return t;
  }
  std::vector<double> initial_memory() const override { return ContactHistory{}.to_memory(); }
  std::vector<double> accepted_memory(const TimeLevel& level,
                                      const Eigen::VectorXd& x) const override {
    return contact_
        .accepted_history(attitude(x, 0), attitude(x, 3), ContactHistory::from_memory(level.memory))
        .to_memory();
  }
  std::vector<EventFunction> event_functions() const override {
    return {{"surface_gap", kEventTolerance_m, 1e-10}};
  }
  Eigen::VectorXd event_values(const Eigen::VectorXd& x) const override {
    return Eigen::VectorXd::Constant(1, contact_.lowest_surface_gap(attitude(x, 0)).gap_m);
  }

  static Attitude attitude(const Eigen::VectorXd& x, int k) { return {x[k], x[k + 1], x[k + 2]}; }
  const Eigen::Vector3d& mass() const { return mass_; }

 private:
  double& value(CscMatrix& j, int r, int c) const {
    return j.values[static_cast<std::size_t>(slot_[r][c])];
  }

  const HeadDiskContact& contact_;
  Eigen::Vector3d mass_;
  double half_length_m_;
  int slot_[6][6] = {};
};

SliderGeometryParams plain_slider() {
  SliderGeometryParams p = slider_geometry_params(default_config());
  p.layers.clear();
  p.crown_m = p.camber_m = p.twist_m = 0.0;
  return p;
}

struct DropRun {
  std::vector<ShockHistoryRow> rows;  // the fields impacts.hpp reads, the energy's
  Bdf2Summary integration;
  double kinetic_0_J = 0.0;
  double mass_kg = 0.0;
  double out_speed_z_m_per_s = 0.0;
};

double kinetic_J(const Eigen::Vector3d& mass, const Eigen::VectorXd& x) {
  return 0.5 * mass.dot(x.tail<3>().cwiseAbs2());
}

// Drops the slider; each accepted state a row with the contact's outputs, the event value and
// the energy balance (kinetic energy as strain_J = 0, the contact's work, the residual and its
// bound).
DropRun drop(double work_sign) {
  const SliderGeometry slider(plain_slider());
  ContactParams params = contact_params(default_config());
  params.summit_density_per_m2 = 1e3;  // no asperity contact to speak of
  const HeadDiskContact contact(params, slider);
  DroppedSlider system(contact, slider);
  TransientStep step(system);
  NewtonOptions newton_options;
  newton_options.residual_tolerance = 1e-10;
  NewtonSolver newton(newton_options);
  newton.bind(step);
  Bdf2Options o;
  o.initial_step_s = 1e-9;
  o.max_step_s = 2e-8;
  o.min_step_s = 1e-15;
  o.rtol = 1e-6;
  Bdf2Integrator integrator(step, newton, o);

  Attitude a{0.0, 10e-3, -8e-3};
  a.z_m = kStartGap_m - contact.lowest_surface_gap(a).gap_m;
  Eigen::VectorXd x(6);
  x << a.z_m, a.pitch_rad, a.roll_rad, -kDropSpeed_m_per_s, 0.0, 0.0;

  DropRun run;
  run.mass_kg = slider.mass_kg();
  run.kinetic_0_J = kinetic_J(system.mass(), x);
  // Energy: the work of L . w by the trapezoidal rule; the bound as energy_balance.hpp's.
  struct Point {
    double t, power;
    Eigen::VectorXd x;
  };
  std::vector<Point> past;  // newest last
  double work = 0.0, bound = 0.0;
  bool previous_landed = false;  // the last row is a step landed on the onset
  // The work of the load rows' residual Newton leaves (its tolerance times the rows' scale)
  // over the step's motion: the balance's floor in free flight.
  const Eigen::VectorXd row_scale = system.residual_scale();
  const auto newton_work = [&](double h, const Eigen::VectorXd& state) {
    return newton_options.residual_tolerance * h *
           row_scale.tail<3>().cwiseProduct(state.tail<3>()).cwiseAbs().sum();
  };
  const auto add_row = [&](double t, const Eigen::VectorXd& state, const std::vector<double>& memory,
                           double event_value, bool landed) {
    const HeadDiskContact::Loads l = contact.loads(DroppedSlider::attitude(state, 0),
                                                   DroppedSlider::attitude(state, 3),
                                                   ContactHistory::from_memory(memory), nullptr,
                                                   nullptr);
    const double power = work_sign * l.total().dot(state.tail<3>());
    if (!past.empty()) {
      const Point& p = past.back();
      const double h = t - p.t;
      work += 0.5 * h * (p.power + power);
      if (past.size() >= 2) {
        const Point& q = past[past.size() - 2];
        // P'' from the second divided difference; the local error from the quadratic (or,
        // after two states, linear) extrapolation (Milne: 2/11 at constant steps for BDF2).
        const double second =
            2.0 * ((power - p.power) / h - (p.power - q.power) / (p.t - q.t)) / (t - q.t);
        const double f = (t - p.t) / (p.t - q.t);
        const Eigen::VectorXd extrapolated = p.x + f * (p.x - q.x);
        const Eigen::Vector3d local = (2.0 / 11.0) * (state - extrapolated).tail<3>();
        // The step after the landing on the onset starts at the power's kink (zero before, the
        // contact's from the onset on, growing like a power of the penetration): P'' over
        // the previous, free-flight step says nothing of it. There the power is monotone
        // over the step, and the trapezoidal rule's error is at most h |P_1 - P_0| / 2.
        const double quadrature = previous_landed ? 0.5 * h * std::abs(power - p.power)
                                                  : h * h * h * std::abs(second) / 12.0;
        bound += kEnergyBoundSafety * (quadrature +
                                       std::abs(system.mass().cwiseProduct(state.tail<3>())
                                                    .dot(local)) +
                                       newton_work(h, state));
      }
    }
    past.push_back({t, power, state});
    previous_landed = landed;
    ShockHistoryRow row;
    row.time_s = t;
    row.impact_force_N = l.impact_force_N;
    row.max_contact_pressure_Pa = l.max_impact_pressure_Pa;
    row.max_penetration_m = l.max_penetration_m;
    row.penetration_point_m = l.penetration_point_m;
    row.surface_event_gap_m = event_value;
    row.landed_on_impact = landed;
    row.energy.kinetic_J = kinetic_J(system.mass(), state);
    row.energy.work_contact_J = work;
    row.energy.residual_J = (row.energy.kinetic_J - run.kinetic_0_J) - work;
    row.energy.residual_bound_J = bound + 8.0 * 1e-16 * (run.kinetic_0_J + std::abs(work));
    run.rows.push_back(row);
  };
  add_row(0.0, x, system.initial_memory(), kStartGap_m, false);
  // Until 1 us after the impact's release (or 3 us: it takes about 0.5 us).
  run.integration = integrator.integrate(
      0.0, 3e-6, x, {}, [&](const Bdf2StepInfo& info, const Eigen::VectorXd& state) {
        add_row(info.time_s, state, *info.memory, (*info.event_values)[0], info.event == 0);
      });
  run.out_speed_z_m_per_s = x[3];
  return run;
}

TEST(SliderDropEvents, OnsetLandsOnTheClosedFormAndTheEnergyBalanceCloses) {
  const DropRun run = drop(1.0);
  ASSERT_TRUE(run.integration.completed) << run.integration.message;
  const std::vector<Impact> impacts = find_impacts(run.rows);
  ASSERT_EQ(impacts.size(), 1u);
  const Impact& i = impacts.front();
  ASSERT_FALSE(i.ongoing);
  const double onset = kStartGap_m / kDropSpeed_m_per_s;
  const double duration = i.end_time_s - i.start_time_s;
  const ShockHistoryRow& last = run.rows.back();
  const ContactParams params = contact_params(default_config());
  const double e = params.coefficient_of_restitution;
  // The corner's normal motion has the effective mass 1 / (1/m + x^2 / I_pitch + y^2 / I_roll),
  // (x, y) its arms from the centre: the energy it brings in, of which the restitution keeps e^2.
  const SliderGeometry slider(plain_slider());
  const Eigen::Vector2d arm = i.point_m - slider.center_m();
  const double effective_mass_kg =
      1.0 / (1.0 / slider.mass_kg() + arm.x() * arm.x() / slider.pitch_inertia_kg_m2() +
             arm.y() * arm.y() / slider.roll_inertia_kg_m2());
  const double normal_in_J =
      0.5 * effective_mass_kg * kDropSpeed_m_per_s * kDropSpeed_m_per_s;
  std::printf("onset %.6e s (closed form %.6e s, %+.3e of the %.4e s contact), landed %d, "
              "%d steps, %d rejected, %d event retries\n",
              i.start_time_s, onset, (i.start_time_s - onset) / duration, duration,
              i.landed_on_onset, run.integration.steps, run.integration.rejected(),
              run.integration.event_retries);
  std::printf("peak %.4f N at %.4e s, impulse %.5e N s (+- %.1e; momentum reversed %.5e), "
              "penetration %.3f nm; dissipated %.5e J, (1 - e^2) of the normal energy in "
              "%.5e J; residual %.3e J, bound %.3e J\n",
              i.peak_force_N, i.peak_time_s, i.impulse_N_s, i.impulse_error_N_s,
              run.mass_kg * (run.out_speed_z_m_per_s + kDropSpeed_m_per_s),
              i.max_penetration_m * 1e9, i.energy_dissipated_J, (1.0 - e * e) * normal_in_J,
              last.energy.residual_J, last.energy.residual_bound_J);
  EXPECT_TRUE(i.landed_on_onset);
  EXPECT_LE(std::abs(i.start_time_s - onset), 1e-3 * duration);
  // The balance closes at every row.
  int outside = 0;
  for (const ShockHistoryRow& r : run.rows)
    if (!(std::abs(r.energy.residual_J) <= r.energy.residual_bound_J)) ++outside;
  EXPECT_EQ(outside, 0) << "rows whose residual exceeds its bound";
  // The dissipation: the restitution's, to the rotation's share.
  constexpr double kRotationShare = 0.03;
  EXPECT_NEAR(i.energy_dissipated_J / ((1.0 - e * e) * normal_in_J), 1.0, kRotationShare);
  // The impulse: the z momentum the impact changed, to its trapezoidal rule's estimate (the
  // steps integrate the force by BDF2, the impulse by the trapezoidal rule) and rounding.
  const double momentum = run.mass_kg * (run.out_speed_z_m_per_s + kDropSpeed_m_per_s);
  EXPECT_NEAR(i.impulse_N_s, momentum, 3.0 * i.impulse_error_N_s + 1e-6 * momentum);
}

// The contact's work mis-signed: the balance misses its bound by far (the residual is then twice
// the energy the impact dissipated).
TEST(SliderDropEvents, MisSignedContactWorkMissesTheBound) {
  const DropRun run = drop(-1.0);
  ASSERT_TRUE(run.integration.completed) << run.integration.message;
  const EnergyTerms& e = run.rows.back().energy;
  std::printf("mis-signed: residual %.3e J, bound %.3e J\n", e.residual_J, e.residual_bound_J);
  EXPECT_GT(std::abs(e.residual_J), 10.0 * e.residual_bound_J);
}

}  // namespace
}  // namespace opshock
