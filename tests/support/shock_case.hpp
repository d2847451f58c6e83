#pragma once
// Helpers of the shock-step tests (test_shock_run.cpp, test_partitioned.cpp): the default drive
// on a small grid with fewer modes, the step system of a fixed reference attitude, and a state
// of it away from equilibrium where every block and coupling is active.

#include "core/config.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/steady_flying.hpp"

#include <Eigen/Core>

#include <random>

namespace opshock::test_support {

// The default drive on nx x ny cells, with the suspension's modes up to 40 kHz and the disk's
// up to 60 kHz, so finite differences stay cheap.
inline Config small_shock_case(int nx, int ny) {
  Config c = default_config();
  c.grid.nx = nx;
  c.grid.ny = ny;
  c.suspension.mode_cutoff_Hz = 40e3;
  c.disk.mode_cutoff_Hz = 60e3;
  return c;
}

// The models of `config` and the step system about the reference attitude (10 nm nominal fly
// height, 150 urad pitch, 2 urad roll) with ambient pressures, inside a 300 G pulse.
struct ReferenceStepCase {
  explicit ReferenceStepCase(const Config& config)
      : air_bearing(air_bearing_params(config)),
        contact(contact_params(config), air_bearing.reynolds),
        suspension(suspension_modal_structure(suspension_model_params(config))),
        disk(disk_modal_structure(disk_structure_params(config))),
        pulse(ShockShape::kHalfSine, 300.0, 0.5e-3),
        system(air_bearing.reynolds, suspension, disk, pulse,
               Eigen::VectorXd::Ones(air_bearing.reynolds.cells()),
               attitude_from_nominal(air_bearing.reynolds, 10e-9, 150e-6, 2e-6), &contact) {}
  AirBearingCase air_bearing;
  HeadDiskContact contact;
  ModalStructure suspension, disk;
  ShockPulse pulse;
  ShockSystem system;
  TransientStep step{system};
};

// A time level of `system` at time t with BDF coefficient c0 and `history`, and the system's
// initial memory.
inline TimeLevel step_level(const TransientSystem& system, double t_s, double c0_per_s,
                            Eigen::VectorXd history_per_s) {
  TimeLevel level;
  level.time_s = t_s;
  level.c0_per_s = c0_per_s;
  level.history_per_s = std::move(history_per_s);
  level.memory = system.initial_memory();
  return level;
}

// A state away from equilibrium: every unknown perturbed by 0.3 of its scale, pressures in
// [1, 2], the trailing edge in asperity contact and partly penetrating, approaching the disk at
// 3 mm/s and pitching, at 0.25 ms inside the pulse with a BDF time level (c0 = 1 / 2 us, a
// random history). Sets the step's time level and returns the state.
inline Eigen::VectorXd perturbed_step_state(TransientStep& step, const ShockSystem& system,
                                            unsigned seed) {
  const ReynoldsModel& reynolds = system.reynolds();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ShockSystemLayout& l = system.layout();
  Eigen::VectorXd x = system.initial_state();
  const Eigen::VectorXd scale = system.unknown_scale();
  for (int i = 0; i < system.size(); ++i) x[i] += 0.3 * scale[i] * u(rng);
  for (int c = 0; c < reynolds.cells(); ++c) x[l.pressure + c] = 1.0 + 0.5 * (1.0 + u(rng));
  x[l.relative] = attitude_from_nominal(reynolds, -0.5e-9, 150e-6, 2e-6).z_m;
  x[l.rate] = -3e-3;
  x[l.rate + 1] = 2.0;
  step.set_level(step_level(system, 0.25e-3, 1.0 / 2e-6,
                            Eigen::VectorXd::Random(system.storage_size()) * 1e5));
  return x;
}

}  // namespace opshock::test_support
