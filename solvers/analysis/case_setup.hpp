#pragma once
// From the validated configuration to the option and parameter structs: the one translation
// unit where config keys meet the models, the drivers and the solvers. Everything below it
// takes the structs (as Ceres' flags -> Solver::Options -> Solve -> Summary), so the models,
// the solvers and the drivers stay independent of the file format, and no struct carries a
// default of its own for a value the key registry (core/config_schema.cpp) defines.

#include "core/config.hpp"
#include "models/annular_plate.hpp"
#include "models/head_disk_contact.hpp"
#include "models/reynolds.hpp"
#include "models/shock_pulse.hpp"
#include "models/slider_geometry.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "models/suspension.hpp"
#include "solvers/analysis/air_bearing_case.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/shock_run.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "solvers/analysis/suspension_modes.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "solvers/newton_solver.hpp"
#include "solvers/partitioned_step_solver.hpp"

#include <string>

namespace opshock {

// ----- The models' parameters -----------------------------------------------------------

SliderGeometryParams slider_geometry_params(const Config& config);
AirProperties air_properties(const Config& config);
DiskMotion disk_motion(const Config& config);
ReynoldsOptions reynolds_options(const Config& config);
// The slider, its grid (grid.nx x grid.ny cells), air, disk motion and Reynolds options.
AirBearingParams air_bearing_params(const Config& config);
SuspensionStatics suspension_statics(const Config& config);
// The head-disk contact laws: the [contact] keys (summit statistics, composite modulus, glide
// height, coefficient of restitution, impact stiffness); the smoothing widths, the impact-speed
// floor and the quadrature are ContactParams' own (not configuration keys).
ContactParams contact_params(const Config& config);

// The disk's annular plate: [disk] radii, thickness, material and radial element count.
AnnularPlateParams annular_plate_params(const Config& config);

// The built-in suspension model: the [suspension] stiffness keys (the gimbal and dimple springs
// from pitch_stiffness_Nm_per_rad, roll_stiffness_Nm_per_rad and dimple_stiffness_N_per_m) and
// the slider block of [slider]; geometry and mesh as SuspensionParams' own (not keys).
SuspensionParams suspension_params(const Config& config);
// The config key ("suspension.hinge_stiffness_Nm_per_rad") of a name of
// SuspensionParams::parameter_names(), e.g. for writing a fitted configuration. Throws
// std::invalid_argument for another name.
std::string suspension_parameter_key(const std::string& parameter_name);

// suspension.modal_damping_ratio and suspension.mode_cutoff_Hz.
SuspensionModeOptions suspension_mode_options(const Config& config);
// Where the shock run's suspension modes come from: suspension.modal_file, or the built-in
// model, with the mode options.
SuspensionModelParams suspension_model_params(const Config& config);
// The disk's modal structure: the plate spinning at operating.rpm, modes up to
// disk.mode_cutoff_Hz with disk.modal_damping_ratio, the disk plane at operating.radius_m
// resolved through operating.skew_deg.
DiskStructureParams disk_structure_params(const Config& config);

// The configured shock pulse: shock.shape with shock.amplitude_G and shock.width_s, or, for
// shape "tabulated", the CSV table shock.table_file as it stands (its accelerations are in G;
// amplitude_G and width_s are not applied to it). Throws std::invalid_argument for a bad table.
ShockPulse shock_pulse(const Config& config);

// The suspension's contacts: suspension.dimple_separation and dimple_restitution with the
// dimple's stiffness, the gram load it carries and the slider's mass.
SuspensionContactsParams suspension_contacts_params(const Config& config);

// Everything the shock run builds its models from.
ShockCase shock_case(const Config& config);

// Reads and checks the files a configuration refers to, before any computation: the shock
// table (shape "tabulated": a valid table, its accelerations within shock.amplitude_G's range,
// a pulse that starts before the run ends) and the imported suspension modes
// (suspension.modal_file). Throws ConfigError listing every problem, each naming its key and
// the file's own message (line and column). Also builds the suspension's contacts on its modes
// (a limiter behind the base plate, a rigid dimple in imported modes are refused here).
void check_referenced_files(const Config& config);

// ----- The solvers' options --------------------------------------------------------------

// The [solver] Newton keys of the steady solves (direct linear steps).
NewtonOptions newton_options(const Config& config);
// The steady flying solve: newton_options and SteadyOptions' continuation.
SteadyOptions steady_options(const Config& config);
// solver.partition_tolerance_m and solver.partition_max_iterations.
PartitionedOptions partitioned_options(const Config& config);
// solver.time_rtol, trapezoidal_weight, initial_step_s, max_step_s, min_step_s.
Bdf2Options bdf2_options(const Config& config);
// The shock run: the steady solve, the step's Newton (solver.time_step_residual_tolerance,
// solver.linear_iteration, the factorization kept across steps with
// solver.reuse_factorization), the coupling scheme and
// its partitioned options, the step control, solver.time_atol_m and shock.duration_s.
ShockRunOptions shock_run_options(const Config& config);

}  // namespace opshock
