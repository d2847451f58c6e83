#include "core/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace opshock {
namespace {

// Twice the signed area of triangle (a, b, c): > 0 when c is left of a -> b.
double orientation(const Point2D& a, const Point2D& b, const Point2D& c) {
  return (b.x_m - a.x_m) * (c.y_m - a.y_m) - (b.y_m - a.y_m) * (c.x_m - a.x_m);
}

int sign(double value) { return (value > 0.0) - (value < 0.0); }

// c is collinear with a -> b: is it inside the bounding box of the segment?
bool on_segment(const Point2D& a, const Point2D& b, const Point2D& c) {
  return std::min(a.x_m, b.x_m) <= c.x_m && c.x_m <= std::max(a.x_m, b.x_m) &&
         std::min(a.y_m, b.y_m) <= c.y_m && c.y_m <= std::max(a.y_m, b.y_m);
}

// a and b are one vertex under `rules`.
bool same_vertex(const Point2D& a, const Point2D& b, const PolygonRules& rules) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  return a == b || std::sqrt(dx * dx + dy * dy) <= rules.vertex_tolerance_m;
}

}  // namespace

double signed_area_m2(const Polygon& polygon) {
  const std::size_t n = polygon.size();
  double twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2D& p = polygon[i];
    const Point2D& q = polygon[(i + 1) % n];
    twice_area += p.x_m * q.y_m - q.x_m * p.y_m;
  }
  return 0.5 * twice_area;
}

bool segments_intersect(const Point2D& a, const Point2D& b, const Point2D& c, const Point2D& d) {
  const int o1 = sign(orientation(a, b, c));
  const int o2 = sign(orientation(a, b, d));
  const int o3 = sign(orientation(c, d, a));
  const int o4 = sign(orientation(c, d, b));
  if (o1 != o2 && o3 != o4) return true;  // the segments straddle each other's lines
  // Collinear cases: an end point of one segment lying on the other.
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

bool segments_cross(const Point2D& a, const Point2D& b, const Point2D& c, const Point2D& d) {
  return sign(orientation(a, b, c)) * sign(orientation(a, b, d)) < 0 &&
         sign(orientation(c, d, a)) * sign(orientation(c, d, b)) < 0;
}

std::optional<PolygonDefect> find_polygon_defect(const Polygon& polygon,
                                                 const PolygonRules& rules) {
  using Kind = PolygonDefect::Kind;
  const std::size_t n = polygon.size();
  if (n < 3) return PolygonDefect{Kind::kTooFewVertices, n, 0};
  for (std::size_t i = 0; i < n; ++i) {
    if (same_vertex(polygon[i], polygon[(i + 1) % n], rules))
      return PolygonDefect{Kind::kRepeatedVertex, i, (i + 1) % n};
  }
  const bool touching_refused = rules.edge_touching == EdgeTouching::kRefused;
  // Adjacent edges share a vertex; they are defective only when the second folds back along
  // the first (collinear, opposite directions), which is touching.
  for (std::size_t i = 0; touching_refused && i < n; ++i) {
    const Point2D& p = polygon[i];
    const Point2D& q = polygon[(i + 1) % n];
    const Point2D& r = polygon[(i + 2) % n];
    const double dot = (q.x_m - p.x_m) * (r.x_m - q.x_m) + (q.y_m - p.y_m) * (r.y_m - q.y_m);
    if (orientation(p, q, r) == 0.0 && dot < 0.0) {
      return PolygonDefect{Kind::kSelfIntersecting, i, (i + 1) % n};
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      const Point2D &a = polygon[i], &b = polygon[(i + 1) % n];
      const Point2D &c = polygon[j], &d = polygon[(j + 1) % n];
      if (touching_refused ? segments_intersect(a, b, c, d) : segments_cross(a, b, c, d)) {
        return PolygonDefect{Kind::kSelfIntersecting, i, j};
      }
    }
  }
  const double zero_area_m2 = rules.vertex_tolerance_m * rules.vertex_tolerance_m;
  if (std::abs(signed_area_m2(polygon)) <= zero_area_m2) return PolygonDefect{Kind::kZeroArea, 0, 0};
  return std::nullopt;
}

}  // namespace opshock
