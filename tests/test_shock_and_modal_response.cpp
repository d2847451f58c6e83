// Shock pulses (shapes, integrals, sign, breakpoints, tabulated CSV), the exact modal response
// of single-DOF oscillators against closed forms (half-sine undamped and damped, rectangular,
// rigid, free vibration), the shock response spectrum's impulsive limit, and the amplitude
// spectrum (bins, amplitudes, windows, padding, Parseval).

#include "core/amplitude_spectrum.hpp"
#include "core/config.hpp"
#include "models/shock_pulse.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/modal_response.hpp"
#include "support/expect_contains.hpp"
#include "support/sdof_half_sine.hpp"
#include "support/temp_folder_test.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace opshock {
namespace {

namespace fs = std::filesystem;
using test_support::SdofPulse;
using test_support::SdofState;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = kStandardGravity_m_per_s2;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Pulse values are a handful of flops from their formulas: round-off only.
constexpr double kFormulaRel = 16 * kEps;
// 5-point Gauss-Legendre on 64 panels per smooth piece: exact for the linear shapes, error of
// the sinusoids ~ (pi/64)^10 / 10!: round-off only.
constexpr double kQuadratureRel = 1e-13;
// Closed-form SDOF comparisons, relative to the peak of each history. Curved pulses: the only
// error is the linear interpolant's, ~ (pi h / T)^2 / 12 = 4.8e-11 for h = T / 2^17, plus the
// round-off of ~2e5 steps; piecewise-linear pulses: round-off only.
constexpr int kFineCurvedSteps = 1 << 17;
constexpr double kCurvedClosedFormRel = 1e-10;
constexpr double kPiecewiseLinearRel = 1e-12;

constexpr ShockShape kAnalyticShapes[] = {ShockShape::kHalfSine, ShockShape::kHaversine,
                                          ShockShape::kSquare, ShockShape::kTriangle};

// integral of a(t) dt = A g T * factor.
double integral_factor(ShockShape shape) {
  switch (shape) {
    case ShockShape::kHalfSine:
      return 2.0 / kPi;
    case ShockShape::kHaversine:
      return 0.5;
    case ShockShape::kSquare:
      return 1.0;
    case ShockShape::kTriangle:
      return 0.5;
    default:
      return 0.0;
  }
}

// integral of a over [start, end], piecewise between the breakpoints (5-point Gauss-Legendre).
double integrate_pulse(const ShockPulse& pulse) {
  static constexpr double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                  0.9061798459386640};
  static constexpr double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                  0.4786286704993665, 0.2369268850561891};
  constexpr int kPanels = 64;
  const std::vector<double> b = pulse.breakpoints_s();
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    const double h = (b[i + 1] - b[i]) / kPanels;
    for (int p = 0; p < kPanels; ++p) {
      const double mid = b[i] + (p + 0.5) * h;
      for (int q = 0; q < 5; ++q)
        sum += 0.5 * h * w[q] * pulse.acceleration_m_per_s2(mid + 0.5 * h * x[q]);
    }
  }
  return sum;
}

// ---------------------------------------------------------------------------------------
// Pulse shapes.

TEST(ShockPulseShapes, PeakHalfValueAndZeroOutside) {
  const double A = 200.0, T = 0.5e-3, peak = A * kG;
  for (const ShockShape shape : kAnalyticShapes) {
    SCOPED_TRACE(to_string(shape));
    const ShockPulse pulse(shape, A, T);
    EXPECT_EQ(pulse.shape(), shape);
    EXPECT_EQ(pulse.end_s(), T);
    EXPECT_EQ(pulse.start_s(), 0.0);
    EXPECT_NEAR(pulse.acceleration_m_per_s2(0.5 * T), peak, kFormulaRel * peak);
    for (double t : {-1e-9, -T, T * (1 + 1e-12), 1.5 * T, 10.0})
      EXPECT_EQ(pulse.acceleration_m_per_s2(t), 0.0) << "t = " << t;
    // The largest value over a fine sweep is the peak: A g, never more.
    double largest = 0.0;
    for (int k = 0; k <= 1000; ++k)
      largest = std::max(largest, pulse.acceleration_m_per_s2(T * k / 1000.0));
    EXPECT_NEAR(largest, peak, kFormulaRel * peak);
  }
  // Half values where each formula gives exactly A g / 2.
  EXPECT_NEAR(ShockPulse(ShockShape::kHalfSine, A, T).acceleration_m_per_s2(T / 6), peak / 2,
              kFormulaRel * peak);
  EXPECT_NEAR(ShockPulse(ShockShape::kHaversine, A, T).acceleration_m_per_s2(T / 4), peak / 2,
              kFormulaRel * peak);
  EXPECT_NEAR(ShockPulse(ShockShape::kTriangle, A, T).acceleration_m_per_s2(T / 4), peak / 2,
              kFormulaRel * peak);
  EXPECT_NEAR(ShockPulse(ShockShape::kTriangle, A, T).acceleration_m_per_s2(0.75 * T), peak / 2,
              kFormulaRel * peak);
  // Haversine = A g (1 - cos(2 pi t / T)) / 2.
  const ShockPulse haversine(ShockShape::kHaversine, A, T);
  for (double s : {0.1, 0.37, 0.8})
    EXPECT_NEAR(haversine.acceleration_m_per_s2(s * T), peak * (1 - std::cos(2 * kPi * s)) / 2,
                kFormulaRel * peak);
  // Square: A g on the closed interval [0, T]; its one-sided limits carry the jumps.
  const ShockPulse square(ShockShape::kSquare, A, T);
  EXPECT_EQ(square.acceleration_m_per_s2(0.0), peak);
  EXPECT_EQ(square.acceleration_m_per_s2(T), peak);
  EXPECT_EQ(square.acceleration_m_per_s2(0.0, OneSided::kLeft), 0.0);
  EXPECT_EQ(square.acceleration_m_per_s2(0.0, OneSided::kRight), peak);
  EXPECT_EQ(square.acceleration_m_per_s2(T, OneSided::kLeft), peak);
  EXPECT_EQ(square.acceleration_m_per_s2(T, OneSided::kRight), 0.0);
  EXPECT_EQ(square.acceleration_m_per_s2(0.3 * T, OneSided::kLeft), peak);
}

TEST(ShockPulseShapes, IntegralIsAgTTimesTheShapeFactor) {
  const double A = -350.0, T = 0.8e-3;
  for (const ShockShape shape : kAnalyticShapes) {
    SCOPED_TRACE(to_string(shape));
    const ShockPulse pulse(shape, A, T);
    const double expected = A * kG * T * integral_factor(shape);
    EXPECT_NEAR(integrate_pulse(pulse), expected, kQuadratureRel * std::abs(expected));
    EXPECT_NEAR(pulse.velocity_change_m_per_s(), expected, kFormulaRel * std::abs(expected));
  }
}

TEST(ShockPulseShapes, SignConventionPositivePullsAwayFromTheDisk) {
  // DESIGN.md 1: body force +m a(t) z-hat, z from the disk toward the slider. A positive
  // amplitude gives a >= 0 everywhere (and > 0 inside), a negative one the mirror image.
  const double T = 0.5e-3;
  for (const ShockShape shape : kAnalyticShapes) {
    SCOPED_TRACE(to_string(shape));
    const ShockPulse up(shape, 150.0, T), down(shape, -150.0, T);
    for (int k = 1; k < 100; ++k) {
      const double t = T * k / 100.0;
      EXPECT_GT(up.acceleration_m_per_s2(t), 0.0);
      EXPECT_EQ(down.acceleration_m_per_s2(t), -up.acceleration_m_per_s2(t));
    }
    EXPECT_GT(up.velocity_change_m_per_s(), 0.0);
  }
}

TEST(ShockPulseShapes, BreakpointsAreStartEndAndKinks) {
  const double T = 0.5e-3;
  EXPECT_EQ(ShockPulse(ShockShape::kHalfSine, 1, T).breakpoints_s(), (std::vector<double>{0, T}));
  EXPECT_EQ(ShockPulse(ShockShape::kHaversine, 1, T).breakpoints_s(), (std::vector<double>{0, T}));
  EXPECT_EQ(ShockPulse(ShockShape::kSquare, 1, T).breakpoints_s(), (std::vector<double>{0, T}));
  EXPECT_EQ(ShockPulse(ShockShape::kTriangle, 1, T).breakpoints_s(),
            (std::vector<double>{0, T / 2, T}));
  EXPECT_FALSE(ShockPulse(ShockShape::kHalfSine, 1, T).is_piecewise_linear());
  EXPECT_FALSE(ShockPulse(ShockShape::kHaversine, 1, T).is_piecewise_linear());
  EXPECT_TRUE(ShockPulse(ShockShape::kSquare, 1, T).is_piecewise_linear());
  EXPECT_TRUE(ShockPulse(ShockShape::kTriangle, 1, T).is_piecewise_linear());
}

// A time stepper steps onto the table's ends and its real kinks, not onto every row of a
// densely sampled smooth pulse; the exact breakpoints stay every row.
TEST(ShockPulseShapes, StepBoundariesOfATableAreItsEndsAndRealKinks) {
  const double T = 0.5e-3;
  const auto table = [&](int rows, auto shape) {
    std::vector<double> t, a;
    for (int i = 0; i < rows; ++i) {
      t.push_back(T * i / (rows - 1));
      a.push_back(shape(t.back() / T));
    }
    return ShockPulse::tabulated(t, a);
  };
  const auto half_sine = [](double u) { return 200.0 * std::sin(kPi * u); };
  const auto triangle = [](double u) { return 200.0 * (1.0 - std::abs(2.0 * u - 1.0)); };
  const ShockPulse dense = table(200000, half_sine);
  EXPECT_EQ(dense.breakpoints_s().size(), 200000u);
  EXPECT_EQ(dense.step_boundaries_s(), (std::vector<double>{0.0, T}));
  // A triangle sampled densely (odd row count: the peak is a row) keeps its peak.
  const ShockPulse peaked = table(100001, triangle);
  EXPECT_EQ(peaked.step_boundaries_s(), (std::vector<double>{0.0, T / 2, T}));
  // A coarse table's rows are real kinks (the slope changes by about 0.4 to 1.1 times
  // peak / duration at each): all kept.
  const ShockPulse coarse = table(10, half_sine);
  EXPECT_EQ(coarse.step_boundaries_s(), coarse.breakpoints_s());
  // The analytic shapes: their breakpoints.
  EXPECT_EQ(ShockPulse(ShockShape::kTriangle, 1, T).step_boundaries_s(),
            (std::vector<double>{0, T / 2, T}));
}

TEST(ShockPulseShapes, DescribeAndBadArguments) {
  EXPECT_EQ(ShockPulse(ShockShape::kHalfSine, 200, 0.5e-3).describe(),
            "half_sine pulse, 200 G, 0.5 ms");
  EXPECT_THROW(ShockPulse(ShockShape::kTabulated, 200, 0.5e-3), std::invalid_argument);
  EXPECT_THROW(ShockPulse(ShockShape::kSquare, 200, 0.0), std::invalid_argument);
  EXPECT_THROW(ShockPulse(ShockShape::kSquare, 200, -1e-3), std::invalid_argument);
  EXPECT_THROW(ShockPulse(ShockShape::kSquare, std::nan(""), 1e-3), std::invalid_argument);
  try {
    ShockPulse(ShockShape::kHalfSine, 1, -2e-3);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(std::string(e.what()), "width_s = -0.002");
  }
}

// ---------------------------------------------------------------------------------------
// Tabulated pulses.

class TabulatedPulse : public test_support::TempFolderTest {
 protected:
  TabulatedPulse() : TempFolderTest("opshock_test_shock_") {}
  // The message of from_csv on a file with `text`; fails the test when it loads.
  std::string rejection(const std::string& text) {
    const fs::path path = write("bad.csv", text);
    try {
      ShockPulse::from_csv(path);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_CONTAINS(message, path.string());
      return message;
    }
    ADD_FAILURE() << "expected a rejection of:\n" << text;
    return {};
  }
};

TEST_F(TabulatedPulse, ReadsAGoodFileAndInterpolatesLinearly) {
  // Blanks around fields, CRLF line ends and a blank line are accepted.
  const fs::path path = write("pulse.csv",
                              "time_s,acceleration_G\r\n"
                              "0.0001, 0\r\n"
                              "2e-4,100\r\n"
                              "\r\n"
                              "4e-4 , -50\r\n"
                              "5e-4,+0\r\n");
  const ShockPulse pulse = ShockPulse::from_csv(path);
  EXPECT_EQ(pulse.shape(), ShockShape::kTabulated);
  EXPECT_TRUE(pulse.is_piecewise_linear());
  EXPECT_EQ(pulse.start_s(), 1e-4);
  EXPECT_EQ(pulse.end_s(), 5e-4);
  EXPECT_EQ(pulse.amplitude_G(), 100.0);
  EXPECT_EQ(pulse.breakpoints_s(), (std::vector<double>{1e-4, 2e-4, 4e-4, 5e-4}));
  const double tol = kFormulaRel * 100 * kG;
  EXPECT_NEAR(pulse.acceleration_m_per_s2(1.5e-4), 50 * kG, tol);
  EXPECT_NEAR(pulse.acceleration_m_per_s2(2e-4), 100 * kG, tol);
  EXPECT_NEAR(pulse.acceleration_m_per_s2(3e-4), 25 * kG, tol);
  EXPECT_NEAR(pulse.acceleration_m_per_s2(4.5e-4), -25 * kG, tol);
  for (double t : {0.0, 0.5e-4, 0.99999e-4, 5.00001e-4, 1e-3})
    EXPECT_EQ(pulse.acceleration_m_per_s2(t), 0.0) << "t = " << t;
  // (0 + 100)/2 1e-4 + (100 - 50)/2 2e-4 + (-50 + 0)/2 1e-4 = 7.5e-3 G s.
  EXPECT_NEAR(pulse.velocity_change_m_per_s(), 7.5e-3 * kG, kFormulaRel * 7.5e-3 * kG);
  EXPECT_NEAR(integrate_pulse(pulse), 7.5e-3 * kG, kQuadratureRel * 7.5e-3 * kG);
  EXPECT_CONTAINS(pulse.describe(), "tabulated pulse from " + path.string() + ", 4 points");
}

TEST_F(TabulatedPulse, JumpsAtTheEndsAreOneSided) {
  const ShockPulse pulse = ShockPulse::from_csv(write("p.csv", "t,a\n0,10\n1e-4,-10\n"));
  EXPECT_EQ(pulse.acceleration_m_per_s2(0.0), 10 * kG);
  EXPECT_EQ(pulse.acceleration_m_per_s2(0.0, OneSided::kLeft), 0.0);
  EXPECT_EQ(pulse.acceleration_m_per_s2(0.0, OneSided::kRight), 10 * kG);
  EXPECT_EQ(pulse.acceleration_m_per_s2(1e-4, OneSided::kLeft), -10 * kG);
  EXPECT_EQ(pulse.acceleration_m_per_s2(1e-4, OneSided::kRight), 0.0);
  EXPECT_EQ(pulse.amplitude_G(), 10.0);  // the first of equal magnitudes
}

TEST_F(TabulatedPulse, RejectsEachClassOfBadFile) {
  const std::string header = "time_s,acceleration_G\n";
  {
    const std::string m = rejection(header + "0,0\n1e-4\n2e-4,1\n");
    EXPECT_CONTAINS(m, "row 3, column 2 (acceleration_G)");
    EXPECT_CONTAINS(m, "missing");
  }
  {
    const std::string m = rejection(header + "0,0\n1e-4,1,7\n");
    EXPECT_CONTAINS(m, "row 3, column 3");
    EXPECT_CONTAINS(m, "extra column");
  }
  {
    const std::string m = rejection(header + "0,0\n1e-4,nan\n2e-4,0\n");
    EXPECT_CONTAINS(m, "row 3, column 2 (acceleration_G)");
    EXPECT_CONTAINS(m, "not a finite number");
  }
  {
    const std::string m = rejection(header + "0,0\nNaN,1\n");
    EXPECT_CONTAINS(m, "row 3, column 1 (time_s)");
    EXPECT_CONTAINS(m, "not a finite number");
  }
  {
    const std::string m = rejection(header + "0,0\n1e-4,1\n1e-4,2\n");
    EXPECT_CONTAINS(m, "row 4, column 1 (time_s)");
    EXPECT_CONTAINS(m, "increase strictly");
  }
  {
    const std::string m = rejection(header + "0,0\n2e-4,1\n1e-4,2\n");
    EXPECT_CONTAINS(m, "row 4, column 1 (time_s)");
    EXPECT_CONTAINS(m, "increase strictly");
  }
  EXPECT_CONTAINS(rejection(header + "0,1\n"), "1 data row(s); a tabulated pulse needs at least 2");
  EXPECT_CONTAINS(rejection(header), "0 data row(s)");
  {
    const std::string m = rejection(header + "-1e-5,0\n1e-4,1\n");
    EXPECT_CONTAINS(m, "row 2, column 1 (time_s)");
    EXPECT_CONTAINS(m, "negative");
  }
  {
    const std::string m = rejection(header + "0,0\n1e-4,abc\n");
    EXPECT_CONTAINS(m, "row 3, column 2 (acceleration_G): \"abc\" is not a number");
  }
  EXPECT_CONTAINS(rejection(header + "0,0\n1e-4,\n"), "row 3, column 2 (acceleration_G): empty");
  EXPECT_CONTAINS(rejection(header + "0,0\n1e-4,5 G\n"), "\"5 G\" is not a number");
  // One sign only: "+-100" was read as -100 (the leading '+' skipped, from_chars took "-100").
  EXPECT_CONTAINS(rejection(header + "0,0\n1e-4,+-100\n"), "\"+-100\" is not a number");
  {
    const std::string m = rejection("0,0\n1e-4,1\n");  // no header
    EXPECT_CONTAINS(m, "row 1, column 1");
    EXPECT_CONTAINS(m, "header");
  }
  EXPECT_CONTAINS(rejection("time_s\n0\n1\n"), "row 1 (header): 1 column(s)");
  EXPECT_CONTAINS(rejection(""), "no header");
  try {
    ShockPulse::from_csv(dir_ / "missing.csv");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(std::string(e.what()), "missing.csv");
  }
}

TEST(TabulatedPulseInMemory, ValidatesLikeTheFile) {
  EXPECT_THROW(ShockPulse::tabulated({0, 1e-4}, {0}), std::invalid_argument);
  EXPECT_THROW(ShockPulse::tabulated({0}, {0}), std::invalid_argument);
  try {
    ShockPulse::tabulated({0, 1e-4, 0.5e-4}, {0, 1, 2}, "memory");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(std::string(e.what()), "shock table \"memory\": row 3, column 1 (time_s)");
  }
}

TEST_F(TabulatedPulse, ShockPulseOfTheConfiguration) {
  Config config = default_config();
  config.shock.amplitude_G = -400.0;
  const ShockPulse half_sine = shock_pulse(config);
  EXPECT_EQ(half_sine.shape(), ShockShape::kHalfSine);
  EXPECT_EQ(half_sine.amplitude_G(), -400.0);
  EXPECT_EQ(half_sine.width_s(), config.shock.width_s);
  config.shock.shape = ShockShape::kTabulated;
  config.shock.table_file =
      write("pulse.csv", "time_s,acceleration_G\n0,0\n1e-4,30\n3e-4,0\n").string();
  const ShockPulse table = shock_pulse(config);
  EXPECT_EQ(table.shape(), ShockShape::kTabulated);
  EXPECT_EQ(table.end_s(), 3e-4);
  EXPECT_NEAR(table.acceleration_m_per_s2(2e-4), 15 * kG, kFormulaRel * 30 * kG);
}

// ---------------------------------------------------------------------------------------
// The exact step.

// The largest entry-wise relative difference of two steps, in time scaled by omega (so that
// every entry is a number: transition D^-1 T D, loads scaled by omega^2 and omega). An entry
// below 1e-12 of the largest of its group is compared against that instead (e.g. the decayed
// velocity entries of a strongly damped long step).
double step_mismatch(const OscillatorStep& x, const OscillatorStep& y, double omega) {
  auto nondimensional = [omega](const OscillatorStep& s) {
    return std::vector<std::vector<double>>{
        {s.transition(0, 0), s.transition(0, 1) * omega, s.transition(1, 0) / omega,
         s.transition(1, 1)},
        {s.constant_load(0) * omega * omega, s.constant_load(1) * omega},
        {s.ramp_load(0) * omega * omega, s.ramp_load(1) * omega}};
  };
  const auto a = nondimensional(x), b = nondimensional(y);
  double worst = 0.0;
  for (std::size_t g = 0; g < a.size(); ++g) {
    double largest = 0.0;
    for (double v : b[g]) largest = std::max(largest, std::abs(v));
    for (std::size_t i = 0; i < a[g].size(); ++i)
      worst = std::max(worst,
                       std::abs(a[g][i] - b[g][i]) / std::max(std::abs(b[g][i]), 1e-12 * largest));
  }
  return worst;
}

TEST(ExactOscillatorStep, TwoHalfStepsComposeToOneStepInBothRegimes) {
  // T(h) = T(h/2)^2; constant: c(h) = T c + c; ramp over [0, h] (f from 0 to 1, 1/2 at h/2):
  // r(h) = (T r + c + r) / 2, all at h/2. theta = 1.9 and 1.5 compose two series steps
  // into a closed-form one, checking the regimes against each other.
  const double omega = 2 * kPi * 1000.0;
  for (double zeta : {0.0, 0.05, 0.7}) {
    for (double theta : {1e-7, 1e-3, 0.3, 0.999, 1.5, 1.9, 2.2, 7.0, 60.0}) {
      SCOPED_TRACE("zeta " + std::to_string(zeta) + " theta " + std::to_string(theta));
      const double h = theta / omega;
      const OscillatorStep half = exact_oscillator_step(omega, zeta, h / 2);
      OscillatorStep composed;
      composed.transition = half.transition * half.transition;
      composed.constant_load = half.transition * half.constant_load + half.constant_load;
      composed.ramp_load =
          0.5 * (half.transition * half.ramp_load + half.constant_load + half.ramp_load);
      const OscillatorStep full = exact_oscillator_step(omega, zeta, h);
      // Round-off of the compositions and of the closed form's cancellation (factor ~6 at 1).
      EXPECT_LT(step_mismatch(composed, full, omega), 1e-13);
    }
  }
}

TEST(ExactOscillatorStep, RigidBodyModeAndItsLimit) {
  const double h = 2e-5;
  const OscillatorStep rigid = exact_oscillator_step(0.0, 0.1, h);
  EXPECT_EQ(rigid.transition(0, 1), h);
  EXPECT_EQ(rigid.constant_load(0), h * h / 2);
  EXPECT_EQ(rigid.ramp_load(0), h * h / 6);
  // A very slow mode (theta = 2e-10) tends to it.
  const OscillatorStep slow = exact_oscillator_step(1e-5, 0.1, h);
  constexpr double kLimitRel = 1e-9;  // O(zeta theta)
  EXPECT_NEAR(slow.transition(0, 0), 1.0, kLimitRel);
  EXPECT_NEAR(slow.transition(0, 1), h, kLimitRel * h);
  EXPECT_NEAR(slow.transition(1, 1), 1.0, kLimitRel);
  EXPECT_NEAR(slow.constant_load(0), h * h / 2, kLimitRel * h * h);
  EXPECT_NEAR(slow.constant_load(1), h, kLimitRel * h);
  EXPECT_NEAR(slow.ramp_load(0), h * h / 6, kLimitRel * h * h);
  EXPECT_NEAR(slow.ramp_load(1), h / 2, kLimitRel * h);
}

// ---------------------------------------------------------------------------------------
// Single-DOF oscillator against closed forms.

struct Mismatch {
  double q, v, a;  // max error / max |reference| of each history
};

// The solver's response of one mode against the closed form `reference(t)`. The acceleration
// q'' = F p(t) - (2 zeta omega q' + omega^2 q) of a stiff mode is a small difference of two
// terms of the load's size, so its error is measured against max(|q''|, load_peak).
template <class Reference>
Mismatch compare(const ModalResponse& r, Reference reference, double load_peak = 0.0) {
  double eq = 0, ev = 0, ea = 0, mq = 0, mv = 0, ma = 0;
  for (Eigen::Index n = 0; n < r.time_s.size(); ++n) {
    const SdofState x = reference(r.time_s(n));
    eq = std::max(eq, std::abs(r.displacement(n, 0) - x.q));
    ev = std::max(ev, std::abs(r.velocity(n, 0) - x.v));
    ea = std::max(ea, std::abs(r.acceleration(n, 0) - x.a));
    mq = std::max(mq, std::abs(x.q));
    mv = std::max(mv, std::abs(x.v));
    ma = std::max(ma, std::abs(x.a));
  }
  return {eq / mq, ev / mv, ea / std::max(ma, load_peak)};
}

struct SdofCase {
  const char* name;
  double omega_rad_per_s;
  double zeta;
};

TEST(SdofHalfSine, MatchesTheClosedFormUndampedAndDamped) {
  const double A = 200.0, T = 0.5e-3, gamma = 1.3, F = gamma * A * kG;
  const double nu = kPi / T;
  const ShockPulse pulse(ShockShape::kHalfSine, A, T);
  ModalResponseOptions options;
  options.output_step_s = T / 40;
  options.duration_s = 4 * T;
  options.curved_pulse_steps = kFineCurvedSteps;
  const SdofCase cases[] = {
      {"300 Hz undamped", 2 * kPi * 300, 0.0},
      {"3 kHz undamped", 2 * kPi * 3000, 0.0},
      {"300 Hz, zeta 0.02", 2 * kPi * 300, 0.02},
      {"3 kHz, zeta 0.3", 2 * kPi * 3000, 0.3},
      {"resonant undamped", nu, 0.0},
      {"resonant, zeta 0.05", nu, 0.05},
      {"20 kHz, zeta 0.01", 2 * kPi * 20000, 0.01},
  };
  for (const SdofCase& c : cases) {
    SCOPED_TRACE(c.name);
    const ModalResponse r =
        modal_shock_response({{c.omega_rad_per_s, c.zeta, gamma}}, pulse, options);
    ASSERT_EQ(r.time_s.size(), 161);
    const Mismatch m = compare(
        r,
        [&](double t) {
          return test_support::sdof_half_sine_response(c.omega_rad_per_s, c.zeta, F, T, t);
        },
        F);
    EXPECT_LT(m.q, kCurvedClosedFormRel);
    EXPECT_LT(m.v, kCurvedClosedFormRel);
    EXPECT_LT(m.a, kCurvedClosedFormRel);
  }
}

TEST(SdofHalfSine, ErrorOfACurvedPulseIsSecondOrderInItsSampling) {
  // The interpolation error of the half-sine: ~ (pi h / T)^2 / 12 of the peak; the measured
  // order log2(e(h) / e(h/2)) is 2.
  const double A = 100.0, T = 0.5e-3, omega = 2 * kPi * 800, zeta = 0.02;
  const ShockPulse pulse(ShockShape::kHalfSine, A, T);
  ModalResponseOptions options;
  options.output_step_s = T / 16;
  options.duration_s = 3 * T;
  std::vector<double> error;
  for (int steps : {32, 64, 128, 256}) {
    options.curved_pulse_steps = steps;
    const ModalResponse r = modal_shock_response({{omega, zeta, 1.0}}, pulse, options);
    error.push_back(compare(r, [&](double t) {
                      return test_support::sdof_half_sine_response(omega, zeta, A * kG, T, t);
                    }).q);
  }
  for (std::size_t i = 0; i + 1 < error.size(); ++i)
    EXPECT_NEAR(std::log2(error[i] / error[i + 1]), 2.0, 0.05) << "refinement " << i;
  const double h = T / 256;
  EXPECT_LT(error.back(), 1.2 * std::pow(kPi * h / T, 2) / 12);
}

TEST(SdofPiecewiseLinearPulses, AreExactOnAnyGrid) {
  const double A = -300.0, T = 0.5e-3, gamma = 0.8, F = gamma * A * kG;
  ModalResponseOptions coarse;
  coarse.output_step_s = T / 7;  // T and T/2 fall between output times: breakpoint knots
  coarse.duration_s = 3 * T;
  coarse.curved_pulse_steps = 1;
  for (const SdofCase& c : {SdofCase{"1 kHz undamped", 2 * kPi * 1000, 0.0},
                            SdofCase{"2.5 kHz, zeta 0.1", 2 * kPi * 2500, 0.1},
                            SdofCase{"40 kHz, zeta 0.02", 2 * kPi * 40000, 0.02}}) {
    SCOPED_TRACE(c.name);
    const std::vector<ModalOscillator> mode{{c.omega_rad_per_s, c.zeta, gamma}};
    // Square pulse: the closed-form response to a rectangular pulse (jumps at 0 and T).
    const ModalResponse square =
        modal_shock_response(mode, ShockPulse(ShockShape::kSquare, A, T), coarse);
    const Mismatch m = compare(square, [&](double t) {
      return test_support::sdof_pulse_response(SdofPulse::kRectangular, c.omega_rad_per_s, c.zeta,
                                               F, T, t);
    });
    EXPECT_LT(m.q, kPiecewiseLinearRel);
    EXPECT_LT(m.v, kPiecewiseLinearRel);
    // Triangle: the coarse grid agrees with a 64x finer one at the common times.
    const ShockPulse triangle(ShockShape::kTriangle, A, T);
    ModalResponseOptions fine = coarse;
    fine.output_step_s = coarse.output_step_s / 64;
    const ModalResponse a = modal_shock_response(mode, triangle, coarse);
    const ModalResponse b = modal_shock_response(mode, triangle, fine);
    ASSERT_EQ(b.time_s.size(), 64 * (a.time_s.size() - 1) + 1);
    const double peak = a.displacement.cwiseAbs().maxCoeff();
    for (Eigen::Index n = 0; n < a.time_s.size(); ++n)
      EXPECT_NEAR(a.displacement(n, 0), b.displacement(64 * n, 0), kPiecewiseLinearRel * peak);
  }
}

TEST(SdofOtherCases, RigidBodyModeAndFreeVibration) {
  const double A = 50.0, T = 0.4e-3, gamma = 2.0;
  ModalResponseOptions options;
  options.output_step_s = T / 10;
  options.duration_s = 2 * T;
  // omega = 0: q = F t^2 / 2 during the square pulse, then uniform motion at F T.
  const ModalResponse rigid =
      modal_shock_response({{0.0, 0.0, gamma}}, ShockPulse(ShockShape::kSquare, A, T), options);
  const double F = gamma * A * kG;
  for (Eigen::Index n = 0; n < rigid.time_s.size(); ++n) {
    const double t = rigid.time_s(n);
    const double q = t <= T ? F * t * t / 2 : F * T * T / 2 + F * T * (t - T);
    EXPECT_NEAR(rigid.displacement(n, 0), q, 1e-13 * F * 4 * T * T);
    EXPECT_NEAR(rigid.velocity(n, 0), std::min(t, T) * F, 1e-13 * F * T);
  }
  // No shock, initial state: free vibration.
  const double omega = 2 * kPi * 700, zeta = 0.03;
  ModalOscillator mode{omega, zeta, 1.0, 2e-6, -3e-3};
  const ModalResponse free =
      modal_shock_response({mode}, ShockPulse(ShockShape::kHalfSine, 0, T), options);
  const Mismatch m = compare(free, [&](double t) {
    return test_support::detail::free_vibration(omega, zeta, {2e-6, -3e-3, 0.0}, t);
  });
  EXPECT_LT(m.q, kPiecewiseLinearRel);
  EXPECT_LT(m.v, kPiecewiseLinearRel);
}

TEST(SdofOtherCases, SignConventionAndAbsoluteAcceleration) {
  // One mass m on a spring: phi = 1/sqrt(m), Gamma = phi m = sqrt(m), u = phi q. A positive
  // shock pulls the mass away from the disk: u > 0 (+z) while the pulse acts.
  const double m = 2.5e-4, phi = 1 / std::sqrt(m), gamma = std::sqrt(m), T = 0.5e-3;
  ModalResponseOptions options;
  options.output_step_s = T / 50;
  options.duration_s = T;
  for (const ShockShape shape : kAnalyticShapes) {
    SCOPED_TRACE(to_string(shape));
    for (double A : {120.0, -120.0}) {
      const ModalResponse r =
          modal_shock_response({{2 * kPi * 300, 0.02, gamma}}, ShockPulse(shape, A, T), options);
      for (Eigen::Index n = 1; n < r.time_s.size(); ++n)
        EXPECT_GT(A * phi * r.displacement(n, 0), 0.0) << "t = " << r.time_s(n);
    }
  }
  // A stiff mode follows the casing: u ~ a / omega^2 > 0 and its absolute acceleration is
  // the casing's, -a(t). Quasi-static to ~ pi / (omega T) = 1 % (the kink of the pulse at 0).
  const double omega = 2 * kPi * 1e5;
  const double A = 200.0;
  const ShockPulse pulse(ShockShape::kHalfSine, A, T);
  const ModalResponse r = modal_shock_response({{omega, 0.05, gamma}}, pulse, options);
  const double peak = A * kG;
  for (Eigen::Index n = 0; n < r.time_s.size(); ++n) {
    const double a = r.shock_acceleration_m_per_s2(n);
    EXPECT_NEAR(phi * r.displacement(n, 0) * omega * omega, a, 0.02 * peak);
    EXPECT_NEAR(phi * r.absolute_acceleration(n, 0), -a, 0.02 * peak);
    // Relative and absolute accelerations differ by Gamma a, and both satisfy the ODE.
    EXPECT_NEAR(r.acceleration(n, 0) - r.absolute_acceleration(n, 0), gamma * a,
                1e-12 * gamma * peak);
  }
}

TEST(SdofOtherCases, ModesAreIndependentAndOptionsAreChecked) {
  const ShockPulse pulse(ShockShape::kHaversine, 80, 0.5e-3);
  ModalResponseOptions options;
  options.output_step_s = 1e-5;
  options.duration_s = 2e-3;
  const ModalOscillator a{2 * kPi * 300, 0.01, 0.4}, b{2 * kPi * 2100, 0.02, -1.1};
  const ModalResponse both = modal_shock_response({a, b}, pulse, options);
  const ModalResponse only_b = modal_shock_response({b}, pulse, options);
  EXPECT_TRUE(both.displacement.col(1) == only_b.displacement.col(0));
  EXPECT_TRUE(both.velocity.col(1) == only_b.velocity.col(0));
  EXPECT_EQ(both.time_s.size(), 201);
  EXPECT_NEAR(both.time_s(200), 2e-3, 1e-18);

  auto message = [&](std::vector<ModalOscillator> modes, ModalResponseOptions o) {
    try {
      modal_shock_response(modes, pulse, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  ModalResponseOptions bad = options;
  bad.output_step_s = 0.0;
  EXPECT_CONTAINS(message({a}, bad), "output_step_s = 0");
  bad = options;
  bad.curved_pulse_steps = 0;
  EXPECT_CONTAINS(message({a}, bad), "curved_pulse_steps = 0");
  ModalOscillator overdamped = b;
  overdamped.damping_ratio = 1.0;
  EXPECT_CONTAINS(message({a, overdamped}, options), "modes[1].damping_ratio = 1");
  ModalOscillator negative = a;
  negative.omega_rad_per_s = -1.0;
  EXPECT_CONTAINS(message({negative}, options), "modes[0].omega_rad_per_s = -1");
}

// ---------------------------------------------------------------------------------------
// Shock response spectrum.

TEST(ShockResponseSpectrum, ImpulsiveLimitAndResidualAmplitude) {
  // Undamped: after the pulse the amplitude sqrt(q^2 + (q'/omega)^2) is constant and is the
  // peak relative displacement. For omega T << 1 the pulse is an impulse of velocity change
  // dv, so the peak is |Gamma| dv / omega (to (1/8 - 1/pi^2) (omega T)^2 for the half-sine);
  // at any omega T it is |Gamma| |int a e^{i omega t} dt| / omega.
  const double A = 250.0, T = 0.5e-3, gamma = -1.7;
  const ShockPulse pulse(ShockShape::kHalfSine, A, T);
  const double dv = pulse.velocity_change_m_per_s();
  ModalResponseOptions options;
  options.curved_pulse_steps = 1 << 16;
  for (double wT : {0.01, 0.03, 0.3, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    SCOPED_TRACE("omega T = " + std::to_string(wT));
    const double omega = wT / T, period = 2 * kPi / omega;
    options.output_step_s = period / 2000;
    options.duration_s = T + period;
    const ModalResponse r = modal_shock_response({{omega, 0.0, gamma}}, pulse, options);
    double amplitude = 0.0, sampled_peak = 0.0;
    for (Eigen::Index n = 0; n < r.time_s.size(); ++n) {
      sampled_peak = std::max(sampled_peak, std::abs(r.displacement(n, 0)));
      if (r.time_s(n) > T) amplitude = std::hypot(r.displacement(n, 0), r.velocity(n, 0) / omega);
    }
    const double exact =
        test_support::sdof_half_sine_residual_amplitude(omega, std::abs(gamma) * A * kG, T);
    EXPECT_NEAR(amplitude, exact, 1e-9 * exact);
    if (wT < 0.1) {
      const double impulsive = std::abs(gamma) * dv / omega;
      EXPECT_NEAR(sampled_peak, impulsive, 0.03 * wT * wT * impulsive + 2e-6 * impulsive);
      EXPECT_LE(sampled_peak, amplitude * (1 + 1e-12));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Amplitude spectrum.

// c + sum_j A_j cos(2 pi k_j n / N + phase_j), sampled N times dt apart.
std::vector<double> tones(int n, double dc, std::initializer_list<std::array<double, 3>> parts) {
  std::vector<double> x(static_cast<std::size_t>(n), dc);
  for (int i = 0; i < n; ++i)
    for (const auto& [bin, amp, phase] : parts)
      x[static_cast<std::size_t>(i)] += amp * std::cos(2 * kPi * bin * i / n + phase);
  return x;
}

constexpr double kSpectrumAbs = 1e-12;  // unit amplitudes; FFT round-off ~ eps log2 N

TEST(AmplitudeSpectrum, SumOfSinusoidsAtBinCentres) {
  const int N = 1000;
  const double dt = 1e-4;  // 10 kHz sampling: bins every 10 Hz up to 5 kHz
  // DC 0.3, 1.5 at 50 Hz (bin 5), 0.7 at 1230 Hz (bin 123), 0.2 at Nyquist (bin 500).
  const std::vector<double> x =
      tones(N, 0.3, {{5, 1.5, -kPi / 2}, {123, 0.7, 0.4}, {500, 0.2, 0.0}});
  const AmplitudeSpectrum s = amplitude_spectrum(x, dt);
  ASSERT_EQ(s.frequency_Hz.size(), 501u);
  ASSERT_EQ(s.amplitude.size(), 501u);
  EXPECT_EQ(s.frequency_Hz[0], 0.0);
  EXPECT_NEAR(s.frequency_Hz[5], 50.0, 1e-12);
  EXPECT_NEAR(s.frequency_Hz[123], 1230.0, 1e-10);
  EXPECT_NEAR(s.frequency_Hz[500], 5000.0, 1e-10);
  for (std::size_t k = 0; k < s.amplitude.size(); ++k) {
    const double expected = k == 0 ? 0.3 : k == 5 ? 1.5 : k == 123 ? 0.7 : k == 500 ? 0.2 : 0.0;
    EXPECT_NEAR(s.amplitude[k], expected, kSpectrumAbs) << "bin " << k;
  }
  // The largest non-DC peaks are at the tones' bins.
  const auto peak = std::max_element(s.amplitude.begin() + 1, s.amplitude.end());
  EXPECT_EQ(peak - s.amplitude.begin(), 5);
  // Odd length: no Nyquist bin.
  const AmplitudeSpectrum odd = amplitude_spectrum(tones(999, 0.0, {{37, 2.0, 1.0}}), dt);
  ASSERT_EQ(odd.amplitude.size(), 500u);
  EXPECT_NEAR(odd.amplitude[37], 2.0, kSpectrumAbs);
  EXPECT_NEAR(odd.frequency_Hz[37], 37.0 / (999 * dt), 1e-9);
}

TEST(AmplitudeSpectrum, HannWindowAndPowerOfTwoPadding) {
  const double dt = 2e-5;
  // Hann: the tone's bin holds A, its neighbours A/2 (periodic Hann, coherent gain 1/2).
  {
    const AmplitudeSpectrum s = amplitude_spectrum(tones(1000, 0.25, {{40, 1.2, 0.3}}), dt,
                                                   {SpectrumWindow::kHann, SpectrumPadding::kNone});
    EXPECT_NEAR(s.amplitude[40], 1.2, kSpectrumAbs);
    EXPECT_NEAR(s.amplitude[39], 0.6, kSpectrumAbs);
    EXPECT_NEAR(s.amplitude[41], 0.6, kSpectrumAbs);
    EXPECT_NEAR(s.amplitude[0], 0.25, kSpectrumAbs);
    EXPECT_NEAR(s.amplitude[1], 0.25, kSpectrumAbs);  // a constant's neighbour: 2 (c/2)
    EXPECT_NEAR(s.amplitude[45], 0.0, kSpectrumAbs);
  }
  // Padding 768 -> 1024: original bin 3j is padded bin 4j, where a tone keeps its amplitude.
  {
    const std::vector<double> x = tones(768, 0.0, {{60, 0.9, 0.2}, {150, 0.35, -1.0}});
    const AmplitudeSpectrum s =
        amplitude_spectrum(x, dt, {SpectrumWindow::kRectangular, SpectrumPadding::kPowerOfTwo});
    ASSERT_EQ(s.amplitude.size(), 513u);
    EXPECT_NEAR(s.frequency_Hz[1], 1.0 / (1024 * dt), 1e-9);
    EXPECT_NEAR(s.amplitude[80], 0.9, kSpectrumAbs);
    EXPECT_NEAR(s.amplitude[200], 0.35, kSpectrumAbs);
    const AmplitudeSpectrum h =
        amplitude_spectrum(x, dt, {SpectrumWindow::kHann, SpectrumPadding::kPowerOfTwo});
    EXPECT_NEAR(h.amplitude[80], 0.9, kSpectrumAbs);
    EXPECT_NEAR(h.amplitude[200], 0.35, kSpectrumAbs);
  }
  // A power-of-two length is not padded further.
  EXPECT_EQ(amplitude_spectrum(std::vector<double>(512, 1.0), dt,
                               {SpectrumWindow::kRectangular, SpectrumPadding::kPowerOfTwo})
                .amplitude.size(),
            257u);
}

TEST(AmplitudeSpectrum, ParsevalScaling) {
  // sum (w x)^2 = (S^2 / M) (a_0^2 + (1/2) sum a_k^2 + a_{M/2}^2), S = sum w.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.1, 1.0);
  std::vector<double> x(1000);
  for (double& v : x) v = normal(rng);
  struct Case {
    AmplitudeSpectrumOptions options;
    std::size_t m;
  };
  for (const Case& c : {Case{{SpectrumWindow::kRectangular, SpectrumPadding::kNone}, 1000},
                        Case{{SpectrumWindow::kHann, SpectrumPadding::kNone}, 1000},
                        Case{{SpectrumWindow::kRectangular, SpectrumPadding::kPowerOfTwo}, 1024},
                        Case{{SpectrumWindow::kHann, SpectrumPadding::kPowerOfTwo}, 1024}}) {
    SCOPED_TRACE(to_string(c.options.window) + ", " + to_string(c.options.padding));
    const AmplitudeSpectrum s = amplitude_spectrum(x, 1e-3, c.options);
    double energy = 0.0, gain = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double w = c.options.window == SpectrumWindow::kHann
                           ? 0.5 * (1 - std::cos(2 * kPi * static_cast<double>(i) / 1000.0))
                           : 1.0;
      energy += w * x[i] * w * x[i];
      gain += w;
    }
    double lines =
        s.amplitude.front() * s.amplitude.front() + s.amplitude.back() * s.amplitude.back();
    for (std::size_t k = 1; k + 1 < s.amplitude.size(); ++k)
      lines += 0.5 * s.amplitude[k] * s.amplitude[k];
    EXPECT_NEAR(energy, gain * gain / static_cast<double>(c.m) * lines, 1e-12 * energy);
  }
  // Rectangular, unpadded: the mean square of the signal.
  const AmplitudeSpectrum s = amplitude_spectrum(x, 1e-3);
  double mean_square = 0.0;
  for (double v : x) mean_square += v * v / 1000.0;
  double lines =
      s.amplitude.front() * s.amplitude.front() + s.amplitude.back() * s.amplitude.back();
  for (std::size_t k = 1; k + 1 < s.amplitude.size(); ++k)
    lines += 0.5 * s.amplitude[k] * s.amplitude[k];
  EXPECT_NEAR(lines, mean_square, 1e-12 * mean_square);
}

TEST(AmplitudeSpectrum, EigenInputAndBadInput) {
  const std::vector<double> x = tones(64, 0.0, {{4, 1.0, 0.0}});
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(x.data(), 64);
  EXPECT_EQ(amplitude_spectrum(y, 1e-3).amplitude, amplitude_spectrum(x, 1e-3).amplitude);
  EXPECT_THROW(amplitude_spectrum(std::vector<double>{}, 1e-3), std::invalid_argument);
  EXPECT_THROW(amplitude_spectrum(x, 0.0), std::invalid_argument);
  EXPECT_THROW(amplitude_spectrum(std::vector<double>{1.0}, 1e-3, {SpectrumWindow::kHann}),
               std::invalid_argument);
  std::vector<double> bad = x;
  bad[17] = std::nan("");
  try {
    amplitude_spectrum(bad, 1e-3);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(std::string(e.what()), "sample 17");
  }
  const AmplitudeSpectrum one = amplitude_spectrum(std::vector<double>{2.5}, 1e-3);
  ASSERT_EQ(one.amplitude.size(), 1u);
  EXPECT_EQ(one.amplitude[0], 2.5);
}

}  // namespace
}  // namespace opshock
