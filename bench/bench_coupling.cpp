// Monolithic vs partitioned coupling (DESIGN.md 3) on the default run: the embedded
// default case (128 x 112 cells, 3 ms) at -200, +200 and +500 G, each shock run once with
// solver.coupling = "monolithic" and once with "partitioned", at the same tolerances (every
// other key at its default). Prints per case the wall-time ratio partitioned / monolithic,
// steps, rejected steps, linear solves and Newton iterations per accepted step, partition
// iterations per step attempt, and the largest |difference| of the nominal fly height between
// the two histories (each interpolated linearly onto the other's times, over the time both
// reached). Before the runs it times one evaluation of the whole step system and of each of
// the partitioned scheme's two subsystem views at the rest state (what a view adds to an
// evaluation of the whole system: copying its rows and Jacobian entries through a slot map).
//
// A plain program rather than a Google Benchmark family: each run takes minutes (the whole
// 3 ms partitioned, hours: --duration-s shortens the window) and is
// measured once; ratios are read from one run of this program (shared machines are noisy).
//   bench_coupling [--grid NXxNY] [--duration-s T] [--shock-g G1,G2,...]

#include "core/config.hpp"
#include "models/head_disk_contact.hpp"
#include "models/shock_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/history_difference.hpp"
#include "solvers/analysis/shock_partition.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/subsystem_view.hpp"
#include "tools/heap_reuse.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {
namespace {

struct BenchOptions {
  int nx = 0, ny = 0;  // 0: the default grid
  double duration_s = 0.0;  // 0: the default duration
  std::vector<double> shocks_G{-200.0, 200.0, 500.0};
};

BenchOptions parse(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--grid") {
      const std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &o.nx, &o.ny) != 2)
        throw std::invalid_argument("--grid " + v + ": expected NXxNY");
    } else if (a == "--duration-s") {
      o.duration_s = std::stod(value());
    } else if (a == "--shock-g") {
      o.shocks_G.clear();
      std::stringstream s(value());
      for (std::string g; std::getline(s, g, ',');) o.shocks_G.push_back(std::stod(g));
    } else {
      throw std::invalid_argument("unknown argument " + a +
                                  " (--grid NXxNY, --duration-s T, --shock-g G1,G2,...)");
    }
  }
  return o;
}

Config case_config(const BenchOptions& o, double shock_G, CouplingScheme coupling) {
  Config c = default_config();
  if (o.nx > 0) {
    c.grid.nx = o.nx;
    c.grid.ny = o.ny;
  }
  if (o.duration_s > 0.0) c.shock.duration_s = o.duration_s;
  c.shock.amplitude_G = shock_G;
  c.solver.coupling = coupling;
  validate_config(c);
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Mean time of one residual + Jacobian evaluation of `system` at x.
double evaluation_time_s(NonlinearSystem& system, const Eigen::VectorXd& x) {
  CscMatrix j = build_jacobian_pattern(system);
  Eigen::VectorXd r(system.size());
  system.evaluate(x, r, &j);  // warm-up
  int n = 0;
  const auto start = std::chrono::steady_clock::now();
  do {
    system.evaluate(x, r, &j);
    ++n;
  } while (seconds_since(start) < 1.0);
  return seconds_since(start) / n;
}

// The cost of an evaluation through each view next to the whole system's.
void print_view_overhead(const Config& config) {
  const AirBearingCase ab(air_bearing_params(config));
  const HeadDiskContact contact(contact_params(config), ab.reynolds);
  const SteadyOptions so = steady_options(config);
  const SteadySolution steady = solve_flying_attitude(
      ab.reynolds, suspension_statics(config),
      generic_start_attitude(ab.reynolds), so, &contact);
  const ModalStructure suspension = suspension_modal_structure(suspension_model_params(config));
  const ModalStructure disk =
      disk_modal_structure(disk_structure_params(config));
  const ShockPulse pulse = shock_pulse(config);
  ShockSystem system(ab.reynolds, suspension, disk, pulse, steady.pressure, steady.attitude,
                     &contact);
  const Eigen::VectorXd x = system.initial_state();
  TransientStep step(system);
  TimeLevel level;  // a BDF time level whose history is that of the state at rest
  level.time_s = 1e-4;
  level.c0_per_s = 1e6;
  level.history_per_s = -1e6 * system.storage(x);
  level.memory = system.initial_memory();
  step.set_level(std::move(level));
  const Partition p = air_bearing_structure_partition(system);
  SubsystemView air(step, p.first), structure(step, p.second);
  air.set_frozen_state(x);
  structure.set_frozen_state(x);
  const double t_full = evaluation_time_s(step, x);
  const double t_air = evaluation_time_s(air, air.gather(x));
  const double t_structure = evaluation_time_s(structure, structure.gather(x));
  std::printf("One residual + Jacobian evaluation on %d x %d cells (%d unknowns): whole system "
              "%.3f ms; air-bearing view (%zu unknowns) %.3f ms (x %.3f); structure view (%zu "
              "unknowns) %.3f ms (x %.3f)\n\n",
              config.grid.nx, config.grid.ny, system.size(), t_full * 1e3, p.first.size(),
              t_air * 1e3, t_air / t_full, p.second.size(), t_structure * 1e3,
              t_structure / t_full);
}

struct RunFigures {
  ShockRunResult result;
  double wall_s = 0.0;
};

RunFigures run(const Config& config) {
  RunFigures f;
  const auto start = std::chrono::steady_clock::now();
  f.result = run_shock(shock_case(config), shock_run_options(config));
  f.wall_s = seconds_since(start);
  return f;
}

void print_run(const char* name, const RunFigures& f) {
  const ShockRunSummary& s = f.result.summary;
  const Bdf2Summary& i = s.integration;
  const int steps = std::max(i.steps, 1), attempts = std::max(i.steps + i.rejected(), 1);
  std::printf("  %-11s %-9s %8.1f s %6d steps %5d rej (err %d, solve %d) %6.2f solves/step "
              "%6.2f Newton it/step %6.2f partition it/attempt  FH %.3f..%.3f nm%s\n",
              name, f.result.completed ? "completed" : "STOPPED", f.wall_s, i.steps,
              i.rejected(), i.rejected_error, i.rejected_newton,
              double(i.linear_solves) / steps, double(i.newton_iterations) / steps,
              double(s.partition_iterations) / attempts, s.min_nominal_fly_height_m * 1e9,
              s.max_nominal_fly_height_m * 1e9, s.air_bearing_broke ? ", air bearing broke" : "");
  if (!f.result.completed)
    std::printf("              stopped at t = %.4f ms: %s\n", i.final_time_s * 1e3,
                f.result.message.c_str());
}

int bench_main(int argc, char** argv) {
  const BenchOptions options = parse(argc, argv);
  const Config base = case_config(options, 0.0, CouplingScheme::kMonolithic);
  std::printf("bench_coupling: %d x %d cells, %.2f ms, time_rtol %.1e, time_atol_m %.1e, "
              "step residual tolerance %.1e, partition tolerance %.1e m (max %d iterations)\n",
              base.grid.nx, base.grid.ny, base.shock.duration_s * 1e3, base.solver.time_rtol,
              base.solver.time_atol_m, base.solver.time_step_residual_tolerance,
              base.solver.partition_tolerance_m, base.solver.partition_max_iterations);
  print_view_overhead(base);

  struct Row {
    double shock_G, time_ratio, steps_ratio, solves_ratio, solves_per_step_ratio, max_dfh_nm,
        common_ms;
    bool both;
  };
  std::vector<Row> rows;
  for (double g : options.shocks_G) {
    std::printf("%+.0f G\n", g);
    std::fflush(stdout);
    const RunFigures mono = run(case_config(options, g, CouplingScheme::kMonolithic));
    print_run("monolithic", mono);
    std::fflush(stdout);
    const RunFigures part = run(case_config(options, g, CouplingScheme::kPartitioned));
    print_run("partitioned", part);
    const double t_common = std::min(mono.result.summary.integration.final_time_s,
                                     part.result.summary.integration.final_time_s);
    const double dfh = std::max(
        max_fly_height_difference_m(mono.result.history, part.result.history, t_common),
        max_fly_height_difference_m(part.result.history, mono.result.history, t_common));
    const Bdf2Summary &mi = mono.result.summary.integration,
                      &pi = part.result.summary.integration;
    const auto per_step = [](const Bdf2Summary& i) {
      return double(i.linear_solves) / std::max(i.steps, 1);
    };
    rows.push_back({g, part.wall_s / mono.wall_s, double(pi.steps) / std::max(mi.steps, 1),
                    double(pi.linear_solves) / std::max(mi.linear_solves, 1),
                    per_step(pi) / per_step(mi), dfh * 1e9, t_common * 1e3,
                    mono.result.completed && part.result.completed});
    const Row& r = rows.back();
    std::printf("  partitioned / monolithic: wall time x %.2f, steps x %.2f, linear solves x %.2f "
                "(per step x %.2f); max |nominal FH difference| %.4f nm over 0..%.3f ms\n\n",
                r.time_ratio, r.steps_ratio, r.solves_ratio, r.solves_per_step_ratio,
                r.max_dfh_nm, r.common_ms);
    std::fflush(stdout);
  }
  std::printf("partitioned / monolithic:\n| shock | wall time | steps | linear solves | linear "
              "solves per step | max nominal FH difference |\n| --- | --- | --- | --- | --- | "
              "--- |\n");
  for (const Row& r : rows)
    std::printf("| %+.0f G | %.2f | %.2f | %.2f | %.2f | %.4f nm%s |\n", r.shock_G, r.time_ratio,
                r.steps_ratio, r.solves_ratio, r.solves_per_step_ratio, r.max_dfh_nm,
                r.both ? "" : " (one run stopped)");
  return 0;
}

}  // namespace
}  // namespace opshock

int main(int argc, char** argv) {
  (void)opshock::keep_freed_heap_memory();  // as the opshock command does
  try {
    return opshock::bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_coupling: %s\n", e.what());
    return 2;
  }
}
