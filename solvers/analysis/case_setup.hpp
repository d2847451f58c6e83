#pragma once
// From the validated configuration to the models' own parameters: the one place where config
// keys meet model structs, so models stay independent of the file format.

#include "core/config.hpp"
#include "models/annular_plate.hpp"
#include "models/head_disk_contact.hpp"
#include "models/reynolds.hpp"
#include "models/shock_pulse.hpp"
#include "models/slider_geometry.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "models/suspension.hpp"
#include "solvers/newton_solver.hpp"

#include <string>

namespace opshock {

SliderGeometryParams slider_geometry_params(const Config& config);
AirProperties air_properties(const Config& config);
DiskMotion disk_motion(const Config& config);
ReynoldsOptions reynolds_options(const Config& config);
SuspensionStatics suspension_statics(const Config& config);
// The head-disk contact laws: the [contact] keys (summit statistics, composite modulus, glide
// height, coefficient of restitution, impact stiffness); the smoothing widths, the impact-speed
// floor and the quadrature are ContactParams' defaults.
ContactParams contact_params(const Config& config);

// Which Newton solves the options are for: the steady solves (flying attitude, fixed attitude)
// always take direct steps; the time steps of the shock run take solver.linear_iteration.
enum class NewtonUse { kSteady, kTimeStep };
// The [solver] Newton keys.
NewtonOptions newton_options(const Config& config, NewtonUse use = NewtonUse::kSteady);

// The steady air-bearing model of a configuration: its slider, its grid (config grid.nx x
// grid.ny cells, clustered and snapped to the ABS), air, disk motion and options.
struct AirBearingCase {
  SliderGeometry slider;
  ReynoldsModel reynolds;
  explicit AirBearingCase(const Config& config);
};

// The disk's annular plate: [disk] radii, thickness, material and radial element count.
AnnularPlateParams annular_plate_params(const Config& config);

// The built-in suspension model of a configuration: the [suspension] stiffness keys (the gimbal
// and dimple springs from pitch_stiffness_Nm_per_rad, roll_stiffness_Nm_per_rad and
// dimple_stiffness_N_per_m), the slider block of [slider]; geometry and mesh as
// SuspensionParams' defaults.
SuspensionParams suspension_params(const Config& config);
// The config key ("suspension.hinge_stiffness_Nm_per_rad") of a name of
// SuspensionParams::parameter_names(), e.g. for writing a fitted configuration. Throws
// std::invalid_argument for another name.
std::string suspension_parameter_key(const std::string& parameter_name);

// The configured shock pulse: shock.shape with shock.amplitude_G and shock.width_s, or, for
// shape "tabulated", the CSV table shock.table_file as it stands (its accelerations are in G;
// amplitude_G and width_s are not applied to it). Throws std::invalid_argument for a bad table.
ShockPulse shock_pulse(const Config& config);

}  // namespace opshock
