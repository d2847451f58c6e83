#include "models/shock_pulse.hpp"

#include "core/csv_fields.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace opshock {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Checks a table; `where(i, column)` names row i (0-based), column 0 (time) or 1
// (acceleration) in messages, `prefix` the table.
void validate_table(const std::vector<double>& time_s, const std::vector<double>& acceleration_G,
                    const std::string& prefix,
                    const std::function<std::string(std::size_t, int)>& where) {
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]))
      throw std::invalid_argument(prefix + where(i, 0) + ": time " + format_shortest(time_s[i]) +
                                  " is not a finite number");
    if (!std::isfinite(acceleration_G[i]))
      throw std::invalid_argument(prefix + where(i, 1) + ": acceleration " +
                                  format_shortest(acceleration_G[i]) + " is not a finite number");
    if (i == 0 && time_s[0] < 0.0)
      throw std::invalid_argument(prefix + where(0, 0) + ": first time " +
                                  format_shortest(time_s[0]) +
                                  " is negative (the pulse starts at t >= 0)");
    if (i > 0 && !(time_s[i] > time_s[i - 1]))
      throw std::invalid_argument(prefix + where(i, 0) + ": time " + format_shortest(time_s[i]) +
                                  " does not exceed the previous row's " +
                                  format_shortest(time_s[i - 1]) +
                                  " (times must increase strictly)");
  }
  if (time_s.size() < 2)
    throw std::invalid_argument(prefix + "has " + std::to_string(time_s.size()) +
                                " data row(s); a tabulated pulse needs at least 2");
}

// Six significant digits, for describe().
std::string brief(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

ShockPulse::ShockPulse(ShockShape shape, double amplitude_G, double width_s)
    : shape_(shape), amplitude_G_(amplitude_G), width_s_(width_s) {
  if (shape == ShockShape::kTabulated)
    throw std::invalid_argument(
        "ShockPulse: shape \"tabulated\" takes a table (ShockPulse::tabulated or from_csv), not "
        "an amplitude and width");
  if (!std::isfinite(amplitude_G))
    throw std::invalid_argument("ShockPulse: amplitude_G = " + format_shortest(amplitude_G) +
                                " is not finite");
  if (!(width_s > 0.0) || !std::isfinite(width_s))
    throw std::invalid_argument("ShockPulse: width_s = " + format_shortest(width_s) +
                                " must be positive and finite");
}

ShockPulse ShockPulse::tabulated(std::vector<double> time_s, std::vector<double> acceleration_G,
                                 const std::string& source) {
  const std::string prefix = "shock table \"" + source + "\": ";
  if (time_s.size() != acceleration_G.size())
    throw std::invalid_argument(prefix + std::to_string(time_s.size()) + " times but " +
                                std::to_string(acceleration_G.size()) + " accelerations");
  validate_table(time_s, acceleration_G, prefix, [](std::size_t i, int column) {
    return "row " + std::to_string(i + 1) + ", column " + std::to_string(column + 1) +
           (column == 0 ? " (time_s)" : " (acceleration_G)");
  });
  ShockPulse pulse;
  pulse.shape_ = ShockShape::kTabulated;
  pulse.width_s_ = time_s.back() - time_s.front();
  pulse.amplitude_G_ =
      *std::max_element(acceleration_G.begin(), acceleration_G.end(),
                        [](double a, double b) { return std::abs(a) < std::abs(b); });
  pulse.table_time_s_ = std::move(time_s);
  pulse.table_acceleration_G_ = std::move(acceleration_G);
  pulse.source_ = source;
  return pulse;
}

ShockPulse ShockPulse::from_csv(const std::filesystem::path& file) {
  const std::string problem = input_file_problem(file);
  if (!problem.empty())
    throw std::invalid_argument("shock table \"" + file.string() + "\": cannot be read (" +
                                problem + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::invalid_argument("shock table \"" + file.string() +
                                "\": cannot be opened for reading");
  return parse_csv(in, file.string());
}

ShockPulse ShockPulse::parse_csv(std::istream& in, const std::string& source) {
  const std::string table = "shock table \"" + source + "\"";
  const std::string prefix = table + ": ";
  std::istringstream text(read_input_text(in, table, kShockTableFile));

  std::vector<std::string> names;  // the header's two column names
  std::vector<double> time_s, acceleration_G;
  std::vector<int> line_of_row;  // file line of each data row
  std::string line;
  int line_number = 0;
  while (std::getline(text, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim_blanks(line).empty()) continue;
    const std::vector<std::string> fields = split_csv_fields(line);
    const std::string row = "row " + std::to_string(line_number);
    if (names.empty()) {
      double ignored = 0.0;
      if (fields.size() >= 1 && parse_number(fields[0], ignored))
        throw std::invalid_argument(prefix + row + ", column 1: \"" + fields[0] +
                                    "\" is a number, but the first row must be the header "
                                    "(e.g. time_s,acceleration_G)");
      if (fields.size() != 2)
        throw std::invalid_argument(prefix + row + " (header): " + std::to_string(fields.size()) +
                                    " column(s); expected 2 (time_s,acceleration_G)");
      for (int c = 0; c < 2; ++c)
        if (fields[static_cast<std::size_t>(c)].empty())
          throw std::invalid_argument(prefix + row + ", column " + std::to_string(c + 1) +
                                      " (header): empty column name");
      names = fields;
      continue;
    }
    if (fields.size() < 2)
      throw std::invalid_argument(prefix + row + ", column 2 (" + names[1] +
                                  "): missing (each row needs time and acceleration)");
    if (fields.size() > 2)
      throw std::invalid_argument(prefix + row + ", column 3: extra column \"" + fields[2] +
                                  "\" (each row has exactly 2: " + names[0] + "," + names[1] + ")");
    double values[2] = {0.0, 0.0};
    for (std::size_t c = 0; c < 2; ++c) {
      const std::string column = ", column " + std::to_string(c + 1) + " (" + names[c] + ")";
      if (fields[c].empty()) throw std::invalid_argument(prefix + row + column + ": empty field");
      if (!parse_number(fields[c], values[c]))
        throw std::invalid_argument(prefix + row + column + ": \"" + fields[c] +
                                    "\" is not a number");
    }
    time_s.push_back(values[0]);
    acceleration_G.push_back(values[1]);
    line_of_row.push_back(line_number);
  }
  if (names.empty()) throw std::invalid_argument(prefix + "empty file (no header row)");
  validate_table(time_s, acceleration_G, prefix, [&](std::size_t i, int column) {
    return "row " + std::to_string(line_of_row[i]) + ", column " + std::to_string(column + 1) +
           " (" + names[static_cast<std::size_t>(column)] + ")";
  });
  return tabulated(std::move(time_s), std::move(acceleration_G), source);
}

double ShockPulse::inside_m_per_s2(double t_s) const {
  const double g = kStandardGravity_m_per_s2;
  const double peak = amplitude_G_ * g;
  const double T = width_s_;
  switch (shape_) {
    case ShockShape::kHalfSine:
      return peak * std::sin(kPi * t_s / T);
    case ShockShape::kHaversine: {
      const double s = std::sin(kPi * t_s / T);
      return peak * s * s;
    }
    case ShockShape::kSquare:
      return peak;
    case ShockShape::kTriangle:
      return t_s <= 0.5 * T ? peak * 2.0 * t_s / T : peak * 2.0 * (T - t_s) / T;
    case ShockShape::kTabulated: {
      const auto& t = table_time_s_;
      const auto& a = table_acceleration_G_;
      const auto above = std::upper_bound(t.begin(), t.end(), t_s);
      const std::size_t i = std::min<std::size_t>(
          static_cast<std::size_t>(std::max<std::ptrdiff_t>(above - t.begin() - 1, 0)),
          t.size() - 2);
      const double s = (t_s - t[i]) / (t[i + 1] - t[i]);
      return g * (a[i] + (a[i + 1] - a[i]) * s);
    }
  }
  return 0.0;
}

double ShockPulse::acceleration_m_per_s2(double t_s) const {
  if (!(t_s >= start_s() && t_s <= end_s())) return 0.0;
  return inside_m_per_s2(t_s);
}

double ShockPulse::acceleration_m_per_s2(double t_s, OneSided side) const {
  const bool inside = side == OneSided::kLeft ? (t_s > start_s() && t_s <= end_s())
                                              : (t_s >= start_s() && t_s < end_s());
  return inside ? inside_m_per_s2(t_s) : 0.0;
}

std::vector<double> ShockPulse::breakpoints_s() const {
  switch (shape_) {
    case ShockShape::kTriangle:
      return {0.0, 0.5 * width_s_, width_s_};
    case ShockShape::kTabulated:
      return table_time_s_;
    default:
      return {0.0, width_s_};
  }
}

std::vector<double> ShockPulse::step_boundaries_s() const {
  switch (shape_) {
    case ShockShape::kTabulated: {
      // The ends (jumps when the end values are not 0) and the kinks that matter: a dense
      // table of a smooth pulse would make every row a step boundary (a 200 000-row table:
      // 200 000 steps at least), though its slope changes by little at each row.
      const std::vector<double>& t = table_time_s_;
      const std::vector<double>& a = table_acceleration_G_;
      const std::size_t n = t.size();
      double peak = 0.0;
      for (double v : a) peak = std::max(peak, std::abs(v));
      const double slope_scale = peak / (t.back() - t.front());
      std::vector<double> kept{t.front()};
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const double before = (a[i] - a[i - 1]) / (t[i] - t[i - 1]);
        const double after = (a[i + 1] - a[i]) / (t[i + 1] - t[i]);
        if (std::abs(after - before) > kKinkSlopeFraction * slope_scale) kept.push_back(t[i]);
      }
      kept.push_back(t.back());
      return kept;
    }
    default:
      return breakpoints_s();
  }
}

double ShockPulse::start_s() const {
  return shape_ == ShockShape::kTabulated ? table_time_s_.front() : 0.0;
}

double ShockPulse::end_s() const {
  return shape_ == ShockShape::kTabulated ? table_time_s_.back() : width_s_;
}

bool ShockPulse::is_piecewise_linear() const {
  return shape_ == ShockShape::kSquare || shape_ == ShockShape::kTriangle ||
         shape_ == ShockShape::kTabulated;
}

double ShockPulse::velocity_change_m_per_s() const {
  const double area = amplitude_G_ * kStandardGravity_m_per_s2 * width_s_;
  switch (shape_) {
    case ShockShape::kHalfSine:
      return area * 2.0 / kPi;
    case ShockShape::kHaversine:
      return area * 0.5;
    case ShockShape::kSquare:
      return area;
    case ShockShape::kTriangle:
      return area * 0.5;
    case ShockShape::kTabulated: {
      double sum_G_s = 0.0;
      for (std::size_t i = 0; i + 1 < table_time_s_.size(); ++i)
        sum_G_s += 0.5 * (table_acceleration_G_[i] + table_acceleration_G_[i + 1]) *
                   (table_time_s_[i + 1] - table_time_s_[i]);
      return sum_G_s * kStandardGravity_m_per_s2;
    }
  }
  return 0.0;
}

std::string ShockPulse::describe() const {
  if (shape_ == ShockShape::kTabulated)
    return "tabulated pulse from " + source_ + ", " + std::to_string(table_time_s_.size()) +
           " points, " + brief(start_s() * 1e3) + " to " + brief(end_s() * 1e3) + " ms, peak " +
           brief(amplitude_G_) + " G";
  return to_string(shape_) + " pulse, " + brief(amplitude_G_) + " G, " + brief(width_s_ * 1e3) +
         " ms";
}

}  // namespace opshock
