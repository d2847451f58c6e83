#include "core/quadratic_interpolation.hpp"

#include <cmath>

namespace opshock {

double QuadraticThrough::operator()(double time) const {
  double value = 0.0;
  for (int i = 0; i < 3; ++i) {
    double l = 1.0;
    for (int j = 0; j < 3; ++j)
      if (j != i) l *= (time - t[j]) / (t[i] - t[j]);
    value += l * y[i];
  }
  return value;
}

double QuadraticThrough::curvature() const {
  const double d01 = (y[1] - y[0]) / (t[1] - t[0]), d12 = (y[2] - y[1]) / (t[2] - t[1]);
  return 2.0 * (d12 - d01) / (t[2] - t[0]);
}

double QuadraticThrough::slope(double time) const {
  // Newton's form about t0, t1: y0 + d01 (t - t0) + c/2 (t - t0)(t - t1).
  const double d01 = (y[1] - y[0]) / (t[1] - t[0]);
  return d01 + 0.5 * curvature() * ((time - t[0]) + (time - t[1]));
}

double QuadraticThrough::root(double lo, double hi) const {
  const bool rising = (*this)(hi) > (*this)(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (((*this)(mid) < 0.0) == rising ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool QuadraticThrough::vertex(double& time) const {
  const double c = curvature();
  if (c == 0.0 || !std::isfinite(c)) return false;
  const double d01 = (y[1] - y[0]) / (t[1] - t[0]);
  // d01 + c/2 (2 t - t0 - t1) = 0.
  time = 0.5 * (t[0] + t[1]) - d01 / c;
  return std::isfinite(time);
}

}  // namespace opshock
