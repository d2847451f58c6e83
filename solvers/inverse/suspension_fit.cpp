#include "solvers/inverse/suspension_fit.hpp"

#include "core/number_format.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace opshock {
namespace {

// A bound is active when the fitted ln p is this close to it.
constexpr double kAtBoundLogTolerance = 1e-6;

const char* to_string(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS: return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED: return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED: return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP: return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY: return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP: return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND: return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES: return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE: return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED: return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION: return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR: return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED: return "UNASSIGNED";
  }
  return "UNKNOWN";
}

// The fit as Ipopt's TNLP: n = the fitted parameters' ln p, no constraints (m = 0), bounds on
// x, the objective and its exact gradient; the Hessian is Ipopt's limited-memory (L-BFGS)
// approximation. The last evaluation is cached: Ipopt asks for f and grad f at the same x.
class SuspensionFitNlp : public Ipopt::TNLP {
 public:
  SuspensionFitNlp(const SuspensionFitObjective& objective, Eigen::VectorXd lower,
                   Eigen::VectorXd upper)
      : objective_(objective), lower_(std::move(lower)), upper_(std::move(upper)) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = objective_.variables();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    for (Ipopt::Index k = 0; k < n; ++k) {
      x_l[k] = lower_[k];
      x_u[k] = upper_[k];
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    const Eigen::VectorXd start = objective_.start_point();
    for (Ipopt::Index k = 0; k < n; ++k) x[k] = start[k];
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& value) override {
    const FitEvaluation* e = evaluation_at(n, x);
    if (e == nullptr) return false;
    value = e->objective;
    return std::isfinite(value);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    const FitEvaluation* e = evaluation_at(n, x);
    if (e == nullptr) return false;
    for (Ipopt::Index k = 0; k < n; ++k) grad[k] = e->gradient[k];
    return e->gradient.allFinite();
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  Ipopt::SolverReturn status() const { return status_; }
  const Eigen::VectorXd& solution() const { return solution_; }
  int evaluations() const { return evaluations_; }

 private:
  const FitEvaluation* evaluation_at(Ipopt::Index n, const Ipopt::Number* x) {
    const Eigen::Map<const Eigen::VectorXd> point(x, n);
    if (have_cache_ && cached_x_ == point) return &cached_;
    have_cache_ = false;
    try {
      cached_ = objective_.evaluate(point);
    } catch (const std::runtime_error&) {
      return nullptr;  // e.g. a measured character lost its model mode: Ipopt cuts the step
    }
    ++evaluations_;
    cached_x_ = point;
    have_cache_ = true;
    return &cached_;
  }

  const SuspensionFitObjective& objective_;
  Eigen::VectorXd lower_, upper_;
  bool have_cache_ = false;
  Eigen::VectorXd cached_x_;
  FitEvaluation cached_;
  int evaluations_ = 0;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  Eigen::VectorXd solution_;
};

// Three significant digits, for messages.
std::string brief(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

bool is_parameter(const std::string& name) {
  const std::vector<std::string>& names = SuspensionParams::parameter_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<FittedMode> fitted_modes(const MeasuredModes& measured, const FitEvaluation& initial,
                                     const FitEvaluation& fitted) {
  std::vector<FittedMode> modes;
  for (std::size_t i = 0; i < measured.modes.size(); ++i) {
    const MeasuredMode& m = measured.modes[i];
    FittedMode f;
    f.line = m.line;
    f.measured_Hz = m.frequency_Hz;
    f.weight = m.weight;
    f.measured_character = m.character ? to_string(*m.character) : "";
    f.initial_Hz = initial.pairs[i].model_frequency_Hz;
    f.fitted_Hz = fitted.pairs[i].model_frequency_Hz;
    f.initial_error_percent = 100.0 * (f.initial_Hz / f.measured_Hz - 1.0);
    f.error_percent = 100.0 * (f.fitted_Hz / f.measured_Hz - 1.0);
    f.initial_mac = initial.pairs[i].mac;
    f.mac = fitted.pairs[i].mac;
    f.model_mode = fitted.pairs[i].model_mode + 1;
    f.model_character = fitted.pairs[i].model_character;
    f.pairing = fitted.pairs[i].pairing;
    modes.push_back(f);
  }
  return modes;
}

}  // namespace

void SuspensionFitOptions::validate() const {
  for (const std::string& name : parameters)
    if (!is_parameter(name))
      throw std::invalid_argument("SuspensionFitOptions: parameters: \"" + name +
                                  "\" is not a stiffness parameter of the built-in suspension");
  if (!(std::isfinite(bound_factor) && bound_factor > 1.0))
    throw std::invalid_argument("SuspensionFitOptions: bound_factor = " +
                                format_shortest(bound_factor) + " must be finite and > 1");
  for (const auto& [name, range] : bounds) {
    if (!is_parameter(name))
      throw std::invalid_argument("SuspensionFitOptions: bounds: \"" + name +
                                  "\" is not a stiffness parameter of the built-in suspension");
    if (!(range.first > 0.0 && range.first < range.second && std::isfinite(range.second)))
      throw std::invalid_argument("SuspensionFitOptions: bounds of " + name + " = (" +
                                  format_shortest(range.first) + ", " +
                                  format_shortest(range.second) + ") must satisfy 0 < lower < upper");
  }
  if (!(std::isfinite(regularization) && regularization >= 0.0))
    throw std::invalid_argument("SuspensionFitOptions: regularization = " +
                                format_shortest(regularization) + " must be finite and >= 0");
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0))
    throw std::invalid_argument("SuspensionFitOptions: rank_tolerance = " +
                                format_shortest(rank_tolerance) + " is outside (0, 1)");
  if (!(std::isfinite(tolerance) && tolerance > 0.0))
    throw std::invalid_argument("SuspensionFitOptions: tolerance = " + format_shortest(tolerance) +
                                " must be finite and > 0");
  if (!(std::isfinite(acceptable_tolerance) && acceptable_tolerance >= tolerance))
    throw std::invalid_argument("SuspensionFitOptions: acceptable_tolerance = " +
                                format_shortest(acceptable_tolerance) + " must be >= tolerance");
  if (max_iterations < 1)
    throw std::invalid_argument("SuspensionFitOptions: max_iterations = " +
                                std::to_string(max_iterations) + " must be >= 1");
}

const char* to_string(BoundState state) {
  switch (state) {
    case BoundState::kFree: return "no";
    case BoundState::kLower: return "lower";
    case BoundState::kUpper: return "upper";
  }
  return "?";
}

ParameterSelection select_determinable_parameters(const SuspensionParams& start,
                                                  const MeasuredModes& measured,
                                                  double rank_tolerance) {
  const std::vector<std::string>& names = SuspensionParams::parameter_names();
  const SuspensionFitObjective all(start, measured, names, 0.0);
  const FitEvaluation e = all.evaluate(all.start_point());
  Eigen::MatrixXd s = e.log_frequency_sensitivity;  // rows: measured modes, columns: names
  for (Eigen::Index i = 0; i < s.rows(); ++i) s.row(i) *= std::sqrt(measured.modes[i].weight);

  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(s);
  qr.setThreshold(rank_tolerance);
  ParameterSelection selection;
  selection.rank = static_cast<int>(qr.rank());
  const auto& pivots = qr.colsPermutation().indices();
  std::vector<bool> kept(names.size(), false);
  for (int r = 0; r < selection.rank; ++r) kept[pivots[r]] = true;

  // The kept columns' orthonormal basis, for the part of a dropped column independent of them.
  Eigen::MatrixXd kept_columns(s.rows(), selection.rank);
  for (int r = 0; r < selection.rank; ++r) kept_columns.col(r) = s.col(pivots[r]);
  Eigen::MatrixXd basis;
  if (selection.rank > 0)
    basis = Eigen::HouseholderQR<Eigen::MatrixXd>(kept_columns).householderQ() *
            Eigen::MatrixXd::Identity(s.rows(), selection.rank);
  const double largest = s.colwise().norm().maxCoeff();
  const int data = static_cast<int>(s.rows());

  for (std::size_t k = 0; k < names.size(); ++k) {
    if (kept[k]) {
      selection.kept.push_back(names[k]);
      continue;
    }
    const Eigen::VectorXd column = s.col(static_cast<Eigen::Index>(k));
    const double norm = column.norm();
    const double independent =
        selection.rank > 0 ? (column - basis * (basis.transpose() * column)).norm() : norm;
    std::string reason;
    if (norm <= rank_tolerance * largest) {
      reason = "the data barely sense it: |d ln f / d ln p| = " + brief(norm) +
               ", below " + brief(rank_tolerance) + " of the largest parameter's " +
               brief(largest);
    } else if (selection.rank == data) {
      reason = "the " + std::to_string(data) + " measured frequencies determine only " +
               std::to_string(data) +
               " parameters, and the kept ones are sensed more independently "
               "(|d ln f / d ln p| = " + brief(norm) + ")";
    } else {
      reason = "its sensitivities are a combination of the kept parameters' within the rank "
               "tolerance " + brief(rank_tolerance) + " (independent part " +
               brief(independent) + " of |d ln f / d ln p| = " + brief(norm) +
               ")";
    }
    selection.dropped.push_back({names[k], reason});
  }
  return selection;
}

SuspensionFitSummary fit_suspension(const SuspensionParams& start, const MeasuredModes& measured,
                                    const SuspensionFitOptions& options) {
  options.validate();
  start.validate();
  SuspensionFitSummary summary;
  summary.initial = start;
  summary.regularization = options.regularization;
  std::vector<std::string> parameters = options.parameters;
  if (parameters.empty()) {
    const ParameterSelection selection =
        select_determinable_parameters(start, measured, options.rank_tolerance);
    parameters = selection.kept;
    summary.dropped = selection.dropped;
    summary.parameters_selected = true;
  }
  const int n = static_cast<int>(parameters.size());
  const int data = static_cast<int>(measured.modes.size());
  if (n == 0) throw std::invalid_argument("suspension fit: no parameter to fit");
  if (n > data && options.regularization == 0.0)
    throw std::invalid_argument(
        "suspension fit: " + std::to_string(n) + " parameters to fit but " + measured.source +
        " gives only " + std::to_string(data) +
        " measured frequencies; fit at most as many parameters as frequencies, or regularize");

  const SuspensionFitObjective objective(start, measured, parameters, options.regularization);
  Eigen::VectorXd lower(n), upper(n), lower_p(n), upper_p(n);
  for (int k = 0; k < n; ++k) {
    const std::string& name = parameters[k];
    const double p0 = start.get(name);
    const auto given = options.bounds.find(name);
    const double lo = given != options.bounds.end() ? given->second.first : p0 / options.bound_factor;
    const double hi = given != options.bounds.end() ? given->second.second : p0 * options.bound_factor;
    if (!(p0 >= lo && p0 <= hi))
      throw std::invalid_argument("suspension fit: the start " + name + " = " +
                                  format_shortest(p0) + " is outside its bounds [" +
                                  format_shortest(lo) + ", " + format_shortest(hi) + "]");
    lower_p[k] = lo;
    upper_p[k] = hi;
    lower[k] = std::log(lo);
    upper[k] = std::log(hi);
  }

  const FitEvaluation initial = objective.evaluate(objective.start_point());
  summary.initial_objective = initial.objective;

  Ipopt::SmartPtr<SuspensionFitNlp> nlp = new SuspensionFitNlp(objective, lower, upper);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  // Initialize("") reads no option file (Initialize() would read ./ipopt.opt).
  if (app->Initialize("") != Ipopt::Solve_Succeeded)
    throw std::runtime_error("suspension fit: Ipopt failed to initialize");
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));

  summary.status = to_string(nlp->status());
  summary.converged =
      nlp->status() == Ipopt::SUCCESS || nlp->status() == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  summary.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  summary.objective_evaluations = nlp->evaluations();
  const Eigen::VectorXd x =
      nlp->solution().size() == n ? Eigen::VectorXd(nlp->solution()) : objective.start_point();
  const FitEvaluation final_evaluation = objective.evaluate(x);
  summary.final_objective = final_evaluation.objective;
  summary.final_frequency_misfit = final_evaluation.frequency_misfit;
  summary.final_shape_misfit = final_evaluation.shape_misfit;
  summary.final_regularization = final_evaluation.regularization;
  summary.fitted = objective.params_at(x);
  for (int k = 0; k < n; ++k) {
    FittedParameter p;
    p.name = parameters[k];
    p.initial = start.get(p.name);
    p.fitted = summary.fitted.get(p.name);
    p.lower = lower_p[k];
    p.upper = upper_p[k];
    p.at_bound = x[k] - lower[k] < kAtBoundLogTolerance   ? BoundState::kLower
                 : upper[k] - x[k] < kAtBoundLogTolerance ? BoundState::kUpper
                                                          : BoundState::kFree;
    summary.parameters.push_back(p);
  }
  summary.modes = fitted_modes(measured, initial, final_evaluation);
  return summary;
}

}  // namespace opshock
