#include "tests/fuzz/fuzz_targets.hpp"

#include "core/config.hpp"
#include "core/config_error.hpp"
#include "core/config_schema.hpp"
#include "core/number_format.hpp"
#include "core/rail_file.hpp"
#include "models/modal_import.hpp"
#include "models/shock_pulse.hpp"
#include "models/slider_geometry.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/inverse/measured_modes.hpp"
#include "tests/fuzz/mutator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace opshock::fuzz {
namespace {

const std::string kSource(kFuzzSource);

void require(bool condition, const std::string& what) {
  if (!condition) throw InvariantViolation(what);
}

std::string number(double value) { return format_shortest(value); }

// Relative slack of a bound checked on computed doubles (a few roundings).
constexpr double kRoundingSlack = 8.0 * std::numeric_limits<double>::epsilon();

// ----- config: load_config_from_text, documented error ConfigError -------------------------

// Accepted: a Config that validate_config accepts and that config_to_toml writes and
// load_config_from_text reads back equal (config.hpp: "reads back to an equal Config").
Outcome run_config(const std::string& input) {
  Config config;
  try {
    config = load_config_from_text(input, kSource);
  } catch (const ConfigError& error) {
    return {Verdict::kRejected, error.what()};
  }
  try {
    validate_config(config);
  } catch (const ConfigError& error) {
    throw InvariantViolation(std::string("accepted, but validate_config rejects it: ") +
                             error.what());
  }
  const std::string written = config_to_toml(config);
  Config reread;
  try {
    reread = load_config_from_text(written, "round trip");
  } catch (const ConfigError& error) {
    throw InvariantViolation(std::string("config_to_toml's text is rejected: ") + error.what());
  }
  require(reread == config, "config_to_toml's text reads back to a different Config");
  return {};
}

std::vector<std::string> config_dictionary() {
  std::vector<std::string> tokens = common_tokens();
  for (const char* t : {"[[", "]]", "[", "]", "=", " = ", "\"\"\"", "'''", "'", "{", "}", "{ }",
                        "[ ]", ".", "true", "false", "1979-05-27T07:32:00Z", "07:32:00",
                        "1979-05-27", "0b101", "0o17", "0xDEADBEEF", "1_000", "\\u0000",
                        "\\U0010FFFF", "\\x", "\\", "a.b.c", "\"key\"", "[[slider.layers]]",
                        "[[slider.layers.polygons]]", "depth_m = 1e-6\n",
                        "polygons = [[[0.0, 0.0], [1e-4, 0.0], [0.0, 1e-4]]]\n",
                        "name = \"x\"\n", "[1e-3, 3e-4]", "[[0, 0], [1, 1]]"})
    tokens.emplace_back(t);
  for (const SectionSpec& section : config_sections())
    tokens.push_back("[" + std::string(section.name) + "]\n");
  for (const KeySpec& spec : config_keys()) {
    tokens.push_back(std::string(spec.key) + " = ");
    tokens.push_back(spec.name());
  }
  return tokens;
}

// ----- shock_table: ShockPulse::parse_csv, documented error std::invalid_argument ----------

// Accepted (shock_pulse.hpp): a tabulated pulse of >= 2 finite, strictly increasing times from
// t_0 >= 0, its breakpoints those times; a(t) 0 outside, and inside, being linear
// interpolation, within the largest table magnitude A (when A g is a finite m/s^2);
// |velocity change| <= A g width.
void check_pulse(const ShockPulse& pulse) {
  require(pulse.shape() == ShockShape::kTabulated, "the shape is not tabulated");
  const std::vector<double> t = pulse.breakpoints_s();
  require(t.size() >= 2, "fewer than 2 breakpoints");
  require(std::isfinite(t.front()) && t.front() >= 0.0, "first time " + number(t.front()));
  for (std::size_t i = 1; i < t.size(); ++i)
    require(std::isfinite(t[i]) && t[i] > t[i - 1],
            "breakpoint " + std::to_string(i) + " = " + number(t[i]) + " after " +
                number(t[i - 1]));
  require(pulse.start_s() == t.front() && pulse.end_s() == t.back(), "start/end differ from the "
          "breakpoints");
  require(pulse.width_s() == t.back() - t.front(), "width_s is not end - start");
  const double amplitude = pulse.amplitude_G();
  require(std::isfinite(amplitude), "amplitude_G = " + number(amplitude));
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  require(pulse.acceleration_m_per_s2(std::nextafter(t.front(), -kInfinity)) == 0.0,
          "a(t) is not 0 before the start");
  require(pulse.acceleration_m_per_s2(std::nextafter(t.back(), kInfinity)) == 0.0,
          "a(t) is not 0 after the end");
  const double bound = std::abs(amplitude) * kStandardGravity_m_per_s2;
  if (!std::isfinite(bound)) return;  // m/s^2 beyond double: a(t) is not comparable
  const double limit = bound * (1.0 + kRoundingSlack);
  const auto check_at = [&](double time_s) {
    for (const double a : {pulse.acceleration_m_per_s2(time_s),
                           pulse.acceleration_m_per_s2(time_s, OneSided::kLeft),
                           pulse.acceleration_m_per_s2(time_s, OneSided::kRight)})
      require(std::abs(a) <= limit, "a(" + number(time_s) + ") = " + number(a) +
                                        " m/s^2 exceeds the table's largest " + number(bound));
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    check_at(t[i]);
    if (i + 1 < t.size()) check_at(t[i] + 0.5 * (t[i + 1] - t[i]));
  }
  const double width_bound = bound * pulse.width_s();
  const double dv = pulse.velocity_change_m_per_s();
  if (std::isfinite(width_bound))
    require(std::abs(dv) <= width_bound * (1.0 + kRoundingSlack),
            "velocity change " + number(dv) + " m/s exceeds A g width = " + number(width_bound));
}

Outcome run_shock_table(const std::string& input) {
  std::istringstream in(input);
  try {
    check_pulse(ShockPulse::parse_csv(in, kSource));
  } catch (const std::invalid_argument& error) {
    return {Verdict::kRejected, error.what()};
  }
  return {};
}

std::vector<std::string> shock_table_dictionary() {
  std::vector<std::string> tokens = common_tokens();
  for (const char* t : {"time_s,acceleration_G\n", "time_s", "acceleration_G", "0,0\n",
                        "1e-4,100\n", "2e-4,-1e5\n", "1e-4,1e-4\n"})
    tokens.emplace_back(t);
  return tokens;
}

// ----- modal_csv: parse_suspension_modal_csv, documented error std::invalid_argument -------

// Accepted (modal_import.hpp): >= 1 mode, every value finite, frequencies > 0 and strictly
// ascending, damping in [0, 1); suspension_modal_csv writes text that reads back equal.
void check_modal(const SuspensionModalData& data) {
  require(!data.modes.empty(), "no modes");
  require(data.source == kSource, "source \"" + data.source + "\"");
  for (std::size_t m = 0; m < data.modes.size(); ++m) {
    const SuspensionModeData& mode = data.modes[m];
    for (const double value : {mode.frequency_Hz, mode.damping_ratio, mode.dimple_z,
                               mode.slider_z, mode.slider_pitch, mode.slider_roll,
                               mode.participation_z})
      require(std::isfinite(value), "mode " + std::to_string(m) + ": value " + number(value));
    require(mode.load_beam_z.size() == data.load_beam_points.size(),
            "mode " + std::to_string(m) + ": one load-beam value per load_beam_z@ column");
    for (const double value : mode.load_beam_z)
      require(std::isfinite(value), "mode " + std::to_string(m) + ": value " + number(value));
    require(mode.frequency_Hz > 0.0, "frequency " + number(mode.frequency_Hz));
    require(m == 0 || mode.frequency_Hz > data.modes[m - 1].frequency_Hz,
            "frequencies do not ascend at mode " + std::to_string(m));
    require(mode.damping_ratio >= 0.0 && mode.damping_ratio < 1.0,
            "damping " + number(mode.damping_ratio));
  }
  std::istringstream written(suspension_modal_csv(data));
  SuspensionModalData reread;
  try {
    reread = parse_suspension_modal_csv(written, kSource);
  } catch (const std::invalid_argument& error) {
    throw InvariantViolation(std::string("suspension_modal_csv's text is rejected: ") +
                             error.what());
  }
  require(reread.modes.size() == data.modes.size(), "the written file has another mode count");
  require(reread.load_beam_points == data.load_beam_points,
          "the written file has other load_beam_z@ columns");
  for (std::size_t m = 0; m < data.modes.size(); ++m) {
    const SuspensionModeData& a = data.modes[m];
    const SuspensionModeData& b = reread.modes[m];
    require(a.frequency_Hz == b.frequency_Hz && a.damping_ratio == b.damping_ratio &&
                a.dimple_z == b.dimple_z && a.slider_z == b.slider_z &&
                a.slider_pitch == b.slider_pitch && a.slider_roll == b.slider_roll &&
                a.participation_z == b.participation_z && a.load_beam_z == b.load_beam_z,
            "mode " + std::to_string(m) + " reads back different");
  }
}

Outcome run_modal_csv(const std::string& input) {
  std::istringstream in(input);
  try {
    check_modal(parse_suspension_modal_csv(in, kSource));
  } catch (const std::invalid_argument& error) {
    return {Verdict::kRejected, error.what()};
  }
  return {};
}

std::vector<std::string> modal_csv_dictionary() {
  std::vector<std::string> tokens = common_tokens();
  std::string header;
  for (const std::string& column : suspension_modal_columns()) {
    tokens.push_back(column);
    header += (header.empty() ? "" : ",") + column;
  }
  tokens.push_back(header + "\n");
  tokens.emplace_back("299.9,0.02,-820.0,-820.0,1.003e5,-608.3,-1.817e-3\n");
  tokens.emplace_back("0.99999999999999989");
  return tokens;
}

// ----- measured_modes: parse_measured_modes_csv, documented error std::invalid_argument ----

// Accepted (measured_modes.hpp): >= 1 mode; shape points known and distinct; frequencies
// finite, > 0, distinct; weights finite and > 0; characters of a known family with an
// ordinal >= 1, one mode each, and written by to_string as text that parses back the same;
// shapes empty or one finite value per point, not all zero; lines ascending.
void check_measured(const MeasuredModes& data) {
  require(!data.modes.empty(), "no modes");
  const std::vector<std::string>& known = suspension_shape_points();
  const std::set<std::string> points(data.shape_points.begin(), data.shape_points.end());
  require(points.size() == data.shape_points.size(), "a shape point appears twice");
  for (const std::string& point : data.shape_points)
    require(std::find(known.begin(), known.end(), point) != known.end(),
            "unknown shape point \"" + point + "\"");
  std::set<double> frequencies;
  std::set<std::pair<std::string, int>> characters;
  int previous_line = 0;
  for (const MeasuredMode& mode : data.modes) {
    const std::string where = "line " + std::to_string(mode.line) + ": ";
    require(mode.line > previous_line, where + "lines do not ascend");
    previous_line = mode.line;
    require(std::isfinite(mode.frequency_Hz) && mode.frequency_Hz > 0.0,
            where + "frequency " + number(mode.frequency_Hz));
    require(frequencies.insert(mode.frequency_Hz).second, where + "duplicate frequency");
    require(std::isfinite(mode.weight) && mode.weight > 0.0,
            where + "weight " + number(mode.weight));
    if (mode.character) {
      const ModeCharacter& c = *mode.character;
      require(c.ordinal >= 1, where + "ordinal " + std::to_string(c.ordinal));
      require(characters.emplace(c.family, c.ordinal).second, where + "character twice");
      const std::string text = to_string(c);
      const auto parsed = parse_mode_character(text);
      require(parsed && *parsed == c, where + "to_string gives \"" + text +
                                          "\", which does not parse back to the same character");
    }
    require(mode.shape.empty() || mode.shape.size() == data.shape_points.size(),
            where + "shape of " + std::to_string(mode.shape.size()) + " values");
    double largest = 0.0;
    for (const double value : mode.shape) {
      require(std::isfinite(value), where + "shape value " + number(value));
      largest = std::max(largest, std::abs(value));
    }
    require(mode.shape.empty() || largest > 0.0, where + "an all-zero shape");
  }
}

Outcome run_measured_modes(const std::string& input) {
  std::istringstream in(input);
  try {
    check_measured(parse_measured_modes_csv(in, kSource));
  } catch (const std::invalid_argument& error) {
    return {Verdict::kRejected, error.what()};
  }
  return {};
}

std::vector<std::string> measured_modes_dictionary() {
  std::vector<std::string> tokens = common_tokens();
  for (const char* t : {"frequency_Hz", "weight", "character", "bending", "torsion",
                        "flexure bending", "flexure torsion", "first", "second", "tenth",
                        "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd",
                        "101st", "111th", "999999th", "1000000th", "0th", "FIRST  Torsion",
                        "\"first torsion\"", "frequency_Hz,weight,character\n", "300,1,bending\n"})
    tokens.emplace_back(t);
  for (const std::string& point : suspension_shape_points()) tokens.push_back(point);
  return tokens;
}

// ----- rail_file: parse_rail_text, documented error RailFileError --------------------------

// Accepted (rail_file.hpp): the design in the default configuration's slider
// (apply_rail_design, as slider.rail_file puts it there) is a Config that validate_config
// accepts, whose SliderGeometry builds (but for a wall wider than its corners allow, which
// only the built geometry tells and the CLI refuses as bad input: config_from_options), and
// that config_to_toml writes and load_config_from_text reads back equal: the reader accepts
// nothing that the configuration then refuses.
Outcome run_rail_file(const std::string& input) {
  RailDesign design;
  try {
    design = parse_rail_text(input, kSource);
  } catch (const RailFileError& error) {
    return {Verdict::kRejected, error.what()};
  }
  Config config = default_config();
  apply_rail_design(std::move(design), config.slider, true);
  try {
    validate_config(config);
  } catch (const ConfigError& error) {
    throw InvariantViolation(std::string("validate_config rejects the design: ") +
                             error.what());
  }
  try {
    const SliderGeometry slider(slider_geometry_params(config));
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    if (what.find("more than the corners of that edge allow") == std::string::npos)
      throw InvariantViolation("the slider geometry refuses the design: " + what);
  }
  const std::string written = config_to_toml(config);
  Config reread;
  try {
    reread = load_config_from_text(written, "round trip");
  } catch (const ConfigError& error) {
    throw InvariantViolation(std::string("config_to_toml's text is rejected: ") + error.what());
  }
  require(reread == config, "config_to_toml's text reads back to a different Config");
  return {};
}

std::vector<std::string> rail_file_dictionary() {
  std::vector<std::string> tokens = common_tokens();
  for (const char* t :
       {" ", ", ", ",", "/", "3*0", "D", "d-6", "E", "+0", "0 ", "1 ", "2 ", "3 ", "4 ", "0\n",
        "1\n", "0 0\n", "1 0\n", "0 1\n", "1 1\n", "2 1\n", "3 1\n", "4 0\n", "4 1\n",
        "0.0 0.0 0\n", "0.0 0.0 1\n", "1e-3 0.0 0\n", "1e-3 1e-3 0\n", "0.0 1e-3 2\n",
        "0.0 0.0 0.0\n", "0.0 1e-6\n", "0.0 5e-6 10e-6\n", "0.0 1e-6 2e-6\n",
        "0.85e-3 0.70e-3 0.23e-3\n", "1e-3 1e-3 0.2e-3\n", "0.05e-3 0.01 2.3e-6\n",
        "25e-9 2.5e-9 0.0\n", "0.85e-3\n", "0.35e-3\n", "0.85e-3", "0.70e-3", "0.23e-3",
        "0.25e-3", "0.18e-6", "2.3e-6", "1e-6", "-1e-6", "1.000001e-6", "1D-6", "10e-3",
        "1.0000001e-2", "1e-2", "1e-12", "2e-12", "5e-13", "-5e-13", "1e-15", "1e-20",
        "1.5707963267948966", "1.5707963", "0.01", "1D-2", "0.3e-3", "3e-4", "1.25e-3"})
    tokens.emplace_back(t);
  return tokens;
}

}  // namespace

const std::vector<FuzzTarget>& fuzz_targets() {
  static const std::vector<FuzzTarget> targets = {
      {"config", "load_config_from_text", run_config, config_dictionary},
      {"shock_table", "ShockPulse::parse_csv", run_shock_table, shock_table_dictionary},
      {"modal_csv", "parse_suspension_modal_csv", run_modal_csv, modal_csv_dictionary},
      {"measured_modes", "parse_measured_modes_csv", run_measured_modes,
       measured_modes_dictionary},
      {"rail_file", "parse_rail_text", run_rail_file, rail_file_dictionary},
  };
  return targets;
}

const FuzzTarget* find_fuzz_target(std::string_view name) {
  for (const FuzzTarget& target : fuzz_targets())
    if (target.name == name) return &target;
  return nullptr;
}

}  // namespace opshock::fuzz
