// The surfaces an imported design brings (ramps, a leading-edge taper, sloped walls) in the
// Reynolds model, against the infinitely wide slider of 1-D lubrication: the incompressible
// load of a gap H(X) piecewise linear in X, integrated independently of the finite volumes.
//
// Incompressible limit (Lambda -> 0, P = 1 + Lambda p): (H^3 p')' = H', p(0) = p(1) = 0, so
// H^3 p' = H - C with C = int H^-2 / int H^-3, and the load per unit width
//   W = int p dX = int (1 - X) p'(X) dX = int (1 - X)(H^-2 - C H^-3) dX,
// each integral by 16-point Gauss-Legendre on 64 subintervals of every linear piece (a smooth
// rational function there: exact to round-off).

#include "models/reynolds.hpp"
#include "models/slider_geometry.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "support/plane_slider_fv.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace opshock {
namespace {

using test_support::kPlaneHref;
using test_support::kPlaneLength;

constexpr double kWidth = 20e-3;     // 20 L: the centre row is an infinitely wide slider
constexpr double kLambda = 1e-5;     // incompressible limit: P - 1 = O(Lambda), error O(Lambda^2)
constexpr double kFlatGap = 100e-9;  // the gap where the recess is 0: H = 1

// A gap H(X) linear between knots (X increasing from 0 to 1).
struct Knot {
  double x, h;
};

// int_0^1 f(X, H(X)) dX, piece by piece.
template <class F>
double integrate(const std::vector<Knot>& knots, F f) {
  static const std::array<double, 8> node{0.0950125098376374, 0.2816035507792589,
                                          0.4580167776572274, 0.6178762444026438,
                                          0.7554044083550030, 0.8656312023878318,
                                          0.9445750230732326, 0.9894009349916499};
  static const std::array<double, 8> weight{0.1894506104550685, 0.1826034150449236,
                                            0.1691565193950025, 0.1495959888165767,
                                            0.1246289712555339, 0.0951585116824928,
                                            0.0622535239386479, 0.0271524594117541};
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const Knot a = knots[k], b = knots[k + 1];
    if (!(b.x > a.x)) continue;
    constexpr int kSub = 64;
    for (int s = 0; s < kSub; ++s) {
      const double x0 = a.x + (b.x - a.x) * s / kSub, x1 = a.x + (b.x - a.x) * (s + 1) / kSub;
      const double mid = 0.5 * (x0 + x1), half = 0.5 * (x1 - x0);
      for (std::size_t q = 0; q < node.size(); ++q) {
        for (const double sign : {-1.0, 1.0}) {
          const double x = mid + sign * half * node[q];
          const double h = a.h + (b.h - a.h) * (x - a.x) / (b.x - a.x);
          total += half * weight[q] * f(x, h);
        }
      }
    }
  }
  return total;
}

double incompressible_load(const std::vector<Knot>& knots) {
  const double c = integrate(knots, [](double, double h) { return 1.0 / (h * h); }) /
                   integrate(knots, [](double, double h) { return 1.0 / (h * h * h); });
  return integrate(knots, [c](double x, double h) { return (1.0 - x) * (1.0 / (h * h) - c / (h * h * h)); });
}

// The finite-volume load per unit width of the centre row, (P - 1) / Lambda integrated over
// X, of a slider kPlaneLength x kWidth with these layers at the flat attitude z = kFlatGap,
// on nx uniform cells along x and 9 across.
double fv_load(const std::vector<RecessLayer>& layers, int nx, Attitude attitude = {kFlatGap, 0, 0}) {
  SliderGeometryParams p;
  p.length_m = kPlaneLength;
  p.width_m = kWidth;
  p.thickness_m = 0.3e-3;
  p.density_kg_per_m3 = 4250.0;
  p.layers = layers;
  const SliderGeometry slider(p);
  AirProperties air = air_properties(default_config());
  air.slip_model = SlipModel::kContinuum;
  ReynoldsOptions options = reynolds_options(default_config());
  options.reference_gap_m = kPlaneHref;
  const TensorGrid grid{make_uniform_grid(kPlaneLength, nx), make_uniform_grid(kWidth, 9)};
  const ReynoldsModel model(slider, grid, air,
                            test_support::motion_for_bearing_number(kLambda, air), options);
  SteadyOptions so;
  so.newton.residual_tolerance = 1e-13;
  const SteadySolution s = solve_fixed_attitude(model, attitude, so);
  EXPECT_TRUE(s.converged) << s.message;
  const int j = grid.ny() / 2;
  double w = 0.0;
  for (int i = 0; i < nx; ++i) {
    w += (s.pressure[grid.index(i, j)] - 1.0) / kLambda * grid.x.widths[i] / kPlaneLength;
  }
  return w;
}

Polygon whole(double x0 = 0.0, double x1 = kPlaneLength) {
  return {{x0, 0.0}, {x1, 0.0}, {x1, kWidth}, {x0, kWidth}};
}

// Allowed: the O(dx^2) discretization on 200 cells (the O(Lambda) linearization is 1e-5).
constexpr double kLoadTolerance = 1e-3;

TEST(ImportedSurfaces, ARampIsTheInclinedPlaneSlider) {
  // A ramp over the whole slider, 100 nm deep at the leading edge to 0 at the trailing edge:
  // H = 2 - X at zero pitch, the plane slider with K = 1, W = ln 2 - 2/3.
  RecessLayer ramp;
  ramp.depth_m = kFlatGap;
  ramp.depth_slope_x = -kFlatGap / kPlaneLength;
  ramp.polygons = {whole()};
  const double exact = std::log(2.0) - 2.0 / 3.0;
  EXPECT_NEAR(incompressible_load({{0.0, 2.0}, {1.0, 1.0}}), exact, 1e-14);
  const double ramp_load = fv_load({ramp}, 200);
  EXPECT_NEAR(ramp_load, exact, kLoadTolerance * exact);
  // The same gap made by the pitch instead of the ramp: the same cell gaps, so the same load.
  const double pitch = kFlatGap / kPlaneLength;
  const double pitched = fv_load({}, 200, {kFlatGap + 0.5 * kFlatGap, pitch, 0.0});
  EXPECT_NEAR(ramp_load, pitched, 1e-9 * exact);
}

TEST(ImportedSurfaces, ATaperedLeadingEdgeMatchesTheTaperFlatSlider) {
  // A taper 0.25 L long, 100 nm deep at the leading edge, on a flat slider: H from 2 at X = 0
  // to 1 at X = 0.25, then 1. On 200 cells the taper's end is a face.
  const double xt = 0.25 * kPlaneLength;
  const RecessLayer taper = taper_layer(kPlaneLength, kWidth, xt, kFlatGap / xt);
  const double exact = incompressible_load({{0.0, 2.0}, {0.25, 1.0}, {1.0, 1.0}});
  std::printf("taper-flat slider: W / Lambda = %.6f (1-D)\n", exact);
  EXPECT_NEAR(fv_load({taper}, 200), exact, kLoadTolerance * exact);
  // Under a shallower surface the taper is kept where deeper: on a 40 nm step everywhere it
  // takes over from X = 0.15 (H = 1.4 there).
  RecessLayer step;
  step.depth_m = 0.4 * kFlatGap;
  step.polygons = {whole()};
  const double under = incompressible_load({{0.0, 2.0}, {0.15, 1.4}, {1.0, 1.4}});
  const double fv_under = fv_load({step, taper}, 200, {kFlatGap, 0.0, 0.0});
  EXPECT_NEAR(fv_under, under, kLoadTolerance * under);
}

TEST(ImportedSurfaces, ASlopedWallFlattensAStepSmoothlyAndConvergesAtSecondOrder) {
  // A Rayleigh step: 100 nm recess before X = 0.6, the pad after, its leading edge walled
  // by a linear slope w wide (0 at the edge to 100 nm at w). As w -> 0 the load tends to the
  // vertical step's.
  const double xs = 0.6 * kPlaneLength;
  RecessLayer recess;
  recess.depth_m = kFlatGap;
  recess.polygons = {whole()};
  const Polygon pad = whole(xs, kPlaneLength);  // edge 3 runs along x = xs
  const auto layers_for = [&](double w) {
    std::vector<RecessLayer> layers{recess, RecessLayer{0.0, {pad}}};
    if (w > 0.0) {
      const WallShape wall{{0.0, w}, {0.0, kFlatGap}};
      for (RecessLayer& l : wall_layers(pad, 0.0, {nullptr, nullptr, nullptr, &wall}, kPlaneLength,
                                     kWidth)) {
        layers.push_back(std::move(l));
      }
    }
    return layers;
  };
  const auto reference = [&](double w) {
    const double xw = 0.6 - w / kPlaneLength;
    return incompressible_load({{0.0, 2.0}, {xw, 2.0}, {0.6, 1.0}, {1.0, 1.0}});
  };
  double previous = reference(0.0);
  const double vertical = fv_load(layers_for(0.0), 200);
  EXPECT_NEAR(vertical, previous, kLoadTolerance * previous);
  for (double w_um : {5.0, 10.0, 20.0, 40.0, 80.0}) {
    const double w = w_um * 1e-6;
    const double ref = reference(w);
    const double fv = fv_load(layers_for(w), 200);
    std::printf("wall %4.0f um: W / Lambda = %.6f (FV, 200 cells)  %.6f (1-D)\n", w_um, fv, ref);
    EXPECT_NEAR(fv, ref, kLoadTolerance * ref) << w_um << " um";
    // A wall shortens the deep inlet: the load falls, smoothly, with the wall's width.
    EXPECT_LT(ref, previous);
    previous = ref;
  }
  // Grid convergence against the 1-D load, with the wall's ends on faces (X = 0.56, 0.6, as
  // the ABS grid snaps them) and inside cells (a wall 13 um wide on uniform cells).
  for (const double w_um : {40.0, 13.0}) {
    const std::vector<double> errors = [&] {
      std::vector<double> e;
      for (int nx : {50, 100, 200, 400}) {
        e.push_back(std::abs(fv_load(layers_for(w_um * 1e-6), nx) - reference(w_um * 1e-6)));
      }
      return e;
    }();
    for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
      std::printf("sloped wall %2.0f um, %d -> %d cells: load error %.3e -> %.3e, order %.2f\n",
                  w_um, 50 << k, 100 << k, errors[k], errors[k + 1],
                  std::log2(errors[k] / errors[k + 1]));
      EXPECT_LT(errors[k + 1], errors[k]) << w_um << " um";
    }
    // Second order once the grid resolves the wall (measured 1.98 with its ends on faces,
    // 1.87 with them inside cells, from 200 to 400 cells).
    const double finest_order = std::log2(errors[2] / errors[3]);
    EXPECT_GT(finest_order, w_um == 40.0 ? 1.9 : 1.6) << w_um << " um";
  }
}

}  // namespace
}  // namespace opshock
