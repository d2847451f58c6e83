#include "solvers/analysis/case_setup.hpp"

#include "core/config_error.hpp"
#include "core/config_schema.hpp"
#include "core/config_validation.hpp"
#include "core/number_format.hpp"
#include "core/thread_count.hpp"
#include "models/modal_import.hpp"

#include <cmath>
#include <stdexcept>

namespace opshock {

SliderGeometryParams slider_geometry_params(const Config& config) {
  const SliderConfig& s = config.slider;
  SliderGeometryParams p;
  p.length_m = s.length_m;
  p.width_m = s.width_m;
  p.thickness_m = s.thickness_m;
  p.density_kg_per_m3 = s.density_kg_per_m3;
  p.crown_m = s.crown_m;
  p.camber_m = s.camber_m;
  p.twist_m = s.twist_m;
  p.nominal_point_m = {s.nominal_point_m.x_m, s.nominal_point_m.y_m};
  for (const Point2D& q : s.points_of_interest_m) p.points_of_interest_m.emplace_back(q.x_m, q.y_m);
  std::vector<WallShape> walls;
  for (const WallProfile& w : s.walls) walls.push_back({w.distances_m, w.depths_m});
  for (const SurfaceLayer& layer : s.layers) {
    RecessLayer l;
    l.depth_m = layer.depth_m;
    if (!layer.depth_plane.empty()) {
      const auto plane = depth_plane_coefficients(layer.depth_plane, s.length_m, s.width_m);
      if (!plane) throw std::invalid_argument("slider_geometry_params: a collinear ramp plane");
      l.depth_m = plane->at_origin_m;
      l.depth_slope_x = plane->slope_x;
      l.depth_slope_y = plane->slope_y;
    }
    l.polygons = layer.polygons;
    // The layer's walls follow it: they fill what lies deeper around it, and a later layer
    // overrides them like any earlier surface.
    std::vector<RecessLayer> layer_walls;
    for (std::size_t k = 0; k < layer.walls.size() && k < l.polygons.size(); ++k) {
      std::vector<const WallShape*> per_edge;
      for (int index : layer.walls[k]) {
        per_edge.push_back(index == 0 ? nullptr : &walls.at(static_cast<std::size_t>(index - 1)));
      }
      try {
        for (RecessLayer& w : wall_layers(l.polygons[k], l.depth_m, per_edge, s.length_m, s.width_m))
          layer_walls.push_back(std::move(w));
      } catch (const std::invalid_argument& error) {
        const auto index = static_cast<std::size_t>(&layer - s.layers.data());
        throw std::invalid_argument("slider.layers: layer " + std::to_string(index + 1) +
                                    ", polygon " + std::to_string(k + 1) + ": " + error.what());
      }
    }
    p.layers.push_back(std::move(l));
    for (RecessLayer& w : layer_walls) p.layers.push_back(std::move(w));
  }
  if (s.taper_length_m > 0.0) {
    p.layers.push_back(taper_layer(s.length_m, s.width_m, s.taper_length_m, s.taper_angle_rad));
  }
  return p;
}

AirProperties air_properties(const Config& config) {
  AirProperties a;
  a.viscosity_Pa_s = config.air.viscosity_Pa_s;
  a.mean_free_path_m = config.air.mean_free_path_m;
  a.ambient_pressure_Pa = config.air.ambient_pressure_Pa;
  a.slip_model = config.air.slip_model;
  return a;
}

DiskMotion disk_motion(const Config& config) {
  DiskMotion d;
  d.rpm = config.operating.rpm;
  d.radius_m = config.operating.radius_m;
  d.skew_rad = config.operating.skew_deg * M_PI / 180.0;
  return d;
}

ReynoldsOptions reynolds_options(const Config& config) {
  ReynoldsOptions o;
  // The disk carries the roughness of the contact model's summits (the slider is smooth).
  o.roughness.roughness_std_m = config.contact.summit_height_std_m;
  o.roughness.min_mean_gap_per_sigma = config.contact.min_mean_flow_gap_per_sigma;
  o.shear_moments = config.air.shear_moments;
  o.threads = resolve_thread_count(config.solver.threads);
  return o;
}

SuspensionStatics suspension_statics(const Config& config) {
  const SuspensionConfig& s = config.suspension;
  SuspensionStatics st;
  st.gram_load_N = s.gram_load_N;
  st.load_offset_x_m = s.load_offset_x_m;
  st.load_offset_y_m = s.load_offset_y_m;
  st.pitch_static_attitude_rad = s.pitch_static_attitude_rad;
  st.roll_static_attitude_rad = s.roll_static_attitude_rad;
  st.pitch_stiffness_Nm_per_rad = s.pitch_stiffness_Nm_per_rad;
  st.roll_stiffness_Nm_per_rad = s.roll_stiffness_Nm_per_rad;
  return st;
}

ContactParams contact_params(const Config& config) {
  const ContactConfig& c = config.contact;
  ContactParams p;
  p.summit_height_std_m = c.summit_height_std_m;
  p.summit_density_per_m2 = c.summit_density_per_m2;
  p.summit_radius_m = c.summit_radius_m;
  p.composite_modulus_Pa = composite_modulus_Pa(c.slider_youngs_modulus_Pa, c.slider_poisson_ratio,
                                                c.disk_youngs_modulus_Pa, c.disk_poisson_ratio);
  p.glide_height_m = c.glide_height_m;
  p.coefficient_of_restitution = c.coefficient_of_restitution;
  p.hardness_Pa = c.hardness_Pa;
  p.edge_blend_radius_m = config.slider.edge_blend_radius_m;
  p.patch_elements = c.patch_elements;
  p.screening_cells = c.screening_cells;
  return p;
}

AirBearingParams air_bearing_params(const Config& config) {
  AirBearingParams p;
  p.slider = slider_geometry_params(config);
  p.cells_x = config.grid.nx;
  p.cells_y = config.grid.ny;
  p.air = air_properties(config);
  p.disk_motion = disk_motion(config);
  p.reynolds = reynolds_options(config);
  return p;
}

NewtonOptions newton_options(const Config& config) {
  NewtonOptions o;
  o.max_iterations = config.solver.newton_max_iterations;
  o.residual_tolerance = config.solver.newton_residual_tolerance;
  o.step_tolerance = config.solver.newton_step_tolerance;
  o.linear_solver = config.solver.linear_solver;
  o.reuse_factorization = config.solver.reuse_factorization;
  o.krylov_refactor_iterations = config.solver.krylov_refactor_iterations;
  return o;
}

AnnularPlateParams annular_plate_params(const Config& config) {
  const DiskConfig& d = config.disk;
  AnnularPlateParams p;
  p.clamp_radius_m = d.clamp_radius_m;
  p.outer_radius_m = d.outer_radius_m;
  p.thickness_m = d.thickness_m;
  p.youngs_modulus_Pa = d.youngs_modulus_Pa;
  p.poisson_ratio = d.poisson_ratio;
  p.density_kg_per_m3 = d.density_kg_per_m3;
  p.elements = d.elements;
  return p;
}


ShockPulse shock_pulse(const Config& config) {
  const ShockConfig& s = config.shock;
  if (s.shape == ShockShape::kTabulated) return ShockPulse::from_csv(s.table_file);
  return ShockPulse(s.shape, s.amplitude_G, s.width_s);
}

namespace {

// The config field of each stiffness parameter of SuspensionParams.
struct SuspensionKey {
  const char* parameter;
  const char* key;
  double SuspensionConfig::*field;
};
constexpr SuspensionKey kSuspensionKeys[] = {
    {"hinge_stiffness_Nm_per_rad", "hinge_stiffness_Nm_per_rad",
     &SuspensionConfig::hinge_stiffness_Nm_per_rad},
    {"hinge_torsion_stiffness_Nm_per_rad", "hinge_torsion_stiffness_Nm_per_rad",
     &SuspensionConfig::hinge_torsion_stiffness_Nm_per_rad},
    {"load_beam_bending_stiffness_Nm2", "load_beam_bending_stiffness_Nm2",
     &SuspensionConfig::load_beam_bending_stiffness_Nm2},
    {"load_beam_torsion_stiffness_Nm2", "load_beam_torsion_stiffness_Nm2",
     &SuspensionConfig::load_beam_torsion_stiffness_Nm2},
    {"flexure_bending_stiffness_Nm2", "flexure_bending_stiffness_Nm2",
     &SuspensionConfig::flexure_bending_stiffness_Nm2},
    {"flexure_torsion_stiffness_Nm2", "flexure_torsion_stiffness_Nm2",
     &SuspensionConfig::flexure_torsion_stiffness_Nm2},
    {"dimple_stiffness_N_per_m", "dimple_stiffness_N_per_m",
     &SuspensionConfig::dimple_stiffness_N_per_m},
    {"gimbal_pitch_stiffness_Nm_per_rad", "pitch_stiffness_Nm_per_rad",
     &SuspensionConfig::pitch_stiffness_Nm_per_rad},
    {"gimbal_roll_stiffness_Nm_per_rad", "roll_stiffness_Nm_per_rad",
     &SuspensionConfig::roll_stiffness_Nm_per_rad},
};

}  // namespace

SuspensionParams suspension_params(const Config& config) {
  SuspensionParams p;
  for (const SuspensionKey& k : kSuspensionKeys) p.set(k.parameter, config.suspension.*(k.field));
  p.slider_length_m = config.slider.length_m;
  p.slider_width_m = config.slider.width_m;
  p.slider_thickness_m = config.slider.thickness_m;
  p.slider_density_kg_per_m3 = config.slider.density_kg_per_m3;
  return p;
}

std::string suspension_parameter_key(const std::string& parameter_name) {
  for (const SuspensionKey& k : kSuspensionKeys)
    if (parameter_name == k.parameter) return std::string("suspension.") + k.key;
  throw std::invalid_argument("suspension_parameter_key: \"" + parameter_name +
                              "\" is not a stiffness parameter of the built-in suspension");
}

SuspensionModeOptions suspension_mode_options(const Config& config) {
  SuspensionModeOptions options;
  options.damping_ratio = config.suspension.modal_damping_ratio;
  options.cutoff_Hz = config.suspension.mode_cutoff_Hz;
  return options;
}

SuspensionModelParams suspension_model_params(const Config& config) {
  SuspensionModelParams p;
  p.modal_file = config.suspension.modal_file;
  p.built_in = suspension_params(config);
  p.modes = suspension_mode_options(config);
  for (const LimiterConfig& l : config.suspension.limiters)
    p.load_beam_points.push_back({l.name, l.x_m, l.y_m});
  return p;
}

DiskStructureParams disk_structure_params(const Config& config) {
  DiskStructureParams p;
  p.plate = annular_plate_params(config);
  p.rpm = config.operating.rpm;
  p.cutoff_Hz = config.disk.mode_cutoff_Hz;
  p.damping_ratio = config.disk.modal_damping_ratio;
  p.slider_radius_m = config.operating.radius_m;
  p.skew_rad = config.operating.skew_deg * M_PI / 180.0;
  return p;
}

SuspensionContactsParams suspension_contacts_params(const Config& config) {
  const SuspensionConfig& s = config.suspension;
  SuspensionContactsParams p;
  p.dimple_separation = s.dimple_separation;
  p.dimple_stiffness_N_per_m = s.dimple_stiffness_N_per_m;
  p.dimple_restitution = s.dimple_restitution;
  p.preload_N = s.gram_load_N;
  p.slider_mass_kg = suspension_params(config).slider_mass_kg();
  for (const LimiterConfig& l : s.limiters)
    p.limiters.push_back(
        {l.name, l.x_m, l.y_m, l.clearance_m, l.stiffness_N_per_m, l.restitution});
  return p;
}

ShockCase shock_case(const Config& config) {
  return {air_bearing_params(config),    suspension_statics(config),
          contact_params(config),        suspension_model_params(config),
          disk_structure_params(config), shock_pulse(config),
          suspension_contacts_params(config)};
}

SteadyOptions steady_options(const Config& config) {
  SteadyOptions o;
  o.newton = newton_options(config);
  return o;
}

PartitionedOptions partitioned_options(const Config& config) {
  PartitionedOptions o;
  o.tolerance_m = config.solver.partition_tolerance_m;
  o.max_iterations = config.solver.partition_max_iterations;
  return o;
}

Bdf2Options bdf2_options(const Config& config) {
  Bdf2Options o;
  o.rtol = config.solver.time_rtol;
  o.trapezoidal_weight = config.solver.trapezoidal_weight;
  o.initial_step_s = config.solver.initial_step_s;
  o.max_step_s = config.solver.max_step_s;
  o.min_step_s = config.solver.min_step_s;
  return o;
}

ShockRunOptions shock_run_options(const Config& config) {
  ShockRunOptions o;
  o.steady = steady_options(config);
  o.step_newton = newton_options(config);
  o.step_newton.reuse_across_solves = config.solver.reuse_factorization;
  o.step_newton.residual_tolerance = config.solver.time_step_residual_tolerance;
  o.step_newton.min_iterations = 1;  // the error estimate needs a corrected step
  o.step_newton.linear_iteration = config.solver.linear_iteration;  // the steady solves: direct
  o.coupling = config.solver.coupling;
  o.partitioned = partitioned_options(config);
  o.integrator = bdf2_options(config);
  o.displacement_tolerance_m = config.solver.time_atol_m;
  o.gap_error_scale_cap_m = config.solver.time_rtol_gap_cap_m;
  o.duration_s = config.shock.duration_s;
  return o;
}

void check_referenced_files(const Config& config) {
  std::vector<std::string> problems;
  const ShockConfig& shock = config.shock;
  if (shock.shape == ShockShape::kTabulated && !shock.table_file.empty()) {
    try {
      const ShockPulse pulse = ShockPulse::from_csv(shock.table_file);
      const NumberRange& limit = find_config_key("shock", "amplitude_G")->range;
      if (!limit.contains(pulse.amplitude_G()))
        problems.push_back("shock.table_file = \"" + shock.table_file + "\": its peak " +
                           format_shortest(pulse.amplitude_G()) +
                           " G is outside the accelerations allowed for shock.amplitude_G, " +
                           limit.describe());
      if (!(pulse.start_s() < shock.duration_s))
        problems.push_back("shock.table_file = \"" + shock.table_file + "\": the pulse starts at " +
                           format_shortest(pulse.start_s()) + " s, not before the run ends (" +
                           "shock.duration_s = " + format_shortest(shock.duration_s) +
                           " s): the run would see no shock");
    } catch (const std::invalid_argument& e) {
      problems.push_back(std::string("shock.table_file: ") + e.what());
    }
  }
  if (!config.suspension.modal_file.empty()) {
    try {
      suspension_modal_data(suspension_model_params(config));  // with the limiters' columns
    } catch (const std::invalid_argument& e) {
      problems.push_back(std::string("suspension.modal_file: ") + e.what());
    }
  }
  // The suspension's contacts on its modes: limiters where the built-in model has a load beam,
  // a dimple the modes deform.
  if (problems.empty()) {
    try {
      suspension_contacts(suspension_contacts_params(config),
                          suspension_modal_structure(suspension_model_params(config)));
    } catch (const std::invalid_argument& e) {
      problems.push_back(std::string("suspension.limiters, suspension.dimple_separation: ") +
                         e.what());
    }
  }
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace opshock
