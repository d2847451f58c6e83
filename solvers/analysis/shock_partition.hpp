#pragma once
// The shock step system (models/shock_system.hpp) split as the reference study's partitioned
// scheme splits it (solvers/partitioned_step_solver.hpp): first the air bearing, i.e. the
// pressures P and the loads f (Reynolds and load rows) at the given relative attitude r and
// rate w; then the structures, i.e. both structures' modal coordinates and velocities, the
// slider and disk-plane attitudes s, d, and w, r (modal and kinematic rows) under the given
// loads. The interface is r, its angles weighted by the slider's half length.

#include "models/shock_system.hpp"
#include "solvers/partitioned_step_solver.hpp"

namespace opshock {

Partition air_bearing_structure_partition(const ShockSystem& system);

}  // namespace opshock
