#pragma once
// Exact shock response of uncoupled modal oscillators (the structures alone, `opshock
// structure`): for each mode i,
//
//   q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i = Gamma_i a(t),   q_i(0), q_i'(0) given,
//
// with a(t) the shock pulse (models/shock_pulse.hpp) and Gamma_i = phi_i' M r the participation
// of the mass-normalized mode phi_i in the rigid translation r = z-hat of every mass. The right
// side is the body force +m a(t) z-hat of DESIGN.md 1 projected on the mode; with the casing
// acceleration a_b(t) = -a(t) it is the textbook relative-coordinate form -Gamma_i a_b(t). So
// q_i are displacements relative to the casing: u_rel = sum_i phi_i q_i (q in m kg^1/2 when phi
// is in kg^-1/2).
//
// Method: the exact recurrence of Nigam & Jennings (BSSA 59, 1969) — the exact solution for a
// forcing f = Gamma a that is linear between consecutive knots. For a step h from x_k = (q, q')
// with f linear from f_k+ to f_{k+1}-, and A = [0 1; -omega^2 -2 zeta omega], b = (0, 1):
//
//   x_{k+1} = e^{Ah} x_k + P1 f_k+ + P2 (f_{k+1}- - f_k+),
//   P1 = int_0^h e^{A(h-s)} b ds = h phi_1(Ah) b,
//   P2 = int_0^h e^{A(h-s)} b s/h ds = h phi_2(Ah) b,
//
// phi_1(z) = (e^z - 1)/z, phi_2(z) = (e^z - 1 - z)/z^2. The eigenvalues of e^{Ah} have modulus
// e^{-zeta omega h} <= 1 for every h: unconditionally stable, and exact for any omega h.
// See exact_oscillator_step for how the coefficients are evaluated without cancellation.
//
// Knots: the uniform output grid t_n = n dt, every breakpoint of the pulse (start, end, kinks),
// and for curved pulses (half-sine, haversine) curved_pulse_steps equal steps across the
// pulse. At each knot the forcing takes its one-sided limits, so the jumps of a square or
// tabulated pulse are exact. Piecewise-linear pulses (square, triangle, tabulated) are
// therefore integrated exactly (to round-off) on any grid; for a curved pulse the only error is
// that of its linear interpolant between knots: for a half-sine sampled every h, about
// (pi h / T)^2 / 12 of the response's peak (the interpolant's mean deficit over a step is
// h^2 |a''| / 12): second order, a quarter per doubling of curved_pulse_steps.

#include "models/shock_pulse.hpp"

#include <Eigen/Core>

#include <vector>

namespace opshock {

// One uncoupled mode. Units: omega rad/s, Gamma in (kg^1/2 for mass-normalized modes); q and
// q' in the unit of Gamma times m and m/s.
struct ModalOscillator {
  double omega_rad_per_s = 0.0;  // >= 0 (0: a rigid-body mode, q'' = Gamma a)
  double damping_ratio = 0.0;    // zeta in [0, 1)
  double participation = 0.0;    // Gamma_i = phi_i' M r
  double initial_displacement = 0.0;
  double initial_velocity = 0.0;
};

struct ModalResponseOptions {
  double output_step_s = 1e-6;  // dt of the output grid, > 0
  double duration_s = 3e-3;     // the grid is t_n = n dt, n = 0 .. ceil(duration_s / dt)
  // Curved pulses only: the pulse's support is divided into this many equal steps (knots in
  // addition to the output grid), >= 1. 1024 gives ~8e-7 of the peak for a half-sine.
  int curved_pulse_steps = 1024;

  // Throws std::invalid_argument naming the field and its value when out of range (also when
  // the grid would exceed kMaxOutputSteps).
  void validate() const;
};

// Upper bound on output rows (memory guard).
inline constexpr long kMaxOutputSteps = 100'000'000;

struct ModalResponse {
  Eigen::VectorXd time_s;                       // the output grid t_n, n = 0 .. N
  Eigen::VectorXd shock_acceleration_m_per_s2;  // a(t_n), the pulse's value (DESIGN.md 1 sign)
  // Per mode (one column each), at t_n:
  Eigen::MatrixXd displacement;  // q_i (relative to the casing)
  Eigen::MatrixXd velocity;      // q_i'
  Eigen::MatrixXd acceleration;  // q_i'' = Gamma_i a(t_n) - 2 zeta_i omega_i q_i' - omega_i^2 q_i
  // q_i'' + Gamma_i a_b = q_i'' - Gamma_i a(t_n) = -(2 zeta_i omega_i q_i' + omega_i^2 q_i): the
  // modal part of the absolute (inertial) acceleration. A DOF's absolute acceleration is
  // sum_i phi_i q_i'' - r a(t) exactly, and sum_i phi_i (this column) only when the basis is
  // complete (sum_i phi_i Gamma_i = r).
  Eigen::MatrixXd absolute_acceleration;
  long recurrence_steps = 0;  // steps per mode (knot intervals)
};

// The responses of all modes to `pulse` on the grid of `options`. Throws std::invalid_argument
// naming modes[i] and the field for omega < 0, zeta outside [0, 1), or values not finite, and
// for invalid options.
ModalResponse modal_shock_response(const std::vector<ModalOscillator>& modes,
                                   const ShockPulse& pulse, const ModalResponseOptions& options);

// The exact step x_{k+1} = transition x_k + constant_load f_k + ramp_load (f_{k+1} - f_k) of
// q'' + 2 zeta omega q' + omega^2 q = f over a step h >= 0, f linear on it (x = (q, q')).
// Evaluated in time scaled by omega (theta = omega h, state (q, q'/omega), forcing f/omega^2,
// matrix Ahat = [0 1; -1 -2 zeta]):
//  - theta <= 1: Taylor series e^{theta Ahat} = sum_j P_j, P_j = (theta Ahat)^j / j!, and
//    P1 = theta sum_j P_j b / (j+1), P2 = theta sum_j P_j b / ((j+1)(j+2)), to round-off
//    (no cancellation: the closed forms below subtract O(1) terms to get O(theta), O(theta^2));
//  - theta > 1: the closed form, mu = sqrt(1 - zeta^2), E = e^{-zeta theta},
//    s = sin(mu theta), c = cos(mu theta):
//      e^{theta Ahat} = E [c + zeta s/mu, s/mu; -s/mu, c - zeta s/mu],
//      P1 = Ahat^-1 (e^{theta Ahat} - I) b,  P2 = Ahat^-1 (P1 - theta b) / theta,
//      Ahat^-1 = [-2 zeta -1; 1 0].
// omega = 0 gives the rigid-body step exactly (transition [1 h; 0 1], loads (h^2/2, h),
// (h^2/6, h/2)). Requires omega >= 0, zeta in [0, 1) (not checked here).
struct OscillatorStep {
  Eigen::Matrix2d transition;
  Eigen::Vector2d constant_load;
  Eigen::Vector2d ramp_load;
};
OscillatorStep exact_oscillator_step(double omega_rad_per_s, double damping_ratio, double step_s);

}  // namespace opshock
