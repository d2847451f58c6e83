#pragma once
// Plane polygons of the slider frame (x along the length, y across the width, metres) and the
// one check of their validity, which the configuration, the rail reader and the slider
// geometry share: enough vertices, no repeated vertex, no self-intersection, non-zero area.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace opshock {

struct Point2D {
  double x_m = 0.0;
  double y_m = 0.0;
};
inline bool operator==(const Point2D& a, const Point2D& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m;
}
inline bool operator!=(const Point2D& a, const Point2D& b) { return !(a == b); }

// Vertices in order; the closing edge runs from the last vertex back to the first (the first
// vertex is not repeated).
using Polygon = std::vector<Point2D>;

// Largest distance a polygon vertex may lie outside the slider rectangle (round-off), and the
// distance within which two vertices on the slider are one.
inline constexpr double kSliderOutlineTolerance_m = 1e-12;

// Shoelace area, positive when the vertices run counter-clockwise (m^2).
double signed_area_m2(const Polygon& polygon);

// True when the closed segments [a, b] and [c, d] share at least one point (touching and
// collinear overlap count). Exact orientation tests in double precision.
bool segments_intersect(const Point2D& a, const Point2D& b, const Point2D& c, const Point2D& d);

// True when the segments [a, b] and [c, d] cross at a point interior to both (touching and
// collinear overlap do not count). Exact orientation tests in double precision.
bool segments_cross(const Point2D& a, const Point2D& b, const Point2D& c, const Point2D& d);

// Whether edges of a polygon may touch or overlap without crossing: a keyhole polygon's
// bridge edges (a region with a hole), adjacent edges folding back along each other.
enum class EdgeTouching { kRefused, kAllowed };

// What find_polygon_defect accepts.
struct PolygonRules {
  // Consecutive vertices at most this far apart (m) repeat each other, and an area of at most
  // its square is zero; 0: exactly equal vertices, exactly zero area.
  double vertex_tolerance_m = 0.0;
  EdgeTouching edge_touching = EdgeTouching::kRefused;
};

// The slider geometry's rules (models/slider_geometry.hpp): vertices within the outline
// tolerance are one, and touching edges describe regions with holes. The input formats
// refuse touching edges and exactly repeated vertices (the default rules) before their
// polygons reach the geometry.
inline constexpr PolygonRules kSliderGeometryPolygonRules{kSliderOutlineTolerance_m,
                                                          EdgeTouching::kAllowed};

// What makes a polygon unusable as a surface region, with 0-based vertex/edge indices; edge i
// runs from vertex i to vertex (i + 1) mod n.
struct PolygonDefect {
  enum class Kind {
    kTooFewVertices,   // fewer than 3 vertices
    kRepeatedVertex,   // vertex `first` equals the next vertex `second` (to the tolerance)
    kSelfIntersecting, // edges `first` and `second` meet (non-adjacent, or adjacent folding
                       // back; with EdgeTouching::kAllowed only edges that cross)
    kZeroArea,         // all vertices on one line (an area within the tolerance's square)
  };
  Kind kind;
  std::size_t first = 0;
  std::size_t second = 0;
};

// The first defect found under `rules` (too few vertices, then a repeated vertex, then
// intersecting edges, then zero area), or nullopt. O(n^2) in the vertex count.
std::optional<PolygonDefect> find_polygon_defect(const Polygon& polygon,
                                                 const PolygonRules& rules = {});

}  // namespace opshock
