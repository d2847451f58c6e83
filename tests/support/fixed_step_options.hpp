#pragma once
// The BDF2 integrator's options for fixed steps, shared by the integrator's tests and the
// shock run's.

#include "solvers/bdf2_integrator.hpp"

namespace opshock::test_support {

// The integrator's options for fixed steps h (BDF2 blended at trapezoidal_weight).
inline Bdf2Options fixed_step_options(double h, double min_step_s, double trapezoidal_weight) {
  Bdf2Options o;
  o.fixed_step = true;
  o.initial_step_s = h;
  o.max_step_s = h;
  o.min_step_s = min_step_s;
  o.trapezoidal_weight = trapezoidal_weight;
  return o;
}

}  // namespace opshock::test_support
