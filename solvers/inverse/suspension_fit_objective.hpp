#pragma once
// The inverse tool's objective (DESIGN.md 4): how far the built-in suspension model
// (models/suspension.hpp) with some of its stiffness parameters changed is from measured modes
// (solvers/measured_modes.hpp), with its exact gradient. The optimizer (solvers/suspension_fit)
// minimizes it over x_k = ln p_k.
//
//   J(x) = sum_i w_i ((f_j(i)(p) - f_i) / f_i)^2                   weighted relative misfit
//        + sum_{i with a shape} w_i (1 - MAC(psi_i, S phi_j(i)))   shape misfit
//        + reg sum_k (x_k - x0_k)^2                                 toward the start, optional
//
// f_i, psi_i: the measured frequency and shape values of mode i; j(i): the model mode paired
// with it; S: the shape points as rows over the model DOFs (suspension_shape_point); MAC(a, b) = (a'b)^2 / (a'a b'b).
//
// Exact gradient (no finite differences), for mass-normalized phi_j, lambda_j = (2 pi f_j)^2:
//   dlambda_j/dp = phi_j' (dK/dp - lambda_j dM/dp) phi_j,  df_j/dx_k = p_k f_j/(2 lambda_j) dlambda_j/dp_k
//   dphi_j/dp = sum_{l != j} phi_l' (dK/dp - lambda_j dM/dp) phi_j / (lambda_j - lambda_l) phi_l
//               - (1/2) phi_j' (dM/dp) phi_j phi_j
// (the modal expansion over all modes of the dense model, exact as they span the space; the
// model has distinct eigenvalues), chained through MAC.
//
// Pairing, anew at every evaluation, so a mode that changes order during the fit keeps its
// partner: (1) a measured mode with a character is paired with the model mode of the same
// family and ordinal (the model's characters from Suspension::mode_characters, read by
// parse_mode_character); (2) then each measured mode with a shape and no character, greedily by
// largest MAC times the frequency ratio min(f, f_j) / max(f, f_j) (a tie-break among modes that
// a few points do not tell apart), with an unclaimed model mode among the lowest
// (measured count + kMacExtraModes);
// (3) the rest, in ascending measured frequency, with the unclaimed model modes in ascending
// frequency.

#include "core/modal_basis.hpp"
#include "models/suspension.hpp"
#include "solvers/inverse/measured_modes.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace opshock {

enum class ModePairing { kCharacter, kMac, kFrequencyOrder };
const char* to_string(ModePairing pairing);  // "character", "MAC", "frequency order"

// Model modes beyond the measured count that MAC pairing considers.
constexpr int kMacExtraModes = 4;

struct PairedMode {
  int model_mode = -1;  // index into the model's modes, ascending frequency
  ModePairing pairing = ModePairing::kFrequencyOrder;
  double model_frequency_Hz = 0.0;
  std::string model_character;  // the model's words, "first torsion"
  double mac = 0.0;             // with the measured shape; NaN without one
};

struct FitEvaluation {
  double objective = 0.0;
  double frequency_misfit = 0.0;  // the three parts of J
  double shape_misfit = 0.0;
  double regularization = 0.0;
  Eigen::VectorXd gradient;  // dJ/dx
  // d ln f_j(i) / dx_k, one row per measured mode (file order), one column per variable.
  Eigen::MatrixXd log_frequency_sensitivity;
  std::vector<PairedMode> pairs;  // per measured mode, file order
};

class SuspensionFitObjective {
 public:
  // `start`: the model's parameters (those not fitted stay fixed) and the start of the fitted
  // ones, also the regularization's reference; `parameters`: names of
  // SuspensionParams::parameter_names(), unique; regularization >= 0. Throws
  // std::invalid_argument for a bad name, a shape point that is not a model DOF or a measured
  // character the start model does not have among its modes.
  SuspensionFitObjective(SuspensionParams start, MeasuredModes measured,
                         std::vector<std::string> parameters, double regularization);

  int variables() const { return static_cast<int>(parameters_.size()); }
  const std::vector<std::string>& parameters() const { return parameters_; }
  const MeasuredModes& measured() const { return measured_; }
  const SuspensionParams& start() const { return start_; }
  Eigen::VectorXd start_point() const;  // ln p of the start
  SuspensionParams params_at(const Eigen::VectorXd& x) const;

  // J, its gradient and the pairing at x. Throws std::runtime_error if a measured character
  // has no model mode at x (the optimizer then shortens its step).
  FitEvaluation evaluate(const Eigen::VectorXd& x) const;

 private:
  SuspensionParams start_;
  MeasuredModes measured_;
  std::vector<std::string> parameters_;
  double regularization_;
};

}  // namespace opshock
