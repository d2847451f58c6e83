#include "core/number_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace opshock {
namespace {

std::string shortest_in(double value, std::chars_format format) {
  // Large enough for the shortest fixed form of any double (up to 309 digits) and sign.
  std::array<char, 400> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, format);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace

std::string format_shortest(double value) {
  if (!std::isfinite(value)) return shortest_in(value, std::chars_format::general);
  // Both forms read back exactly. Like %g: scientific below 1e-4 ("1.806e-05"); above, fixed
  // ("0.0007", "101325") unless it is more than one character longer ("7e+10").
  std::string scientific = shortest_in(value, std::chars_format::scientific);
  if (value != 0.0 && std::abs(value) < 1e-4) return scientific;
  std::string fixed = shortest_in(value, std::chars_format::fixed);
  return fixed.size() <= scientific.size() + 1 ? fixed : scientific;
}

std::string format_toml_float(double value) {
  std::string text = format_shortest(value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // "n": nan, inf
  return text;
}

bool parse_number(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') {  // from_chars takes no leading '+'
    ++first;
    if (first != last && *first == '-') return false;  // "+-5": one sign only
  }
  if (first == last) return false;
  const auto [end, error] = std::from_chars(first, last, value, std::chars_format::general);
  return error == std::errc() && end == last;
}

std::string describe_bytes(std::size_t bytes) {
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  constexpr std::size_t kKiB = std::size_t{1} << 10;
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  if (bytes >= kKiB && bytes % kKiB == 0) return std::to_string(bytes / kKiB) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string describe_bytes_approximately(double bytes) {
  char text[32];
  constexpr double kMiB = 1024.0 * 1024.0, kGiB = 1024.0 * kMiB;
  if (bytes >= kGiB) std::snprintf(text, sizeof text, "%.3g GiB", bytes / kGiB);
  else if (bytes >= kMiB) std::snprintf(text, sizeof text, "%.3g MiB", bytes / kMiB);
  else std::snprintf(text, sizeof text, "%.3g KiB", bytes / 1024.0);
  return text;
}

}  // namespace opshock
