#pragma once
// Validation of a whole Config: every value inside its key's allowed range, the surface layers
// geometrically sound, and every check that involves several keys (all in config_validation.cpp).

#include "core/config.hpp"
#include "core/config_schema.hpp"

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace opshock {

// Where each key's value came from, for messages: "case.toml:12:7",
// "--set operating.rpm=5400", "default".
struct ValueSources {
  std::map<std::string, std::string> by_key;  // "section.key" -> source
  std::string fallback = "configuration";     // keys not in by_key

  const std::string& of(const std::string& key) const;
  // Source of element `index` (0-based) of an array key, recorded as "key[index]", else the
  // key's own source.
  const std::string& of_element(const std::string& key, std::size_t index) const;
};

// The problem of one key's value on its own (range, choice, finite), prefixed with `source`;
// "" when the value is allowed.
std::string find_value_problem(const KeySpec& spec, const ConfigValue& value,
                               const std::string& source);

// Every problem found, one line each, each naming its source; empty when the configuration is
// valid. Checks between keys run only once every key is valid on its own.
std::vector<std::string> find_config_problems(const Config& config, const ValueSources& sources);

// The problems of the slider's surface: its layers (a layer is shallower than the slider is
// thick, a ramp's plane through three non-collinear points, walls naming existing profiles and
// on steps only), its wall profiles, its taper and its points of interest, each prefixed with
// the source of its key or layer (sources.of_element("slider.layers", i)). Layers, polygons,
// vertices and walls are counted from 1 in the messages.
std::vector<std::string> find_surface_problems(const SliderConfig& slider,
                                               const ValueSources& sources);

// The plane depth(x, y) = at_origin + slope_x x + slope_y y through a ramp's three points;
// nullopt when they are collinear (to 1e-9 of the triangle the slider's size spans).
struct DepthPlaneCoefficients {
  double at_origin_m, slope_x, slope_y;
};
// The round-off of such a plane evaluated on a slider of length_m x width_m [m]: a depth the
// points give as 0 comes back within this of 0 (-1e-23 m or so), and is taken as 0.
double depth_plane_round_off_m(const DepthPlaneCoefficients& plane, double length_m,
                               double width_m);
std::optional<DepthPlaneCoefficients> depth_plane_coefficients(
    const std::vector<DepthPoint>& points, double length_m, double width_m);

}  // namespace opshock
