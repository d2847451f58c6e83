#pragma once
// The slider as a rigid box and its air-bearing surface (ABS): recess layers, crown, camber
// and twist (DESIGN.md 1, 2.1, 2.2), and the tensor grid clustered and snapped to its recess
// edges. Slider frame, metres: x from the leading edge (0) to the trailing edge (L), y across
// the width (0 .. W).

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "core/polygon.hpp"
#include "core/tensor_grid.hpp"

namespace opshock {

// How a layer's depth combines with the depth the layers before it give, where it covers.
enum class LayerRule {
  kOverride,   // its depth replaces it (a step or a ramp)
  kDeeper,     // the deeper of the two (a leading-edge taper)
  kShallower,  // the shallower of the two (a sloped wall)
};

// One recess level: the region covered by its polygons (core/polygon.hpp, slider frame) lies
//   depth(x, y) = depth_m + depth_slope_x x + depth_slope_y y
// below the ABS's reference (top) surface, away from the disk, combined with the layers
// before it by `rule`. A step has no slope (depth_m is its depth); a ramp's depth_m is its
// plane's depth at the slider-frame origin.
struct RecessLayer {
  double depth_m = 0.0;
  std::vector<Polygon> polygons;
  double depth_slope_x = 0.0;  // m per m
  double depth_slope_y = 0.0;
  LayerRule rule = LayerRule::kOverride;
  double depth_at(double x_m, double y_m) const {
    return depth_m + depth_slope_x * x_m + depth_slope_y * y_m;
  }
};

struct SliderGeometryParams {
  double length_m = 0.0;
  double width_m = 0.0;
  double thickness_m = 0.0;
  double density_kg_per_m3 = 0.0;
  double crown_m = 0.0;   // > 0: the ABS is convex along x (centre toward the disk)
  double camber_m = 0.0;  // > 0: convex along y
  double twist_m = 0.0;   // > 0: corners (0, 0) and (L, W) toward the disk
  // Where the nominal fly height is measured. NaN (the default) means the trailing-edge
  // centre (L, W/2); SliderGeometry stores the resolved point.
  Eigen::Vector2d nominal_point_m =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<RecessLayer> layers;  // applied in order; a later layer overrides where they overlap
  // Points whose gaps are reported besides the nominal point's (on the slider).
  std::vector<Eigen::Vector2d> points_of_interest_m;
};

// Polygon validity and containment, to the vertex tolerance kSliderOutlineTolerance_m
// (core/polygon.hpp):
// - every vertex lies in [0, L] x [0, W] up to the tolerance (and is then clamped into it);
// - find_polygon_defect under kSliderGeometryPolygonRules finds nothing: no vertex repeats the
//   previous one, no two edges cross at a point interior to both, the area is not zero.
//   Touching and collinear overlap are accepted, so a keyhole polygon can describe a region
//   with a hole; containment uses the even-odd rule.
// A point within the tolerance of a polygon's boundary is inside it.

class SliderGeometry {
 public:
  // Validates (throws std::invalid_argument naming the layer, polygon and vertex at fault):
  // positive finite dimensions and density; |crown|, |camber|, |twist| <= thickness; each
  // layer's depth finite, >= 0 and < thickness at every vertex of its polygons (so over
  // them); polygons as above; nominal point on the slider.
  explicit SliderGeometry(SliderGeometryParams p);

  // Rigid box about its centre: pitch about the y axis m (L^2 + t^2) / 12, roll about the x
  // axis m (W^2 + t^2) / 12.
  double mass_kg() const { return mass_kg_; }
  double pitch_inertia_kg_m2() const {
    return mass_kg_ * (sq(p_.length_m) + sq(p_.thickness_m)) / 12.0;
  }
  double roll_inertia_kg_m2() const {
    return mass_kg_ * (sq(p_.width_m) + sq(p_.thickness_m)) / 12.0;
  }
  Eigen::Vector2d center_m() const { return {0.5 * p_.length_m, 0.5 * p_.width_m}; }
  Eigen::Vector2d nominal_point_m() const { return p_.nominal_point_m; }

  // Recess depth at a point: 0, then each layer one of whose polygons contains it (boundary
  // inclusive) applied in order by its rule.
  double recess_depth_m(double x_m, double y_m) const;

  // Height of the ABS toward the disk above the reference plane:
  // 4R (x/L - (x/L)^2) + 4C (y/W - (y/W)^2) + 4T (x/L - 1/2)(y/W - 1/2).
  double profile_m(double x_m, double y_m) const;

  // recess_depth - profile: the gap where the reference plane touches the disk at zero
  // attitude.
  double geometric_gap_m(double x_m, double y_m) const;

  // Per-cell area average of the recess depth, indexed by grid.index(i, j); the grid must
  // span [0, L] x [0, W] (to 1e-12 relative). Exact up to round-off (relative error ~1e-14,
  // the layer rules included): the cell is cut into pieces on each of which the depth is one
  // layer's plane (pieces(), below), and each piece is integrated exactly.
  std::vector<double> cell_depths_m(const TensorGrid& grid) const;

  // The lowest geometric gap (recess depth - profile) over the box [x0, x1] x [y0, y1]:
  // exact for the depth (the minimum of a plane over a piece is at one of its corners), the
  // profile evaluated at those corners (it changes by ~1e-12 m over a contact cell).
  double min_geometric_gap_m(double x0_m, double x1_m, double y0_m, double y1_m) const;

  // Coordinates for grid snapping and clustering: every polygon vertex's x (resp. y), sorted,
  // duplicates (within the vertex tolerance) merged. They include the coordinate of every
  // axis-aligned edge.
  std::vector<double> feature_x_m() const;
  std::vector<double> feature_y_m() const;

  const SliderGeometryParams& params() const { return p_; }

 private:
  struct PolygonRef {
    int layer;
    int polygon;
    double x_min, x_max, y_min, y_max;  // bounding box
  };
  // A piece of a box on which the depth is one plane: between x = xa and xb, from the line
  // through (xa, ya_lo), (xb, yb_lo) to the line through (xa, ya_hi), (xb, yb_hi).
  struct Piece {
    double xa, xb, ya_lo, ya_hi, yb_lo, yb_hi;
    int layer;  // whose plane; -1: depth 0
  };
  static double sq(double v) { return v * v; }
  // The layer whose plane gives the depth at a point among polygons_[candidates] (indices
  // increasing = layer order), -1 for depth 0.
  int layer_among(double x_m, double y_m, const std::vector<int>& candidates) const;
  double plane_depth(int layer, double x_m, double y_m) const {
    return layer < 0 ? 0.0 : p_.layers[static_cast<std::size_t>(layer)].depth_at(x_m, y_m);
  }
  // The box cut into pieces: vertical slabs at every vertex, edge crossing and crossing of
  // the box's top and bottom, of the polygon edges near it and, for a kDeeper or kShallower
  // layer, of the lines where its plane equals another's; in a slab these lines are ordered
  // and the depth between consecutive ones is one plane.
  void pieces(double x0, double x1, double y0, double y1, std::vector<int>& candidates,
              std::vector<Piece>& out) const;
  const Polygon& polygon(const PolygonRef& ref) const {
    return p_.layers[ref.layer].polygons[ref.polygon];
  }

  SliderGeometryParams p_;
  double mass_kg_ = 0.0;
  std::vector<PolygonRef> polygons_;  // every polygon, in layer order
};

// The leading-edge taper as a layer: recess length_m * angle_rad at x = 0 falling linearly to
// 0 at x = length_m, across the whole width, kept where deeper than the layers before it.
// Throws std::invalid_argument for a length outside (0, slider_length_m] or an angle outside
// (0, pi/2).
RecessLayer taper_layer(double slider_length_m, double slider_width_m, double length_m,
                     double angle_rad);

// A sloped wall's profile: at distance distances_m[i] outward from the edge (increasing, the
// first >= 0) the recess is depths_m[i], linear in between; from the edge to the first
// distance it is depths_m[0].
struct WallShape {
  std::vector<double> distances_m;
  std::vector<double> depths_m;
};

// The walls outside the edges of a step polygon of depth step_depth_m, as layers kept where
// shallower than what the layers before them give (so a wall only fills a deeper neighbour,
// never lifts the surface above it). walls[e] is the wall of the edge from vertex e to e + 1,
// nullptr for a vertical one. Each wall segment is the strip between the lines at its two
// distances from the edge, ended at each vertex on the bisector of the corner (so the walls
// of neighbouring edges meet without gap or overlap), or square to the edge where the corner
// is sharper than 60 degrees; its depth is the profile clamped to >= step_depth_m, and it is
// clipped to the slider [0, L] x [0, W]. Throws std::invalid_argument naming the edge where
// a wall is wider than its corners allow (its strip would fold over).
std::vector<RecessLayer> wall_layers(const Polygon& polygon, double step_depth_m,
                                  const std::vector<const WallShape*>& walls,
                                  double slider_length_m, double slider_width_m);

// Options of make_abs_grid. The geometry's interior feature coordinates (feature_x_m /
// feature_y_m without the slider's own edges 0, L, W) are added to x.features / y.features.
// Defaults: features at amplitude 3 in both directions (finest cells near a step ~1/4 of the
// mean), the trailing edge x = L at amplitude 7 (its cells about half those at a step, the
// smallest of the grid).
struct AbsGridOptions {
  ClusteringOptions x = default_x();
  ClusteringOptions y;

  static ClusteringOptions default_x() {
    ClusteringOptions o;
    o.end_amplitude = 7.0;
    return o;
  }
};

// nx x ny cells over the slider, clustered at recess edges and the trailing edge, faces
// snapped onto the edges where make_clustered_grid can.
TensorGrid make_abs_grid(const SliderGeometry& geometry, int nx, int ny,
                         const AbsGridOptions& options = {});

}  // namespace opshock
