#include "solvers/analysis/energy_balance.hpp"

#include <cmath>
#include <limits>

namespace opshock {

namespace {

// Milne's device (energy_balance.hpp): the local error over the distance to the extrapolation.
constexpr double kBdf2ErrorShare = 2.0 / 11.0;
constexpr double kBackwardEulerErrorShare = 1.0 / 3.0;
// The sums' rounding per step, in ulps of the terms' total size.
constexpr double kRoundingUlps = 16.0;

Eigen::Vector3d load_vector(const AirBearingLoads& l) {
  return {l.force_N, l.pitch_moment_Nm, l.roll_moment_Nm};
}

}  // namespace

EnergyBalance::EnergyBalance(const ShockSystem& system, const ModalStructure& suspension,
                             const ModalStructure& disk, const ShockPulse& pulse,
                             const SuspensionContacts* suspension_contacts, double t0_s,
                             const Eigen::VectorXd& x0, const ShockSystemOutputs& outputs0)
    : system_(system),
      suspension_(suspension),
      disk_(disk),
      pulse_(pulse),
      suspension_contacts_(suspension_contacts) {
  const ShockSystemLayout& l = system_.layout();
  air_loads_0_ = load_vector(system_.reynolds().loads(x0, {l.pressure, l.relative}));
  contact_loads_0_ = system_.static_loads() - air_loads_0_;
  points_[0] = {t0_s, modal(x0), powers(t0_s, x0, outputs0)};
  terms_.contact_elastic_energy_J = outputs0.contact_energy.elastic_J;
  terms_.contact_plastic_energy_J = outputs0.contact_energy.plastic_J;
  accepted_ = 1;
  energies(points_[0].modal, terms_.kinetic_J, terms_.strain_J);
  energy_0_J_ = terms_.kinetic_J + terms_.strain_J;
}

Eigen::VectorXd EnergyBalance::modal(const Eigen::VectorXd& x) const {
  const ShockSystemLayout& l = system_.layout();
  const int ns = suspension_.modes(), nd = disk_.modes();
  Eigen::VectorXd m(2 * ns + 2 * nd);
  m << x.segment(l.suspension_q, ns), x.segment(l.suspension_v, ns), x.segment(l.disk_q, nd),
      x.segment(l.disk_v, nd);
  return m;
}

void EnergyBalance::energies(const Eigen::VectorXd& m, double& kinetic_J,
                             double& strain_J) const {
  kinetic_J = strain_J = 0.0;
  int at = 0;
  for (const ModalStructure* s : {&suspension_, &disk_}) {
    const int n = s->modes();
    for (int i = 0; i < n; ++i) {
      const double w = s->mode(i).omega_rad_per_s, q = m[at + i], v = m[at + n + i];
      kinetic_J += 0.5 * v * v;
      strain_J += 0.5 * w * w * q * q;
    }
    at += 2 * n;
  }
}

double EnergyBalance::energy_change(const Eigen::VectorXd& m, const Eigen::VectorXd& d) const {
  double change = 0.0;
  int at = 0;
  for (const ModalStructure* s : {&suspension_, &disk_}) {
    const int n = s->modes();
    for (int i = 0; i < n; ++i) {
      const double w = s->mode(i).omega_rad_per_s;
      change += m[at + n + i] * d[at + n + i] + w * w * m[at + i] * d[at + i];
    }
    at += 2 * n;
  }
  return change;
}

EnergyBalance::Powers EnergyBalance::powers(double t_s, const Eigen::VectorXd& x,
                                            const ShockSystemOutputs& o) const {
  const ShockSystemLayout& l = system_.layout();
  Powers p;
  const double a = pulse_.acceleration_m_per_s2(t_s);
  const auto modal_powers = [&](const ModalStructure& s, int v) {
    for (int i = 0; i < s.modes(); ++i) {
      const ModalStructureMode& m = s.mode(i);
      p.shock_W += a * m.participation * x[v + i];
      p.damping_W += 2.0 * m.damping_ratio * m.omega_rad_per_s * x[v + i] * x[v + i];
    }
  };
  modal_powers(suspension_, l.suspension_v);
  modal_powers(disk_, l.disk_v);
  const Eigen::Vector3d w = x.segment<3>(l.rate), f = x.segment<3>(l.loads);
  const Eigen::Vector3d air =
      load_vector(system_.reynolds().loads(x, {l.pressure, l.relative})) - air_loads_0_;
  p.air_W = air.dot(w);
  p.contact_W = (f - air).dot(w);
  const HeadDiskContact::Energy& e = o.contact_energy;
  p.asperity_W = e.asperity_power_W - contact_loads_0_.dot(w);
  p.elastic_W = e.elastic_power_W;
  p.plastic_W = e.plastic_power_W;
  p.contact_damping_W = e.damping_power_W;
  p.remainder_W =
      (f - air - (o.contact.asperity + o.contact.impact - contact_loads_0_)).dot(w);
  if (suspension_contacts_) {
    const Eigen::VectorXd v = x.segment(l.suspension_v, suspension_.modes());
    for (int k = 0; k < suspension_contacts_->size(); ++k)
      p.suspension_contacts_W -=
          x[l.suspension_contacts + k] * suspension_contacts_->closure_row(k).dot(v);
  }
  return p;
}

void EnergyBalance::accept(double t_s, int order, const Eigen::VectorXd& x,
                           const ShockSystemOutputs& outputs) {
  const Point now{t_s, modal(x), powers(t_s, x, outputs)};
  const Point& before = points_[0];
  const double h = t_s - before.t_s;
  const auto trapezoid = [&](double Powers::*p) {
    return 0.5 * h * (before.powers.*p + now.powers.*p);
  };
  terms_.work_shock_J += trapezoid(&Powers::shock_W);
  terms_.work_air_bearing_J += trapezoid(&Powers::air_W);
  terms_.work_contact_J += trapezoid(&Powers::contact_W);
  terms_.work_suspension_contacts_J += trapezoid(&Powers::suspension_contacts_W);
  terms_.dissipated_damping_J += trapezoid(&Powers::damping_W);
  terms_.work_contact_asperity_J += trapezoid(&Powers::asperity_W);
  terms_.work_contact_elastic_J += trapezoid(&Powers::elastic_W);
  terms_.work_contact_plastic_J += trapezoid(&Powers::plastic_W);
  terms_.work_contact_damping_J += trapezoid(&Powers::contact_damping_W);
  terms_.work_contact_remainder_J += trapezoid(&Powers::remainder_W);
  terms_.contact_elastic_energy_J = outputs.contact_energy.elastic_J;
  terms_.contact_plastic_energy_J = outputs.contact_energy.plastic_J;
  energies(now.modal, terms_.kinetic_J, terms_.strain_J);
  terms_.residual_J = terms_.kinetic_J + terms_.strain_J - energy_0_J_ -
                      (terms_.work_shock_J + terms_.work_air_bearing_J + terms_.work_contact_J +
                       terms_.work_suspension_contacts_J - terms_.dissipated_damping_J);

  // The bound (energy_balance.hpp); the first step's parts wait for the second step.
  double bound_J = 0.0;
  if (accepted_ >= 2) {
    const Point& older = points_[1];
    const double slope_new = (now.powers.total_W() - before.powers.total_W()) / h;
    const double slope_old =
        (before.powers.total_W() - older.powers.total_W()) / (before.t_s - older.t_s);
    const double second_derivative = 2.0 * (slope_new - slope_old) / (t_s - older.t_s);
    bound_J += h * h * h * std::abs(second_derivative) / 12.0;
    Eigen::VectorXd predicted;
    double share = kBackwardEulerErrorShare;
    if (order == 2 && accepted_ >= 3) {
      const double t0 = before.t_s, t1 = older.t_s, t2 = points_[2].t_s;
      predicted = (t_s - t1) * (t_s - t2) / ((t0 - t1) * (t0 - t2)) * before.modal +
                  (t_s - t0) * (t_s - t2) / ((t1 - t0) * (t1 - t2)) * older.modal +
                  (t_s - t0) * (t_s - t1) / ((t2 - t0) * (t2 - t1)) * points_[2].modal;
      share = kBdf2ErrorShare;
    } else {
      const double t0 = before.t_s, t1 = older.t_s;
      predicted = (t_s - t1) / (t0 - t1) * before.modal + (t_s - t0) / (t1 - t0) * older.modal;
    }
    const double local_J =
        std::abs(energy_change(now.modal, share * (now.modal - predicted)));
    bound_J += local_J;
    if (accepted_ == 2) {
      // The first step (backward Euler from rest): the same P'', its local error scaled as
      // backward Euler's h^2 from this step's.
      const double h0 = before.t_s - older.t_s;
      bound_J += h0 * h0 * h0 * std::abs(second_derivative) / 12.0 + local_J * (h0 / h) * (h0 / h);
    }
  }
  // The rounding of the sums: a few ulps of every term's size each step.
  double size_J = terms_.kinetic_J + terms_.strain_J + energy_0_J_;
  for (const NamedEnergyTerm& term : kEnergyBalanceTerms) size_J += std::abs(terms_.*term.value);
  bound_J += kRoundingUlps * std::numeric_limits<double>::epsilon() * size_J;
  terms_.residual_bound_J += kEnergyBoundSafety * bound_J;

  points_[2] = std::move(points_[1]);
  points_[1] = std::move(points_[0]);
  points_[0] = now;
  ++accepted_;
}

}  // namespace opshock
