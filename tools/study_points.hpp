#pragma once
// The points of a parameter study: `--vary KEY=SPEC` parsed (SPEC a range START:STOP:STEP, a
// list a,b,c, or with --samples a distribution normal(mean,std) / uniform(a,b)), the full grid
// of several varied keys or a seeded Monte-Carlo sample of them, and the points' folder names.
// Bad specs throw SpecError naming what is wrong; the caller names the spec.

#include "core/config_schema.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock::cli {

struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// More points than this is almost surely a mistyped step (e.g. 0:600:0.1).
inline constexpr std::size_t kMaxStudyPoints = 1000;

// The values of "START:STOP:STEP" (START + k STEP for k = 0, 1, ... while not past STOP,
// computed from k so no rounding accumulates; STOP is included when it lies on the grid within
// 1e-9 of a step) or of a comma list "-200,200,500"; ascending, no duplicates, at most
// kMaxStudyPoints. `noun` names one value in messages ("level", "value").
std::vector<double> parse_values(const std::string& spec, const std::string& noun);

struct Variation {
  enum class Kind { kValues, kNormal, kUniform };
  std::string text;      // "KEY=SPEC" as given
  std::string key;       // "section.key"
  const KeySpec* spec = nullptr;
  Kind kind = Kind::kValues;
  std::vector<double> values;  // kValues
  double a = 0.0, b = 0.0;     // normal(mean a, std b) or uniform on [a, b)
};

// "KEY=SPEC": KEY any real or integer config key (an integer key takes integer values only and
// no distribution), each value within the key's allowed range.
Variation parse_variation(const std::string& text);

// The full grid of the variations (the first varies slowest): one row of values per point.
std::vector<std::vector<double>> grid_points(const std::vector<Variation>& variations);

// `samples` points drawn with a 64-bit Mersenne Twister seeded with `seed` (the same on every
// machine: the uniform and the normal draws are computed here, not by the standard library's
// distributions): for each point, each variation in order. A draw outside its key's allowed
// range is a SpecError (nothing is clamped).
std::vector<std::vector<double>> sample_points(const std::vector<Variation>& variations,
                                               std::size_t samples, std::uint64_t seed);

// A point's folder name: its values in order as KEY<sign>VALUE joined by '_', KEY the key's
// name without its section (with it, if two varied keys share a name), e.g.
// "amplitude_G+200_width_s+0.0005"; a sample's name starts with its number ("s0007_...") and
// shows 6 significant digits (study.csv holds the exact values).
std::string point_name(const std::vector<Variation>& variations, const std::vector<double>& values,
                       std::size_t sample_number = 0);

}  // namespace opshock::cli
