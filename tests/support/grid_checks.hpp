#pragma once
// Checks of a 1-D grid (core/tensor_grid.hpp): a position is one of its faces; the faces
// increase from 0 to the length, and the widths and centres follow from them.

#include "core/tensor_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>

namespace opshock::test_support {

inline bool is_face(const Grid1D& g, double s) {
  return std::find(g.faces.begin(), g.faces.end(), s) != g.faces.end();
}

inline void expect_valid_grid(const Grid1D& g, double length, int cells) {
  ASSERT_EQ(g.cells(), cells);
  ASSERT_EQ(g.faces.size(), static_cast<std::size_t>(cells) + 1);
  EXPECT_EQ(g.faces.front(), 0.0);
  EXPECT_EQ(g.faces.back(), length);
  for (int i = 0; i < cells; ++i) {
    EXPECT_GT(g.faces[i + 1], g.faces[i]) << "face " << i + 1;
    EXPECT_DOUBLE_EQ(g.widths[i], g.faces[i + 1] - g.faces[i]);
    EXPECT_DOUBLE_EQ(g.centers[i], 0.5 * (g.faces[i] + g.faces[i + 1]));
  }
}

}  // namespace opshock::test_support
