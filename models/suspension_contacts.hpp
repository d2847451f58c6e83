#pragma once
// The suspension's own contacts (DESIGN.md 2.3): the dimple between load beam and flexure, a
// unilateral contact that carries the preload in compression and opens when the flexure pulls
// harder than the preload, and the limiters that catch the flexure when it has moved far
// enough from the load beam. Each is a contact between two points of the suspension's modal
// structure (models/modal_structure.hpp) along z.
//
// Closure c (m), > 0 in contact: c = c_rest + sum_p w_p u_p, u_p the displacements of the
// structure's points p from the loaded equilibrium and w_p the contact's weights, so dc/dq_i =
// sum_p w_p Phi(p, i). The dimple: c = preload / k + (u_slider_z - u_dimple_z) (it closes as the
// slider rises toward the load beam); a limiter at (x, y) from the slider centre with clearance
// g: c = (u_load_beam(x, y) - u_slider(x, y)) - g, u_slider(x, y) = z - pitch x + roll y (the
// gap's convention, models/gap.hpp), so it closes as the flexure hangs below the load beam.
//
// Contact force, compressive (N >= 0), a spring and dashpot that cannot pull:
//   N = ramp(k c + d dc/dt),  ramp(s) = s + e ln(1 + exp(-s / e))  (softplus),
// e = min(k * kSuspensionContactSmoothing_m, kSuspensionContactMaxSmoothing_N): the force is the
// linear law to machine precision once it exceeds about 40 e, and its derivative is continuous
// for Newton. The cap keeps a stiff contact from carrying force while apart: the force at a gap
// g > 0 (no closing speed) is e ln(1 + exp(-k g / e)) <= e ln 2, at most 69 uN, whatever k. The
// contact touches (State::touching) where its linear law k c + d dc/dt is >= 0: its force is
// then at least e ln 2, and below that while it does not. The dashpot d follows from
// the coefficient of restitution for a body of the contact's effective mass m hitting a rigid
// one (restitution_damping_ratio: exact for this no-tension law, whose contact ends where the
// force, not the closure, returns to zero).
//
// The dimple is already in the modes as a linear spring of its stiffness (the FE models the
// loaded equilibrium with the dimple closed), so a contact carries a linear part k_lin c that the
// modes hold; the step system takes the rest, h = N - k_lin c - h_rest, as an unknown load of the
// contact (h_rest its value at rest, 0 to rounding on the default case, so the rest state stays
// an exact solution), and
// puts -h w_p on the structure's points. A closed dimple therefore adds nothing but its dashpot
// to the linear model; an open one takes its spring and its preload off the structure.

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace opshock {

// The force's smoothing length: e = k times it (a tenth of a nanometre of closure), at most
// kSuspensionContactMaxSmoothing_N (0.1 mN, 0.7 % of the default 1.5 gf gram load), so the force a
// contact carries apart stays below e ln 2.
inline constexpr double kSuspensionContactSmoothing_m = 0.1e-9;
inline constexpr double kSuspensionContactMaxSmoothing_N = 1e-4;

struct SuspensionContactParams {
  std::string name;  // "dimple", "limiter <name>"
  // The closure's weights on the modal structure's points (point index, weight) and its value
  // at rest (m).
  std::vector<std::pair<int, double>> point_weights;
  double closure_at_rest_m = 0.0;
  double stiffness_N_per_m = 0.0;  // > 0
  double restitution = 1.0;        // in (0, 1]; 1: no dashpot
  double effective_mass_kg = 0.0;  // > 0, the body whose rebound the restitution describes
  double linear_stiffness_N_per_m = 0.0;  // the part the modes already carry (dimple: k)
  // false: the bilateral law N = k c + d dc/dt, which pulls as readily as it pushes (the
  // dimple as the modes' linear spring, kept for comparison and reporting).
  bool unilateral = true;
};

// Damping ratio zeta of a spring-dashpot contact that cannot pull, d = 2 zeta sqrt(k m), whose
// rebound speed over impact speed is `restitution` (0 for 1). Under-damped contacts only
// (zeta <= 0.999): they rebound with at least 0.1355 of the impact speed (exp(-2) as zeta ->
// 1); std::invalid_argument below that, outside (0, 1] or for NaN.
double restitution_damping_ratio(double restitution);
// The restitution of that contact at damping ratio zeta in [0, 1).
double no_tension_restitution(double damping_ratio);

// softplus ramp(s) of width e and its derivative.
double contact_ramp(double s_N, double width_N, double* d_ramp = nullptr);

class SuspensionContacts {
 public:
  // point_values (points x modes): the modal structure's mode values at its points, which the
  // contacts' point_weights index. Throws std::invalid_argument for a bad parameter or a point
  // index out of range.
  SuspensionContacts(std::vector<SuspensionContactParams> contacts,
                     const Eigen::MatrixXd& point_values);

  int size() const { return static_cast<int>(contacts_.size()); }
  const SuspensionContactParams& params(int k) const { return contacts_[index(k)]; }
  double damping_N_s_per_m(int k) const { return damping_[index(k)]; }
  // dc_k/dq (one value per mode).
  const Eigen::RowVectorXd& closure_row(int k) const { return closure_rows_[index(k)]; }

  struct State {
    double closure_m = 0.0;
    double closure_rate_m_per_s = 0.0;
    double force_N = 0.0;       // N, the whole compressive force
    bool touching = false;      // its linear law k c + d dc/dt >= 0 (always for a bilateral one)
    double extra_load_N = 0.0;  // h = N - k_lin c - h_rest, the part the modes do not carry
    double d_extra_d_closure_N_per_m = 0.0;
    double d_extra_d_rate_N_s_per_m = 0.0;
  };
  // The force law's smoothing width e (N) of contact k.
  double smoothing_width_N(int k) const;
  // At modal coordinates q and velocities v (relative to the loaded equilibrium).
  State state(int k, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& v) const;

 private:
  std::size_t index(int k) const { return static_cast<std::size_t>(k); }
  State state_at(int k, double closure_m, double rate_m_per_s) const;

  std::vector<SuspensionContactParams> contacts_;
  std::vector<Eigen::RowVectorXd> closure_rows_;
  std::vector<double> damping_, rest_extra_;
};

}  // namespace opshock
