#pragma once
// A run's impacts (solvers/analysis/impacts.hpp) as impacts.csv and as summary.json's
// `impacts`: one list of fields gives both the CSV's columns and each JSON object's keys.

#include "solvers/analysis/impacts.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace opshock::cli {

// The columns of impacts.csv, SI units in their names ("ongoing" is 0 or 1; NaN: none).
std::vector<std::string> impact_columns();
std::vector<double> impact_values(const Impact& impact);
// summary.json's `impacts`: one object per impact with the columns' keys (null for NaN,
// `ongoing` a boolean).
nlohmann::json impacts_json(const std::vector<Impact>& impacts);
// summary.json's `slaps`: first_slap (the index into `impacts`, 0 the first; null with none),
// later_slaps and the later slaps' envelope, SI units in the keys (null for NaN).
nlohmann::json slaps_json(const SlapEnvelope& slaps);
// Writes impacts.csv (the header alone when there is no impact).
void write_impacts_csv(const std::filesystem::path& path, const std::vector<Impact>& impacts);

}  // namespace opshock::cli
