#pragma once
// The steady air bearing as `opshock fly` solves and reports it (tools/fly_command.cpp),
// callable without the command line: the Python module (tools/python/) flies cases through it.

#include "core/config.hpp"
#include "solvers/analysis/air_bearing_case.hpp"
#include "solvers/analysis/steady_flying.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace opshock::cli {

// `--fixed` and `--start` of `opshock fly`.
struct FlyAttitude {
  std::vector<double> fixed;  // nominal fly height (nm), pitch (urad), roll (urad); empty: fly
  // kGenericStartFlyHeight_m and kGenericStartPitch_rad in the option's units.
  std::vector<double> start{30.0, 200.0, 0.0};
};

// Throws std::invalid_argument when `fixed` is neither empty nor three numbers, or `start` is
// not three numbers.
void check_fly_attitude(const FlyAttitude& attitude);

// The flying attitude from `attitude.start` (no `fixed`), or the pressure at `attitude.fixed`;
// the head-disk contact's static loads in the balance. May throw MemoryLimitExceeded.
SteadySolution solve_fly(const Config& config, const AirBearingCase& air_bearing,
                         const HeadDiskContact& contact, const FlyAttitude& attitude);

// steady.json of `opshock fly`; `flying` false for a fixed attitude.
nlohmann::json steady_json(const SteadySolution& solution, const ReynoldsModel& reynolds,
                           bool flying);

}  // namespace opshock::cli
