// The polygon checks (core/polygon.hpp) that the slider's layers and the rail reader share:
// segment intersection, each defect of a polygon, and the signed area.

#include "core/polygon.hpp"

#include <gtest/gtest.h>

namespace opshock {
namespace {

TEST(Polygon, SegmentIntersection) {
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 1}, {0, 1}, {1, 0}));      // crossing
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {1, 0}, {2, 1}));      // touching ends
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));      // collinear overlap
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 5}));      // T junction
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));     // collinear apart
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));     // parallel
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 1}, {2, 0}, {1.5, 0.4})); // apart
}

TEST(Polygon, Defects) {
  using Kind = PolygonDefect::Kind;
  EXPECT_FALSE(find_polygon_defect({{0, 0}, {1, 0}, {1, 1}, {0, 1}}).has_value());
  EXPECT_FALSE(find_polygon_defect({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}).has_value());
  EXPECT_EQ(find_polygon_defect({{0, 0}, {1, 0}})->kind, Kind::kTooFewVertices);
  EXPECT_EQ(find_polygon_defect({{0, 0}, {1, 0}, {1, 0}, {0, 1}})->kind, Kind::kRepeatedVertex);
  EXPECT_EQ(find_polygon_defect({{0, 0}, {1, 1}, {1, 0}, {0, 1}})->kind, Kind::kSelfIntersecting);
  EXPECT_EQ(find_polygon_defect({{0, 0}, {2, 0}, {1, 0}, {1, 1}})->kind, Kind::kSelfIntersecting);
  EXPECT_EQ(find_polygon_defect({{0, 0}, {1, 0}, {2, 0}})->kind, Kind::kSelfIntersecting);
  // A vertex touching a non-adjacent edge.
  EXPECT_EQ(find_polygon_defect({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}})->kind,
            Kind::kSelfIntersecting);
  EXPECT_DOUBLE_EQ(signed_area_m2({{0, 0}, {2, 0}, {2, 1}, {0, 1}}), 2.0);
  EXPECT_DOUBLE_EQ(signed_area_m2({{0, 0}, {0, 1}, {2, 1}, {2, 0}}), -2.0);
}

}  // namespace
}  // namespace opshock
