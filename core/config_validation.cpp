#include "core/config_validation.hpp"

#include "core/config_schema.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <system_error>

namespace opshock {
namespace {

std::string point_text(const Point2D& p) {
  return "(" + format_shortest(p.x_m) + ", " + format_shortest(p.y_m) + ")";
}

bool inside_slider(const Point2D& p, double length_m, double width_m) {
  const double tol = kSliderOutlineTolerance_m;
  return p.x_m >= -tol && p.x_m <= length_m + tol && p.y_m >= -tol && p.y_m <= width_m + tol;
}

std::string slider_rectangle_text(double length_m, double width_m) {
  return "[0, " + format_shortest(length_m) + "] x [0, " + format_shortest(width_m) + "] m";
}

}  // namespace

namespace {

// A subnormal value (nonzero, below the smallest normal double, 2.2e-308) of a real key: no
// physical scale is that small, and products and quotients of it underflow or overflow (a
// residual that is not finite), as the rail reader refuses them too. "" when `v` is normal or 0.
std::string subnormal_problem(const std::string& head, double v) {
  if (v == 0.0 || std::fpclassify(v) != FP_SUBNORMAL) return {};
  return head + format_shortest(v) + " is a subnormal number (nonzero but below " +
         format_shortest(std::numeric_limits<double>::min()) +
         "), far below any physical scale of the key";
}

}  // namespace

std::string find_value_problem(const KeySpec& spec, const ConfigValue& value,
                               const std::string& source) {
  const std::string head = source + ": " + spec.name() + " = ";
  switch (spec.type) {
    case ValueType::kReal: {
      const double v = std::get<double>(value);
      if (!spec.range.contains(v)) {
        return head + format_shortest(v) + " is out of range; allowed: " + spec.allowed();
      }
      return subnormal_problem(head, v);
    }
    case ValueType::kInteger: {
      const auto v = std::get<std::int64_t>(value);
      if (!spec.range.contains(static_cast<double>(v))) {
        return head + std::to_string(v) + " is out of range; allowed: " + spec.allowed();
      }
      return {};
    }
    case ValueType::kChoice: {
      const auto& word = std::get<std::string>(value);
      for (const std::string& choice : spec.choices) {
        if (choice == word) return {};
      }
      return head + "\"" + word + "\" is not allowed; allowed: " + spec.allowed();
    }
    case ValueType::kPoint: {
      const auto& p = std::get<Point2D>(value);
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
        return head + point_text(p) + " is not allowed; allowed: " + spec.allowed();
      }
      return {};
    }
    case ValueType::kPoints: {
      for (const Point2D& p : std::get<std::vector<Point2D>>(value)) {
        if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
          return head + "[... " + point_text(p) + " ...] is not allowed; allowed: " +
                 spec.allowed();
        }
      }
      return {};
    }
    case ValueType::kBoolean:
    case ValueType::kPath:
    case ValueType::kLayers:  // checked with the slider's size, in the cross-key checks
    case ValueType::kWalls:
    case ValueType::kLimiters:  // checked in the cross-key checks
      return {};
  }
  return {};
}

namespace {

// The checks that involve several keys.
class CrossChecks {
 public:
  CrossChecks(const Config& config, const ValueSources& sources)
      : config_(config), sources_(sources) {}

  std::vector<std::string> run() {
    disk_radii();
    slider_on_disk();
    points_on_slider();
    shock_table();
    time_steps();
    for (std::string& problem : find_surface_problems(config_.slider, sources_)) {
      problems_.push_back(std::move(problem));
    }
    return std::move(problems_);
  }

 private:
  // "disk.outer_radius_m = 0.0135 (default)"
  std::string quote(const std::string& key, double value) const {
    return key + " = " + format_shortest(value) + " (" + sources_.of(key) + ")";
  }
  void fail(const std::string& key, const std::string& what) {
    problems_.push_back(sources_.of(key) + ": " + key + what);
  }

  void disk_radii() {
    const DiskConfig& disk = config_.disk;
    if (!(disk.outer_radius_m > disk.clamp_radius_m)) {
      fail("disk.outer_radius_m", " = " + format_shortest(disk.outer_radius_m) +
                                      " must be greater than " +
                                      quote("disk.clamp_radius_m", disk.clamp_radius_m));
    }
  }

  void slider_on_disk() {
    const DiskConfig& disk = config_.disk;
    const double r = config_.operating.radius_m;
    if (!(r > disk.clamp_radius_m && r < disk.outer_radius_m)) {
      fail("operating.radius_m",
           " = " + format_shortest(r) + " must lie between " +
               quote("disk.clamp_radius_m", disk.clamp_radius_m) + " and " +
               quote("disk.outer_radius_m", disk.outer_radius_m));
    }
  }

  void points_on_slider() {
    const SliderConfig& slider = config_.slider;
    const std::string rectangle = slider_rectangle_text(slider.length_m, slider.width_m) +
                                  " (slider.length_m x slider.width_m)";
    if (!inside_slider(slider.nominal_point_m, slider.length_m, slider.width_m)) {
      fail("slider.nominal_point_m", " = " + point_text(slider.nominal_point_m) +
                                         " lies outside the slider " + rectangle);
    }
    const SuspensionConfig& suspension = config_.suspension;
    const Point2D load_point{0.5 * slider.length_m + suspension.load_offset_x_m,
                             0.5 * slider.width_m + suspension.load_offset_y_m};
    if (!inside_slider(load_point, slider.length_m, slider.width_m)) {
      fail("suspension.load_offset_x_m",
           " = " + format_shortest(suspension.load_offset_x_m) + " and " +
               quote("suspension.load_offset_y_m", suspension.load_offset_y_m) +
               " put the load point at " + point_text(load_point) + ", outside the slider " +
               rectangle);
    }
  }

  void shock_table() {
    const ShockConfig& shock = config_.shock;
    if (shock.shape != ShockShape::kTabulated) return;
    if (shock.table_file.empty()) {
      fail("shock.shape", " = \"tabulated\" needs shock.table_file, a CSV file of time (s) and "
                          "acceleration (G)");
      return;
    }
    const std::string problem = input_file_problem(shock.table_file);
    if (!problem.empty()) {
      fail("shock.table_file", " = \"" + shock.table_file + "\": " + problem +
                                   " (needed by shock.shape = \"tabulated\")");
    }
  }

  void time_steps() {
    const SolverConfig& solver = config_.solver;
    if (!(solver.min_step_s <= solver.initial_step_s && solver.initial_step_s <= solver.max_step_s)) {
      fail("solver.initial_step_s",
           " = " + format_shortest(solver.initial_step_s) + " must lie between " +
               quote("solver.min_step_s", solver.min_step_s) + " and " +
               quote("solver.max_step_s", solver.max_step_s));
    }
  }

  const Config& config_;
  const ValueSources& sources_;
  std::vector<std::string> problems_;
};

std::string layer_label(const std::vector<SurfaceLayer>& layers, std::size_t index) {
  std::string label = "layer " + std::to_string(index + 1);
  if (!layers[index].name.empty()) label += " (\"" + layers[index].name + "\")";
  return label;
}

std::string vertex_label(const Polygon& polygon, std::size_t index) {
  return "vertex " + std::to_string(index + 1) + " " + point_text(polygon[index]);
}

std::string edge_label(const Polygon& polygon, std::size_t edge) {
  const std::size_t next = (edge + 1) % polygon.size();
  return "edge " + vertex_label(polygon, edge) + " -> " + vertex_label(polygon, next);
}

std::string defect_text(const PolygonDefect& defect, const Polygon& polygon) {
  using Kind = PolygonDefect::Kind;
  switch (defect.kind) {
    case Kind::kTooFewVertices:
      return "has " + std::to_string(polygon.size()) + " vertices; a polygon needs at least 3";
    case Kind::kRepeatedVertex:
      return vertex_label(polygon, defect.first) + " repeats as vertex " +
             std::to_string(defect.second + 1) +
             " (do not close the polygon by repeating its first vertex)";
    case Kind::kSelfIntersecting:
      return "is self-intersecting: " + edge_label(polygon, defect.first) + " meets " +
             edge_label(polygon, defect.second);
    case Kind::kZeroArea:
      return "has zero area (all vertices on one line)";
  }
  return {};
}

}  // namespace

const std::string& ValueSources::of(const std::string& key) const {
  const auto found = by_key.find(key);
  return found == by_key.end() ? fallback : found->second;
}

const std::string& ValueSources::of_element(const std::string& key, std::size_t index) const {
  const auto found = by_key.find(key + "[" + std::to_string(index) + "]");
  return found == by_key.end() ? of(key) : found->second;
}

double depth_plane_round_off_m(const DepthPlaneCoefficients& plane, double length_m,
                               double width_m) {
  return 64.0 * std::numeric_limits<double>::epsilon() *
         (std::abs(plane.at_origin_m) + std::abs(plane.slope_x) * length_m +
          std::abs(plane.slope_y) * width_m);
}

std::optional<DepthPlaneCoefficients> depth_plane_coefficients(
    const std::vector<DepthPoint>& points, double length_m, double width_m) {
  if (points.size() != 3) return std::nullopt;
  const DepthPoint& a = points[0];
  const DepthPoint& b = points[1];
  const DepthPoint& c = points[2];
  const double ux = b.x_m - a.x_m, uy = b.y_m - a.y_m;
  const double vx = c.x_m - a.x_m, vy = c.y_m - a.y_m;
  const double det = ux * vy - uy * vx;  // twice the triangle's signed area
  if (!std::isfinite(det) || !(std::abs(det) > 1e-9 * length_m * width_m)) return std::nullopt;
  const double du = b.depth_m - a.depth_m, dv = c.depth_m - a.depth_m;
  const double gx = (du * vy - dv * uy) / det;
  const double gy = (dv * ux - du * vx) / det;
  return DepthPlaneCoefficients{a.depth_m - gx * a.x_m - gy * a.y_m, gx, gy};
}

namespace {

// slider.points_of_interest_m: each on the slider.
void find_point_problems(const SliderConfig& slider, const ValueSources& sources,
                         std::vector<std::string>& problems) {
  const std::string rectangle = slider_rectangle_text(slider.length_m, slider.width_m);
  for (std::size_t i = 0; i < slider.points_of_interest_m.size(); ++i) {
    const Point2D& p = slider.points_of_interest_m[i];
    if (!inside_slider(p, slider.length_m, slider.width_m)) {
      problems.push_back(sources.of("slider.points_of_interest_m") +
                         ": slider.points_of_interest_m: point " + std::to_string(i + 1) + " " +
                         point_text(p) + " lies outside the slider " + rectangle);
    }
  }
}

// The taper: both or neither of its length and angle, no longer than the slider, shallower
// than it is thick at the leading edge.
void find_taper_problems(const SliderConfig& slider, const ValueSources& sources,
                         std::vector<std::string>& problems) {
  const std::string taper_where = sources.of("slider.taper_length_m") + ": slider.taper_length_m";
  if ((slider.taper_length_m > 0.0) != (slider.taper_angle_rad > 0.0)) {
    problems.push_back(taper_where + " = " + format_shortest(slider.taper_length_m) +
                       " and slider.taper_angle_rad = " + format_shortest(slider.taper_angle_rad) +
                       " (" + sources.of("slider.taper_angle_rad") +
                       "): a taper needs both > 0, no taper both 0");
  } else if (slider.taper_length_m > slider.length_m) {
    problems.push_back(taper_where + " = " + format_shortest(slider.taper_length_m) +
                       " is longer than slider.length_m = " + format_shortest(slider.length_m));
  } else if (!(slider.taper_length_m * slider.taper_angle_rad < slider.thickness_m)) {
    problems.push_back(taper_where + " * slider.taper_angle_rad = " +
                       format_shortest(slider.taper_length_m * slider.taper_angle_rad) +
                       " m, the taper's depth at the leading edge, must be less than "
                       "slider.thickness_m = " + format_shortest(slider.thickness_m));
  }
}

// slider.walls: each profile as many distances (finite, >= 0, increasing) as depths (>= 0,
// less than the thickness), at least two.
void find_wall_profile_problems(const SliderConfig& slider, const ValueSources& sources,
                                std::vector<std::string>& problems) {
  for (std::size_t w = 0; w < slider.walls.size(); ++w) {
    const WallProfile& wall = slider.walls[w];
    const std::string where = sources.of_element("slider.walls", w) + ": slider.walls: wall " +
                              std::to_string(w + 1);
    if (wall.distances_m.size() < 2 || wall.distances_m.size() != wall.depths_m.size()) {
      problems.push_back(where + ": has " + std::to_string(wall.distances_m.size()) +
                         " distances and " + std::to_string(wall.depths_m.size()) +
                         " depths; a profile needs as many of each, at least two");
      continue;
    }
    for (std::size_t i = 0; i < wall.distances_m.size(); ++i) {
      const double s = wall.distances_m[i], d = wall.depths_m[i];
      if (!std::isfinite(s) || s < 0.0 || (i > 0 && !(s > wall.distances_m[i - 1]))) {
        problems.push_back(where + ": distances_m[" + std::to_string(i + 1) + "] = " +
                           format_shortest(s) + "; distances must be finite, >= 0 and increasing");
      }
      if (!std::isfinite(d) || d < 0.0 || !(d < slider.thickness_m)) {
        problems.push_back(where + ": depths_m[" + std::to_string(i + 1) + "] = " +
                           format_shortest(d) + " must be >= 0 and less than slider.thickness_m = " +
                           format_shortest(slider.thickness_m));
      }
    }
  }
}

// A layer's depth: a ramp's plane through three non-collinear points (and no walls), else a
// step's depth in range and less than the thickness. The ramp's plane, if it has a valid one.
std::optional<DepthPlaneCoefficients> find_layer_depth_problems(
    const SliderConfig& slider, const SurfaceLayer& layer, const std::string& where,
    std::vector<std::string>& problems) {
  std::optional<DepthPlaneCoefficients> plane;
  if (!layer.depth_plane.empty()) {
    plane = depth_plane_coefficients(layer.depth_plane, slider.length_m, slider.width_m);
    if (!plane) {
      problems.push_back(where + ": depth_plane_m: the three points must not be collinear "
                                 "(and be finite): they define the ramp's plane");
    }
    if (!layer.walls.empty()) {
      problems.push_back(where + ": walls on a ramp (depth_plane_m) are not supported; only "
                                 "a step's edges can carry sloped walls");
    }
  } else if (const NumberRange depth_range = layer_depth_range();
             !depth_range.contains(layer.depth_m)) {
    problems.push_back(where + ": depth_m = " + format_shortest(layer.depth_m) +
                       " is out of range; allowed: a finite number " + depth_range.describe());
  } else if (!(layer.depth_m < slider.thickness_m)) {
    problems.push_back(where + ": depth_m = " + format_shortest(layer.depth_m) +
                       " must be less than slider.thickness_m = " +
                       format_shortest(slider.thickness_m) + " (a recess through the slider)");
  }
  return plane;
}

// Polygon p of a layer: its vertices finite and on the slider, then (when they are) the
// polygon itself sound, a ramp's depth at each vertex >= 0 and less than the thickness, and its
// walls list one existing profile (or 0) per edge.
void find_polygon_problems(const SliderConfig& slider, const SurfaceLayer& layer, std::size_t p,
                           const std::optional<DepthPlaneCoefficients>& plane,
                           const std::string& polygon_where, std::vector<std::string>& problems) {
  const Polygon& polygon = layer.polygons[p];
  const double length_m = slider.length_m, width_m = slider.width_m;
  bool all_inside = true;
  for (std::size_t v = 0; v < polygon.size(); ++v) {
    const Point2D& vertex = polygon[v];
    if (!std::isfinite(vertex.x_m) || !std::isfinite(vertex.y_m)) {
      problems.push_back(polygon_where + ", " + vertex_label(polygon, v) + " is not finite");
      all_inside = false;
    } else if (!inside_slider(vertex, length_m, width_m)) {
      problems.push_back(polygon_where + ", " + vertex_label(polygon, v) +
                         " lies outside the slider " + slider_rectangle_text(length_m, width_m) +
                         " (tolerance " + format_shortest(kSliderOutlineTolerance_m) + " m)");
      all_inside = false;
    }
  }
  if (!all_inside) return;
  if (const auto defect = find_polygon_defect(polygon)) {
    problems.push_back(polygon_where + " " + defect_text(*defect, polygon));
  }
  if (plane) {  // a plane's extremes over a polygon are at its vertices
    // A depth of 0 given at a vertex comes back as -1e-23 m or so: round-off.
    const double round_off = depth_plane_round_off_m(*plane, length_m, width_m);
    for (std::size_t v = 0; v < polygon.size(); ++v) {
      const double d = plane->at_origin_m + plane->slope_x * polygon[v].x_m +
                       plane->slope_y * polygon[v].y_m;
      if (d < -round_off || !(d < slider.thickness_m)) {
        problems.push_back(polygon_where + ", " + vertex_label(polygon, v) +
                           ": the ramp's depth there, " + format_shortest(d) +
                           " m, must be >= 0 and less than slider.thickness_m = " +
                           format_shortest(slider.thickness_m));
      }
    }
  }
  if (p >= layer.walls.size()) return;
  const std::vector<int>& per_edge = layer.walls[p];
  if (per_edge.size() != polygon.size()) {
    problems.push_back(polygon_where + ": walls lists " + std::to_string(per_edge.size()) +
                       " edges; the polygon has " + std::to_string(polygon.size()));
  }
  for (std::size_t e = 0; e < per_edge.size(); ++e) {
    if (per_edge[e] < 0 || per_edge[e] > static_cast<int>(slider.walls.size())) {
      problems.push_back(polygon_where + ": walls names wall " + std::to_string(per_edge[e]) +
                         " for edge " + std::to_string(e + 1) + "; slider.walls has " +
                         std::to_string(slider.walls.size()) + " (0: a vertical edge)");
    }
  }
}

}  // namespace

std::vector<std::string> find_surface_problems(const SliderConfig& slider,
                                               const ValueSources& sources) {
  const std::vector<SurfaceLayer>& layers = slider.layers;
  const std::string key = "slider.layers";
  std::vector<std::string> problems;
  find_point_problems(slider, sources, problems);
  find_taper_problems(slider, sources, problems);
  find_wall_profile_problems(slider, sources, problems);
  if (layers.empty()) {
    problems.push_back(sources.of(key) + ": " + key +
                       ": no layers; the surface needs at least one (start with one covering "
                       "the whole slider)");
  }
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const SurfaceLayer& layer = layers[l];
    const std::string where = sources.of_element(key, l) + ": " + key + ": " + layer_label(layers, l);
    const std::optional<DepthPlaneCoefficients> plane =
        find_layer_depth_problems(slider, layer, where, problems);
    if (layer.polygons.empty()) {
      problems.push_back(where + ": no polygons; a layer needs at least one");
    }
    for (std::size_t p = 0; p < layer.polygons.size(); ++p) {
      find_polygon_problems(slider, layer, p, plane, where + ", polygon " + std::to_string(p + 1),
                            problems);
    }
    if (!layer.walls.empty() && layer.walls.size() != layer.polygons.size()) {
      problems.push_back(where + ": walls has " + std::to_string(layer.walls.size()) +
                         " lists; the layer has " + std::to_string(layer.polygons.size()) +
                         " polygons (one list per polygon)");
    }
  }
  return problems;
}

namespace {

// [[suspension.limiters]]: each entry's name (unique, a word of letters, digits, '_', '-')
// and ranges.
void find_limiter_problems(const std::vector<LimiterConfig>& limiters,
                           const ValueSources& sources, std::vector<std::string>& problems) {
  const std::string key = "suspension.limiters";
  for (std::size_t k = 0; k < limiters.size(); ++k) {
    const LimiterConfig& l = limiters[k];
    const std::string where =
        sources.of_element(key, k) + ": " + key + ": limiter " + std::to_string(k + 1);
    const bool word =
        !l.name.empty() && std::all_of(l.name.begin(), l.name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
        });
    if (!word)
      problems.push_back(where + ": name \"" + l.name +
                         "\" must be a word of letters, digits, '_' or '-'");
    for (std::size_t j = 0; j < k; ++j)
      if (limiters[j].name == l.name)
        problems.push_back(where + ": name \"" + l.name + "\" is already limiter " +
                           std::to_string(j + 1) + "'s");
    const auto check = [&](const char* field, double value, const NumberRange& range) {
      if (!range.contains(value))
        problems.push_back(where + ": " + field + " = " + format_shortest(value) +
                           " is not allowed; allowed: " + range.describe());
    };
    check("x_m", l.x_m, NumberRange{-10e-3, 10e-3});
    check("y_m", l.y_m, NumberRange{-10e-3, 10e-3});
    check("clearance_m", l.clearance_m, NumberRange{0.0, 1e-3, true});
    check("stiffness_N_per_m", l.stiffness_N_per_m, NumberRange{0.0, 1e10, true});
    check("restitution", l.restitution, NumberRange{0.15, 1.0});
  }
}

// Each limiter on the structure it names: it catches the flexure's tongue, which carries the
// slider and moves with it rigidly (the closure's u_slider(x, y)), on the load beam above it,
// so its point must lie over the slider (|x_m| <= length_m / 2, |y_m| <= width_m / 2 from its
// centre).
void find_limiter_placement_problems(const Config& config, const ValueSources& sources,
                                     std::vector<std::string>& problems) {
  const std::string key = "suspension.limiters";
  const double half_length_m = 0.5 * config.slider.length_m;
  const double half_width_m = 0.5 * config.slider.width_m;
  for (std::size_t k = 0; k < config.suspension.limiters.size(); ++k) {
    const LimiterConfig& l = config.suspension.limiters[k];
    if (std::abs(l.x_m) <= half_length_m && std::abs(l.y_m) <= half_width_m) continue;
    problems.push_back(sources.of_element(key, k) + ": " + key + ": limiter " +
                       std::to_string(k + 1) + " (\"" + l.name + "\"): x_m = " +
                       format_shortest(l.x_m) + ", y_m = " + format_shortest(l.y_m) +
                       " lies off the slider (|x_m| <= " + format_shortest(half_length_m) +
                       ", |y_m| <= " + format_shortest(half_width_m) + " from its centre): a "
                       "limiter catches the flexure's tongue, which carries the slider, on the "
                       "load beam above it");
  }
}

}  // namespace

std::vector<std::string> find_config_problems(const Config& config, const ValueSources& sources) {
  std::vector<std::string> problems;
  for (const KeySpec& spec : config_keys()) {
    std::string problem = find_value_problem(spec, spec.get(config), sources.of(spec.name()));
    if (!problem.empty()) problems.push_back(std::move(problem));
  }
  find_limiter_problems(config.suspension.limiters, sources, problems);
  if (!problems.empty()) return problems;
  problems = CrossChecks(config, sources).run();
  find_limiter_placement_problems(config, sources, problems);
  return problems;
}

void validate_config(const Config& config) {
  std::vector<std::string> problems = find_config_problems(config, ValueSources{});
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace opshock
