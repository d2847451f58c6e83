#include "models/steady_air_bearing_system.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// Entries of the Reynolds rows in the system's layout: all of them when flying, only the
// pressure columns when the attitude is fixed (then it is not an unknown).
JacobianEntries reynolds_entries(const ReynoldsModel& r, AttitudeMode mode,
                                 std::vector<int>& keep) {
  const ReynoldsModel::Offsets at{0, r.cells()};
  JacobianEntries all = r.jacobian_entries(at), kept;
  keep.clear();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (mode == AttitudeMode::kFlying || all[k].second < r.cells()) {
      kept.push_back(all[k]);
      keep.push_back(static_cast<int>(k));
    }
  return kept;
}

JacobianEntries load_entries(const ReynoldsModel& r, AttitudeMode mode) {
  JacobianEntries e;
  if (mode != AttitudeMode::kFlying) return e;
  const int n = r.cells();
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < n; ++c) e.emplace_back(n + row, c);
    for (int a = 0; a < 3; ++a) e.emplace_back(n + row, n + a);
  }
  return e;
}

}  // namespace

SteadyAirBearingSystem::SteadyAirBearingSystem(const ReynoldsModel& reynolds, AttitudeMode mode,
                                               const Attitude& attitude,
                                               const SuspensionStatics& suspension,
                                               const HeadDiskContact* contact)
    : reynolds_(reynolds),
      mode_(mode),
      fixed_attitude_(attitude),
      suspension_(suspension),
      contact_(contact),
      reynolds_block_(reynolds_entries(reynolds, mode, reynolds_keep_)),
      load_block_(load_entries(reynolds, mode)) {
  if (contact_ && &contact_->surface().slider() != &reynolds_.slider())
    throw std::invalid_argument("SteadyAirBearingSystem: the contact model is of another slider");
}

void SteadyAirBearingSystem::declare_pattern(SparsityPatternBuilder& pattern) const {
  reynolds_block_.declare(pattern);
  load_block_.declare(pattern);
}

void SteadyAirBearingSystem::bind_jacobian(const CscMatrix& jacobian) {
  reynolds_block_.bind(jacobian);
  load_block_.bind(jacobian);
}

Eigen::VectorXd SteadyAirBearingSystem::full_state(const Eigen::VectorXd& x) const {
  if (mode_ == AttitudeMode::kFlying) return x;
  const int n = reynolds_.cells();
  Eigen::VectorXd full(n + 3);
  full.head(n) = x;
  full[n] = fixed_attitude_.z_m;
  full[n + 1] = fixed_attitude_.pitch_rad;
  full[n + 2] = fixed_attitude_.roll_rad;
  return full;
}

Attitude SteadyAirBearingSystem::attitude(const Eigen::VectorXd& x) const {
  if (mode_ == AttitudeMode::kFixed) return fixed_attitude_;
  const int n = reynolds_.cells();
  return {x[n], x[n + 1], x[n + 2]};
}

Eigen::VectorXd SteadyAirBearingSystem::initial_guess(const Attitude& a) const {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(size());
  if (mode_ == AttitudeMode::kFlying) {
    const int n = reynolds_.cells();
    x[n] = a.z_m;
    x[n + 1] = a.pitch_rad;
    x[n + 2] = a.roll_rad;
  }
  return x;
}

void SteadyAirBearingSystem::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                                      CscMatrix* jacobian) const {
  const int n = reynolds_.cells();
  const Eigen::VectorXd full = full_state(x);
  Eigen::VectorXd r_full(n + 3);
  std::vector<double> values;
  reynolds_.evaluate(full, offsets(), nullptr, r_full, jacobian ? &values : nullptr);
  residual.head(n) = r_full.head(n);
  if (jacobian) {
    jacobian->set_zero();
    std::vector<double> kept(reynolds_keep_.size());
    for (std::size_t k = 0; k < kept.size(); ++k)
      kept[k] = values[static_cast<std::size_t>(reynolds_keep_[k])];
    reynolds_block_.scatter_add(kept, *jacobian);
  }
  if (mode_ != AttitudeMode::kFlying) return;

  AirBearingLoadJacobian dl;
  const AirBearingLoads loads = reynolds_.loads(full, offsets(), jacobian ? &dl : nullptr);
  const SuspensionStatics& s = suspension_;
  const Attitude a = attitude(x);
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  Eigen::Matrix3d d_contact = Eigen::Matrix3d::Zero();
  if (contact_) contact = contact_->loads(a, jacobian ? &d_contact : nullptr).total();
  residual[n] = loads.force_N + contact[0] - s.gram_load_N;
  residual[n + 1] = loads.pitch_moment_Nm + contact[1] + s.gram_load_N * s.load_offset_x_m -
                    s.pitch_stiffness_Nm_per_rad * (a.pitch_rad - s.pitch_static_attitude_rad);
  residual[n + 2] = loads.roll_moment_Nm + contact[2] - s.gram_load_N * s.load_offset_y_m -
                    s.roll_stiffness_Nm_per_rad * (a.roll_rad - s.roll_static_attitude_rad);
  if (jacobian) {
    std::vector<double> lv;
    lv.reserve(static_cast<std::size_t>(load_block_.size()));
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < n; ++c) lv.push_back(dl.d_pressure(row, c));
      for (int col = 0; col < 3; ++col) {
        double d = dl.d_attitude(row, col) + d_contact(row, col);
        if (row == 1 && col == 1) d -= s.pitch_stiffness_Nm_per_rad;
        if (row == 2 && col == 2) d -= s.roll_stiffness_Nm_per_rad;
        lv.push_back(d);
      }
    }
    load_block_.scatter_add(lv, *jacobian);
  }
}

Eigen::VectorXd SteadyAirBearingSystem::residual_scale() const {
  Eigen::VectorXd s(size());
  const int n = reynolds_.cells();
  s.head(n) = reynolds_.residual_scale();
  if (mode_ == AttitudeMode::kFlying) {
    const double w = std::max(suspension_.gram_load_N, 1e-6);
    const double l = reynolds_.slider().params().length_m;
    s[n] = w;
    s[n + 1] = w * l;
    s[n + 2] = w * l;
  }
  return s;
}

Eigen::VectorXd SteadyAirBearingSystem::unknown_scale() const {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(size());
  if (mode_ == AttitudeMode::kFlying) {
    const int n = reynolds_.cells();
    s[n] = 10e-9;     // a fly height
    s[n + 1] = 1e-4;  // a flying pitch
    s[n + 2] = 1e-4;
  }
  return s;
}

bool SteadyAirBearingSystem::project(Eigen::VectorXd& x) const {
  if (mode_ == AttitudeMode::kFlying) return reynolds_.project(x, offsets());
  Eigen::VectorXd full = full_state(x);
  const bool changed = reynolds_.project(full, offsets());
  x = full.head(reynolds_.cells());
  return changed;
}

}  // namespace opshock
