#pragma once
// expect_invalid(f, fragment): calling f throws std::invalid_argument whose message contains
// `fragment`.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace opshock::test_support {

template <class F>
void expect_invalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << fragment << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << fragment << "\"";
  }
}

}  // namespace opshock::test_support
