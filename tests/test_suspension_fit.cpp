// The inverse tool (DESIGN.md 4, solvers/suspension_fit): the measured-modes CSV reader and its
// errors; the objective's exact gradient (frequency misfit, 1 - MAC and regularization)
// against central finite differences; recovery of perturbed stiffness parameters from their
// own modes, also when two modes cross during the fit (paired by character and by MAC); fits
// to noisy frequencies from several starting points; the choice of the parameters the data
// determine; and the default suspension as the fit of the shipped reference modes.

#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/suspension_modes.hpp"
#include "solvers/inverse/measured_modes.hpp"
#include "solvers/inverse/suspension_fit.hpp"
#include "solvers/inverse/suspension_fit_objective.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef OPSHOCK_EXAMPLES_DIR
#error "OPSHOCK_EXAMPLES_DIR (the source tree's tools/examples) must be defined"
#endif

namespace opshock {
namespace {

#define EXPECT_MESSAGE(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// The fitted model's own round-off in relative frequency is ~1e-10 (the dense eigen solve);
// Ipopt's tol 1e-10 on the gradient leaves ln p within ~1e-8: recovery asks for 1e-4 (the
// issue's criterion), far above both.
constexpr double kRecoveryTolerance = 1e-4;

// Shape points as a vibrometer sees them: out-of-plane displacements on the load beam's axis
// (bending) and edge (torsion) and at the slider.
const std::vector<std::string> kShapePoints = {
    "load_beam_mid_z", "load_beam_tip_z", "load_beam_mid_edge_z", "load_beam_tip_edge_z",
    "slider_z"};

enum class Labels { kFrequenciesOnly, kCharacters, kShapes };

// The first `count` modes of the model `truth` as measured data: frequencies, and the model's
// characters or its shape values at kShapePoints.
MeasuredModes synthetic_modes(const SuspensionParams& truth, int count, Labels labels) {
  const Suspension suspension(truth);
  const SuspensionModeOptions options{0.02, 1e9};  // every mode
  const SuspensionModes modes = compute_suspension_modes(suspension, options);
  MeasuredModes data;
  data.source = "synthetic";
  if (labels == Labels::kShapes) data.shape_points = kShapePoints;
  for (int i = 0; i < count; ++i) {
    MeasuredMode m;
    m.line = i + 2;
    m.frequency_Hz = modes.modes[i].frequency_Hz;
    if (labels == Labels::kCharacters) {
      m.character = parse_mode_character(modes.modes[i].character);
      if (m.character->ordinal == 0) m.character->ordinal = 1;
    }
    if (labels == Labels::kShapes)
      for (const std::string& point : kShapePoints)
        m.shape.push_back(suspension_shape_point(suspension, point) * modes.basis.shapes.col(i));
    data.modes.push_back(m);
  }
  return data;
}

SuspensionParams perturbed(const std::vector<std::pair<std::string, double>>& factors) {
  SuspensionParams p = suspension_params(default_config());
  for (const auto& [name, factor] : factors) p.set(name, p.get(name) * factor);
  return p;
}

std::vector<std::string> names_of(const std::vector<std::pair<std::string, double>>& factors) {
  std::vector<std::string> names;
  for (const auto& f : factors) names.push_back(f.first);
  return names;
}

double worst_relative_error(const SuspensionFitSummary& fit, const SuspensionParams& truth) {
  double worst = 0.0;
  for (const FittedParameter& p : fit.parameters)
    worst = std::max(worst, std::abs(p.fitted / truth.get(p.name) - 1.0));
  return worst;
}

void print_fit(const char* title, const SuspensionFitSummary& fit) {
  std::printf("%s: %s, %d iterations, %d evaluations, objective %.3e -> %.3e\n", title,
              fit.status.c_str(), fit.iterations, fit.objective_evaluations,
              fit.initial_objective, fit.final_objective);
  for (const FittedParameter& p : fit.parameters)
    std::printf("  %-36s %.6e -> %.6e  at bound: %s\n", p.name.c_str(), p.initial, p.fitted,
                to_string(p.at_bound));
  for (const FittedMode& m : fit.modes)
    std::printf("  %10.3f Hz  initial %10.3f  fitted %10.3f  (%+.2e %%)  %-22s %s MAC %.6f\n",
                m.measured_Hz, m.initial_Hz, m.fitted_Hz, m.error_percent,
                m.model_character.c_str(), to_string(m.pairing), m.mac);
}

// ---------------------------------------------------------------------------------------------
// The measured-modes file.

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_measured_modes_csv(in, "modes.csv");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(MeasuredModesCsv, ReadsFrequenciesWeightsCharactersAndShapes) {
  std::istringstream in(
      "# comment\n"
      "frequency_Hz, weight ,character,slider_z,slider_roll\n"
      "\n"
      "500,2,Torsion,0.1,1.0\n"
      "300,1,first bending,1.0,0.0\n"
      "2000,1,bending,,\n"
      "3000,0.5,\"flexure torsion\",0.01,2\n"
      "4500,1,,,\n");
  const MeasuredModes data = parse_measured_modes_csv(in, "modes.csv");
  ASSERT_EQ(data.modes.size(), 5u);
  EXPECT_EQ(data.shape_points, (std::vector<std::string>{"slider_z", "slider_roll"}));
  EXPECT_EQ(data.modes[0].line, 4);
  EXPECT_EQ(data.modes[0].weight, 2.0);
  EXPECT_EQ(to_string(*data.modes[0].character), "first torsion");
  EXPECT_EQ(to_string(*data.modes[1].character), "first bending");
  // "bending" without an ordinal follows the first bending below it in frequency.
  EXPECT_EQ(to_string(*data.modes[2].character), "second bending");
  EXPECT_TRUE(data.modes[2].shape.empty());
  EXPECT_EQ(data.modes[3].shape, (std::vector<double>{0.01, 2.0}));
  EXPECT_FALSE(data.modes[4].character.has_value());
  EXPECT_TRUE(data.has_shapes());
}

TEST(MeasuredModesCsv, ModeCharacters) {
  EXPECT_EQ(parse_mode_character("second flexure torsion")->ordinal, 2);
  EXPECT_EQ(parse_mode_character("2nd  Bending")->family, "bending");
  EXPECT_EQ(parse_mode_character("11th torsion")->ordinal, 11);
  EXPECT_EQ(parse_mode_character("flexure bending")->ordinal, 0);
  EXPECT_FALSE(parse_mode_character("sway"));
  EXPECT_FALSE(parse_mode_character("2th bending"));
  EXPECT_FALSE(parse_mode_character("first"));
}

// Ordinals above ten are written with their English suffix, so to_string reads back (the
// fuzzer's finding: "21st bending" was written "21th bending", which parse_mode_character
// rejects).
TEST(MeasuredModesCsv, ModeCharactersReadBack) {
  EXPECT_EQ(to_string(ModeCharacter{"bending", 21}), "21st bending");
  EXPECT_EQ(to_string(ModeCharacter{"torsion", 112}), "112th torsion");
  for (const int n : {1, 10, 11, 12, 13, 21, 22, 23, 24, 101, 111, 999999}) {
    const ModeCharacter character{"flexure torsion", n};
    EXPECT_EQ(parse_mode_character(to_string(character)), character) << to_string(character);
  }
}

TEST(MeasuredModesCsv, BadFilesNameTheLineAndColumn) {
  EXPECT_MESSAGE(error_of(""), "modes.csv: empty");
  EXPECT_MESSAGE(error_of("frequency_Hz\n"), "no modes: the header (line 1)");
  EXPECT_MESSAGE(error_of("weight\n1\n"), "the required column \"frequency_Hz\" is missing");
  EXPECT_MESSAGE(error_of("frequency_Hz,slider_zz\n300,1\n"),
                 "line 1 (header), field 2: unknown column \"slider_zz\"");
  EXPECT_MESSAGE(error_of("frequency_Hz,weight,weight\n300,1,1\n"),
                 "line 1, column \"weight\": appears twice in the header");
  EXPECT_MESSAGE(error_of("frequency_Hz\n300\nnan\n"),
                 "line 3, column \"frequency_Hz\": \"nan\" is not a finite number");
  EXPECT_MESSAGE(error_of("frequency_Hz\n300\nabc\n"),
                 "line 3, column \"frequency_Hz\": \"abc\" is not a number");
  EXPECT_MESSAGE(error_of("frequency_Hz\n-300\n"),
                 "line 2, column \"frequency_Hz\": -300 must be > 0");
  EXPECT_MESSAGE(error_of("frequency_Hz\n300\n500\n300\n"),
                 "line 4, column \"frequency_Hz\": 300 Hz duplicates line 2");
  EXPECT_MESSAGE(error_of("frequency_Hz,weight\n300,0\n"),
                 "line 2, column \"weight\": 0 must be > 0");
  EXPECT_MESSAGE(error_of("frequency_Hz,weight\n300,inf\n"),
                 "line 2, column \"weight\": \"inf\" is not a finite number");
  EXPECT_MESSAGE(error_of("frequency_Hz\n300,1\n"), "line 2: 2 fields, the header (line 1) has 1");
  EXPECT_MESSAGE(error_of("frequency_Hz,character\n300,sway\n"),
                 "line 2, column \"character\": \"sway\" is not a mode character");
  EXPECT_MESSAGE(error_of("frequency_Hz,character\n300,bending\n500,first bending\n"),
                 "line 3, column \"character\": \"first bending\" is the first bending, as "
                 "line 2");
  EXPECT_MESSAGE(error_of("frequency_Hz,slider_z,slider_roll\n300,1,\n"),
                 "line 2: 1 of 2 shape values given");
  EXPECT_MESSAGE(error_of("frequency_Hz,slider_z\n300,0\n"), "line 2: the shape values are all zero");
}

// ---------------------------------------------------------------------------------------------
// The objective and its gradient.

TEST(SuspensionFitObjective, GradientMatchesFiniteDifferences) {
  // Data from a perturbed model: two modes with characters, four with (slightly disturbed)
  // shapes, paired by MAC, one by frequency order; five parameters, regularized; evaluated
  // away from the start so that every term has a gradient.
  const std::vector<std::pair<std::string, double>> factors = {
      {"hinge_stiffness_Nm_per_rad", 1.3},
      {"hinge_torsion_stiffness_Nm_per_rad", 0.8},
      {"load_beam_bending_stiffness_Nm2", 1.2},
      {"flexure_bending_stiffness_Nm2", 0.75},
      {"gimbal_roll_stiffness_Nm_per_rad", 1.4}};
  const MeasuredModes shaped = synthetic_modes(perturbed(factors), 7, Labels::kShapes);
  const MeasuredModes characters = synthetic_modes(perturbed(factors), 7, Labels::kCharacters);
  MeasuredModes data = shaped;
  std::mt19937 random(20240607u);
  std::uniform_real_distribution<double> disturbance(-0.05, 0.05);
  for (std::size_t i = 0; i < data.modes.size(); ++i) {
    MeasuredMode& m = data.modes[i];
    m.weight = 1.0 + 0.25 * static_cast<double>(i);
    double scale = 0.0;
    for (const double v : m.shape) scale = std::max(scale, std::abs(v));
    for (double& v : m.shape) v += scale * disturbance(random);
    if (i < 2) {
      m.character = characters.modes[i].character;
      m.shape.clear();
    }
    if (i == 6) m.shape.clear();
  }
  const SuspensionFitObjective objective(suspension_params(default_config()), data, names_of(factors), 0.3);
  Eigen::VectorXd x = objective.start_point();
  x += Eigen::VectorXd::LinSpaced(x.size(), 0.05, -0.08);
  const FitEvaluation e = objective.evaluate(x);
  ASSERT_GT(e.frequency_misfit, 0.0);
  ASSERT_GT(e.shape_misfit, 0.0);
  ASSERT_GT(e.regularization, 0.0);
  EXPECT_EQ(e.pairs[0].pairing, ModePairing::kCharacter);
  EXPECT_EQ(e.pairs[2].pairing, ModePairing::kMac);
  EXPECT_EQ(e.pairs[6].pairing, ModePairing::kFrequencyOrder);

  // Central differences, step 1e-4 in ln p: truncation ~h^2 |J'''| ~ 1e-9 relative, round-off
  // ~1e-10 / 1e-4 of the eigen solve's relative frequency error: well below 1e-5.
  constexpr double kStep = 1e-4;
  constexpr double kTolerance = 1e-5;
  double worst = 0.0;
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd plus = x, minus = x;
    plus[k] += kStep;
    minus[k] -= kStep;
    const double fd = (objective.evaluate(plus).objective - objective.evaluate(minus).objective) /
                      (2.0 * kStep);
    const double error = std::abs(e.gradient[k] - fd) / e.gradient.lpNorm<Eigen::Infinity>();
    std::printf("  %-36s analytic %+.10e  FD %+.10e  relative error %.2e\n",
                objective.parameters()[k].c_str(), e.gradient[k], fd, error);
    worst = std::max(worst, error);
  }
  std::printf("gradient check: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, kTolerance);

  // The shape term alone (no frequency data differences) has the same exact gradient: a
  // one-mode check of the MAC chain rule through the eigenvector sensitivity.
  MeasuredModes one = data;
  one.modes.erase(one.modes.begin(), one.modes.begin() + 3);
  one.modes.resize(1);
  const SuspensionFitObjective mac_only(suspension_params(default_config()), one, names_of(factors), 0.0);
  const FitEvaluation m = mac_only.evaluate(x);
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd plus = x, minus = x;
    plus[k] += kStep;
    minus[k] -= kStep;
    const double fd_shape =
        (mac_only.evaluate(plus).shape_misfit - mac_only.evaluate(minus).shape_misfit) /
        (2.0 * kStep);
    const double fd_freq =
        (mac_only.evaluate(plus).frequency_misfit - mac_only.evaluate(minus).frequency_misfit) /
        (2.0 * kStep);
    EXPECT_NEAR(m.gradient[k], fd_shape + fd_freq, kTolerance * m.gradient.lpNorm<Eigen::Infinity>())
        << objective.parameters()[k];
  }
}

// ---------------------------------------------------------------------------------------------
// Recovery of known parameters.

TEST(SuspensionFit, RecoversPerturbedParametersFromTheirModes) {
  const std::vector<std::vector<std::pair<std::string, double>>> cases = {
      {{"hinge_stiffness_Nm_per_rad", 1.4},
       {"hinge_torsion_stiffness_Nm_per_rad", 0.6},
       {"flexure_torsion_stiffness_Nm2", 1.25}},
      {{"hinge_stiffness_Nm_per_rad", 0.7},
       {"hinge_torsion_stiffness_Nm_per_rad", 1.35},
       {"load_beam_bending_stiffness_Nm2", 1.2},
       {"flexure_torsion_stiffness_Nm2", 0.65}},
      {{"hinge_stiffness_Nm_per_rad", 1.25},
       {"hinge_torsion_stiffness_Nm_per_rad", 0.75},
       {"load_beam_bending_stiffness_Nm2", 0.62},
       {"flexure_bending_stiffness_Nm2", 1.4},
       {"gimbal_roll_stiffness_Nm_per_rad", 0.7}},
  };
  for (const auto& factors : cases) {
    const SuspensionParams truth = perturbed(factors);
    for (const Labels labels : {Labels::kCharacters, Labels::kShapes}) {
      SuspensionFitOptions options;
      options.parameters = names_of(factors);
      const SuspensionFitSummary fit =
          fit_suspension(suspension_params(default_config()), synthetic_modes(truth, 8, labels), options);
      const double error = worst_relative_error(fit, truth);
      print_fit(labels == Labels::kShapes ? "recovery (frequencies + shapes)"
                                          : "recovery (frequencies + characters)",
                fit);
      std::printf("  worst parameter error %.2e\n", error);
      EXPECT_TRUE(fit.converged) << fit.status;
      EXPECT_LT(error, kRecoveryTolerance);
      for (const FittedMode& m : fit.modes) {
        EXPECT_LT(std::abs(m.error_percent), 100.0 * kRecoveryTolerance);
        if (labels == Labels::kShapes) {
          EXPECT_GT(m.mac, 1.0 - kRecoveryTolerance);
        }
      }
    }
  }
}

// First torsion below first bending in the truth, above it at the start: the two modes change
// order during the fit. Pairing by character or by MAC follows them; pairing by frequency
// order would pair the measured torsion with the start's first bending.
TEST(SuspensionFit, FollowsModesThatChangeOrder) {
  const std::vector<std::pair<std::string, double>> factors = {
      {"hinge_stiffness_Nm_per_rad", 1.3},
      {"hinge_torsion_stiffness_Nm_per_rad", 0.25},
      {"load_beam_bending_stiffness_Nm2", 1.1}};
  const SuspensionParams truth = perturbed(factors);
  {
    const MeasuredModes truth_modes = synthetic_modes(truth, 4, Labels::kCharacters);
    ASSERT_EQ(to_string(*truth_modes.modes[0].character), "first torsion");
    ASSERT_EQ(to_string(*truth_modes.modes[1].character), "first bending");
  }
  for (const Labels labels : {Labels::kCharacters, Labels::kShapes}) {
    SuspensionFitOptions options;
    options.parameters = names_of(factors);
    const MeasuredModes data = synthetic_modes(truth, 4, labels);
    const SuspensionFitObjective start(suspension_params(default_config()), data, options.parameters, 0.0);
    const FitEvaluation at_start = start.evaluate(start.start_point());
    EXPECT_EQ(at_start.pairs[0].model_mode, 1);  // measured lowest = the start's torsion
    EXPECT_EQ(at_start.pairs[1].model_mode, 0);
    const SuspensionFitSummary fit = fit_suspension(suspension_params(default_config()), data, options);
    print_fit("mode crossing", fit);
    EXPECT_TRUE(fit.converged) << fit.status;
    EXPECT_LT(worst_relative_error(fit, truth), kRecoveryTolerance);
    EXPECT_EQ(fit.modes[0].model_mode, 1);
    EXPECT_EQ(fit.modes[0].model_character, "first torsion");
    EXPECT_EQ(fit.modes[1].model_character, "first bending");
  }
}

// ---------------------------------------------------------------------------------------------
// Noisy data.

TEST(SuspensionFit, NoisyFrequenciesFitWithinTheNoiseFromAnyStart) {
  // The bending, torsion and flexure torsion modes among the first ten of a perturbed model
  // (eight; the two flexure bending modes share their strain energy three ways, so their
  // character words are not reliable far from the truth), with 1 % normal noise (fixed seed);
  // four parameters; fixed bounds a factor 3 about the default, starts across them.
  constexpr double kNoise = 0.01;
  const std::vector<std::pair<std::string, double>> factors = {
      {"hinge_stiffness_Nm_per_rad", 1.2},
      {"hinge_torsion_stiffness_Nm_per_rad", 0.8},
      {"load_beam_bending_stiffness_Nm2", 1.15},
      {"flexure_torsion_stiffness_Nm2", 0.85}};
  const SuspensionParams truth = perturbed(factors);
  MeasuredModes data = synthetic_modes(truth, 10, Labels::kCharacters);
  data.modes.erase(std::remove_if(data.modes.begin(), data.modes.end(),
                                  [](const MeasuredMode& m) {
                                    return m.character->family == "flexure bending";
                                  }),
                   data.modes.end());
  ASSERT_EQ(data.modes.size(), 8u);
  std::mt19937 random(7u);
  std::normal_distribution<double> noise(0.0, kNoise);
  for (MeasuredMode& m : data.modes) m.frequency_Hz *= 1.0 + noise(random);

  SuspensionFitOptions options;
  options.parameters = names_of(factors);
  const SuspensionParams reference = suspension_params(default_config());
  for (const std::string& name : options.parameters)
    options.bounds[name] = {reference.get(name) / 3.0, reference.get(name) * 3.0};
  const std::vector<double> start_factors = {1.0, 0.4, 2.5, 0.6};
  std::vector<SuspensionFitSummary> fits;
  for (std::size_t s = 0; s < start_factors.size(); ++s) {
    SuspensionParams start = reference;
    for (std::size_t k = 0; k < options.parameters.size(); ++k) {
      // Alternate the direction per parameter so the starts spread over the box.
      const double f = k % 2 == 0 ? start_factors[s] : 1.0 / start_factors[s];
      start.set(options.parameters[k], reference.get(options.parameters[k]) * f);
    }
    fits.push_back(fit_suspension(start, data, options));
    print_fit("noisy data", fits.back());
    EXPECT_TRUE(fits.back().converged) << fits.back().status;
  }
  double rms = 0.0, worst = 0.0;
  for (const FittedMode& m : fits[0].modes) {
    rms += m.error_percent * m.error_percent;
    worst = std::max(worst, std::abs(m.error_percent));
  }
  rms = std::sqrt(rms / static_cast<double>(fits[0].modes.size()));
  double spread = 0.0;
  for (const SuspensionFitSummary& fit : fits)
    for (std::size_t k = 0; k < fit.parameters.size(); ++k)
      spread = std::max(spread,
                        std::abs(fit.parameters[k].fitted / fits[0].parameters[k].fitted - 1.0));
  std::printf("noise %.0f %%: fitted frequency error rms %.3f %%, worst %.3f %%; parameter "
              "spread over %zu starts %.2e; parameter error vs truth %.2e\n",
              100.0 * kNoise, rms, worst, fits.size(), spread, worst_relative_error(fits[0], truth));
  // Least squares leaves residuals of about the noise: rms <= sigma (n - p of n degrees of
  // freedom), none beyond 3 sigma.
  EXPECT_LT(rms, 100.0 * kNoise);
  EXPECT_LT(worst, 300.0 * kNoise);
  // One minimum whatever the start, to the optimizer's tolerance.
  EXPECT_LT(spread, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Which parameters.

TEST(SuspensionFit, ChoosesTheParametersTheDataDetermine) {
  const MeasuredModes reference = synthetic_modes(suspension_params(default_config()), 4, Labels::kCharacters);
  const ParameterSelection selection =
      select_determinable_parameters(suspension_params(default_config()), reference, SuspensionFitOptions{}.rank_tolerance);
  EXPECT_EQ(selection.rank, 4);
  EXPECT_EQ(selection.kept,
            (std::vector<std::string>{"hinge_stiffness_Nm_per_rad",
                                      "hinge_torsion_stiffness_Nm_per_rad",
                                      "load_beam_bending_stiffness_Nm2",
                                      "flexure_torsion_stiffness_Nm2"}));
  ASSERT_EQ(selection.dropped.size(), 5u);
  for (const DroppedParameter& d : selection.dropped) {
    std::printf("  dropped %s: %s\n", d.name.c_str(), d.reason.c_str());
    EXPECT_FALSE(d.reason.empty());
  }
  // The dimple spring is far stiffer than anything the four modes feel.
  const auto dimple = std::find_if(selection.dropped.begin(), selection.dropped.end(),
                                   [](const DroppedParameter& d) {
                                     return d.name == "dimple_stiffness_N_per_m";
                                   });
  ASSERT_NE(dimple, selection.dropped.end());
  EXPECT_MESSAGE(dimple->reason, "the data barely sense it");

  // Eight modes determine more; the dimple still not.
  const ParameterSelection eight = select_determinable_parameters(
      suspension_params(default_config()), synthetic_modes(suspension_params(default_config()), 8, Labels::kCharacters), 1e-3);
  EXPECT_GT(eight.rank, 4);
  EXPECT_EQ(std::count(eight.kept.begin(), eight.kept.end(), "dimple_stiffness_N_per_m"), 0);
}

TEST(SuspensionFit, MoreParametersThanDataNeedRegularization) {
  const MeasuredModes reference = synthetic_modes(suspension_params(default_config()), 4, Labels::kCharacters);
  SuspensionFitOptions options;
  options.parameters = {"hinge_stiffness_Nm_per_rad", "hinge_torsion_stiffness_Nm_per_rad",
                        "load_beam_bending_stiffness_Nm2", "flexure_torsion_stiffness_Nm2",
                        "gimbal_roll_stiffness_Nm_per_rad"};
  try {
    fit_suspension(suspension_params(default_config()), reference, options);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_MESSAGE(error.what(), "5 parameters to fit but synthetic gives only 4 measured frequencies");
  }
  options.regularization = 1e-4;
  const SuspensionFitSummary fit = fit_suspension(suspension_params(default_config()), reference, options);
  EXPECT_TRUE(fit.converged) << fit.status;
  // The data are the start's own modes: the regularized fit stays at the start.
  for (const FittedParameter& p : fit.parameters) EXPECT_NEAR(p.fitted / p.initial, 1.0, 1e-6);

  options.parameters = {"no_such_stiffness"};
  EXPECT_THROW(fit_suspension(suspension_params(default_config()), reference, options), std::invalid_argument);
  options.parameters = {"hinge_stiffness_Nm_per_rad"};
  options.bounds["hinge_stiffness_Nm_per_rad"] = {2e-3, 3e-3};
  EXPECT_THROW(fit_suspension(suspension_params(default_config()), reference, options), std::invalid_argument);
}

TEST(SuspensionFit, ReportsActiveBounds) {
  // A target 300 Hz -> 600 Hz needs the hinge ~4x stiffer; bounds allow 1.5x.
  MeasuredModes data = synthetic_modes(suspension_params(default_config()), 1, Labels::kCharacters);
  data.modes[0].frequency_Hz = 600.0;
  SuspensionFitOptions options;
  options.parameters = {"hinge_stiffness_Nm_per_rad"};
  options.bound_factor = 1.5;
  const SuspensionFitSummary fit = fit_suspension(suspension_params(default_config()), data, options);
  ASSERT_EQ(fit.parameters.size(), 1u);
  EXPECT_EQ(fit.parameters[0].at_bound, BoundState::kUpper);
  EXPECT_NEAR(fit.parameters[0].fitted / (1.5 * fit.parameters[0].initial), 1.0, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// The default suspension is the fit of the shipped reference modes (DESIGN.md 2.3), rounded
// to 3 significant digits.

double round_to_3_digits(double value) {
  const double scale = std::pow(10.0, std::floor(std::log10(std::abs(value))) - 2.0);
  return std::round(value / scale) * scale;
}

TEST(SuspensionFit, DefaultsAreTheFitOfTheShippedReferenceModes) {
  const MeasuredModes data =
      read_measured_modes_csv(std::string(OPSHOCK_EXAMPLES_DIR) + "/suspension_modes_1inch.csv");
  ASSERT_EQ(data.modes.size(), 4u);
  const SuspensionParams defaults = suspension_params(default_config());
  const SuspensionFitSummary fit = fit_suspension(defaults, data, SuspensionFitOptions{});
  print_fit("the shipped 1-inch reference modes", fit);
  EXPECT_TRUE(fit.converged) << fit.status;
  EXPECT_TRUE(fit.parameters_selected);
  for (const FittedMode& m : fit.modes) EXPECT_LT(std::abs(m.error_percent), 1e-5);
  ASSERT_EQ(fit.parameters.size(), 4u);
  for (const FittedParameter& p : fit.parameters) {
    std::printf("  %-36s fitted %.6e, rounded %.3g, default %.3g\n", p.name.c_str(), p.fitted,
                round_to_3_digits(p.fitted), defaults.get(p.name));
    EXPECT_NEAR(round_to_3_digits(p.fitted) / defaults.get(p.name), 1.0, 1e-12) << p.name;
  }
}

}  // namespace
}  // namespace opshock
