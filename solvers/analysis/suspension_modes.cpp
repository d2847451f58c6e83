#include "solvers/analysis/suspension_modes.hpp"

#include "core/number_format.hpp"
#include "solvers/generalized_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace opshock {

void SuspensionModeOptions::validate() const {
  if (!(damping_ratio >= 0.0 && damping_ratio < 1.0))
    throw std::invalid_argument("SuspensionModeOptions: damping_ratio = " +
                                format_shortest(damping_ratio) + " is outside [0, 1)");
  if (!(std::isfinite(cutoff_Hz) && cutoff_Hz > 0.0))
    throw std::invalid_argument("SuspensionModeOptions: cutoff_Hz = " +
                                format_shortest(cutoff_Hz) + " must be finite and > 0");
}

SuspensionModes compute_suspension_modes(const Suspension& suspension,
                                         const SuspensionModeOptions& options) {
  options.validate();
  const ModalBasis all = solve_generalized_eigen(suspension.stiffness(), suspension.mass());
  const std::vector<std::string> characters = suspension.mode_characters(all.shapes);
  SuspensionModes result;
  result.basis = all.below(options.cutoff_Hz);
  for (int i = 0; i < result.basis.modes(); ++i)
    result.modes.push_back({result.basis.frequency_Hz(i), options.damping_ratio, characters[i]});
  result.participation_z =
      result.basis.shapes.transpose() * (suspension.mass() * suspension.base_influence());
  return result;
}

SuspensionModalData suspension_modal_data(const Suspension& suspension,
                                          const SuspensionModes& modes,
                                          const std::vector<LoadBeamPoint>& points) {
  const SuspensionDofs& dofs = suspension.dof_indices();
  SuspensionModalData data;
  data.source = "built-in suspension model";
  std::vector<Eigen::RowVectorXd> weights;
  for (const LoadBeamPoint& p : points) {
    data.load_beam_points.push_back(p.name);
    try {
      weights.push_back(suspension.load_beam_z_weights(p.x_m, p.y_m));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("limiter \"" + p.name + "\": " + e.what());
    }
  }
  for (int i = 0; i < modes.basis.modes(); ++i) {
    const auto shape = modes.basis.shapes.col(i);
    SuspensionModeData mode;
    mode.frequency_Hz = modes.modes[i].frequency_Hz;
    mode.damping_ratio = modes.modes[i].damping_ratio;
    mode.dimple_z = shape[dofs.dimple_z];
    mode.slider_z = shape[dofs.slider_z];
    mode.slider_pitch = shape[dofs.slider_pitch];
    mode.slider_roll = shape[dofs.slider_roll];
    mode.participation_z = modes.participation_z[i];
    for (const Eigen::RowVectorXd& w : weights) mode.load_beam_z.push_back(w.dot(shape));
    data.modes.push_back(mode);
  }
  return data;
}

SuspensionModalData suspension_modal_data(const SuspensionModelParams& params) {
  const SuspensionModeOptions& options = params.modes;
  if (params.modal_file.empty()) {
    const Suspension suspension(params.built_in);
    return suspension_modal_data(suspension, compute_suspension_modes(suspension, options),
                                 params.load_beam_points);
  }
  options.validate();
  SuspensionModalData data = read_suspension_modal_csv(params.modal_file);
  // The columns in the configuration's order: each point's, and no column of another name.
  std::vector<std::size_t> column_of;
  for (const LoadBeamPoint& p : params.load_beam_points) {
    const auto at = std::find(data.load_beam_points.begin(), data.load_beam_points.end(), p.name);
    if (at == data.load_beam_points.end())
      throw std::invalid_argument(params.modal_file + ": no column " + load_beam_column(p.name) +
                                  ", the load beam's z where limiter \"" + p.name + "\" acts");
    column_of.push_back(static_cast<std::size_t>(at - data.load_beam_points.begin()));
  }
  for (const std::string& name : data.load_beam_points)
    if (std::none_of(params.load_beam_points.begin(), params.load_beam_points.end(),
                     [&](const LoadBeamPoint& p) { return p.name == name; }))
      throw std::invalid_argument(params.modal_file + ": column " + load_beam_column(name) +
                                  " names no limiter of the configuration (suspension.limiters)");
  for (SuspensionModeData& mode : data.modes) {
    std::vector<double> ordered;
    for (const std::size_t c : column_of) ordered.push_back(mode.load_beam_z[c]);
    mode.load_beam_z = std::move(ordered);
  }
  data.load_beam_points.clear();
  for (const LoadBeamPoint& p : params.load_beam_points) data.load_beam_points.push_back(p.name);
  std::size_t kept = 0;
  while (kept < data.modes.size() && data.modes[kept].frequency_Hz <= options.cutoff_Hz) ++kept;
  data.modes.resize(kept);
  return data;
}

}  // namespace opshock
