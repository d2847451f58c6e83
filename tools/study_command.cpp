// opshock study [CONFIG] --vary KEY=SPEC [--vary ...] [--samples N --seed S] [--jobs N]
// [--resume] [--set ...] [--out DIR]: a parameter study, each point one `opshock run` of the
// case with the varied keys set (DIR/<point>/, named by its values), run by study_runner.hpp
// (locally at most N at a time, or over the ranks of `mpirun -n N`). Several --vary make the
// full grid; with --samples every --vary is a distribution and the points a seeded Monte-Carlo
// sample. Writes DIR/study.csv (one row per point: the varied values, status, outcome, the
// summaries' extrema and events), for one varied key plots over it, for two the failure map
// (the outcome of each point, like a shock-spec chart) and maps of the minimum fly height and
// the peak impact force.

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
#include <limits>
#include <memory>
#include <set>

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;

struct StudyOptions {
  RunOptions run;
  std::vector<std::string> vary;  // KEY=SPEC
  std::size_t samples = 0;        // 0: the full grid
  std::uint64_t seed = 1;
  PointRunOptions points;
};

double summary_number(const PointResult& r, const char* key, double factor) {
  if (!r.summary.is_object() || !r.summary.contains(key) || !r.summary.at(key).is_number())
    return std::numeric_limits<double>::quiet_NaN();
  return r.summary.at(key).get<double>() * factor;
}

// For two varied keys of a grid: the failure map and the maps of the minimum fly height and the
// peak impact force over them.
void plot_maps(const fs::path& dir, const std::vector<Variation>& vars,
               const std::vector<PointResult>& results, std::size_t points, bool quiet) {
  const std::vector<double>& outer = vars[0].values;  // varies slowest: the y axis
  const std::vector<double>& inner = vars[1].values;  // the x axis
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> outcome(points, nan), min_fh(points, nan), impact(points, nan);
  for (const PointResult& r : results) {
    const std::string o = point_outcome(r);
    for (std::size_t k = 0; k < point_outcomes().size(); ++k)
      if (o == point_outcomes()[k]) outcome[r.index] = static_cast<double>(k);
    if (!r.ok) continue;
    min_fh[r.index] = summary_number(r, summary_key::kMinFlyHeight_nm, 1.0);
    impact[r.index] = summary_number(r, summary_key::kMaxImpactForce_N, 1e3);
  }
  // The point of value indices (i, j) is index j * nx + i of the grid: the CSV's order.
  const auto map = [&](const char* png, std::string title, std::string label,
                       std::vector<double> values) {
    plot::TileMap m;
    m.png = dir / png;
    m.title = std::move(title);
    m.x_label = plot::literal_text(vars[1].key);
    m.y_label = plot::literal_text(vars[0].key);
    m.value_label = std::move(label);
    m.x_values = inner;
    m.y_values = outer;
    m.values = std::move(values);
    return m;
  };
  std::vector<plot::TileMap> maps{
      map("failure_map.png", "Outcome of each point (grey: no result)", "", outcome),
      map("min_fly_height_map.png", "Minimum fly height (any point of the slider)",
          "fly height (nm)", min_fh),
      map("max_impact_force_map.png", "Peak impact force", "force (mN)", impact)};
  maps[0].categories = point_outcomes();
  plot::render_all(maps, "study", quiet);
}

// For one varied key: the extrema over it, like the sweep's plots over the shock level.
void plot_lines(const fs::path& dir, const Variation& v, bool quiet) {
  using plot::Curve;
  const fs::path csv = dir / "study.csv";
  const auto curve = [&](const char* column, const char* title, double factor) {
    return Curve{v.key, column, title, 1.0, factor};
  };
  const std::string x = plot::literal_text(v.key);
  const std::vector<plot::LinePlot> plots{
      {csv, dir / "fly_height.png", "Nominal and minimum fly height", x, "fly height (nm)",
       {curve(summary_key::kMaxNominalFlyHeight_nm, "max nominal", 1.0),
        curve(summary_key::kMinNominalFlyHeight_nm, "min nominal", 1.0),
        curve(summary_key::kMinFlyHeight_nm, "min (any point)", 1.0)}},
      {csv, dir / "air_bearing_force.png", "Air-bearing force extrema (< 0: tension)", x,
       "force (mN)",
       {curve(summary_key::kMaxAirBearingForce_N, "max", 1e3),
        curve(summary_key::kMinAirBearingForce_N, "min", 1e3)}},
      {csv, dir / "contact_force.png", "Maximum contact and impact force", x, "force (mN)",
       {curve(summary_key::kMaxContactForce_N, "asperity contact", 1e3),
        curve(summary_key::kMaxImpactForce_N, "impact", 1e3)}},
  };
  plot::render_all(plots, "study", quiet);
}

void print_table(const StudyPlan& plan, const std::vector<PointResult>& results) {
  std::printf("%-40s  %-16s  %9s %9s  %s\n", "point", "outcome", "min FH", "impact", "status");
  std::printf("%-40s  %-16s  %9s %9s\n", "", "", "(nm)", "(mN)");
  for (const PointResult& r : results) {
    const auto num = [&](const char* key, double factor) {
      const double v = summary_number(r, key, factor);
      char text[32] = "-";
      if (std::isfinite(v)) std::snprintf(text, sizeof text, "%.3f", v);
      return std::string(text);
    };
    const std::string outcome = point_outcome(r);
    std::printf("%-40s  %-16s  %9s %9s  %s\n", plan.points[r.index].name.c_str(),
                outcome.empty() ? "-" : outcome.c_str(),
                num(summary_key::kMinFlyHeight_nm, 1.0).c_str(),
                num(summary_key::kMaxImpactForce_N, 1e3).c_str(), r.status.c_str());
  }
}

int run_study(const StudyOptions& o) {
  std::vector<Variation> vars;
  std::vector<std::vector<double>> values;
  std::string spec_in_error;
  try {
    std::set<std::string> keys;
    for (const std::string& text : o.vary) {
      spec_in_error = "--vary " + text;
      vars.push_back(parse_variation(text));
      if (!keys.insert(vars.back().key).second)
        throw SpecError(vars.back().key + " is varied twice");
    }
    spec_in_error = o.samples > 0 ? "--samples " + std::to_string(o.samples) : "--vary";
    values = o.samples > 0 ? sample_points(vars, o.samples, o.seed) : grid_points(vars);
  } catch (const SpecError& e) {
    std::cerr << "opshock study: " << spec_in_error << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  StudyPlan plan;
  plan.command = "study";
  plan.noun = "points";
  plan.run = o.run;
  keep_standard_input(plan.run.config);
  plan.config = config_from_options(plan.run.config);
  if (plan.config.shock.shape == ShockShape::kTabulated)
    for (const Variation& v : vars)
      if (v.key == "shock.amplitude_G" || v.key == "shock.width_s")
        throw ConfigError({"--vary " + v.text + ": a tabulated pulse (shock.shape = "
                           "\"tabulated\") does not use " + v.key});
  if (o.samples > 0) plan.leading_columns.push_back("sample");
  for (const Variation& v : vars) plan.leading_columns.push_back(v.key);
  for (std::size_t p = 0; p < values.size(); ++p) {
    StudyPoint point;
    point.name = point_name(vars, values[p], o.samples > 0 ? p + 1 : 0);
    if (o.samples > 0) point.fields.push_back(std::to_string(p + 1));
    std::vector<std::string> sets;
    for (std::size_t k = 0; k < vars.size(); ++k) {
      const std::string value = format_shortest(values[p][k]);
      sets.push_back(vars[k].key + "=" + value);
      point.run_args.insert(point.run_args.end(), {"--set", sets.back()});
      point.fields.push_back(value);
    }
    // Every point must be a valid case before anything runs, by the checks of check-config
    // with these --set after the study's own (its run reads the study's config.toml with them).
    Config point_config;
    try {
      point_config = point_config_from_options(plan.run.config, sets);
      // A point without a finer contact patch is refused here, not in its run.
      if (o.points.check_convergence) convergence_reference_config(point_config);
    } catch (const ConfigError& e) {
      std::vector<std::string> problems;
      for (const std::string& problem : e.problems())
        problems.push_back("point " + point.name + ": " + problem);
      throw ConfigError(problems);
    }
    plan.point_bytes = std::max(plan.point_bytes, check_grid_memory(point_config));
    point.run_args = with_point_run_arguments(std::move(point.run_args), o.points);
    plan.points.push_back(std::move(point));
  }
  plan.csv_name = "study.csv";
  plan.jobs = o.points.jobs;
  plan.resume = o.points.resume;
  plan.outcome_column = true;
  const bool quiet = o.run.quiet;
  const std::size_t count = plan.points.size();
  if (o.samples == 0 && vars.size() == 2)
    plan.plot = [vars, quiet, count](const fs::path& dir, const std::vector<PointResult>& r) {
      plot_maps(dir, vars, r, count, quiet);
    };
  else if (o.samples == 0 && vars.size() == 1)
    plan.plot = [v = vars[0], quiet](const fs::path& dir, const std::vector<PointResult>&) {
      plot_lines(dir, v, quiet);
    };
  plan.print_table = [&plan](const std::vector<PointResult>& r) { print_table(plan, r); };
  return run_study_plan(plan);
}

}  // namespace

Command add_study_command(CLI::App& parent) {
  CLI::App* command = parent.add_subcommand(
      "study", "a parameter study: the shock run at every point of a grid (or a Monte-Carlo "
               "sample) of config keys, each its own run in DIR/<point>/, in parallel or over "
               "MPI ranks (mpirun -n N opshock study ...); writes study.csv and, for two keys, "
               "the failure map");
  auto options = std::make_shared<StudyOptions>();
  add_run_options(*command, options->run);
  command
      ->add_option("--vary", options->vary,
                   "KEY=SPEC: a numeric config key and its values: START:STOP:STEP (STOP "
                   "included when on the grid), a list a,b,c, or with --samples normal(mean,std) "
                   "or uniform(a,b); repeat for the full grid of several keys (the first varies "
                   "slowest)")
      ->type_name("KEY=SPEC")
      ->required();
  command
      ->add_option("--samples", options->samples,
                   "draw this many Monte-Carlo points from the --vary distributions instead of "
                   "a grid")
      ->check(CLI::PositiveNumber);
  CLI::Option* seed = command->add_option("--seed", options->seed,
                      "the seed of the --samples draws (the same points on every machine); "
                      "default 1");
  add_point_run_options(*command, options->points, "study", "points");
  return {command, [options, seed] {
            if (options->samples == 0 && seed->count() > 0)
              throw ConfigError({"--seed is for --samples (a grid draws nothing)"});
            return run_study(*options);
          }};
}

}  // namespace opshock::cli
