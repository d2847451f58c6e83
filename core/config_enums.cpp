#include "core/config_enums.hpp"

namespace opshock {

std::string to_string(ShockShape shape) {
  switch (shape) {
    case ShockShape::kHalfSine: return "half_sine";
    case ShockShape::kHaversine: return "haversine";
    case ShockShape::kSquare: return "square";
    case ShockShape::kTriangle: return "triangle";
    case ShockShape::kTabulated: return "tabulated";
  }
  return {};
}

std::string to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kUmfpack: return "umfpack";
    case LinearSolverKind::kCholmod: return "cholmod";
  }
  return {};
}

std::string to_string(LinearIteration iteration) {
  switch (iteration) {
    case LinearIteration::kDirect: return "direct";
    case LinearIteration::kKrylov: return "krylov";
  }
  return "unknown";
}

std::string to_string(CouplingScheme scheme) {
  switch (scheme) {
    case CouplingScheme::kMonolithic: return "monolithic";
    case CouplingScheme::kPartitioned: return "partitioned";
  }
  return {};
}

}  // namespace opshock
