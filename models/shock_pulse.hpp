#pragma once
// The shock pulse a(t) (DESIGN.md 1, 2.6): the acceleration whose body force +m a(t) z-hat every
// mass in the base (casing) frame feels. So a positive pulse pulls the head away from the disk;
// the casing itself accelerates by -a(t) z-hat. The pulse starts at t = 0 and is 0 outside its
// support; 1 G = kStandardGravity_m_per_s2.
//
// Shapes of amplitude A (G) and width T (s), on 0 <= t <= T:
//   half_sine  A g sin(pi t / T)                                  integral A g T 2/pi
//   haversine  A g sin^2(pi t / T) = A g (1 - cos(2 pi t / T)) / 2  integral A g T / 2
//   square     A g                                                integral A g T
//   triangle   A g 2t/T up to T/2, A g 2(T - t)/T after           integral A g T / 2
//   tabulated  piecewise linear through (t_i, a_i) on t_0 <= t <= t_last, 0 outside; times
//              strictly increasing from t_0 >= 0, accelerations in G.
// Values at the ends of the support are those of the formula (closed interval), so the square
// pulse is A g at t = 0 and t = T; the one-sided limits are available for exact time stepping.

#include "core/config_enums.hpp"

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace opshock {

inline constexpr double kStandardGravity_m_per_s2 = 9.80665;  // 1 G

// Which one-sided limit of a piecewise-smooth function at a point.
enum class OneSided { kLeft, kRight };

class ShockPulse {
 public:
  // An analytic shape (not kTabulated). Throws std::invalid_argument naming the bad value:
  // tabulated shape, amplitude not finite, width not positive and finite.
  ShockPulse(ShockShape shape, double amplitude_G, double width_s);

  // A tabulated pulse through (time_s[i], acceleration_G[i]). Throws std::invalid_argument
  // naming `source` (e.g. "table") and the row (1-based) of the first bad entry: sizes differ,
  // fewer than 2 rows, a value not finite, first time negative, times not strictly increasing.
  static ShockPulse tabulated(std::vector<double> time_s, std::vector<double> acceleration_G,
                              const std::string& source = "table");

  // A tabulated pulse from a CSV file: one header row of two column names (e.g.
  // "time_s,acceleration_G"), then one "time,acceleration" row per point. Fields may be padded
  // with blanks; blank lines are skipped; CRLF line ends are accepted. Throws
  // std::invalid_argument naming the file, the row (its line number, header = 1) and the column
  // (1-based and its header name) for: an unreadable file, a missing or numeric header, a
  // missing or extra column, a field that is not a number or not finite, fewer than 2 rows, a
  // negative first time, times not strictly increasing.
  // The table's bytes are limited to kShockTableFile.max_bytes (core/input_file.hpp).
  static ShockPulse from_csv(const std::filesystem::path& file);
  // The same from a stream; `source` names it in messages and in describe().
  static ShockPulse parse_csv(std::istream& in, const std::string& source);

  // a(t) (m/s^2); 0 before the start and after the end.
  double acceleration_m_per_s2(double t_s) const;
  // The one-sided limit lim a(t +- eps) (m/s^2); differs from the value only at the jumps of
  // the pulse (square: at 0 and T; tabulated: at its ends when the end values are not 0).
  double acceleration_m_per_s2(double t_s, OneSided side) const;

  // Start, end and every kink of a(t), ascending, no duplicates: half-sine, haversine and
  // square {0, T}; triangle {0, T/2, T}; tabulated every table time. Between two consecutive
  // breakpoints a(t) is smooth (a polynomial or sinusoid).
  std::vector<double> breakpoints_s() const;

  // The breakpoints an error-controlled time stepper must step onto: breakpoints_s() for the
  // analytic shapes; for a table its first and last times and each table time where the slope
  // changes by more than kKinkSlopeFraction of (largest |a|) / (table duration). The kinks
  // dropped are those of a densely sampled smooth pulse (each row a small change of slope),
  // which the step-size control resolves like any curvature, instead of one step per row.
  std::vector<double> step_boundaries_s() const;
  static constexpr double kKinkSlopeFraction = 0.05;

  double start_s() const;  // 0, or the first table time
  double end_s() const;    // T, or the last table time

  // True when a(t) is linear between consecutive breakpoints (square, triangle, tabulated):
  // a forcing sampled at the breakpoints is then exact, curved shapes need finer sampling.
  bool is_piecewise_linear() const;

  // The velocity change of the pulse, the integral of a(t) dt (m/s), exact for every shape.
  double velocity_change_m_per_s() const;

  // One line for logs and summaries, e.g. "half_sine pulse, 200 G, 0.5 ms" or
  // "tabulated pulse from pulse.csv, 41 points, 0 to 0.6 ms, peak -250 G".
  std::string describe() const;

  ShockShape shape() const { return shape_; }
  // The amplitude A; for a tabulated pulse the table value of largest magnitude.
  double amplitude_G() const { return amplitude_G_; }
  // The width T; for a tabulated pulse end_s() - start_s().
  double width_s() const { return width_s_; }

 private:
  ShockPulse() = default;
  // The formula of the shape at a time inside its closed support.
  double inside_m_per_s2(double t_s) const;

  ShockShape shape_ = ShockShape::kHalfSine;
  double amplitude_G_ = 0.0;
  double width_s_ = 0.0;
  std::vector<double> table_time_s_;  // tabulated only
  std::vector<double> table_acceleration_G_;
  std::string source_;  // where the table came from (for describe())
};

}  // namespace opshock
