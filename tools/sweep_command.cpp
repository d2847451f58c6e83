// opshock sweep [CONFIG] --g LEVELS [--jobs N] [--resume] [--set ...] [--out DIR]: the shock
// run at each of several shock levels (DESIGN.md 5): the one-key case of `opshock study`
// (study_runner.hpp), each level its own `opshock run --shock-g=G` (DIR/g+200/: history.csv,
// summary.json, plots, run.log with the child's output), at most N at a time or over MPI ranks.
// Writes DIR/config.toml (the effective case every level reads), DIR/sweep.csv (one row per
// level, sorted by level: the summaries' extrema and events) and PNG plots over the shock level
// like the reference study's figures 18-20, 27 and 28; a progress line for the whole sweep on
// stderr. Each level is deterministic and runs alone, so the results do not depend on N. A
// failed level is a row with its status; exit 1 if any level failed.

#include "core/config_error.hpp"
#include "core/number_format.hpp"
#include "tools/cli_options.hpp"
#include "tools/command.hpp"
#include "tools/convergence_check.hpp"
#include "tools/plot.hpp"
#include "tools/study_points.hpp"
#include "tools/study_runner.hpp"
#include "tools/summary_keys.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  RunOptions run;
  std::string levels;  // START:STOP:STEP or a comma list, in G
  PointRunOptions points;
};

// The folder of a level: "g+200", "g-800", "g+0"; a non-integer level keeps its shortest
// exact decimal form, "g+12.5", "g-0.25".
std::string level_name(double g) {
  if (g == std::round(g) && std::abs(g) < 1e15) {
    char text[32];
    std::snprintf(text, sizeof text, "g%+lld", static_cast<long long>(g));
    return text;
  }
  return std::string("g") + (g > 0.0 ? "+" : "") + format_shortest(g);
}

// Plots over the shock level like the study's figures 18 (nominal fly height), 19 and 27
// (air-bearing force), 20 and 28 (contact and impact force), here over the whole swept range.
// Maxima and minima are apart: once the bearing breaks, the maxima (a slider micrometres
// off the disk, the squeeze film of its slap) dwarf the minima (the tension before the break).
void plot_sweep(const fs::path& dir, bool quiet) {
  using plot::Curve;
  using plot::LinePlot;
  const fs::path csv = dir / "sweep.csv";
  const std::string x = "shock level (G)";
  const auto curve = [](const char* column, const char* title, double factor) {
    return Curve{"shock_G", column, title, 1.0, factor};
  };
  const std::vector<LinePlot> plots{
      {csv, dir / "max_fly_height_vs_G.png", "Maximum nominal fly height over the shock level",
       x, "fly height (nm)", {curve(summary_key::kMaxNominalFlyHeight_nm, "max nominal", 1.0)}},
      {csv, dir / "min_fly_height_vs_G.png", "Minimum fly height over the shock level", x,
       "fly height (nm)",
       {curve(summary_key::kMinNominalFlyHeight_nm, "min nominal", 1.0),
        curve(summary_key::kMinFlyHeight_nm, "min (any point)", 1.0)}},
      {csv, dir / "max_air_bearing_force_vs_G.png",
       "Maximum air-bearing force over the shock level", x, "force (mN)",
       {curve(summary_key::kMaxAirBearingForce_N, "max", 1e3)}},
      {csv, dir / "min_air_bearing_force_vs_G.png",
       "Minimum air-bearing force over the shock level (< 0: tension)", x, "force (mN)",
       {curve(summary_key::kMinAirBearingForce_N, "min", 1e3)}},
      {csv, dir / "contact_force_vs_G.png", "Maximum contact and impact force over the shock level",
       x, "force (mN)",
       {curve(summary_key::kMaxContactForce_N, "asperity contact", 1e3),
        curve(summary_key::kMaxImpactForce_N, "impact", 1e3)}},
  };
  plot::render_all(plots, "sweep", quiet);
}

void print_table(const std::vector<double>& gs, const std::vector<PointResult>& results) {
  std::printf("%8s  %9s %9s %9s  %9s %9s  %9s %9s  %5s  %s\n", "G", "max nFH", "min nFH",
              "min FH", "max AB", "min AB", "contact", "impact", "broke", "status");
  std::printf("%8s  %9s %9s %9s  %9s %9s  %9s %9s  %5s\n", "", "(nm)", "(nm)", "(nm)", "(mN)",
              "(mN)", "(mN)", "(mN)", "");
  for (const PointResult& r : results) {
    const auto num = [&](const char* key, double factor) {
      char text[32] = "-";
      if (r.summary.is_object() && r.summary.contains(key) && r.summary.at(key).is_number())
        std::snprintf(text, sizeof text, "%.3f", r.summary.at(key).get<double>() * factor);
      return std::string(text);
    };
    const std::string broke = !r.summary.is_object() ? "-"
                              : r.summary.value(summary_key::kAirBearingBroke, false) ? "yes"
                                                                            : "no";
    std::printf("%+8g  %9s %9s %9s  %9s %9s  %9s %9s  %5s  %s\n", gs[r.index],
                num(summary_key::kMaxNominalFlyHeight_nm, 1).c_str(),
                num(summary_key::kMinNominalFlyHeight_nm, 1).c_str(), num(summary_key::kMinFlyHeight_nm, 1).c_str(),
                num(summary_key::kMaxAirBearingForce_N, 1e3).c_str(),
                num(summary_key::kMinAirBearingForce_N, 1e3).c_str(),
                num(summary_key::kMaxContactForce_N, 1e3).c_str(), num(summary_key::kMaxImpactForce_N, 1e3).c_str(),
                broke.c_str(), r.status.c_str());
  }
}

int run_sweep(const SweepOptions& o) {
  std::vector<double> gs;
  try {
    gs = parse_values(o.levels, "level");
  } catch (const SpecError& e) {
    std::cerr << "opshock sweep: --g " << o.levels << ": " << e.what()
              << " (START:STOP:STEP, e.g. -800:600:100, or a list, e.g. -200,200,500)\n";
    return kExitBadInput;
  }
  StudyPlan plan;
  plan.command = "sweep";
  plan.noun = "levels";
  plan.run = o.run;
  plan.config = config_from_options(o.run.config);
  if (plan.config.shock.shape == ShockShape::kTabulated)
    throw ConfigError({"a sweep sets shock.amplitude_G per level, which a tabulated pulse "
                       "(shock.shape = \"tabulated\") does not use"});
  for (double g : gs) {  // every level must be a valid case before anything runs
    Config level_config = plan.config;
    level_config.shock.amplitude_G = g;
    validate_config(level_config);
  }
  if (o.points.check_convergence) convergence_reference_config(plan.config);
  plan.point_bytes = check_grid_memory(plan.config);
  plan.leading_columns = {"shock_G"};
  for (double g : gs)
    plan.points.push_back(
        {level_name(g), with_point_run_arguments({"--shock-g=" + format_shortest(g)}, o.points),
         {format_shortest(g)}});
  plan.csv_name = "sweep.csv";
  plan.jobs = o.points.jobs;
  plan.resume = o.points.resume;
  const bool quiet = o.run.quiet;
  plan.plot = [quiet](const fs::path& dir, const std::vector<PointResult>&) {
    plot_sweep(dir, quiet);
  };
  plan.print_table = [gs](const std::vector<PointResult>& results) { print_table(gs, results); };
  return run_study_plan(plan);
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "sweep", "the shock run at each of several shock levels, each its own run (DIR/g+200/ "
               "...), in parallel; writes sweep.csv (the extrema per level) and PNG plots over "
               "the shock level");
  auto options = std::make_shared<SweepOptions>();
  add_run_options(*command, options->run);
  command
      ->add_option("--g", options->levels,
                   "shock levels (G): START:STOP:STEP (STOP included when on the grid), e.g. "
                   "-800:600:100, or a list, e.g. -200,200,500")
      ->type_name("LEVELS")
      ->required();
  add_point_run_options(*command, options->points, "sweep", "levels");
  return {command, [options] { return run_sweep(*options); }};
}

}  // namespace opshock::cli
