#pragma once
// The inverse tool (DESIGN.md 4): the built-in suspension's stiffness parameters that reproduce
// measured modes, by Ipopt (interior point, bounds on x = ln p, limited-memory Hessian) on the
// objective of solvers/suspension_fit_objective.hpp with its exact gradient.
//
// Which parameters: those named, or by default those the data can determine, the columns a
// rank-revealing QR (column pivoting) of the weighted sensitivity matrix
// sqrt(w_i) d ln f_i / d ln p_k at the start keeps: a pivot |R_kk| below
// rank_tolerance * |R_11| ends the selection. The others stay at their start values and are
// reported as dropped with the reason. The measured frequencies are the data that count:
// more fitted parameters than measured frequencies need regularization.

#include "models/suspension.hpp"
#include "solvers/inverse/measured_modes.hpp"
#include "solvers/inverse/suspension_fit_objective.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace opshock {

struct SuspensionFitOptions {
  // Names of SuspensionParams::parameter_names() to fit; empty: those the data determine.
  std::vector<std::string> parameters;
  // Bounds p0 / bound_factor .. p0 * bound_factor about the start p0, > 1 ...
  double bound_factor = 10.0;
  // ... unless given here, per parameter name, (lower, upper) in the parameter's unit,
  // 0 < lower < upper, containing the start.
  std::map<std::string, std::pair<double, double>> bounds;
  // Weight of sum_k (ln p_k - ln p0_k)^2 in the objective, >= 0.
  double regularization = 0.0;
  // Relative pivot below which the QR drops a parameter, in (0, 1).
  double rank_tolerance = 1e-3;
  // Ipopt's convergence tolerance (its "tol", on the scaled optimality error: about the
  // gradient of J in x), > 0. 1e-10 puts ln p within ~1e-8 of the optimum for sensitivities
  // of order 0.1, above the round-off floor of the eigen solve.
  double tolerance = 1e-10;
  // Ipopt's "acceptable_tol", >= tolerance: it stops at 15 successive iterates within it when
  // round-off keeps the optimality error above `tolerance`, as the shape terms do (the dense
  // eigen solve's ~1e-8 relative error in the low modes' shapes, from the model's stiffest
  // modes near 4.5 MHz, is a ~1e-8 noise in their gradient).
  double acceptable_tolerance = 1e-7;
  int max_iterations = 1000;  // Ipopt iterations, >= 1
  // Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

struct DroppedParameter {
  std::string name;
  std::string reason;
};

struct ParameterSelection {
  std::vector<std::string> kept;  // in parameter_names() order
  std::vector<DroppedParameter> dropped;
  int rank = 0;  // numerical rank of the sensitivity matrix
};

// The parameters the measured frequencies determine at `start` (see above).
ParameterSelection select_determinable_parameters(const SuspensionParams& start,
                                                  const MeasuredModes& measured,
                                                  double rank_tolerance);

enum class BoundState { kFree, kLower, kUpper };
const char* to_string(BoundState state);  // "no", "lower", "upper"

struct FittedParameter {
  std::string name;
  double initial = 0.0, fitted = 0.0;  // the parameter's unit
  double lower = 0.0, upper = 0.0;
  BoundState at_bound = BoundState::kFree;  // within 1e-6 in ln p of a bound
};

struct FittedMode {
  int line = 0;  // of the measured file
  double measured_Hz = 0.0, weight = 1.0;
  std::string measured_character;  // "" if not given
  double initial_Hz = 0.0, fitted_Hz = 0.0;
  double initial_error_percent = 0.0, error_percent = 0.0;  // 100 (f_model / f_measured - 1)
  double initial_mac = 0.0, mac = 0.0;                      // NaN without a measured shape
  int model_mode = 0;           // 1-based, ascending frequency, of the fitted model
  std::string model_character;  // of the fitted model
  ModePairing pairing = ModePairing::kFrequencyOrder;
};

struct SuspensionFitSummary {
  std::string status;      // Ipopt's SolverReturn, e.g. "SUCCESS"
  bool converged = false;  // SUCCESS or STOP_AT_ACCEPTABLE_POINT
  int iterations = 0;      // Ipopt iterations
  int objective_evaluations = 0;
  double initial_objective = 0.0, final_objective = 0.0;
  double final_frequency_misfit = 0.0, final_shape_misfit = 0.0, final_regularization = 0.0;
  double regularization = 0.0;
  bool parameters_selected = false;  // chosen by select_determinable_parameters
  SuspensionParams initial, fitted;
  std::vector<FittedParameter> parameters;
  std::vector<DroppedParameter> dropped;
  std::vector<FittedMode> modes;  // file order
};

// Fits `start`'s parameters to `measured`. Throws std::invalid_argument for bad options, an
// unknown parameter, a start outside its bounds, or more parameters than measured frequencies
// without regularization (naming both counts). A fit that does not converge is a status.
SuspensionFitSummary fit_suspension(const SuspensionParams& start, const MeasuredModes& measured,
                                    const SuspensionFitOptions& options);

}  // namespace opshock
