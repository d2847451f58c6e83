#pragma once
// The impacts of a shock run, from its history (one row per accepted step).
//
// An impact is a maximal run of accepted states at which the slider's real surface
// interpenetrates the disk: the head-disk contact's event value (ShockHistoryRow::
// surface_event_gap_m, the lowest real-surface gap near the disk) is below zero. Two impacts
// are apart when at least one accepted state between them is clear (event value >= 0): the
// penetration's release ends an impact and its next onset starts another, however short the
// flight between. The asperity contact above the disk is no impact.
//
// For each impact, with rows j..m interpenetrating (row j - 1 clear; row m + 1 clear, or none
// when the impact is still going at the end of the run):
//  - start_time_s: the onset, the root of the event value's quadratic through rows j - 2 (or
//    none at the start: the line), j - 1 and j between t_{j-1} and t_j. The integrator lands a
//    step on the onset (ShockSystem::event_functions), so row j - 1 is within the event's
//    tolerance of zero and the onset is at it to that tolerance over the approach speed
//    (landed_on_onset; false where the landing attempts ran out or the step solve failed).
//  - end_time_s: the release, the root of the quadratic through rows m - 1, m and m + 1
//    between t_m and t_{m+1}; NaN for an impact still going at the end (`ongoing`).
//  - peak_force_N, peak_time_s: the largest impact force (ShockHistoryRow::impact_force_N, the
//    elastic-plastic contact with its damping) at the vertex of the quadratic through the row
//    of the largest force and its neighbours, where that vertex is a maximum between them;
//    else the row's force and time.
//  - impulse_N_s: the integral of the impact force from the onset to the release (to the last
//    row when ongoing) by the trapezoidal rule on the accepted steps, the force zero at the
//    onset and the release; impulse_error_N_s its error estimate, sum of h^3 |F''| / 12 over
//    the steps, F'' the second divided difference of the force over the step and its
//    neighbour (a kink of the force, e.g. at the onset of plastic flow, makes it an estimate,
//    not a bound).
//  - max_pressure_Pa, max_penetration_m: the largest elastic-plastic pressure and rigid
//    interpenetration over rows j..m; point_m: where that penetration is (slider frame).
//  - energy_dissipated_J: the head-disk contact's work on the structures from row j - 1 to row
//    m + 1 (the last row when ongoing), negated (EnergyTerms::work_contact_J): over a whole
//    impact the elastic energy stored comes back, so this is what plastic flow and damping
//    took; it includes the asperity contact's work over the same span. For an ongoing impact it
//    also holds the elastic energy still stored.

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace opshock {

struct ShockHistoryRow;  // solvers/analysis/shock_run.hpp

struct Impact {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double start_time_s = kNaN;
  double peak_time_s = kNaN;
  double end_time_s = kNaN;  // NaN: still going at the end of the run
  bool ongoing = false;
  double peak_force_N = 0.0;
  double impulse_N_s = 0.0;
  double impulse_error_N_s = 0.0;
  double max_pressure_Pa = 0.0;
  double max_penetration_m = 0.0;
  Eigen::Vector2d point_m = Eigen::Vector2d::Constant(kNaN);
  double energy_dissipated_J = 0.0;
  // The integrator landed a step on the onset (row j - 1, or row j when it ended within the
  // tolerance below zero).
  bool landed_on_onset = false;
  int first_row = 0, last_row = 0;  // the interpenetrating rows j..m of the history
};

// The impacts of a history (header comment), in time order; none when its rows carry no
// event values (NaN: no head-disk contact).
std::vector<Impact> find_impacts(const std::vector<ShockHistoryRow>& history);

// The slaps of a run whose air bearing broke: the first slap is the first impact that starts
// after the break; the later slaps, every impact after it, are reported as an envelope. Their
// single figures (which rebound comes when, and how hard) change by tens of percent with
// perturbations far below the model's accuracy (a gram load changed by 1e-6 of itself, Newton's
// tolerance by 10 x; docs/validation.md, "The later slaps"), while the envelope's figures, the
// largest of them and their sums, stay within a few percent.
struct SlapEnvelope {
  int first_slap = -1;       // index into the impacts; -1: no break, or no impact after it
  int later_slaps = 0;       // impacts after the first slap
  double max_peak_force_N = 0.0;      // of the later slaps
  double total_impulse_N_s = 0.0;
  double max_penetration_m = 0.0;
  double max_pressure_Pa = 0.0;
  double energy_dissipated_J = 0.0;   // summed
  double last_end_time_s = Impact::kNaN;  // the last later slap's release (NaN: still going)
};
// The envelope of `impacts` (find_impacts, in time order) for a break at break_time_s (NaN: the
// air bearing did not break, and there is no slap).
SlapEnvelope slap_envelope(const std::vector<Impact>& impacts, double break_time_s);

}  // namespace opshock
