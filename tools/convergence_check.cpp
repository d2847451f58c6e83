#include "tools/convergence_check.hpp"

#include "core/config_schema.hpp"
#include "tools/summary_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <iterator>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace opshock::cli {

namespace {

// The keys the reference run tightens: the time tolerances, divided by
// kConvergenceToleranceDivisor, and the contact patch's resolution, refined by
// kConvergencePatchRefinement.
constexpr std::string_view kTimeToleranceKeys[] = {
    "solver.time_rtol", "solver.time_atol_m", "solver.time_step_residual_tolerance"};
constexpr std::string_view kPatchResolutionKey = "contact.patch_elements";

const KeySpec& schema_key(std::string_view name) {
  const std::size_t dot = name.find('.');
  const KeySpec* spec = find_config_key(name.substr(0, dot), name.substr(dot + 1));
  if (spec == nullptr) std::abort();  // the names above are schema keys
  return *spec;
}

nlohmann::json value_of(const KeySpec& spec, const Config& config) {
  const ConfigValue v = spec.get(config);
  if (const auto* integer = std::get_if<std::int64_t>(&v)) return *integer;
  return std::get<double>(v);
}

// Every key the reference run changes: the time tolerances, then the patch resolution.
const std::vector<std::string_view>& refined_keys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> k(std::begin(kTimeToleranceKeys), std::end(kTimeToleranceKeys));
    k.push_back(kPatchResolutionKey);
    return k;
  }();
  return keys;
}

// The refined keys' values in `config`, by key name.
nlohmann::json tolerances_json(const Config& config) {
  nlohmann::json j = nlohmann::json::object();
  for (std::string_view name : refined_keys())
    j[std::string(name)] = value_of(schema_key(name), config);
  return j;
}

// The summary's keys compared: its extrema, then its event times.
const std::vector<const char*>& compared_keys() {
  static const std::vector<const char*> keys = [] {
    std::vector<const char*> k(summary_key::kExtrema.begin(), summary_key::kExtrema.end());
    k.insert(k.end(), summary_key::kEventTimes.begin(), summary_key::kEventTimes.end());
    return k;
  }();
  return keys;
}

nlohmann::json difference_json(const nlohmann::json& run, const nlohmann::json& reference) {
  nlohmann::json d{{"run", run}, {"reference", reference}, {"absolute", nullptr},
                   {"relative", nullptr}};
  if (!run.is_number() || !reference.is_number()) return d;
  const double a = run.get<double>();
  const double b = reference.get<double>();
  d["absolute"] = a - b;
  if (b != 0.0) d["relative"] = (a - b) / std::abs(b);
  else if (a == 0.0) d["relative"] = 0.0;
  return d;
}

nlohmann::json key_or_null(const nlohmann::json& summary, const char* key) {
  return summary.contains(key) ? summary.at(key) : nlohmann::json();
}

// The impacts' figures compared (summary.json `impacts` and `slaps`): their count, the first
// impact's and the first slap's figures, and the later slaps' envelope, as "first_slap.
// peak_force_N" and so on; null where the run has no such impact.
constexpr const char* kImpactFigures[] = {"start_time_s",      "peak_force_N",
                                          "impulse_N_s",       "max_penetration_m",
                                          "max_pressure_Pa",   "energy_dissipated_J"};
constexpr const char* kEnvelopeFigures[] = {"later_slaps",       "max_peak_force_N",
                                            "total_impulse_N_s", "max_penetration_m",
                                            "max_pressure_Pa",   "energy_dissipated_J"};

// The summary's impact k (null when there is none).
nlohmann::json impact_at(const nlohmann::json& summary, const nlohmann::json& k) {
  const nlohmann::json impacts = key_or_null(summary, summary_key::kImpacts);
  if (!impacts.is_array() || !k.is_number_integer()) return nullptr;
  const auto index = k.get<std::int64_t>();
  if (index < 0 || index >= static_cast<std::int64_t>(impacts.size())) return nullptr;
  return impacts[static_cast<std::size_t>(index)];
}

// The impact figures of a summary, by name (impact_figure_names' order).
std::vector<std::pair<std::string, nlohmann::json>> impact_figures(const nlohmann::json& summary) {
  std::vector<std::pair<std::string, nlohmann::json>> out;
  const nlohmann::json impacts = key_or_null(summary, summary_key::kImpacts);
  out.emplace_back("impacts", impacts.is_array() ? nlohmann::json(impacts.size())
                                                 : nlohmann::json());
  const nlohmann::json slaps = key_or_null(summary, summary_key::kSlaps);
  const nlohmann::json first_slap = slaps.is_object() ? key_or_null(slaps, "first_slap")
                                                      : nlohmann::json();
  const std::pair<const char*, nlohmann::json> singles[] = {
      {"first_impact.", impact_at(summary, 0)}, {"first_slap.", impact_at(summary, first_slap)}};
  for (const auto& [prefix, impact] : singles)
    for (const char* f : kImpactFigures)
      out.emplace_back(prefix + std::string(f),
                       impact.is_object() ? key_or_null(impact, f) : nlohmann::json());
  const bool envelope = !first_slap.is_null();
  for (const char* f : kEnvelopeFigures)
    out.emplace_back("later_slaps." + std::string(f),
                     envelope ? key_or_null(slaps, f) : nlohmann::json());
  return out;
}

}  // namespace

std::vector<std::string> impact_figure_names() {
  std::vector<std::string> names;
  for (const auto& [name, value] : impact_figures(nlohmann::json::object()))
    names.push_back(name);
  return names;
}

Config convergence_reference_config(const Config& config) {
  Config reference = config;
  for (std::string_view name : kTimeToleranceKeys) {
    const KeySpec& spec = schema_key(name);
    spec.set(reference, std::get<double>(spec.get(config)) / kConvergenceToleranceDivisor);
  }
  const KeySpec& patch = schema_key(kPatchResolutionKey);
  const auto elements = std::get<std::int64_t>(patch.get(config));
  const auto largest = static_cast<std::int64_t>(patch.range.max);
  if (elements >= largest)
    throw ConfigError({std::string(kCheckConvergenceFlag) + " refines " + patch.name() + " = " +
                       std::to_string(elements) + " by " +
                       std::to_string(kConvergencePatchRefinement) + " (at most " +
                       std::to_string(largest) + ", " + patch.allowed() +
                       "): there is no finer patch to compare with; set it below " +
                       std::to_string(largest)});
  patch.set(reference, std::min(elements * kConvergencePatchRefinement, largest));
  validate_config(reference);
  return reference;
}

nlohmann::json convergence_json(const nlohmann::json& run_summary,
                                const nlohmann::json& reference_summary, const Config& run,
                                const Config& reference, const std::string& reference_folder) {
  nlohmann::json j;
  j["checked"] = true;
  j["reference_completed"] = reference_summary.value(summary_key::kCompleted, false);
  j["reference_interrupted"] = reference_summary.value(summary_key::kInterrupted, false);
  j["reference_message"] = reference_summary.value(summary_key::kMessage, std::string());
  j["reference_folder"] =
      reference_folder.empty() ? nlohmann::json() : nlohmann::json(reference_folder);
  j["tolerances"] = {{"run", tolerances_json(run)}, {"reference", tolerances_json(reference)}};
  j["differences"] = nullptr;  // a reference that did not complete has no full extrema
  if (!j["reference_completed"].get<bool>()) return j;
  nlohmann::json differences = nlohmann::json::object();
  for (const char* key : compared_keys())
    differences[key] =
        difference_json(key_or_null(run_summary, key), key_or_null(reference_summary, key));
  j["differences"] = std::move(differences);
  const auto run_impacts = impact_figures(run_summary);
  const auto reference_impacts = impact_figures(reference_summary);
  nlohmann::json impacts = nlohmann::json::object();
  for (std::size_t k = 0; k < run_impacts.size(); ++k)
    impacts[run_impacts[k].first] =
        difference_json(run_impacts[k].second, reference_impacts[k].second);
  j["impacts"] = std::move(impacts);
  return j;
}

nlohmann::json convergence_not_run(const std::string& reason) {
  return {{"checked", false}, {"reason", reason}};
}

namespace {

// A printed figure: six significant digits, "-" for null (no such value or event).
std::string number_or_dash(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v.get<double>());
  return text;
}

std::string percent_or_dash(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%+.3g %%", 100.0 * v.get<double>());
  return text;
}

}  // namespace

std::string convergence_report(const nlohmann::json& c) {
  std::string out = "\nConvergence check (" + std::string(kCheckConvergenceFlag) + "):\n";
  if (!c.value("checked", false))
    return out + "  no reference run: " + c.value("reason", std::string()) + "\n";
  const nlohmann::json& tol = c.at("tolerances");
  for (std::string_view name : refined_keys()) {
    const std::string key(name);
    out += "  " + key + ": " + number_or_dash(tol.at("run").at(key)) + " (reference " +
           number_or_dash(tol.at("reference").at(key)) + ")\n";
  }
  if (!c.at("reference_completed").get<bool>())
    return out + "  the reference run did not complete: " +
           c.at("reference_message").get<std::string>() + "\n";
  char line[200];
  std::snprintf(line, sizeof line, "  %-32s %14s %14s %14s %10s\n", "summary key", "run",
                "reference", "run - ref", "relative");
  out += line;
  const auto add_row = [&](const std::string& key, const nlohmann::json& d) {
    std::snprintf(line, sizeof line, "  %-32s %14s %14s %14s %10s\n", key.c_str(),
                  number_or_dash(d.at("run")).c_str(), number_or_dash(d.at("reference")).c_str(),
                  number_or_dash(d.at("absolute")).c_str(),
                  percent_or_dash(d.at("relative")).c_str());
    out += line;
  };
  for (const char* key : compared_keys())  // in the summary's order
    add_row(key, c.at("differences").at(key));
  for (const std::string& key : impact_figure_names()) add_row(key, c.at("impacts").at(key));
  return out;
}

}  // namespace opshock::cli
