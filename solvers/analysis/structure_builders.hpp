#pragma once
// The case's structures as modal structures ready for the coupled system: the suspension
// (built-in model or imported modes, cut off, with their damping) with points slider_z,
// slider_pitch, slider_roll, dimple_z and load_beam_z@NAME for each load-beam point; and the
// disk's axisymmetric modes (spinning, cut off, damped) with points od_z (outer diameter) and
// the disk plane under the slider, plane_z, plane_pitch, plane_roll, resolved through the skew
// angle.

#include "models/annular_plate.hpp"
#include "models/modal_structure.hpp"
#include "models/suspension_contacts.hpp"
#include "solvers/analysis/suspension_modes.hpp"

#include <string>
#include <vector>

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

// A limiter: a tab of the flexure at (x_m, y_m) from the slider centre (slider frame) that
// catches on the load beam once the flexure hangs clearance_m below it there.
struct SuspensionLimiter {
  std::string name;
  double x_m = 0.0, y_m = 0.0;
  double clearance_m = 0.0;
  double stiffness_N_per_m = 0.0;
  double restitution = 1.0;
};

// The suspension's contacts of a run (models/suspension_contacts.hpp).
struct SuspensionContactsParams {
  // The dimple: unilateral (separation) or the modes' bilateral spring (reported as a contact
  // whose force may be negative; no dashpot, whatever dimple_restitution says).
  bool dimple_separation = false;
  double dimple_stiffness_N_per_m = 0.0;  // the modes' dimple spring (and the contact's)
  double dimple_restitution = 1.0;
  double preload_N = 0.0;       // the gram load the closed dimple carries at rest
  double slider_mass_kg = 0.0;  // the contacts' effective mass (their restitution's body)
  // Each needs the suspension's point "load_beam_z@NAME" (SuspensionModelParams's
  // load_beam_points).
  std::vector<SuspensionLimiter> limiters;
};

// The contacts on `suspension`'s points (slider_z, dimple_z, ...): the dimple first, then the
// limiters in their order. The modes must carry the dimple as a spring of
// params.dimple_stiffness_N_per_m (imported modes: the external FE's dimple stiffness), which
// the unilateral dimple takes off when it opens; modes with a rigid dimple are refused. Throws
// std::invalid_argument for a bad parameter.
SuspensionContacts suspension_contacts(const SuspensionContactsParams& params,
                                       const ModalStructure& suspension);

}  // namespace opshock
