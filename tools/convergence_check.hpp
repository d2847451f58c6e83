#pragma once
// `opshock run --check-convergence`: the case run a second time, at a tenth of the time
// tolerances and a finer contact patch, and the difference of every extremum and event time of
// the two runs' summaries (summary.json `convergence`, docs/outputs.md).

#include "core/config.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace opshock::cli {

inline constexpr char kCheckConvergenceFlag[] = "--check-convergence";
// The reference run's folder inside the run's results folder.
inline constexpr char kConvergenceReferenceFolder[] = "convergence_reference";
// The reference run's time tolerances (solver.time_rtol, solver.time_atol_m,
// solver.time_step_residual_tolerance) are the run's divided by this.
inline constexpr double kConvergenceToleranceDivisor = 10.0;
// ... and its contact.patch_elements the run's times this, at most the key's largest value.
inline constexpr int kConvergencePatchRefinement = 2;

// The reference case of `config` (validated). A config whose contact.patch_elements is already
// the largest allowed has no finer patch: ConfigError naming the key and its range.
Config convergence_reference_config(const Config& config);

// summary.json's `convergence` from the run's and the reference run's summary.json objects
// (summary_json) and their configs: both runs' tolerances, the reference's status and, when it
// completed, `differences`: for each extremum and event time, the run's value, the reference's,
// absolute = run - reference and relative = absolute / |reference| (null where either value is
// null, relative null where the reference is 0 and the run is not). `reference_folder` is the
// folder's name relative to the run's, or empty when nothing was written. `impacts`: the same
// for the impacts' figures (impact_figure_names): their count, the first impact's and the first
// slap's start, peak force, impulse, penetration, pressure and dissipated energy, and the later
// slaps' envelope (summary.json `impacts` and `slaps`; null where a run has no such impact).
nlohmann::json convergence_json(const nlohmann::json& run_summary,
                                const nlohmann::json& reference_summary, const Config& run,
                                const Config& reference, const std::string& reference_folder);

// The keys of `convergence`'s `impacts`, in the printed report's order.
std::vector<std::string> impact_figure_names();

// A `convergence` without a reference run (the run did not complete): its reason.
nlohmann::json convergence_not_run(const std::string& reason);

// The printed report's section of a `convergence` object.
std::string convergence_report(const nlohmann::json& convergence);

}  // namespace opshock::cli
