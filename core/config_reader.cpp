// Reading a configuration: the embedded default, then a TOML document, then --set overrides,
// each value checked against its key's registry entry as it is read, then the whole result
// validated. Every problem names its source (file:line:column or the --set argument).

#include "core/config.hpp"
#include "core/config_schema.hpp"
#include "core/config_validation.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"
#include "core/rail_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace opshock {
namespace {

namespace fs = std::filesystem;

std::string location(const toml::source_region& region) {
  std::string text = region.path ? *region.path : std::string("<input>");
  if (region.begin.line > 0) {
    text += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
  }
  return text;
}

// How a TOML value reads in a message: string "fast", integer 5, number 2.5, an array.
std::string describe_node(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "string \"" + node.as_string()->get() + "\"";
    case toml::node_type::integer:
      return "integer " + std::to_string(node.as_integer()->get());
    case toml::node_type::floating_point:
      return "number " + format_shortest(node.as_floating_point()->get());
    case toml::node_type::boolean:
      return std::string("boolean ") + (node.as_boolean()->get() ? "true" : "false");
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

// A TOML float or integer as a double.
std::optional<double> read_number(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

// The entries of a table in the order they appear in the document (toml++ keeps them
// sorted by key), so problems are reported top to bottom.
std::vector<std::pair<const toml::key*, const toml::node*>> in_document_order(
    const toml::table& table) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (const auto& [key, node] : table) entries.emplace_back(&key, &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const toml::source_position& pa = a.first->source().begin;
    const toml::source_position& pb = b.first->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return entries;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The candidate closest to `word`, if it is close enough to be a likely typo.
std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string join(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : ", ") + word;
  return text;
}

std::vector<std::string> section_names() {
  std::vector<std::string> names;
  for (const SectionSpec& section : config_sections()) names.emplace_back(section.name);
  return names;
}

std::vector<std::string> key_names(std::string_view section) {
  std::vector<std::string> names;
  for (const KeySpec& spec : config_keys()) {
    if (section.empty()) {
      names.push_back(spec.name());
    } else if (spec.section == section) {
      names.emplace_back(spec.key);
    }
  }
  return names;
}

bool is_section(std::string_view name) {
  const auto& sections = config_sections();
  return std::any_of(sections.begin(), sections.end(),
                     [&](const SectionSpec& s) { return s.name == name; });
}

// "unknown key operating.rmp; did you mean operating.rpm?"
std::string unknown_key_message(std::string_view section, std::string_view key) {
  const std::string full = std::string(section) + "." + std::string(key);
  std::string text = "unknown key " + full;
  if (auto match = closest(key, key_names(section))) {
    return text + "; did you mean " + std::string(section) + "." + *match + "?";
  }
  if (auto match = closest(full, key_names(""))) return text + "; did you mean " + *match + "?";
  for (const KeySpec& spec : config_keys()) {
    if (spec.key == key) return text + "; did you mean " + spec.name() + "?";
  }
  return text + "; the keys of [" + std::string(section) + "] are " + join(key_names(section));
}

std::string unknown_section_message(std::string_view section) {
  std::string text = "unknown section [" + std::string(section) + "]";
  if (auto match = closest(section, section_names())) {
    return text + "; did you mean [" + *match + "]?";
  }
  return text + "; the sections are " + join(section_names());
}

// Applies TOML values to a Config, collecting every problem instead of stopping at the first.
class ConfigReader {
 public:
  ConfigReader(Config& config, ValueSources& sources) : config_(config), sources_(sources) {}

  // Relative paths in the document are relative to `base_dir`.
  void read_document(const toml::table& root, const fs::path& base_dir) {
    for (const auto& [name_pointer, node_pointer] : in_document_order(root)) {
      const toml::key& name = *name_pointer;
      const toml::node& node = *node_pointer;
      const std::string where = location(name.source());
      if (!is_section(name.str())) {
        if (node.is_table()) {
          problem(where + ": " + unknown_section_message(name.str()));
        } else {
          top_level_key(name.str(), where);
        }
        continue;
      }
      const toml::table* section = node.as_table();
      if (section == nullptr) {
        problem(where + ": " + std::string(name.str()) + " must be a section [" +
                std::string(name.str()) + "], got " + describe_node(node));
        continue;
      }
      for (const auto& [key_pointer, value_pointer] : in_document_order(*section)) {
        const toml::key& key = *key_pointer;
        const toml::node& value = *value_pointer;
        const KeySpec* spec = find_config_key(name.str(), key.str());
        if (spec == nullptr) {
          problem(location(key.source()) + ": " + unknown_key_message(name.str(), key.str()));
          continue;
        }
        const std::string value_where = location(value.source());
        if (auto converted = convert(*spec, value, value_where)) {
          store(*spec, std::move(*converted), value_where, base_dir);
        }
      }
    }
  }

  // "section.key=value"; relative paths are relative to the working directory.
  void read_override(const std::string& assignment) {
    const std::string source = "--set " + assignment;
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos) {
      problem(source + ": expected section.key=value");
      return;
    }
    const std::string name = trim(assignment.substr(0, equals));
    const std::string value_text = trim(assignment.substr(equals + 1));
    const std::size_t dot = name.find('.');
    if (dot == std::string::npos) {
      problem(source + ": expected section.key=value, got '" + name + "' without a section");
      return;
    }
    const std::string section = name.substr(0, dot);
    const std::string key = name.substr(dot + 1);
    if (!is_section(section)) {
      problem(source + ": " + unknown_section_message(section));
      return;
    }
    const KeySpec* spec = find_config_key(section, key);
    if (spec == nullptr) {
      problem(source + ": " + unknown_key_message(section, key));
      return;
    }

    // The value is TOML; for string keys a bare word (haversine, data/pulse.csv) is the string.
    std::optional<toml::table> parsed;
    try {
      parsed = toml::parse(std::string_view("value = " + value_text), std::string_view(source));
    } catch (const toml::parse_error&) {
      parsed.reset();
    }
    const toml::node* node = nullptr;
    if (parsed && parsed->size() == 1) node = parsed->get("value");
    const bool string_key = spec->type == ValueType::kPath || spec->type == ValueType::kChoice;
    std::optional<ConfigValue> converted;
    if (string_key && (node == nullptr || !node->is_string())) {
      converted = check_range(*spec, ConfigValue{value_text}, source);
    } else if (node == nullptr) {
      problem(source + ": " + spec->name() + ": '" + value_text +
              "' is not a TOML value; allowed: " + spec->allowed());
    } else {
      converted = convert(*spec, *node, source);
    }
    layer_sources_.clear();  // layers given by --set are all located by the --set argument
    if (converted) store(*spec, std::move(*converted), source, fs::path());
  }

  std::vector<std::string> take_problems() { return std::move(problems_); }

 private:
  static std::string trim(const std::string& text) {
    const std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos) return {};
    const std::size_t last = text.find_last_not_of(" \t");
    return text.substr(first, last - first + 1);
  }

  void problem(std::string text) { problems_.push_back(std::move(text)); }

  void top_level_key(std::string_view key, const std::string& where) {
    std::string text = where + ": key '" + std::string(key) + "' is outside any section";
    for (const KeySpec& spec : config_keys()) {
      if (spec.key == key) {
        problem(text + "; did you mean " + spec.name() + " (under [" + std::string(spec.section) +
                "])?");
        return;
      }
    }
    problem(text + "; keys belong in the sections " + join(section_names()));
  }

  std::optional<ConfigValue> type_error(const KeySpec& spec, const toml::node& node,
                                        const std::string& where) {
    problem(where + ": " + spec.name() + ": expected " + spec.allowed() + ", got " +
            describe_node(node));
    return std::nullopt;
  }

  std::optional<ConfigValue> check_range(const KeySpec& spec, ConfigValue value,
                                         const std::string& where) {
    std::string text = find_value_problem(spec, value, where);
    if (!text.empty()) {
      problem(std::move(text));
      return std::nullopt;
    }
    return value;
  }

  // The TOML value as the key's ConfigValue, or nullopt after recording the problem.
  std::optional<ConfigValue> convert(const KeySpec& spec, const toml::node& node,
                                     const std::string& where) {
    switch (spec.type) {
      case ValueType::kReal: {
        const auto number = read_number(node);
        if (!number) return type_error(spec, node, where);
        return check_range(spec, *number, where);
      }
      case ValueType::kInteger: {
        const auto* integer = node.as_integer();
        if (integer == nullptr) return type_error(spec, node, where);
        return check_range(spec, std::int64_t{integer->get()}, where);
      }
      case ValueType::kBoolean: {
        const auto* boolean = node.as_boolean();
        if (boolean == nullptr) return type_error(spec, node, where);
        return ConfigValue{boolean->get()};
      }
      case ValueType::kPath:
      case ValueType::kChoice: {
        const auto* text = node.as_string();
        if (text == nullptr) return type_error(spec, node, where);
        return check_range(spec, text->get(), where);
      }
      case ValueType::kPoint: {
        const auto point = read_point(node);
        if (!point) return type_error(spec, node, where);
        return check_range(spec, *point, where);
      }
      case ValueType::kLayers:
        return read_layers(spec, node, where);
      case ValueType::kWalls:
        return read_walls(spec, node, where);
      case ValueType::kLimiters:
        return read_limiters(spec, node, where);
      case ValueType::kPoints: {
        const toml::array* array = node.as_array();
        if (array == nullptr) return type_error(spec, node, where);
        std::vector<Point2D> points;
        for (std::size_t i = 0; i < array->size(); ++i) {
          const auto point = read_point(*array->get(i));
          if (!point) {
            problem(where + ": " + spec.name() + ": point " + std::to_string(i + 1) +
                    ": expected [x, y], two numbers (m), got " + describe_node(*array->get(i)));
            return std::nullopt;
          }
          points.push_back(*point);
        }
        return check_range(spec, std::move(points), where);
      }
    }
    return std::nullopt;
  }

  // A list of numbers, or nullopt after recording the problem.
  std::optional<std::vector<double>> read_numbers(const toml::node& node, const std::string& where,
                                                  const std::string& what) {
    const toml::array* array = node.as_array();
    if (array == nullptr) {
      problem(where + ": expected a list of numbers (" + what + "), got " + describe_node(node));
      return std::nullopt;
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto number = read_number(*array->get(i));
      if (!number) {
        problem(where + ", entry " + std::to_string(i + 1) + ": expected a number (" + what +
                "), got " + describe_node(*array->get(i)));
        return std::nullopt;
      }
      out.push_back(*number);
    }
    return out;
  }

  // [[suspension.limiters]] tables: every key but restitution required. Ranges are checked
  // later (config_validation.cpp).
  std::optional<ConfigValue> read_limiters(const KeySpec& spec, const toml::node& node,
                                           const std::string& where) {
    const toml::array* array = node.as_array();
    if (array == nullptr) return type_error(spec, node, where);
    std::vector<LimiterConfig> limiters;
    bool ok = true;
    std::vector<std::string> known;
    for (const LayerKeySpec& key : limiter_keys()) known.emplace_back(key.key);
    for (std::size_t k = 0; k < array->size(); ++k) {
      const toml::node& element = *array->get(k);
      const std::string at =
          location(element.source()) + ": " + spec.name() + ": limiter " + std::to_string(k + 1);
      const toml::table* table = element.as_table();
      if (table == nullptr) {
        problem(at + ": expected a table, got " + describe_node(element));
        ok = false;
        continue;
      }
      for (const auto& [key_pointer, value_pointer] : in_document_order(*table)) {
        const toml::key& key = *key_pointer;
        if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
          problem(at + ": unknown key " + std::string(key.str()) + "; the keys are " +
                  join(known));
          ok = false;
        }
      }
      LimiterConfig limiter;
      if (const toml::node* name = table->get("name")) {
        if (const auto* text = name->as_string()) {
          limiter.name = text->get();
        } else {
          problem(at + ": name: expected a string, got " + describe_node(*name));
          ok = false;
        }
      } else {
        problem(at + ": missing name");
        ok = false;
      }
      for (const auto& [key, field, required] :
           {std::tuple{"x_m", &LimiterConfig::x_m, true},
            std::tuple{"y_m", &LimiterConfig::y_m, true},
            std::tuple{"clearance_m", &LimiterConfig::clearance_m, true},
            std::tuple{"stiffness_N_per_m", &LimiterConfig::stiffness_N_per_m, true},
            std::tuple{"restitution", &LimiterConfig::restitution, false}}) {
        const toml::node* value = table->get(key);
        if (value == nullptr) {
          if (required) {
            problem(at + ": missing " + key);
            ok = false;
          }
        } else if (const auto number = read_number(*value)) {
          limiter.*field = *number;
        } else {
          problem(at + ": " + key + ": expected a number, got " + describe_node(*value));
          ok = false;
        }
      }
      limiters.push_back(std::move(limiter));
    }
    if (!ok) return std::nullopt;
    return ConfigValue{std::move(limiters)};
  }

  // [[slider.walls]] tables: distances_m and depths_m required. Checked later.
  std::optional<ConfigValue> read_walls(const KeySpec& spec, const toml::node& node,
                                        const std::string& where) {
    const toml::array* array = node.as_array();
    if (array == nullptr) return type_error(spec, node, where);
    std::vector<WallProfile> walls;
    bool ok = true;
    std::vector<std::string> known;
    for (const LayerKeySpec& key : wall_keys()) known.emplace_back(key.key);
    for (std::size_t w = 0; w < array->size(); ++w) {
      const toml::node& element = *array->get(w);
      const std::string wall_where =
          location(element.source()) + ": " + spec.name() + ": wall " + std::to_string(w + 1);
      const toml::table* table = element.as_table();
      if (table == nullptr) {
        problem(wall_where + ": expected a table with distances_m and depths_m, got " +
                describe_node(element));
        ok = false;
        continue;
      }
      for (const auto& [key_pointer, value_pointer] : in_document_order(*table)) {
        const toml::key& key = *key_pointer;
        if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
          problem(wall_where + ": unknown key " + std::string(key.str()) + "; the keys are " +
                  join(known));
          ok = false;
        }
      }
      WallProfile wall;
      for (const auto& [key, field, what] :
           {std::tuple{"distances_m", &WallProfile::distances_m, "distance from the edge, m"},
            std::tuple{"depths_m", &WallProfile::depths_m, "recess, m"}}) {
        const toml::node* value = table->get(key);
        if (value == nullptr) {
          problem(wall_where + ": missing " + key + " (" + what + ")");
          ok = false;
        } else if (auto numbers = read_numbers(*value, wall_where + ": " + key, what)) {
          wall.*field = std::move(*numbers);
        } else {
          ok = false;
        }
      }
      walls.push_back(std::move(wall));
    }
    if (!ok) return std::nullopt;
    return ConfigValue{std::move(walls)};
  }

  static std::optional<Point2D> read_point(const toml::node& node) {
    const toml::array* array = node.as_array();
    if (array == nullptr || array->size() != 2) return std::nullopt;
    const auto x = read_number(*array->get(0));
    const auto y = read_number(*array->get(1));
    if (!x || !y) return std::nullopt;
    return Point2D{*x, *y};
  }

  // [[slider.layers]] tables: depth_m and polygons required, name optional. Geometry is
  // checked later, against the slider's size.
  std::optional<ConfigValue> read_layers(const KeySpec& spec, const toml::node& node,
                                         const std::string& where) {
    const toml::array* array = node.as_array();
    if (array == nullptr) return type_error(spec, node, where);
    std::vector<SurfaceLayer> layers;
    layer_sources_.clear();
    bool ok = true;
    for (std::size_t l = 0; l < array->size(); ++l) {
      const toml::node& element = *array->get(l);
      layer_sources_.push_back(location(element.source()));
      const std::string layer_where =
          layer_sources_.back() + ": " + spec.name() + ": layer " + std::to_string(l + 1);
      const toml::table* table = element.as_table();
      if (table == nullptr) {
        problem(layer_where + ": expected a table with depth_m and polygons, got " +
                describe_node(element));
        ok = false;
        continue;
      }
      SurfaceLayer layer;
      ok = read_layer(*table, layer_where, layer) && ok;
      layers.push_back(std::move(layer));
    }
    if (!ok) return std::nullopt;
    return ConfigValue{std::move(layers)};
  }

  // Reports each key of a layer's table that is not a layer key; false if there is one.
  bool check_layer_keys(const toml::table& table, const std::string& where) {
    bool ok = true;
    std::vector<std::string> known;
    for (const LayerKeySpec& key : layer_keys()) known.emplace_back(key.key);
    for (const auto& [key_pointer, value_pointer] : in_document_order(table)) {
      const toml::key& key = *key_pointer;
      if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
        auto match = closest(key.str(), known);
        problem(where + ": unknown key " + std::string(key.str()) +
                (match ? "; did you mean " + *match + "?" : "; the keys are " + join(known)));
        ok = false;
      }
    }
    return ok;
  }

  // The layer's depth: depth_m (a step) or depth_plane_m (a ramp through three [x, y, depth]
  // points), exactly one of them; reports and returns false otherwise.
  bool read_layer_depth(const toml::table& table, const std::string& where,
                        SurfaceLayer& layer) {
    bool ok = true;
    const toml::node* depth = table.get("depth_m");
    const toml::node* plane = table.get("depth_plane_m");
    if (depth != nullptr && plane != nullptr) {
      problem(where + ": both depth_m and depth_plane_m; a layer is a step (depth_m) or a ramp "
                      "(depth_plane_m)");
      ok = false;
    } else if (depth != nullptr) {
      if (const auto number = read_number(*depth)) {
        layer.depth_m = *number;
      } else {
        problem(where + ": depth_m: expected a number (m), got " + describe_node(*depth));
        ok = false;
      }
    } else if (plane != nullptr) {
      const toml::array* points = plane->as_array();
      bool plane_ok = points != nullptr && points->size() == 3;
      for (std::size_t i = 0; plane_ok && i < 3; ++i) {
        const toml::array* point = points->get(i)->as_array();
        plane_ok = point != nullptr && point->size() == 3;
        std::optional<double> v[3];
        for (std::size_t c = 0; plane_ok && c < 3; ++c) {
          v[c] = read_number(*point->get(c));
          plane_ok = v[c].has_value();
        }
        if (plane_ok) layer.depth_plane.push_back({*v[0], *v[1], *v[2]});
      }
      if (!plane_ok) {
        problem(where + ": depth_plane_m: expected three [x, y, depth] points (m), got " +
                describe_node(*plane));
        ok = false;
      }
    } else {
      problem(where + ": missing depth_m (recess depth, m) or depth_plane_m (a ramp)");
      ok = false;
    }
    return ok;
  }

  // The optional walls: one list of wall indices (integers in [0, 1e6]) per polygon; reports
  // and returns false when malformed.
  bool read_layer_walls(const toml::table& table, const std::string& where,
                        SurfaceLayer& layer) {
    bool ok = true;
    if (const toml::node* walls = table.get("walls")) {
      const toml::array* lists = walls->as_array();
      bool walls_ok = lists != nullptr;
      for (std::size_t p = 0; walls_ok && p < lists->size(); ++p) {
        const toml::array* entries = lists->get(p)->as_array();
        walls_ok = entries != nullptr;
        std::vector<int> per_edge;
        for (std::size_t e = 0; walls_ok && e < entries->size(); ++e) {
          const auto* index = entries->get(e)->as_integer();
          walls_ok = index != nullptr && index->get() >= 0 && index->get() <= 1000000;
          if (walls_ok) per_edge.push_back(static_cast<int>(index->get()));
        }
        if (walls_ok) layer.walls.push_back(std::move(per_edge));
      }
      if (!walls_ok) {
        problem(where + ": walls: expected one list of wall indices (integers >= 0) per polygon, "
                        "got " + describe_node(*walls));
        ok = false;
      }
    }
    return ok;
  }

  // The layer's polygons of [x, y] vertices, each vertex read or reported; false when the
  // list is missing or any polygon or vertex is malformed.
  bool read_layer_polygons(const toml::table& table, const std::string& where,
                           SurfaceLayer& layer) {
    bool ok = true;
    const toml::node* polygons = table.get("polygons");
    if (polygons == nullptr) {
      problem(where + ": missing polygons (a list of polygons of [x, y] vertices, m)");
      return false;
    }
    const toml::array* polygon_array = polygons->as_array();
    if (polygon_array == nullptr) {
      problem(where + ": polygons: expected a list of polygons, got " + describe_node(*polygons));
      return false;
    }
    for (std::size_t p = 0; p < polygon_array->size(); ++p) {
      const toml::node& polygon_node = *polygon_array->get(p);
      const std::string polygon_where = where + ", polygon " + std::to_string(p + 1);
      const toml::array* vertices = polygon_node.as_array();
      if (vertices == nullptr) {
        problem(polygon_where + ": expected a list of [x, y] vertices, got " +
                describe_node(polygon_node));
        ok = false;
        continue;
      }
      Polygon polygon;
      for (std::size_t v = 0; v < vertices->size(); ++v) {
        const toml::node& vertex_node = *vertices->get(v);
        if (const auto vertex = read_point(vertex_node)) {
          polygon.push_back(*vertex);
        } else {
          problem(polygon_where + ", vertex " + std::to_string(v + 1) +
                  ": expected [x, y], two numbers (m), got " + describe_node(vertex_node));
          ok = false;
        }
      }
      layer.polygons.push_back(std::move(polygon));
    }
    return ok;
  }

  // One layer of a surface's layers list: its keys checked, its name, depth, walls and
  // polygons read into layer, each problem reported; false if there was one.
  bool read_layer(const toml::table& table, const std::string& where, SurfaceLayer& layer) {
    bool ok = check_layer_keys(table, where);
    if (const toml::node* name = table.get("name")) {
      if (const auto* text = name->as_string()) {
        layer.name = text->get();
      } else {
        problem(where + ": name: expected a string, got " + describe_node(*name));
        ok = false;
      }
    }
    ok = read_layer_depth(table, where, layer) && ok;
    ok = read_layer_walls(table, where, layer) && ok;
    ok = read_layer_polygons(table, where, layer) && ok;
    return ok;
  }

  void store(const KeySpec& spec, ConfigValue value, const std::string& source,
             const fs::path& base_dir) {
    if (spec.type == ValueType::kPath) {
      auto& text = std::get<std::string>(value);
      if (!text.empty()) text = fs::absolute(base_dir / fs::path(text)).lexically_normal().string();
    }
    if (spec.type == ValueType::kLayers) {
      const std::string prefix = spec.name() + "[";
      auto& by_key = sources_.by_key;
      for (auto it = by_key.lower_bound(prefix); it != by_key.end() && it->first.rfind(prefix, 0) == 0;) {
        it = by_key.erase(it);
      }
      for (std::size_t l = 0; l < layer_sources_.size(); ++l) {
        by_key[prefix + std::to_string(l) + "]"] = layer_sources_[l];
      }
    }
    spec.set(config_, value);
    sources_.by_key[spec.name()] = source;
  }

  Config& config_;
  ValueSources& sources_;
  std::vector<std::string> problems_;
  std::vector<std::string> layer_sources_;  // of the layers read last, for sources_
};

// slider.rail_file's design in place of the slider's size, layers, walls, taper, crown,
// camber, twist and points of interest; the problems when the configuration also sets one of
// those or the file is bad.
std::vector<std::string> apply_rail_file(Config& config, ValueSources& sources) {
  const std::string rail_key = "slider.rail_file";
  const std::string& path = config.slider.rail_file;
  std::vector<std::string> problems;
  for (const std::string& key : rail_file_keys()) {
    const auto set = sources.by_key.find(key);
    if (set == sources.by_key.end()) continue;
    problems.push_back(set->second + ": " + key + " is set, and so is " + rail_key + " = \"" +
                       path + "\" (" + sources.of(rail_key) + "), which gives it; set one of "
                       "them (`opshock import-rail` prints the design as TOML to edit)");
  }
  if (!problems.empty()) return problems;
  RailDesign design;
  try {
    design = read_rail_file(path);
  } catch (const RailFileError& error) {
    return {sources.of(rail_key) + ": " + rail_key + ": " + error.what()};
  }
  // The nominal point's default is the trailing-edge centre, of this slider.
  const bool move_nominal_point =
      sources.by_key.find("slider.nominal_point_m") == sources.by_key.end();
  apply_rail_design(std::move(design), config.slider, move_nominal_point);
  for (const std::string& key : rail_file_keys()) sources.by_key[key] = path;
  if (move_nominal_point) {
    sources.by_key["slider.nominal_point_m"] = "default: the trailing-edge centre of " + path;
  }
  return problems;
}

Config load(const std::optional<std::string>& toml_text, const std::string& source_name,
            const fs::path& base_dir, const std::vector<std::string>& overrides) {
  Config config = default_config();
  ValueSources sources;
  sources.fallback = "default";
  ConfigReader reader(config, sources);
  if (toml_text) {
    toml::table root;
    try {
      root = toml::parse(std::string_view(*toml_text), std::string_view(source_name));
    } catch (const toml::parse_error& error) {
      throw ConfigError(
          {location(error.source()) + ": TOML syntax error: " + std::string(error.description())});
    }
    reader.read_document(root, base_dir);
  }
  for (const std::string& assignment : overrides) reader.read_override(assignment);
  std::vector<std::string> problems = reader.take_problems();
  if (problems.empty() && !config.slider.rail_file.empty()) {
    problems = apply_rail_file(config, sources);
  }
  if (problems.empty()) problems = find_config_problems(config, sources);
  if (!problems.empty()) throw ConfigError(std::move(problems));
  return config;
}

}  // namespace

Config load_config(const std::optional<std::filesystem::path>& path,
                   const std::vector<std::string>& overrides) {
  if (!path) return load(std::nullopt, "", fs::path(), overrides);
  std::string text;
  try {
    text = read_input_file(*path, kConfigFile);
  } catch (const std::invalid_argument& error) {
    throw ConfigError({error.what()});
  }
  return load(std::move(text), path->string(), path->parent_path(), overrides);
}

Config load_config_from_text(std::string_view toml_text, std::string_view source_name,
                             const std::vector<std::string>& overrides) {
  return load(std::string(toml_text), std::string(source_name), fs::path(), overrides);
}

}  // namespace opshock
