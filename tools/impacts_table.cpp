#include "tools/impacts_table.hpp"

#include "core/output.hpp"

#include <array>
#include <cmath>

namespace opshock::cli {

namespace {

struct ImpactField {
  const char* name;
  double (*value)(const Impact&);
};

const std::array<ImpactField, 13> kImpactFields{{
    {"start_time_s", [](const Impact& i) { return i.start_time_s; }},
    {"peak_time_s", [](const Impact& i) { return i.peak_time_s; }},
    {"end_time_s", [](const Impact& i) { return i.end_time_s; }},
    {"ongoing", [](const Impact& i) { return i.ongoing ? 1.0 : 0.0; }},
    {"peak_force_N", [](const Impact& i) { return i.peak_force_N; }},
    {"impulse_N_s", [](const Impact& i) { return i.impulse_N_s; }},
    {"impulse_error_N_s", [](const Impact& i) { return i.impulse_error_N_s; }},
    {"max_pressure_Pa", [](const Impact& i) { return i.max_pressure_Pa; }},
    {"max_penetration_m", [](const Impact& i) { return i.max_penetration_m; }},
    {"x_m", [](const Impact& i) { return i.point_m.x(); }},
    {"y_m", [](const Impact& i) { return i.point_m.y(); }},
    {"energy_dissipated_J", [](const Impact& i) { return i.energy_dissipated_J; }},
    {"landed_on_onset", [](const Impact& i) { return i.landed_on_onset ? 1.0 : 0.0; }},
}};

bool is_flag(const ImpactField& f) {
  return std::string(f.name) == "ongoing" || std::string(f.name) == "landed_on_onset";
}

}  // namespace

std::vector<std::string> impact_columns() {
  std::vector<std::string> columns;
  for (const ImpactField& f : kImpactFields) columns.emplace_back(f.name);
  return columns;
}

std::vector<double> impact_values(const Impact& impact) {
  std::vector<double> values;
  for (const ImpactField& f : kImpactFields) values.push_back(f.value(impact));
  return values;
}

nlohmann::json impacts_json(const std::vector<Impact>& impacts) {
  nlohmann::json list = nlohmann::json::array();
  for (const Impact& impact : impacts) {
    nlohmann::json j;
    for (const ImpactField& f : kImpactFields) {
      const double v = f.value(impact);
      if (is_flag(f))
        j[f.name] = v != 0.0;
      else
        j[f.name] = std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
    }
    list.push_back(j);
  }
  return list;
}

nlohmann::json slaps_json(const SlapEnvelope& slaps) {
  const auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  nlohmann::json j;
  j["first_slap"] = slaps.first_slap >= 0 ? nlohmann::json(slaps.first_slap) : nlohmann::json();
  j["later_slaps"] = slaps.later_slaps;
  j["max_peak_force_N"] = slaps.max_peak_force_N;
  j["total_impulse_N_s"] = slaps.total_impulse_N_s;
  j["max_penetration_m"] = slaps.max_penetration_m;
  j["max_pressure_Pa"] = slaps.max_pressure_Pa;
  j["energy_dissipated_J"] = slaps.energy_dissipated_J;
  j["last_end_time_s"] = number(slaps.last_end_time_s);
  return j;
}

void write_impacts_csv(const std::filesystem::path& path, const std::vector<Impact>& impacts) {
  CsvWriter csv(path, impact_columns());
  for (const Impact& impact : impacts) csv.write_row(impact_values(impact));
  csv.close();
}

}  // namespace opshock::cli
