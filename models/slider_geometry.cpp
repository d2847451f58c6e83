#include "models/slider_geometry.hpp"

#include "core/config_validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace opshock {
namespace {

// A grid matches the slider when its extents agree to this fraction of the dimension.
constexpr double kGridExtentRelativeTolerance = 1e-12;

std::string num(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("SliderGeometry: " + message);
}

std::string where(std::size_t layer, std::size_t polygon) {
  return "layer " + std::to_string(layer) + ", polygon " + std::to_string(polygon);
}

// Clamps q onto the slider [0, L] x [0, W]; throws, naming it `what`, unless it lies there to
// the outline tolerance.
void put_on_slider(Eigen::Vector2d& q, double L, double W, const std::string& what) {
  const double tol = kSliderOutlineTolerance_m;
  if (!q.allFinite() || q.x() < -tol || q.x() > L + tol || q.y() < -tol || q.y() > W + tol) {
    fail(what + " (" + num(q.x()) + ", " + num(q.y()) + ") m must lie on the slider [0, " +
         num(L) + "] x [0, " + num(W) + "] m");
  }
  q.x() = std::clamp(q.x(), 0.0, L);
  q.y() = std::clamp(q.y(), 0.0, W);
}

// What follows where() in the message of a defect (vertices and edges counted from 0).
std::string defect_text(const PolygonDefect& defect, const Polygon& poly) {
  using Kind = PolygonDefect::Kind;
  const std::size_t n = poly.size();
  const auto edge = [n](std::size_t e) {
    return "edge from vertex " + std::to_string(e) + " to " + std::to_string((e + 1) % n);
  };
  switch (defect.kind) {
    case Kind::kTooFewVertices:
      return ": has " + std::to_string(n) + " vertices, a polygon needs at least 3";
    case Kind::kRepeatedVertex:
      return ", vertex " + std::to_string(defect.second) + " repeats vertex " +
             std::to_string(defect.first) + " (" + num(poly[defect.first].x_m) + ", " +
             num(poly[defect.first].y_m) + ") m";
    case Kind::kSelfIntersecting:
      return " is self-intersecting: " + edge(defect.first) + " crosses " + edge(defect.second);
    case Kind::kZeroArea:
      return " has zero area (its vertices are collinear)";
  }
  return " is not a valid polygon";
}

Eigen::Vector2d vec(const Point2D& p) { return {p.x_m, p.y_m}; }
Point2D point(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Even-odd containment, boundary (within kSliderOutlineTolerance_m) inside.
bool contains(const Polygon& poly, double x, double y) {
  const Eigen::Vector2d p(x, y);
  const std::size_t n = poly.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d a = vec(poly[j]);
    const Eigen::Vector2d b = vec(poly[i]);
    if (distance_to_segment(p, a, b) <= kSliderOutlineTolerance_m) return true;
    if ((a.y() > y) != (b.y() > y)) {
      const double x_cross = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

// A non-vertical edge as y(x) = y_a + slope (x - x_a) on [x_lo, x_hi].
struct Edge {
  double x_lo, x_hi;
  double y_at_lo, slope;
  double y(double x) const { return y_at_lo + slope * (x - x_lo); }
};

std::vector<double> merged_sorted(std::vector<double> v, double tolerance) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double value : v) {
    if (out.empty() || value - out.back() > tolerance) out.push_back(value);
  }
  return out;
}

}  // namespace

SliderGeometry::SliderGeometry(SliderGeometryParams p) : p_(std::move(p)) {
  auto positive = [](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      fail(std::string(name) + " = " + num(value) + " must be positive and finite");
    }
  };
  positive("length_m", p_.length_m);
  positive("width_m", p_.width_m);
  positive("thickness_m", p_.thickness_m);
  positive("density_kg_per_m3", p_.density_kg_per_m3);
  auto bounded = [&](const char* name, double value) {
    if (!std::isfinite(value) || std::abs(value) > p_.thickness_m) {
      fail(std::string(name) + " = " + num(value) +
           " m is unreasonable: its magnitude must not exceed the slider thickness " +
           num(p_.thickness_m) + " m");
    }
  };
  bounded("crown_m", p_.crown_m);
  bounded("camber_m", p_.camber_m);
  bounded("twist_m", p_.twist_m);

  const double L = p_.length_m;
  const double W = p_.width_m;
  const double tol = kSliderOutlineTolerance_m;
  Eigen::Vector2d& nominal = p_.nominal_point_m;
  if (std::isnan(nominal.x()) && std::isnan(nominal.y())) nominal = Eigen::Vector2d(L, 0.5 * W);
  put_on_slider(nominal, L, W, "nominal_point_m");
  for (std::size_t k = 0; k < p_.points_of_interest_m.size(); ++k)
    put_on_slider(p_.points_of_interest_m[k], L, W, "point of interest " + std::to_string(k + 1));

  for (std::size_t l = 0; l < p_.layers.size(); ++l) {
    RecessLayer& layer = p_.layers[l];
    if (!std::isfinite(layer.depth_m) || !std::isfinite(layer.depth_slope_x) ||
        !std::isfinite(layer.depth_slope_y)) {
      fail("layer " + std::to_string(l) + ": depth_m = " + num(layer.depth_m) + ", slopes (" +
           num(layer.depth_slope_x) + ", " + num(layer.depth_slope_y) + ") must be finite");
    }
    for (std::size_t k = 0; k < layer.polygons.size(); ++k) {
      Polygon& poly = layer.polygons[k];
      for (std::size_t v = 0; v < poly.size(); ++v) {
        Point2D& q = poly[v];
        if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || q.x_m < -tol || q.x_m > L + tol ||
            q.y_m < -tol || q.y_m > W + tol) {
          fail(where(l, k) + ", vertex " + std::to_string(v) + " (" + num(q.x_m) + ", " +
               num(q.y_m) + ") m lies outside the slider rectangle [0, " + num(L) + "] x [0, " +
               num(W) + "] m");
        }
        q.x_m = std::clamp(q.x_m, 0.0, L);
        q.y_m = std::clamp(q.y_m, 0.0, W);
      }
      if (const auto defect = find_polygon_defect(poly, kSliderGeometryPolygonRules))
        fail(where(l, k) + defect_text(*defect, poly));
      // A plane's extremes over a polygon are at its vertices; a plane through a depth of 0
      // (a flush ramp, a wall from a flush pad) gives there -1e-21 m or so: round-off.
      const double round_off = depth_plane_round_off_m(
          {layer.depth_m, layer.depth_slope_x, layer.depth_slope_y}, L, W);
      for (std::size_t v = 0; v < poly.size(); ++v) {
        const double d = layer.depth_at(poly[v].x_m, poly[v].y_m);
        if (d < -round_off || d >= p_.thickness_m) {
          fail(where(l, k) + ", vertex " + std::to_string(v) + ": the depth there, " + num(d) +
               " m, must be >= 0 and less than the slider thickness " + num(p_.thickness_m) +
               " m");
        }
      }
      PolygonRef ref{static_cast<int>(l), static_cast<int>(k), L, 0.0, W, 0.0};
      for (const Point2D& q : poly) {
        ref.x_min = std::min(ref.x_min, q.x_m);
        ref.x_max = std::max(ref.x_max, q.x_m);
        ref.y_min = std::min(ref.y_min, q.y_m);
        ref.y_max = std::max(ref.y_max, q.y_m);
      }
      polygons_.push_back(ref);
    }
  }
  mass_kg_ = p_.density_kg_per_m3 * L * W * p_.thickness_m;
}

double SliderGeometry::recess_depth_m(double x_m, double y_m) const {
  double depth = 0.0;
  int last_layer = -1;
  for (const PolygonRef& ref : polygons_) {
    if (ref.layer == last_layer) continue;  // the layer is applied once
    if (!contains(polygon(ref), x_m, y_m)) continue;
    const RecessLayer& layer = p_.layers[static_cast<std::size_t>(ref.layer)];
    const double d = layer.depth_at(x_m, y_m);
    switch (layer.rule) {
      case LayerRule::kOverride: depth = d; break;
      case LayerRule::kDeeper: depth = std::max(depth, d); break;
      case LayerRule::kShallower: depth = std::min(depth, d); break;
    }
    last_layer = ref.layer;
  }
  return depth;
}

int SliderGeometry::layer_among(double x_m, double y_m, const std::vector<int>& candidates) const {
  int winner = -1;
  double depth = 0.0;
  int last_layer = -1;
  for (int idx : candidates) {
    const PolygonRef& ref = polygons_[static_cast<std::size_t>(idx)];
    if (ref.layer == last_layer || !contains(polygon(ref), x_m, y_m)) continue;
    const RecessLayer& layer = p_.layers[static_cast<std::size_t>(ref.layer)];
    const double d = layer.depth_at(x_m, y_m);
    const bool wins = layer.rule == LayerRule::kOverride ||
                      (layer.rule == LayerRule::kDeeper && d > depth) ||
                      (layer.rule == LayerRule::kShallower && d < depth);
    if (wins) {
      winner = ref.layer;
      depth = d;
    }
    last_layer = ref.layer;
  }
  return winner;
}

double SliderGeometry::profile_m(double x_m, double y_m) const {
  const double u = x_m / p_.length_m;
  const double v = y_m / p_.width_m;
  return 4.0 * p_.crown_m * (u - u * u) + 4.0 * p_.camber_m * (v - v * v) +
         4.0 * p_.twist_m * (u - 0.5) * (v - 0.5);
}

double SliderGeometry::geometric_gap_m(double x_m, double y_m) const {
  return recess_depth_m(x_m, y_m) - profile_m(x_m, y_m);
}

void SliderGeometry::pieces(double x0, double x1, double y0, double y1,
                            std::vector<int>& candidates, std::vector<Piece>& out) const {
  const double tol = kSliderOutlineTolerance_m;
  out.clear();
  candidates.clear();
  for (int idx = 0; idx < static_cast<int>(polygons_.size()); ++idx) {
    const PolygonRef& r = polygons_[static_cast<std::size_t>(idx)];
    if (r.x_max >= x0 - tol && r.x_min <= x1 + tol && r.y_max >= y0 - tol && r.y_min <= y1 + tol) {
      candidates.push_back(idx);
    }
  }
  if (candidates.empty()) {
    out.push_back({x0, x1, y0, y1, y0, y1, -1});
    return;
  }

  // Lines that may bound a piece inside the box, and the slab breakpoints.
  std::vector<Edge> edges;
  std::vector<double> breaks{x0, x1};
  auto add_break = [&](double x) {
    if (x > x0 && x < x1) breaks.push_back(x);
  };
  auto add_line = [&](const Point2D& left, const Point2D& right) {
    Edge e{left.x_m, right.x_m, left.y_m, (right.y_m - left.y_m) / (right.x_m - left.x_m)};
    for (double yc : {y0, y1}) {  // crossings of the box's bottom and top
      if ((left.y_m - yc) * (right.y_m - yc) < 0.0) add_break(left.x_m + (yc - left.y_m) / e.slope);
    }
    edges.push_back(e);
  };
  for (int idx : candidates) {
    const Polygon& poly = polygon(polygons_[static_cast<std::size_t>(idx)]);
    const std::size_t n = poly.size();
    for (std::size_t v = 0; v < n; ++v) {
      const Point2D& a = poly[v];
      const Point2D& b = poly[(v + 1) % n];
      const double ex_lo = std::min(a.x_m, b.x_m), ex_hi = std::max(a.x_m, b.x_m);
      const double ey_lo = std::min(a.y_m, b.y_m), ey_hi = std::max(a.y_m, b.y_m);
      if (ex_hi < x0 || ex_lo > x1 || ey_hi < y0 || ey_lo > y1) continue;
      add_break(a.x_m);
      add_break(b.x_m);
      if (a.x_m == b.x_m) continue;  // vertical: only its breakpoint matters
      add_line(a.x_m < b.x_m ? a : b, a.x_m < b.x_m ? b : a);
    }
  }
  // Where a kDeeper or kShallower layer's plane equals another plane that may lie under it
  // (an earlier candidate layer's, or depth 0), the depth has a kink.
  std::vector<int> layers{-1};
  for (int idx : candidates) {
    const int layer = polygons_[static_cast<std::size_t>(idx)].layer;
    if (layer != layers.back()) layers.push_back(layer);
  }
  for (std::size_t a = 1; a < layers.size(); ++a) {
    const RecessLayer& la = p_.layers[static_cast<std::size_t>(layers[a])];
    if (la.rule == LayerRule::kOverride) continue;
    for (std::size_t b = 0; b < a; ++b) {
      // (plane a - plane b)(x, y) = c + gx x + gy y = 0
      const RecessLayer* lb = layers[b] < 0 ? nullptr : &p_.layers[static_cast<std::size_t>(layers[b])];
      const double c = la.depth_m - (lb ? lb->depth_m : 0.0);
      const double gx = la.depth_slope_x - (lb ? lb->depth_slope_x : 0.0);
      const double gy = la.depth_slope_y - (lb ? lb->depth_slope_y : 0.0);
      if (std::abs(gy) * (y1 - y0) > std::abs(gx) * (x1 - x0)) {  // y(x) is well-conditioned
        const auto y_at = [&](double x) { return -(c + gx * x) / gy; };
        add_line({x0, y_at(x0)}, {x1, y_at(x1)});
      } else if (gx != 0.0) {  // steep (or vertical): from its crossings of the box's bottom, top
        const double xa = -(c + gy * y0) / gx, xb = -(c + gy * y1) / gx;
        add_break(xa);
        add_break(xb);
        if (xa != xb) add_line(xa < xb ? Point2D{xa, y0} : Point2D{xb, y1},
                               xa < xb ? Point2D{xb, y1} : Point2D{xa, y0});
      }
    }
  }
  if (breaks.size() == 2 && edges.empty()) {
    out.push_back({x0, x1, y0, y1, y0, y1, layer_among(0.5 * (x0 + x1), 0.5 * (y0 + y1), candidates)});
    return;
  }
  for (std::size_t a = 0; a < edges.size(); ++a) {
    for (std::size_t b = a + 1; b < edges.size(); ++b) {
      const Edge& ea = edges[a];
      const Edge& eb = edges[b];
      const double lo = std::max(ea.x_lo, eb.x_lo);
      const double hi = std::min(ea.x_hi, eb.x_hi);
      if (!(hi > lo)) continue;
      const double d_lo = ea.y(lo) - eb.y(lo);
      const double d_hi = ea.y(hi) - eb.y(hi);
      if (!(d_lo * d_hi < 0.0)) continue;
      const double x = lo + (hi - lo) * d_lo / (d_lo - d_hi);
      const double y = ea.y(x);
      if (y >= y0 && y <= y1) add_break(x);
    }
  }
  std::sort(breaks.begin(), breaks.end());

  struct Line {
    double at_xm, at_xa, at_xb;
  };
  std::vector<Line> lines;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const double xa = breaks[s];
    const double xb = breaks[s + 1];
    if (!(xb > xa)) continue;
    const double xm = 0.5 * (xa + xb);
    lines.assign({{y0, y0, y0}, {y1, y1, y1}});
    for (const Edge& e : edges) {
      if (e.x_lo <= xa && e.x_hi >= xb) {
        // Inside a slab a line is either within [y0, y1] throughout or clamped throughout.
        lines.push_back({std::clamp(e.y(xm), y0, y1), std::clamp(e.y(xa), y0, y1),
                         std::clamp(e.y(xb), y0, y1)});
      }
    }
    std::sort(lines.begin(), lines.end(),
              [](const Line& p, const Line& q) { return p.at_xm < q.at_xm; });
    for (std::size_t r = 0; r + 1 < lines.size(); ++r) {
      const Line& lo = lines[r];
      const Line& hi = lines[r + 1];
      if (!(hi.at_xm > lo.at_xm)) continue;
      out.push_back({xa, xb, lo.at_xa, hi.at_xa, lo.at_xb, hi.at_xb,
                     layer_among(xm, 0.5 * (lo.at_xm + hi.at_xm), candidates)});
    }
  }
}

std::vector<double> SliderGeometry::cell_depths_m(const TensorGrid& grid) const {
  auto check = [](const Grid1D& g, double extent, const char* axis) {
    if (g.cells() < 1 || g.faces.size() != static_cast<std::size_t>(g.cells()) + 1 ||
        g.faces.front() != 0.0 ||
        std::abs(g.faces.back() - extent) > kGridExtentRelativeTolerance * extent) {
      throw std::invalid_argument(
          std::string("SliderGeometry::cell_depths_m: the grid's ") + axis +
          " faces must span [0, " + num(extent) + "] m, got [" +
          (g.faces.empty() ? "" : num(g.faces.front()) + ", " + num(g.faces.back())) + "]");
    }
  };
  check(grid.x, p_.length_m, "x");
  check(grid.y, p_.width_m, "y");
  std::vector<double> depth(static_cast<std::size_t>(grid.cells()));
  std::vector<int> candidates;
  std::vector<Piece> cut;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const double x0 = grid.x.faces[i], x1 = grid.x.faces[i + 1];
      const double y0 = grid.y.faces[j], y1 = grid.y.faces[j + 1];
      pieces(x0, x1, y0, y1, candidates, cut);
      // A piece's integral: its height times the plane at mid-height is quadratic in x, so
      // Simpson's rule over the slab is exact.
      double integral = 0.0;
      for (const Piece& q : cut) {
        const auto column = [&](double x, double lo, double hi) {
          return (hi - lo) * plane_depth(q.layer, x, 0.5 * (lo + hi));
        };
        const double xm = 0.5 * (q.xa + q.xb);
        integral += (q.xb - q.xa) / 6.0 *
                    (column(q.xa, q.ya_lo, q.ya_hi) +
                     4.0 * column(xm, 0.5 * (q.ya_lo + q.yb_lo), 0.5 * (q.ya_hi + q.yb_hi)) +
                     column(q.xb, q.yb_lo, q.yb_hi));
      }
      depth[grid.index(i, j)] = integral / ((x1 - x0) * (y1 - y0));
    }
  }
  return depth;
}

double SliderGeometry::min_geometric_gap_m(double x0, double x1, double y0, double y1) const {
  std::vector<int> candidates;
  std::vector<Piece> cut;
  pieces(x0, x1, y0, y1, candidates, cut);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Piece& q : cut) {
    for (const auto& [x, y] : {std::pair{q.xa, q.ya_lo}, std::pair{q.xa, q.ya_hi},
                               std::pair{q.xb, q.yb_lo}, std::pair{q.xb, q.yb_hi}}) {
      lowest = std::min(lowest, plane_depth(q.layer, x, y) - profile_m(x, y));
    }
  }
  return lowest;
}

std::vector<double> SliderGeometry::feature_x_m() const {
  std::vector<double> xs;
  for (const PolygonRef& r : polygons_) {
    for (const Point2D& q : polygon(r)) xs.push_back(q.x_m);
  }
  return merged_sorted(std::move(xs), kSliderOutlineTolerance_m);
}

std::vector<double> SliderGeometry::feature_y_m() const {
  std::vector<double> ys;
  for (const PolygonRef& r : polygons_) {
    for (const Point2D& q : polygon(r)) ys.push_back(q.y_m);
  }
  return merged_sorted(std::move(ys), kSliderOutlineTolerance_m);
}

RecessLayer taper_layer(double slider_length_m, double slider_width_m, double length_m,
                     double angle_rad) {
  if (!(length_m > 0.0 && length_m <= slider_length_m)) {
    fail("the taper length " + num(length_m) + " m must be in (0, " + num(slider_length_m) +
         "] m, the slider length");
  }
  if (!(angle_rad > 0.0 && angle_rad < 0.5 * M_PI)) {
    fail("the taper angle " + num(angle_rad) + " rad must be in (0, pi/2)");
  }
  RecessLayer layer;
  layer.rule = LayerRule::kDeeper;
  layer.depth_m = length_m * angle_rad;  // small-angle form (tan ht ~ ht): recess xt ht at x = 0
  layer.depth_slope_x = -angle_rad;
  layer.polygons = {{{0.0, 0.0}, {length_m, 0.0}, {length_m, slider_width_m}, {0.0, slider_width_m}}};
  return layer;
}

namespace {

// The polygon without vertices repeating the one before (within kSliderOutlineTolerance_m), the
// last compared with the first.
Polygon without_repeats(const Polygon& poly) {
  Polygon merged;
  for (const Point2D& q : poly) {
    if (merged.empty() || (vec(q) - vec(merged.back())).norm() > kSliderOutlineTolerance_m)
      merged.push_back(q);
  }
  while (merged.size() > 1 &&
         (vec(merged.front()) - vec(merged.back())).norm() <= kSliderOutlineTolerance_m) {
    merged.pop_back();
  }
  return merged;
}

// Keeps the part of a polygon where a + b x + c y >= 0 (Sutherland-Hodgman, one plane).
Polygon clip(const Polygon& poly, double a, double b, double c) {
  Polygon out;
  const auto f = [&](const Point2D& q) { return a + b * q.x_m + c * q.y_m; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2D& p0 = poly[i];
    const Point2D& p1 = poly[(i + 1) % poly.size()];
    const double f0 = f(p0), f1 = f(p1);
    if (f0 >= 0.0) out.push_back(p0);
    if ((f0 >= 0.0) != (f1 >= 0.0))
      out.push_back(point(vec(p0) + (vec(p1) - vec(p0)) * (f0 / (f0 - f1))));
  }
  return without_repeats(out);
}

// A corner sharper than this (1 + cos of the angle between the edges' normals) ends the walls
// square to their edges instead of on the bisector: 60 degrees.
constexpr double kMiterLimit = 0.5;

}  // namespace

std::vector<RecessLayer> wall_layers(const Polygon& polygon, double step_depth_m,
                                  const std::vector<const WallShape*>& walls,
                                  double slider_length_m, double slider_width_m) {
  const std::size_t n = polygon.size();
  if (walls.size() != n) {
    fail("wall_layers: " + std::to_string(walls.size()) + " walls for a polygon of " +
         std::to_string(n) + " edges");
  }
  const double orientation_sign = signed_area_m2(polygon) > 0.0 ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> normal(n);  // outward unit normal of edge e
  for (std::size_t e = 0; e < n; ++e) {
    const Eigen::Vector2d t = (vec(polygon[(e + 1) % n]) - vec(polygon[e])).normalized();
    normal[e] = orientation_sign * Eigen::Vector2d(t.y(), -t.x());
  }
  // Direction along which the offset lines of edge e end at vertex v (distance s -> s * dir).
  const auto end_direction = [&](std::size_t e, std::size_t other) {
    const double c = 1.0 + normal[e].dot(normal[other]);
    return c < kMiterLimit ? normal[e] : Eigen::Vector2d((normal[e] + normal[other]) / c);
  };
  std::vector<RecessLayer> out;
  for (std::size_t e = 0; e < n; ++e) {
    const WallShape* wall = walls[e];
    if (wall == nullptr) continue;
    const std::vector<double>& s_in = wall->distances_m;
    const std::vector<double>& r_in = wall->depths_m;
    if (s_in.size() < 2 || s_in.size() != r_in.size()) {
      fail("wall_layers: a wall profile needs at least two points, as many distances as depths");
    }
    // The profile from the edge, clamped to >= the step's depth (crossings inserted).
    std::vector<double> s{0.0}, r{std::max(r_in[0], step_depth_m)};
    const auto add = [&](double sv, double rv) {
      s.push_back(sv);
      r.push_back(rv);
    };
    double s_last = 0.0, r_last = r_in[0];
    for (std::size_t k = 0; k < s_in.size(); ++k) {
      if (!(s_in[k] >= 0.0) || (k > 0 && !(s_in[k] > s_in[k - 1]))) {
        fail("wall_layers: wall distances must be >= 0 and increasing");
      }
      if ((r_last - step_depth_m) * (r_in[k] - step_depth_m) < 0.0) {
        const double f = (step_depth_m - r_last) / (r_in[k] - r_last);
        add(s_last + f * (s_in[k] - s_last), step_depth_m);
      }
      if (s_in[k] > s.back()) add(s_in[k], std::max(r_in[k], step_depth_m));
      s_last = s_in[k];
      r_last = r_in[k];
    }
    const Eigen::Vector2d a = vec(polygon[e]);
    const Eigen::Vector2d b = vec(polygon[(e + 1) % n]);
    const Eigen::Vector2d da = end_direction(e, (e + n - 1) % n);
    const Eigen::Vector2d db = end_direction(e, (e + 1) % n);
    const Eigen::Vector2d& nn = normal[e];
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      const Polygon quad{point(a + s[k] * da), point(b + s[k] * db), point(b + s[k + 1] * db),
                         point(a + s[k + 1] * da)};
      // The strip folds over when its ends cross: the wall is wider than the corners allow.
      if (segments_cross(quad[1], quad[2], quad[3], quad[0]) ||
          (b - a).dot(vec(quad[1]) - vec(quad[0])) <= 0.0 ||
          (b - a).dot(vec(quad[2]) - vec(quad[3])) <= 0.0) {
        fail("the wall outside the edge from vertex " + std::to_string(e + 1) + " to " +
             std::to_string((e + 1) % n + 1) + " (counted from 1) reaches " + num(s[k + 1]) +
             " m from it, more than the corners of that edge allow");
      }
      Polygon piece = clip(quad, 0.0, 1.0, 0.0);
      piece = clip(piece, slider_length_m, -1.0, 0.0);
      piece = clip(piece, 0.0, 0.0, 1.0);
      piece = clip(piece, slider_width_m, 0.0, -1.0);
      // Onto the slider as the SliderGeometry constructor puts its vertices (the clipping
      // leaves them there but for its round-off), which may bring two within the tolerance.
      for (Point2D& q : piece) {
        q.x_m = std::clamp(q.x_m, 0.0, slider_length_m);
        q.y_m = std::clamp(q.y_m, 0.0, slider_width_m);
      }
      piece = without_repeats(piece);
      if (piece.size() < 3 || std::abs(signed_area_m2(piece)) <= kSliderOutlineTolerance_m * kSliderOutlineTolerance_m) continue;
      RecessLayer layer;
      layer.rule = LayerRule::kShallower;
      // depth = r_k + k (n . (p - a) - s_k), k the profile's slope
      const double slope = (r[k + 1] - r[k]) / (s[k + 1] - s[k]);
      layer.depth_m = r[k] + slope * (-nn.dot(a) - s[k]);
      layer.depth_slope_x = slope * nn.x();
      layer.depth_slope_y = slope * nn.y();
      // Over the piece the plane lies within [r_k, r_k+1], >= the step's depth >= 0; the
      // plane's form about the origin can put a vertex a round-off below (-8e-22 m where a
      // profile starts at depth 0 on an oblique edge), which the vertex check refuses: raise
      // it by that round-off.
      const double lowest_allowed = std::min(r[k], r[k + 1]);
      for (int attempt = 0; attempt < 8; ++attempt) {
        double lowest = std::numeric_limits<double>::infinity();
        for (const Point2D& q : piece) lowest = std::min(lowest, layer.depth_at(q.x_m, q.y_m));
        if (!(lowest < lowest_allowed)) break;
        layer.depth_m =
            std::max(layer.depth_m + (lowest_allowed - lowest),
                     std::nextafter(layer.depth_m, std::numeric_limits<double>::infinity()));
      }
      layer.polygons = {std::move(piece)};
      out.push_back(std::move(layer));
    }
  }
  return out;
}

TensorGrid make_abs_grid(const SliderGeometry& geometry, int nx, int ny,
                         const AbsGridOptions& options) {
  const double L = geometry.params().length_m;
  const double W = geometry.params().width_m;
  auto interior = [](std::vector<double> features, double extent) {
    std::vector<double> out;
    for (double s : features) {
      if (s > kSliderOutlineTolerance_m && s < extent - kSliderOutlineTolerance_m) out.push_back(s);
    }
    return out;
  };
  ClusteringOptions x = options.x;
  ClusteringOptions y = options.y;
  for (double s : interior(geometry.feature_x_m(), L)) x.features.push_back(s);
  for (double s : interior(geometry.feature_y_m(), W)) y.features.push_back(s);
  TensorGrid grid;
  grid.x = make_clustered_grid(L, nx, x);
  grid.y = make_clustered_grid(W, ny, y);
  return grid;
}

}  // namespace opshock
