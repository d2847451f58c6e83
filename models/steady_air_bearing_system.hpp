#pragma once
// The steady air bearing as one NonlinearSystem (DESIGN.md 3 without time derivatives):
//  - fixed attitude: unknowns are the cell pressures only, the attitude is given;
//  - flying attitude: the pressures and the slider attitude (z_m, pitch_rad, roll_rad) with
//    the suspension's static loads: gram load (toward the disk) at the load point (the slider
//    centre plus the load offset), and the gimbal's pitch and roll springs, torque-free at the
//    static attitudes. The disk plane is at rest (z = pitch = roll = 0).
// Rows of the flying attitude, SI: force  F_air + F_contact - W = 0 [N];
//   pitch  M_pitch,air + M_pitch,contact + W offset_x - k_pitch (pitch - PSA) = 0 [N m];
//   roll   M_roll,air + M_roll,contact - W offset_y - k_roll (roll - RSA) = 0 [N m],
// with the head-disk contact's static loads (asperity + elastic-plastic impact at zero rate,
// head_disk_contact.hpp) when a contact model is given, so a slider whose air bearing cannot
// carry the gram load clear of the disk settles partly on the asperities.

#include "core/jacobian_block.hpp"
#include "core/nonlinear_system.hpp"
#include "models/head_disk_contact.hpp"
#include "models/reynolds.hpp"

namespace opshock {

// The static loads the suspension puts on the slider.
// Every field is a configuration key: the values come from case_setup (suspension_statics), a
// value-initialized struct is all zeros.
struct SuspensionStatics {
  double gram_load_N = 0.0;
  double load_offset_x_m = 0.0;  // load point minus slider centre, x
  double load_offset_y_m = 0.0;
  double pitch_static_attitude_rad = 0.0;  // gimbal torque-free pitch (PSA)
  double roll_static_attitude_rad = 0.0;   // gimbal torque-free roll (RSA)
  double pitch_stiffness_Nm_per_rad = 0.0;
  double roll_stiffness_Nm_per_rad = 0.0;
};

enum class AttitudeMode { kFixed, kFlying };

class SteadyAirBearingSystem final : public NonlinearSystem {
 public:
  // `attitude`: the fixed attitude (kFixed); ignored for kFlying, whose attitude is unknown.
  // `contact` (may be null: no contact; referenced, not copied, built on the same Reynolds
  // cells): its static loads join the flying rows; unused for kFixed.
  SteadyAirBearingSystem(const ReynoldsModel& reynolds, AttitudeMode mode, const Attitude& attitude,
                         const SuspensionStatics& suspension,
                         const HeadDiskContact* contact = nullptr);

  int size() const override { return reynolds_.cells() + (mode_ == AttitudeMode::kFlying ? 3 : 0); }
  void declare_pattern(SparsityPatternBuilder& pattern) const override;
  void bind_jacobian(const CscMatrix& jacobian) override;
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                CscMatrix* jacobian) const override;
  Eigen::VectorXd residual_scale() const override;
  Eigen::VectorXd unknown_scale() const override;
  bool project(Eigen::VectorXd& x) const override;
  // The attitude couples to every pressure.
  int dense_border_size() const override { return mode_ == AttitudeMode::kFlying ? 3 : 0; }

  // A start vector: ambient pressure and the given attitude (flying) or just pressures.
  Eigen::VectorXd initial_guess(const Attitude& attitude) const;
  // The attitude in x (the fixed one for kFixed).
  Attitude attitude(const Eigen::VectorXd& x) const;
  // x with the attitude appended for kFixed (the Reynolds model's layout), else x.
  Eigen::VectorXd full_state(const Eigen::VectorXd& x) const;
  ReynoldsModel::Offsets offsets() const { return {0, reynolds_.cells()}; }
  AttitudeMode mode() const { return mode_; }
  const ReynoldsModel& reynolds() const { return reynolds_; }
  const HeadDiskContact* contact() const { return contact_; }

 private:
  const ReynoldsModel& reynolds_;
  AttitudeMode mode_;
  Attitude fixed_attitude_;
  SuspensionStatics suspension_;
  const HeadDiskContact* contact_;
  std::vector<int> reynolds_keep_;  // indices of Reynolds entries kept (before the blocks:
                                    // reynolds_block_'s initializer fills it)
  JacobianBlock reynolds_block_;    // Reynolds rows (attitude columns dropped when fixed)
  JacobianBlock load_block_;        // the three load rows over pressures and attitude (flying)
};

}  // namespace opshock
