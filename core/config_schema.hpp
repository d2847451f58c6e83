#pragma once
// The registry of configuration keys: for each key its section, name, type, default, allowed
// values and one-line doc (with the unit), and typed access to its field of Config. Parsing a
// TOML file, --set overrides, print-default, validation and Config equality all iterate over
// this one list (core/config_schema.cpp); adding a key is one line there plus the field.

#include "core/config.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace opshock {

enum class ValueType {
  kReal,     // TOML float or integer
  kInteger,  // TOML integer
  kBoolean,
  kPath,     // TOML string, a file path
  kChoice,   // TOML string, one of the key's choices
  kPoint,    // [x, y], metres in the slider frame
  kLayers,   // array of tables: the air-bearing surface layers
  kWalls,    // array of tables: the sloped-wall profiles the layers' edges name
  kPoints,   // [[x, y], ...], metres in the slider frame
  kLimiters,  // array of tables: the suspension's limiters
};

// A key's value in its file form: choices as their word, integers as int64.
using ConfigValue =
    std::variant<double, std::int64_t, bool, std::string, Point2D, std::vector<SurfaceLayer>,
                 std::vector<WallProfile>, std::vector<Point2D>, std::vector<LimiterConfig>>;

// Allowed interval of a number: [min, max] with either end open; always finite.
struct NumberRange {
  double min;
  double max;
  bool min_open = false;
  bool max_open = false;

  bool contains(double value) const;  // false for NaN and infinities
  std::string describe() const;       // "(0, 30000]", ">= 0", "< 0.5", "any finite number"
};

struct KeySpec {
  std::string_view section;
  std::string_view key;
  ValueType type;
  ConfigValue default_value;
  NumberRange range;                      // kReal, kInteger
  std::vector<std::string> choices;       // kChoice
  std::string_view doc;                   // one line, with the unit
  std::function<ConfigValue(const Config&)> get;
  // Stores `value`, which must have this key's type and pass its range / choices.
  std::function<void(Config&, const ConfigValue&)> set;

  std::string name() const;     // "section.key"
  std::string allowed() const;  // the allowed values, in words
};

struct SectionSpec {
  std::string_view name;
  std::string_view doc;
};

// Sections in print order.
const std::vector<SectionSpec>& config_sections();
// Keys in print order, grouped by section in the order of config_sections().
const std::vector<KeySpec>& config_keys();
// nullptr when there is no such key.
const KeySpec* find_config_key(std::string_view section, std::string_view key);

// The sub-keys of one [[slider.layers]] table.
struct LayerKeySpec {
  std::string_view key;
  std::string_view doc;
};
const std::vector<LayerKeySpec>& layer_keys();
// The sub-keys of one [[slider.walls]] table.
const std::vector<LayerKeySpec>& wall_keys();
// The sub-keys of one [[suspension.limiters]] table.
const std::vector<LayerKeySpec>& limiter_keys();
// The keys a slider.rail_file gives (a configuration that also sets one is rejected).
const std::vector<std::string>& rail_file_keys();
// Allowed layer depths (m).
NumberRange layer_depth_range();

}  // namespace opshock
