#include "core/config_schema.hpp"

#include "core/number_format.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace opshock {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// The default air-bearing surface: a negative-pressure femto slider (0.85 x 0.70 mm) for the
// 1-inch drive of DESIGN.md 6. Layers apply in order, later over earlier; depths below the
// top (air-bearing) surface. The first layer covers the whole slider, so no area is implicit.
// ---------------------------------------------------------------------------------------

Polygon rectangle_m(double x_min, double x_max, double y_min, double y_max) {
  return {{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}};
}

std::vector<SurfaceLayer> default_surface_layers() {
  // A negative-pressure femto ABS (0.85 x 0.70 mm): a leading step and a front pad across the
  // width, side rails, a sub-ambient cavity behind them, a trailing pad with its step at the
  // trailing-edge centre. At 3600 rpm, r = 10 mm, 1.5 gf it flies 9.9 nm at the trailing-edge
  // centre with pitch 131 urad and -3.7 mN of suction on the default 128 x 112 grid (9.8 nm on
  // 256 x 224); docs/validation.md has its grid convergence.
  return {
      {"cavity", 2.3e-6, {rectangle_m(0.0, 0.85e-3, 0.0, 0.70e-3)}},
      {"shallow step",
       0.18e-6,
       {
           rectangle_m(0.0, 0.25e-3, 0.0, 0.70e-3),          // leading step, full width
           rectangle_m(0.25e-3, 0.55e-3, 0.0, 0.08e-3),      // side rail, y = 0 side
           rectangle_m(0.25e-3, 0.55e-3, 0.62e-3, 0.70e-3),  // side rail, y = W side
           rectangle_m(0.62e-3, 0.71e-3, 0.22e-3, 0.48e-3),  // trailing step
       }},
      {"air-bearing surface",
       0.0,
       {
           rectangle_m(0.05e-3, 0.25e-3, 0.03e-3, 0.67e-3),  // front pad
           rectangle_m(0.71e-3, 0.85e-3, 0.25e-3, 0.45e-3),  // trailing pad
       }},
  };
}

// ---------------------------------------------------------------------------------------
// Conversions between a field and its ConfigValue.
// ---------------------------------------------------------------------------------------

ConfigValue to_value(double v) { return v; }
ConfigValue to_value(int v) { return std::int64_t{v}; }
ConfigValue to_value(bool v) { return v; }
ConfigValue to_value(const std::string& v) { return v; }
ConfigValue to_value(const Point2D& v) { return v; }
ConfigValue to_value(const std::vector<SurfaceLayer>& v) { return v; }
ConfigValue to_value(const std::vector<WallProfile>& v) { return v; }
ConfigValue to_value(const std::vector<Point2D>& v) { return v; }
ConfigValue to_value(const std::vector<LimiterConfig>& v) { return v; }
template <class Enum, class = decltype(EnumValues<Enum>::all)>
ConfigValue to_value(Enum v) {
  return to_string(v);
}

void from_value(const ConfigValue& v, double& out) { out = std::get<double>(v); }
void from_value(const ConfigValue& v, int& out) {
  out = static_cast<int>(std::get<std::int64_t>(v));
}
void from_value(const ConfigValue& v, bool& out) { out = std::get<bool>(v); }
void from_value(const ConfigValue& v, std::string& out) { out = std::get<std::string>(v); }
void from_value(const ConfigValue& v, Point2D& out) { out = std::get<Point2D>(v); }
void from_value(const ConfigValue& v, std::vector<SurfaceLayer>& out) {
  out = std::get<std::vector<SurfaceLayer>>(v);
}
void from_value(const ConfigValue& v, std::vector<WallProfile>& out) {
  out = std::get<std::vector<WallProfile>>(v);
}
void from_value(const ConfigValue& v, std::vector<LimiterConfig>& out) {
  out = std::get<std::vector<LimiterConfig>>(v);
}
void from_value(const ConfigValue& v, std::vector<Point2D>& out) {
  out = std::get<std::vector<Point2D>>(v);
}
template <class Enum, class = decltype(EnumValues<Enum>::all)>
void from_value(const ConfigValue& v, Enum& out) {
  out = *enum_from_string<Enum>(std::get<std::string>(v));
}

template <class Section, class Field>
KeySpec bind_key(std::string_view section, std::string_view key, Section Config::*section_member,
                 Field Section::*field_member, ValueType type, ConfigValue default_value,
                 NumberRange range, std::string_view doc) {
  KeySpec spec{section, key, type, std::move(default_value), range, {}, doc, {}, {}};
  spec.get = [section_member, field_member](const Config& config) {
    return to_value((config.*section_member).*field_member);
  };
  spec.set = [section_member, field_member](Config& config, const ConfigValue& value) {
    from_value(value, (config.*section_member).*field_member);
  };
  return spec;
}

// ---------------------------------------------------------------------------------------
// One constructor per value type; OPSHOCK_FIELD(section, key) names a field once and gives
// its section name, key name and member pointers.
// ---------------------------------------------------------------------------------------

#define OPSHOCK_FIELD(section, key) \
  #section, #key, &Config::section, &decltype(Config::section)::key

constexpr NumberRange kAnyNumber{-kInf, kInf};
constexpr NumberRange closed(double min, double max) { return {min, max, false, false}; }
constexpr NumberRange left_open(double min, double max) { return {min, max, true, false}; }
constexpr NumberRange right_open(double min, double max) { return {min, max, false, true}; }
constexpr NumberRange open(double min, double max) { return {min, max, true, true}; }
constexpr NumberRange at_least(double min) { return {min, kInf, false, false}; }

template <class S>
KeySpec real(std::string_view s, std::string_view k, S Config::*sm, double S::*fm, double def,
             NumberRange range, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kReal, def, range, doc);
}
template <class S>
KeySpec integer(std::string_view s, std::string_view k, S Config::*sm, int S::*fm, int def,
                NumberRange range, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kInteger, std::int64_t{def}, range, doc);
}
template <class S>
KeySpec boolean(std::string_view s, std::string_view k, S Config::*sm, bool S::*fm, bool def,
                std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kBoolean, def, kAnyNumber, doc);
}
template <class S>
KeySpec path(std::string_view s, std::string_view k, S Config::*sm, std::string S::*fm,
             std::string def, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kPath, std::move(def), kAnyNumber, doc);
}
template <class S, class Enum>
KeySpec choice(std::string_view s, std::string_view k, S Config::*sm, Enum S::*fm, Enum def,
               std::string_view doc) {
  KeySpec spec = bind_key(s, k, sm, fm, ValueType::kChoice, to_string(def), kAnyNumber, doc);
  for (const Enum value : EnumValues<Enum>::all) spec.choices.push_back(to_string(value));
  return spec;
}
template <class S>
KeySpec point(std::string_view s, std::string_view k, S Config::*sm, Point2D S::*fm, Point2D def,
              std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kPoint, def, kAnyNumber, doc);
}
template <class S>
KeySpec layers(std::string_view s, std::string_view k, S Config::*sm,
               std::vector<SurfaceLayer> S::*fm, std::vector<SurfaceLayer> def,
               std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kLayers, std::move(def), kAnyNumber, doc);
}
template <class S>
KeySpec walls(std::string_view s, std::string_view k, S Config::*sm,
              std::vector<WallProfile> S::*fm, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kWalls, std::vector<WallProfile>{}, kAnyNumber, doc);
}
template <class S>
KeySpec limiters(std::string_view s, std::string_view k, S Config::*sm,
                 std::vector<LimiterConfig> S::*fm, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kLimiters, std::vector<LimiterConfig>{}, kAnyNumber,
                  doc);
}
template <class S>
KeySpec points(std::string_view s, std::string_view k, S Config::*sm,
               std::vector<Point2D> S::*fm, std::string_view doc) {
  return bind_key(s, k, sm, fm, ValueType::kPoints, std::vector<Point2D>{}, kAnyNumber, doc);
}

// ---------------------------------------------------------------------------------------
// The registry: every key of the configuration, its default (the embedded default case of
// DESIGN.md 6, a 1-inch drive with a femto slider), allowed values and doc. Upper bounds are
// generous physical limits that catch wrong units (a length in mm, a speed in rad/s).
// ---------------------------------------------------------------------------------------

std::vector<KeySpec> build_keys() {
  std::vector<KeySpec> keys = {
      // [operating]
      // The physical scales' floors (rpm, pressure, densities, pulse width, duration, summit
      // heights) refuse values far below any drive's, whose computation would fail on them (a
      // non-finite residual at 1e-300 Pa, an eigen solve at 1e-300 kg/m^3).
      real(OPSHOCK_FIELD(operating, rpm), 3600.0, closed(1.0, 30000.0),
           "disk rotational speed (rev/min)"),
      real(OPSHOCK_FIELD(operating, radius_m), 10e-3, left_open(0.0, 0.1),
           "radial position of the slider centre (m), between disk.clamp_radius_m and "
           "disk.outer_radius_m"),
      real(OPSHOCK_FIELD(operating, skew_deg), 0.0, closed(-45.0, 45.0),
           "skew angle from the disk's tangential direction to the slider x-axis (degrees)"),

      // [air]
      real(OPSHOCK_FIELD(air, viscosity_Pa_s), 1.806e-5, left_open(0.0, 1e-3),
           "dynamic viscosity of the air (Pa s)"),
      real(OPSHOCK_FIELD(air, mean_free_path_m), 63.5e-9, left_open(0.0, 1e-6),
           "molecular mean free path at the ambient pressure (m)"),
      real(OPSHOCK_FIELD(air, ambient_pressure_Pa), 101325.0, closed(1.0, 1e7),
           "ambient pressure, also at the slider's edges (Pa)"),
      choice(OPSHOCK_FIELD(air, slip_model), SlipModel::kFukuiKaneko,
             "rarefaction flow factor of the Reynolds equation"),
      boolean(OPSHOCK_FIELD(air, shear_moments), true,
              "include the pitch and roll moments of the air's shear stress on the ABS about "
              "the load point, a slider thickness above it"),

      // [slider]
      path(OPSHOCK_FIELD(slider, rail_file), "",
           "CML Air rail.dat design (the format of CML Air / Quick4): gives length_m, width_m, "
           "thickness_m, crown_m, camber_m, twist_m, taper_length_m, taper_angle_rad, "
           "points_of_interest_m, the layers and the walls, none of which may then be set; "
           "\"\" for none; relative to this file's folder; `opshock import-rail` prints it as "
           "TOML"),
      real(OPSHOCK_FIELD(slider, length_m), 0.85e-3, left_open(0.0, 10e-3),
           "slider length, leading edge (x = 0) to trailing edge (m)"),
      real(OPSHOCK_FIELD(slider, width_m), 0.70e-3, left_open(0.0, 10e-3),
           "slider width (m)"),
      real(OPSHOCK_FIELD(slider, thickness_m), 0.23e-3, left_open(0.0, 10e-3),
           "slider thickness, air-bearing surface to the load point (m)"),
      real(OPSHOCK_FIELD(slider, density_kg_per_m3), 4250.0, closed(1.0, 30000.0),
           "slider density (kg/m^3), AlTiC; mass and inertias follow from it and the size"),
      real(OPSHOCK_FIELD(slider, crown_m), 25e-9, closed(-1e-6, 1e-6),
           "crown, profile 4 crown (x/L)(1 - x/L), > 0 convex (m)"),
      real(OPSHOCK_FIELD(slider, camber_m), 2.5e-9, closed(-1e-6, 1e-6),
           "camber, profile 4 camber (y/W)(1 - y/W), > 0 convex (m)"),
      real(OPSHOCK_FIELD(slider, twist_m), 0.0, closed(-1e-6, 1e-6),
           "twist, profile 4 twist (x/L - 1/2)(y/W - 1/2) (m)"),
      real(OPSHOCK_FIELD(slider, taper_length_m), 0.0, closed(0.0, 10e-3),
           "leading-edge taper length (m): the recess taper_length_m * taper_angle_rad at x = 0 "
           "falls linearly to 0 at x = taper_length_m, where deeper than the layers; 0: no "
           "taper"),
      real(OPSHOCK_FIELD(slider, taper_angle_rad), 0.0, right_open(0.0, 0.5 * M_PI),
           "leading-edge taper angle (rad); > 0 exactly when taper_length_m > 0"),
      // Blended (rounded) ABS edges: lapping and burnish round the slider's edges and corners
      // (Suk and Gillis, J. Tribol. 120, 1998); 5 um is our choice within the micrometre
      // range, not a measured value of a product.
      real(OPSHOCK_FIELD(slider, edge_blend_radius_m), 5e-6, closed(0.0, 1e-3),
           "radius of the blended edges and corners of the slider and of every recess, as the "
           "head-disk contact sees them; 0: sharp (m)"),
      point(OPSHOCK_FIELD(slider, nominal_point_m), Point2D{0.85e-3, 0.35e-3},
            "[x, y] of the nominal fly-height point (read/write element) in the slider frame "
            "(m), on the slider; default the trailing-edge centre"),
      points(OPSHOCK_FIELD(slider, points_of_interest_m),
             "[[x, y], ...] points on the slider (m) whose gaps are reported besides the "
             "nominal point's (steady.json, history.csv poi1_gap_m, ...)"),
      layers(OPSHOCK_FIELD(slider, layers), default_surface_layers(),
             "air-bearing surface: recess layers applied in order, a later layer overriding "
             "an earlier one where they overlap; area no layer covers is at depth 0"),
      walls(OPSHOCK_FIELD(slider, walls),
            "sloped-wall profiles, named by a layer's walls (1 the first): outside such an "
            "edge the surface falls along the profile instead of stepping at once, mitred at "
            "the corners, never above the layer itself nor above what the layers give there"),

      // [grid]
      integer(OPSHOCK_FIELD(grid, nx), 128, closed(8, 4096),
              "air-bearing grid cells along the slider length x"),
      integer(OPSHOCK_FIELD(grid, ny), 112, closed(8, 4096),
              "air-bearing grid cells across the slider width y"),

      // [suspension]
      real(OPSHOCK_FIELD(suspension, gram_load_N), 0.014709975, closed(0.0, 1.0),
           "suspension preload on the slider (N); 0.014709975 N = 1.5 gf"),
      real(OPSHOCK_FIELD(suspension, load_offset_x_m), 0.0, closed(-10e-3, 10e-3),
           "x offset of the load point (dimple) from the slider centre, > 0 toward the "
           "trailing edge (m)"),
      real(OPSHOCK_FIELD(suspension, load_offset_y_m), 0.0, closed(-10e-3, 10e-3),
           "y offset of the load point (dimple) from the slider centre (m)"),
      real(OPSHOCK_FIELD(suspension, pitch_static_attitude_rad), 0.0, closed(-0.1, 0.1),
           "pitch static attitude: pitch at which the gimbal exerts no torque (rad)"),
      real(OPSHOCK_FIELD(suspension, roll_static_attitude_rad), 0.0, closed(-0.1, 0.1),
           "roll static attitude: roll at which the gimbal exerts no torque (rad)"),
      real(OPSHOCK_FIELD(suspension, pitch_stiffness_Nm_per_rad), 4.0e-5, left_open(0.0, 1.0),
           "gimbal pitch stiffness (N m/rad); 4.0e-5 = 0.7 uN m/deg, a femto flexure"),
      real(OPSHOCK_FIELD(suspension, roll_stiffness_Nm_per_rad), 4.0e-5, left_open(0.0, 1.0),
           "gimbal roll stiffness (N m/rad)"),
      real(OPSHOCK_FIELD(suspension, dimple_stiffness_N_per_m), 5e5, left_open(0.0, 1e10),
           "vertical stiffness of the dimple between load beam and flexure (N/m)"),
      boolean(OPSHOCK_FIELD(suspension, dimple_separation), true,
              "the dimple is a unilateral contact that carries the preload in compression and "
              "opens when the flexure pulls harder (true), or the bilateral linear spring of "
              "the modes that pulls as readily as it pushes (false)"),
      real(OPSHOCK_FIELD(suspension, dimple_restitution), 1.0, closed(0.15, 1.0),
           "coefficient of restitution of the dimple closing again after a separation, for "
           "the slider against a rigid load beam (1); it sets the dimple's dashpot, which "
           "acts while it is closed too; 1: no dashpot (the modes' damping only)"),
      limiters(OPSHOCK_FIELD(suspension, limiters),
               "limiters: tabs of the flexure that catch on the load beam when the flexure "
               "hangs a clearance below it (the dimple open); none by default, as no published "
               "femto-suspension data fix a clearance"),
      real(OPSHOCK_FIELD(suspension, modal_damping_ratio), 0.02, right_open(0.0, 1.0),
           "damping ratio of every suspension mode (1)"),
      real(OPSHOCK_FIELD(suspension, mode_cutoff_Hz), 1e6, left_open(0.0, 1e7),
           "highest suspension mode frequency kept in the modal reduction (Hz); the default "
           "keeps the slider's own modes on the dimple and gimbal (about 150 kHz), which the "
           "air bearing holds"),
      path(OPSHOCK_FIELD(suspension, modal_file), "",
           "CSV of suspension modes from an external FE program (header frequency_Hz, "
           "damping_ratio, dimple_z, slider_z, slider_pitch, slider_roll, participation_z; "
           "mass-normalized); \"\" uses the built-in suspension model; relative to this "
           "file's folder"),
      // The built-in suspension model's stiffness parameters (models/suspension.hpp), tuned to
      // first bending 300 Hz, torsion 500 Hz, second bending 2000 Hz, flexure torsion 3000 Hz.
      real(OPSHOCK_FIELD(suspension, hinge_stiffness_Nm_per_rad), 1.02e-3, left_open(0.0, 1.0),
           "built-in model: hinge bending stiffness, moment per rotation of the hinge section "
           "(N m/rad)"),
      real(OPSHOCK_FIELD(suspension, hinge_torsion_stiffness_Nm_per_rad), 5.39e-6,
           left_open(0.0, 1.0),
           "built-in model: hinge torsion stiffness, torque per twist of the hinge section "
           "(N m/rad)"),
      real(OPSHOCK_FIELD(suspension, load_beam_bending_stiffness_Nm2), 3.83e-6,
           left_open(0.0, 1.0), "built-in model: load beam bending stiffness EI (N m^2)"),
      real(OPSHOCK_FIELD(suspension, load_beam_torsion_stiffness_Nm2), 3.75e-6,
           left_open(0.0, 1.0), "built-in model: load beam torsion stiffness GJ (N m^2)"),
      real(OPSHOCK_FIELD(suspension, flexure_bending_stiffness_Nm2), 3.0e-7, left_open(0.0, 1.0),
           "built-in model: flexure tongue bending stiffness EI (N m^2)"),
      real(OPSHOCK_FIELD(suspension, flexure_torsion_stiffness_Nm2), 1.77e-8,
           left_open(0.0, 1.0), "built-in model: flexure tongue torsion stiffness GJ (N m^2)"),

      // [disk]
      real(OPSHOCK_FIELD(disk, clamp_radius_m), 3.5e-3, left_open(0.0, 0.1),
           "clamp radius: the plate is clamped to the rigid hub inside it (m)"),
      real(OPSHOCK_FIELD(disk, outer_radius_m), 13.5e-3, left_open(0.0, 0.1),
           "outer (free) radius (m), > disk.clamp_radius_m"),
      real(OPSHOCK_FIELD(disk, thickness_m), 0.381e-3, left_open(0.0, 10e-3),
           "disk thickness (m)"),
      real(OPSHOCK_FIELD(disk, youngs_modulus_Pa), 70e9, left_open(0.0, 1e12),
           "Young's modulus (Pa); default aluminium, about 80e9 for a glass substrate"),
      real(OPSHOCK_FIELD(disk, poisson_ratio), 0.33, open(-1.0, 0.5), "Poisson's ratio (1)"),
      real(OPSHOCK_FIELD(disk, density_kg_per_m3), 2700.0, closed(1.0, 30000.0),
           "disk density (kg/m^3)"),
      real(OPSHOCK_FIELD(disk, modal_damping_ratio), 0.01, right_open(0.0, 1.0),
           "damping ratio of every disk mode (1)"),
      integer(OPSHOCK_FIELD(disk, max_nodal_diameters), 4, closed(0, 32),
              "largest nodal-diameter count n of the disk modes computed"),
      integer(OPSHOCK_FIELD(disk, elements), 24, closed(2, 1000),
              "radial Hermite plate elements from clamp to outer radius"),
      real(OPSHOCK_FIELD(disk, mode_cutoff_Hz), 100e3, left_open(0.0, 1e7),
           "highest axisymmetric disk mode frequency kept in the shock run (Hz)"),

      // [shock]
      choice(OPSHOCK_FIELD(shock, shape), ShockShape::kHalfSine, "shape of the shock pulse"),
      real(OPSHOCK_FIELD(shock, amplitude_G), 200.0, closed(-1e5, 1e5),
           "peak base acceleration (G); > 0 pulls the head away from the disk"),
      real(OPSHOCK_FIELD(shock, width_s), 0.5e-3, closed(1e-6, 1.0), "pulse width (s)"),
      path(OPSHOCK_FIELD(shock, table_file), "",
           "CSV of time (s) and acceleration (G), needed when shape = \"tabulated\"; relative "
           "to this file's folder"),
      real(OPSHOCK_FIELD(shock, duration_s), 3e-3, closed(1e-6, 10.0),
           "total simulated time from the pulse start (s)"),

      // [contact]  Defaults: a smooth disk (summit height std 1 nm) with
      // density * radius * std = 0.04, inside Greenwood-Williamson's typical 0.03-0.05; an AlTiC
      // slider (E 400 GPa, nu 0.23) on a NiP/aluminium disk (E 110 GPa, nu 0.30): E' = 94 GPa
      // (1/E' = (1 - nu1^2)/E1 + (1 - nu2^2)/E2); the hardness of NiP, about 8 GPa.
      real(OPSHOCK_FIELD(contact, summit_height_std_m), 1.0e-9, closed(1e-12, 1e-6),
           "standard deviation of the asperity summit heights (m)"),
      real(OPSHOCK_FIELD(contact, summit_density_per_m2), 2.0e12, left_open(0.0, 1e18),
           "asperity summits per unit area (1/m^2)"),
      real(OPSHOCK_FIELD(contact, summit_radius_m), 20e-6, left_open(0.0, 1e-3),
           "radius of curvature of the asperity summits (m)"),
      real(OPSHOCK_FIELD(contact, slider_youngs_modulus_Pa), 400e9, left_open(0.0, 2e12),
           "Young's modulus of the slider (AlTiC) for the contact (Pa)"),
      real(OPSHOCK_FIELD(contact, slider_poisson_ratio), 0.23, right_open(0.0, 0.5),
           "Poisson ratio of the slider for the contact (1)"),
      real(OPSHOCK_FIELD(contact, disk_youngs_modulus_Pa), 110e9, left_open(0.0, 2e12),
           "Young's modulus of the disk's surface (NiP/aluminium) for the contact (Pa)"),
      real(OPSHOCK_FIELD(contact, disk_poisson_ratio), 0.30, right_open(0.0, 0.5),
           "Poisson ratio of the disk's surface for the contact (1)"),
      real(OPSHOCK_FIELD(contact, hardness_Pa), 8e9, left_open(0.0, 1e12),
           "hardness of the softer surface: the elastic-plastic contact pressure's cap (Pa)"),
      real(OPSHOCK_FIELD(contact, glide_height_m), 3e-9, closed(0.0, 1e-6),
           "glide height: asperity contact acts where the gap is below it (m)"),
      real(OPSHOCK_FIELD(contact, coefficient_of_restitution), 0.5, left_open(0.0, 1.0),
           "coefficient of restitution of the Hunt-Crossley impact damping (1)"),
      integer(OPSHOCK_FIELD(contact, patch_elements), 32, closed(4, 64),
              "elements per direction of a contact patch (the elastic contact's resolution)"),
      integer(OPSHOCK_FIELD(contact, screening_cells), 256, closed(8, 4096),
              "screening cells along the slider's longer side (where patches are placed)"),
      real(OPSHOCK_FIELD(contact, min_mean_flow_gap_per_sigma), 0.4, left_open(0.0, 1.0),
           "floor of the flow's mean gap through the roughness, in summit height stds: "
           "0.4 ~ the mean gap 1/sqrt(2 pi) where the flow paths stop percolating (1)"),

      // [solver]
      choice(OPSHOCK_FIELD(solver, linear_solver), LinearSolverKind::kUmfpack,
             "sparse direct solver of the Newton systems"),
      choice(OPSHOCK_FIELD(solver, coupling), CouplingScheme::kMonolithic,
             "one Newton system per time step, or the partitioned iteration of the reference "
             "study"),
      real(OPSHOCK_FIELD(solver, partition_tolerance_m), 1e-12, left_open(0.0, 1e-6),
           "partitioned coupling: a step is solved when an iteration changes the relative "
           "attitude by less than this (m; angles times the slider's half length)"),
      integer(OPSHOCK_FIELD(solver, partition_max_iterations), 50, closed(1, 10000),
              "partitioned coupling: iterations per step before the step fails (and is retried "
              "smaller)"),
      integer(OPSHOCK_FIELD(solver, newton_max_iterations), 30, closed(1, 1000),
              "Newton iterations per solve before it is declared failed"),
      real(OPSHOCK_FIELD(solver, newton_residual_tolerance), 1e-8, open(0.0, 1.0),
           "Newton converges when the scaled max-norm of the residual is below this (1)"),
      real(OPSHOCK_FIELD(solver, newton_step_tolerance), 1e-8, open(0.0, 1.0),
           "... or when the scaled max-norm of a full Newton step is below this (1)"),
      real(OPSHOCK_FIELD(solver, time_step_residual_tolerance), 1e-4, open(0.0, 1.0),
           "Newton tolerance of each time step of the shock run (scaled max-norm of the "
           "residual; GMRES stops at a tenth of it); the transient Reynolds rows' evaluation "
           "noise is about 1e-8; 1e-7, the default before, moves the default +200 G run's fly "
           "height by under 1e-5 nm (docs/performance.md) (1)"),
      boolean(OPSHOCK_FIELD(solver, reuse_factorization), false,
              "reuse a Jacobian factorization over Newton iterations, refactoring when "
              "convergence slows"),
      choice(OPSHOCK_FIELD(solver, linear_iteration), LinearIteration::kKrylov,
             "how the Newton steps of the shock run's time steps are solved: \"direct\" with "
             "a fresh LU factorization every iteration (or a reused one with "
             "reuse_factorization), \"krylov\" by GMRES on the current Jacobian preconditioned "
             "by an LU kept over iterations and steps, refactored when GMRES slows (the steady "
             "solves are always direct)"),
      integer(OPSHOCK_FIELD(solver, krylov_refactor_iterations), 8, closed(0, 1000),
              "linear_iteration = \"krylov\": a Newton step whose GMRES solve needs more "
              "iterations than this refactors the preconditioner before the next step"),
      real(OPSHOCK_FIELD(solver, trapezoidal_weight), 0.0, closed(0.0, 1.0),
           "weight theta of the trapezoidal rule blended into BDF2's time derivative: 0 is "
           "BDF2 (L-stable); theta in (0, 1] keeps order 2 and A-stability, makes the error "
           "constant smaller (the global one 1/3 at 0, 1/6 at 0.5, 1/12 at 1) and damps a "
           "stiff component by the factor theta a step instead of removing it (docs/numerics.md, "
           "\"Time integration\") (1)"),
      real(OPSHOCK_FIELD(solver, time_rtol), 1e-4, open(0.0, 1.0),
           "relative local-error tolerance of the BDF2 step control (1)"),
      real(OPSHOCK_FIELD(solver, time_atol_m), 1e-11, left_open(0.0, 1e-6),
           "absolute local-error tolerance of displacements (m)"),
      real(OPSHOCK_FIELD(solver, time_rtol_gap_cap_m), 1e-7, left_open(0.0, 1.0),
           "the largest relative attitude (z, and pitch and roll through the slider's half "
           "length) time_rtol scales the gap's local-error tolerance with: in the flight after "
           "a break the gap's error stays within time_atol_m + time_rtol * this instead of "
           "growing with the height, so the slider comes back where a run at tighter "
           "tolerances does; above the flying attitude's scale, so a run that keeps flying is "
           "unchanged (m)"),
      real(OPSHOCK_FIELD(solver, initial_step_s), 1e-7, left_open(0.0, 1.0),
           "first time step (s)"),
      real(OPSHOCK_FIELD(solver, max_step_s), 2e-5, left_open(0.0, 1.0),
           "largest time step (s)"),
      real(OPSHOCK_FIELD(solver, min_step_s), 1e-12, left_open(0.0, 1.0),
           "smallest time step before the run gives up (s), <= initial_step_s <= max_step_s"),
      integer(OPSHOCK_FIELD(solver, threads), 1, closed(0, 1024),
              "threads of one run: 1 = serial, 0 = the cores this process may use (its CPU "
              "affinity); the Reynolds rows' residual and Jacobian are shared among them, with "
              "the same results bit for bit at any count; 1 by default because on a machine "
              "whose cores other jobs keep busy a second thread made runs slower "
              "(docs/performance.md, \"Threads\"); with 0 the points of a sweep or study share "
              "the cores (each of N points at a time gets cores / N threads)"),
  };
  return keys;
}

#undef OPSHOCK_FIELD

}  // namespace

bool NumberRange::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

std::string NumberRange::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (!has_min && !has_max) return "any finite value";
  if (!has_max) return (min_open ? "> " : ">= ") + format_shortest(min);
  if (!has_min) return (max_open ? "< " : "<= ") + format_shortest(max);
  return std::string("in ") + (min_open ? "(" : "[") + format_shortest(min) + ", " +
         format_shortest(max) + (max_open ? ")" : "]");
}

std::string KeySpec::name() const { return std::string(section) + "." + std::string(key); }

std::string KeySpec::allowed() const {
  switch (type) {
    case ValueType::kReal:
      return "a finite number " + range.describe();
    case ValueType::kInteger:
      return "an integer " + range.describe();
    case ValueType::kBoolean:
      return "true or false";
    case ValueType::kPath:
      return "a file path (string), or \"\" for none";
    case ValueType::kChoice: {
      std::string text = "one of";
      for (std::size_t i = 0; i < choices.size(); ++i) {
        text += (i == 0 ? " " : ", ") + std::string(choices[i]);
      }
      return text;
    }
    case ValueType::kPoint:
      return "[x, y], two finite numbers (m)";
    case ValueType::kLayers:
      return "an array of tables [[slider.layers]], each with depth_m (or depth_plane_m) and "
             "polygons";
    case ValueType::kWalls:
      return "an array of tables [[slider.walls]], each with distances_m and depths_m";
    case ValueType::kPoints:
      return "a list of [x, y] points, finite numbers (m)";
    case ValueType::kLimiters:
      return "an array of tables [[suspension.limiters]], each with name, x_m, y_m, "
             "clearance_m, stiffness_N_per_m and restitution";
  }
  return {};
}

const std::vector<SectionSpec>& config_sections() {
  static const std::vector<SectionSpec> sections = {
      {"operating", "Where the slider flies and how fast the disk spins."},
      {"air", "Air properties and the rarefaction model of the Reynolds equation."},
      {"slider", "Slider body and air-bearing surface. Slider frame: x from the leading edge "
                 "(0) to the trailing edge (length_m), y across the width (0 to width_m)."},
      {"grid", "Finite-volume grid of the air bearing."},
      {"suspension", "Suspension preload, flexure gimbal and modal reduction."},
      {"disk", "Annular plate clamped to the hub at clamp_radius_m, free at outer_radius_m."},
      {"shock", "Base acceleration pulse, 1 G = 9.80665 m/s^2."},
      {"contact", "Head-disk contact: Greenwood-Williamson asperity contact below the glide "
                  "height; where the slider's real surface interpenetrates the disk, the "
                  "elastic-plastic half-space pressure on contact patches, with Hunt-Crossley "
                  "damping for the restitution."},
      {"solver", "Newton, linear solver and time-step control."},
  };
  return sections;
}

const std::vector<KeySpec>& config_keys() {
  static const std::vector<KeySpec> keys = build_keys();
  return keys;
}

const KeySpec* find_config_key(std::string_view section, std::string_view key) {
  for (const KeySpec& spec : config_keys()) {
    if (spec.section == section && spec.key == key) return &spec;
  }
  return nullptr;
}

const std::vector<LayerKeySpec>& layer_keys() {
  static const std::vector<LayerKeySpec> keys = {
      {"name", "free label of the layer, e.g. \"cavity\" (optional)"},
      {"depth_m", "recess depth below the air-bearing surface (m); allowed: >= 0"},
      {"depth_plane_m", "instead of depth_m, a ramp: [[x, y, depth], [x, y, depth], [x, y, "
                        "depth]] (m), three non-collinear points of the plane the recess "
                        "follows over the layer's polygons (>= 0 there)"},
      {"polygons", "regions at this depth: a list of polygons, each a list of >= 3 [x, y] "
                   "vertices (m) on the slider, not self-intersecting, the first vertex not "
                   "repeated at the end"},
      {"walls", "sloped walls (optional, steps only): one list per polygon with one entry per "
                "edge (edge i from vertex i to i + 1), 0 a vertical edge, k the k-th "
                "[[slider.walls]] profile outside that edge"},
  };
  return keys;
}

const std::vector<LayerKeySpec>& wall_keys() {
  static const std::vector<LayerKeySpec> keys = {
      {"distances_m", "distances outward from the edge (m), >= 0 and increasing, at least two"},
      {"depths_m", "recess below the air-bearing surface at those distances (m), linear in "
                   "between; the first also from the edge to the first distance"},
  };
  return keys;
}

const std::vector<LayerKeySpec>& limiter_keys() {
  static const std::vector<LayerKeySpec> keys = {
      {"name", "the limiter's name: letters, digits, '_' or '-' (history.csv's "
               "limiter_NAME_force_N, the modal file's load_beam_z@NAME column)"},
      {"x_m", "where it acts, from the slider centre, > 0 toward the trailing edge (m); "
              "in [-0.01, 0.01]"},
      {"y_m", "where it acts, from the slider centre across the width (m); in [-0.01, 0.01]"},
      {"clearance_m", "how far the flexure hangs below the load beam there before it catches "
                      "(m); in (0, 0.001]"},
      {"stiffness_N_per_m", "contact stiffness (N/m); in (0, 1e10]"},
      {"restitution", "coefficient of restitution, for the slider against a rigid load beam "
                      "(1); in [0.15, 1]; optional, default 1"},
  };
  return keys;
}

const std::vector<std::string>& rail_file_keys() {
  static const std::vector<std::string> keys = {
      "slider.length_m",       "slider.width_m",        "slider.thickness_m",
      "slider.crown_m",        "slider.camber_m",       "slider.twist_m",
      "slider.taper_length_m", "slider.taper_angle_rad", "slider.points_of_interest_m",
      "slider.layers",         "slider.walls"};
  return keys;
}

NumberRange layer_depth_range() { return at_least(0.0); }

}  // namespace opshock
