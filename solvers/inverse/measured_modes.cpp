#include "solvers/inverse/measured_modes.hpp"

#include "core/csv_fields.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace opshock {
namespace {

const char* const kFamilies[] = {"bending", "torsion", "flexure bending", "flexure torsion"};
const char* const kOrdinalWords[] = {"first", "second",  "third",  "fourth", "fifth",
                                     "sixth", "seventh", "eighth", "ninth",  "tenth"};

// The shared CSV fields, each also without one pair of surrounding double quotes.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields = split_csv_fields(line);
  for (std::string& field : fields)
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
      field = trim_blanks(field.substr(1, field.size() - 2));
  return fields;
}

// The English suffix of ordinal n: "st" (1, 21, 101), "nd", "rd", "th" (4, 11, 12, 13, 111).
const char* ordinal_suffix(int n) {
  const int tens = n % 100, units = n % 10;
  return (tens >= 11 && tens <= 13) ? "th"
         : units == 1               ? "st"
         : units == 2               ? "nd"
         : units == 3               ? "rd"
                                    : "th";
}

// "1st", "2nd", "23rd", "11th" -> the number; 0 if `word` is no such ordinal.
int numeric_ordinal(const std::string& word) {
  std::size_t digits = 0;
  while (digits < word.size() && std::isdigit(static_cast<unsigned char>(word[digits]))) ++digits;
  if (digits == 0 || digits > 6 || word.size() != digits + 2) return 0;
  const int n = std::stoi(word.substr(0, digits));
  return n >= 1 && word.substr(digits) == ordinal_suffix(n) ? n : 0;
}

using Reporter = CsvErrorReporter;

std::string known_points() {
  std::string text;
  for (const std::string& p : suspension_shape_points()) text += (text.empty() ? "" : ", ") + p;
  return text;
}

}  // namespace

std::string to_string(const ModeCharacter& character) {
  const int n = character.ordinal;
  const std::string ordinal =
      n >= 1 && n <= 10 ? kOrdinalWords[n - 1] : std::to_string(n) + ordinal_suffix(n);
  return ordinal + " " + character.family;
}

std::optional<ModeCharacter> parse_mode_character(const std::string& text) {
  std::istringstream words(text);
  std::vector<std::string> tokens;
  for (std::string w; words >> w;) {
    std::transform(w.begin(), w.end(), w.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    tokens.push_back(w);
  }
  if (tokens.empty()) return std::nullopt;
  ModeCharacter character;
  character.ordinal = 0;
  std::size_t next = 0;
  for (int k = 0; k < 10; ++k)
    if (tokens[0] == kOrdinalWords[k]) character.ordinal = k + 1;
  if (character.ordinal == 0) character.ordinal = numeric_ordinal(tokens[0]);
  if (character.ordinal > 0) next = 1;
  std::string family;
  for (std::size_t i = next; i < tokens.size(); ++i) family += (i > next ? " " : "") + tokens[i];
  for (const char* known : kFamilies)
    if (family == known) {
      character.family = family;
      return character;
    }
  return std::nullopt;
}

bool MeasuredModes::has_shapes() const {
  return std::any_of(modes.begin(), modes.end(),
                     [](const MeasuredMode& m) { return !m.shape.empty(); });
}

const std::vector<std::string>& suspension_shape_points() {
  static const std::vector<std::string> points = {
      "dimple_z",          "slider_z",          "slider_pitch",          "slider_roll",
      "load_beam_root_z",  "load_beam_mid_z",   "load_beam_tip_z",       "load_beam_root_edge_z",
      "load_beam_mid_edge_z", "load_beam_tip_edge_z",
  };
  return points;
}

Eigen::RowVectorXd suspension_shape_point(const Suspension& suspension, const std::string& point) {
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(suspension.dofs());
  const SuspensionDofs& d = suspension.dof_indices();
  const std::pair<const char*, int> dofs[] = {{"dimple_z", d.dimple_z},
                                              {"slider_z", d.slider_z},
                                              {"slider_pitch", d.slider_pitch},
                                              {"slider_roll", d.slider_roll}};
  for (const auto& [name, dof] : dofs)
    if (point == name) {
      c[dof] = 1.0;
      return c;
    }
  const SuspensionParams& p = suspension.params();
  const std::pair<const char*, double> stations[] = {
      {"load_beam_root_", p.hinge_length_m},
      {"load_beam_mid_", p.hinge_length_m + 0.5 * p.load_beam_length_m},
      {"load_beam_tip_", p.hinge_length_m + p.load_beam_length_m},
  };
  for (const auto& [prefix, x_m] : stations) {
    const std::string stem(prefix);
    if (point != stem + "z" && point != stem + "edge_z") continue;
    const FrameModel& frame = suspension.frame();
    int nearest = 1;  // node 0 is the clamped base-plate edge
    for (int n = 1; n < frame.nodes(); ++n)
      if (std::abs(frame.position_m(n).x() - x_m) < std::abs(frame.position_m(nearest).x() - x_m))
        nearest = n;
    c[frame.dof_index(nearest, Dof::kUz)] = 1.0;
    // A rotation r_x about the axis lifts the +y edge by (width / 2) r_x.
    if (point == stem + "edge_z") c[frame.dof_index(nearest, Dof::kRx)] = 0.5 * p.load_beam_width_m;
    return c;
  }
  throw std::invalid_argument("suspension shape point \"" + point + "\" is unknown; known: " +
                              known_points());
}

namespace {

// The header row of a measured-modes file: each column's field position (-1: absent).
struct MeasuredModesHeader {
  std::vector<std::string> names;  // every column, in file order
  int line = 0;
  int frequency = -1, weight = -1, character = -1;
  std::vector<int> shape;  // per MeasuredModes::shape_points
};

// The header at line `number`; data.shape_points gets its shape columns.
MeasuredModesHeader read_header(const std::vector<std::string>& fields, int number,
                                const Reporter& report, MeasuredModes& data) {
  const std::vector<std::string>& points = suspension_shape_points();
  MeasuredModesHeader header;
  header.line = number;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const std::string& name = fields[f];
    if (std::find(header.names.begin(), header.names.end(), name) != header.names.end())
      report.fail_at(number, name, "appears twice in the header");
    const int column = static_cast<int>(f);
    if (name == "frequency_Hz") {
      header.frequency = column;
    } else if (name == "weight") {
      header.weight = column;
    } else if (name == "character") {
      header.character = column;
    } else if (std::find(points.begin(), points.end(), name) != points.end()) {
      header.shape.push_back(column);
      data.shape_points.push_back(name);
    } else {
      report.fail("line " + std::to_string(number) + " (header), field " +
                  std::to_string(f + 1) + ": unknown column \"" + name +
                  "\"; allowed: frequency_Hz (required), weight, character, and shape "
                  "values at " + known_points());
    }
    header.names.push_back(name);
  }
  if (header.frequency < 0)
    report.fail("line " + std::to_string(number) +
                " (header): the required column \"frequency_Hz\" is missing");
  return header;
}

// The shape values of the row at line `number`: none or all of the shape columns, not all zero.
std::vector<double> read_shape(const std::vector<std::string>& fields, int number,
                               const MeasuredModesHeader& header, const MeasuredModes& data,
                               const Reporter& report) {
  std::size_t given = 0;
  for (const int c : header.shape) given += fields[c].empty() ? 0 : 1;
  if (given != 0 && given != header.shape.size())
    report.fail("line " + std::to_string(number) + ": " + std::to_string(given) + " of " +
                std::to_string(header.shape.size()) +
                " shape values given; give all of them or none (no shape for this mode)");
  std::vector<double> shape;
  if (given == 0) return shape;
  double norm = 0.0;
  for (std::size_t k = 0; k < header.shape.size(); ++k) {
    shape.push_back(report.finite_number(number, data.shape_points[k], fields[header.shape[k]]));
    norm = std::max(norm, std::abs(shape.back()));
  }
  if (norm == 0.0)
    report.fail("line " + std::to_string(number) + ": the shape values are all zero");
  return shape;
}

// The mode of the row at line `number`, its ordinal not yet resolved; `character_text` gets
// its raw character cell, `line_of_frequency` its frequency (a duplicate is refused).
MeasuredMode read_mode(const std::vector<std::string>& fields, int number,
                       const MeasuredModesHeader& header, const MeasuredModes& data,
                       const Reporter& report, std::string& character_text,
                       std::map<double, int>& line_of_frequency) {
  if (fields.size() != header.names.size())
    report.fail("line " + std::to_string(number) + ": " + std::to_string(fields.size()) +
                " fields, the header (line " + std::to_string(header.line) + ") has " +
                std::to_string(header.names.size()));
  MeasuredMode mode;
  mode.line = number;
  mode.frequency_Hz = report.finite_number(number, "frequency_Hz", fields[header.frequency]);
  if (!(mode.frequency_Hz > 0.0))
    report.fail_at(number, "frequency_Hz", format_shortest(mode.frequency_Hz) + " must be > 0");
  const auto [same, fresh] = line_of_frequency.emplace(mode.frequency_Hz, number);
  if (!fresh)
    report.fail_at(number, "frequency_Hz",
                   format_shortest(mode.frequency_Hz) + " Hz duplicates line " +
                       std::to_string(same->second));
  if (header.weight >= 0) {
    mode.weight = report.finite_number(number, "weight", fields[header.weight]);
    if (!(mode.weight > 0.0))
      report.fail_at(number, "weight", format_shortest(mode.weight) + " must be > 0");
  }
  character_text = header.character >= 0 ? fields[header.character] : "";
  if (!character_text.empty()) {
    mode.character = parse_mode_character(character_text);
    if (!mode.character)
      report.fail_at(number, "character",
                     "\"" + character_text +
                         "\" is not a mode character; expected [ordinal] bending, torsion, "
                         "flexure bending or flexure torsion (e.g. \"first torsion\")");
  }
  mode.shape = read_shape(fields, number, header, data, report);
  return mode;
}

// Ordinals: a family without one takes the next of its family in ascending frequency; two
// modes of one character are refused (character_text: each mode's raw cell).
void resolve_ordinals(MeasuredModes& data, const std::vector<std::string>& character_text,
                      const Reporter& report) {
  std::vector<std::size_t> order(data.modes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return data.modes[a].frequency_Hz < data.modes[b].frequency_Hz;
  });
  std::map<std::string, int> highest;
  std::map<std::pair<std::string, int>, int> line_of;
  for (const std::size_t i : order) {
    MeasuredMode& mode = data.modes[i];
    if (!mode.character) continue;
    int& top = highest[mode.character->family];
    if (mode.character->ordinal == 0) mode.character->ordinal = top + 1;
    top = std::max(top, mode.character->ordinal);
    const auto key = std::make_pair(mode.character->family, mode.character->ordinal);
    const auto [it, fresh] = line_of.emplace(key, mode.line);
    if (!fresh)
      report.fail_at(mode.line, "character",
                     "\"" + character_text[i] + "\" is the " + to_string(*mode.character) +
                         ", as line " + std::to_string(it->second) +
                         "; each character names one mode");
  }
}

}  // namespace

MeasuredModes parse_measured_modes_csv(std::istream& file, const std::string& source) {
  std::istringstream in(read_input_text(file, source, kMeasuredModesFile));
  const Reporter report(source);
  MeasuredModes data;
  data.source = source;
  std::optional<MeasuredModesHeader> header;
  std::vector<std::string> character_text;  // per mode, the raw cell
  std::map<double, int> line_of_frequency;  // finds a duplicate in log time, not by a scan
  CsvLines lines(in);
  for (std::string content; lines.next(content);) {
    const std::vector<std::string> fields = split_fields(content);
    if (!header) {
      header = read_header(fields, lines.number(), report, data);
      continue;
    }
    character_text.emplace_back();
    data.modes.push_back(read_mode(fields, lines.number(), *header, data, report,
                                   character_text.back(), line_of_frequency));
  }
  if (!header) report.fail("empty: expected a header row with a frequency_Hz column");
  if (data.modes.empty())
    report.fail("no modes: the header (line " + std::to_string(header->line) +
                ") is not followed by a row");
  resolve_ordinals(data, character_text, report);
  return data;
}

MeasuredModes read_measured_modes_csv(const std::filesystem::path& path) {
  const std::string problem = input_file_problem(path);
  if (!problem.empty())
    throw std::invalid_argument(path.string() + ": cannot read the measured-modes file (" +
                                problem + ")");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open the measured-modes file");
  return parse_measured_modes_csv(in, path.string());
}

}  // namespace opshock
