// Writing a configuration as a commented TOML file, from the key registry: each section with
// its doc, each key preceded by "# doc; allowed: ...". Numbers use the shortest form that
// reads back to the same double, so load_config(config_to_toml(c)) == c.

#include "core/config.hpp"
#include "core/config_schema.hpp"
#include "core/number_format.hpp"
#include "core/output.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace opshock {
namespace {

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': quoted += "\\\""; break;
      case '\\': quoted += "\\\\"; break;
      case '\n': quoted += "\\n"; break;
      case '\t': quoted += "\\t"; break;
      case '\r': quoted += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* const hex = "0123456789abcdef";
          quoted += "\\u00";
          quoted += hex[(c >> 4) & 0xf];
          quoted += hex[c & 0xf];
        } else {
          quoted += c;
        }
    }
  }
  return quoted + "\"";
}

std::string toml_point(const Point2D& p) {
  return "[" + format_toml_float(p.x_m) + ", " + format_toml_float(p.y_m) + "]";
}

std::string toml_scalar(const KeySpec& spec, const ConfigValue& value) {
  switch (spec.type) {
    case ValueType::kReal:
      return format_toml_float(std::get<double>(value));
    case ValueType::kInteger:
      return std::to_string(std::get<std::int64_t>(value));
    case ValueType::kBoolean:
      return std::get<bool>(value) ? "true" : "false";
    case ValueType::kPath:
    case ValueType::kChoice:
      return toml_string(std::get<std::string>(value));
    case ValueType::kPoint:
      return toml_point(std::get<Point2D>(value));
    case ValueType::kLayers:
    case ValueType::kWalls:
    case ValueType::kLimiters:
      return {};  // written as [[section.key]] tables
    case ValueType::kPoints: {
      std::string text = "[";
      const auto& points = std::get<std::vector<Point2D>>(value);
      for (std::size_t i = 0; i < points.size(); ++i) text += (i ? ", " : "") + toml_point(points[i]);
      return text + "]";
    }
  }
  return {};
}

// Where to break `text` for a line of at most `width` characters: the last space outside
// brackets within the width (so "(0, 0.1]" stays whole), else the first one after it; npos
// when there is no such space.
std::size_t break_point(std::string_view text, std::size_t width) {
  std::size_t last_fit = std::string_view::npos;
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '(' || c == '[') ++depth;
    if ((c == ')' || c == ']') && depth > 0) --depth;
    if (c != ' ' || depth != 0) continue;
    if (i <= width) {
      last_fit = i;
    } else {
      return last_fit != std::string_view::npos ? last_fit : i;
    }
  }
  return text.size() > width ? last_fit : std::string_view::npos;
}

// "# text", wrapped into lines of at most kCommentWidth characters where possible; wrapped
// lines are indented two more than the text's own indent.
constexpr std::size_t kCommentWidth = 100;
void write_comment(std::ostream& out, std::string_view text) {
  const std::size_t indent = std::min(text.find_first_not_of(' '), std::size_t{8});
  const std::string continuation = "# " + std::string(indent + 2, ' ');
  std::string_view line_start = "# ";
  std::size_t width = kCommentWidth - line_start.size();
  while (text.size() > width) {
    const std::size_t cut = break_point(text, width);
    if (cut == std::string_view::npos || cut == 0) break;
    out << line_start << text.substr(0, cut) << "\n";
    text.remove_prefix(cut + 1);
    line_start = continuation;
    width = kCommentWidth - continuation.size();
  }
  out << line_start << text << "\n";
}

void write_layers(std::ostream& out, const KeySpec& spec,
                  const std::vector<SurfaceLayer>& layers) {
  out << "\n";
  write_comment(out, std::string(spec.doc) + ".");
  write_comment(out, "Layers in a file replace all default layers. Keys of each [[" +
                         spec.name() + "]] table:");
  for (const LayerKeySpec& key : layer_keys()) {
    write_comment(out, "  " + std::string(key.key) + ": " + std::string(key.doc));
  }
  if (layers.empty()) {
    out << spec.key << " = []\n";
    return;
  }
  for (const SurfaceLayer& layer : layers) {
    out << "\n[[" << spec.name() << "]]\n";
    if (!layer.name.empty()) out << "name = " << toml_string(layer.name) << "\n";
    if (layer.depth_plane.empty()) {
      out << "depth_m = " << format_toml_float(layer.depth_m) << "\n";
    } else {
      out << "depth_plane_m = [";
      for (std::size_t i = 0; i < layer.depth_plane.size(); ++i) {
        const DepthPoint& q = layer.depth_plane[i];
        out << (i == 0 ? "" : ", ") << "[" << format_toml_float(q.x_m) << ", "
            << format_toml_float(q.y_m) << ", " << format_toml_float(q.depth_m) << "]";
      }
      out << "]\n";
    }
    out << "polygons = [\n";
    for (const Polygon& polygon : layer.polygons) {
      out << "  [";
      for (std::size_t v = 0; v < polygon.size(); ++v) {
        out << (v == 0 ? "" : ", ") << toml_point(polygon[v]);
      }
      out << "],\n";
    }
    out << "]\n";
    if (!layer.walls.empty()) {
      out << "walls = [";
      for (std::size_t p = 0; p < layer.walls.size(); ++p) {
        out << (p == 0 ? "[" : ", [");
        for (std::size_t e = 0; e < layer.walls[p].size(); ++e) {
          out << (e == 0 ? "" : ", ") << layer.walls[p][e];
        }
        out << "]";
      }
      out << "]\n";
    }
  }
}

std::string toml_numbers(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : ", ") + format_toml_float(values[i]);
  }
  return text + "]";
}

void write_walls(std::ostream& out, const KeySpec& spec, const std::vector<WallProfile>& walls) {
  out << "\n";
  write_comment(out, std::string(spec.doc) + ". Keys of each [[" + spec.name() + "]] table:");
  for (const LayerKeySpec& key : wall_keys()) {
    write_comment(out, "  " + std::string(key.key) + ": " + std::string(key.doc));
  }
  if (walls.empty()) {
    out << spec.key << " = []\n";
    return;
  }
  for (const WallProfile& wall : walls) {
    out << "\n[[" << spec.name() << "]]\n";
    out << "distances_m = " << toml_numbers(wall.distances_m) << "\n";
    out << "depths_m = " << toml_numbers(wall.depths_m) << "\n";
  }
}

void write_limiters(std::ostream& out, const KeySpec& spec,
                    const std::vector<LimiterConfig>& limiters) {
  out << "\n";
  write_comment(out, std::string(spec.doc) + ". Keys of each [[" + spec.name() + "]] table:");
  for (const LayerKeySpec& key : limiter_keys())
    write_comment(out, "  " + std::string(key.key) + ": " + std::string(key.doc));
  if (limiters.empty()) {
    out << spec.key << " = []\n";
    return;
  }
  for (const LimiterConfig& l : limiters) {
    out << "\n[[" << spec.name() << "]]\n";
    out << "name = " << toml_string(l.name) << "\n";
    out << "x_m = " << format_toml_float(l.x_m) << "\n";
    out << "y_m = " << format_toml_float(l.y_m) << "\n";
    out << "clearance_m = " << format_toml_float(l.clearance_m) << "\n";
    out << "stiffness_N_per_m = " << format_toml_float(l.stiffness_N_per_m) << "\n";
    out << "restitution = " << format_toml_float(l.restitution) << "\n";
  }
}

bool is_table_array(ValueType type) {
  return type == ValueType::kLayers || type == ValueType::kWalls ||
         type == ValueType::kLimiters;
}

}  // namespace

namespace {

void write_section(std::ostream& out, const Config& config, const SectionSpec& section) {
  out << "\n";
  write_comment(out, section.doc);
  out << "[" << section.name << "]\n";
  // Plain keys first: after a [[section.key]] table, later keys would belong to that table.
  for (const KeySpec& spec : config_keys()) {
    if (spec.section != section.name || is_table_array(spec.type)) continue;
    write_comment(out, std::string(spec.doc) + "; allowed: " + spec.allowed());
    if (&spec == find_config_key("slider", "rail_file") && !config.slider.rail_file.empty()) {
      // The design is written out as the keys below, so the file stands alone (and reads
      // back: a rail_file beside those keys would be refused).
      write_comment(out, "The slider below was read from " + config.slider.rail_file + ".");
      out << spec.key << " = \"\"\n";
      continue;
    }
    out << spec.key << " = " << toml_scalar(spec, spec.get(config)) << "\n";
  }
  // Empty arrays of tables next, as `key = []`, then the tables (after which a plain key
  // would belong to the last table).
  for (const bool empty : {true, false}) {
    for (const KeySpec& spec : config_keys()) {
      if (spec.section != section.name || !is_table_array(spec.type)) continue;
      const ConfigValue value = spec.get(config);
      if (spec.type == ValueType::kLayers) {
        const auto& layers = std::get<std::vector<SurfaceLayer>>(value);
        if (layers.empty() == empty) write_layers(out, spec, layers);
      } else if (spec.type == ValueType::kLimiters) {
        const auto& limiters = std::get<std::vector<LimiterConfig>>(value);
        if (limiters.empty() == empty) write_limiters(out, spec, limiters);
      } else {
        const auto& walls = std::get<std::vector<WallProfile>>(value);
        if (walls.empty() == empty) write_walls(out, spec, walls);
      }
    }
  }
}

}  // namespace

std::string config_to_toml(const Config& config) {
  std::ostringstream out;
  write_comment(out, "opshock configuration (TOML). SI units; every key carries its unit in its "
                     "name and comment.");
  write_comment(out, "Every key is optional: an omitted key keeps the value shown by `opshock "
                     "print-default`");
  write_comment(out, "(the embedded default case, a 1-inch drive with a femto slider). Override "
                     "any key with");
  write_comment(out, "--set section.key=value.");
  for (const SectionSpec& section : config_sections()) write_section(out, config, section);
  return out.str();
}

std::string config_section_to_toml(const Config& config, std::string_view section) {
  for (const SectionSpec& s : config_sections()) {
    if (s.name != section) continue;
    std::ostringstream out;
    write_section(out, config, s);
    return out.str();
  }
  throw std::invalid_argument("config_section_to_toml: no section " + std::string(section));
}

void write_config_toml(const std::filesystem::path& path, const Config& config) {
  write_text_file_atomically(path, config_to_toml(config));
}

}  // namespace opshock
