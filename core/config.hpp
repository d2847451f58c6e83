#pragma once
// The opshock configuration: plain data, SI units, the unit in every name. A run takes it
// from load_config(), which starts from the embedded default case (DESIGN.md 6), applies a
// TOML file and --set overrides, and validates the result before anything is computed.
//
// Every key's default, allowed values and one-line doc live in the key registry
// (core/config_schema.cpp), not here: a value-initialized Config is all zeros and invalid;
// default_config() is the default case.

#include "core/config_enums.hpp"
#include "core/config_error.hpp"
#include "core/polygon.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace opshock {

struct OperatingConfig {
  double rpm = 0.0;       // disk speed (rev/min)
  double radius_m = 0.0;  // radial position of the slider centre
  double skew_deg = 0.0;  // disk tangential direction -> slider x-axis
};

struct AirConfig {
  double viscosity_Pa_s = 0.0;
  double mean_free_path_m = 0.0;  // at ambient pressure
  double ambient_pressure_Pa = 0.0;
  SlipModel slip_model = SlipModel::kFukuiKaneko;
  bool shear_moments = false;  // include the shear stress's pitch and roll moments
};

// A point of a ramp's depth plane: the recess depth_m at (x_m, y_m), slider frame.
struct DepthPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double depth_m = 0.0;
};
inline bool operator==(const DepthPoint& a, const DepthPoint& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.depth_m == b.depth_m;
}

// One recess level of the air-bearing surface: the region covered by its polygons lies
// depth_m below the top (air-bearing) surface, or, for a ramp, at the depth of the plane
// through the three points of depth_plane. Layers apply in order; a later layer overrides an
// earlier one where they overlap. An edge of a polygon may carry a sloped wall (walls): the
// surface outside it falls along that wall profile instead of stepping down at once.
struct SurfaceLayer {
  std::string name;  // free label ("cavity", "shallow step"), may be empty
  double depth_m = 0.0;           // a constant step (when depth_plane is empty)
  std::vector<Polygon> polygons;  // slider frame: x in [0, length_m], y in [0, width_m]
  std::vector<DepthPoint> depth_plane{};  // empty, or three non-collinear points: a ramp
  // Empty (every edge vertical), or one list per polygon with one entry per edge (edge i from
  // vertex i to vertex i + 1): 0 a vertical edge, k >= 1 the wall profile slider.walls[k - 1].
  std::vector<std::vector<int>> walls{};
};
inline bool operator==(const SurfaceLayer& a, const SurfaceLayer& b) {
  return a.name == b.name && a.depth_m == b.depth_m && a.depth_plane == b.depth_plane &&
         a.polygons == b.polygons && a.walls == b.walls;
}
inline bool operator!=(const SurfaceLayer& a, const SurfaceLayer& b) { return !(a == b); }

// A sloped wall outside a layer's edge: at distance distances_m[i] from the edge (outward,
// increasing, the first >= 0) the surface lies depths_m[i] below the air-bearing surface,
// linear in between; the wall never lifts the surface above what the layers give there, nor
// above the layer it belongs to.
struct WallProfile {
  std::vector<double> distances_m;
  std::vector<double> depths_m;
};
inline bool operator==(const WallProfile& a, const WallProfile& b) {
  return a.distances_m == b.distances_m && a.depths_m == b.depths_m;
}
inline bool operator!=(const WallProfile& a, const WallProfile& b) { return !(a == b); }

// One [[suspension.limiters]] table: a tab of the flexure (the slider's side) that catches on
// the load beam when the flexure has hung `clearance_m` below it, at (x_m, y_m) from the slider
// centre in the slider frame (x > 0 toward the trailing edge).
struct LimiterConfig {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double clearance_m = 0.0;
  double stiffness_N_per_m = 0.0;
  double restitution = 1.0;
};
inline bool operator==(const LimiterConfig& a, const LimiterConfig& b) {
  return a.name == b.name && a.x_m == b.x_m && a.y_m == b.y_m && a.clearance_m == b.clearance_m &&
         a.stiffness_N_per_m == b.stiffness_N_per_m && a.restitution == b.restitution;
}
inline bool operator!=(const LimiterConfig& a, const LimiterConfig& b) { return !(a == b); }

struct SliderConfig {
  // A CML Air rail.dat design; when set it gives the size, layers, walls, taper, crown,
  // camber, twist and points of interest (core/rail_file.hpp), which the file then must not.
  std::string rail_file;
  double length_m = 0.0;  // leading edge (x = 0) to trailing edge (x = length_m)
  double width_m = 0.0;
  double thickness_m = 0.0;
  double density_kg_per_m3 = 0.0;  // mass and inertias derive from it and the dimensions
  double crown_m = 0.0;            // profile 4 crown (x/L)(1 - x/L), > 0 convex
  double camber_m = 0.0;           // profile 4 camber (y/W)(1 - y/W), > 0 convex
  double twist_m = 0.0;            // profile 4 twist (x/L - 1/2)(y/W - 1/2)
  // Leading-edge taper: recess taper_length_m * taper_angle_rad at x = 0 falling linearly to
  // 0 at x = taper_length_m, where deeper than the layers; taper_length_m = 0: none.
  double taper_length_m = 0.0;
  double taper_angle_rad = 0.0;
  double edge_blend_radius_m = 0.0;  // radius of the rounded edges the contact sees
  Point2D nominal_point_m;         // where the nominal fly height is measured
  std::vector<Point2D> points_of_interest_m;  // extra reported gaps (poi1_gap_m, ...)
  std::vector<SurfaceLayer> layers;
  std::vector<WallProfile> walls;  // the profiles SurfaceLayer::walls names, 1-based
};

struct GridConfig {
  int nx = 0;  // grid cells along x
  int ny = 0;  // grid cells along y
};

struct SuspensionConfig {
  double gram_load_N = 0.0;
  double load_offset_x_m = 0.0;  // load point (dimple) from the slider centre
  double load_offset_y_m = 0.0;
  double pitch_static_attitude_rad = 0.0;  // gimbal torque-free pitch (PSA)
  double roll_static_attitude_rad = 0.0;   // gimbal torque-free roll (RSA)
  double pitch_stiffness_Nm_per_rad = 0.0;
  double roll_stiffness_Nm_per_rad = 0.0;
  double dimple_stiffness_N_per_m = 0.0;
  bool dimple_separation = false;  // unilateral dimple (models/suspension_contacts.hpp)
  double dimple_restitution = 0.0;
  std::vector<LimiterConfig> limiters;  // none by default
  double modal_damping_ratio = 0.0;
  double mode_cutoff_Hz = 0.0;
  // Modal data imported from an external FE program (models/modal_import.hpp); empty: the
  // built-in parametric suspension (models/suspension.hpp), whose stiffness parameters follow
  // (the gimbal and dimple springs are the three stiffnesses above).
  std::string modal_file;
  double hinge_stiffness_Nm_per_rad = 0.0;
  double hinge_torsion_stiffness_Nm_per_rad = 0.0;
  double load_beam_bending_stiffness_Nm2 = 0.0;
  double load_beam_torsion_stiffness_Nm2 = 0.0;
  double flexure_bending_stiffness_Nm2 = 0.0;
  double flexure_torsion_stiffness_Nm2 = 0.0;
};

struct DiskConfig {
  double clamp_radius_m = 0.0;
  double outer_radius_m = 0.0;
  double thickness_m = 0.0;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
  double density_kg_per_m3 = 0.0;
  double modal_damping_ratio = 0.0;
  int max_nodal_diameters = 0;
  int elements = 0;  // radial Hermite elements
  double mode_cutoff_Hz = 0.0;  // highest disk mode kept in the shock run
};

struct ShockConfig {
  ShockShape shape = ShockShape::kHalfSine;
  double amplitude_G = 0.0;  // > 0 pulls the head away from the disk (DESIGN.md 1)
  double width_s = 0.0;
  std::string table_file;  // CSV of time (s), acceleration (G); used when shape is tabulated
  double duration_s = 0.0; // total simulated time
};

struct ContactConfig {
  double summit_height_std_m = 0.0;
  double summit_density_per_m2 = 0.0;
  double summit_radius_m = 0.0;
  double slider_youngs_modulus_Pa = 0.0;  // E' of the pair from both materials
  double slider_poisson_ratio = 0.0;
  double disk_youngs_modulus_Pa = 0.0;
  double disk_poisson_ratio = 0.0;
  double hardness_Pa = 0.0;  // of the softer surface: caps the contact pressure
  double glide_height_m = 0.0;
  double coefficient_of_restitution = 0.0;
  int patch_elements = 0;   // per direction of a contact patch
  int screening_cells = 0;  // along the slider's longer side
  // Floor of the flow's mean gap (Patir-Cheng average flow through the roughness of std
  // summit_height_std_m), as a multiple of that std.
  double min_mean_flow_gap_per_sigma = 0.0;
};

struct SolverConfig {
  LinearSolverKind linear_solver = LinearSolverKind::kUmfpack;
  CouplingScheme coupling = CouplingScheme::kMonolithic;
  double partition_tolerance_m = 0.0;  // partitioned coupling: attitude change to stop at
  int partition_max_iterations = 0;    // partitioned coupling: iterations before a step fails
  int newton_max_iterations = 0;
  double newton_residual_tolerance = 0.0;
  double newton_step_tolerance = 0.0;
  double time_step_residual_tolerance = 0.0;  // Newton of each time step of the shock run
  bool reuse_factorization = false;
  LinearIteration linear_iteration = LinearIteration::kDirect;  // how Newton's steps are solved
  int krylov_refactor_iterations = 0;  // kKrylov: GMRES iterations of a step before a refactor
  double trapezoidal_weight = 0.0;  // the trapezoidal rule's weight in the BDF2 derivative
  double time_rtol = 0.0;
  double time_atol_m = 0.0;
  double time_rtol_gap_cap_m = 0.0;  // the relative attitude's scale in the relative tolerance
  double initial_step_s = 0.0;
  double max_step_s = 0.0;
  double min_step_s = 0.0;
  int threads = 0;  // threads of one run; 0: the cores the process may use
};

struct Config {
  OperatingConfig operating;
  AirConfig air;
  SliderConfig slider;
  GridConfig grid;
  SuspensionConfig suspension;
  DiskConfig disk;
  ShockConfig shock;
  ContactConfig contact;
  SolverConfig solver;
};

// Key-by-key equality over the registry (exact, so a round trip must reproduce every bit).
bool operator==(const Config& a, const Config& b);
inline bool operator!=(const Config& a, const Config& b) { return !(a == b); }

// The embedded default case (valid).
Config default_config();

// Starts from default_config(), applies the TOML file at `path` (if any), then each override
// "section.key=value" in order (the value is TOML: 5400, "haversine", [1e-3, 3e-4]; a bare
// word is taken as a string for string and choice keys), and validates the result.
// A relative shock.table_file is made absolute: relative to the file's folder when the file
// sets it, to the working directory when --set does. The file may hold at most
// kConfigFile.max_bytes (core/input_file.hpp). Throws ConfigError.
Config load_config(const std::optional<std::filesystem::path>& path,
                   const std::vector<std::string>& overrides = {});

// As load_config, with the TOML text given directly; `source_name` names it in messages
// (e.g. "<stdin>"), and relative paths in it are relative to the working directory.
Config load_config_from_text(std::string_view toml_text, std::string_view source_name,
                             const std::vector<std::string>& overrides = {});

// Throws ConfigError listing every out-of-range value and every inconsistency between keys
// (sources are not known here, so messages say "configuration").
void validate_config(const Config& config);

// The configuration as a commented TOML file (every key preceded by its doc and allowed
// values) that load_config reads back to an equal Config. print-default prints
// config_to_toml(default_config()).
// A slider.rail_file's design is written out as the slider's keys with rail_file = "", so the
// text stands alone and reads back to the same Config but for rail_file.
std::string config_to_toml(const Config& config);
// One section of it, "[section]" and its keys with their comments, without the file's head.
std::string config_section_to_toml(const Config& config, std::string_view section);

// Writes config_to_toml(config) to `path` atomically (e.g. DIR/config.toml of a run).
void write_config_toml(const std::filesystem::path& path, const Config& config);

}  // namespace opshock
