#include "models/suspension.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace opshock {
namespace {

struct NamedParameter {
  const char* name;
  double SuspensionParams::*field;
};

// The stiffness parameters; K is linear in each.
constexpr std::array<NamedParameter, 9> kStiffnessParameters = {{
    {"hinge_stiffness_Nm_per_rad", &SuspensionParams::hinge_stiffness_Nm_per_rad},
    {"hinge_torsion_stiffness_Nm_per_rad", &SuspensionParams::hinge_torsion_stiffness_Nm_per_rad},
    {"load_beam_bending_stiffness_Nm2", &SuspensionParams::load_beam_bending_stiffness_Nm2},
    {"load_beam_torsion_stiffness_Nm2", &SuspensionParams::load_beam_torsion_stiffness_Nm2},
    {"flexure_bending_stiffness_Nm2", &SuspensionParams::flexure_bending_stiffness_Nm2},
    {"flexure_torsion_stiffness_Nm2", &SuspensionParams::flexure_torsion_stiffness_Nm2},
    {"dimple_stiffness_N_per_m", &SuspensionParams::dimple_stiffness_N_per_m},
    {"gimbal_pitch_stiffness_Nm_per_rad", &SuspensionParams::gimbal_pitch_stiffness_Nm_per_rad},
    {"gimbal_roll_stiffness_Nm_per_rad", &SuspensionParams::gimbal_roll_stiffness_Nm_per_rad},
}};

const NamedParameter& find_parameter(const std::string& name) {
  for (const NamedParameter& p : kStiffnessParameters)
    if (name == p.name) return p;
  std::string known;
  for (const NamedParameter& p : kStiffnessParameters) known += std::string(" ") + p.name;
  throw std::invalid_argument("suspension: unknown stiffness parameter \"" + name +
                              "\"; known:" + known);
}

// Parameter groups of each mode family (strain energy), by name.
const std::vector<std::pair<SuspensionModeFamily, std::vector<std::string>>>& family_groups() {
  static const std::vector<std::pair<SuspensionModeFamily, std::vector<std::string>>> groups = {
      {SuspensionModeFamily::kBending,
       {"hinge_stiffness_Nm_per_rad", "load_beam_bending_stiffness_Nm2"}},
      {SuspensionModeFamily::kTorsion,
       {"hinge_torsion_stiffness_Nm_per_rad", "load_beam_torsion_stiffness_Nm2"}},
      {SuspensionModeFamily::kFlexureBending,
       {"flexure_bending_stiffness_Nm2", "gimbal_pitch_stiffness_Nm_per_rad",
        "dimple_stiffness_N_per_m"}},
      {SuspensionModeFamily::kFlexureTorsion,
       {"flexure_torsion_stiffness_Nm2", "gimbal_roll_stiffness_Nm_per_rad"}},
  };
  return groups;
}

// A uniform rectangular strip w x t: mass and polar inertia, with the model's out-of-plane
// bending and torsion stiffness (the in-plane DOFs are eliminated, so EA and EI_z are unused).
BeamSection strip_section(double width_m, double thickness_m, double density,
                          double bending_y_Nm2, double torsion_Nm2) {
  const double area = width_m * thickness_m;
  BeamSection s;
  s.bending_stiffness_y_Nm2 = bending_y_Nm2;
  s.torsion_stiffness_Nm2 = torsion_Nm2;
  s.mass_per_length_kg_per_m = density * area;
  s.polar_inertia_per_length_kg_m =
      density * area * (width_m * width_m + thickness_m * thickness_m) / 12.0;
  return s;
}

struct BuiltFrame {
  FrameModel frame;
  int dimple_node = -1;
  int slider_node = -1;
};

// The frame of `p`, with no validation: stiffness-only parameter sets (all but one stiffness
// zero) assemble the derivatives.
BuiltFrame build_frame(const SuspensionParams& p) {
  BuiltFrame built;
  FrameModel& frame = built.frame;
  int node = frame.add_node(Eigen::Vector3d::Zero());
  frame.fix_node(node);  // base plate edge
  double x = 0.0;
  const auto add_section = [&](double length, int count, const BeamSection& section) {
    for (int e = 0; e < count; ++e) {
      const int next = frame.add_node(Eigen::Vector3d(x + length * (e + 1) / count, 0.0, 0.0));
      frame.add_beam(node, next, section);
      node = next;
    }
    x += length;
  };
  add_section(p.hinge_length_m, p.hinge_elements,
              strip_section(p.hinge_width_m, p.hinge_thickness_m, p.density_kg_per_m3,
                            p.hinge_stiffness_Nm_per_rad * p.hinge_length_m,
                            p.hinge_torsion_stiffness_Nm_per_rad * p.hinge_length_m));
  frame.add_point_mass(node, p.root_imbalance_mass_kg, Eigen::Vector3d::Zero(),
                       Eigen::Vector3d(0.0, p.root_imbalance_offset_y_m, 0.0));
  add_section(p.load_beam_length_m, p.load_beam_elements,
              strip_section(p.load_beam_width_m, p.load_beam_thickness_m, p.density_kg_per_m3,
                            p.load_beam_bending_stiffness_Nm2,
                            p.load_beam_torsion_stiffness_Nm2));
  add_section(p.flexure_length_m, p.flexure_elements,
              strip_section(p.flexure_width_m, p.flexure_thickness_m, p.density_kg_per_m3,
                            p.flexure_bending_stiffness_Nm2,
                            p.flexure_torsion_stiffness_Nm2));
  built.dimple_node = node;
  const int slider = frame.add_node(frame.position_m(node));
  built.slider_node = slider;
  frame.add_spring(node, Dof::kUz, slider, Dof::kUz, p.dimple_stiffness_N_per_m);
  frame.add_spring(node, Dof::kRy, slider, Dof::kRy, p.gimbal_pitch_stiffness_Nm_per_rad);
  frame.add_spring(node, Dof::kRx, slider, Dof::kRx, p.gimbal_roll_stiffness_Nm_per_rad);
  // In-plane motion (u_x, u_y, r_z) is eliminated: in this planar model it is exactly decoupled
  // from the out-of-plane motion and a shock normal to the disk does not excite it, while its
  // stiff modes (up to ~50 MHz) would cost the low modes three orders of magnitude of
  // eigenvalue accuracy.
  for (int n = 1; n < frame.nodes(); ++n)
    for (const Dof dof : {Dof::kUx, Dof::kUy, Dof::kRz}) frame.fix(n, dof);
  frame.add_point_mass(slider, p.slider_mass_kg(),
                       Eigen::Vector3d(p.slider_roll_inertia_kg_m2(),
                                       p.slider_pitch_inertia_kg_m2(), 0.0));
  return built;
}

// p with every stiffness zero.
SuspensionParams without_stiffness(SuspensionParams p) {
  for (const NamedParameter& named : kStiffnessParameters) p.*(named.field) = 0.0;
  return p;
}

std::string ordinal(int n) {
  static const char* const words[] = {"first", "second", "third",   "fourth", "fifth",
                                      "sixth", "seventh", "eighth", "ninth",  "tenth"};
  if (n >= 1 && n <= 10) return words[n - 1];
  const int tens = n % 100, units = n % 10;
  const char* suffix = (tens >= 11 && tens <= 13) ? "th"
                       : units == 1               ? "st"
                       : units == 2               ? "nd"
                       : units == 3               ? "rd"
                                                  : "th";
  return std::to_string(n) + suffix;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// SuspensionParams
// ---------------------------------------------------------------------------------------

const std::vector<std::string>& SuspensionParams::parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const NamedParameter& p : kStiffnessParameters) n.emplace_back(p.name);
    return n;
  }();
  return names;
}

double SuspensionParams::get(const std::string& name) const {
  return this->*(find_parameter(name).field);
}

void SuspensionParams::set(const std::string& name, double value) {
  this->*(find_parameter(name).field) = value;
}

double SuspensionParams::slider_mass_kg() const {
  return slider_density_kg_per_m3 * slider_length_m * slider_width_m * slider_thickness_m;
}
double SuspensionParams::slider_pitch_inertia_kg_m2() const {
  return slider_mass_kg() *
         (slider_length_m * slider_length_m + slider_thickness_m * slider_thickness_m) / 12.0;
}
double SuspensionParams::slider_roll_inertia_kg_m2() const {
  return slider_mass_kg() *
         (slider_width_m * slider_width_m + slider_thickness_m * slider_thickness_m) / 12.0;
}

void SuspensionParams::validate() const {
  const std::pair<const char*, double> positive[] = {
      {"hinge_length_m", hinge_length_m},
      {"hinge_width_m", hinge_width_m},
      {"hinge_thickness_m", hinge_thickness_m},
      {"load_beam_length_m", load_beam_length_m},
      {"load_beam_width_m", load_beam_width_m},
      {"load_beam_thickness_m", load_beam_thickness_m},
      {"flexure_length_m", flexure_length_m},
      {"flexure_width_m", flexure_width_m},
      {"flexure_thickness_m", flexure_thickness_m},
      {"density_kg_per_m3", density_kg_per_m3},
      {"slider_length_m", slider_length_m},
      {"slider_width_m", slider_width_m},
      {"slider_thickness_m", slider_thickness_m},
      {"slider_density_kg_per_m3", slider_density_kg_per_m3},
  };
  const auto check = [](const char* name, double value) {
    if (!(std::isfinite(value) && value > 0.0))
      throw std::invalid_argument(std::string("suspension: ") + name + " = " +
                                  std::to_string(value) + " must be finite and > 0");
  };
  for (const NamedParameter& p : kStiffnessParameters) check(p.name, this->*(p.field));
  for (const auto& [name, value] : positive) check(name, value);
  if (!(std::isfinite(root_imbalance_mass_kg) && root_imbalance_mass_kg >= 0.0))
    throw std::invalid_argument("suspension: root_imbalance_mass_kg = " +
                                std::to_string(root_imbalance_mass_kg) +
                                " must be finite and >= 0");
  if (!std::isfinite(root_imbalance_offset_y_m))
    throw std::invalid_argument("suspension: root_imbalance_offset_y_m must be finite");
  const std::pair<const char*, int> counts[] = {{"hinge_elements", hinge_elements},
                                                {"load_beam_elements", load_beam_elements},
                                                {"flexure_elements", flexure_elements}};
  for (const auto& [name, count] : counts)
    if (count < 1)
      throw std::invalid_argument(std::string("suspension: ") + name + " = " +
                                  std::to_string(count) + " must be >= 1");
}

const char* to_string(SuspensionModeFamily family) {
  switch (family) {
    case SuspensionModeFamily::kBending: return "bending";
    case SuspensionModeFamily::kTorsion: return "torsion";
    case SuspensionModeFamily::kFlexureBending: return "flexure bending";
    case SuspensionModeFamily::kFlexureTorsion: return "flexure torsion";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------
// Suspension
// ---------------------------------------------------------------------------------------

Suspension::Suspension(SuspensionParams params) : params_(std::move(params)) {
  params_.validate();
  BuiltFrame built = build_frame(params_);
  frame_ = std::move(built.frame);
  dofs_.slider_z = frame_.dof_index(built.slider_node, Dof::kUz);
  dofs_.slider_pitch = frame_.dof_index(built.slider_node, Dof::kRy);
  dofs_.slider_roll = frame_.dof_index(built.slider_node, Dof::kRx);
  dofs_.dimple_z = frame_.dof_index(built.dimple_node, Dof::kUz);
  dimple_node_ = built.dimple_node;
  stiffness_ = frame_.stiffness();
  mass_ = frame_.mass();
  base_influence_ = frame_.rigid_translation(Eigen::Vector3d::UnitZ());

  const SuspensionParams zero = without_stiffness(params_);
  for (const NamedParameter& named : kStiffnessParameters) {
    SuspensionParams unit = zero;
    unit.*(named.field) = 1.0;
    stiffness_derivatives_.emplace(named.name, build_frame(unit).frame.stiffness());
  }
}

Eigen::RowVectorXd Suspension::load_beam_z_weights(double x_m, double y_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m))
    throw std::invalid_argument("suspension: a load-beam point must be finite");
  const double x_dimple = frame_.position_m(dimple_node_).x();
  const double at = x_dimple + x_m;
  if (at < 0.0)
    throw std::invalid_argument("suspension: a load-beam point " + std::to_string(x_m * 1e3) +
                                " mm from the slider centre lies behind the base plate, " +
                                std::to_string(x_dimple * 1e3) + " mm from it");
  Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(dofs());
  const auto add = [&](int node, Dof dof, double value) {
    const int i = frame_.dof_index(node, dof);
    if (i >= 0) w[i] += value;  // the clamped base's DOFs are not in the model
  };
  if (at >= x_dimple) {
    const double d = at - x_dimple;  // u_z - d r_y: r_y = -du_z/dx
    add(dimple_node_, Dof::kUz, 1.0);
    add(dimple_node_, Dof::kRy, -d);
    add(dimple_node_, Dof::kRx, y_m);
    return w;
  }
  int a = 0;
  while (frame_.position_m(a + 1).x() <= at) ++a;
  const int b = a + 1;
  const double length = frame_.position_m(b).x() - frame_.position_m(a).x();
  const double s = (at - frame_.position_m(a).x()) / length;
  // Hermite shape functions of u(s) from u and du/dx = -r_y at both ends.
  const double n1 = 1.0 - 3.0 * s * s + 2.0 * s * s * s, n2 = s - 2.0 * s * s + s * s * s;
  const double n3 = 3.0 * s * s - 2.0 * s * s * s, n4 = -s * s + s * s * s;
  add(a, Dof::kUz, n1);
  add(a, Dof::kRy, -n2 * length);
  add(b, Dof::kUz, n3);
  add(b, Dof::kRy, -n4 * length);
  add(a, Dof::kRx, (1.0 - s) * y_m);
  add(b, Dof::kRx, s * y_m);
  return w;
}

const Eigen::MatrixXd& Suspension::stiffness_derivative(const std::string& name) const {
  return stiffness_derivatives_.at(find_parameter(name).name);
}

Eigen::MatrixXd Suspension::mass_derivative(const std::string& name) const {
  find_parameter(name);
  return Eigen::MatrixXd::Zero(dofs(), dofs());
}

std::map<std::string, double> Suspension::strain_energy_fractions(
    const Eigen::VectorXd& shape) const {
  const double total = shape.dot(stiffness_ * shape);
  std::map<std::string, double> fractions;
  for (const NamedParameter& named : kStiffnessParameters)
    fractions[named.name] = params_.*(named.field) *
                            shape.dot(stiffness_derivatives_.at(named.name) * shape) / total;
  return fractions;
}

SuspensionModeFamily Suspension::mode_family(const Eigen::VectorXd& shape) const {
  const std::map<std::string, double> fractions = strain_energy_fractions(shape);
  SuspensionModeFamily best = SuspensionModeFamily::kBending;
  double best_energy = -1.0;
  for (const auto& [family, names] : family_groups()) {
    double energy = 0.0;
    for (const std::string& name : names) energy += fractions.at(name);
    if (energy > best_energy) {
      best = family;
      best_energy = energy;
    }
  }
  return best;
}

std::vector<std::string> Suspension::mode_characters(const Eigen::MatrixXd& shapes) const {
  std::map<SuspensionModeFamily, int> seen;
  std::vector<std::string> characters;
  for (Eigen::Index i = 0; i < shapes.cols(); ++i) {
    const SuspensionModeFamily family = mode_family(shapes.col(i));
    const int n = ++seen[family];
    const bool always_ordinal =
        family == SuspensionModeFamily::kBending || family == SuspensionModeFamily::kTorsion;
    characters.push_back(always_ordinal || n > 1 ? ordinal(n) + " " + to_string(family)
                                                 : std::string(to_string(family)));
  }
  return characters;
}

}  // namespace opshock
