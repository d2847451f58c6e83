#pragma once
// The energy balance of a shock run (DESIGN.md 3): the structures' mechanical energy against
// the work of every load on them, integrated over the accepted steps.
//
// Per mass-normalized mode i of the suspension (the slider is part of its structure: its
// kinetic energy and the gimbal's and the dimple's linear strain energy are in these modes)
// and of the disk, relative to the casing and to the loaded equilibrium,
//   d/dt (v_i^2/2 + omega_i^2 q_i^2/2) = Gamma_i a(t) v_i - 2 zeta_i omega_i v_i^2
//                                        + v_i sum_p Phi(p, i) F_p,
// so E = sum_i (v_i^2 + omega_i^2 q_i^2)/2 changes by the works of
//   the shock's body force      P_shock   = a(t) sum_i Gamma_i v_i (both structures),
//   the air bearing             P_air     = (L_air(x) - L_air(x_0)) . w,
//   the head-disk contact       P_contact = (f - (L_air(x) - L_air(x_0))) . w,
//   the suspension's contacts   P_susp    = -sum_k h_k dc_k/dt (the part the modes do not carry),
// less the modal damping's dissipation D = sum_i 2 zeta_i omega_i v_i^2; w is the relative rate
// (the loads f act on the slider and -f on the disk plane) and f the load unknowns the
// structures' rows see. The suspension contacts' spring and dashpot parts are one term.
//
// The head-disk contact's work splits by the powers its model gives at the state
// (HeadDiskContact::Energy, models/head_disk_contact.hpp), each integrated like the others:
//   P_contact = P_asperity + P_elastic + P_plastic + P_damping + P_remainder,
//   P_asperity  = (L_asperity(x) - L_contact(x_0)) . w  (the steady contact loads, zero for
//                 a slider that flies clear, are part of the preload L_static),
//   P_elastic   = -dU_el/dt, U_el the half-space's elastic energy of the impact patches,
//   P_plastic   = -dU_pl/dt, U_pl the hardness times the plastic overlap,
//   P_damping   = Hunt-Crossley's part, <= 0 (its work's negative is dissipated),
//   P_remainder = (f - (L_air + L_contact - L_static)) . w, the load rows' Newton residual;
// the works sum to W_contact to rounding. U_el and U_pl themselves are kept beside them:
// -W_elastic and -W_plastic follow them to the time integration's error, and both return to
// zero after a release (the plastic cap keeps no dent: the impact's loss is the damping's).
//
// Each work is integrated over an accepted step [t_n, t_n+1] with the trapezoidal rule on its
// power; the residual is (E_n - E_0) - (W_shock + W_air + W_contact + W_susp - D).
//
// The bound the residual meets, summed over the accepted steps (h the step):
//   - the trapezoidal rule's error on the total power P = dE/dt, h^3 |P''| / 12, with P''
//     from the second divided difference of P over the step and the one before it (the
//     first step takes the second's);
//   - the energy of the step's local error, |sum_i v_i dv_i + omega_i^2 q_i dq_i| over the
//     modal coordinates, with the local error estimated from the distance to the
//     extrapolation of the earlier accepted states (Milne's device at constant step: BDF2's
//     error constant -2/9 against the quadratic extrapolation's 1 gives 2/11 of the distance;
//     backward Euler's 1/2 against the linear one's 1 gives 1/3);
//   - the sums' rounding, a few ulps of the terms' total size;
// times kEnergyBoundSafety for the terms of the next order (the change of the powers with the
// local error, the variable step's error constants).

#include "models/modal_structure.hpp"
#include "models/shock_pulse.hpp"
#include "models/shock_system.hpp"
#include "models/suspension_contacts.hpp"

#include <Eigen/Core>

#include <array>
#include <string>

namespace opshock {

// The energy terms at one history row (J): energies at the row, works from the start.
struct EnergyTerms {
  double kinetic_J = 0.0;   // sum_i v_i^2 / 2, both structures
  double strain_J = 0.0;    // sum_i omega_i^2 q_i^2 / 2, both structures
  double work_shock_J = 0.0;
  double work_air_bearing_J = 0.0;
  double work_contact_J = 0.0;              // head-disk: asperity and impact
  double work_suspension_contacts_J = 0.0;  // dimple and limiters beyond their linear springs
  double dissipated_damping_J = 0.0;        // modal damping, >= 0
  double residual_J = 0.0;  // (E - E_0) - (works - dissipated)
  double residual_bound_J = 0.0;
  // work_contact_J's parts (above), and the contact's energies at the row.
  double work_contact_asperity_J = 0.0;
  double work_contact_elastic_J = 0.0;
  double work_contact_plastic_J = 0.0;
  double work_contact_damping_J = 0.0;  // <= 0
  double work_contact_remainder_J = 0.0;
  double contact_elastic_energy_J = 0.0;  // U_el
  double contact_plastic_energy_J = 0.0;  // U_pl
};

// The terms the balance is made of, named, in a fixed order (EnergyTerms's fields but the
// residual and its bound), e.g. for the largest term.
struct NamedEnergyTerm {
  const char* name;
  double EnergyTerms::*value;
};
inline constexpr std::array<NamedEnergyTerm, 7> kEnergyBalanceTerms{{
    {"energy_kinetic_J", &EnergyTerms::kinetic_J},
    {"energy_strain_J", &EnergyTerms::strain_J},
    {"work_shock_J", &EnergyTerms::work_shock_J},
    {"work_air_bearing_J", &EnergyTerms::work_air_bearing_J},
    {"work_contact_J", &EnergyTerms::work_contact_J},
    {"work_suspension_contacts_J", &EnergyTerms::work_suspension_contacts_J},
    {"dissipated_damping_J", &EnergyTerms::dissipated_damping_J},
}};

// The head-disk contact's parts and energies (EnergyTerms's last fields), named, in order.
inline constexpr std::array<NamedEnergyTerm, 7> kContactEnergyTerms{{
    {"work_contact_asperity_J", &EnergyTerms::work_contact_asperity_J},
    {"work_contact_elastic_J", &EnergyTerms::work_contact_elastic_J},
    {"work_contact_plastic_J", &EnergyTerms::work_contact_plastic_J},
    {"work_contact_damping_J", &EnergyTerms::work_contact_damping_J},
    {"work_contact_remainder_J", &EnergyTerms::work_contact_remainder_J},
    {"contact_elastic_energy_J", &EnergyTerms::contact_elastic_energy_J},
    {"contact_plastic_energy_J", &EnergyTerms::contact_plastic_energy_J},
}};

// The factor on the leading-order bound for the terms of the next order.
inline constexpr double kEnergyBoundSafety = 2.0;

class EnergyBalance {
 public:
  // The models the run's `system` was built from (`suspension_contacts` may be null), its
  // initial state x0 and the system's outputs there (ShockSystem::outputs: the contact's
  // loads and energy). References are kept.
  EnergyBalance(const ShockSystem& system, const ModalStructure& suspension,
                const ModalStructure& disk, const ShockPulse& pulse,
                const SuspensionContacts* suspension_contacts, double t0_s,
                const Eigen::VectorXd& x0, const ShockSystemOutputs& outputs0);

  // After the accepted step to (t_s, x) by BDF of `order` (1 or 2), with the outputs at x.
  void accept(double t_s, int order, const Eigen::VectorXd& x,
              const ShockSystemOutputs& outputs);
  const EnergyTerms& terms() const { return terms_; }

 private:
  struct Powers {
    double shock_W = 0.0, air_W = 0.0, contact_W = 0.0, suspension_contacts_W = 0.0,
           damping_W = 0.0;
    // contact_W's parts.
    double asperity_W = 0.0, elastic_W = 0.0, plastic_W = 0.0, contact_damping_W = 0.0,
           remainder_W = 0.0;
    double total_W() const {
      return shock_W + air_W + contact_W + suspension_contacts_W - damping_W;
    }
  };
  struct Point {
    double t_s = 0.0;
    Eigen::VectorXd modal;  // q_s, v_s, q_d, v_d
    Powers powers;
  };

  Powers powers(double t_s, const Eigen::VectorXd& x, const ShockSystemOutputs& outputs) const;
  Eigen::VectorXd modal(const Eigen::VectorXd& x) const;
  void energies(const Eigen::VectorXd& modal, double& kinetic_J, double& strain_J) const;
  // sum_i v_i dv_i + omega_i^2 q_i dq_i at modal state `at` for a modal change `delta`.
  double energy_change(const Eigen::VectorXd& at, const Eigen::VectorXd& delta) const;

  const ShockSystem& system_;
  const ModalStructure& suspension_;
  const ModalStructure& disk_;
  const ShockPulse& pulse_;
  const SuspensionContacts* suspension_contacts_;
  Eigen::Vector3d air_loads_0_;
  Eigen::Vector3d contact_loads_0_;  // the steady contact loads: L_static - L_air(x_0)
  double energy_0_J_ = 0.0;
  std::array<Point, 3> points_;  // the last three accepted states, newest first
  int accepted_ = 0;             // accepted states so far (the initial one included)
  double first_step_local_J_ = 0.0;  // its local-error part, until its P'' is known
  EnergyTerms terms_;
};

}  // namespace opshock
