#pragma once
// Frictionless normal contact of a rigid surface with an elastic half-space, elastic-perfectly-
// plastic, on a uniform patch of rectangular elements (DESIGN.md 2.5):
//   g = h + K p,   p >= 0, g >= 0, p g = 0   where p < H,
//   p = H (the hardness) where the elastic surfaces would have to carry more; there g <= 0
// (the rest of the interpenetration is plastic flow), h the rigid gap at the element centres
// [m], g the deformed gap, p the element pressures [Pa], uniform over each element.
//
// K is the Boussinesq response of the pair to uniform pressure on one element, collocated at
// the element centres (Love 1929; Johnson, Contact Mechanics, 1985, eq. 3.25): a unit pressure
// on |x| <= a, |y| <= b moves the surfaces apart at (x, y) by
//   u = (1 / (pi E')) [F(x + a, y + b) - F(x + a, y - b) - F(x - a, y + b) + F(x - a, y - b)],
//   F(s, t) = s ln(t + sqrt(s^2 + t^2)) + t ln(s + sqrt(s^2 + t^2)),
// with the composite modulus 1 / E' = (1 - nu1^2) / E1 + (1 - nu2^2) / E2 (Johnson's E*), so
// that a sphere gives F = (4/3) E' sqrt(R) d^(3/2). On a uniform grid K depends only on the
// index offsets: a table of nx x ny values.
//
// The complementarity problem is the box-constrained minimum of (1/2) p'Kp + h'p over
// 0 <= p <= H (K is symmetric positive definite), solved by the primal-dual active-set method
// (Hintermueller, Ito, Kunisch 2003): with the elastic set E and the plastic set U fixed,
// K_EE p_E = -h_E - K_EU H (a dense Cholesky), then elements move between separated, elastic
// and plastic by the signs of p and g, until no element moves; the solution then satisfies the
// conditions above exactly (to round-off). Only elements with h < 0 can touch (g >= h since
// K > 0 and p >= 0), so the sets live among them.
//
// Derivative: on a fixed active set p_E depends linearly on h, dp_E = -K_EE^{-1} dh_E, and the
// plastic and separated pressures do not change; pressure_derivative applies it to gap
// directions (for a rigid slider, the gap's gradient with respect to its attitude), exact
// wherever the active set is locally constant, so Newton on loads built from it stays
// quadratic once the set has settled.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstdlib>
#include <memory>
#include <vector>

namespace opshock {

// The pair's elastic and plastic properties.
struct ElasticPlasticPair {
  double composite_modulus_Pa = 0.0;  // E'
  double hardness_Pa = 0.0;           // H of the softer surface; +infinity: purely elastic
  // std::invalid_argument naming the field: E' > 0 finite, H > 0 (infinite allowed).
  void validate() const;
};

// 1 / E' from both materials: (1 - nu1^2) / E1 + (1 - nu2^2) / E2, inverted. Throws
// std::invalid_argument for E <= 0 or nu outside [0, 0.5).
double composite_modulus_Pa(double youngs_modulus_1_Pa, double poisson_ratio_1,
                            double youngs_modulus_2_Pa, double poisson_ratio_2);

// The surface displacement [m] at (x, y) [m] from the element's centre under unit pressure
// [1 Pa] on an element of half-sides a, b [m], for E' = 1 Pa (divide by E').
double love_influence_m(double x_m, double y_m, double half_x_m, double half_y_m);

// A patch of nx x ny elements of dx x dy, element (i, j) at index i + nx j, centre
// ((i + 1/2) dx, (j + 1/2) dy) from the patch's corner.
struct PatchGrid {
  int nx = 0, ny = 0;
  double dx_m = 0.0, dy_m = 0.0;
  int size() const { return nx * ny; }
  double element_area_m2() const { return dx_m * dy_m; }
};

class ElasticPatchSolver {
 public:
  ElasticPatchSolver(const PatchGrid& grid, const ElasticPlasticPair& pair);

  enum class ElementState : signed char { kSeparated = 0, kElastic = 1, kPlastic = 2 };

  struct Solution {
    Eigen::VectorXd pressure_Pa;       // size(); 0 where separated, H where plastic
    Eigen::VectorXd deformed_gap_m;    // h + K p at the candidates (h < 0), h elsewhere
    std::vector<ElementState> state;   // size()
    std::vector<int> elastic;          // indices of the elastic set E
    // Of K_EE (null when E is empty); shared, not copied, by the solutions that reuse it.
    std::shared_ptr<const Eigen::LLT<Eigen::MatrixXd>> factor;
    int iterations = 0;                // active-set iterations
    bool converged = true;
  };

  // The contact at rigid gaps h (size()). `previous` (or null): an earlier solution of the same
  // patch; its states start the active sets (otherwise every element with h < 0 starts
  // elastic) and its Cholesky factor is reused where the elastic set is the same (K_EE depends
  // on the set only). Not converging in kMaxIterations (the active set cycling) leaves
  // converged false with the last iterate.
  Solution solve(const Eigen::VectorXd& rigid_gap_m, const Solution* previous = nullptr) const;

  // dp / d(direction) for gap directions dgap (size() x k): zero except on E, where
  // dp_E = -K_EE^{-1} dgap_E.
  Eigen::MatrixXd pressure_derivative(const Solution& s, const Eigen::MatrixXd& dgap_m) const;

  // Influence coefficient [m/Pa] between elements e and f (symmetric).
  double influence_m_per_Pa(int e, int f) const {
    const std::size_t u = static_cast<std::size_t>(e), v = static_cast<std::size_t>(f);
    return table_[static_cast<std::size_t>(std::abs(column_[u] - column_[v]) +
                                           grid_.nx * std::abs(row_[u] - row_[v]))];
  }
  const PatchGrid& grid() const { return grid_; }
  const ElasticPlasticPair& pair() const { return pair_; }

  static constexpr int kMaxIterations = 200;

 private:
  PatchGrid grid_;
  ElasticPlasticPair pair_;
  std::vector<double> table_;  // influence at offsets (|di|, |dj|): table_[di + nx dj] [m/Pa]
  std::vector<int> column_, row_;  // of each element: i = e mod nx, j = e div nx
};

}  // namespace opshock
