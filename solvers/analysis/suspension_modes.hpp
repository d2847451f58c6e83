#pragma once
// The modes of the suspension (DESIGN.md 2.3): the generalized eigen solve of the built-in
// model's K and M (models/suspension.hpp), cut off and damped for the modal reduction, each
// mode labelled with its character; and the modal data the shock run takes, from the built-in
// model or from an imported file (models/modal_import.hpp), through one path.

#include "core/modal_basis.hpp"
#include "models/modal_import.hpp"
#include "models/suspension.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace opshock {

struct SuspensionMode {
  double frequency_Hz = 0.0;
  double damping_ratio = 0.0;
  std::string character;  // "first bending", "first torsion", "flexure torsion", ...
};

// The configuration's values come from case_setup (suspension_mode_options); a
// value-initialized struct is invalid (a zero cut-off).
struct SuspensionModeOptions {
  double damping_ratio = 0.0;  // of every mode, in [0, 1)
  double cutoff_Hz = 0.0;      // modes above it are dropped, > 0
  // Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

struct SuspensionModes {
  ModalBasis basis;                   // the kept modes, shapes over the model's DOFs
  std::vector<SuspensionMode> modes;  // one per kept mode
  Eigen::VectorXd participation_z;    // phi' M r per kept mode (kg^1/2), r = the z translation
};

// All modes of the model with frequency <= options.cutoff_Hz, ascending. Characters are
// assigned over all modes before the cut, so ordinals do not depend on it.
SuspensionModes compute_suspension_modes(const Suspension& suspension,
                                         const SuspensionModeOptions& options);

// A point of the load beam the shock run needs (a limiter's load-beam side), by name, at
// (x_m, y_m) from the slider centre (slider frame).
struct LoadBeamPoint {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
};

// The kept modes seen from the slider: shape values at the dimple and slider DOFs, at the load
// beam's `points` (Suspension::load_beam_z_weights) and the participation, source "built-in
// suspension model".
SuspensionModalData suspension_modal_data(const Suspension& suspension,
                                          const SuspensionModes& modes,
                                          const std::vector<LoadBeamPoint>& points = {});

// Where the shock run's suspension modes come from.
struct SuspensionModelParams {
  std::string modal_file;    // imported modes (models/modal_import.hpp); empty: the built-in model
  SuspensionParams built_in;  // the built-in model, used when modal_file is empty
  SuspensionModeOptions modes;
  // Load-beam points the run needs: from the built-in model, or the modal file's
  // load_beam_z@NAME columns (each required, and no other such column).
  std::vector<LoadBeamPoint> load_beam_points;
};

// The suspension modes for the shock run: read from params.modal_file when it is set
// (std::invalid_argument for a bad file, or one without a column of params.load_beam_points or
// with a load_beam_z@ column of no such point), else computed from the built-in model; modes above
// params.modes.cutoff_Hz are dropped either way. The built-in model's modes get
// params.modes.damping_ratio, imported ones keep the file's.
SuspensionModalData suspension_modal_data(const SuspensionModelParams& params);

}  // namespace opshock
