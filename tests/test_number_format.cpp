// Number text (core/number_format.hpp): the shortest form of a double and its TOML float form
// read back exactly, on random bit patterns and on written examples.

#include "core/number_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace opshock {
namespace {

TEST(NumberFormat, ShortestFormReadsBackExactly) {
  std::mt19937_64 random(20240601);
  for (int i = 0; i < 100000; ++i) {
    double value;
    const std::uint64_t bits = random();
    std::memcpy(&value, &bits, sizeof value);
    if (!std::isfinite(value)) continue;
    const std::string text = format_shortest(value);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    ASSERT_EQ(std::strtod(format_toml_float(value).c_str(), nullptr), value) << text;
  }
  EXPECT_EQ(format_shortest(1.806e-5), "1.806e-05");
  EXPECT_EQ(format_shortest(0.0007), "0.0007");
  EXPECT_EQ(format_shortest(101325.0), "101325");
  EXPECT_EQ(format_shortest(70e9), "7e+10");
  EXPECT_EQ(format_toml_float(3600.0), "3600.0");
  EXPECT_EQ(format_toml_float(-0.0), "-0.0");
  EXPECT_EQ(format_toml_float(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace opshock
