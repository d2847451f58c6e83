// The configuration (defaults, TOML files, --set overrides, validation, print-default round
// trip) and the checks of the surface layers it holds.

#include "core/config.hpp"
#include "core/config_schema.hpp"
#include "core/number_format.hpp"
#include "core/polygon.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "support/expect_contains.hpp"
#include "support/temp_folder_test.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace opshock {
namespace {

namespace fs = std::filesystem;

// The ConfigError message of loading `toml` (named "case.toml") with `overrides`; fails the
// test if it loads.
std::string load_error(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    load_config_from_text(toml, "case.toml", overrides);
  } catch (const ConfigError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << toml;
  return {};
}

std::string set_error(const std::vector<std::string>& overrides) {
  return load_error("", overrides);
}

// A layers table of one layer with the given polygon, for the layer-validation tests.
std::string one_layer_toml(const std::string& polygon, const std::string& depth = "0.0") {
  return "[[slider.layers]]\ndepth_m = " + depth + "\npolygons = [" + polygon + "]\n";
}

// ---------------------------------------------------------------------------------------
// Defaults and the round trip.

TEST(ConfigDefaults, DefaultCaseIsValidAndIsWhatLoadGivesWithoutInput) {
  const Config config = default_config();
  EXPECT_NO_THROW(validate_config(config));
  EXPECT_EQ(load_config(std::nullopt), config);
  EXPECT_EQ(config.operating.rpm, 3600.0);
  EXPECT_EQ(config.operating.radius_m, 10e-3);
  EXPECT_EQ(config.air.slip_model, SlipModel::kFukuiKaneko);
  EXPECT_EQ(config.suspension.gram_load_N, 0.014709975);  // 1.5 gf
  EXPECT_EQ(config.grid.nx, 128);
  EXPECT_EQ(config.shock.shape, ShockShape::kHalfSine);
  EXPECT_EQ(config.solver.linear_solver, LinearSolverKind::kUmfpack);
  EXPECT_EQ(config.slider.nominal_point_m, (Point2D{0.85e-3, 0.35e-3}));
}

TEST(ConfigDefaults, FirstDefaultLayerCoversTheWholeSlider) {
  const Config config = default_config();
  ASSERT_EQ(config.slider.layers.size(), 3u);
  const SurfaceLayer& cavity = config.slider.layers.front();
  ASSERT_EQ(cavity.polygons.size(), 1u);
  EXPECT_DOUBLE_EQ(std::abs(signed_area_m2(cavity.polygons.front())),
                   config.slider.length_m * config.slider.width_m);
  EXPECT_EQ(config.slider.layers.back().depth_m, 0.0);
}

TEST(ConfigDefaults, ValueInitializedConfigIsRejected) {
  EXPECT_THROW(validate_config(Config{}), ConfigError);
}

TEST(ConfigRoundTrip, PrintDefaultRereadsToTheDefault) {
  const std::string text = config_to_toml(default_config());
  const Config reread = load_config_from_text(text, "print-default");
  EXPECT_EQ(reread, default_config());
  EXPECT_EQ(config_to_toml(reread), text);
}

TEST(ConfigRoundTrip, EveryKeyIsPrintedAfterItsDocAndAllowedValues) {
  std::string text = config_to_toml(default_config());
  // Undo the wrapping of long comments (continuation lines start with "#   ").
  for (std::size_t at; (at = text.find("\n#   ")) != std::string::npos;) text.replace(at, 5, " ");
  for (const KeySpec& spec : config_keys()) {
    if (spec.type == ValueType::kLayers) {
      EXPECT_CONTAINS(text, ("[[" + spec.name() + "]]"));
      continue;
    }
    if (spec.type == ValueType::kWalls ||
        spec.type == ValueType::kLimiters) {  // none by default: an empty array, documented
      EXPECT_CONTAINS(text, ("# " + std::string(spec.doc) + ". Keys of each [[" + spec.name() +
                             "]] table:"));
      EXPECT_CONTAINS(text, ("\n" + std::string(spec.key) + " = []\n"));
      continue;
    }
    const std::string comment = "# " + std::string(spec.doc) + "; allowed: " + spec.allowed();
    EXPECT_CONTAINS(text, (comment + "\n" + std::string(spec.key) + " = "))
        << spec.name();
  }
}

TEST(ConfigRoundTrip, NumbersThatNeedAllDigitsSurvive) {
  Config config = default_config();
  config.operating.rpm = (0.1 + 0.2) * 1e4;         // 3000.0000000000005
  config.air.viscosity_Pa_s = 1.0 / 3.0 * 1e-4;
  config.shock.amplitude_G = -std::nextafter(200.0, 0.0);
  config.contact.summit_density_per_m2 = 1.2345678901234567e15;
  config.slider.layers[1].polygons[0][1].x_m = 2.0 / 3.0 * 1e-4;
  config.slider.layers[1].name = "a \"quoted\"\tname\\";
  const Config reread = load_config_from_text(config_to_toml(config), "round trip");
  EXPECT_EQ(reread, config);
  EXPECT_EQ(reread.operating.rpm, (0.1 + 0.2) * 1e4);
}

TEST(ConfigRoundTrip, RampsWallsTaperAndPointsOfInterestSurvive) {
  Config config = default_config();
  SurfaceLayer ramp;
  ramp.name = "ramp";
  ramp.polygons = {{{0.1e-3, 0.1e-3}, {0.2e-3, 0.1e-3}, {0.15e-3, 0.3e-3}}};
  ramp.depth_plane = {{0.1e-3, 0.1e-3, 0.5e-6}, {0.2e-3, 0.1e-3, 0.1e-6}, {0.15e-3, 0.3e-3, 0.3e-6}};
  config.slider.layers.push_back(ramp);
  config.slider.layers[2].walls = {{0, 1, 2, 1}, {1, 1, 1, 1}};
  config.slider.walls = {{{0.0, 10e-6}, {0.0, 2.3e-6}}, {{0.0, 5e-6, 20e-6}, {0.0, 1e-6, 2.3e-6}}};
  config.slider.taper_length_m = 0.1e-3;
  config.slider.taper_angle_rad = 0.01;
  config.slider.points_of_interest_m = {{0.8e-3, 0.3e-3}, {0.8e-3, 0.4e-3}};
  const std::string text = config_to_toml(config);
  const Config reread = load_config_from_text(text, "round trip");
  EXPECT_EQ(reread, config) << text;
  EXPECT_EQ(reread.slider.layers.back().depth_plane.size(), 3u);
  EXPECT_EQ(reread.slider.walls.size(), 2u);
  // And with no points of interest and no walls (the empty forms).
  config.slider.walls.clear();
  config.slider.layers[2].walls.clear();
  config.slider.points_of_interest_m.clear();
  EXPECT_EQ(load_config_from_text(config_to_toml(config), "round trip"), config);
}

TEST(ConfigRoundTrip, ARailFilesDesignIsWrittenOutAndReadsBack) {
  const std::string path = std::string(OPSHOCK_EXAMPLES_DIR) + "/walled_rail.dat";
  const Config config =
      load_config_from_text("[slider]\nrail_file = \"" + path + "\"\n", "rail.toml");
  EXPECT_EQ(config.slider.walls.size(), 2u);
  const std::string text = config_to_toml(config);
  EXPECT_NE(text.find("# The slider below was read from " + path + ".\nrail_file = \"\"\n"),
            std::string::npos);
  Config reread = load_config_from_text(text, "written");
  EXPECT_TRUE(reread.slider.rail_file.empty());
  reread.slider.rail_file = config.slider.rail_file;
  EXPECT_EQ(reread, config);
}

TEST(ConfigValidation, AFlushRampIsAccepted) {
  // Depth 0 at two vertices: the plane through the points gives -1e-23 m there (round-off).
  const Config config = load_config_from_text(
      "[slider]\n[[slider.layers]]\ndepth_m = 2e-6\npolygons = [[[0, 0], [0.85e-3, 0], "
      "[0.85e-3, 0.7e-3], [0, 0.7e-3]]]\n[[slider.layers]]\ndepth_plane_m = [[0.3e-3, 0.1e-3, "
      "0.0], [0.4e-3, 0.2e-3, 0.0], [0.1e-3, 0.1e-3, 0.3e-6]]\npolygons = [[[0.1e-3, 0.1e-3], "
      "[0.3e-3, 0.1e-3], [0.4e-3, 0.2e-3]]]\n",
      "flush.toml");
  EXPECT_EQ(config.slider.layers.size(), 2u);
  EXPECT_NO_THROW(SliderGeometry{slider_geometry_params(config)});
}

TEST(ConfigValidation, RampsWallsAndTaperAreChecked) {
  const auto problems_of = [](const std::string& toml) {
    try {
      load_config_from_text(toml, "test.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ramp_head =
      "[[slider.layers]]\ndepth_m = 2e-6\npolygons = [[[0, 0], [0.85e-3, 0], [0.85e-3, 0.7e-3], "
      "[0, 0.7e-3]]]\n[[slider.layers]]\npolygons = [[[1e-4, 1e-4], [2e-4, 1e-4], [2e-4, 2e-4]]]\n";
  EXPECT_NE(problems_of("[slider]\n" + ramp_head +
                        "depth_plane_m = [[0, 0, 1e-7], [1e-4, 1e-4, 1e-7], [2e-4, 2e-4, 1e-7]]\n")
                .find("the three points must not be collinear"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\n" + ramp_head +
                        "depth_plane_m = [[0, 0, 1e-7], [1e-4, 0, -1e-6], [0, 1e-4, 1e-7]]\n")
                .find("the ramp's depth there"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\n" + ramp_head + "depth_m = 1e-7\ndepth_plane_m = [[0, 0, 1e-7], "
                        "[1e-4, 0, 1e-7], [0, 1e-4, 1e-7]]\n")
                .find("both depth_m and depth_plane_m"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\n" + ramp_head + "depth_m = 1e-7\nwalls = [[0, 3, 0]]\n")
                .find("walls names wall 3 for edge 2; slider.walls has 0"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\n" + ramp_head + "depth_m = 1e-7\nwalls = [[0, 1]]\n")
                .find("walls lists 2 edges; the polygon has 3"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\n" + ramp_head + "depth_m = 1e-7\n[[slider.walls]]\n"
                        "distances_m = [0, 1e-5, 1e-5]\ndepths_m = [1e-7, 1e-6, 2e-6]\n")
                .find("distances must be finite, >= 0 and increasing"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\ntaper_length_m = 1e-4\n").find("a taper needs both > 0"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\ntaper_length_m = 2e-4\ntaper_angle_rad = 1.5\n")
                .find("the taper's depth at the leading edge"),
            std::string::npos);
  EXPECT_NE(problems_of("[slider]\npoints_of_interest_m = [[0.8e-3, 0.3e-3], [0.9e-3, 0.3e-3]]\n")
                .find("point 2 (0.0009, 0.0003) lies outside the slider"),
            std::string::npos);
}

TEST(ConfigEquality, DiffersWhenAnyKeyDiffers) {
  const Config base = default_config();
  Config changed = base;
  changed.disk.elements += 1;
  EXPECT_NE(changed, base);
  changed = base;
  changed.slider.layers[2].polygons[1][3].y_m += 1e-9;
  EXPECT_NE(changed, base);
}

TEST(ConfigEnums, WordsRoundTrip) {
  for (const SlipModel value : EnumValues<SlipModel>::all) {
    EXPECT_EQ(enum_from_string<SlipModel>(to_string(value)), value);
  }
  for (const ShockShape value : EnumValues<ShockShape>::all) {
    EXPECT_EQ(enum_from_string<ShockShape>(to_string(value)), value);
  }
  EXPECT_EQ(to_string(ShockShape::kHalfSine), "half_sine");
  EXPECT_EQ(to_string(CouplingScheme::kPartitioned), "partitioned");
  EXPECT_EQ(enum_from_string<LinearSolverKind>("cholmod"), LinearSolverKind::kCholmod);
  EXPECT_FALSE(enum_from_string<ShockShape>("Half_Sine").has_value());
}

// ---------------------------------------------------------------------------------------
// Reading files.

// The suite's fixture (GoogleTest takes one per suite): a folder of its own per test, left
// empty by the tests that read no file.
class ConfigFile : public test_support::TempFolderTest {
 protected:
  ConfigFile() : TempFolderTest("opshock_test_config_") {}
};

TEST_F(ConfigFile, OmittedKeysKeepTheirDefaultsAndIntegersAreAcceptedForReals) {
  const Config config = load_config_from_text("[operating]\nrpm = 5400\n", "case.toml");
  EXPECT_EQ(config.operating.rpm, 5400.0);
  Config expected = default_config();
  expected.operating.rpm = 5400.0;
  EXPECT_EQ(config, expected);
}

TEST_F(ConfigFile, UnknownKeySuggestsTheClosestKnownKey) {
  const std::string message = load_error("[operating]\nrmp = 5400\n");
  EXPECT_CONTAINS(message, ("case.toml:2:1"));
  EXPECT_CONTAINS(message, ("unknown key operating.rmp"));
  EXPECT_CONTAINS(message, ("did you mean operating.rpm?"));
}

TEST_F(ConfigFile, KeyInTheWrongSectionPointsToItsSection) {
  EXPECT_CONTAINS(load_error("[air]\nrpm = 5400\n"), ("did you mean operating.rpm?"));
  EXPECT_CONTAINS(load_error("rpm = 5400\n"), ("outside any section; did you mean operating.rpm"));
}

TEST_F(ConfigFile, UnknownSectionSuggestsTheClosestSection) {
  const std::string message = load_error("[operatng]\nrpm = 5400\n");
  EXPECT_CONTAINS(message, ("unknown section [operatng]; did you mean [operating]?"));
  EXPECT_CONTAINS(load_error("[xyz]\n"), ("the sections are operating, air, slider"));
}

TEST(ConfigRoundTrip, LimitersSurviveAndAreChecked) {
  Config config = default_config();
  config.suspension.limiters = {{"tongue", -0.4e-3, 0.0, 50e-6, 1e5, 0.5},
                                {"lift-tab", 0.3e-3, 0.1e-3, 80e-6, 2e4, 1.0}};
  const std::string text = config_to_toml(config);
  EXPECT_EQ(load_config_from_text(text, "round trip"), config) << text;
  const std::string table = "[[suspension.limiters]]\n";
  const std::string tongue = table + "name = \"t\"\nx_m = 0.0\ny_m = 0.0\nclearance_m = 5e-5\n"
                                     "stiffness_N_per_m = 1e5\n";
  EXPECT_EQ(load_config_from_text(tongue, "case.toml").suspension.limiters[0].restitution, 1.0);
  EXPECT_CONTAINS(load_error(tongue + "depth_m = 1\n"),
                  "suspension.limiters: limiter 1: unknown key depth_m; the keys are name, x_m");
  EXPECT_CONTAINS(load_error(table + "name = \"t\"\nx_m = 0.0\ny_m = 0.0\n"
                                     "stiffness_N_per_m = 1e5\n"),
                  "limiter 1: missing clearance_m");
  EXPECT_CONTAINS(load_error(tongue + "restitution = \"high\"\n"),
                  "limiter 1: restitution: expected a number, got string");
  EXPECT_CONTAINS(load_error(tongue + tongue), "limiter 2: name \"t\" is already limiter 1's");
  const std::string bad = table + "name = \"a b\"\nx_m = 0.02\ny_m = 0.0\nclearance_m = 0\n"
                                  "stiffness_N_per_m = 1e5\nrestitution = 0.1\n";
  const std::string message = load_error(bad);
  EXPECT_CONTAINS(message, "name \"a b\" must be a word");
  EXPECT_CONTAINS(message, "x_m = 0.02 is not allowed");
  EXPECT_CONTAINS(message, "clearance_m = 0 is not allowed; allowed: in (0, 0.001]");
  EXPECT_CONTAINS(message, "restitution = 0.1 is not allowed");
  // On the structure it names: over the slider (0.85 x 0.7 mm), its edge included.
  const auto at = [&](const char* x, const char* y) {
    return table + "name = \"t\"\nx_m = " + x + "\ny_m = " + y +
           "\nclearance_m = 5e-5\nstiffness_N_per_m = 1e5\n";
  };
  EXPECT_CONTAINS(load_error(at("-9.9e-3", "0.0")),
                  "case.toml:1:1: suspension.limiters: limiter 1 (\"t\"): x_m = -0.0099, y_m = 0 "
                  "lies off the slider (|x_m| <= 0.000425, |y_m| <= 0.00035 from its centre)");
  EXPECT_CONTAINS(load_error(at("9e-3", "9e-3")), "lies off the slider");
  EXPECT_CONTAINS(load_error(at("0.0", "0.36e-3")), "lies off the slider");
  EXPECT_EQ(load_config_from_text(at("-0.425e-3", "0.35e-3"), "case.toml").suspension.limiters.size(),
            1u);
}

TEST_F(ConfigFile, WrongTypeNamesKeyValueAndExpectedType) {
  const std::string message = load_error("[operating]\nrpm = \"fast\"\n");
  EXPECT_CONTAINS(message, ("case.toml:2:7: operating.rpm: expected a finite number in "
                                 "[1, 30000], got string \"fast\""));
  EXPECT_CONTAINS(load_error("[grid]\nnx = 96.5\n"),
              ("grid.nx: expected an integer in [8, 4096], got number 96.5"));
  EXPECT_CONTAINS(load_error("[solver]\nreuse_factorization = 1\n"),
              ("solver.reuse_factorization: expected true or false, got integer 1"));
  EXPECT_CONTAINS(load_error("[shock]\nshape = 3\n"), ("shock.shape: expected one of"));
  EXPECT_CONTAINS(load_error("[slider]\nnominal_point_m = [1e-4]\n"),
              ("slider.nominal_point_m: expected [x, y]"));
  EXPECT_CONTAINS(load_error("operating = 3\n"), ("operating must be a section"));
}

TEST_F(ConfigFile, OutOfRangeValuesNameSourceKeyValueAndRange) {
  EXPECT_CONTAINS(load_error("[disk]\nthickness_m = -1e-3\n"),
              ("case.toml:2:15: disk.thickness_m = -0.001 is out of range; allowed: "
                        "a finite number in (0, 0.01]"));
  EXPECT_CONTAINS(load_error("[grid]\nnx = 4\n"),
              ("grid.nx = 4 is out of range; allowed: an integer in [8, 4096]"));
  EXPECT_CONTAINS(load_error("[operating]\nrpm = nan\n"),
              ("operating.rpm = nan is out of range"));
  EXPECT_CONTAINS(load_error("[disk]\npoisson_ratio = 0.5\n"),
              ("disk.poisson_ratio = 0.5 is out of range; allowed: a finite number in "
                        "(-1, 0.5)"));
  EXPECT_CONTAINS(load_error("[slider]\nlength_m = 0.85\n"),  // mm typed as m
              ("slider.length_m = 0.85 is out of range"));
}

TEST_F(ConfigFile, BadChoiceListsTheChoices) {
  EXPECT_CONTAINS(load_error("[air]\nslip_model = \"fukui\"\n"),
              ("air.slip_model = \"fukui\" is not allowed; allowed: one of continuum, "
                        "first_order, second_order, fukui_kaneko"));
}

TEST_F(ConfigFile, EveryProblemIsReportedAtOnce) {
  try {
    load_config_from_text("[operating]\nrmp = 1\n[grid]\nnx = 2\n", "case.toml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problems().size(), 2u);
    EXPECT_CONTAINS(error.what(), ("2 configuration problems"));
  }
}

TEST_F(ConfigFile, SyntaxErrorNamesFileAndLine) {
  const std::string message = load_error("[operating]\nrpm = 3600 3600\n");
  EXPECT_CONTAINS(message, ("case.toml:2:"));
  EXPECT_CONTAINS(message, ("TOML syntax error"));
}

TEST_F(ConfigFile, MissingFileIsAConfigError) {
  try {
    load_config(fs::path("no-such-dir/no-such-case.toml"));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_CONTAINS(error.what(), ("no-such-dir/no-such-case.toml"));
    EXPECT_CONTAINS(error.what(), ("no such file"));
  }
}

// ---------------------------------------------------------------------------------------
// Checks between keys.

TEST(ConfigCrossChecks, OuterRadiusMustExceedClampRadius) {
  const std::string message = set_error({"disk.outer_radius_m=3e-3"});
  EXPECT_CONTAINS(message, ("--set disk.outer_radius_m=3e-3: disk.outer_radius_m = 0.003 "
                                 "must be greater than disk.clamp_radius_m = 0.0035 (default)"));
}

TEST(ConfigCrossChecks, SliderRadiusMustLieOnTheDisk) {
  const std::string message = load_error("[operating]\nradius_m = 0.02\n");
  EXPECT_CONTAINS(message, ("case.toml:2:12: operating.radius_m = 0.02 must lie between "
                                 "disk.clamp_radius_m = 0.0035 (default) and "
                                 "disk.outer_radius_m = 0.0135 (default)"));
  EXPECT_CONTAINS(set_error({"operating.radius_m=0.003"}), ("operating.radius_m = 0.003"));
}

TEST(ConfigCrossChecks, NominalAndLoadPointsMustLieOnTheSlider) {
  EXPECT_CONTAINS(set_error({"slider.nominal_point_m=[0.9e-3, 0.35e-3]"}),
              ("slider.nominal_point_m = (0.0009, 0.00035) lies outside the slider"));
  EXPECT_CONTAINS(set_error({"suspension.load_offset_x_m=0.5e-3"}),
              ("suspension.load_offset_x_m = 0.0005"));
}

TEST(ConfigCrossChecks, TimeStepsMustBeOrdered) {
  EXPECT_CONTAINS(set_error({"solver.initial_step_s=1e-4"}),
              ("solver.initial_step_s = 0.0001 must lie between solver.min_step_s = "
                        "1e-12 (default) and solver.max_step_s = 2e-05 (default)"));
}

TEST(ConfigCrossChecks, TabulatedShockNeedsAnExistingTable) {
  EXPECT_CONTAINS(set_error({"shock.shape=tabulated"}),
              ("--set shock.shape=tabulated: shock.shape = \"tabulated\" needs "
                        "shock.table_file, a CSV file"));
  EXPECT_CONTAINS(set_error({"shock.shape=tabulated", "shock.table_file=no-such-pulse.csv"}),
              ("no-such-pulse.csv\": no such file"));
}

TEST_F(ConfigFile, RelativeTablePathIsRelativeToTheConfigFile) {
  fs::create_directories(dir_ / "case");
  std::ofstream(dir_ / "case" / "pulse.csv") << "time_s,acceleration_G\n0,0\n";
  std::ofstream(dir_ / "case" / "case.toml")
      << "[shock]\nshape = \"tabulated\"\ntable_file = \"pulse.csv\"\n";
  const Config config = load_config(dir_ / "case" / "case.toml");
  EXPECT_EQ(fs::path(config.shock.table_file), fs::absolute(dir_ / "case" / "pulse.csv"));
  EXPECT_TRUE(fs::path(config.shock.table_file).is_absolute());
}

TEST_F(ConfigFile, WrittenConfigRereadsEqual) {
  Config config = default_config();
  config.operating.skew_deg = -12.5;
  config.grid.ny = 64;
  config.solver.coupling = CouplingScheme::kPartitioned;
  write_config_toml(dir_ / "config.toml", config);
  EXPECT_EQ(load_config(dir_ / "config.toml"), config);
  EXPECT_FALSE(fs::exists(dir_ / "config.toml.partial"));
}

TEST_F(ConfigFile, ErrorsNameTheFilePath) {
  const fs::path path = dir_ / "bad.toml";
  std::ofstream(path) << "[disk]\n\nthickness_m = 0.0\n";
  try {
    load_config(path);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_CONTAINS(error.what(), (path.string() + ":3:15: disk.thickness_m = 0 is out of "
                                        "range"));
  }
}

// ---------------------------------------------------------------------------------------
// --set overrides.

TEST(ConfigOverrides, ValuesAreTomlAndBareWordsAreStrings) {
  const Config config = load_config(
      std::nullopt, {"operating.rpm=5400", "shock.shape=\"haversine\"", "grid.nx = 128",
                     "solver.reuse_factorization=true", "air.slip_model=second_order",
                     "slider.nominal_point_m=[0.8e-3, 0.35e-3]"});
  EXPECT_EQ(config.operating.rpm, 5400.0);
  EXPECT_EQ(config.shock.shape, ShockShape::kHaversine);
  EXPECT_EQ(config.grid.nx, 128);
  EXPECT_TRUE(config.solver.reuse_factorization);
  EXPECT_EQ(config.air.slip_model, SlipModel::kSecondOrder);
  EXPECT_EQ(config.slider.nominal_point_m, (Point2D{0.8e-3, 0.35e-3}));
  EXPECT_EQ(load_config(std::nullopt, {"shock.shape=haversine"}).shock.shape,
            ShockShape::kHaversine);
}

TEST(ConfigOverrides, ApplyAfterTheFileAndInOrder) {
  const Config config = load_config_from_text(
      "[operating]\nrpm = 4200\nskew_deg = 5\n", "case.toml",
      {"operating.rpm=5400", "operating.rpm=7200"});
  EXPECT_EQ(config.operating.rpm, 7200.0);
  EXPECT_EQ(config.operating.skew_deg, 5.0);
}

TEST(ConfigOverrides, PathValuesBecomeAbsolute) {
  const Config config = load_config(std::nullopt, {"shock.table_file=data/pulse.csv"});
  EXPECT_EQ(fs::path(config.shock.table_file), fs::absolute("data/pulse.csv"));
}

TEST(ConfigOverrides, LayersCanBeSetAsInlineTables) {
  const Config config = load_config(
      std::nullopt, {"slider.layers=[{name = \"flat\", depth_m = 0.0, polygons = "
                     "[[[0, 0], [0.85e-3, 0], [0.85e-3, 0.70e-3], [0, 0.70e-3]]]}]"});
  ASSERT_EQ(config.slider.layers.size(), 1u);
  EXPECT_EQ(config.slider.layers[0].name, "flat");
  EXPECT_EQ(config.slider.layers[0].polygons[0][2], (Point2D{0.85e-3, 0.70e-3}));
}

TEST(ConfigOverrides, BadOverridesAreRejected) {
  EXPECT_CONTAINS(set_error({"operating.rpm"}),
              ("--set operating.rpm: expected section.key=value"));
  EXPECT_CONTAINS(set_error({"rpm=5400"}), ("'rpm' without a section"));
  EXPECT_CONTAINS(set_error({"operating.rmp=5400"}),
              ("--set operating.rmp=5400: unknown key operating.rmp; did you mean "
                        "operating.rpm?"));
  EXPECT_CONTAINS(set_error({"operatin.rpm=5400"}), ("did you mean [operating]?"));
  EXPECT_CONTAINS(set_error({"operating.rpm=fast"}),
              ("--set operating.rpm=fast: operating.rpm: 'fast' is not a TOML value; "
                        "allowed: a finite number in [1, 30000]"));
  EXPECT_CONTAINS(set_error({"operating.rpm=-1"}),
              ("--set operating.rpm=-1: operating.rpm = -1 is out of range"));
  EXPECT_CONTAINS(set_error({"grid.nx=1.5"}), ("grid.nx: expected an integer"));
  EXPECT_CONTAINS(set_error({"shock.shape=haversne"}),
              ("shock.shape = \"haversne\" is not allowed; allowed: one of half_sine, "
                        "haversine, square, triangle, tabulated"));
  EXPECT_CONTAINS(set_error({"operating.rpm=1\nskew_deg=3"}), ("is not a TOML value"));
}

// ---------------------------------------------------------------------------------------
// Surface layers.

TEST(ConfigLayers, VertexOutsideTheSliderNamesLayerPolygonAndVertex) {
  const std::string message = load_error(
      one_layer_toml("[[0, 0], [0.9e-3, 0], [0.85e-3, 0.7e-3], [0, 0.7e-3]]"));
  EXPECT_CONTAINS(message, ("slider.layers: layer 1, polygon 1, vertex 2 (0.0009, 0) lies "
                                 "outside the slider [0, 0.00085] x [0, 0.0007] m"));
  EXPECT_CONTAINS(message, ("case.toml"));
}

TEST(ConfigLayers, VertexOnTheOutlineWithinRoundOffIsAccepted) {
  const double just_outside = 0.85e-3 + 0.5e-12;
  EXPECT_NO_THROW(load_config_from_text(
      one_layer_toml("[[0, 0], [" + format_shortest(just_outside) + ", 0], [0.85e-3, 0.7e-3]]"),
      "case.toml"));
  EXPECT_CONTAINS(load_error(one_layer_toml("[[0, 0], [0.85e-3, -1e-11], [0.85e-3, 0.7e-3]]")),
              ("vertex 2 (0.00085, -1e-11) lies outside"));
}

TEST(ConfigLayers, TooFewVerticesIsRejected) {
  EXPECT_CONTAINS(load_error(one_layer_toml("[[0, 0], [1e-4, 0]]")),
              ("layer 1, polygon 1 has 2 vertices; a polygon needs at least 3"));
}

TEST(ConfigLayers, SelfIntersectingPolygonNamesTheEdges) {
  const std::string message =
      load_error(one_layer_toml("[[0, 0], [1e-4, 1e-4], [1e-4, 0], [0, 1e-4]]"));
  EXPECT_CONTAINS(message, ("layer 1, polygon 1 is self-intersecting: edge vertex 1 (0, 0) "
                                 "-> vertex 2 (0.0001, 0.0001) meets edge vertex 3 (0.0001, 0) "
                                 "-> vertex 4 (0, 0.0001)"));
}

TEST(ConfigLayers, RepeatedClosingVertexIsExplained) {
  EXPECT_CONTAINS(load_error(one_layer_toml("[[0, 0], [1e-4, 0], [1e-4, 1e-4], [0, 0]]")),
              ("vertex 4 (0, 0) repeats as vertex 1 (do not close the polygon"));
}

TEST(ConfigLayers, NegativeOrNonFiniteDepthIsRejected) {
  const std::string square = "[[0, 0], [1e-4, 0], [1e-4, 1e-4], [0, 1e-4]]";
  EXPECT_CONTAINS(load_error(one_layer_toml(square, "-1e-6")),
              ("layer 1: depth_m = -1e-06 is out of range; allowed: a finite number "
                        ">= 0"));
  EXPECT_CONTAINS(load_error(one_layer_toml(square, "nan")), ("depth_m = nan"));
}

TEST(ConfigLayers, LaterLayerIsNamedByIndexAndName) {
  const std::string toml =
      "[[slider.layers]]\ndepth_m = 2.5e-6\npolygons = [[[0, 0], [0.85e-3, 0], [0.85e-3, "
      "0.7e-3], [0, 0.7e-3]]]\n"
      "[[slider.layers]]\nname = \"pad\"\ndepth_m = 0.0\npolygons = [[[0, 0], [1e-4, 0], "
      "[1e-4, 1e-4], [0, 1e-4]], [[0, 0], [1e-3, 0], [0, 1e-4]]]\n";
  EXPECT_CONTAINS(load_error(toml), ("layer 2 (\"pad\"), polygon 2, vertex 2 (0.001, 0)"));
}

TEST(ConfigLayers, StructureErrorsAreNamed) {
  EXPECT_CONTAINS(load_error("[[slider.layers]]\npolygons = []\n"), ("missing depth_m"));
  EXPECT_CONTAINS(load_error("[[slider.layers]]\ndepht_m = 0.0\npolygons = []\n"),
              ("unknown key depht_m; did you mean depth_m?"));
  EXPECT_CONTAINS(load_error("[[slider.layers]]\ndepth_m = 0.0\npolygons = [[[0, 0], [1, 2, 3]]]\n"),
              ("layer 1, polygon 1, vertex 2: expected [x, y]"));
  EXPECT_CONTAINS(load_error("[slider]\nlayers = []\n"), ("no layers"));
  EXPECT_CONTAINS(load_error("[[slider.layers]]\ndepth_m = 0.0\npolygons = []\n"),
              ("layer 1: no polygons"));
}

TEST(ConfigLayers, FileLayersReplaceTheDefaultLayers) {
  const Config config = load_config_from_text(
      one_layer_toml("[[0, 0], [0.85e-3, 0], [0.85e-3, 0.7e-3], [0, 0.7e-3]]", "1e-6"),
      "case.toml");
  ASSERT_EQ(config.slider.layers.size(), 1u);
  EXPECT_EQ(config.slider.layers[0].depth_m, 1e-6);
}

}  // namespace
}  // namespace opshock
