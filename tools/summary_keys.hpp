#pragma once
// The keys of a run's summary.json: written by `opshock run` (run_command.cpp) and read back by
// `opshock sweep` (sweep_command.cpp) from each level's run, so both name them from here.

#include <array>

namespace opshock::cli::summary_key {

inline constexpr char kCompleted[] = "completed";
inline constexpr char kMessage[] = "message";
inline constexpr char kInterrupted[] = "interrupted";
inline constexpr char kShockG[] = "shock_g";
inline constexpr char kSteadyNominalFlyHeight_nm[] = "steady_nominal_fly_height_nm";
inline constexpr char kSteadyPitch_urad[] = "steady_pitch_urad";
inline constexpr char kMaxNominalFlyHeight_nm[] = "max_nominal_fly_height_nm";
inline constexpr char kMinNominalFlyHeight_nm[] = "min_nominal_fly_height_nm";
inline constexpr char kMinFlyHeight_nm[] = "min_fly_height_nm";
inline constexpr char kMinFlyHeightTime_s[] = "min_fly_height_time_s";
inline constexpr char kMinFlyHeightPoint_m[] = "min_fly_height_point_m";
inline constexpr char kMaxAirBearingForce_N[] = "max_air_bearing_force_N";
inline constexpr char kMinAirBearingForce_N[] = "min_air_bearing_force_N";
inline constexpr char kMaxContactForce_N[] = "max_contact_force_N";
inline constexpr char kMaxImpactForce_N[] = "max_impact_force_N";
inline constexpr char kMaxContactPressure_Pa[] = "max_contact_pressure_Pa";
inline constexpr char kMaxContactArea_m2[] = "max_contact_area_m2";
inline constexpr char kMaxPenetration_nm[] = "max_penetration_nm";
inline constexpr char kMaxPenetrationTime_s[] = "max_penetration_time_s";
inline constexpr char kMaxPenetrationPoint_m[] = "max_penetration_point_m";
inline constexpr char kAirBearingBroke[] = "air_bearing_broke";
inline constexpr char kAirBearingBrokeCriterion[] = "air_bearing_broke_criterion";
inline constexpr char kBreakTime_s[] = "break_time_s";
inline constexpr char kFirstContactTime_s[] = "first_contact_time_s";
inline constexpr char kFirstImpactTime_s[] = "first_impact_time_s";
inline constexpr char kMinDimpleForce_N[] = "min_dimple_force_N";
inline constexpr char kMaxDimpleSeparation_m[] = "max_dimple_separation_m";
inline constexpr char kFirstDimpleSeparationTime_s[] = "first_dimple_separation_time_s";
inline constexpr char kMaxLimiterForce_N[] = "max_limiter_force_N";
inline constexpr char kFirstLimiterContactTime_s[] = "first_limiter_contact_time_s";
// The impacts (solvers/analysis/impacts.hpp; tools/impacts_table.hpp), and the integrator's
// landings on their onsets and the retries they took.
inline constexpr char kImpacts[] = "impacts";
inline constexpr char kSlaps[] = "slaps";
inline constexpr char kEventLandings[] = "event_landings";
inline constexpr char kEventRetries[] = "event_retries";
// The energy balance (solvers/analysis/energy_balance.hpp): the largest |residual| over the
// largest |term|, the residual's bound at the end over the same, and that term's column name.
inline constexpr char kEnergyResidualMaxRelative[] = "energy_residual_max_relative";
inline constexpr char kEnergyResidualBoundRelative[] = "energy_residual_bound_relative";
inline constexpr char kEnergyLargestTerm[] = "energy_largest_term";
inline constexpr char kSteps[] = "steps";
inline constexpr char kRejectedSteps[] = "rejected_steps";
inline constexpr char kRejectedStepsError[] = "rejected_steps_error";
inline constexpr char kRejectedStepsNewton[] = "rejected_steps_newton";
inline constexpr char kLastNewtonFailure[] = "last_newton_failure";
inline constexpr char kNewtonIterations[] = "newton_iterations";
inline constexpr char kFactorizations[] = "factorizations";
inline constexpr char kLinearSolves[] = "linear_solves";
inline constexpr char kGmresIterations[] = "gmres_iterations";
inline constexpr char kAssemblyTime_s[] = "assembly_time_s";
inline constexpr char kFactorizationTime_s[] = "factorization_time_s";
inline constexpr char kSolveTime_s[] = "solve_time_s";
inline constexpr char kNewtonTime_s[] = "newton_time_s";
inline constexpr char kCoupling[] = "coupling";
inline constexpr char kPartitionIterations[] = "partition_iterations";
inline constexpr char kSteadyNewtonIterations[] = "steady_newton_iterations";
inline constexpr char kUnknowns[] = "unknowns";
inline constexpr char kJacobianNonzeros[] = "jacobian_nonzeros";
inline constexpr char kFinalTime_s[] = "final_time_s";
inline constexpr char kWallTime_s[] = "wall_time_s";
inline constexpr char kWarnings[] = "warnings";
inline constexpr char kConvergence[] = "convergence";

// The steady values and the extrema over the run (null when no state was computed).
inline constexpr std::array kExtrema{
    kSteadyNominalFlyHeight_nm, kSteadyPitch_urad, kMaxNominalFlyHeight_nm,
    kMinNominalFlyHeight_nm,    kMinFlyHeight_nm,  kMaxAirBearingForce_N,
    kMinAirBearingForce_N,      kMaxContactForce_N, kMaxImpactForce_N,
    kMaxContactPressure_Pa,     kMaxContactArea_m2, kMaxPenetration_nm,
    kMinDimpleForce_N,          kMaxDimpleSeparation_m, kMaxLimiterForce_N};
// The times of the run's events (null when the event did not happen).
inline constexpr std::array kEventTimes{kMaxPenetrationTime_s, kBreakTime_s,
                                        kFirstContactTime_s,   kFirstImpactTime_s,
                                        kFirstDimpleSeparationTime_s, kFirstLimiterContactTime_s};

}  // namespace opshock::cli::summary_key
