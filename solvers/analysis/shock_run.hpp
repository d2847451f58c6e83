#pragma once
// The operational-shock run of a configuration (DESIGN.md 3, 5): the steady flying attitude
// (with the structures at rest under the preload) as initial state, then the whole coupled
// problem (models/shock_system.hpp) by variable-step BDF2, one monolithic Newton solve per
// step (or, with solver.coupling = "partitioned", the reference study's partitioned iteration,
// solvers/analysis/shock_partition.hpp), from the pulse's start to the run's end; the pulse's start,
// kinks and end are step boundaries. Every accepted step is one history row.

#include "core/config_enums.hpp"
#include "models/head_disk_contact.hpp"
#include "models/reynolds.hpp"
#include "models/shock_pulse.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/analysis/air_bearing_case.hpp"
#include "solvers/analysis/energy_balance.hpp"
#include "solvers/analysis/impacts.hpp"
#include "solvers/analysis/structure_builders.hpp"
#include "solvers/analysis/steady_flying.hpp"
#include "solvers/bdf2_integrator.hpp"
#include "solvers/partitioned_step_solver.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace opshock {

// The drive and the shock of a run: what its models are built from (case_setup.hpp makes it
// from a configuration).
struct ShockCase {
  AirBearingParams air_bearing;
  SuspensionStatics statics;
  ContactParams contact;
  SuspensionModelParams suspension;
  DiskStructureParams disk;
  ShockPulse pulse;
  SuspensionContactsParams suspension_contacts;
};

struct ShockRunOptions {
  SteadyOptions steady;           // the initial state's flying solve
  NewtonOptions step_newton;      // each time step's Newton solve (or the partitions')
  CouplingScheme coupling = CouplingScheme::kMonolithic;
  PartitionedOptions partitioned;  // with CouplingScheme::kPartitioned
  Bdf2Options integrator;
  double displacement_tolerance_m = 0.0;  // the step control's absolute tolerance, > 0
  // The largest relative attitude the step control's relative tolerance scales with, > 0
  // (ShockSystem::set_error_tolerance).
  double gap_error_scale_cap_m = std::numeric_limits<double>::infinity();
  double duration_s = 0.0;                // the run ends there, from the pulse's start
};

// One accepted step (the initial state is row 0): SI units.
struct ShockHistoryRow {
  double time_s = 0.0;
  double shock_m_per_s2 = 0.0;
  Attitude slider;    // absolute (disk frame, from the undeformed disk surface)
  Attitude plane;     // the disk plane under the slider, absolute
  Attitude relative;  // slider minus plane
  double nominal_fly_height_m = 0.0;
  std::vector<double> poi_gap_m;  // at the slider's points of interest, in their order
  // The real surface's lowest gap and where (slider frame), its gap at the nominal point moved
  // onto the face inside the outline's blend, and the sharp surface's lowest over the
  // Reynolds nodes (ShockSystemOutputs).
  double min_fly_height_m = 0.0;
  Eigen::Vector2d min_fly_height_point_m = Eigen::Vector2d::Zero();
  double nominal_surface_gap_m = 0.0;
  double min_node_gap_m = 0.0;
  double air_bearing_force_N = 0.0;
  double positive_force_N = 0.0;
  double negative_force_N = 0.0;
  double contact_force_N = 0.0;  // asperity (Greenwood-Williamson)
  double impact_force_N = 0.0;    // elastic-plastic contact where the slider interpenetrates
  double max_contact_pressure_Pa = 0.0;  // elastic-plastic (<= hardness), before the damping
  double contact_area_m2 = 0.0;
  double max_penetration_m = 0.0;  // largest rigid interpenetration (the elastic approach)
  Eigen::Vector2d penetration_point_m = Eigen::Vector2d::Constant(
      std::numeric_limits<double>::quiet_NaN());  // where, slider frame; NaN: none
  // The suspension's contacts (models/suspension_contacts.hpp): the dimple's compressive force
  // (< 0 only for the bilateral dimple, suspension.dimple_separation = false, which then pulls)
  // and its opening (0 while it touches; for the bilateral dimple the stretch it would open by).
  double dimple_force_N = 0.0;
  double dimple_separation_m = 0.0;
  // Each limiter's force, remaining clearance (< 0: closed) and whether it touches (its force
  // law's linear part k c + d dc/dt >= 0, SuspensionContacts::State::touching: its force is then
  // at least its smoothing's e ln 2, and below that while it does not), in the configuration's
  // order.
  std::vector<double> limiter_force_N;
  std::vector<double> limiter_gap_m;
  std::vector<bool> limiter_touching;
  double step_s = 0.0;
  int newton_iterations = 0;
  // The head-disk contact's event value (ShockSystem::event_values): the lowest gap of the
  // slider's real surface where the screening's bound is within the gate of the disk, that
  // bound above it; < 0 where the surface interpenetrates the disk (impacts.hpp). NaN without
  // a contact model. Not a history.csv column.
  double surface_event_gap_m = std::numeric_limits<double>::quiet_NaN();
  bool landed_on_impact = false;  // the integrator landed this step on an impact's onset
  EnergyTerms energy;  // the energy balance from the initial state (energy_balance.hpp)
};

// How "the air bearing broke" is decided: the nominal fly height exceeded this multiple of its
// steady value at some time (the slider lifted off its bearing).
inline constexpr double kLiftOffFlyHeightRatio = 5.0;

struct ShockRunSummary {
  double shock_G = 0.0;
  double steady_nominal_fly_height_m = 0.0;
  double steady_pitch_rad = 0.0;
  double max_nominal_fly_height_m = 0.0;
  double min_nominal_fly_height_m = 0.0;
  double min_fly_height_m = 0.0;
  // Where and when min_fly_height_m was least (its first row), slider frame; NaN: no row.
  double min_fly_height_time_s = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d min_fly_height_point_m =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double max_air_bearing_force_N = 0.0;
  double min_air_bearing_force_N = 0.0;
  double max_contact_force_N = 0.0;
  double max_impact_force_N = 0.0;
  double max_contact_pressure_Pa = 0.0;
  double max_contact_area_m2 = 0.0;
  double max_penetration_m = 0.0;
  double max_penetration_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  Eigen::Vector2d max_penetration_point_m =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool air_bearing_broke = false;
  double break_time_s = std::numeric_limits<double>::quiet_NaN();
  double first_contact_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  double first_impact_time_s = std::numeric_limits<double>::quiet_NaN();
  double min_dimple_force_N = 0.0;
  double max_dimple_separation_m = 0.0;
  double first_dimple_separation_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  double max_limiter_force_N = 0.0;  // the largest of every limiter's
  // The first step at which a limiter touches (ShockHistoryRow::limiter_touching); NaN: none.
  double first_limiter_contact_time_s = std::numeric_limits<double>::quiet_NaN();
  // false: the bilateral dimple, whose "separation" is where its spring is stretched.
  bool dimple_unilateral = true;
  // The energy balance (energy_balance.hpp): the largest |residual| over the run and the
  // largest |term| of any row (kEnergyBalanceTerms), its name, and the residual's bound at the
  // end (it grows with every step).
  double energy_residual_max_J = 0.0;
  double energy_largest_term_J = 0.0;
  std::string energy_largest_term;
  double energy_residual_bound_J = 0.0;
  // energy_residual_max_J / energy_largest_term_J (0 with no term), and the bound's share.
  double energy_residual_max_relative() const;
  double energy_residual_bound_relative() const;
  // The impacts (impacts.hpp), in time order.
  std::vector<Impact> impacts;
  // The first slap after the break and the later ones' envelope (impacts.hpp).
  SlapEnvelope slaps;
  Bdf2Summary integration;
  CouplingScheme coupling = CouplingScheme::kMonolithic;
  int partition_iterations = 0;  // over every step attempt; 0 when monolithic
  int steady_newton_iterations = 0;
  double wall_time_s = 0.0;
  // The summary as `opshock run` prints it: a line of run statistics, then the extrema and
  // events, one per line (fly heights in nm, forces in mN, times in ms).
  std::string report() const;
};

struct ShockRunResult {
  bool completed = false;  // the steady state converged and the integration reached the end
  bool interrupted = false;  // stopped by ShockRunControls::stop before the end
  std::string message;
  SteadySolution steady;
  std::vector<ShockHistoryRow> history;
  ShockRunSummary summary;
  int unknowns = 0;
  int jacobian_nonzeros = 0;
};

struct ShockRunProgress {
  double time_s, end_time_s, step_s, wall_time_s;
};

struct ShockRunControls {
  std::function<void(const ShockRunProgress&)> progress;  // after each accepted step
  // Each history row as it is made (the initial state's, then each accepted step's), e.g. to
  // write it at once.
  std::function<void(const ShockHistoryRow&)> on_row;
  // Asked after each accepted step; true stops the run there (ShockRunResult::interrupted).
  std::function<bool()> stop;
};

// Runs the shock of `shock_case` with `options`. Throws std::invalid_argument for parameters
// the models reject.
ShockRunResult run_shock(const ShockCase& shock_case, const ShockRunOptions& options,
                         const ShockRunControls& controls = {});

// The summary's extrema and events over a history.
ShockRunSummary summarize_history(const std::vector<ShockHistoryRow>& history,
                                  double steady_nominal_fly_height_m);

}  // namespace opshock
