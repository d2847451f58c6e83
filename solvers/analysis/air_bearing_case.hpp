#pragma once
// The air-bearing model of a case: its slider geometry and the Reynolds model on the slider's
// grid (clustered and snapped to the ABS), built from plain parameters (case_setup.hpp makes
// them from a configuration).

#include "models/reynolds.hpp"
#include "models/slider_geometry.hpp"

namespace opshock {

struct AirBearingParams {
  SliderGeometryParams slider;
  int cells_x = 0;  // grid cells along the slider length
  int cells_y = 0;  // grid cells across the width
  AirProperties air;
  DiskMotion disk_motion;
  ReynoldsOptions reynolds;
};

// The ReynoldsModel refers to `slider`: an AirBearingCase is neither copied nor moved.
struct AirBearingCase {
  SliderGeometry slider;
  ReynoldsModel reynolds;
  explicit AirBearingCase(const AirBearingParams& params);
  AirBearingCase(const AirBearingCase&) = delete;
  AirBearingCase& operator=(const AirBearingCase&) = delete;
};

}  // namespace opshock
