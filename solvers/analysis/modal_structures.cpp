#include "solvers/analysis/modal_structures.hpp"

#include "models/disk_plane.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "solvers/analysis/disk_modes.hpp"
#include "solvers/analysis/suspension_modes.hpp"

#include <cmath>

namespace opshock {

ModalStructure suspension_modal_structure(const Config& config) {
  const SuspensionModalData data = suspension_modal_data(config);
  std::vector<ModalStructureMode> modes;
  Eigen::MatrixXd values(4, static_cast<Eigen::Index>(data.modes.size()));
  for (std::size_t k = 0; k < data.modes.size(); ++k) {
    const SuspensionModeData& m = data.modes[k];
    modes.push_back({2.0 * M_PI * m.frequency_Hz, m.damping_ratio, m.participation_z});
    values.col(static_cast<Eigen::Index>(k)) << m.slider_z, m.slider_pitch, m.slider_roll, m.dimple_z;
  }
  return ModalStructure(modes, values, {"slider_z", "slider_pitch", "slider_roll", "dimple_z"});
}

ModalStructure disk_modal_structure(const Config& config, double rpm, double disk_cutoff_Hz) {
  const AnnularPlate plate(annular_plate_params(config));
  const ModalBasis basis = disk_axisymmetric_basis(plate, rpm, disk_cutoff_Hz);
  const Eigen::VectorXd load = -plate.base_excitation_load();  // (M_full r)_free
  std::vector<ModalStructureMode> modes;
  std::vector<DiskModeAtSlider> at_slider;
  Eigen::MatrixXd values(4, basis.modes());
  const double r = config.operating.radius_m;
  for (int k = 0; k < basis.modes(); ++k) {
    const Eigen::VectorXd phi = basis.shapes.col(k);
    modes.push_back({basis.omega_rad_per_s[k], config.disk.modal_damping_ratio, phi.dot(load)});
    values(0, k) = plate.value_at(phi, plate.params().outer_radius_m);
    at_slider.push_back({plate.value_at(phi, r), plate.slope_at(phi, r), 0.0});
  }
  values.bottomRows(3) = disk_plane_matrix(at_slider, config.operating.skew_deg * M_PI / 180.0);
  return ModalStructure(modes, values, {"od_z", "plane_z", "plane_pitch", "plane_roll"});
}

}  // namespace opshock
