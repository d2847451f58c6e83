#pragma once
// The quadratic through three points (t_k, y_k) (Lagrange form; distinct times, any order): its
// value, its slope, a root on an interval where it changes sign, and its vertex. One home for
// the step polynomials of the time integrator's events (solvers/bdf2_integrator.hpp) and of a
// shock run's impacts (solvers/analysis/impacts.hpp).

#include <array>

namespace opshock {

struct QuadraticThrough {
  std::array<double, 3> t;
  std::array<double, 3> y;

  double operator()(double time) const;
  double slope(double time) const;
  // The root in [lo, hi], where the quadratic's values at lo and hi have opposite signs (or one
  // is zero), by bisection to rounding of the time: a quadratic changes sign an odd number of
  // times on such an interval, so once.
  double root(double lo, double hi) const;
  // The time of the extremum (t where the slope vanishes) and whether it exists (a nonzero
  // curvature).
  bool vertex(double& time) const;
  double curvature() const;  // the second derivative, 2 y[t0, t1, t2]
};

}  // namespace opshock
