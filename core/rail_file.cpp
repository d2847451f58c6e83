// The CML Air rail.dat reader (core/rail_file.hpp): the file's lines read as Fortran's
// list-directed READ reads them, each value checked as it is read (a message names the line
// the value stands on), each rail's polygon checked once its vertices are read.

#include "core/rail_file.hpp"

#include "core/config_schema.hpp"
#include "core/config_validation.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"
#include "core/polygon.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <system_error>
#include <utility>

namespace opshock {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A ramp's first three vertices count as collinear when the sine of the angle at the first
// between the other two lies below this: rail.dat numbers carry 6 to 9 significant digits,
// so across a line closer than that the plane would be set by the round-off of the values.
constexpr double kCollinearSine = 1e-6;

struct Line {
  std::string_view text;  // without the line end (LF or CR LF)
  int number = 0;         // 1-based
};

// One value of a read: its text as written and the line it stands on. A null value (nothing
// between two commas) has empty text; "/" is Fortran's end of a read.
struct Value {
  std::string_view text;
  int line = 0;
};

// What a read is, for its messages.
struct ReadSpec {
  std::string where;  // leads every message about its values: "rail 2, vertex 3"
  std::string what;   // the read when none of it is there: "the npoints istep line of rail 2"
  std::function<std::string(std::size_t)> value;  // value i: "the y coordinate (m)"
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const std::size_t next = end == std::string_view::npos ? text.size() : end + 1;
    if (end == std::string_view::npos) end = text.size();
    if (end > start && text[end - 1] == '\r') --end;
    lines.push_back({text.substr(start, end - start), static_cast<int>(lines.size()) + 1});
    start = next;
  }
  return lines;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

bool is_blank_line(std::string_view text) {
  return std::all_of(text.begin(), text.end(), is_blank);
}

// The values of one line as list-directed input splits them: separated by blanks, tabs or a
// comma (blanks around it included); a comma at the start of the line or right after another
// comma gives a null value; a '/' ends the line's values.
std::vector<std::string_view> line_values(std::string_view line) {
  std::vector<std::string_view> values;
  bool after_separator_comma = true;  // a comma here stands after nothing: a null value
  std::size_t i = 0;
  while (i < line.size()) {
    const char c = line[i];
    if (is_blank(c)) {
      ++i;
    } else if (c == ',') {
      if (after_separator_comma) values.emplace_back();
      after_separator_comma = true;
      ++i;
    } else if (c == '/') {
      values.push_back(line.substr(i, 1));
      break;
    } else {
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i]) && line[i] != ',' && line[i] != '/') ++i;
      values.push_back(line.substr(start, i - start));
      after_separator_comma = false;
    }
  }
  return values;
}

// A Fortran real: a decimal number whose exponent letter may also be D or d (1.5D-6).
std::optional<double> fortran_real(std::string_view text) {
  std::string e_form(text);
  std::replace_if(
      e_form.begin(), e_form.end(), [](char c) { return c == 'd' || c == 'D'; }, 'e');
  double value = 0.0;
  if (!parse_number(e_form, value)) return std::nullopt;
  return value;
}

// A Fortran integer: optional sign and digits only ("3", "+3"; "3.0" is a real).
bool is_integer_text(std::string_view text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.remove_prefix(1);
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// How a value that is not what a read needs reads in a message.
std::string describe_got(std::string_view text) {
  if (text.empty()) {
    return "an empty value between commas (a Fortran null value, which keeps an earlier value; "
           "write every value)";
  }
  if (text == "/")
    return "'/' (which ends a Fortran read early, keeping earlier values; write every value)";
  std::string got = "'" + std::string(text) + "'";
  if (text.find('*') != std::string_view::npos)
    got += " (repeat counts r*c are not read; write the values out)";
  return got;
}

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// The range the configuration allows slider.KEY (core/config_schema.cpp): what the reader
// accepts, the configuration the design goes into must accept too.
const NumberRange& slider_key_range(std::string_view key) {
  return find_config_key("slider", key)->range;
}

std::string slider_rectangle_text(double length_m, double width_m) {
  return "[0, " + format_shortest(length_m) + "] x [0, " + format_shortest(width_m) + "] m";
}

// `value` clamped onto [0, limit] when it lies within kSliderOutlineTolerance_m of it;
// nullopt farther out.
std::optional<double> onto_slider(double value, double limit) {
  if (!(value >= -kSliderOutlineTolerance_m && value <= limit + kSliderOutlineTolerance_m)) {
    return std::nullopt;
  }
  return std::clamp(value, 0.0, limit);
}

// The file's lines with a read position: reads as Fortran's READ(unit, *) makes them.
class ListDirectedText {
 public:
  ListDirectedText(std::string_view text, std::string source)
      : lines_(split_lines(text)), source_(std::move(source)) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw RailFileError(source_ + ":" + std::to_string(line) + ": " + message);
  }

  // "truncated: WHERE: expected EXPECTED after line N", N the last line.
  [[noreturn]] void fail_truncated(const std::string& where, const std::string& expected) const {
    const std::string head =
        "truncated: " + (where.empty() ? "" : where + ": ") + "expected " + expected;
    if (lines_.empty()) fail(1, head + " (the file is empty)");
    fail(lines_.back().number, head + " after line " + std::to_string(lines_.back().number));
  }

  // Skips `count` lines whatever they hold.
  void skip_lines(std::size_t count, const std::string& what) {
    if (lines_.size() - next_ < count) fail_truncated("", what);
    next_ += count;
  }

  // The next `count` values, from the next line on (a blank line holds none); what the last
  // line used holds beyond them is dropped.
  std::vector<Value> read(std::size_t count, const ReadSpec& spec) {
    std::vector<Value> values;
    while (values.size() < count) {
      if (next_ == lines_.size()) {
        if (values.empty()) fail_truncated("", spec.what);
        fail_truncated(spec.where, spec.value(values.size()));
      }
      const Line& line = lines_[next_++];
      for (std::string_view text : line_values(line.text)) {
        if (values.size() == count) break;
        values.push_back({text, line.number});
      }
    }
    return values;
  }

  // The next line as it stands, or nullopt at the end of the file.
  std::optional<Line> next_line() {
    if (next_ == lines_.size()) return std::nullopt;
    return lines_[next_++];
  }

  // A finite real, or the error "WHERE: expected NAME, got 'TEXT'".
  double real(const Value& value, const std::string& where, const std::string& name) const {
    const std::optional<double> number = fortran_real(value.text);
    if (!number)
      fail(value.line, where + ": expected " + name + ", got " + describe_got(value.text));
    if (!std::isfinite(*number)) {
      fail(value.line, where + ": " + name + " is " + quoted(value.text) + ", not a finite number");
    }
    // A subnormal value: the slider geometry's planes through it underflow, and their
    // round-off tolerance with them (a wall depth of 4.9e-324 m gives -4.9e-324 m, refused).
    if (*number != 0.0 && std::abs(*number) < std::numeric_limits<double>::min()) {
      fail(value.line, where + ": " + name + " is " + quoted(value.text) +
                           ", a subnormal number (nonzero but below " +
                           format_shortest(std::numeric_limits<double>::min()) +
                           " in magnitude), too small to compute with; write 0 instead");
    }
    return *number;
  }

  // An integer written as one ("3.0" is refused), within int.
  int integer(const Value& value, const std::string& where, const std::string& name) const {
    if (!is_integer_text(value.text)) {
      fail(value.line,
           where + ": expected " + name + " (an integer), got " + describe_got(value.text));
    }
    std::string_view digits = value.text;
    if (digits[0] == '+') digits.remove_prefix(1);
    int number = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), number);
    if (error != std::errc() || end != digits.data() + digits.size()) {
      fail(value.line, where + ": " + name + " = " + std::string(value.text) + " is out of range");
    }
    return number;
  }

 private:
  std::vector<Line> lines_;
  std::size_t next_ = 0;  // the line the next read starts at
  std::string source_;
};

// One rail's polygon as read, with the line of each vertex for messages.
struct RailOutline {
  Polygon polygon;
  std::vector<int> walls;       // per edge
  std::vector<int> lines;       // per vertex
  std::vector<int> wall_lines;  // per edge: the line of its wall index
  int header_line = 0;          // the npoints istep line
};

std::string edge_text(std::size_t edge, std::size_t vertices) {
  return "edge " + std::to_string(edge + 1) + "-" + std::to_string((edge + 1) % vertices + 1);
}

class RailParser {
 public:
  RailParser(std::string_view text, std::string_view source) : in_(text, std::string(source)) {}

  RailDesign parse() {
    in_.skip_lines(2, "two header lines (item 1)");
    read_size();
    const auto [rails, walls] = read_counts();
    wall_count_ = walls;
    design_.layers.push_back({"base recess", 0.0, {base_rectangle()}, {}, {}});
    for (int k = 1; k <= rails; ++k) design_.layers.push_back(read_rail(k));
    if (wall_count_ > 0) read_walls();
    read_taper_and_base_recess();
    read_crown_camber_twist();
    read_points_of_interest();
    refuse_trailing_content();
    return std::move(design_);
  }

 private:
  static ReadSpec spec(std::string where, std::string what, std::vector<std::string> names) {
    return {std::move(where), std::move(what),
            [names = std::move(names)](std::size_t i) { return names.at(i); }};
  }

  Polygon base_rectangle() const {
    const double l = design_.length_m, w = design_.width_m;
    return {{0.0, 0.0}, {l, 0.0}, {l, w}, {0.0, w}};
  }

  std::string thickness_text() const {
    return "the slider thickness zl = " + format_shortest(design_.thickness_m) + " m";
  }

  // A recess: >= 0 and shallower than the slider is thick.
  double depth(const Value& value, const std::string& where, const std::string& name) const {
    const double depth_m = in_.real(value, where, name);
    if (!(depth_m >= 0.0 && depth_m < design_.thickness_m)) {
      in_.fail(value.line, where + ": " + name + " = " + std::string(value.text) +
                               " must be at least 0 and less than " + thickness_text());
    }
    return depth_m;
  }

  // Item 2.
  void read_size() {
    const std::string where = "slider size (item 2)";
    const std::vector<std::string> names = {"the slider length xl (m)", "the slider width yl (m)",
                                            "the slider thickness zl (m)"};
    const std::vector<Value> values = in_.read(3, spec(where, "the xl yl zl line (item 2)", names));
    double* const fields[] = {&design_.length_m, &design_.width_m, &design_.thickness_m};
    const char* const keys[] = {"length_m", "width_m", "thickness_m"};
    for (std::size_t i = 0; i < 3; ++i) {
      *fields[i] = in_.real(values[i], where, names[i]);
      if (!(*fields[i] > 0.0)) {
        in_.fail(values[i].line, where + ": " + names[i] + " = " + std::string(values[i].text) +
                                     " must be positive");
      }
      const NumberRange& range = slider_key_range(keys[i]);
      if (!range.contains(*fields[i])) {
        in_.fail(values[i].line, where + ": " + names[i] + " = " + std::string(values[i].text) +
                                     " is out of range; slider." + keys[i] + " allows " +
                                     range.describe() + " m");
      }
    }
    // The base rectangle is a polygon of the slider geometry: its sides longer, its area
    // larger than check_vertex_tolerance allows.
    constexpr double tol = kSliderOutlineTolerance_m;
    for (std::size_t i = 0; i < 2; ++i) {
      if (!(*fields[i] > tol)) {
        in_.fail(values[i].line, where + ": " + names[i] + " = " + std::string(values[i].text) +
                                     " must be more than " + format_shortest(tol) +
                                     " m, the distance within which vertices on the slider "
                                     "are one");
      }
    }
    if (!(design_.length_m * design_.width_m > tol * tol)) {
      in_.fail(values[1].line, where + ": the slider's area xl * yl = " +
                                   format_shortest(design_.length_m * design_.width_m) +
                                   " m^2 must be more than (" + format_shortest(tol) + " m)^2");
    }
  }

  // Item 3: the numbers of rails and of wall profiles.
  std::pair<int, int> read_counts() {
    const std::string where = "counts (item 3)";
    const std::vector<std::string> names = {"the number of rails numRails",
                                            "the number of wall profiles numWalls"};
    const std::vector<Value> values =
        in_.read(2, spec(where, "the numRails numWalls line (item 3)", names));
    int counts[2] = {};
    for (std::size_t i = 0; i < 2; ++i) {
      counts[i] = in_.integer(values[i], where, names[i]);
      if (counts[i] < 0) {
        in_.fail(values[i].line,
                 where + ": " + names[i] + " = " + std::string(values[i].text) + " must be >= 0");
      }
    }
    return {counts[0], counts[1]};
  }

  // Item 4, one rail: its outline, then its step depth or its ramp's three depths.
  SurfaceLayer read_rail(int k) {
    const std::string where = "rail " + std::to_string(k);
    const std::vector<std::string> names = {"the number of vertices npoints",
                                            "the step flag istep"};
    const std::vector<Value> head =
        in_.read(2, spec(where, "the npoints istep line of " + where + " (item 4)", names));
    const int vertices = in_.integer(head[0], where, names[0]);
    if (vertices < 3) {
      in_.fail(head[0].line, where + ": " + names[0] + " = " + std::string(head[0].text) +
                                 "; a polygon needs at least 3 vertices");
    }
    const int istep = in_.integer(head[1], where, names[1]);
    const RailOutline outline = read_outline(where, vertices, head[0].line);
    check_polygon(where, outline);

    SurfaceLayer layer{"rail " + std::to_string(k), 0.0, {outline.polygon}, {}, {}};
    if (std::any_of(outline.walls.begin(), outline.walls.end(), [](int w) { return w != 0; })) {
      layer.walls = {outline.walls};
    }
    if (istep != 0) {
      const std::vector<Value> step = in_.read(
          1,
          spec(where, "the recess depth line of " + where + " (item 4)", {"the recess depth (m)"}));
      layer.depth_m = depth(step[0], where, "the recess depth (m)");
    } else {
      check_ramp_vertices(where, outline);
      refuse_ramp_walls(where, outline);
      layer.depth_plane = read_ramp_depths(where, outline);
    }
    return layer;
  }

  RailOutline read_outline(const std::string& rail, int vertices, int header_line) {
    RailOutline outline;
    outline.header_line = header_line;
    const std::vector<std::string> names = {"the x coordinate (m)", "the y coordinate (m)",
                                            "the wall index"};
    for (int i = 1; i <= vertices; ++i) {
      const std::string where = rail + ", vertex " + std::to_string(i);
      const std::vector<Value> values =
          in_.read(3, spec(where, "the x y wallindex line of " + where + " (item 4)", names));
      const double x = in_.real(values[0], where, names[0]);
      const double y = in_.real(values[1], where, names[1]);
      const int wall = in_.integer(values[2], where, names[2]);
      const std::optional<double> x_on = onto_slider(x, design_.length_m);
      const std::optional<double> y_on = onto_slider(y, design_.width_m);
      if (!x_on || !y_on) {
        const Value& off = x_on ? values[1] : values[0];
        in_.fail(off.line, where + ": (" + std::string(values[0].text) + ", " +
                               std::string(values[1].text) + ") lies outside the slider " +
                               slider_rectangle_text(design_.length_m, design_.width_m) +
                               " (tolerance " + format_shortest(kSliderOutlineTolerance_m) + " m)");
      }
      if (wall < 0 || wall > wall_count_) {
        in_.fail(values[2].line, where + ": the wall index = " + std::string(values[2].text) +
                                     " must lie in [0, " + std::to_string(wall_count_) +
                                     "] (0 a vertical edge, 1..numWalls = " +
                                     std::to_string(wall_count_) + " a wall profile)");
      }
      outline.polygon.push_back({*x_on, *y_on});
      outline.walls.push_back(wall);
      outline.lines.push_back(values[0].line);
      outline.wall_lines.push_back(values[2].line);
    }
    return outline;
  }

  // find_polygon_defect's verdict, at the line of the vertex that shows it (the rail's
  // npoints istep line when the whole polygon does).
  void check_polygon(const std::string& rail, const RailOutline& outline) const {
    const Polygon& polygon = outline.polygon;
    const std::optional<PolygonDefect> defect = find_polygon_defect(polygon);
    const std::size_t n = polygon.size();
    if (!defect) {
      check_vertex_tolerance(rail, outline);
      return;
    }
    using Kind = PolygonDefect::Kind;
    switch (defect->kind) {
      case Kind::kTooFewVertices:
        in_.fail(outline.header_line,
                 rail + " has " + std::to_string(n) + " vertices; a polygon needs at least 3");
      case Kind::kRepeatedVertex: {
        // Vertex `second` repeats `first`; when it is vertex 1, the last repeats it.
        const std::size_t repeat = defect->second == 0 ? defect->first : defect->second;
        const std::size_t original = defect->second == 0 ? 0 : defect->first;
        in_.fail(
            outline.lines[repeat],
            rail + ", vertex " + std::to_string(repeat + 1) + " repeats vertex " +
                std::to_string(original + 1) +
                (defect->second == 0 ? " (do not close the polygon by repeating its first vertex)"
                                     : ""));
      }
      case Kind::kSelfIntersecting: {
        const bool folds_back = defect->second == (defect->first + 1) % n;
        // At the start of the later edge: the shared vertex of an edge folding back.
        in_.fail(outline.lines[defect->second],
                 rail + " is self-intersecting: " +
                     (folds_back ? edge_text(defect->second, n) + " folds back along " +
                                       edge_text(defect->first, n)
                                 : edge_text(defect->first, n) + " crosses " +
                                       edge_text(defect->second, n)) +
                     " (vertices counted from 1)");
      }
      case Kind::kZeroArea:
        in_.fail(outline.header_line, rail + " has zero area (all its vertices on one line)");
    }
  }

  // What the slider geometry's rules (kSliderGeometryPolygonRules) refuse besides the
  // default rules' defects: a vertex within the outline tolerance of the next, an area within
  // its square of zero.
  void check_vertex_tolerance(const std::string& rail, const RailOutline& outline) const {
    const Polygon& polygon = outline.polygon;
    const std::optional<PolygonDefect> defect =
        find_polygon_defect(polygon, kSliderGeometryPolygonRules);
    if (!defect) return;
    constexpr double tol = kSliderGeometryPolygonRules.vertex_tolerance_m;
    if (defect->kind == PolygonDefect::Kind::kRepeatedVertex) {
      // Vertex `second` is within the tolerance of `first`; when it is vertex 1, the last is.
      const std::size_t later = defect->second == 0 ? defect->first : defect->second;
      const std::size_t other = defect->second == 0 ? 0 : defect->first;
      in_.fail(outline.lines[later],
               rail + ", vertex " + std::to_string(later + 1) + " lies within " +
                   format_shortest(tol) + " m of vertex " + std::to_string(other + 1) +
                   " (on the slider, vertices that close are one; drop one of them)");
    }
    // The default rules refused every other defect but a tiny area.
    in_.fail(outline.header_line,
             rail + " has an area of " + format_shortest(std::abs(signed_area_m2(polygon))) +
                 " m^2, not more than (" + format_shortest(tol) + " m)^2: zero on the slider");
  }

  void check_ramp_vertices(const std::string& rail, const RailOutline& outline) const {
    const Point2D& a = outline.polygon[0];
    const Point2D& b = outline.polygon[1];
    const Point2D& c = outline.polygon[2];
    const double abx = b.x_m - a.x_m, aby = b.y_m - a.y_m;
    const double acx = c.x_m - a.x_m, acy = c.y_m - a.y_m;
    const double cross = abx * acy - aby * acx;
    const double lengths = std::hypot(abx, aby) * std::hypot(acx, acy);
    if (!(std::abs(cross) > kCollinearSine * lengths)) {
      in_.fail(outline.header_line,
               rail +
                   " is a ramp (istep = 0) whose first three vertices are collinear; give "
                   "istep != 0 or reorder its vertices");
    }
    // The configuration's test (depth_plane_coefficients): the triangle must also not be
    // tiny against the slider, or its plane is too uncertain.
    const std::vector<DepthPoint> flat = {{a.x_m, a.y_m, 0.0}, {b.x_m, b.y_m, 0.0},
                                          {c.x_m, c.y_m, 0.0}};
    if (!depth_plane_coefficients(flat, design_.length_m, design_.width_m)) {
      in_.fail(outline.header_line,
               rail + " is a ramp (istep = 0) whose first three vertices span a triangle of " +
                   format_shortest(0.5 * std::abs(cross)) +
                   " m^2, too small against the slider's " +
                   format_shortest(design_.length_m * design_.width_m) +
                   " m^2 to set the ramp's plane (at least 5e-10 of it); give istep != 0 or "
                   "reorder its vertices");
    }
  }

  // The configuration carries sloped walls on a step's edges only.
  void refuse_ramp_walls(const std::string& rail, const RailOutline& outline) const {
    const std::size_t n = outline.walls.size();
    for (std::size_t e = 0; e < n; ++e) {
      if (outline.walls[e] == 0) continue;
      in_.fail(outline.wall_lines[e],
               rail + ", vertex " + std::to_string(e + 1) + ": the wall index = " +
                   std::to_string(outline.walls[e]) + " puts a sloped wall on " +
                   edge_text(e, n) + " of a ramp (istep = 0); opshock models sloped walls on "
                   "a step's edges only (give 0, or istep != 0)");
    }
  }

  // The three depths, then the plane through them checked at every vertex as the
  // configuration checks it (>= 0 and less than the thickness, computed as
  // depth_plane_coefficients gives it): at the line of the depth of vertices 1-3, else of
  // the vertex.
  std::vector<DepthPoint> read_ramp_depths(const std::string& rail, const RailOutline& outline) {
    const Polygon& polygon = outline.polygon;
    const std::vector<std::string> names = {"the recess depth at vertex 1 (m)",
                                            "the recess depth at vertex 2 (m)",
                                            "the recess depth at vertex 3 (m)"};
    const std::vector<Value> values =
        in_.read(3, spec(rail, "the ramp depths line of " + rail + " (item 4)", names));
    std::vector<DepthPoint> plane;
    for (std::size_t i = 0; i < 3; ++i) {
      plane.push_back({polygon[i].x_m, polygon[i].y_m, depth(values[i], rail, names[i])});
    }
    // Not collinear: check_ramp_vertices. Below 0 by more than the round-off
    // find_surface_problems allows (a depth of 0 comes back as -1e-23 m or so).
    const DepthPlaneCoefficients c =
        *depth_plane_coefficients(plane, design_.length_m, design_.width_m);
    const double round_off = depth_plane_round_off_m(c, design_.length_m, design_.width_m);
    for (std::size_t v = 0; v < polygon.size(); ++v) {
      const double d = c.at_origin_m + c.slope_x * polygon[v].x_m + c.slope_y * polygon[v].y_m;
      if (d >= -round_off && d < design_.thickness_m) continue;
      in_.fail(v < 3 ? values[v].line : outline.lines[v],
               rail + ", vertex " + std::to_string(v + 1) + ": the ramp's depth there, " +
                   format_shortest(d) + " m, must be at least 0 and less than " +
                   thickness_text() + " (the plane through the depths at vertices 1-3)");
    }
    return plane;
  }

  // Item 5: the point counts, then per wall its distances and depths.
  void read_walls() {
    const std::string where = "wall profiles (item 5)";
    const auto count_name = [](std::size_t i) {
      return "the number of points of wall " + std::to_string(i + 1);
    };
    const std::size_t walls = static_cast<std::size_t>(wall_count_);
    const std::vector<Value> counts = in_.read(
        walls, {where, "the line of the wall profiles' point counts (item 5)", count_name});
    std::vector<int> points;
    for (std::size_t i = 0; i < walls; ++i) {
      points.push_back(in_.integer(counts[i], where, count_name(i)));
      if (points.back() < 2) {
        in_.fail(counts[i].line, where + ": " + count_name(i) + " = " +
                                     std::string(counts[i].text) + " must be at least 2");
      }
    }
    for (std::size_t i = 0; i < walls; ++i) {
      design_.walls.push_back(read_wall("wall " + std::to_string(i + 1), points[i]));
    }
  }

  WallProfile read_wall(const std::string& wall, int points) {
    const std::size_t n = static_cast<std::size_t>(points);
    const auto distance_name = [](std::size_t j) {
      return "distance " + std::to_string(j + 1) + " (m)";
    };
    const auto depth_name = [](std::size_t j) {
      return "the depth at distance " + std::to_string(j + 1) + " (m)";
    };
    WallProfile profile;
    const std::vector<Value> distances =
        in_.read(n, {wall, "the distances line of " + wall + " (item 5)", distance_name});
    for (std::size_t j = 0; j < n; ++j) {
      const double d = in_.real(distances[j], wall, distance_name(j));
      if (j == 0 && !(d >= 0.0)) {
        in_.fail(distances[j].line, wall + ": " + distance_name(j) + " = " +
                                        std::string(distances[j].text) + " must be >= 0");
      }
      if (j > 0 && !(d > profile.distances_m.back())) {
        in_.fail(distances[j].line,
                 wall + ": " + distance_name(j) + " = " + std::string(distances[j].text) +
                     " must be greater than distance " + std::to_string(j) + " = " +
                     std::string(distances[j - 1].text) + " (the distances increase)");
      }
      // Beyond the diagonal a wall has left the slider; there the slider geometry's
      // clipping of its strips fails on round-off (a wall 1e308 m wide).
      const double diagonal_m = std::hypot(design_.length_m, design_.width_m);
      if (!(d <= diagonal_m)) {
        in_.fail(distances[j].line, wall + ": " + distance_name(j) + " = " +
                                        std::string(distances[j].text) +
                                        " must not exceed the slider's diagonal "
                                        "sqrt(xl^2 + yl^2) = " +
                                        format_shortest(diagonal_m) +
                                        " m (no point of the slider lies farther from an edge)");
      }
      profile.distances_m.push_back(d);
    }
    const std::vector<Value> depths =
        in_.read(n, {wall, "the depths line of " + wall + " (item 5)", depth_name});
    for (std::size_t j = 0; j < n; ++j)
      profile.depths_m.push_back(depth(depths[j], wall, depth_name(j)));
    return profile;
  }

  // Item 6.
  void read_taper_and_base_recess() {
    const std::string where = "taper and base recess (item 6)";
    const std::vector<std::string> names = {"the taper length xt (m)", "the taper angle ht (rad)",
                                            "the base recess rebase (m)"};
    const std::vector<Value> values =
        in_.read(3, spec(where, "the xt ht rebase line (item 6)", names));
    const double length_m = in_.real(values[0], where, names[0]);
    if (!(length_m >= 0.0 && length_m <= design_.length_m)) {
      in_.fail(values[0].line, where + ": " + names[0] + " = " + std::string(values[0].text) +
                                   " must lie in [0, xl = " + format_shortest(design_.length_m) +
                                   "]");
    }
    const double angle_rad = in_.real(values[1], where, names[1]);
    if (!(angle_rad >= 0.0 && angle_rad < 0.5 * kPi)) {
      in_.fail(values[1].line, where + ": " + names[1] + " = " + std::string(values[1].text) +
                                   " must be at least 0 and less than pi/2");
    }
    if ((length_m > 0.0) != (angle_rad > 0.0)) {
      in_.fail(values[1].line, where + ": " + names[0] + " = " + std::string(values[0].text) +
                                   " and " + names[1] + " = " + std::string(values[1].text) +
                                   ": a taper needs both > 0, no taper both 0");
    }
    constexpr double tol = kSliderOutlineTolerance_m;
    if (length_m > 0.0 && !(length_m > tol && length_m * design_.width_m > tol * tol)) {
      in_.fail(values[0].line, where + ": " + names[0] + " = " + std::string(values[0].text) +
                                   " is a taper too short to place on the slider (at most " +
                                   format_shortest(tol) + " m, or xt * yl at most (" +
                                   format_shortest(tol) + " m)^2); give 0 0 for no taper");
    }
    if (!(length_m * angle_rad < design_.thickness_m)) {
      in_.fail(values[1].line, where + ": the taper's depth at the leading edge xt * ht = " +
                                   format_shortest(length_m * angle_rad) + " m must be less than " +
                                   thickness_text());
    }
    design_.taper_length_m = length_m;
    design_.taper_angle_rad = angle_rad;
    design_.layers.front().depth_m = depth(values[2], where, names[2]);
  }

  // Item 7.
  void read_crown_camber_twist() {
    const std::string where = "crown, camber, twist (item 7)";
    const std::vector<std::string> names = {"the crown (m)", "the camber (m)", "the twist (m)"};
    const std::vector<Value> values =
        in_.read(3, spec(where, "the crown camber twist line (item 7)", names));
    double* const fields[] = {&design_.crown_m, &design_.camber_m, &design_.twist_m};
    const char* const keys[] = {"crown_m", "camber_m", "twist_m"};
    for (std::size_t i = 0; i < 3; ++i) {
      *fields[i] = in_.real(values[i], where, names[i]);
      const NumberRange& range = slider_key_range(keys[i]);
      if (!range.contains(*fields[i])) {
        in_.fail(values[i].line, where + ": " + names[i] + " = " + std::string(values[i].text) +
                                     " is out of range; slider." + keys[i] + " allows " +
                                     range.describe() + " m");
      }
      if (!(std::abs(*fields[i]) <= design_.thickness_m)) {
        in_.fail(values[i].line, where + ": " + names[i] + " = " + std::string(values[i].text) +
                                     " must not exceed " + thickness_text() + " in magnitude");
      }
    }
  }

  // Item 8: a line of x and a line of y, as many values each; none when the file ends (or
  // only blank lines follow) after item 7.
  void read_points_of_interest() {
    const std::optional<Line> x_line = in_.next_line();
    if (!x_line) return;
    const std::optional<Line> y_line = in_.next_line();
    if (!y_line) {
      if (is_blank_line(x_line->text)) return;
      in_.fail_truncated("", "the y line of the points of interest (item 8)");
    }
    const std::vector<double> x = point_coordinates(*x_line, "x", design_.length_m);
    const std::vector<double> y = point_coordinates(*y_line, "y", design_.width_m);
    if (x.size() != y.size()) {
      in_.fail(y_line->number, "points of interest (item 8): the y line holds " +
                                   std::to_string(y.size()) + " values but the x line (line " +
                                   std::to_string(x_line->number) + ") holds " +
                                   std::to_string(x.size()) + "; give one x and one y per point");
    }
    for (std::size_t i = 0; i < x.size(); ++i) design_.points_of_interest_m.push_back({x[i], y[i]});
  }

  // The values of one line of item 8, each on [0, limit_m] (clamped within the tolerance).
  std::vector<double> point_coordinates(const Line& line, const std::string& axis,
                                        double limit_m) const {
    std::vector<double> coordinates;
    const std::string name = "the " + axis + " coordinate (m)";
    for (std::string_view text : line_values(line.text)) {
      const std::string where = "point of interest " + std::to_string(coordinates.size() + 1);
      const Value value{text, line.number};
      const std::optional<double> on = onto_slider(in_.real(value, where, name), limit_m);
      if (!on) {
        in_.fail(line.number, where + ": " + axis + " = " + std::string(text) +
                                  " lies outside the slider's [0, " + format_shortest(limit_m) +
                                  "] m (tolerance " + format_shortest(kSliderOutlineTolerance_m) +
                                  " m)");
      }
      coordinates.push_back(*on);
    }
    return coordinates;
  }

  void refuse_trailing_content() {
    while (const std::optional<Line> line = in_.next_line()) {
      if (is_blank_line(line->text)) continue;
      in_.fail(line->number,
               "content after the points of interest (item 8) is not supported: opshock reads no "
               "user-defined geometry regions; remove these lines");
    }
  }

  ListDirectedText in_;
  RailDesign design_;
  int wall_count_ = 0;
};

}  // namespace

RailDesign parse_rail_text(std::string_view text, std::string_view source_name) {
  return RailParser(text, source_name).parse();
}

RailDesign read_rail_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::string text;
  try {
    text = read_input_file(path, kRailFile);
  } catch (const std::invalid_argument& error) {
    throw RailFileError(error.what());
  }
  return parse_rail_text(text, source);
}

}  // namespace opshock
