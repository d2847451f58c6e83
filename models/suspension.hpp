#pragma once
// The built-in parametric suspension of the 1-inch drive (DESIGN.md 2.3): a frame model
// (models/frame_beam.hpp) of hinge, load beam and flexure, clamped at the base plate, with the
// slider as a rigid body on the gimbal. Linear about the loaded equilibrium; the preload, PSA
// and RSA are static terms of the slider's equations, not part of K.
//
//   x = 0        hinge_length    + load_beam_length       + flexure_length = dimple, slider
//   |== base ==|~~~ hinge ~~~|=========== load beam ===========|--- flexure ---o [slider]
//   clamped      EI/L, GJ/L      EI, GJ                          EI, GJ        dimple z spring,
//                                                                              gimbal pitch/roll
//
// Axes (DESIGN.md 1): the suspension lies along +x of the slider frame (base plate toward the
// slider's trailing edge), z normal to the disk pointing away from it, y = z x x. The base
// plate is rigid and clamped (its edge is the node at x = 0). The dimple sits over the slider
// centre; the slider's thickness offset below the flexure plane is neglected, so the slider
// centre's z, pitch and roll are its node's u_z, r_y and r_x (pitch > 0 raises the leading
// edge, roll > 0 the y > 0 side). The model keeps the out-of-plane DOFs (u_z, r_x, r_y) of
// every node: the in-plane ones of this planar structure are exactly decoupled from them and
// unexcited by a shock normal to the disk, and are eliminated.
//
// Mass: the strips' consistent mass and polar inertia, the slider's mass and pitch and roll
// inertia, and a small off-axis imbalance at the load-beam root (see SuspensionParams).
//
// K is linear in every stiffness parameter (SuspensionParams::parameter_names()), so
// dK/dp = K(that parameter = 1, every other stiffness = 0) exactly, and dM/dp = 0: the inverse
// tool's eigenvalue sensitivity is dlambda/dp = phi' (dK/dp) phi for a mass-normalized phi.

#include "models/frame_beam.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace opshock {

// SI throughout; the unit is in every name.
struct SuspensionParams {
  // Stiffness parameters, the ones the inverse tool fits (keys of the config's [suspension];
  // the gimbal and dimple are its pitch_, roll_ and dimple_stiffness keys). Hinge bending,
  // hinge torsion, load-beam bending and flexure torsion were tuned (Newton on log p with the
  // eigenvalue sensitivities) to the 1-inch suspension's reference modes (DESIGN.md 2.3) and
  // rounded to 3 digits: first bending 300 Hz (hinge and load beam), torsion 500 Hz (the load
  // beam rocking on the root's torsional compliance), second bending 2000 Hz (load beam),
  // flexure torsion 3000 Hz (slider roll on flexure and gimbal). The load beam's GJ is that of
  // a flat 1.2 mm x 50 um steel strip, the flexure's EI an effective value. All are effective
  // stiffnesses: a 500 Hz torsion needs a root torsional stiffness about 200 times below a flat
  // hinge's (the reference suspension's torsion likely includes its arm).
  // The values are the key registry's (core/config_schema.cpp; case_setup's suspension_params):
  // value-initialized they are zero and invalid.
  double hinge_stiffness_Nm_per_rad = 0.0;          // hinge bending, EI_y / hinge_length
  double hinge_torsion_stiffness_Nm_per_rad = 0.0;  // hinge torsion, GJ / hinge_length
  double load_beam_bending_stiffness_Nm2 = 0.0;     // EI_y of the load beam
  double load_beam_torsion_stiffness_Nm2 = 0.0;     // GJ of the load beam
  double flexure_bending_stiffness_Nm2 = 0.0;       // EI_y of the flexure tongue
  double flexure_torsion_stiffness_Nm2 = 0.0;       // GJ of the flexure tongue
  double dimple_stiffness_N_per_m = 0.0;            // flexure -> slider, vertical
  double gimbal_pitch_stiffness_Nm_per_rad = 0.0;   // flexure -> slider, about y
  double gimbal_roll_stiffness_Nm_per_rad = 0.0;    // flexure -> slider, about x

  // Geometry and material of the sections (stainless steel): masses and polar inertias follow
  // from density, width and thickness.
  double hinge_length_m = 0.5e-3;
  double hinge_width_m = 1.2e-3;
  double hinge_thickness_m = 25e-6;
  double load_beam_length_m = 8.5e-3;
  double load_beam_width_m = 1.2e-3;  // mean width of the tapered beam
  double load_beam_thickness_m = 50e-6;
  double flexure_length_m = 1.5e-3;
  double flexure_width_m = 0.5e-3;
  double flexure_thickness_m = 20e-6;
  double density_kg_per_m3 = 7900.0;
  // A lumped mass off the axis at the load-beam root (the trace tail leaving the suspension,
  // an asymmetric hinge cut-out): the asymmetry through which a vertical shock excites the
  // torsion mode and rolls the slider, as in the reference study's suspension response (roll
  // at the torsion modes). A symmetric suspension would not roll at all.
  double root_imbalance_mass_kg = 1.0e-7;
  double root_imbalance_offset_y_m = 0.5e-3;  // from the suspension's axis, toward +y

  // The slider, a rigid block: the [slider] keys (case_setup's suspension_params).
  double slider_length_m = 0.0;
  double slider_width_m = 0.0;
  double slider_thickness_m = 0.0;
  double slider_density_kg_per_m3 = 0.0;

  // Mesh: beam elements per section.
  int hinge_elements = 1;
  int load_beam_elements = 16;
  int flexure_elements = 4;

  // The stiffness parameters by name (the field names above), in declaration order.
  static const std::vector<std::string>& parameter_names();
  // Throw std::invalid_argument for a name not in parameter_names() (listing them).
  double get(const std::string& name) const;
  void set(const std::string& name, double value);

  // Rigid block about its centre: pitch about y m (L^2 + t^2) / 12, roll about x
  // m (W^2 + t^2) / 12 (as models/slider_geometry.hpp).
  double slider_mass_kg() const;
  double slider_pitch_inertia_kg_m2() const;
  double slider_roll_inertia_kg_m2() const;

  // Throws std::invalid_argument naming the first field that is not finite and > 0 (elements
  // >= 1).
  void validate() const;
};

// Where a mode's strain energy sits, by the parts of the structure.
enum class SuspensionModeFamily {
  kBending,         // hinge and load-beam bending
  kTorsion,         // hinge and load-beam torsion
  kFlexureBending,  // flexure bending, gimbal pitch, dimple
  kFlexureTorsion,  // flexure torsion, gimbal roll
};
const char* to_string(SuspensionModeFamily family);

// DOF indices (into K, M and mode shapes) of the points the shock run couples to.
struct SuspensionDofs {
  int slider_z = -1;      // slider centre, u_z
  int slider_pitch = -1;  // slider, r_y
  int slider_roll = -1;   // slider, r_x
  int dimple_z = -1;      // flexure end (dimple), u_z
};

class Suspension {
 public:
  // Validates the parameters and assembles K, M and every dK/dp.
  explicit Suspension(SuspensionParams params);

  const SuspensionParams& params() const { return params_; }
  const FrameModel& frame() const { return frame_; }
  int dofs() const { return static_cast<int>(stiffness_.rows()); }
  const SuspensionDofs& dof_indices() const { return dofs_; }
  // The weights over the model's DOFs of the load beam's z at (x_m, y_m) from the slider centre
  // (slider frame, x > 0 toward the trailing edge, along the suspension's +x): the beam's cubic
  // Hermite deflection and linear twist along the element holding it (u_z + y r_x), a rigid
  // extension of the flexure's end beyond the dimple. Throws std::invalid_argument for a point
  // behind the base plate or not finite.
  Eigen::RowVectorXd load_beam_z_weights(double x_m, double y_m) const;

  const Eigen::MatrixXd& stiffness() const { return stiffness_; }
  const Eigen::MatrixXd& mass() const { return mass_; }
  // dK/dp for a name of SuspensionParams::parameter_names() (exact; throws for another name).
  const Eigen::MatrixXd& stiffness_derivative(const std::string& name) const;
  // dM/dp: zero for every stiffness parameter (kept so the sensitivity formula reads whole).
  Eigen::MatrixXd mass_derivative(const std::string& name) const;

  // The base-excitation influence vector r: the DOFs of a rigid unit translation along z. With
  // u the displacement relative to the casing and a(t) the shock of DESIGN.md 1 (body force
  // +m a(t) z-hat), M u'' + K u = M r a(t); a mode's participation is phi' M r.
  const Eigen::VectorXd& base_influence() const { return base_influence_; }

  // Fraction of the strain energy phi' K phi of a mode that each stiffness parameter holds,
  // p phi' (dK/dp) phi / phi' K phi = d ln(lambda) / d ln(p), by name; they add up to 1 (K is
  // homogeneous of degree 1 in the parameters).
  std::map<std::string, double> strain_energy_fractions(const Eigen::VectorXd& shape) const;
  // The family holding the largest share of the mode's strain energy.
  SuspensionModeFamily mode_family(const Eigen::VectorXd& shape) const;
  // One word per mode of `shapes` (columns, ascending frequency): "first bending",
  // "first torsion", "second bending", "flexure torsion", "flexure bending", ...; bending and
  // torsion always carry their ordinal, the flexure families from their second mode on.
  std::vector<std::string> mode_characters(const Eigen::MatrixXd& shapes) const;

 private:
  SuspensionParams params_;
  FrameModel frame_;
  SuspensionDofs dofs_;
  int dimple_node_ = -1;  // the structure's nodes 0 .. dimple_node_ lie along +x in order
  Eigen::MatrixXd stiffness_, mass_;
  std::map<std::string, Eigen::MatrixXd> stiffness_derivatives_;
  Eigen::VectorXd base_influence_;
};

}  // namespace opshock
