#pragma once
// One implicit time step of the operational-shock problem as one nonlinear system
// (DESIGN.md 3): the air bearing's cell pressures, the suspension's and the disk's modal
// coordinates and velocities, the slider's and the disk plane's attitude, the relative attitude
// and its rate, and the loads the air bearing and the head-disk contact put on the slider.
//
// Unknowns, in this order (the last six are the dense border the linear solver eliminates):
//   P        cells()      non-dimensional pressures (Reynolds rows, with d(PH)/dt)
//   q_s, v_s Ns each      suspension modes (the slider is part of the suspension's structure:
//                         its attitude is the modes' value at the slider points)
//   q_d, v_d Nd each      disk modes (axisymmetric, with the disk plane under the slider)
//   h        Nc           the suspension's contacts (dimple, limiters): the part of each
//                         contact's force the linear modes do not carry (N,
//                         models/suspension_contacts.hpp); none without contacts
//   s        3            slider attitude (z_m, pitch_rad, roll_rad), absolute (disk frame)
//   d        3            disk plane under the slider (z_m, pitch_rad, roll_rad), absolute
//   w        3            relative rate d(s - d)/dt (m/s, rad/s)
//   r        3            relative attitude s - d, the attitude the gap sees
//   f        3            loads on the slider beyond the static preload (N, N m, N m)
// Rows:
//   Reynolds(P, r; d(PH)/dt)                                         = 0
//   modal rows of the suspension with loads f at slider_z/pitch/roll and -h_k w_kp at the
//   contacts' points                                                 = 0 (ModalStructure)
//   modal rows of the disk with loads -f at plane_z/pitch/roll       = 0 (the reaction)
//   s - s0 - Phi_s q_s = 0,   d - Phi_d q_d = 0,   w - Phi_s v_s + Phi_d v_d = 0,
//   r - s + d = 0,
//   h_k - (N_k(c_k, dc_k/dt) - k_lin,k c_k - h_rest,k) = 0 for each suspension contact,
//   f - (L_air(P, r) + L_contact(r, w) - L_static) = 0,
// s0 the slider's steady flying attitude (the structures at rest, q = 0, under the preload)
// and L_static the loads the steady air bearing and contact carry there: the steady solve made
// them equal to the suspension's static loads on the slider (the gram load at the load offset
// and the gimbal's torques at s0, DESIGN.md 2.3), to its tolerance; taking them from the
// steady pressures makes the state at rest an exact solution, so with no shock every row
// vanishes and the state stays put.
// The structures' linear models are about that loaded equilibrium, so only load changes f
// drive them; the shock enters through the modes' participation factors (body force +m a(t)).

#include "core/jacobian_block.hpp"
#include "core/transient_system.hpp"
#include "models/head_disk_contact.hpp"
#include "models/modal_structure.hpp"
#include "models/reynolds.hpp"
#include "models/shock_pulse.hpp"
#include "models/suspension_contacts.hpp"
#include "models/steady_air_bearing_system.hpp"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace opshock {

struct ShockSystemLayout {
  int pressure = 0, suspension_q = 0, suspension_v = 0, disk_q = 0, disk_v = 0;
  int suspension_contacts = 0;
  int slider = 0, plane = 0, rate = 0, relative = 0, loads = 0, size = 0;
};

// Everything a history row needs at a state.
struct ShockSystemOutputs {
  Attitude slider, plane, relative, relative_rate;
  AirBearingLoads air;
  HeadDiskContact::Loads contact{};
  HeadDiskContact::Energy contact_energy{};  // the contact's energies and powers
  // The sharp air-bearing surface's gap at the nominal point, and the real surface's (the
  // blended one the contact acts on) where the face meets the outline's blend nearest it:
  // the nominal point moved into the outline inset by the blend radius.
  double nominal_fly_height_m = 0.0;
  double nominal_surface_gap_m = 0.0;
  std::vector<double> poi_gap_m;  // at the slider's points of interest
  // The real surface's lowest gap and where (HeadDiskContact::lowest_surface_gap, with the
  // nominal surface point among the candidates, so it never lies above nominal_surface_gap_m);
  // without a contact model, the sharp surface's over the Reynolds nodes and the nominal point.
  ReynoldsModel::MinGap min_gap{};
  ReynoldsModel::MinGap min_node_gap{};  // the sharp surface's over the Reynolds nodes
  std::vector<SuspensionContacts::State> suspension_contacts;  // in the contacts' order
};

class ShockSystem final : public TransientSystem {
 public:
  // `contact` may be null (no head-disk contact), `suspension_contacts` too (the suspension's
  // dimple then is the modes' linear spring, without limiters; it must be built on
  // `suspension`'s points). Models are referenced, not copied.
  // steady_pressure (cells()) and steady_slider_attitude: the steady flying solution.
  ShockSystem(const ReynoldsModel& reynolds, const ModalStructure& suspension,
              const ModalStructure& disk, const ShockPulse& pulse,
              const Eigen::VectorXd& steady_pressure, const Attitude& steady_slider_attitude,
              const HeadDiskContact* contact,
              const SuspensionContacts* suspension_contacts = nullptr);

  const ShockSystemLayout& layout() const { return layout_; }

  int size() const override { return layout_.size; }
  void declare_pattern(SparsityPatternBuilder& pattern) const override;
  void bind_jacobian(const CscMatrix& jacobian) override;
  // The step to `level` (its time, BDF coefficients and the contact's history).
  void evaluate(const TimeLevel& level, const Eigen::VectorXd& x, Eigen::VectorXd& residual,
                CscMatrix* jacobian) const override;
  Eigen::VectorXd residual_scale() const override;
  Eigen::VectorXd unknown_scale() const override;
  int dense_border_size() const override { return 6; }
  bool project(Eigen::VectorXd& x) const override;

  int storage_size() const override;
  Eigen::VectorXd storage(const Eigen::VectorXd& x) const override;
  // Displacements and angles (slider, plane, relative) at `displacement_tolerance_m` (angles
  // through the slider's half length); pressures, modal coordinates, rates and loads are not
  // controlled. Set by set_error_tolerance (default 1e-11 m).
  Eigen::VectorXd error_tolerance() const override;
  // The relative attitude's (the gap's) relative tolerance scales with at most
  // `gap_error_scale_cap_m` (angles through the slider's half length): the gap must be as
  // accurate in nanometres when the slider comes back from a flight micrometres high as while
  // it flies; the absolute attitudes of the slider and the disk plane are not capped (their
  // excursions, e.g. the disk's ringing, are controlled relative to their size). Infinity
  // (the default) caps nothing.
  Eigen::VectorXd error_scale_cap() const override;
  // The memory: the contact's history (ContactHistory::to_memory, kept by
  // HeadDiskContact::accepted_history), none without a contact model.
  std::vector<double> initial_memory() const override;
  std::vector<double> accepted_memory(const TimeLevel& level,
                                      const Eigen::VectorXd& x) const override;

  // With a head-disk contact, one event function, "surface_gap" (m): the lowest gap of the
  // slider's real surface at the relative attitude (HeadDiskContact::lowest_surface_gap), whose
  // fall through zero is an impact's onset, wherever the screening's lower bound
  // (ContactSurface::lowest_bound_m) is below kEventGateFactor times the displacement
  // tolerance; above that, the bound itself. The real surface's search costs milliseconds
  // (tens of screening cells searched while the slider flies level), the bound microseconds;
  // the bound is below the gap, so where it is used g is positive and at most jumps up into
  // the gap at the gate: it never shows a crossing that is not one, and a crossing's onset
  // located from bounds at the earlier states is corrected by the landing attempts, whose
  // states are below the gate. Its tolerance is kEventToleranceFactor times the displacement
  // tolerance (the onset's time error that over the approach speed) and its restart change
  // kEventRestartFactor times it (the first step in contact goes about that deep). None
  // without a contact.
  std::vector<EventFunction> event_functions() const override;
  Eigen::VectorXd event_values(const Eigen::VectorXd& x) const override;
  static constexpr double kEventToleranceFactor = 10.0;
  static constexpr double kEventRestartFactor = 100.0;
  static constexpr double kEventGateFactor = 100.0;

  void set_error_tolerance(double displacement_tolerance_m,
                           double gap_error_scale_cap_m = std::numeric_limits<double>::infinity());

  // The state at rest: the steady pressures, structures at rest, s = r = s0, d = 0, f = 0.
  Eigen::VectorXd initial_state() const;

  // The outputs at state x with the contact's memory `memory` (e.g. a TimeLevel's).
  ShockSystemOutputs outputs(const std::vector<double>& memory, const Eigen::VectorXd& x) const;
  const ReynoldsModel& reynolds() const { return reynolds_; }
  const Eigen::Vector3d& static_loads() const { return static_loads_; }

 private:
  // The derivatives of the load rows' right-hand side (L_air + L_contact) at a state.
  struct LoadDerivatives {
    const AirBearingLoadJacobian& air;
    const Eigen::Matrix3d& contact_attitude;
    const Eigen::Matrix3d& contact_rate;
    const std::vector<SuspensionContacts::State>& suspension_contacts;
  };

  Attitude attitude_at(const Eigen::VectorXd& x, int offset) const;
  std::vector<SuspensionContacts::State> suspension_contact_states(const Eigen::VectorXd& x) const;
  void contact_loads(const Eigen::VectorXd& x, const std::vector<double>& memory,
                     HeadDiskContact::Loads& loads, Eigen::Matrix3d* d_attitude,
                     Eigen::Matrix3d* d_rate, HeadDiskContact::Energy* energy = nullptr) const;
  // The coupling block, entry by entry with its value, in one walk: the constant rows of s,
  // d, w, r and the modal rows' load columns, then the load rows (with `d`; null: the pattern
  // only, values 0). The block's entries and the values evaluate() writes both come from it,
  // so they cannot fall out of order.
  template <class Visit>
  void visit_coupling(const LoadDerivatives* d, Visit&& visit) const;
  JacobianEntries coupling_entries() const;

  const ReynoldsModel& reynolds_;
  const ModalStructure& suspension_;
  const ModalStructure& disk_;
  const ShockPulse& pulse_;
  const HeadDiskContact* contact_;
  const SuspensionContacts* suspension_contacts_;
  int contacts_ = 0;  // suspension contacts
  Eigen::VectorXd p0_;
  Attitude s0_;
  Eigen::Vector3d static_loads_;
  ShockSystemLayout layout_;
  int suspension_points_ = 0, disk_points_ = 0;
  std::vector<int> slider_point_, plane_point_;          // point indices of z, pitch, roll
  Eigen::Matrix<double, 3, Eigen::Dynamic> phi_slider_;  // suspension modes at the slider
  Eigen::Matrix<double, 3, Eigen::Dynamic> phi_plane_;   // disk modes at the disk plane
  double displacement_tolerance_m_ = 1e-11;
  double gap_error_scale_cap_m_ = std::numeric_limits<double>::infinity();

  JacobianBlock reynolds_block_, suspension_block_, disk_block_, coupling_block_;
};

}  // namespace opshock
