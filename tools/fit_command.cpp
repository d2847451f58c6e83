// opshock fit --modes MEASURED.csv [CONFIG] [--params NAME,...] [--out DIR]: the built-in
// suspension's stiffness parameters that reproduce measured modes (solvers/suspension_fit).
// Writes DIR/fitted.toml (the whole configuration with the fitted values, for opshock run),
// DIR/fit_report.json and DIR/config.toml (the starting configuration), and prints the report.
// Exit status 2 for a bad configuration, measured file or option, 1 if the fit does not
// converge (the report is written all the same).

#include "core/config.hpp"
#include "core/number_format.hpp"
#include "core/output.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/inverse/measured_modes.hpp"
#include "solvers/inverse/suspension_fit.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock::cli {

namespace {

struct FitCommandOptions {
  RunOptions run;
  std::string modes_path;
  std::vector<std::string> parameters;  // names or config keys
  double bound_factor = SuspensionFitOptions{}.bound_factor;
  double regularization = 0.0;
};

// A parameter name of SuspensionParams from itself or its config key, with or without the
// "suspension." section.
std::string parameter_name(const std::string& given) {
  for (const std::string& name : SuspensionParams::parameter_names()) {
    const std::string key = suspension_parameter_key(name);
    if (given == name || given == key || "suspension." + given == key) return name;
  }
  std::string known;
  for (const std::string& name : SuspensionParams::parameter_names())
    known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("--params: \"" + given +
                              "\" is not a stiffness parameter of the built-in suspension; "
                              "known: " + known);
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json report_json(const FitCommandOptions& o, const SuspensionFitSummary& fit) {
  nlohmann::json j;
  j["measured_file"] = o.modes_path;
  j["config_source"] = describe_config_source(o.run.config);
  j["ipopt_status"] = fit.status;
  j["converged"] = fit.converged;
  j["iterations"] = fit.iterations;
  j["objective_evaluations"] = fit.objective_evaluations;
  j["objective"] = {{"initial", fit.initial_objective},
                    {"final", fit.final_objective},
                    {"final_frequency_misfit", fit.final_frequency_misfit},
                    {"final_shape_misfit", fit.final_shape_misfit},
                    {"final_regularization", fit.final_regularization}};
  j["regularization_weight"] = fit.regularization;
  j["parameters_selected_from_data"] = fit.parameters_selected;
  nlohmann::json modes = nlohmann::json::array();
  for (const FittedMode& m : fit.modes)
    modes.push_back({{"line", m.line},
                     {"measured_Hz", m.measured_Hz},
                     {"weight", m.weight},
                     {"measured_character", m.measured_character},
                     {"initial_Hz", m.initial_Hz},
                     {"fitted_Hz", m.fitted_Hz},
                     {"initial_error_percent", m.initial_error_percent},
                     {"error_percent", m.error_percent},
                     {"initial_mac", number_or_null(m.initial_mac)},
                     {"mac", number_or_null(m.mac)},
                     {"model_mode", m.model_mode},
                     {"model_character", m.model_character},
                     {"pairing", to_string(m.pairing)}});
  j["modes"] = modes;
  nlohmann::json parameters = nlohmann::json::array();
  for (const FittedParameter& p : fit.parameters)
    parameters.push_back({{"name", p.name},
                          {"config_key", suspension_parameter_key(p.name)},
                          {"initial", p.initial},
                          {"fitted", p.fitted},
                          {"change_percent", 100.0 * (p.fitted / p.initial - 1.0)},
                          {"lower_bound", p.lower},
                          {"upper_bound", p.upper},
                          {"at_bound", to_string(p.at_bound)}});
  j["parameters"] = parameters;
  nlohmann::json dropped = nlohmann::json::array();
  for (const DroppedParameter& d : fit.dropped)
    dropped.push_back({{"name", d.name},
                       {"config_key", suspension_parameter_key(d.name)},
                       {"reason", d.reason}});
  j["not_fitted"] = dropped;
  return j;
}

void print_report(const SuspensionFitSummary& fit) {
  std::printf("suspension fit: Ipopt %s after %d iterations (%d evaluations), objective "
              "%.4e -> %.4e\n\n",
              fit.status.c_str(), fit.iterations, fit.objective_evaluations,
              fit.initial_objective, fit.final_objective);
  std::printf("  line  measured (Hz)  initial (Hz)  fitted (Hz)  error (%%)      MAC  model mode "
              "(paired by)\n");
  for (const FittedMode& m : fit.modes) {
    char mac[32] = "       -";
    if (std::isfinite(m.mac)) std::snprintf(mac, sizeof mac, "%8.5f", m.mac);
    std::printf("%6d %14.3f %13.3f %12.3f %10.4f %s  %d %s (%s)\n", m.line, m.measured_Hz,
                m.initial_Hz, m.fitted_Hz, m.error_percent, mac, m.model_mode,
                m.model_character.c_str(), to_string(m.pairing));
  }
  std::printf("\n  %-44s %13s %13s %9s  %s\n", "parameter (config key)", "initial", "fitted",
              "change", "at bound");
  for (const FittedParameter& p : fit.parameters)
    std::printf("  %-44s %13.6e %13.6e %8.3f%%  %s\n", suspension_parameter_key(p.name).c_str(),
                p.initial, p.fitted, 100.0 * (p.fitted / p.initial - 1.0), to_string(p.at_bound));
  for (const DroppedParameter& d : fit.dropped)
    std::printf("  not fitted: %s: %s\n", suspension_parameter_key(d.name).c_str(),
                d.reason.c_str());
}

int run_fit(const FitCommandOptions& o) {
  const Config config = config_from_options(o.run.config);
  if (!config.suspension.modal_file.empty())
    throw ConfigError({"suspension.modal_file = \"" + config.suspension.modal_file +
                       "\": opshock fit fits the built-in suspension model; leave "
                       "suspension.modal_file empty"});
  // The results folder first: a refused --out must not cost the fit.
  const std::unique_ptr<ResultsFolder> folder =
      open_results_folder(o.run, config, "fit", {{"--modes", o.modes_path}});
  SuspensionFitOptions options;
  SuspensionFitSummary fit;
  try {
    for (const std::string& given : o.parameters) options.parameters.push_back(parameter_name(given));
    options.bound_factor = o.bound_factor;
    options.regularization = o.regularization;
    const MeasuredModes measured = [&] {
      try {
        return read_measured_modes_csv(o.modes_path);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("--modes: " + std::string(e.what()));
      }
    }();
    fit = fit_suspension(suspension_params(config), measured, options);
  } catch (const std::invalid_argument& error) {
    std::cerr << "opshock fit: error: " << error.what() << "\n";
    return kExitBadInput;
  }

  std::vector<std::string> overrides;
  for (const FittedParameter& p : fit.parameters)
    overrides.push_back(suspension_parameter_key(p.name) + "=" + format_toml_float(p.fitted));
  const Config fitted = load_config_from_text(config_to_toml(config), "fitted", overrides);

  write_config_toml(folder->work() / "fitted.toml", fitted);
  write_json(folder->work() / "fit_report.json", report_json(o, fit));
  const std::filesystem::path& dir = folder->final();
  print_report(fit);
  publish_after_report(*folder);
  if (!o.run.quiet)
    std::fprintf(stderr, "opshock fit: wrote %s and %s\n", (dir / "fitted.toml").string().c_str(),
                 (dir / "fit_report.json").string().c_str());
  if (!fit.converged) {
    std::cerr << "opshock fit: the fit did not converge (Ipopt " << fit.status << ")\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace

Command add_fit_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "fit",
      "fit the built-in suspension's stiffness parameters to measured modes (Ipopt); writes "
      "fitted.toml and fit_report.json and prints the report");
  auto options = std::make_shared<FitCommandOptions>();
  add_run_options(*command, options->run);
  command
      ->add_option("--modes", options->modes_path,
                   "CSV of measured modes: header frequency_Hz[,weight][,character][,shape "
                   "points...] (see docs/commands.md)")
      ->required();
  command
      ->add_option("--params", options->parameters,
                   "stiffness parameters to fit (names or suspension.* keys, comma-separated); "
                   "default: those the data determine")
      ->delimiter(',');
  command
      ->add_option("--bound-factor", options->bound_factor,
                   "bounds p0 / F .. p0 * F about the configured values (F > 1)")
      ->capture_default_str();
  command
      ->add_option("--regularization", options->regularization,
                   "weight of sum (ln p - ln p0)^2 pulling toward the configured values (>= 0)")
      ->capture_default_str();
  return {command, [options] { return run_fit(*options); }};
}

}  // namespace opshock::cli
