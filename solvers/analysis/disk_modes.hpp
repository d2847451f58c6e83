#pragma once
// The modes of the spinning disk (DESIGN.md 2.4): for each nodal-diameter count n the
// generalized eigen solve of the annular plate's K (at rest) and K + Omega^2 K_g (spinning, in
// the rotating frame), and the axisymmetric modal basis of the shock run.

#include "core/modal_basis.hpp"
#include "models/annular_plate.hpp"

#include <vector>

namespace opshock {

// One (m, n) mode. For n > 0 it stands for the degenerate pair W(r) cos(n theta),
// W(r) sin(n theta), which spinning combine into waves travelling forward and backward; seen
// from the space-fixed slider they have frequencies f_spin + n f_rot and |f_spin - n f_rot|
// (f_rot = rpm / 60).
struct DiskMode {
  int n = 0;                            // nodal diameters
  int m = 0;                            // nodal circles: the mode's rank among those of its n
  double frequency_Hz = 0.0;            // at rest
  double frequency_spinning_Hz = 0.0;   // rotating frame, with centrifugal stiffening
  double forward_Hz = 0.0;              // f_spin + n f_rot (= f_spin for n = 0)
  double backward_Hz = 0.0;             // |f_spin - n f_rot| (= f_spin for n = 0)
  // Base-excitation participation phi' (M_full r)_free of the spinning mass-normalized shape
  // (kg^(1/2); AnnularPlate::base_excitation_load for the sign); 0 for n > 0, which an axial
  // shock does not excite.
  double participation = 0.0;
};

// Modes n = 0 .. max_nodal_diameters, the lowest modes_per_n of each, ordered by n then m.
// Throws std::invalid_argument for rpm < 0 or not finite, max_nodal_diameters < 0,
// modes_per_n < 1 or > plate.dofs().
std::vector<DiskMode> compute_disk_modes(const AnnularPlate& plate, double rpm,
                                         int max_nodal_diameters, int modes_per_n);

// The n = 0 modes spinning at rpm with frequency <= cutoff_Hz: mass-normalized shapes over the
// plate's free DOFs (their participation factors are -shapes' * plate.base_excitation_load()).
ModalBasis disk_axisymmetric_basis(const AnnularPlate& plate, double rpm, double cutoff_Hz);

// The plate's spinning modes of one n (all of them), for callers that need shapes of n > 0.
ModalBasis disk_spinning_basis(const AnnularPlate& plate, double rpm, int n);

}  // namespace opshock
