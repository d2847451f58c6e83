// The elastic-perfectly-plastic half-space contact (models/elastic_contact.hpp) against the
// closed forms of Johnson, Contact Mechanics (1985): Hertz's sphere (4.22-4.24), the line
// contact of a cylinder (4.45-4.46), the flat circular punch (3.34), and the fully plastic
// limit; and its pressure derivative against finite differences.
#include "models/elastic_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace opshock {
namespace {

constexpr double kModulus_Pa = 100e9;  // E'
constexpr double kElastic = std::numeric_limits<double>::infinity();

struct Patch {
  PatchGrid grid;
  double x0_m, y0_m;  // centre of element 0 relative to the indenter's axis
  Eigen::VectorXd gap(const std::function<double(double, double)>& h) const {
    Eigen::VectorXd g(grid.size());
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        g[i + grid.nx * j] = h(x0_m + i * grid.dx_m, y0_m + j * grid.dy_m);
    return g;
  }
};

// n x m elements over [-half_x, half_x] x [-half_y, half_y].
Patch centred_patch(int nx, int ny, double half_x_m, double half_y_m) {
  Patch p;
  p.grid = {nx, ny, 2.0 * half_x_m / nx, 2.0 * half_y_m / ny};
  p.x0_m = -half_x_m + 0.5 * p.grid.dx_m;
  p.y0_m = -half_y_m + 0.5 * p.grid.dy_m;
  return p;
}

double total_force_N(const PatchGrid& g, const Eigen::VectorXd& p) {
  return p.sum() * g.element_area_m2();
}

TEST(LoveInfluence, SymmetricAndMatchesTheCentreOfASquareInClosedForm) {
  // Centre of a square of side 2a: u = (8 a / pi) ln(1 + sqrt 2) (Johnson 3.26, 1/E' = 1).
  const double a = 1.7e-6;
  EXPECT_NEAR(love_influence_m(0.0, 0.0, a, a), 8.0 * a / M_PI * std::log(1.0 + std::sqrt(2.0)),
              1e-14 * a);
  EXPECT_DOUBLE_EQ(love_influence_m(3e-6, -2e-6, a, 2 * a), love_influence_m(-3e-6, 2e-6, a, 2 * a));
  // Far away the load acts as a point force: u -> P / (pi E' r), P = 4 a b.
  const double r = 1e3 * a;
  EXPECT_NEAR(love_influence_m(r, 0.0, a, a) / (4.0 * a * a / (M_PI * r)), 1.0, 1e-6);
}

TEST(CompositeModulus, CombinesBothMaterials) {
  EXPECT_NEAR(composite_modulus_Pa(400e9, 0.23, 110e9, 0.3),
              1.0 / ((1 - 0.23 * 0.23) / 400e9 + (1 - 0.09) / 110e9), 1e-3);
  EXPECT_THROW(composite_modulus_Pa(0.0, 0.2, 1e9, 0.2), std::invalid_argument);
  EXPECT_THROW(composite_modulus_Pa(1e9, 0.5, 1e9, 0.2), std::invalid_argument);
}

// Hertz: F = (4/3) E' sqrt(R) d^(3/2), a = sqrt(R d), p0 = 2 E' a / (pi R).
TEST(ElasticPatch, RigidSphereMatchesHertz) {
  const double radius = 10e-6, d = 20e-9;
  const double a = std::sqrt(radius * d);
  const Patch patch = centred_patch(56, 56, 1.45 * a, 1.45 * a);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, kElastic});
  const auto sphere = [&](double x, double y) { return (x * x + y * y) / (2 * radius) - d; };
  const ElasticPatchSolver::Solution s = solver.solve(patch.gap(sphere));
  ASSERT_TRUE(s.converged);
  const double force = total_force_N(patch.grid, s.pressure_Pa);
  EXPECT_NEAR(force / ((4.0 / 3.0) * kModulus_Pa * std::sqrt(radius) * std::pow(d, 1.5)), 1.0,
              0.01);
  // Contact radius from the contact area (elements pressed), and the peak pressure.
  int pressed = 0;
  for (int e = 0; e < patch.grid.size(); ++e) pressed += s.pressure_Pa[e] > 0.0;
  const double radius_contact = std::sqrt(pressed * patch.grid.element_area_m2() / M_PI);
  EXPECT_NEAR(radius_contact / a, 1.0, 0.02);
  EXPECT_NEAR(s.pressure_Pa.maxCoeff() / (2 * kModulus_Pa * a / (M_PI * radius)), 1.0, 0.02);
  // Complementarity: no tension, no interpenetration where separated, touching where pressed.
  for (int e = 0; e < patch.grid.size(); ++e) {
    EXPECT_GE(s.pressure_Pa[e], 0.0);
    if (s.pressure_Pa[e] > 0.0) EXPECT_NEAR(s.deformed_gap_m[e], 0.0, 1e-9 * d);
    else EXPECT_GE(s.deformed_gap_m[e], -1e-9 * d);
  }
}

// Line contact (plane strain, Johnson 4.45): load per length P' and peak p0 = sqrt(P' E' / (pi
// R)), checked at the middle of a cylinder 24 contact widths long.
TEST(ElasticPatch, RigidCylinderMatchesLineContact) {
  const double radius = 10e-6, d = 20e-9;
  const double half_width = std::sqrt(2 * radius * d);  // the rigid interpenetration
  const double half_length = 12 * half_width;
  const Patch patch = centred_patch(40, 48, 1.05 * half_width, half_length);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, kElastic});
  const auto cylinder = [&](double x, double y) {
    return std::abs(y) <= half_length ? x * x / (2 * radius) - d : 1.0;
  };
  const ElasticPatchSolver::Solution s = solver.solve(patch.gap(cylinder));
  ASSERT_TRUE(s.converged);
  for (int j : {patch.grid.ny / 2 - 1, patch.grid.ny / 2}) {
    double per_length = 0.0, peak = 0.0;
    for (int i = 0; i < patch.grid.nx; ++i) {
      const double p = s.pressure_Pa[i + patch.grid.nx * j];
      per_length += p * patch.grid.dx_m;
      peak = std::max(peak, p);
    }
    EXPECT_NEAR(peak / std::sqrt(per_length * kModulus_Pa / (M_PI * radius)), 1.0, 0.02);
  }
}

// Flat circular punch (Johnson 3.34): F = 2 a E' d.
TEST(ElasticPatch, FlatPunchMatchesClosedForm) {
  const double a = 2e-6, d = 5e-9;
  const Patch patch = centred_patch(48, 48, a, a);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, kElastic});
  // The punch's face covers the elements whose centres lie within r <= a; the equivalent
  // radius keeps its area.
  int inside = 0;
  const auto punch = [&](double x, double y) { return x * x + y * y <= a * a ? -d : 1.0; };
  const Eigen::VectorXd h = patch.gap(punch);
  for (int e = 0; e < h.size(); ++e) inside += h[e] < 0.0;
  const double a_equivalent = std::sqrt(inside * patch.grid.element_area_m2() / M_PI);
  const ElasticPatchSolver::Solution s = solver.solve(h);
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(total_force_N(patch.grid, s.pressure_Pa) / (2 * a_equivalent * kModulus_Pa * d), 1.0,
              0.02);
}

// Pressed far beyond the elastic limit (p0 of Hertz 20 H), the mean pressure over the contact
// is the hardness: the elastic fringe where p < H is a thin ring.
TEST(ElasticPatch, FullyPlasticLimitCarriesTheHardness) {
  const double radius = 10e-6, d = 40e-9, hardness = 0.2e9;  // Hertz p0 = 4 GPa
  const double a_rigid = std::sqrt(2 * radius * d);
  const Patch patch = centred_patch(48, 48, 1.05 * a_rigid, 1.05 * a_rigid);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, hardness});
  const auto sphere = [&](double x, double y) { return (x * x + y * y) / (2 * radius) - d; };
  const ElasticPatchSolver::Solution s = solver.solve(patch.gap(sphere));
  ASSERT_TRUE(s.converged);
  int pressed = 0, plastic = 0;
  for (int e = 0; e < patch.grid.size(); ++e) {
    pressed += s.pressure_Pa[e] > 0.0;
    plastic += s.state[static_cast<std::size_t>(e)] == ElasticPatchSolver::ElementState::kPlastic;
    EXPECT_LE(s.pressure_Pa[e], hardness);
  }
  const double mean = total_force_N(patch.grid, s.pressure_Pa) / (pressed * patch.grid.element_area_m2());
  EXPECT_NEAR(mean / hardness, 1.0, 0.02);
  EXPECT_GT(plastic, pressed / 2);
}

// dp/dh on a settled active set against central differences of the whole solve.
TEST(ElasticPatch, PressureDerivativeMatchesFiniteDifferences) {
  const double radius = 10e-6, d = 20e-9, hardness = 1.5e9;
  const double a = std::sqrt(2 * radius * d);
  const Patch patch = centred_patch(20, 20, 1.1 * a, 1.1 * a);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, hardness});
  // Gap directions: a uniform approach and a tilt.
  Eigen::MatrixXd dir(patch.grid.size(), 2);
  const Eigen::VectorXd h0 = patch.gap([&](double x, double y) {
    return (x * x + 1.3 * y * y) / (2 * radius) - d;
  });
  dir.col(0).setOnes();
  dir.col(1) = patch.gap([&](double x, double) { return x / a; });
  const ElasticPatchSolver::Solution s = solver.solve(h0);
  ASSERT_TRUE(s.converged);
  const Eigen::MatrixXd dp = solver.pressure_derivative(s, dir);
  for (int k = 0; k < 2; ++k) {
    const double step = 1e-4 * d;
    const Eigen::VectorXd fp = solver.solve(h0 + step * dir.col(k), &s).pressure_Pa;
    const Eigen::VectorXd fm = solver.solve(h0 - step * dir.col(k), &s).pressure_Pa;
    const Eigen::VectorXd fd = (fp - fm) / (2 * step);
    EXPECT_LT((fd - dp.col(k)).norm(), 1e-5 * dp.col(k).norm()) << "direction " << k;
  }
}

// Starting from an earlier solution (its states and, for the same elastic set, its factor)
// gives the same contact as a cold start.
TEST(ElasticPatch, WarmStartGivesTheColdStartsSolution) {
  const double radius = 10e-6, d = 20e-9;
  const double a = std::sqrt(2 * radius * d);
  const Patch patch = centred_patch(24, 24, 1.1 * a, 1.1 * a);
  const ElasticPatchSolver solver(patch.grid, {kModulus_Pa, 3e9});
  const auto sphere = [&](double depth) {
    return patch.gap([&](double x, double y) { return (x * x + y * y) / (2 * radius) - depth; });
  };
  const ElasticPatchSolver::Solution first = solver.solve(sphere(d));
  for (double depth : {d, 1.0001 * d, 0.7 * d, 1.6 * d}) {
    const ElasticPatchSolver::Solution cold = solver.solve(sphere(depth));
    const ElasticPatchSolver::Solution warm = solver.solve(sphere(depth), &first);
    ASSERT_TRUE(cold.converged && warm.converged);
    EXPECT_LE((warm.pressure_Pa - cold.pressure_Pa).norm(), 1e-9 * cold.pressure_Pa.norm()) << depth;
    EXPECT_LE(warm.iterations, cold.iterations) << depth;
  }
}

TEST(ElasticPatch, RejectsBadInput) {
  EXPECT_THROW(ElasticPatchSolver({0, 4, 1e-6, 1e-6}, {kModulus_Pa, kElastic}),
               std::invalid_argument);
  EXPECT_THROW(ElasticPatchSolver({4, 4, 1e-6, 1e-6}, {0.0, kElastic}), std::invalid_argument);
  EXPECT_THROW(ElasticPatchSolver({4, 4, 1e-6, 1e-6}, {kModulus_Pa, -1.0}), std::invalid_argument);
  const ElasticPatchSolver s({4, 4, 1e-6, 1e-6}, {kModulus_Pa, kElastic});
  EXPECT_THROW(s.solve(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace opshock
