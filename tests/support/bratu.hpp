#pragma once
// Test problems for the Newton core: the Bratu equation -lap(u) = lambda exp(u) + f on the unit
// interval / square with u = 0 on the boundary, second-order central differences.
//  - 1-D, f = 0: exact solution u(x) = -2 ln(cosh((x - 1/2) theta / 2) / cosh(theta / 4)) with
//    theta = sqrt(2 lambda) cosh(theta / 4) (the lower branch for lambda < 3.51).
//  - 2-D, manufactured: f chosen so that u*(x, y) = A sin(pi x) sin(pi y) is exact.

#include "core/nonlinear_system.hpp"

#include <cmath>

namespace opshock::test_support {

class BratuSystem final : public NonlinearSystem {
 public:
  // dimension 1 or 2; n interior points per direction.
  BratuSystem(int dimension, int n, double lambda, double manufactured_amplitude)
      : dim_(dimension), n_(n), lambda_(lambda), amplitude_(manufactured_amplitude),
        h_(1.0 / (n + 1)) {}

  int size() const override { return dim_ == 1 ? n_ : n_ * n_; }
  double h() const { return h_; }
  int n() const { return n_; }

  double exact(int i, int j) const {
    const double pi = std::acos(-1.0);
    return amplitude_ * std::sin(pi * (i + 1) * h_) * (dim_ == 1 ? 1.0 : std::sin(pi * (j + 1) * h_));
  }
  double source(int i, int j) const {
    const double pi = std::acos(-1.0);
    const double u = exact(i, j);
    return dim_ * pi * pi * u - lambda_ * std::exp(u);
  }

  void declare_pattern(SparsityPatternBuilder& p) const override {
    for (int k = 0; k < size(); ++k)
      for (int nb : neighbours(k)) p.add(k, nb);
  }

  void bind_jacobian(const CscMatrix& jac) override {
    slots_.clear();
    for (int k = 0; k < size(); ++k)
      for (int nb : neighbours(k)) slots_.push_back(jac.required_slot(k, nb));
  }

  void evaluate(const Eigen::VectorXd& u, Eigen::VectorXd& r, CscMatrix* jac) const override {
    const double inv_h2 = 1.0 / (h_ * h_);
    std::size_t s = 0;
    for (int k = 0; k < size(); ++k) {
      const int i = dim_ == 1 ? k : k % n_;
      const int j = dim_ == 1 ? 0 : k / n_;
      const double e = std::exp(u[k]);
      double lap = 2.0 * dim_ * u[k];
      for (int nb : neighbours(k))
        if (nb != k) lap -= u[nb];
      r[k] = lap * inv_h2 - lambda_ * e - (amplitude_ != 0.0 ? source(i, j) : 0.0);
      if (jac) {
        for (int nb : neighbours(k))
          jac->values[slots_[s++]] = nb == k ? 2.0 * dim_ * inv_h2 - lambda_ * e : -inv_h2;
      }
    }
  }

 private:
  // Unknown k and its interior stencil neighbours (boundary values are zero).
  std::vector<int> neighbours(int k) const {
    std::vector<int> out{k};
    if (dim_ == 1) {
      if (k > 0) out.push_back(k - 1);
      if (k < n_ - 1) out.push_back(k + 1);
      return out;
    }
    const int i = k % n_, j = k / n_;
    if (i > 0) out.push_back(k - 1);
    if (i < n_ - 1) out.push_back(k + 1);
    if (j > 0) out.push_back(k - n_);
    if (j < n_ - 1) out.push_back(k + n_);
    return out;
  }

  int dim_, n_;
  double lambda_, amplitude_, h_;
  std::vector<int> slots_;
};

// theta of the 1-D Bratu closed form (lower branch), by fixed-point-free Newton on
// g(theta) = theta - sqrt(2 lambda) cosh(theta / 4).
inline double bratu_1d_theta(double lambda) {
  double theta = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double c = std::sqrt(2.0 * lambda);
    const double g = theta - c * std::cosh(theta / 4.0);
    const double dg = 1.0 - c * std::sinh(theta / 4.0) / 4.0;
    theta -= g / dg;
  }
  return theta;
}

inline double bratu_1d_exact(double lambda, double x) {
  const double theta = bratu_1d_theta(lambda);
  return -2.0 * std::log(std::cosh((x - 0.5) * theta / 2.0) / std::cosh(theta / 4.0));
}

}  // namespace opshock::test_support
