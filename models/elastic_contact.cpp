#include "models/elastic_contact.hpp"

#include "core/option_check.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace opshock {

namespace {

// s ln(t + sqrt(s^2 + t^2)), 0 at s = 0, without the cancellation of t + r for t < 0:
// there t + r = s^2 / (r - t).
double s_log(double s, double t) {
  if (s == 0.0) return 0.0;
  const double r = std::hypot(s, t);
  if (t >= 0.0) return s * std::log(t + r);
  return s * (2.0 * std::log(std::abs(s)) - std::log(r - t));
}

double love_f(double s, double t) { return s_log(s, t) + s_log(t, s); }

}  // namespace

void ElasticPlasticPair::validate() const {
  require_option(std::isfinite(composite_modulus_Pa) && composite_modulus_Pa > 0.0,
                 "ElasticPlasticPair", "composite_modulus_Pa", composite_modulus_Pa, "> 0");
  require_option(hardness_Pa > 0.0, "ElasticPlasticPair", "hardness_Pa", hardness_Pa,
                 "> 0 (infinite: purely elastic)");
}

double composite_modulus_Pa(double e1, double nu1, double e2, double nu2) {
  const auto check = [](double e, double nu, const char* which) {
    if (!(std::isfinite(e) && e > 0.0) || !(nu >= 0.0 && nu < 0.5))
      throw std::invalid_argument(std::string("composite modulus: the ") + which +
                                  " needs E > 0 and 0 <= nu < 0.5, got E = " +
                                  std::to_string(e) + " Pa, nu = " + std::to_string(nu));
  };
  check(e1, nu1, "first material");
  check(e2, nu2, "second material");
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

double love_influence_m(double x, double y, double a, double b) {
  return (love_f(x + a, y + b) - love_f(x + a, y - b) - love_f(x - a, y + b) +
          love_f(x - a, y - b)) /
         M_PI;
}

ElasticPatchSolver::ElasticPatchSolver(const PatchGrid& grid, const ElasticPlasticPair& pair)
    : grid_(grid), pair_(pair) {
  pair_.validate();
  if (grid_.nx < 1 || grid_.ny < 1 || !(grid_.dx_m > 0.0) || !(grid_.dy_m > 0.0) ||
      !std::isfinite(grid_.dx_m) || !std::isfinite(grid_.dy_m))
    throw std::invalid_argument("ElasticPatchSolver: the patch needs nx, ny >= 1 and positive "
                                "finite element sizes, got " + std::to_string(grid_.nx) + " x " +
                                std::to_string(grid_.ny) + " elements of " +
                                std::to_string(grid_.dx_m) + " x " + std::to_string(grid_.dy_m) +
                                " m");
  table_.resize(static_cast<std::size_t>(grid_.size()));
  const double a = 0.5 * grid_.dx_m, b = 0.5 * grid_.dy_m;
  for (int dj = 0; dj < grid_.ny; ++dj)
    for (int di = 0; di < grid_.nx; ++di)
      table_[static_cast<std::size_t>(di + grid_.nx * dj)] =
          love_influence_m(di * grid_.dx_m, dj * grid_.dy_m, a, b) / pair_.composite_modulus_Pa;
  column_.resize(table_.size());
  row_.resize(table_.size());
  for (int e = 0; e < grid_.size(); ++e) {
    column_[static_cast<std::size_t>(e)] = e % grid_.nx;
    row_[static_cast<std::size_t>(e)] = e / grid_.nx;
  }
}

ElasticPatchSolver::Solution ElasticPatchSolver::solve(const Eigen::VectorXd& h,
                                                       const Solution* previous) const {
  const int n = grid_.size();
  if (h.size() != n)
    throw std::invalid_argument("ElasticPatchSolver::solve: " + std::to_string(h.size()) +
                                " gaps for " + std::to_string(n) + " elements");
  if (previous && static_cast<int>(previous->state.size()) != n)
    throw std::invalid_argument("ElasticPatchSolver::solve: a previous solution of another size");
  static const std::vector<ElementState> kNone;
  const std::vector<ElementState>& warm_start = previous ? previous->state : kNone;
  Solution s;
  s.pressure_Pa = Eigen::VectorXd::Zero(n);
  s.deformed_gap_m = h;
  s.state.assign(static_cast<std::size_t>(n), ElementState::kSeparated);
  std::vector<int> candidates;
  for (int e = 0; e < n; ++e)
    if (h[e] < 0.0) {
      candidates.push_back(e);
      const std::size_t k = static_cast<std::size_t>(e);
      s.state[k] = warm_start.empty() || warm_start[k] == ElementState::kSeparated
                       ? ElementState::kElastic
                       : warm_start[k];
    }
  if (candidates.empty()) return s;
  const double hardness = pair_.hardness_Pa;
  s.converged = false;
  std::vector<int> plastic;
  for (s.iterations = 1; s.iterations <= kMaxIterations; ++s.iterations) {
    s.elastic.clear();
    plastic.clear();
    for (int e : candidates) {
      const ElementState st = s.state[static_cast<std::size_t>(e)];
      if (st == ElementState::kElastic) s.elastic.push_back(e);
      if (st == ElementState::kPlastic) plastic.push_back(e);
    }
    // The elastic pressures with the plastic ones at H.
    s.pressure_Pa.setZero();
    for (int e : plastic) s.pressure_Pa[e] = hardness;
    const int ne = static_cast<int>(s.elastic.size());
    if (ne > 0) {
      Eigen::VectorXd rhs(ne);
      for (int i = 0; i < ne; ++i) {
        const int e = s.elastic[static_cast<std::size_t>(i)];
        double r = -h[e];
        for (int f : plastic) r -= influence_m_per_Pa(e, f) * hardness;
        rhs[i] = r;
      }
      if (previous && previous->factor && previous->elastic == s.elastic) {
        s.factor = previous->factor;
      } else {
        Eigen::MatrixXd k_ee(ne, ne);
        for (int i = 0; i < ne; ++i) {
          const int e = s.elastic[static_cast<std::size_t>(i)];
          for (int j = 0; j <= i; ++j)
            k_ee(i, j) = k_ee(j, i) = influence_m_per_Pa(e, s.elastic[static_cast<std::size_t>(j)]);
        }
        auto factor = std::make_shared<Eigen::LLT<Eigen::MatrixXd>>(k_ee);
        if (factor->info() != Eigen::Success)
          throw std::logic_error("ElasticPatchSolver: the influence matrix is not positive "
                                 "definite");
        s.factor = std::move(factor);
      }
      const Eigen::VectorXd p = s.factor->solve(rhs);
      for (int i = 0; i < ne; ++i) s.pressure_Pa[s.elastic[static_cast<std::size_t>(i)]] = p[i];
    } else {
      s.factor.reset();
    }
    // Deformed gaps at the candidates.
    for (int e : candidates) {
      double g = h[e];
      for (int f : s.elastic) g += influence_m_per_Pa(e, f) * s.pressure_Pa[f];
      for (int f : plastic) g += influence_m_per_Pa(e, f) * hardness;
      s.deformed_gap_m[e] = g;
    }
    // Move the elements whose sign conditions fail.
    bool moved = false;
    for (int e : candidates) {
      ElementState& st = s.state[static_cast<std::size_t>(e)];
      const double p = s.pressure_Pa[e], g = s.deformed_gap_m[e];
      ElementState next = st;
      if (st == ElementState::kElastic && p < 0.0) next = ElementState::kSeparated;
      if (st == ElementState::kElastic && p > hardness) next = ElementState::kPlastic;
      if (st == ElementState::kSeparated && g < 0.0) next = ElementState::kElastic;
      if (st == ElementState::kPlastic && g > 0.0) next = ElementState::kElastic;
      if (next != st) {
        st = next;
        moved = true;
      }
    }
    if (!moved) {
      s.converged = true;
      break;
    }
  }
  if (!s.converged) s.iterations = kMaxIterations;
  return s;
}

Eigen::MatrixXd ElasticPatchSolver::pressure_derivative(const Solution& s,
                                                        const Eigen::MatrixXd& dgap) const {
  Eigen::MatrixXd dp = Eigen::MatrixXd::Zero(grid_.size(), dgap.cols());
  const int ne = static_cast<int>(s.elastic.size());
  if (ne == 0) return dp;
  Eigen::MatrixXd rhs(ne, dgap.cols());
  for (int i = 0; i < ne; ++i) rhs.row(i) = -dgap.row(s.elastic[static_cast<std::size_t>(i)]);
  const Eigen::MatrixXd sol = s.factor->solve(rhs);
  for (int i = 0; i < ne; ++i) dp.row(s.elastic[static_cast<std::size_t>(i)]) = sol.row(i);
  return dp;
}

}  // namespace opshock
