#pragma once
// The one check of an options or parameter struct's field, with the one message format:
//   "Bdf2Options.rtol = 2: must be in (0, 1)"
// (the struct, the field, its value as it round-trips, the rule).

#include "core/number_format.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

namespace opshock {

// Throws std::invalid_argument unless `ok`; `rule` completes "must be ..." ("> 0", "in [0, 1)").
inline void require_option(bool ok, std::string_view owner, std::string_view field, double value,
                           std::string_view rule) {
  if (ok) return;
  throw std::invalid_argument(std::string(owner) + "." + std::string(field) + " = " +
                              format_shortest(value) + ": must be " + std::string(rule));
}

}  // namespace opshock
