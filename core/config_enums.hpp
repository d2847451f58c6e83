#pragma once
// The choices of the configuration (enum-valued keys). Each enum has a to_string giving the
// word a config file uses for it; EnumValues lists its values, so the parser, the list of
// allowed values and print-default derive from to_string without repeating the words.

#include "core/slip_model.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace opshock {

// Shape of the base acceleration pulse a(t) (DESIGN.md 1, 2.6).
enum class ShockShape { kHalfSine, kHaversine, kSquare, kTriangle, kTabulated };
std::string to_string(ShockShape shape);  // "half_sine", "haversine", ...

// Sparse direct solver of the Newton systems (solvers/linear_solver.hpp's factory takes it).
enum class LinearSolverKind { kUmfpack, kCholmod };
std::string to_string(LinearSolverKind kind);  // "umfpack", "cholmod"

// How Newton solves each linear system J dx = -r (solvers/newton_solver.hpp): with the LU
// factorization (kDirect), or by GMRES on the current Jacobian preconditioned by a kept,
// possibly stale, factorization (kKrylov).
enum class LinearIteration { kDirect, kKrylov };
std::string to_string(LinearIteration iteration);  // "direct", "krylov"

// How a time step couples the air bearing to the structures (DESIGN.md 3).
enum class CouplingScheme { kMonolithic, kPartitioned };
std::string to_string(CouplingScheme scheme);  // "monolithic", "partitioned"

// EnumValues<E>::all lists every value of E, in the order the choices are shown.
template <class Enum>
struct EnumValues;

template <>
struct EnumValues<SlipModel> {
  static constexpr std::array<SlipModel, 4> all{SlipModel::kContinuum, SlipModel::kFirstOrder,
                                                SlipModel::kSecondOrder, SlipModel::kFukuiKaneko};
};
template <>
struct EnumValues<ShockShape> {
  static constexpr std::array<ShockShape, 5> all{ShockShape::kHalfSine, ShockShape::kHaversine,
                                                 ShockShape::kSquare, ShockShape::kTriangle,
                                                 ShockShape::kTabulated};
};
template <>
struct EnumValues<LinearSolverKind> {
  static constexpr std::array<LinearSolverKind, 2> all{LinearSolverKind::kUmfpack,
                                                       LinearSolverKind::kCholmod};
};
template <>
struct EnumValues<LinearIteration> {
  static constexpr std::array<LinearIteration, 2> all{LinearIteration::kDirect,
                                                      LinearIteration::kKrylov};
};
template <>
struct EnumValues<CouplingScheme> {
  static constexpr std::array<CouplingScheme, 2> all{CouplingScheme::kMonolithic,
                                                     CouplingScheme::kPartitioned};
};

// The value whose to_string is `word` (exact, case-sensitive), or nullopt.
template <class Enum>
std::optional<Enum> enum_from_string(std::string_view word) {
  for (const Enum value : EnumValues<Enum>::all) {
    if (to_string(value) == word) return value;
  }
  return std::nullopt;
}

}  // namespace opshock
