// The Reynolds finite-volume model: its Jacobian against finite differences, its solution
// against the closed-form incompressible plane slider and the shooting solution of the
// compressible infinitely wide slider, the measured order of convergence, and stability at
// the bearing numbers of a flying slider.

#include "core/jacobian_check.hpp"
#include "models/bernoulli.hpp"
#include "models/reynolds.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "support/plane_slider.hpp"
#include "support/plane_slider_fv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

namespace opshock {
namespace {

using test_support::CentreRow;
using test_support::kPlaneHref;
using test_support::kPlaneInletGap;
using test_support::kPlaneOutletGap;

constexpr double kWidth = 20e-3;  // 20 L: the centre row is an infinitely wide slider

struct PlaneCase {
  double lambda;
  SlipModel slip;
  int nx;
};

// The centre row of the plane slider (test_support::solve_plane_centre_row) on 9 equal rows across
// the 20 L width.
CentreRow solve_plane(const PlaneCase& c) {
  const CentreRow row =
      test_support::solve_plane_centre_row(c.lambda, c.slip, c.nx, make_uniform_grid(kWidth, 9));
  EXPECT_TRUE(row.converged) << row.message;
  return row;
}

double max_error_vs_shooting(const PlaneCase& c, const std::vector<double>& ref) {
  return test_support::max_error(solve_plane(c), ref);
}

double inverse_knudsen_per_PH() { return test_support::plane_inverse_knudsen_per_PH(); }

// B(z) = z / (e^z - 1) and B'(z) in long double from the definition, multiplied through by e^-z
// for z > 0 (no overflow), the independent reference of the face fluxes' Bernoulli functions.
long double bernoulli_reference(long double z) {
  return z > 0 ? z * std::exp(-z) / -std::expm1(-z) : z / std::expm1(z);
}
long double bernoulli_derivative_reference(long double z) {
  if (z > 0) {
    const long double e = std::exp(-z), em1 = -std::expm1(-z);
    return e * (em1 - z) / (em1 * em1);
  }
  const long double em1 = std::expm1(z);
  return (em1 - z * std::exp(z)) / (em1 * em1);
}

TEST(Reynolds, BernoulliPairMatchesTheDefinitionOnBothSides) {
  // From the Taylor branch (|z| < 1e-3) to the magnitudes of a flying slider's faces (1e5) and
  // of a penetrated, floored gap (1e14), where B(-|z|) underflows to zero.
  // Both sides of ln 2, where the positive branch switches from expm1 to exp.
  for (double z : {-1e14, -700.0, -50.0, -3.0, -1.0, -0.7, -0.69, -2e-3, -9e-4, -1e-8, 0.0, 1e-8,
                   9e-4, 2e-3, 0.5, 0.69, 0.7, 1.0, 3.0, 50.0, 700.0, 1e5, 1e14}) {
    const BernoulliPair pair = bernoulli_pair(z);
    for (const auto& [value, at] : {std::pair{pair.plus, z}, std::pair{pair.minus, -z}}) {
      const long double ref_b = at == 0.0 ? 1.0L : bernoulli_reference(at);
      const long double ref_db = at == 0.0 ? -0.5L : bernoulli_derivative_reference(at);
      // Near z = 0 the definition itself loses digits in long double (1e-8: about 1e-11); the
      // derivative's formula cancels like 1 / |z| just above the Taylor branch.
      const double tol = std::abs(at) < 1e-3 ? 1e-10 : 1e-14;
      const double tol_db = std::abs(at) < 1e-3 ? 1e-10 : std::max(1e-14, 1e-15 / std::abs(at));
      EXPECT_LE(std::abs(value.b - ref_b), tol * std::abs(ref_b) + 1e-300)
          << "B(" << at << ") = " << value.b << ", reference " << static_cast<double>(ref_b);
      EXPECT_LE(std::abs(value.db_dz - ref_db), tol_db * std::abs(ref_db) + 1e-300)
          << "B'(" << at << ") = " << value.db_dz << ", reference "
          << static_cast<double>(ref_db);
    }
  }
}

TEST(Reynolds, IncompressibleLimitMatchesTheClosedFormPlaneSlider) {
  // At Lambda = 1e-3 the compressible solution is 1 + Lambda p_inc + O(Lambda^2).
  constexpr double kLambda = 1e-3;
  const CentreRow row = solve_plane({kLambda, SlipModel::kContinuum, 80});
  const test_support::PlaneSlider s{kPlaneInletGap / kPlaneHref, kPlaneOutletGap / kPlaneHref};
  double max_p = 0.0, err = 0.0;
  for (std::size_t i = 0; i < row.x.size(); ++i) {
    const double exact = s.incompressible_pressure(row.x[i]);
    max_p = std::max(max_p, exact);
    err = std::max(err, std::abs((row.p[i] - 1.0) / kLambda - exact));
  }
  // Allowed: the O(Lambda) linearization error plus the O(h^2) discretization error.
  EXPECT_LT(err / max_p, 2e-3) << "max p_inc " << max_p;
}

TEST(Reynolds, CompressibleSliderConvergesAtSecondOrderToTheShootingSolution) {
  for (SlipModel slip : {SlipModel::kContinuum, SlipModel::kFukuiKaneko}) {
    constexpr double kLambda = 20.0;
    const std::vector<double> ref = test_support::compressible_plane_slider(
        {kPlaneInletGap / kPlaneHref, kPlaneOutletGap / kPlaneHref}, kLambda, slip,
        inverse_knudsen_per_PH(), 20000);
    std::vector<double> errors;
    for (int nx : {40, 80, 160}) errors.push_back(max_error_vs_shooting({kLambda, slip, nx}, ref));
    for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
      const double order = std::log2(errors[k] / errors[k + 1]);
      std::printf("plane slider, Lambda 20, %s: max error %.3e -> %.3e, order %.2f\n",
                  to_string(slip).c_str(), errors[k], errors[k + 1], order);
      EXPECT_GT(order, 1.8) << to_string(slip) << ": " << errors[k] << " -> " << errors[k + 1];
    }
    EXPECT_LT(errors.back(), 1e-3) << to_string(slip);
  }
}

// Load per unit width, W = integral of (P - 1) dX, of a centre row (midpoint rule on its
// cells) and of a reference sampled at equally spaced X (trapezoid rule).
double row_load(const CentreRow& row, int nx) {
  // The cells of the stretched grid: widths from the centres' spacing is not exact, so use
  // the faces again.
  double w = 0.0;
  for (int i = 0; i < nx; ++i)
    w += (row.p[static_cast<std::size_t>(i)] - 1.0) *
         (test_support::plane_face(i + 1, nx) - test_support::plane_face(i, nx));
  return w;
}
double reference_load(const std::vector<double>& ref) {
  double w = 0.0;
  const double dx = 1.0 / (static_cast<double>(ref.size()) - 1.0);
  for (std::size_t k = 0; k + 1 < ref.size(); ++k) w += 0.5 * (ref[k] + ref[k + 1] - 2.0) * dx;
  return w;
}

TEST(Reynolds, IncompressibleLimitLoadMatchesTheClosedForm) {
  // W / Lambda -> (ln(1 + K) - 2K / (2 + K)) / K^2, gap ratio 1 + K = 2, gaps scaled by the
  // outlet gap.
  constexpr double kLambda = 1e-3, kK = 1.0;
  const double exact = (std::log(1.0 + kK) - 2.0 * kK / (2.0 + kK)) / (kK * kK);
  const CentreRow row = solve_plane({kLambda, SlipModel::kContinuum, 160});
  EXPECT_NEAR(row_load(row, 160) / kLambda, exact, 2e-3 * exact);
}

TEST(Reynolds, StableAndConvergentAtAFlyingSlidersBearingNumber) {
  constexpr double kLambda = 2e4;
  const std::vector<double> ref = test_support::compressible_plane_slider(
      {kPlaneInletGap / kPlaneHref, kPlaneOutletGap / kPlaneHref}, kLambda, SlipModel::kContinuum,
      inverse_knudsen_per_PH(), 200000);
  // The high-bearing-number limit: P H -> const = H_inlet, W -> 2 ln 2 - 1 for gap ratio 2;
  // at Lambda = 2e4 the trailing-edge layer costs O(1 / Lambda).
  const double w_ref = reference_load(ref);
  EXPECT_NEAR(w_ref, 2.0 * std::log(2.0) - 1.0, 1e-3);
  std::vector<double> errors;
  for (int nx : {40, 80, 160}) {
    const CentreRow row = solve_plane({kLambda, SlipModel::kContinuum, nx});
    // No wiggles: an exponentially fitted scheme keeps the pressure rise monotone up to the
    // trailing-edge drop.
    const auto peak = std::max_element(row.p.begin(), row.p.end()) - row.p.begin();
    for (long i = 1; i <= peak; ++i) EXPECT_GE(row.p[i], row.p[i - 1] - 1e-12) << "nx " << nx;
    for (std::size_t i = static_cast<std::size_t>(peak) + 1; i < row.p.size(); ++i)
      EXPECT_LE(row.p[i], row.p[i - 1] + 1e-12) << "nx " << nx;
    errors.push_back(std::abs(row_load(row, nx) - w_ref));
  }
  // At cell Peclet numbers >> 1 the exponential fit is upwinding, first order, and the
  // trailing-edge layer (thickness ~ 1 / Lambda) is thinner than any cell.
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double order = std::log2(errors[k] / errors[k + 1]);
    std::printf("plane slider, Lambda 2e4: load error %.3e -> %.3e, order %.2f\n", errors[k],
                errors[k + 1], order);
    EXPECT_GT(order, 0.9) << errors[k] << " -> " << errors[k + 1];
  }
  // First order with a constant of about 0.6 / nx (measured): within 1 % of the load on 160
  // cells.
  EXPECT_LT(errors.back(), 0.01 * w_ref);
}

// A small negative-pressure ABS with every feature of the default one: several layers,
// a cut cell edge, crown, camber, twist.
SliderGeometry small_abs() {
  SliderGeometryParams p;
  p.length_m = 0.85e-3;
  p.width_m = 0.70e-3;
  p.thickness_m = 0.23e-3;
  p.density_kg_per_m3 = 4250.0;
  p.crown_m = 20e-9;
  p.camber_m = 3e-9;
  p.twist_m = 1e-9;
  auto rect = [](double x0, double x1, double y0, double y1) {
    return Polygon{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  p.layers.push_back({2.0e-6, {rect(0, 0.85e-3, 0, 0.70e-3)}});
  p.layers.push_back({0.2e-6, {rect(0, 0.2e-3, 0, 0.70e-3), rect(0.66e-3, 0.8e-3, 0.25e-3, 0.45e-3)}});
  p.layers.push_back({0.0, {rect(0.05e-3, 0.2e-3, 0.03e-3, 0.67e-3),
                            Polygon{{0.72e-3, 0.28e-3}, {0.85e-3, 0.30e-3}, {0.85e-3, 0.40e-3}, {0.72e-3, 0.42e-3}}}});
  return SliderGeometry(p);
}

class JacobianBySlip : public ::testing::TestWithParam<SlipModel> {};

TEST_P(JacobianBySlip, FlyingSystemJacobianMatchesFiniteDifferences) {
  const SliderGeometry g = small_abs();
  AirProperties air = air_properties(default_config());
  air.slip_model = GetParam();
  DiskMotion disk = disk_motion(default_config());
  disk.skew_rad = 10.0 * M_PI / 180.0;
  ReynoldsModel model(g, make_abs_grid(g, 16, 12), air, disk, reynolds_options(default_config()));
  SuspensionStatics susp = suspension_statics(default_config());
  susp.load_offset_x_m = 10e-6;
  SteadyAirBearingSystem system(model, AttitudeMode::kFlying, {}, susp);
  // Non-trivial states: a pressure field with structure, and the slider flying at 12 nm or
  // pushed 40 nm into the disk at the trailing edge (the floored flow gap of contact).
  for (double nominal_m : {12e-9, -40e-9}) {
    Eigen::VectorXd x = system.initial_guess(attitude_from_nominal(model, nominal_m, 150e-6, 3e-6));
    for (int c = 0; c < model.cells(); ++c)
      x[c] = 1.0 + 0.8 * std::sin(0.37 * c) * std::cos(0.11 * c);
    JacobianCheckOptions o;
    o.relative_tolerance = 1e-5;
    const JacobianCheckResult res = check_jacobian(system, x, o);
    EXPECT_TRUE(res.passed()) << "nominal gap " << nominal_m << ": " << res.report();
  }
}

INSTANTIATE_TEST_SUITE_P(Slip, JacobianBySlip,
                         ::testing::Values(SlipModel::kContinuum, SlipModel::kFirstOrder,
                                           SlipModel::kSecondOrder, SlipModel::kFukuiKaneko),
                         [](const auto& param_info) { return to_string(param_info.param); });

// The Reynolds rows with the time stepper's term sigma_t A (c0 P H + history), and identity
// rows for the attitude, as one system for the finite-difference check.
class ReynoldsWithTimeTerm final : public NonlinearSystem {
 public:
  ReynoldsWithTimeTerm(const ReynoldsModel& r, double c0_per_s)
      : r_(r), history_(Eigen::VectorXd::LinSpaced(r.cells(), -3e4, 5e4)),
        block_(r.jacobian_entries({0, r.cells()})) {
    time_.c0_per_s = c0_per_s;
    time_.history_per_s = &history_;
  }
  int size() const override { return r_.cells() + 3; }
  void declare_pattern(SparsityPatternBuilder& p) const override {
    block_.declare(p);
    p.add_diagonal(r_.cells(), 3);
  }
  void bind_jacobian(const CscMatrix& j) override { block_.bind(j); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& res, CscMatrix* j) const override {
    std::vector<double> values;
    r_.evaluate(x, {0, r_.cells()}, &time_, res, j ? &values : nullptr);
    res.tail(3) = x.tail(3);
    if (j) {
      j->set_zero();
      block_.scatter_add(values, *j);
      for (int k = 0; k < 3; ++k) j->values[j->required_slot(r_.cells() + k, r_.cells() + k)] = 1.0;
    }
  }
  Eigen::VectorXd residual_scale() const override {
    Eigen::VectorXd s = Eigen::VectorXd::Ones(size());
    s.head(r_.cells()) = r_.residual_scale();
    return s;
  }
  Eigen::VectorXd unknown_scale() const override {
    Eigen::VectorXd s = Eigen::VectorXd::Ones(size());
    s.tail(3) << 10e-9, 1e-4, 1e-4;
    return s;
  }

 private:
  const ReynoldsModel& r_;
  Eigen::VectorXd history_;
  ReynoldsTimeTerm time_;
  JacobianBlock block_;
};

TEST(Reynolds, TimeTermJacobianMatchesFiniteDifferences) {
  const SliderGeometry g = small_abs();
  ReynoldsModel model(g, make_abs_grid(g, 12, 10), air_properties(default_config()),
                      disk_motion(default_config()), reynolds_options(default_config()));
  // c0 of a BDF2 step of 1 us: 1.5 / dt.
  ReynoldsWithTimeTerm system(model, 1.5e6);
  Eigen::VectorXd x(system.size());
  for (int c = 0; c < model.cells(); ++c) x[c] = 1.0 + 0.5 * std::cos(0.3 * c);
  const Attitude a = attitude_from_nominal(model, 12e-9, 150e-6, 3e-6);
  x.tail(3) << a.z_m, a.pitch_rad, a.roll_rad;
  const JacobianCheckResult res = check_jacobian(system, x);
  EXPECT_TRUE(res.passed()) << res.report();
  // The term is there: the residual differs from the steady one by sigma_t A (c0 P H + h).
  Eigen::VectorXd r_time(system.size()), r_steady(system.size());
  system.evaluate(x, r_time, nullptr);
  model.evaluate(x, {0, model.cells()}, nullptr, r_steady, nullptr);
  const Eigen::VectorXd ph = model.storage(x, {0, model.cells()});
  const double area0 = model.grid().area(0, 0) / (g.params().length_m * g.params().length_m);
  EXPECT_NEAR(r_time[0] - r_steady[0],
              model.sigma_s() * area0 * (1.5e6 * ph[0] - 3e4),
              1e-9 * std::abs(model.sigma_s() * area0 * 1.5e6 * ph[0]));
}

// The evaluation shares its cells and grid rows among ReynoldsOptions::threads threads; every
// cell's row is summed by one thread in one fixed order, so the residual and the Jacobian are
// the same bits at any thread count. 37 x 29 cells: more than one chunk of cells (1024) and
// of grid rows (4) for every thread, and a remainder chunk; the time term included.
TEST(Reynolds, EvaluationIsBitwiseTheSameAtAnyThreadCount) {
  auto same_bits = [](const double* a, const double* b, std::size_t n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
  };
  const SliderGeometry g = small_abs();
  const Config config = default_config();
  const TensorGrid grid = make_abs_grid(g, 37, 29);
  auto evaluate_with = [&](int threads, Eigen::VectorXd& r, std::vector<double>& values) {
    ReynoldsOptions o = reynolds_options(config);
    o.threads = threads;
    ReynoldsModel model(g, grid, air_properties(config), disk_motion(config), o);
    Eigen::VectorXd x(model.cells() + 3);
    for (int c = 0; c < model.cells(); ++c) x[c] = 1.0 + 0.5 * std::cos(0.3 * c);
    const Attitude a = attitude_from_nominal(model, 12e-9, 150e-6, 3e-6);
    x.tail(3) << a.z_m, a.pitch_rad, a.roll_rad;
    const Eigen::VectorXd history = -0.7 * model.storage(x, {0, model.cells()});
    const ReynoldsTimeTerm time{1.5e6, &history};
    r.resize(x.size());
    r.setConstant(std::nan(""));
    model.evaluate(x, {0, model.cells()}, &time, r, &values);
    r.conservativeResize(model.cells());
    Eigen::VectorXd r_alone(x.size());
    model.evaluate(x, {0, model.cells()}, &time, r_alone, nullptr);
    EXPECT_TRUE(same_bits(r.data(), r_alone.data(), static_cast<std::size_t>(r.size())))
        << "the residual alone differs from the one with the Jacobian";
  };
  Eigen::VectorXd serial_r;
  std::vector<double> serial_values;
  evaluate_with(1, serial_r, serial_values);
  ASSERT_TRUE(serial_r.allFinite());
  for (int threads : {2, 3, 4}) {
    Eigen::VectorXd r;
    std::vector<double> values;
    evaluate_with(threads, r, values);
    ASSERT_EQ(r.size(), serial_r.size());
    ASSERT_EQ(values.size(), serial_values.size());
    EXPECT_TRUE(same_bits(r.data(), serial_r.data(), static_cast<std::size_t>(r.size())))
        << threads << " threads: the residual differs from the serial one";
    EXPECT_TRUE(same_bits(values.data(), serial_values.data(), values.size()))
        << threads << " threads: the Jacobian differs from the serial one";
  }
}

// Near contact the flow goes through the disk's roughness (models/roughness_flow): the Reynolds
// rows with their time term, and the flying system's rows with the loads (shear stress
// included), against finite differences at attitudes whose gaps run from a few summit height
// stds down to 50 nm into the disk: every branch of the flow factors (fits, the Phi_s blend,
// the continuation below H = 0.5, the floor) is met on some cell.
TEST(Reynolds, JacobianThroughTheRoughnessMatchesFiniteDifferencesNearAndInContact) {
  const SliderGeometry g = small_abs();
  const Config config = default_config();
  const double sigma = config.contact.summit_height_std_m;
  ReynoldsModel model(g, make_abs_grid(g, 16, 12), air_properties(config), disk_motion(config),
                      reynolds_options(config));
  SteadyAirBearingSystem flying(model, AttitudeMode::kFlying, {}, suspension_statics(config));
  ReynoldsWithTimeTerm transient(model, 1.5e6);
  int cells_near_contact = 0;  // 0 < h < 3 sigma
  double lowest_gap_m = 0.0;
  for (double nominal_m : {3.0 * sigma, 0.5 * sigma, -5e-9, -50e-9}) {
    const Attitude a = attitude_from_nominal(model, nominal_m, 150e-6, 3e-6);
    const Eigen::VectorXd gaps = model.cell_gaps_m(a);
    for (int c = 0; c < model.cells(); ++c)
      if (gaps[c] > 0.0 && gaps[c] < 3.0 * sigma) ++cells_near_contact;
    lowest_gap_m = std::min(lowest_gap_m, gaps.minCoeff());

    Eigen::VectorXd x = flying.initial_guess(a);
    for (int c = 0; c < model.cells(); ++c)
      x[c] = 1.0 + 0.8 * std::sin(0.37 * c) * std::cos(0.11 * c);
    JacobianCheckOptions o;
    o.relative_tolerance = 1e-5;  // as for the flying system above
    const JacobianCheckResult res = check_jacobian(flying, x, o);
    EXPECT_TRUE(res.passed()) << "flying, nominal gap " << nominal_m << ": " << res.report();

    Eigen::VectorXd xt(transient.size());
    xt.head(model.cells()) = x.head(model.cells());
    xt.tail(3) << a.z_m, a.pitch_rad, a.roll_rad;
    const JacobianCheckResult rt = check_jacobian(transient, xt);
    EXPECT_TRUE(rt.passed()) << "time term, nominal gap " << nominal_m << ": " << rt.report();
  }
  EXPECT_GT(cells_near_contact, 0);
  EXPECT_LT(lowest_gap_m, -40e-9);
}

// The floor of the flow's mean gap (contact.min_mean_flow_gap_per_sigma) is not what carries a
// penetrating slider: at a fixed attitude with the trailing edge on the disk or 50 nm into it,
// halving the floor from 0.4 to 0.2 summit height stds moves the air-bearing force by a few
// per cent and the peak pressure by much less than the factor 2 of a film that compressed air
// into the floor (a fixed floor of the gap itself, 0.1 nm, would give 25 MPa at the default
// case's corner, where the flow's floor gives 3 MPa).
constexpr double kFloorForceSensitivity = 0.05;
constexpr double kFloorPeakPressureRatio = 1.25;
TEST(Reynolds, PenetratingSliderLoadDoesNotHingeOnTheFlowFloor) {
  const SliderGeometry g = small_abs();
  const Config config = default_config();
  auto solve = [&](double floor_per_sigma, double nominal_m) {
    ReynoldsOptions o = reynolds_options(config);
    o.roughness.min_mean_gap_per_sigma = floor_per_sigma;
    ReynoldsModel model(g, make_abs_grid(g, 40, 32), air_properties(config), disk_motion(config), o);
    const SteadySolution s = solve_fixed_attitude(model, attitude_from_nominal(model, nominal_m, 150e-6, 2e-6));
    EXPECT_TRUE(s.converged) << s.message;
    const double p_max = s.pressure.maxCoeff() * air_properties(config).ambient_pressure_Pa;
    return std::pair<double, double>(s.loads.force_N, p_max);
  };
  for (double nominal_m : {0.0, -50e-9}) {
    const auto [f4, p4] = solve(0.4, nominal_m);
    const auto [f2, p2] = solve(0.2, nominal_m);
    std::printf("nominal %.0f nm: force %.4f mN (floor 0.4 sigma), %.4f mN (0.2 sigma); peak "
                "pressure %.3f, %.3f MPa\n", nominal_m * 1e9, f4 * 1e3, f2 * 1e3, p4 * 1e-6, p2 * 1e-6);
    // Air compressed into the floor would scale with 1 / floor: a factor 2 here. Measured:
    // 1.5 % and 0.1 % in force, 11 % and 0.5 % in peak pressure.
    EXPECT_LT(std::abs(f2 / f4 - 1.0), kFloorForceSensitivity) << "nominal " << nominal_m;
    EXPECT_LT(p2 / p4, kFloorPeakPressureRatio) << "nominal " << nominal_m;
  }
}

TEST(Reynolds, StiffnessFromTheJacobianMatchesFiniteDifferencesOfFixedAttitudeSolves) {
  const SliderGeometry g = small_abs();
  ReynoldsModel model(g, make_abs_grid(g, 40, 32), air_properties(default_config()),
                      disk_motion(default_config()), reynolds_options(default_config()));
  const SteadySolution s = solve_fixed_attitude(model, attitude_from_nominal(model, 12e-9, 150e-6, 2e-6));
  ASSERT_TRUE(s.converged) << s.message;
  // Central differences in (nominal fly height, pitch, roll).
  const double steps[3] = {0.05e-9, 0.5e-6, 0.5e-6};
  const double q0[3] = {12e-9, 150e-6, 2e-6};
  for (int col = 0; col < 3; ++col) {
    double qp[3] = {q0[0], q0[1], q0[2]}, qm[3] = {q0[0], q0[1], q0[2]};
    qp[col] += steps[col];
    qm[col] -= steps[col];
    const SteadySolution sp = solve_fixed_attitude(model, attitude_from_nominal(model, qp[0], qp[1], qp[2]));
    const SteadySolution sm = solve_fixed_attitude(model, attitude_from_nominal(model, qm[0], qm[1], qm[2]));
    ASSERT_TRUE(sp.converged && sm.converged);
    const Eigen::Vector3d lp(sp.loads.force_N, sp.loads.pitch_moment_Nm, sp.loads.roll_moment_Nm);
    const Eigen::Vector3d lm(sm.loads.force_N, sm.loads.pitch_moment_Nm, sm.loads.roll_moment_Nm);
    const Eigen::Vector3d fd = -(lp - lm) / (2.0 * steps[col]);
    for (int row = 0; row < 3; ++row) {
      // Row scale: the largest entry of the row, so near-zero couplings compare in absolute terms.
      const double scale = s.stiffness.row(row).cwiseAbs().cwiseProduct(Eigen::Vector3d(steps[0], steps[1], steps[2]).transpose()).maxCoeff() / steps[col];
      EXPECT_NEAR(s.stiffness(row, col), fd[row], 1e-3 * scale) << "K(" << row << ", " << col << ")";
    }
  }
}

}  // namespace
}  // namespace opshock
