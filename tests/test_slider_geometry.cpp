// Slider geometry (models/slider_geometry): layer overrides, exact cell averages on uniform,
// clustered and snapped grids, validation, rigid-body properties and the crown/camber/twist
// profile.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/tensor_grid.hpp"
#include "models/slider_geometry.hpp"
#include "support/expect_invalid.hpp"
#include "support/grid_checks.hpp"

namespace opshock {
namespace {

using test_support::expect_invalid;
using test_support::expect_valid_grid;
using test_support::is_face;

// Femto slider dimensions of DESIGN.md 6.
constexpr double kL = 0.85e-3;
constexpr double kW = 0.70e-3;
constexpr double kT = 0.23e-3;
constexpr double kRho = 4250.0;
constexpr double kCavity_m = 1.5e-6;
constexpr double kStep_m = 0.15e-6;

// Cell averages are exact up to round-off: a few hundred ulps of the depth.
constexpr double kExactAverageTolerance = 1e-12;

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

SliderGeometryParams box_params() {
  SliderGeometryParams p;
  p.length_m = kL;
  p.width_m = kW;
  p.thickness_m = kT;
  p.density_kg_per_m3 = kRho;
  return p;
}

// Cavity over the whole surface, a shallow step at the front with a front pad on it, and a
// trailing pad: three layers overriding in order.
SliderGeometryParams test_abs_params() {
  SliderGeometryParams p = box_params();
  p.layers.push_back({kCavity_m, {rect(0.0, 0.0, kL, kW)}});
  p.layers.push_back({kStep_m, {rect(0.05e-3, 0.1e-3, 0.25e-3, 0.6e-3)}});
  p.layers.push_back(
      {0.0, {rect(0.10e-3, 0.2e-3, 0.20e-3, 0.5e-3), rect(0.70e-3, 0.3e-3, 0.80e-3, 0.4e-3)}});
  return p;
}

TEST(SliderGeometry, PointDepthsOfAMultiLayerSurface) {
  const SliderGeometry g(test_abs_params());
  EXPECT_EQ(g.recess_depth_m(0.01e-3, 0.01e-3), kCavity_m);
  EXPECT_EQ(g.recess_depth_m(0.5e-3, 0.65e-3), kCavity_m);
  EXPECT_EQ(g.recess_depth_m(0.07e-3, 0.15e-3), kStep_m);
  EXPECT_EQ(g.recess_depth_m(0.15e-3, 0.35e-3), 0.0);  // front pad on the step
  EXPECT_EQ(g.recess_depth_m(0.75e-3, 0.35e-3), 0.0);  // trailing pad
  // Boundaries belong to the polygon: the last layer containing them wins.
  EXPECT_EQ(g.recess_depth_m(0.10e-3, 0.35e-3), 0.0);  // front pad's leading edge
  EXPECT_EQ(g.recess_depth_m(0.05e-3, 0.15e-3), kStep_m);
  EXPECT_EQ(g.recess_depth_m(0.80e-3, 0.40e-3), 0.0);  // trailing pad's corner
  EXPECT_EQ(g.recess_depth_m(kL, kW), kCavity_m);
  // No layers: the reference surface everywhere.
  const SliderGeometry bare(box_params());
  EXPECT_EQ(bare.recess_depth_m(0.4e-3, 0.3e-3), 0.0);
}

TEST(SliderGeometry, LaterLayersOverrideEarlierOnes) {
  SliderGeometryParams p = box_params();
  const Polygon a = rect(0.1e-3, 0.1e-3, 0.5e-3, 0.5e-3);
  const Polygon b = rect(0.3e-3, 0.3e-3, 0.7e-3, 0.6e-3);
  p.layers = {{1e-6, {a}}, {2e-6, {b}}};
  const SliderGeometry ab(p);
  std::swap(p.layers[0], p.layers[1]);
  const SliderGeometry ba(p);
  const double x = 0.4e-3, y = 0.4e-3;  // in both
  EXPECT_EQ(ab.recess_depth_m(x, y), 2e-6);
  EXPECT_EQ(ba.recess_depth_m(x, y), 1e-6);
  EXPECT_EQ(ab.recess_depth_m(0.2e-3, 0.2e-3), 1e-6);   // only a
  EXPECT_EQ(ba.recess_depth_m(0.6e-3, 0.55e-3), 2e-6);  // only b
  // The cell averages follow the same order: cell [0.3, 0.5]^2 mm lies in both.
  TensorGrid grid;
  grid.x = grid_from_faces({0.0, 0.3e-3, 0.5e-3, kL});
  grid.y = grid_from_faces({0.0, 0.3e-3, 0.5e-3, kW});
  EXPECT_NEAR(ab.cell_depths_m(grid)[grid.index(1, 1)], 2e-6, kExactAverageTolerance * 2e-6);
  EXPECT_NEAR(ba.cell_depths_m(grid)[grid.index(1, 1)], 1e-6, kExactAverageTolerance * 1e-6);
}

// Area of the cell [x0, x1] x [y0, y1] below the line y = k x, integrated exactly: the clamped
// height is piecewise linear in x with kinks where the line meets y0 and y1.
double area_below_line(double k, double x0, double x1, double y0, double y1) {
  std::vector<double> xs{x0, x1, y0 / k, y1 / k};
  std::sort(xs.begin(), xs.end());
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    const double a = std::clamp(xs[i], x0, x1), b = std::clamp(xs[i + 1], x0, x1);
    auto height = [&](double x) { return std::clamp(k * x, y0, y1) - y0; };
    area += 0.5 * (b - a) * (height(a) + height(b));  // trapezoid: exact for linear pieces
  }
  return area;
}

TEST(SliderGeometry, CellAverageExactForADiagonalEdge) {
  SliderGeometryParams p = box_params();
  const double depth = 1e-6;
  p.layers = {{depth, {Polygon{{0.0, 0.0}, {kL, 0.0}, {kL, 0.8 * kW}}}}};  // below y = k x
  const SliderGeometry g(p);
  TensorGrid grid;
  grid.x = make_uniform_grid(kL, 7);
  grid.y = make_uniform_grid(kW, 5);
  const std::vector<double> d = g.cell_depths_m(grid);
  const double k = 0.8 * kW / kL;
  int cut = 0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const double exact = depth *
                           area_below_line(k, grid.x.faces[i], grid.x.faces[i + 1], grid.y.faces[j],
                                           grid.y.faces[j + 1]) /
                           grid.area(i, j);
      EXPECT_NEAR(d[grid.index(i, j)], exact, kExactAverageTolerance * depth) << i << ", " << j;
      if (exact > 0.01 * depth && exact < 0.99 * depth) ++cut;
    }
  }
  EXPECT_GE(cut, 7);  // the test really exercises cut cells

  // The square's diagonal halves the diagonal cells exactly.
  SliderGeometryParams q = box_params();
  q.width_m = q.length_m;
  q.layers = {{depth, {Polygon{{0.0, 0.0}, {kL, 0.0}, {0.0, kL}}}}};
  const SliderGeometry tri(q);
  TensorGrid square;
  square.x = make_uniform_grid(kL, 4);
  square.y = make_uniform_grid(kL, 4);
  const std::vector<double> t = tri.cell_depths_m(square);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const double expected = i + j < 3 ? depth : i + j == 3 ? 0.5 * depth : 0.0;
      EXPECT_NEAR(t[square.index(i, j)], expected, kExactAverageTolerance * depth)
          << i << ", " << j;
    }
  }
}

// ---------------------------------------------------------------- ramps, tapers, walls
// The reference: a convex region clipped by half-planes (Sutherland-Hodgman), integrated by
// its area and centroid (a plane's integral over a polygon is its area times the plane at the
// centroid): a computation independent of the slab decomposition.

// Keeps the part of `poly` where a + b x + c y >= 0.
Polygon clip_half_plane(const Polygon& poly, double a, double b, double c) {
  Polygon out;
  const auto f = [&](const Point2D& q) { return a + b * q.x_m + c * q.y_m; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2D& p0 = poly[i];
    const Point2D& p1 = poly[(i + 1) % poly.size()];
    const double f0 = f(p0), f1 = f(p1);
    if (f0 >= 0.0) out.push_back(p0);
    if ((f0 >= 0.0) != (f1 >= 0.0)) {
      const double t = f0 / (f0 - f1);
      out.push_back({p0.x_m + (p1.x_m - p0.x_m) * t, p0.y_m + (p1.y_m - p0.y_m) * t});
    }
  }
  return out;
}

Polygon clip_to_box(Polygon poly, double x0, double x1, double y0, double y1) {
  poly = clip_half_plane(poly, -x0, 1.0, 0.0);
  poly = clip_half_plane(poly, x1, -1.0, 0.0);
  poly = clip_half_plane(poly, -y0, 0.0, 1.0);
  return clip_half_plane(poly, y1, 0.0, -1.0);
}

// Integral of the plane d0 + gx x + gy y over a polygon (any orientation).
double plane_integral(const Polygon& poly, double d0, double gx, double gy) {
  double twice_area = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2D& p = poly[i];
    const Point2D& q = poly[(i + 1) % poly.size()];
    const double cross = p.x_m * q.y_m - q.x_m * p.y_m;
    twice_area += cross;
    cx += (p.x_m + q.x_m) * cross;
    cy += (p.y_m + q.y_m) * cross;
  }
  if (twice_area == 0.0) return 0.0;
  cx /= 3.0 * twice_area;
  cy /= 3.0 * twice_area;
  return std::abs(0.5 * twice_area) * (d0 + gx * cx + gy * cy);
}

TEST(SliderGeometry, CellAverageOfARampIsExact) {
  // A ramp on a triangle over a cavity: depth 0.2 um at the leading corner rising... a plane
  // sloped in x and y; on a clustered grid whose cells the triangle's edges cut.
  SliderGeometryParams p = box_params();
  const Polygon triangle{{0.1e-3, 0.05e-3}, {0.8e-3, 0.2e-3}, {0.3e-3, 0.65e-3}};
  const double d0 = 0.9e-6, gx = -0.8e-3, gy = 0.3e-3;  // m, m/m
  p.layers = {{kCavity_m, {rect(0.0, 0.0, kL, kW)}}, {d0, {triangle}, gx, gy}};
  const SliderGeometry g(p);
  EXPECT_NEAR(g.recess_depth_m(0.4e-3, 0.3e-3), d0 + gx * 0.4e-3 + gy * 0.3e-3, 1e-20);
  TensorGrid grid;
  grid.x = make_clustered_grid(kL, 23, {});
  grid.y = make_clustered_grid(kW, 17, {});
  const std::vector<double> d = g.cell_depths_m(grid);
  int cut = 0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const double x0 = grid.x.faces[i], x1 = grid.x.faces[i + 1];
      const double y0 = grid.y.faces[j], y1 = grid.y.faces[j + 1];
      const Polygon in = clip_to_box(triangle, x0, x1, y0, y1);
      const double in_area = in.size() < 3 ? 0.0 : plane_integral(in, 1.0, 0.0, 0.0);
      const double ramp = in.size() < 3 ? 0.0 : plane_integral(in, d0, gx, gy);
      const double exact = (ramp + kCavity_m * (grid.area(i, j) - in_area)) / grid.area(i, j);
      EXPECT_NEAR(d[grid.index(i, j)], exact, kExactAverageTolerance * kCavity_m) << i << ", " << j;
      if (in_area > 0.01 * grid.area(i, j) && in_area < 0.99 * grid.area(i, j)) ++cut;
    }
  }
  EXPECT_GE(cut, 20);
}

TEST(SliderGeometry, DeeperAndShallowerRulesAreExactAtTheirKinks) {
  // Over a step of depth D: a taper-like plane kept where deeper (its kink is the line where
  // it equals D, inside cells), then a wall-like plane kept where shallower.
  const double D = 0.5e-6;
  const double t0 = 1.5e-6, tgx = -4e-3, tgy = 0.5e-3;  // deeper than D for small x
  const double w0 = -0.2e-6, wgx = 1.2e-3, wgy = 1.0e-3;  // shallower than D near the origin
  const Polygon box = rect(0.0, 0.0, kL, kW);
  for (const LayerRule rule : {LayerRule::kDeeper, LayerRule::kShallower}) {
    const bool deeper = rule == LayerRule::kDeeper;
    const double c0 = deeper ? t0 : w0, cgx = deeper ? tgx : wgx, cgy = deeper ? tgy : wgy;
    // The plane must stay in [0, thickness) at the polygon's vertices: cover the region where
    // it is >= 0 only (a quadrilateral, clipped by its zero line).
    const Polygon where = clip_half_plane(box, c0, cgx, cgy);
    ASSERT_GE(where.size(), 3u);
    SliderGeometryParams p = box_params();
    p.layers = {{D, {box}}, {c0, {where}, cgx, cgy, rule}};
    const SliderGeometry g(p);
    TensorGrid grid;
    grid.x = make_uniform_grid(kL, 13);
    grid.y = make_uniform_grid(kW, 11);
    const std::vector<double> d = g.cell_depths_m(grid);
    int kinked = 0;
    for (int j = 0; j < grid.ny(); ++j) {
      for (int i = 0; i < grid.nx(); ++i) {
        const double x0 = grid.x.faces[i], x1 = grid.x.faces[i + 1];
        const double y0 = grid.y.faces[j], y1 = grid.y.faces[j + 1];
        const Polygon cell = clip_to_box(where, x0, x1, y0, y1);
        // Where the plane wins: plane - D >= 0 (deeper) or D - plane >= 0 (shallower).
        const double s = deeper ? 1.0 : -1.0;
        const Polygon wins = clip_half_plane(cell, s * (c0 - D), s * cgx, s * cgy);
        const double win_area = wins.size() < 3 ? 0.0 : plane_integral(wins, 1.0, 0.0, 0.0);
        const double plane = wins.size() < 3 ? 0.0 : plane_integral(wins, c0, cgx, cgy);
        const double exact = (plane + D * (grid.area(i, j) - win_area)) / grid.area(i, j);
        EXPECT_NEAR(d[grid.index(i, j)], exact, kExactAverageTolerance * D)
            << (deeper ? "deeper " : "shallower ") << i << ", " << j;
        if (win_area > 0.01 * grid.area(i, j) && win_area < 0.99 * grid.area(i, j)) ++kinked;
        // The lowest gap over the cell: the plane's minimum over the cell's corners where
        // it wins, D elsewhere (no profile here).
        double lowest = std::numeric_limits<double>::infinity();
        for (const Point2D& q : wins) lowest = std::min(lowest, c0 + cgx * q.x_m + cgy * q.y_m);
        if (win_area < grid.area(i, j) * (1.0 - 1e-12)) lowest = std::min(lowest, D);
        EXPECT_NEAR(g.min_geometric_gap_m(x0, x1, y0, y1), lowest, 1e-12 * D) << i << ", " << j;
      }
    }
    EXPECT_GE(kinked, 8) << (deeper ? "deeper" : "shallower");
  }
}

TEST(SliderGeometry, ANearlyVerticalKinkLineIsKept) {
  // A kDeeper plane whose difference from the base has a subnormal y slope: its kink line
  // x = const must still cut the cells (the y(x) form would overflow).
  const double D = 0.5e-6;
  SliderGeometryParams p = box_params();
  RecessLayer deeper{1.5e-6, {rect(0.0, 0.0, 0.3e-3, kW)}, -4e-3, 5e-324, LayerRule::kDeeper};
  p.layers = {{D, {rect(0.0, 0.0, kL, kW)}}, deeper};
  const SliderGeometry g(p);
  TensorGrid grid;
  grid.x = make_uniform_grid(kL, 7);
  grid.y = make_uniform_grid(kW, 3);
  const std::vector<double> d = g.cell_depths_m(grid);
  const double x_kink = (1.5e-6 - D) / 4e-3;  // 0.25 mm
  for (int i = 0; i < grid.nx(); ++i) {
    const double x0 = grid.x.faces[i], x1 = grid.x.faces[i + 1];
    // The average over [x0, x1] of max(D, 1.5e-6 - 4e-3 x), piecewise exactly.
    const double a = std::clamp(x_kink, x0, x1);
    const double plane = (1.5e-6 * (a - x0) - 2e-3 * (a * a - x0 * x0));
    const double exact = (plane + D * (x1 - a)) / (x1 - x0);
    EXPECT_NEAR(d[grid.index(i, 1)], exact, kExactAverageTolerance * 1.5e-6) << i;
  }
}

TEST(SliderGeometry, SlopedWallsAroundAStep) {
  // A rectangular step of depth D on a cavity C, a linear wall of width w on every edge,
  // D at the edge to C at w: mitred at the corners, so the strip of an edge of length l is a
  // trapezoid l .. l + 2w, and the volume the walls fill is sum_edges (C - D)(l w / 2 + w^2 / 3).
  const double D = 0.2e-6, C = 2.0e-6, w = 20e-6;
  const double x0 = 0.3e-3, x1 = 0.6e-3, y0 = 0.2e-3, y1 = 0.45e-3;
  const Polygon step = rect(x0, y0, x1, y1);
  const WallShape profile{{0.0, w}, {D, C}};
  for (bool clockwise : {false, true}) {
    Polygon poly = step;
    if (clockwise) std::reverse(poly.begin(), poly.end());
    SliderGeometryParams p = box_params();
    p.layers = {{C, {rect(0.0, 0.0, kL, kW)}}, {D, {poly}}};
    const std::vector<const WallShape*> walls(4, &profile);
    for (RecessLayer& l : wall_layers(poly, D, walls, kL, kW)) p.layers.push_back(std::move(l));
    const SliderGeometry g(p);
    // Across the middle of the leading edge, and on the corner's bisector.
    for (double sd : {0.0, 0.25 * w, 0.5 * w, 0.9 * w, 1.5 * w}) {
      const double expected = sd >= w ? C : D + (C - D) * sd / w;
      EXPECT_NEAR(g.recess_depth_m(x0 - sd, 0.5 * (y0 + y1)), expected, 1e-12 * C) << sd;
      EXPECT_NEAR(g.recess_depth_m(x1 + sd, y1 + sd), expected, 1e-12 * C) << sd;
      // Off the bisector the nearer edge line decides (the mitre).
      EXPECT_NEAR(g.recess_depth_m(x1 + 0.5 * sd, y1 + sd), expected, 1e-12 * C) << sd;
    }
    EXPECT_EQ(g.recess_depth_m(0.5 * (x0 + x1), 0.5 * (y0 + y1)), D);
    TensorGrid grid;
    grid.x = make_uniform_grid(kL, 37);
    grid.y = make_uniform_grid(kW, 29);
    const std::vector<double> d = g.cell_depths_m(grid);
    double volume = 0.0;
    for (int c = 0; c < grid.cells(); ++c) volume += d[c] * grid.area(c % grid.nx(), c / grid.nx());
    const double lx = x1 - x0, ly = y1 - y0;
    const double filled = (C - D) * (2.0 * (lx + ly) * w / 2.0 + 4.0 * w * w / 3.0);
    const double exact = C * kL * kW - (C - D) * lx * ly - filled;
    EXPECT_NEAR(volume, exact, 1e-12 * C * kL * kW) << (clockwise ? "clockwise" : "ccw");
  }
  // A profile that starts above the step is clamped to it: no lip above the step.
  const WallShape lip{{0.0, w}, {0.0, C}};
  SliderGeometryParams p = box_params();
  p.layers = {{C, {rect(0.0, 0.0, kL, kW)}}, {D, {step}}};
  for (RecessLayer& l : wall_layers(step, D, {&lip, nullptr, nullptr, nullptr}, kL, kW))
    p.layers.push_back(std::move(l));
  const SliderGeometry g(p);
  const double xm = 0.5 * (x0 + x1);  // edge 0 runs along y = y0, outward is -y
  EXPECT_EQ(g.recess_depth_m(xm, y0 - 0.05 * w), D);
  EXPECT_NEAR(g.recess_depth_m(xm, y0 - 0.5 * w), 0.5 * C, 1e-12 * C);
  EXPECT_EQ(g.recess_depth_m(x0 - 0.5 * w, 0.5 * (y0 + y1)), C);  // a vertical edge
  // Walls from a flush pad with slanted edges: their planes give -1e-21 m at some strip
  // vertices (round-off), which is accepted.
  const Polygon slanted{{0.3e-3, 0.2e-3}, {0.6e-3, 0.21e-3}, {0.61e-3, 0.5e-3}, {0.29e-3, 0.49e-3}};
  const WallShape flush{{0.0, 15e-6}, {0.0, 2.3e-6}};
  SliderGeometryParams q = box_params();
  q.layers = {{2.3e-6, {rect(0.0, 0.0, kL, kW)}}, {0.0, {slanted}}};
  for (RecessLayer& l : wall_layers(slanted, 0.0, {&flush, &flush, &flush, &flush}, kL, kW))
    q.layers.push_back(std::move(l));
  EXPECT_NO_THROW(SliderGeometry{q});
  // A wall wider than a notch's corners allow is refused: the bottom of a U notch 0.1 mm
  // wide, its ends moving inward as the wall's distance grows.
  const Polygon u{{0.3e-3, 0.2e-3}, {0.6e-3, 0.2e-3}, {0.6e-3, 0.45e-3}, {0.5e-3, 0.45e-3},
                     {0.5e-3, 0.3e-3},  {0.4e-3, 0.3e-3}, {0.4e-3, 0.45e-3}, {0.3e-3, 0.45e-3}};
  const WallShape narrow{{0.0, 0.04e-3}, {D, C}};
  const WallShape wide{{0.0, 0.06e-3}, {D, C}};
  std::vector<const WallShape*> on_bottom(8, nullptr);
  on_bottom[4] = &narrow;
  EXPECT_EQ(wall_layers(u, D, on_bottom, kL, kW).size(), 1u);
  on_bottom[4] = &wide;
  expect_invalid([&] { wall_layers(u, D, on_bottom, kL, kW); },
                 "the wall outside the edge from vertex 5 to 6 (counted from 1) reaches 6e-05 m "
                 "from it, more than the corners of that edge allow");
}

TEST(SliderGeometry, WallFromDepthZeroOnAnObliqueEdgeBuilds) {
  // A pad at the air-bearing surface whose oblique edge 2-3 carries a wall from depth 0 down
  // to the cavity (found by the rail_file fuzz target): the wall's plane, written about the
  // origin, put a vertex of its first strip a round-off below 0 (-8.5e-22 m), which the
  // constructor refused; the walls are raised by that round-off, never below the step.
  const double C = 2.3e-6;
  const Polygon pad{{0.05e-3, 0.03e-3}, {0.25e-3, 0.03e-3}, {0.55e-3, 0.08e-3},
                       {0.05e-3, 0.67e-3}};
  const WallShape wall{{0.0, 5e-6, 10e-6}, {0.0, 1.0e-6, C}};
  SliderGeometryParams p = box_params();
  p.layers = {{C, {rect(0.0, 0.0, kL, kW)}}, {0.0, {pad}}};
  const std::vector<RecessLayer> walls =
      wall_layers(pad, 0.0, {nullptr, &wall, nullptr, nullptr}, kL, kW);
  ASSERT_EQ(walls.size(), 2u);
  for (const RecessLayer& l : walls) {
    for (const Point2D& q : l.polygons.front()) {
      EXPECT_GE(l.depth_at(q.x_m, q.y_m), 0.0);
      EXPECT_LT(l.depth_at(q.x_m, q.y_m), C * (1.0 + 1e-12));
    }
    p.layers.push_back(l);
  }
  const SliderGeometry g(p);
  // Across the middle of the edge: the profile, 1 um at 5 um out, the cavity at 10 um.
  const Eigen::Vector2d a(0.25e-3, 0.03e-3), b(0.55e-3, 0.08e-3);
  const Eigen::Vector2d t = (b - a).normalized();
  const Eigen::Vector2d out(t.y(), -t.x());  // the pad runs counter-clockwise: outward right
  const Eigen::Vector2d m = 0.5 * (a + b);
  for (double sd : {0.0, 2.5e-6, 5e-6, 7.5e-6, 12e-6}) {
    const double expected = sd <= 5e-6    ? sd / 5e-6 * 1.0e-6
                            : sd >= 10e-6 ? C
                                          : 1.0e-6 + (C - 1.0e-6) * (sd - 5e-6) / 5e-6;
    const Eigen::Vector2d q = m + sd * out;
    EXPECT_NEAR(g.recess_depth_m(q.x(), q.y()), expected, 1e-12 * C) << sd;
  }
}

TEST(SliderGeometry, WallStripsAreClippedOntoTheSliderWithoutRepeatedVertices) {
  // A slider 0.6 nm long with a walled pad across it (a rail_file fuzz input): clipping a
  // strip at x = L leaves a vertex a round-off off the slider, which the constructor would
  // clamp onto it within 1e-12 m of its neighbour ("vertex 0 repeats vertex 5"). The strips
  // are clamped and merged as they are made, so none reaches the constructor so.
  SliderGeometryParams p = box_params();
  p.length_m = 6.176859466361827e-10;
  p.width_m = 0.004736067637285533;
  p.thickness_m = 2.052264678018156e-06;
  const Polygon pad{{4.3611939652846437e-10, 0.0031869166961719995},
                       {2.7502445504501976e-10, 0.0031869169211967145},
                       {4.361193965284644e-10, 0.0031869171462214295},
                       {6.166859466361827e-10, 0.0031869169211967145}};
  const WallShape first{{6.481824708609399e-07, 0.00036667517864336254},
                        {9.294433380914612e-07, 1.5159539113410421e-06}};
  const WallShape second{{3.4344329609535383e-06, 0.00015329002302032202,
                          0.00038361160959700483, 0.002663528964407844},
                         {0.0, 0.0, 1.4053172375412556e-06, 0.0}};
  p.layers = {{2.673447821323891e-07, {rect(0.0, 0.0, p.length_m, p.width_m)}}, {0.0, {pad}}};
  const std::vector<RecessLayer> walls =
      wall_layers(pad, 0.0, {&first, &second, &second, &second}, p.length_m, p.width_m);
  for (const RecessLayer& l : walls) {
    const Polygon& piece = l.polygons.front();
    for (std::size_t v = 0; v < piece.size(); ++v) {
      EXPECT_GE(piece[v].x_m, 0.0);
      EXPECT_LE(piece[v].x_m, p.length_m);
      EXPECT_GE(piece[v].y_m, 0.0);
      EXPECT_LE(piece[v].y_m, p.width_m);
      const Point2D& next = piece[(v + 1) % piece.size()];
      EXPECT_GT(std::hypot(next.x_m - piece[v].x_m, next.y_m - piece[v].y_m),
                kSliderOutlineTolerance_m);
    }
    p.layers.push_back(l);
  }
  EXPECT_NO_THROW(SliderGeometry{p});
}

TEST(SliderGeometry, CellAverageOfANonConvexKeyholePolygon) {
  // A square ring described by one keyhole polygon (its bridge edges overlap): the hole is
  // a quarter of the area, so the one-cell average is 3/4 of the depth.
  const double u = 1e-4;
  SliderGeometryParams p = box_params();
  p.length_m = 4 * u;
  p.width_m = 4 * u;
  const double depth = 2e-6;
  p.layers = {{depth,
               {Polygon{{0, 0},
                           {4 * u, 0},
                           {4 * u, 4 * u},
                           {0, 4 * u},
                           {0, 2 * u},
                           {u, 2 * u},
                           {u, 3 * u},
                           {3 * u, 3 * u},
                           {3 * u, u},
                           {u, u},
                           {u, 2 * u},
                           {0, 2 * u}}}}};
  const SliderGeometry g(p);
  EXPECT_EQ(g.recess_depth_m(2 * u, 2 * u), 0.0);  // in the hole
  EXPECT_EQ(g.recess_depth_m(0.5 * u, 0.5 * u), depth);
  EXPECT_EQ(g.recess_depth_m(3.5 * u, 2 * u), depth);
  TensorGrid one;
  one.x = make_uniform_grid(4 * u, 1);
  one.y = make_uniform_grid(4 * u, 1);
  EXPECT_NEAR(g.cell_depths_m(one)[0], 0.75 * depth, kExactAverageTolerance * depth);
  TensorGrid three;  // cells cut by the hole's edges at 1/3 and 2/3 of their width
  three.x = make_uniform_grid(4 * u, 3);
  three.y = make_uniform_grid(4 * u, 3);
  const std::vector<double> d = g.cell_depths_m(three);
  const double h = 4.0 * u / 3.0;
  double total = 0.0;
  for (int c = 0; c < 9; ++c) total += d[c] * h * h;
  EXPECT_NEAR(total, 12 * u * u * depth, kExactAverageTolerance * 16 * u * u * depth);
  // Centre cell [4/3, 8/3]^2 u: all hole.
  EXPECT_NEAR(d[three.index(1, 1)], 0.0, kExactAverageTolerance * depth);
  // Corner cell [0, 4/3]^2 u: hole covers [1, 4/3]^2 u.
  EXPECT_NEAR(d[three.index(0, 0)], depth * (1.0 - (1.0 / 3.0) * (1.0 / 3.0) / (16.0 / 9.0)),
              kExactAverageTolerance * depth);
}

TEST(SliderGeometry, CellAverageMatchesFineSamplingWithOverrides) {
  // Overlapping layers with slanted, non-convex polygons on a grid that snaps to nothing.
  SliderGeometryParams p = box_params();
  p.layers.push_back({kCavity_m,
                      {Polygon{{0.1e-3, 0.05e-3},
                                  {0.8e-3, 0.1e-3},
                                  {0.6e-3, 0.65e-3},
                                  {0.4e-3, 0.3e-3},
                                  {0.15e-3, 0.6e-3}}}});
  p.layers.push_back(
      {kStep_m, {Polygon{{0.3e-3, 0.2e-3}, {0.7e-3, 0.35e-3}, {0.35e-3, 0.55e-3}}}});
  p.layers.push_back({0.0, {rect(0.33e-3, 0.13e-3, 0.52e-3, 0.33e-3)}});
  const SliderGeometry g(p);
  TensorGrid grid;
  grid.x = make_uniform_grid(kL, 6);
  grid.y = make_uniform_grid(kW, 5);
  const std::vector<double> d = g.cell_depths_m(grid);
  // N x N midpoint samples per cell: each edge crossing a cell misclassifies at most about
  // one sample row or column per crossing, so the error is <= (edges in the cell) / N of the
  // depth range; at most 8 edges cross a cell here.
  const int N = 400;
  const double sampling_tolerance = 8.0 * kCavity_m / N;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      double sum = 0.0;
      for (int b = 0; b < N; ++b) {
        for (int a = 0; a < N; ++a) {
          const double x = grid.x.faces[i] + (a + 0.5) / N * grid.x.widths[i];
          const double y = grid.y.faces[j] + (b + 0.5) / N * grid.y.widths[j];
          sum += g.recess_depth_m(x, y);
        }
      }
      EXPECT_NEAR(d[grid.index(i, j)], sum / (N * N), sampling_tolerance) << i << ", " << j;
    }
  }
}

TEST(SliderGeometry, CellAveragesConservePolygonAreasOnAClusteredGrid) {
  // Disjoint polygons, one slanted and non-convex: the area-weighted sum of the cell depths
  // is sum depth * (shoelace area), whatever the cells cut.
  const Polygon notched{{0.05e-3, 0.08e-3}, {0.18e-3, 0.08e-3}, {0.18e-3, 0.3e-3},
                           {0.12e-3, 0.35e-3}, {0.18e-3, 0.4e-3},  {0.18e-3, 0.62e-3},
                           {0.05e-3, 0.62e-3}};
  const Polygon slanted{
      {0.74e-3, 0.28e-3}, {0.83e-3, 0.3e-3}, {0.83e-3, 0.4e-3}, {0.74e-3, 0.42e-3}};
  SliderGeometryParams p = box_params();
  p.layers = {{kStep_m, {notched}}, {kCavity_m, {slanted}}};
  const SliderGeometry g(p);
  AbsGridOptions options;
  options.x.snap = false;
  options.y.snap = false;
  const TensorGrid grid = make_abs_grid(g, 37, 29, options);
  const std::vector<double> d = g.cell_depths_m(grid);
  double integral = 0.0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) integral += d[grid.index(i, j)] * grid.area(i, j);
  }
  auto shoelace = [](const Polygon& poly) {
    double twice = 0.0;
    for (std::size_t v = 0; v < poly.size(); ++v) {
      const Point2D& a = poly[v];
      const Point2D& b = poly[(v + 1) % poly.size()];
      twice += a.x_m * b.y_m - b.x_m * a.y_m;
    }
    return 0.5 * std::abs(twice);
  };
  const double exact = kStep_m * shoelace(notched) + kCavity_m * shoelace(slanted);
  EXPECT_NEAR(integral, exact, kExactAverageTolerance * exact);
}

TEST(SliderGeometry, SnappedAbsGridHasExactCellDepths) {
  const SliderGeometry g(test_abs_params());
  const TensorGrid grid = make_abs_grid(g, 64, 48);
  expect_valid_grid(grid.x, kL, 64);
  expect_valid_grid(grid.y, kW, 48);
  for (double s : g.feature_x_m()) EXPECT_TRUE(is_face(grid.x, s)) << "x feature " << s;
  for (double s : g.feature_y_m()) EXPECT_TRUE(is_face(grid.y, s)) << "y feature " << s;
  // Trailing edge: the smallest cells along x.
  EXPECT_EQ(std::min_element(grid.x.widths.begin(), grid.x.widths.end()) - grid.x.widths.begin(),
            63);
  EXPECT_LE(max_growth_ratio(grid.x), 2.0);
  EXPECT_LE(max_growth_ratio(grid.y), 2.0);
  // Every edge is on a face, so no cell is cut: its average is the depth at its centre.
  const std::vector<double> d = g.cell_depths_m(grid);
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      EXPECT_NEAR(d[grid.index(i, j)], g.recess_depth_m(grid.x.centers[i], grid.y.centers[j]),
                  kExactAverageTolerance * kCavity_m)
          << i << ", " << j;
    }
  }
  // Features: every vertex coordinate, once.
  EXPECT_EQ(g.feature_x_m(),
            (std::vector<double>{0.0, 0.05e-3, 0.10e-3, 0.20e-3, 0.25e-3, 0.70e-3, 0.80e-3, kL}));
  EXPECT_EQ(g.feature_y_m(),
            (std::vector<double>{0.0, 0.1e-3, 0.2e-3, 0.3e-3, 0.4e-3, 0.5e-3, 0.6e-3, kW}));
}

TEST(SliderGeometry, CellDepthsRejectAForeignGrid) {
  const SliderGeometry g(test_abs_params());
  TensorGrid grid;
  grid.x = make_uniform_grid(2 * kL, 4);
  grid.y = make_uniform_grid(kW, 4);
  expect_invalid([&] { g.cell_depths_m(grid); }, "x faces must span");
}

// ---------------------------------------------------------------- validation

TEST(SliderGeometry, PolygonRulesAllowTouchingEdgesAndMergeCloseVertices) {
  using Kind = PolygonDefect::Kind;
  const PolygonRules& rules = kSliderGeometryPolygonRules;
  // A keyhole (a square ring whose bridge edges overlap): refused by the default rules,
  // accepted by the geometry's.
  const Polygon keyhole{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 2}, {1, 2},
                        {1, 3}, {3, 3}, {3, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_EQ(find_polygon_defect(keyhole)->kind, Kind::kSelfIntersecting);
  EXPECT_FALSE(find_polygon_defect(keyhole, rules).has_value());
  // An edge folding back along the previous one is touching too.
  EXPECT_EQ(find_polygon_defect({{0, 0}, {2, 0}, {1, 0}, {1, 1}})->kind, Kind::kSelfIntersecting);
  EXPECT_FALSE(find_polygon_defect({{0, 0}, {2, 0}, {1, 0}, {1, 1}}, rules).has_value());
  // Crossing edges are refused by both, with the edges named.
  const std::optional<PolygonDefect> bow = find_polygon_defect({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, rules);
  ASSERT_TRUE(bow.has_value());
  EXPECT_EQ(bow->kind, Kind::kSelfIntersecting);
  EXPECT_EQ(bow->first, 0u);
  EXPECT_EQ(bow->second, 2u);
  EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {1, 0}, {1, 5}));  // T junction: touching
  EXPECT_TRUE(segments_cross({0, 0}, {1, 1}, {0, 1}, {1, 0}));
  // Vertices within the tolerance are one; an area within its square is zero.
  const double t = rules.vertex_tolerance_m;
  const Polygon close{{0, 0}, {1e-3, 0}, {1e-3 + 0.5 * t, 0.5 * t}, {0, 1e-3}};
  EXPECT_FALSE(find_polygon_defect(close).has_value());
  const std::optional<PolygonDefect> merged = find_polygon_defect(close, rules);
  ASSERT_TRUE(merged.has_value());
  EXPECT_EQ(merged->kind, Kind::kRepeatedVertex);
  EXPECT_EQ(merged->first, 1u);
  EXPECT_EQ(merged->second, 2u);
  const Polygon sliver{{0, 0}, {1e-3, 0}, {2e-3, t * t / 1e-3}};  // area t^2 / 2
  EXPECT_FALSE(find_polygon_defect(sliver).has_value());
  EXPECT_EQ(find_polygon_defect(sliver, rules)->kind, Kind::kZeroArea);
}

TEST(SliderGeometry, RejectsInvalidParameters) {
  auto with = [](const std::function<void(SliderGeometryParams&)>& edit) {
    SliderGeometryParams p = test_abs_params();
    edit(p);
    return [p] { SliderGeometry g(p); };
  };
  expect_invalid(with([](auto& p) { p.length_m = 0.0; }), "length_m = 0 must be positive");
  expect_invalid(with([](auto& p) { p.width_m = -1e-3; }), "width_m = -0.001");
  expect_invalid(with([](auto& p) { p.thickness_m = std::nan(""); }), "thickness_m");
  expect_invalid(with([](auto& p) { p.density_kg_per_m3 = 0.0; }), "density_kg_per_m3 = 0");
  expect_invalid(with([](auto& p) { p.crown_m = 1e-3; }), "crown_m = 0.001 m is unreasonable");
  expect_invalid(with([](auto& p) { p.camber_m = -1e-3; }), "camber_m");
  expect_invalid(with([](auto& p) { p.twist_m = std::nan(""); }), "twist_m");
  expect_invalid(with([](auto& p) { p.layers[1].depth_m = -1e-6; }),
                 "layer 1, polygon 0, vertex 0: the depth there, -1e-06 m, must be >= 0");
  expect_invalid(with([](auto& p) { p.layers[2].depth_m = std::nan(""); }), "layer 2: depth_m");
  expect_invalid(with([](auto& p) { p.layers[0].depth_m = kT; }), "less than the slider thickness");
  expect_invalid(with([](auto& p) { p.layers[2].polygons[1].resize(2); }),
                 "layer 2, polygon 1: has 2 vertices, a polygon needs at least 3");
  expect_invalid(
      with([](auto& p) {
        p.layers[2].polygons[1][2] = {0.9e-3, 0.4e-3};
      }),
      "layer 2, polygon 1, vertex 2 (0.0009, 0.0004) m lies outside the slider rectangle");
  expect_invalid(with([](auto& p) {
                   p.layers[0].polygons[0][0] = {-1e-9, 0.0};
                 }),
                 "layer 0, polygon 0, vertex 0");
  expect_invalid(with([](auto& p) {
                   p.layers[1].polygons[0] = {
                       {0.1e-3, 0.1e-3}, {0.3e-3, 0.3e-3}, {0.3e-3, 0.1e-3}, {0.1e-3, 0.3e-3}};
                 }),
                 "layer 1, polygon 0 is self-intersecting: edge from vertex 0 to 1 crosses edge "
                 "from vertex 2 to 3");
  expect_invalid(with([](auto& p) {
                   p.layers[1].polygons[0] = {
                       {0.1e-3, 0.1e-3}, {0.3e-3, 0.1e-3}, {0.3e-3, 0.1e-3}, {0.1e-3, 0.3e-3}};
                 }),
                 "layer 1, polygon 0, vertex 2 repeats vertex 1");
  expect_invalid(with([](auto& p) {
                   p.layers[1].polygons[0] = {{0.1e-3, 0.1e-3}, {0.2e-3, 0.2e-3}, {0.3e-3, 0.3e-3}};
                 }),
                 "layer 1, polygon 0 has zero area");
  expect_invalid(with([](auto& p) {
                   p.nominal_point_m = {kL + 1e-6, 0.5 * kW};
                 }),
                 "nominal_point_m");
  // Vertices within the tolerance of the rectangle are accepted and clamped onto it.
  SliderGeometryParams p = test_abs_params();
  p.layers[0].polygons[0][1].x_m = kL + 0.5 * kSliderOutlineTolerance_m;
  const SliderGeometry g(p);
  EXPECT_EQ(g.params().layers[0].polygons[0][1].x_m, kL);
}

// ---------------------------------------------------------------- rigid body, profile

TEST(SliderGeometry, MassAndInertiasOfABox) {
  const SliderGeometry g(box_params());
  const double m = kRho * kL * kW * kT;
  EXPECT_DOUBLE_EQ(g.mass_kg(), m);
  EXPECT_NEAR(m, 5.816e-7, 1e-10);  // femto slider: ~0.58 mg
  EXPECT_DOUBLE_EQ(g.pitch_inertia_kg_m2(), m * (kL * kL + kT * kT) / 12.0);
  EXPECT_DOUBLE_EQ(g.roll_inertia_kg_m2(), m * (kW * kW + kT * kT) / 12.0);
  EXPECT_EQ(g.center_m(), Eigen::Vector2d(0.5 * kL, 0.5 * kW));
  EXPECT_EQ(g.nominal_point_m(), Eigen::Vector2d(kL, 0.5 * kW));  // default: trailing-edge centre
  SliderGeometryParams p = box_params();
  p.nominal_point_m = {0.8e-3, 0.3e-3};
  EXPECT_EQ(SliderGeometry(p).nominal_point_m(), Eigen::Vector2d(0.8e-3, 0.3e-3));
}

TEST(SliderGeometry, CrownCamberTwistProfiles) {
  const double R = 20e-9, C = 5e-9, T = 2e-9;
  const double tol = 1e-24;
  SliderGeometryParams p = box_params();
  p.crown_m = R;
  const SliderGeometry crown(p);
  EXPECT_NEAR(crown.profile_m(0.5 * kL, 0.3e-3), R, tol);  // any y: crown is along x
  EXPECT_NEAR(crown.profile_m(0.0, 0.1e-3), 0.0, tol);
  EXPECT_NEAR(crown.profile_m(kL, 0.1e-3), 0.0, tol);
  EXPECT_NEAR(crown.profile_m(0.25 * kL, 0.0), 0.75 * R, tol);
  // Convex: the centre is closest to the disk.
  EXPECT_NEAR(crown.geometric_gap_m(0.5 * kL, 0.5 * kW), -R, tol);
  EXPECT_LT(crown.geometric_gap_m(0.5 * kL, 0.5 * kW), crown.geometric_gap_m(kL, 0.5 * kW));

  p = box_params();
  p.camber_m = C;
  const SliderGeometry camber(p);
  EXPECT_NEAR(camber.profile_m(0.2e-3, 0.5 * kW), C, tol);
  EXPECT_NEAR(camber.profile_m(0.2e-3, 0.0), 0.0, tol);
  EXPECT_NEAR(camber.profile_m(0.2e-3, kW), 0.0, tol);
  EXPECT_NEAR(camber.profile_m(0.0, 0.75 * kW), 0.75 * C, tol);

  p = box_params();
  p.twist_m = T;
  const SliderGeometry twist(p);
  EXPECT_NEAR(twist.profile_m(0.0, 0.0), T, tol);
  EXPECT_NEAR(twist.profile_m(kL, kW), T, tol);
  EXPECT_NEAR(twist.profile_m(0.0, kW), -T, tol);
  EXPECT_NEAR(twist.profile_m(kL, 0.0), -T, tol);
  EXPECT_NEAR(twist.profile_m(0.5 * kL, 0.5 * kW), 0.0, tol);
  EXPECT_NEAR(twist.profile_m(0.5 * kL, 0.0), 0.0, tol);
  EXPECT_NEAR(twist.profile_m(kL, 0.5 * kW), 0.0, tol);

  // All three superpose, and the recess depth adds to the gap.
  p = test_abs_params();
  p.crown_m = R;
  p.camber_m = C;
  p.twist_m = T;
  const SliderGeometry all(p);
  EXPECT_NEAR(all.profile_m(0.0, 0.0), T, tol);
  EXPECT_NEAR(all.profile_m(0.5 * kL, 0.5 * kW), R + C, tol);
  EXPECT_NEAR(all.geometric_gap_m(0.01e-3, 0.01e-3), kCavity_m - all.profile_m(0.01e-3, 0.01e-3),
              tol);
}

}  // namespace
}  // namespace opshock
