#include "core/transient_system.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace opshock {

TransientStep::TransientStep(TransientSystem& system) : system_(system) {
  level_.history_per_s = Eigen::VectorXd::Zero(system_.storage_size());
  level_.memory = system_.initial_memory();
}

void TransientStep::set_level(TimeLevel level) {
  if (level.history_per_s.size() != system_.storage_size())
    throw std::invalid_argument("TransientStep::set_level: history of " +
                                std::to_string(level.history_per_s.size()) + " values for " +
                                std::to_string(system_.storage_size()) + " storage quantities");
  level_ = std::move(level);
}

}  // namespace opshock
