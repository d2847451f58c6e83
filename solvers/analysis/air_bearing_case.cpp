#include "solvers/analysis/air_bearing_case.hpp"

namespace opshock {

AirBearingCase::AirBearingCase(const AirBearingParams& params)
    : slider(params.slider),
      reynolds(slider, make_abs_grid(slider, params.cells_x, params.cells_y), params.air,
               params.disk_motion, params.reynolds) {}

}  // namespace opshock
