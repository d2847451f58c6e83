#pragma once
// The configuration's structures as modal structures ready for the coupled system: the
// suspension (built-in model or imported modes, cut off at suspension.mode_cutoff_Hz, with
// their damping) with points slider_z, slider_pitch, slider_roll, dimple_z; and the disk's
// axisymmetric modes (spinning at operating.rpm, cut off at disk_cutoff_Hz, damping
// disk.modal_damping_ratio) with points od_z (outer diameter) and the disk plane under the
// slider, plane_z, plane_pitch, plane_roll, resolved through operating.skew_deg.

#include "core/config.hpp"
#include "models/modal_structure.hpp"

namespace opshock {

ModalStructure suspension_modal_structure(const Config& config);
ModalStructure disk_modal_structure(const Config& config, double rpm, double disk_cutoff_Hz);

}  // namespace opshock
