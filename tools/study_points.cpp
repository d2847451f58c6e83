#include "tools/study_points.hpp"

#include "core/config.hpp"
#include "core/config_error.hpp"
#include "core/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace opshock::cli {

namespace {

double parse_finite(const std::string& text, const std::string& what) {
  double value = 0.0;
  if (!parse_number(text, value) || !std::isfinite(value))
    throw SpecError(what + " \"" + text + "\" is not a finite number");
  return value == 0.0 ? 0.0 : value;  // -0 is 0
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::string too_many(double count) {
  return format_shortest(count) + " points, more than " + std::to_string(kMaxStudyPoints);
}

// "name(a,b)" -> {a, b}, or false when `text` is not a call of `name`.
bool parse_call(const std::string& text, const std::string& name, double& a, double& b) {
  if (text.rfind(name + "(", 0) != 0) return false;
  if (text.back() != ')')
    throw SpecError(name + "(...) lacks its closing parenthesis");
  const std::vector<std::string> args =
      split(text.substr(name.size() + 1, text.size() - name.size() - 2), ',');
  if (args.size() != 2)
    throw SpecError(name + "(...) takes two numbers, " +
                    (name == "normal" ? std::string("the mean and the standard deviation")
                                      : std::string("the interval's ends")));
  a = parse_finite(args[0], name == "normal" ? "the mean" : "the lower end");
  b = parse_finite(args[1], name == "normal" ? "the standard deviation" : "the upper end");
  return true;
}

void check_allowed(const Variation& v, double value, const std::string& what) {
  if (!v.spec->range.contains(value))
    throw SpecError(what + " " + format_shortest(value) + " is outside " + v.key + "'s allowed " +
                    v.spec->allowed());
  if (v.spec->type == ValueType::kInteger && value != std::round(value))
    throw SpecError(what + " " + format_shortest(value) + " is not an integer, which " + v.key +
                    " needs");
}

// Uniform on [0, 1) from the top 53 bits of one draw.
double unit_draw(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

}  // namespace

std::vector<double> parse_values(const std::string& spec, const std::string& noun) {
  if (spec.empty()) throw SpecError("no " + noun + "s given");
  std::vector<double> values;
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> parts = split(spec, ':');
    if (parts.size() != 3) throw SpecError("a range is START:STOP:STEP, got \"" + spec + "\"");
    const double start = parse_finite(parts[0], "START");
    const double stop = parse_finite(parts[1], "STOP");
    const double step = parse_finite(parts[2], "STEP");
    if (step == 0.0) throw SpecError("STEP is 0");
    const double steps = (stop - start) / step;
    if (steps < -1e-9)
      throw SpecError("STEP " + format_shortest(step) + " goes away from STOP " +
                      format_shortest(stop) + " (START " + format_shortest(start) + ")");
    const double count = std::floor(std::max(steps, 0.0) + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxStudyPoints))
      throw SpecError(format_shortest(count) + " " + noun + "s, more than " +
                      std::to_string(kMaxStudyPoints));
    for (int k = 0; k < static_cast<int>(count); ++k) {
      const double x = start + k * step;
      values.push_back(x == 0.0 ? 0.0 : x);
    }
  } else {
    for (const std::string& part : split(spec, ',')) values.push_back(parse_finite(part, noun));
    if (values.size() > kMaxStudyPoints)
      throw SpecError(std::to_string(values.size()) + " " + noun + "s, more than " +
                      std::to_string(kMaxStudyPoints));
  }
  std::sort(values.begin(), values.end());
  const auto twin = std::adjacent_find(values.begin(), values.end());
  if (twin != values.end())
    throw SpecError(noun + " " + format_shortest(*twin) + " appears twice");
  return values;
}

Variation parse_variation(const std::string& text) {
  Variation v;
  v.text = text;
  const auto equals = text.find('=');
  if (equals == std::string::npos)
    throw SpecError("a variation is KEY=SPEC, e.g. shock.width_s=0.2e-3:2e-3:0.6e-3");
  v.key = text.substr(0, equals);
  const std::string spec = text.substr(equals + 1);
  const auto dot = v.key.find('.');
  if (dot != std::string::npos)
    v.spec = find_config_key(v.key.substr(0, dot), v.key.substr(dot + 1));
  if (v.spec == nullptr) {
    // The configuration reader's message, with its suggestion of the nearest key.
    try {
      load_config_from_text("", "--vary", {v.key + "=0"});
    } catch (const ConfigError& e) {
      throw SpecError(e.what());
    }
    throw SpecError("unknown key " + v.key);
  }
  if (v.spec->type != ValueType::kReal && v.spec->type != ValueType::kInteger)
    throw SpecError(v.key + " is not a number (" + v.spec->allowed() + "), so it cannot be varied");
  if (spec.find('(') != std::string::npos) {
    if (parse_call(spec, "normal", v.a, v.b)) {
      v.kind = Variation::Kind::kNormal;
      if (!(v.b > 0.0)) throw SpecError("the standard deviation must be > 0");
    } else if (parse_call(spec, "uniform", v.a, v.b)) {
      v.kind = Variation::Kind::kUniform;
      if (!(v.b > v.a)) throw SpecError("uniform(a,b) needs a < b");
    } else {
      throw SpecError("\"" + spec + "\" is neither normal(mean,std) nor uniform(a,b)");
    }
    if (v.spec->type == ValueType::kInteger)
      throw SpecError(v.key + " is an integer key, which a distribution cannot draw");
    return v;
  }
  v.values = parse_values(spec, "value");
  for (double x : v.values) check_allowed(v, x, "value");
  return v;
}

std::vector<std::vector<double>> grid_points(const std::vector<Variation>& variations) {
  double count = 1.0;
  for (const Variation& v : variations) {
    if (v.kind != Variation::Kind::kValues)
      throw SpecError(v.text + ": a distribution needs --samples N (a Monte-Carlo study)");
    count *= static_cast<double>(v.values.size());
  }
  if (count > static_cast<double>(kMaxStudyPoints)) throw SpecError(too_many(count));
  std::vector<std::vector<double>> points{{}};
  for (const Variation& v : variations) {
    std::vector<std::vector<double>> longer;
    for (const std::vector<double>& p : points)
      for (double x : v.values) {
        longer.push_back(p);
        longer.back().push_back(x);
      }
    points = std::move(longer);
  }
  return points;
}

std::vector<std::vector<double>> sample_points(const std::vector<Variation>& variations,
                                               std::size_t samples, std::uint64_t seed) {
  for (const Variation& v : variations)
    if (v.kind == Variation::Kind::kValues)
      throw SpecError(v.text + ": with --samples every --vary is a distribution, normal(mean,std) "
                      "or uniform(a,b)");
  if (samples == 0) throw SpecError("--samples 0: no points");
  if (samples > kMaxStudyPoints) throw SpecError(too_many(static_cast<double>(samples)));
  std::mt19937_64 engine(seed);
  std::vector<std::vector<double>> points;
  for (std::size_t s = 0; s < samples; ++s) {
    std::vector<double> values;
    for (const Variation& v : variations) {
      double x = 0.0;
      if (v.kind == Variation::Kind::kUniform) {
        x = v.a + (v.b - v.a) * unit_draw(engine);
      } else {  // Box-Muller, from two draws (the second normal is not used)
        const double u1 = 1.0 - unit_draw(engine);  // (0, 1]
        const double u2 = unit_draw(engine);
        x = v.a + v.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      }
      try {
        check_allowed(v, x, "sample " + std::to_string(s + 1) + "'s value");
      } catch (const SpecError& e) {
        throw SpecError(v.text + ": " + e.what() + " (draws are not clamped: narrow the "
                        "distribution)");
      }
      values.push_back(x);
    }
    points.push_back(std::move(values));
  }
  return points;
}

std::string point_name(const std::vector<Variation>& variations, const std::vector<double>& values,
                       std::size_t sample_number) {
  std::string name;
  if (sample_number > 0) {
    char text[32];
    std::snprintf(text, sizeof text, "s%04zu", sample_number);
    name = text;
  }
  for (std::size_t k = 0; k < variations.size(); ++k) {
    std::string key(variations[k].spec->key);
    for (std::size_t m = 0; m < variations.size(); ++m)
      if (m != k && variations[m].spec->key == variations[k].spec->key) key = variations[k].key;
    std::string value;
    if (sample_number > 0) {
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", values[k]);
      value = text;
    } else {
      value = format_shortest(values[k]);
    }
    if (value[0] != '-') value = "+" + value;
    name += (name.empty() ? "" : "_") + key + value;
  }
  return name;
}

}  // namespace opshock::cli
