// The clustered, snapped 1-D grid of the tensor grid (core/tensor_grid.hpp): faces that increase
// and span the length, uniform cells without bumps, features snapped onto faces, refinement
// near features and at the trailing edge, the bounded growth ratio, and bad input.

#include "core/tensor_grid.hpp"

#include "support/expect_invalid.hpp"
#include "support/grid_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace opshock {
namespace {

using test_support::expect_invalid;
using test_support::expect_valid_grid;
using test_support::is_face;

// Positions computed by the grid generator agree to a few ulps of the length.
constexpr double kPositionTolerance = 1e-14;

TEST(ClusteredGrid, FacesIncreaseAndSpanTheLength) {
  ClusteringOptions o;
  o.features = {0.1, 0.37, 0.62, 0.9};
  o.end_amplitude = 7.0;
  const Grid1D g = make_clustered_grid(1.0, 40, o);
  expect_valid_grid(g, 1.0, 40);
}

TEST(ClusteredGrid, UniformWithoutBumps) {
  ClusteringOptions o;
  const Grid1D g = make_clustered_grid(2.0, 8, o);
  expect_valid_grid(g, 2.0, 8);
  for (double h : g.widths) EXPECT_NEAR(h, 0.25, kPositionTolerance);
}

TEST(ClusteredGrid, SnappedFeaturesAreFaces) {
  ClusteringOptions o;
  o.features = {0.62, 0.1, 0.37, 0.9, 0.1};  // unsorted, one repeated
  const Grid1D g = make_clustered_grid(1.0, 40, o);
  for (double s : o.features) EXPECT_TRUE(is_face(g, s)) << "feature " << s;
}

TEST(ClusteredGrid, FinerNearAnIsolatedFeature) {
  ClusteringOptions o;
  o.features = {0.5};
  const int n = 100;
  const Grid1D g = make_clustered_grid(1.0, n, o);
  ASSERT_TRUE(is_face(g, 0.5));
  const double mean = 1.0 / n;
  const double smallest = *std::min_element(g.widths.begin(), g.widths.end());
  // Isolated feature, a = 3, w = 0.02 L (narrow enough for the growth bound, so not
  // widened): cells hold (1 + 2 a w / L) / n of the integral of g; at the feature g = 1 + a,
  // far from it g = 1. Discretization of the bump shifts the widths by a few per cent.
  const double integral_per_cell = (1.0 + 2.0 * 3.0 * 0.02) / n;
  EXPECT_NEAR(smallest, integral_per_cell / 4.0, 0.1 * integral_per_cell / 4.0);
  const int at = static_cast<int>(std::find(g.faces.begin(), g.faces.end(), 0.5) - g.faces.begin());
  EXPECT_EQ(g.widths[at], smallest);  // next to the feature
  EXPECT_NEAR(g.widths.front(), integral_per_cell, 0.01 * integral_per_cell);
  EXPECT_GT(g.widths.front(), mean);
}

TEST(ClusteredGrid, TrailingEdgeHasTheSmallestCells) {
  ClusteringOptions o;
  o.features = {0.1, 0.3, 0.8, 0.95};
  o.end_amplitude = 7.0;
  const int n = 64;
  const Grid1D g = make_clustered_grid(1.0, n, o);
  const auto smallest = std::min_element(g.widths.begin(), g.widths.end());
  EXPECT_EQ(smallest - g.widths.begin(), n - 1);
  EXPECT_LT(g.widths.back(), 0.3 / n);
  // At the leading edge, far from any bump, cells are coarser than the mean.
  EXPECT_GT(g.widths.front(), 1.0 / n);
}

TEST(ClusteredGrid, GrowthRatioBounded) {
  ClusteringOptions o;
  o.features = {0.1, 0.3, 0.31, 0.5, 0.77, 0.8};
  o.end_amplitude = 7.0;
  o.feature_amplitude = 6.0;
  o.width_fraction = 0.002;  // too sharp for the bound: the generator must widen the bumps
  for (int n : {16, 40, 128, 400}) {
    o.snap = false;
    const Grid1D unsnapped = make_clustered_grid(1.0, n, o);
    EXPECT_LE(max_growth_ratio(unsnapped), o.max_growth_ratio) << n << " cells";
    o.snap = true;
    const Grid1D snapped = make_clustered_grid(1.0, n, o);
    expect_valid_grid(snapped, 1.0, n);
    EXPECT_LE(max_growth_ratio(snapped), 1.0 / o.min_snap_ratio + 1e-12) << n << " cells";
  }
}

TEST(ClusteredGrid, ImpossibleSnapLeavesFeatureInsideACell) {
  ClusteringOptions o;
  o.features = {0.5, 0.503};  // closer than min_snap_ratio times a cell
  const Grid1D g = make_clustered_grid(1.0, 10, o);
  expect_valid_grid(g, 1.0, 10);
  const int snapped = is_face(g, 0.5) + is_face(g, 0.503);
  EXPECT_EQ(snapped, 1);
  for (int i = 0; i < g.cells(); ++i) {
    const double lo = std::min(g.widths[i], i + 1 < g.cells() ? g.widths[i + 1] : g.widths[i]);
    const double hi = std::max(g.widths[i], i + 1 < g.cells() ? g.widths[i + 1] : g.widths[i]);
    EXPECT_GE(lo, o.min_snap_ratio * hi);
  }
}

TEST(ClusteredGrid, FeaturesAtTheEndsAreAccepted) {
  ClusteringOptions o;
  o.features = {0.0, 1.0, 1e-9};  // 1e-9 cannot be snapped without a sliver cell
  const Grid1D g = make_clustered_grid(1.0, 12, o);
  expect_valid_grid(g, 1.0, 12);
  EXPECT_FALSE(is_face(g, 1e-9));
}

TEST(ClusteredGrid, RejectsBadInput) {
  const ClusteringOptions o;
  expect_invalid([&] { make_clustered_grid(1.0, 1, o); }, "cells must be >= 2, got 1");
  expect_invalid([&] { make_clustered_grid(0.0, 10, o); }, "length must be positive");
  expect_invalid([&] { make_clustered_grid(-1.0, 10, o); }, "got -1");
  ClusteringOptions outside;
  outside.features = {0.5, 1.5};
  expect_invalid([&] { make_clustered_grid(1.0, 10, outside); },
                 "features[1] = 1.5 lies outside [0, length = 1]");
  ClusteringOptions nan_feature;
  nan_feature.features = {std::nan("")};
  expect_invalid([&] { make_clustered_grid(1.0, 10, nan_feature); }, "features[0]");
  ClusteringOptions growth;
  growth.max_growth_ratio = 1.0;
  expect_invalid([&] { make_clustered_grid(1.0, 10, growth); }, "max_growth_ratio = 1");
  ClusteringOptions snap;
  snap.min_snap_ratio = 1.0;
  expect_invalid([&] { make_clustered_grid(1.0, 10, snap); }, "min_snap_ratio = 1");
  ClusteringOptions amplitude;
  amplitude.end_amplitude = -2.0;
  expect_invalid([&] { make_clustered_grid(1.0, 10, amplitude); }, "end_amplitude = -2");
  expect_invalid([] { grid_from_faces({0.0, 0.5, 0.5, 1.0}); }, "faces[2]");
  expect_invalid([] { grid_from_faces({0.1, 1.0}); }, "faces[0] must be 0");
}

// ---------------------------------------------------------------- depths

}  // namespace
}  // namespace opshock
