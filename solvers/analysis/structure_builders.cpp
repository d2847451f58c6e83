#include "solvers/analysis/structure_builders.hpp"

#include "models/disk_plane.hpp"
#include "solvers/analysis/disk_modes.hpp"

#include <cmath>

namespace opshock {

ModalStructure suspension_modal_structure(const SuspensionModelParams& params) {
  const SuspensionModalData data = suspension_modal_data(params);
  std::vector<ModalStructureMode> modes;
  const Eigen::Index extra = static_cast<Eigen::Index>(data.load_beam_points.size());
  Eigen::MatrixXd values(4 + extra, static_cast<Eigen::Index>(data.modes.size()));
  for (std::size_t k = 0; k < data.modes.size(); ++k) {
    const SuspensionModeData& m = data.modes[k];
    const Eigen::Index col = static_cast<Eigen::Index>(k);
    modes.push_back({2.0 * M_PI * m.frequency_Hz, m.damping_ratio, m.participation_z});
    values.col(col).head(4) << m.slider_z, m.slider_pitch, m.slider_roll, m.dimple_z;
    for (Eigen::Index p = 0; p < extra; ++p)
      values(4 + p, col) = m.load_beam_z[static_cast<std::size_t>(p)];
  }
  std::vector<std::string> names{"slider_z", "slider_pitch", "slider_roll", "dimple_z"};
  for (const std::string& name : data.load_beam_points) names.push_back(load_beam_column(name));
  return ModalStructure(modes, values, names);
}

ModalStructure disk_modal_structure(const DiskStructureParams& params) {
  const AnnularPlate plate(params.plate);
  const ModalBasis basis = disk_axisymmetric_basis(plate, params.rpm, params.cutoff_Hz);
  const Eigen::VectorXd load = -plate.base_excitation_load();  // (M_full r)_free
  std::vector<ModalStructureMode> modes;
  std::vector<DiskModeAtSlider> at_slider;
  Eigen::MatrixXd values(4, basis.modes());
  const double r = params.slider_radius_m;
  for (int k = 0; k < basis.modes(); ++k) {
    const Eigen::VectorXd phi = basis.shapes.col(k);
    modes.push_back({basis.omega_rad_per_s[k], params.damping_ratio, phi.dot(load)});
    values(0, k) = plate.value_at(phi, plate.params().outer_radius_m);
    at_slider.push_back({plate.value_at(phi, r), plate.slope_at(phi, r), 0.0});
  }
  values.bottomRows(3) = disk_plane_matrix(at_slider, params.skew_rad);
  return ModalStructure(modes, values, {"od_z", "plane_z", "plane_pitch", "plane_roll"});
}

SuspensionContacts suspension_contacts(const SuspensionContactsParams& params,
                                       const ModalStructure& suspension) {
  std::vector<SuspensionContactParams> contacts;
  {
    // c = preload / k + u_slider_z - u_dimple_z: the modes' dimple spring joins these two DOFs.
    SuspensionContactParams dimple;
    dimple.unilateral = params.dimple_separation;
    dimple.name = "dimple";
    dimple.point_weights = {{suspension.point_index("slider_z"), 1.0},
                            {suspension.point_index("dimple_z"), -1.0}};
    dimple.stiffness_N_per_m = params.dimple_stiffness_N_per_m;
    dimple.closure_at_rest_m = params.preload_N / params.dimple_stiffness_N_per_m;
    // The bilateral dimple is the modes' linear spring and nothing else: no dashpot.
    dimple.restitution = params.dimple_separation ? params.dimple_restitution : 1.0;
    dimple.effective_mass_kg = params.slider_mass_kg;
    dimple.linear_stiffness_N_per_m = params.dimple_stiffness_N_per_m;
    contacts.push_back(std::move(dimple));
  }
  for (const SuspensionLimiter& l : params.limiters) {
    // c = (u_load_beam - u_slider) - clearance at (x, y), u_slider = z - pitch x + roll y.
    SuspensionContactParams limiter;
    limiter.name = "limiter " + l.name;
    limiter.point_weights = {{suspension.point_index(load_beam_column(l.name)), 1.0},
                             {suspension.point_index("slider_z"), -1.0},
                             {suspension.point_index("slider_pitch"), l.x_m},
                             {suspension.point_index("slider_roll"), -l.y_m}};
    limiter.closure_at_rest_m = -l.clearance_m;
    limiter.stiffness_N_per_m = l.stiffness_N_per_m;
    limiter.restitution = l.restitution;
    limiter.effective_mass_kg = params.slider_mass_kg;
    limiter.linear_stiffness_N_per_m = 0.0;
    contacts.push_back(std::move(limiter));
  }
  SuspensionContacts built(std::move(contacts), suspension.point_values());
  // Modes that never deform the dimple (an FE model whose dimple is rigid, dimple_z = slider_z
  // in every mode) cannot open it: refuse rather than let it silently stay shut.
  const Eigen::RowVectorXd& dimple_row = built.closure_row(0);
  const double scale = suspension.point_values().row(suspension.point_index("slider_z"))
                           .cwiseAbs()
                           .maxCoeff();
  if (params.dimple_separation && !(dimple_row.cwiseAbs().maxCoeff() > 1e-9 * scale))
    throw std::invalid_argument(
        "suspension: the modes do not deform the dimple (dimple_z equals slider_z in every "
        "mode: the FE model's dimple is rigid), so it cannot separate; export the modes with "
        "the dimple as a spring of suspension.dimple_stiffness_N_per_m, or set "
        "suspension.dimple_separation = false");
  return built;
}

}  // namespace opshock
