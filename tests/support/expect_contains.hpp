#pragma once
// EXPECT_CONTAINS(text, part): `part` occurs in `text` (shows both when it does not).

#include <gtest/gtest.h>

#include <string>

namespace opshock::test_support {

inline ::testing::AssertionResult contains(const char* text_expression,
                                           const char* part_expression, const std::string& text,
                                           const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text_expression << " does not contain "
                                       << part_expression << "\n  text: " << text
                                       << "\n  part: " << part;
}

}  // namespace opshock::test_support

#define EXPECT_CONTAINS(text, part) \
  EXPECT_PRED_FORMAT2(::opshock::test_support::contains, text, part)
