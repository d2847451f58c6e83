#pragma once
// Steady air-bearing solves through the one Newton solver:
//  - fixed attitude: the pressure field for a given nominal attitude (load / attitude maps);
//  - flying attitude: pressure and attitude together in one Newton system, from a generic
//    start, with automatic load continuation when the direct solve fails;
//  - the 3x3 air-bearing stiffness at a solution, from the converged system's own Jacobian.
// With a head-disk contact model the flying rows carry its static loads (asperity + elastic-
// plastic impact), so a gram load beyond the air bearing's capacity clear of the disk settles
// partly on the asperities; the solution reports the contact loads apart.

#include "models/head_disk_contact.hpp"
#include "models/reynolds.hpp"
#include "models/steady_air_bearing_system.hpp"
#include "solvers/newton_solver.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace opshock {

struct SteadyOptions {
  NewtonOptions newton;
  // Load continuation when the direct flying solve fails: the gram load is ramped from the
  // start attitude's air-bearing force to the target in at most this many stages.
  int max_continuation_stages = 16;
  void validate() const;
};

struct SteadySolution {
  bool converged = false;
  std::string message;
  Attitude attitude;              // relative slider attitude (disk at rest)
  Eigen::VectorXd pressure;       // non-dimensional cell pressures P = p / p_a
  AirBearingLoads loads;
  double nominal_fly_height_m = 0.0;  // gap at the nominal point
  std::vector<double> poi_gap_m;      // gaps at the slider's points of interest
  ReynoldsModel::MinGap min_gap{};
  // d(force, pitch moment, roll moment) / d(nominal fly height, pitch, roll), negated:
  // K(i, j) = -dL_i / dq_j, rows force [N], pitch moment [N m], roll moment [N m]; columns
  // nominal fly height [m], pitch [rad], roll [rad] (each varied with the others fixed).
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();
  // The head-disk contact at the attitude (static: zero rate); zero without a contact model.
  HeadDiskContact::Loads contact;
  // Its stiffness, as `stiffness`: -d(contact force, pitch, roll moment) / d(nominal fly height,
  // pitch, roll).
  Eigen::Matrix3d contact_stiffness = Eigen::Matrix3d::Zero();
  int newton_iterations = 0;
  int factorizations = 0;
  int continuation_stages = 0;
  std::vector<NewtonSummary> solves;
};

// `contact` (may be null) is only evaluated for the report: the attitude is given.
SteadySolution solve_fixed_attitude(const ReynoldsModel& reynolds, const Attitude& attitude,
                                    const SteadyOptions& options = {},
                                    const HeadDiskContact* contact = nullptr);

// `contact` (may be null: the air bearing alone) joins the force and moment balance in every
// solve, the load-continuation stages included; converged means balanced at the full gram load.
SteadySolution solve_flying_attitude(const ReynoldsModel& reynolds,
                                     const SuspensionStatics& suspension,
                                     const Attitude& start, const SteadyOptions& options = {},
                                     const HeadDiskContact* contact = nullptr);

// The start of a flying solve when nothing better is known (the shock run's initial state, the
// default of opshock fly's --start): 30 nm at the nominal point, pitched 200 urad, no roll.
// Above the fly height of any slider opshock is meant for, so the first Newton steps move the
// slider toward the disk, into the bearing's stiff range, rather than into contact.
inline constexpr double kGenericStartFlyHeight_m = 30e-9;
inline constexpr double kGenericStartPitch_rad = 200e-6;
Attitude generic_start_attitude(const ReynoldsModel& reynolds);

// Attitude from the nominal fly height [m], pitch and roll: the z of the centre that puts
// the nominal point at that gap.
Attitude attitude_from_nominal(const ReynoldsModel& reynolds, double nominal_fly_height_m,
                               double pitch_rad, double roll_rad);

}  // namespace opshock
