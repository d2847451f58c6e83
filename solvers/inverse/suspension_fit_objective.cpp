#include "solvers/inverse/suspension_fit_objective.hpp"

#include "solvers/generalized_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace opshock {
namespace {

double mac(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  if (aa == 0.0 || bb == 0.0) return 0.0;
  const double ab = a.dot(b);
  return ab * ab / (aa * bb);
}

// 1 - MAC(a, b) without the cancellation of 1 - (a'b)^2 / (a'a b'b) near a match: with unit
// vectors u = a/|a|, v = +-b/|b| (sign of a'b), |u'v| = 1 - |u - v|^2 / 2, so
// 1 - MAC = (1 - |u'v|)(1 + |u'v|) = (d/2)(2 - d/2), d = |u - v|^2.
double one_minus_mac(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 1.0;
  const double sign = a.dot(b) < 0.0 ? -1.0 : 1.0;
  const double d = (a / na - (sign / nb) * b).squaredNorm();
  return 0.5 * d * (2.0 - 0.5 * d);
}

// dMAC(psi, a)/da.
Eigen::VectorXd mac_gradient(const Eigen::VectorXd& psi, const Eigen::VectorXd& a) {
  const double pp = psi.squaredNorm(), aa = a.squaredNorm();
  if (pp == 0.0 || aa == 0.0) return Eigen::VectorXd::Zero(a.size());
  const double pa = psi.dot(a);
  return (2.0 * pa / (pp * aa)) * psi - (2.0 * pa * pa / (pp * aa * aa)) * a;
}

Eigen::VectorXd measured_shape(const MeasuredMode& mode) {
  return Eigen::Map<const Eigen::VectorXd>(mode.shape.data(),
                                           static_cast<Eigen::Index>(mode.shape.size()));
}

struct ModelModes {
  ModalBasis basis;                     // every mode of the dense model
  std::vector<std::string> words;       // Suspension::mode_characters
  std::vector<ModeCharacter> characters;
  Eigen::MatrixXd point_shapes;         // rows: shape points, columns: modes
};

ModelModes model_modes(const Suspension& suspension, const std::vector<std::string>& points) {
  ModelModes m;
  m.basis = solve_generalized_eigen(suspension.stiffness(), suspension.mass());
  m.words = suspension.mode_characters(m.basis.shapes);
  for (const std::string& word : m.words) {
    std::optional<ModeCharacter> c = parse_mode_character(word);
    if (!c) throw std::logic_error("suspension fit: model character \"" + word + "\" unreadable");
    if (c->ordinal == 0) c->ordinal = 1;
    m.characters.push_back(*c);
  }
  Eigen::MatrixXd selector(static_cast<Eigen::Index>(points.size()), suspension.dofs());
  for (std::size_t r = 0; r < points.size(); ++r)
    selector.row(static_cast<Eigen::Index>(r)) = suspension_shape_point(suspension, points[r]);
  m.point_shapes = selector * m.basis.shapes;
  return m;
}

std::vector<PairedMode> pair_modes(const MeasuredModes& measured, const ModelModes& model) {
  const int n_model = model.basis.modes();
  const int n_measured = static_cast<int>(measured.modes.size());
  std::vector<bool> claimed(static_cast<std::size_t>(n_model), false);
  std::vector<bool> paired(static_cast<std::size_t>(n_measured), false);
  std::vector<PairedMode> pairs(static_cast<std::size_t>(n_measured));
  const auto assign = [&](int i, int j, ModePairing how) {
    pairs[i].model_mode = j;
    pairs[i].pairing = how;
    claimed[j] = true;
    paired[i] = true;
  };

  // (1) by character.
  for (int i = 0; i < n_measured; ++i) {
    const MeasuredMode& mode = measured.modes[i];
    if (!mode.character) continue;
    int found = -1;
    for (int j = 0; j < n_model && found < 0; ++j)
      if (model.characters[j] == *mode.character) found = j;
    if (found < 0)
      throw std::runtime_error(measured.source + ": line " + std::to_string(mode.line) +
                               ": the model has no " + to_string(*mode.character) +
                               " mode among its " + std::to_string(n_model) + " modes");
    assign(i, found, ModePairing::kCharacter);
  }
  // (2) by MAC, greedily, each MAC weighted by the frequency ratio (<= 1) to break near-ties
  // among modes a few shape points do not tell apart.
  const int candidates = std::min(n_model, n_measured + kMacExtraModes);
  for (;;) {
    int best_i = -1, best_j = -1;
    double best = -1.0;
    for (int i = 0; i < n_measured; ++i) {
      if (paired[i] || measured.modes[i].shape.empty()) continue;
      const Eigen::VectorXd psi = measured_shape(measured.modes[i]);
      const double f = measured.modes[i].frequency_Hz;
      for (int j = 0; j < candidates; ++j) {
        if (claimed[j]) continue;
        const double fj = model.basis.frequency_Hz(j);
        const double value =
            mac(psi, model.point_shapes.col(j)) * std::min(f, fj) / std::max(f, fj);
        if (value > best) {
          best = value;
          best_i = i;
          best_j = j;
        }
      }
    }
    if (best_i < 0) break;
    assign(best_i, best_j, ModePairing::kMac);
  }
  // (3) by frequency order.
  std::vector<int> order;
  for (int i = 0; i < n_measured; ++i)
    if (!paired[i]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return measured.modes[a].frequency_Hz < measured.modes[b].frequency_Hz;
  });
  int next = 0;
  for (const int i : order) {
    while (next < n_model && claimed[next]) ++next;
    if (next == n_model)
      throw std::runtime_error(measured.source + ": more measured modes than the model's " +
                               std::to_string(n_model));
    assign(i, next, ModePairing::kFrequencyOrder);
  }

  for (int i = 0; i < n_measured; ++i) {
    const int j = pairs[i].model_mode;
    pairs[i].model_frequency_Hz = model.basis.frequency_Hz(j);
    pairs[i].model_character = model.words[j];
    pairs[i].mac = measured.modes[i].shape.empty()
                       ? std::numeric_limits<double>::quiet_NaN()
                       : mac(measured_shape(measured.modes[i]), model.point_shapes.col(j));
  }
  return pairs;
}

}  // namespace

const char* to_string(ModePairing pairing) {
  switch (pairing) {
    case ModePairing::kCharacter: return "character";
    case ModePairing::kMac: return "MAC";
    case ModePairing::kFrequencyOrder: return "frequency order";
  }
  return "?";
}

SuspensionFitObjective::SuspensionFitObjective(SuspensionParams start, MeasuredModes measured,
                                               std::vector<std::string> parameters,
                                               double regularization)
    : start_(std::move(start)),
      measured_(std::move(measured)),
      parameters_(std::move(parameters)),
      regularization_(regularization) {
  for (std::size_t k = 0; k < parameters_.size(); ++k) {
    start_.get(parameters_[k]);  // throws for an unknown name
    for (std::size_t l = 0; l < k; ++l)
      if (parameters_[l] == parameters_[k])
        throw std::invalid_argument("suspension fit: parameter " + parameters_[k] +
                                    " is listed twice");
  }
  if (!(std::isfinite(regularization_) && regularization_ >= 0.0))
    throw std::invalid_argument("suspension fit: regularization = " +
                                std::to_string(regularization_) + " must be finite and >= 0");
  if (measured_.modes.empty())
    throw std::invalid_argument(measured_.source + ": no measured modes");
  for (const MeasuredMode& mode : measured_.modes)
    if (!mode.shape.empty() && mode.shape.size() != measured_.shape_points.size())
      throw std::invalid_argument(measured_.source + ": line " + std::to_string(mode.line) +
                                  ": shape values do not match the shape points");
  const Suspension suspension(start_);
  for (const std::string& point : measured_.shape_points)
    suspension_shape_point(suspension, point);
  try {
    pair_modes(measured_, model_modes(suspension, measured_.shape_points));
  } catch (const std::runtime_error& error) {
    throw std::invalid_argument(error.what());
  }
}

Eigen::VectorXd SuspensionFitObjective::start_point() const {
  Eigen::VectorXd x(variables());
  for (int k = 0; k < variables(); ++k) x[k] = std::log(start_.get(parameters_[k]));
  return x;
}

SuspensionParams SuspensionFitObjective::params_at(const Eigen::VectorXd& x) const {
  if (x.size() != variables())
    throw std::invalid_argument("suspension fit: " + std::to_string(x.size()) +
                                " variables given, expected " + std::to_string(variables()));
  SuspensionParams p = start_;
  for (int k = 0; k < variables(); ++k) p.set(parameters_[k], std::exp(x[k]));
  return p;
}

FitEvaluation SuspensionFitObjective::evaluate(const Eigen::VectorXd& x) const {
  const SuspensionParams p = params_at(x);
  const Suspension suspension(p);
  const ModelModes model = model_modes(suspension, measured_.shape_points);
  const int n_measured = static_cast<int>(measured_.modes.size());
  const int n = variables();

  FitEvaluation e;
  e.pairs = pair_modes(measured_, model);
  e.gradient = Eigen::VectorXd::Zero(n);
  e.log_frequency_sensitivity.resize(n_measured, n);

  std::vector<Eigen::MatrixXd> dk, dm;
  for (const std::string& name : parameters_) {
    dk.push_back(suspension.stiffness_derivative(name));
    dm.push_back(suspension.mass_derivative(name));
  }
  const Eigen::MatrixXd& shapes = model.basis.shapes;
  const Eigen::VectorXd lambda = model.basis.omega_rad_per_s.array().square();

  for (int i = 0; i < n_measured; ++i) {
    const MeasuredMode& mode = measured_.modes[i];
    const PairedMode& pair = e.pairs[i];
    const int j = pair.model_mode;
    const Eigen::VectorXd phi = shapes.col(j);
    const double ratio = pair.model_frequency_Hz / mode.frequency_Hz;
    const double r = ratio - 1.0;
    e.frequency_misfit += mode.weight * r * r;

    Eigen::VectorXd mac_da;  // dMAC/d(point values)
    if (!mode.shape.empty()) {
      e.shape_misfit +=
          mode.weight * one_minus_mac(measured_shape(mode), model.point_shapes.col(j));
      mac_da = mac_gradient(measured_shape(mode), model.point_shapes.col(j));
    }
    for (int k = 0; k < n; ++k) {
      const double pk = p.get(parameters_[k]);
      const Eigen::VectorXd v = dk[k] * phi - lambda[j] * (dm[k] * phi);  // (dK - lambda dM) phi
      const double dlog_f = 0.5 * pk * phi.dot(v) / lambda[j];          // d ln f / d x_k
      e.log_frequency_sensitivity(i, k) = dlog_f;
      e.gradient[k] += 2.0 * mode.weight * r * ratio * dlog_f;
      if (mac_da.size() == 0) continue;
      // S dphi/dx_k by the modal expansion.
      Eigen::VectorXd c = shapes.transpose() * v;
      for (int l = 0; l < model.basis.modes(); ++l)
        c[l] = l == j ? -0.5 * phi.dot(dm[k] * phi) : c[l] / (lambda[j] - lambda[l]);
      const Eigen::VectorXd dpoints = pk * (model.point_shapes * c);
      e.gradient[k] -= mode.weight * mac_da.dot(dpoints);
    }
  }
  const Eigen::VectorXd dx = x - start_point();
  e.regularization = regularization_ * dx.squaredNorm();
  e.gradient += 2.0 * regularization_ * dx;
  e.objective = e.frequency_misfit + e.shape_misfit + e.regularization;
  return e;
}

}  // namespace opshock
