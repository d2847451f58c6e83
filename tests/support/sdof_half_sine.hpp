#pragma once
// Closed-form response of the single-DOF oscillator, at rest at t = 0,
//   q'' + 2 zeta omega q' + omega^2 q = F p(t),   0 <= zeta < 1,
// to a half-sine pulse p = sin(nu t), nu = pi / T, and to a rectangular pulse p = 1, both on
// 0 <= t <= T and 0 after. (Independent of solvers/: complex exponentials, not the recurrence.)
//
// During the pulse q = q_p + q_h:
//  - particular solution: half-sine q_p = Im(P e^{i nu t}), P = F / (omega^2 - nu^2 + 2 i zeta
//    omega nu) (substitute: (-nu^2 + 2 i zeta omega nu + omega^2) P = F); rectangular
//    q_p = F / omega^2;
//  - homogeneous q_h = Re(C e^{s t}), s = -zeta omega + i omega_d, omega_d = omega sqrt(1 -
//    zeta^2), C = C1 - i C2 with q_h(0) = -q_p(0), q_h'(0) = -q_p'(0):
//    C1 = -q_p(0), C2 = (-q_p'(0) - C1 Re s) / omega_d.
//  - Undamped resonance (zeta = 0, omega = nu, where P is infinite): the secular solution
//    q = F / (2 omega^2) (sin omega t - omega t cos omega t).
// After the pulse, free vibration from the state (q_T, v_T) at T:
//    q = Re(D e^{s (t - T)}), D = q_T - i (v_T + zeta omega q_T) / omega_d.
// Velocity and acceleration are the exact derivatives (powers of s and i nu), not the ODE.
//
// The half-sine's forcing is curved, so the general formula near (not at) undamped resonance
// loses digits to cancellation (|P| ~ 1/|omega^2 - nu^2|): keep |omega - nu| / nu > 1e-3.

#include <cmath>
#include <complex>

namespace opshock::test_support {

struct SdofState {
  double q;  // displacement
  double v;  // velocity
  double a;  // acceleration
};

enum class SdofPulse { kHalfSine, kRectangular };

namespace detail {

inline SdofState free_vibration(double omega, double zeta, SdofState at_T, double tau) {
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  const std::complex<double> s(-zeta * omega, wd);
  const std::complex<double> d(at_T.q, -(at_T.v + zeta * omega * at_T.q) / wd);
  const std::complex<double> e = d * std::exp(s * tau);
  return {e.real(), (e * s).real(), (e * s * s).real()};
}

inline SdofState forced(SdofPulse pulse, double omega, double zeta, double F, double T,
                        double t) {
  const double kPi = 3.14159265358979323846;
  const double nu = kPi / T;
  if (pulse == SdofPulse::kHalfSine && zeta == 0.0 && omega == nu) {
    const double c = F / (2.0 * omega * omega), wt = omega * t;
    return {c * (std::sin(wt) - wt * std::cos(wt)), c * omega * wt * std::sin(wt),
            c * omega * omega * (std::sin(wt) + wt * std::cos(wt))};
  }
  // Particular solution and its derivatives at 0 and t.
  SdofState p0{}, pt{};
  if (pulse == SdofPulse::kHalfSine) {
    const std::complex<double> i(0.0, 1.0);
    const std::complex<double> P = F / (omega * omega - nu * nu + 2.0 * i * zeta * omega * nu);
    const std::complex<double> e = P * std::exp(i * nu * t);
    p0 = {P.imag(), (P * i * nu).imag(), (P * i * nu * i * nu).imag()};
    pt = {e.imag(), (e * i * nu).imag(), (e * i * nu * i * nu).imag()};
  } else {
    p0 = pt = {F / (omega * omega), 0.0, 0.0};
  }
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  const std::complex<double> s(-zeta * omega, wd);
  const double c1 = -p0.q;
  const double c2 = (-p0.v - c1 * s.real()) / wd;
  const std::complex<double> h = std::complex<double>(c1, -c2) * std::exp(s * t);
  return {pt.q + h.real(), pt.v + (h * s).real(), pt.a + (h * s * s).real()};
}

}  // namespace detail

// The state at time t >= 0 (t > T: the free vibration after the pulse).
inline SdofState sdof_pulse_response(SdofPulse pulse, double omega, double zeta, double F,
                                     double T, double t) {
  if (t <= T) return detail::forced(pulse, omega, zeta, F, T, t);
  return detail::free_vibration(omega, zeta, detail::forced(pulse, omega, zeta, F, T, T), t - T);
}

inline SdofState sdof_half_sine_response(double omega, double zeta, double F, double T,
                                         double t) {
  return sdof_pulse_response(SdofPulse::kHalfSine, omega, zeta, F, T, t);
}

// Undamped residual amplitude after a half-sine: sqrt(q^2 + (v/omega)^2) for t > T equals
// (F/omega) |int_0^T sin(nu s) e^{i omega s} ds| = (F/omega) 2 pi T |cos(omega T / 2)| /
// |pi^2 - (omega T)^2| (-> F 2T/(pi omega), the impulse response of the velocity change, as
// omega T -> 0; at omega T = pi, 0/0 here, the limit is F T / (2 omega)).
inline double sdof_half_sine_residual_amplitude(double omega, double F, double T) {
  const double kPi = 3.14159265358979323846;
  const double wT = omega * T;
  return F / omega * 2.0 * kPi * T * std::abs(std::cos(0.5 * wT)) / std::abs(kPi * kPi - wT * wT);
}

}  // namespace opshock::test_support
