#pragma once
// The case's structures as modal structures ready for the coupled system: the suspension
// (built-in model or imported modes, cut off, with their damping) with points slider_z,
// slider_pitch, slider_roll, dimple_z; and the disk's axisymmetric modes (spinning, cut off,
// damped) with points od_z (outer diameter) and the disk plane under the slider, plane_z,
// plane_pitch, plane_roll, resolved through the skew angle.

#include "models/annular_plate.hpp"
#include "models/modal_structure.hpp"
#include "solvers/analysis/suspension_modes.hpp"

namespace opshock {

struct DiskStructureParams {
  AnnularPlateParams plate;
  double rpm = 0.0;              // disk speed (rev/min), >= 0
  double cutoff_Hz = 0.0;        // highest axisymmetric mode kept (spinning frequency)
  double damping_ratio = 0.0;    // of every kept mode
  double slider_radius_m = 0.0;  // where the disk plane is taken
  double skew_rad = 0.0;         // disk tangential direction -> slider x-axis
};

ModalStructure suspension_modal_structure(const SuspensionModelParams& params);
ModalStructure disk_modal_structure(const DiskStructureParams& params);

}  // namespace opshock
