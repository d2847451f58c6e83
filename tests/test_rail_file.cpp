// The CML Air rail.dat reader (core/rail_file.hpp): a full design read into exactly the
// expected RailDesign, Fortran's free format (D exponents, commas, CR LF, a read continuing on
// the next line, values past a read's needs ignored), one bad file of each kind with the line
// and the fault its message names, a missing file, and the shipped example
// (tools/examples/femto_rail.dat) as the default slider.

#include "core/rail_file.hpp"

#include "core/config.hpp"
#include "support/expect_contains.hpp"
#include "support/temp_folder_test.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#ifndef OPSHOCK_EXAMPLES_DIR
#error "OPSHOCK_EXAMPLES_DIR (the source tree's tools/examples) must be defined"
#endif

namespace opshock {

// Readable failures of the comparisons below.
void PrintTo(const Point2D& p, std::ostream* os) { *os << "(" << p.x_m << ", " << p.y_m << ")"; }
void PrintTo(const DepthPoint& p, std::ostream* os) {
  *os << "(" << p.x_m << ", " << p.y_m << ": " << p.depth_m << ")";
}

namespace {

// A design with every item of the format: two step rails (a rectangle whose edges 2-3 and
// 4-1 carry walls 1 and 2, a triangle at the air-bearing surface), a ramp (whose edges are
// vertical: the configuration puts walls on steps only), two wall profiles, a taper, crown,
// camber and twist, two points of interest.
// Line numbers of the file are the index + 1.
const std::vector<std::string> kFullLines = {
    "CML Air rail file",                     // 1
    "version 7.0 (header text is ignored)",  // 2
    "1.25e-3 1.0e-3 0.3e-3",                 // 3  xl yl zl
    "3 2",                                   // 4  numRails numWalls
    "4 1",                                   // 5  rail 1: step
    "0.0 0.0 0",                             // 6
    "0.2e-3 0.0 1",                          // 7
    "0.2e-3 1.0e-3 0",                       // 8
    "0.0 1.0e-3 2",                          // 9
    "0.2e-6",                                // 10 depth
    "3 1",                                   // 11 rail 2: step
    "0.5e-3 0.2e-3 0",                       // 12
    "0.9e-3 0.5e-3 0",                       // 13
    "0.5e-3 0.8e-3 0",                       // 14
    "0.0",                                   // 15 depth
    "4 0",                                   // 16 rail 3: ramp
    "1.0e-3 0.3e-3 0",                       // 17
    "1.25e-3 0.3e-3 0",                      // 18
    "1.25e-3 0.7e-3 0",                      // 19
    "1.0e-3 0.7e-3 0",                       // 20
    "1.0e-6 0.5e-6 0.5e-6",                  // 21 depths at vertices 1-3
    "3 2",                                   // 22 points of walls 1, 2
    "0.0 1.0e-6 2.0e-6",                     // 23 wall 1 distances
    "0.1e-6 0.5e-6 1.0e-6",                  // 24 wall 1 depths
    "0.0 5.0e-6",                            // 25 wall 2 distances
    "0.0 0.2e-6",                            // 26 wall 2 depths
    "0.1e-3 0.01 1.5e-6",                    // 27 xt ht rebase
    "20e-9 3e-9 -1e-9",                      // 28 crown camber twist
    "1.25e-3 0.6e-3",                        // 29 POI x
    "0.5e-3 0.5e-3",                         // 30 POI y
};

std::string join(const std::vector<std::string>& lines, const std::string& end = "\n") {
  std::string text;
  for (const std::string& line : lines) text += line + end;
  return text;
}

// kFullLines with line `number` (1-based) replaced by `text`.
std::string full_with_line(int number, const std::string& text) {
  std::vector<std::string> lines = kFullLines;
  lines.at(static_cast<std::size_t>(number - 1)) = text;
  return join(lines);
}

// The first `count` lines of kFullLines.
std::string full_up_to_line(int count) {
  return join(std::vector<std::string>(kFullLines.begin(), kFullLines.begin() + count));
}

RailDesign expected_full_design() {
  RailDesign d;
  d.length_m = 1.25e-3;
  d.width_m = 1.0e-3;
  d.thickness_m = 0.3e-3;
  d.crown_m = 20e-9;
  d.camber_m = 3e-9;
  d.twist_m = -1e-9;
  d.taper_length_m = 0.1e-3;
  d.taper_angle_rad = 0.01;
  d.layers = {
      {"base recess",
       1.5e-6,
       {{{0.0, 0.0}, {1.25e-3, 0.0}, {1.25e-3, 1.0e-3}, {0.0, 1.0e-3}}},
       {},
       {}},
      {"rail 1",
       0.2e-6,
       {{{0.0, 0.0}, {0.2e-3, 0.0}, {0.2e-3, 1.0e-3}, {0.0, 1.0e-3}}},
       {},
       {{0, 1, 0, 2}}},
      {"rail 2", 0.0, {{{0.5e-3, 0.2e-3}, {0.9e-3, 0.5e-3}, {0.5e-3, 0.8e-3}}}, {}, {}},
      {"rail 3",
       0.0,
       {{{1.0e-3, 0.3e-3}, {1.25e-3, 0.3e-3}, {1.25e-3, 0.7e-3}, {1.0e-3, 0.7e-3}}},
       {{1.0e-3, 0.3e-3, 1.0e-6}, {1.25e-3, 0.3e-3, 0.5e-6}, {1.25e-3, 0.7e-3, 0.5e-6}},
       {}},
  };
  d.walls = {{{0.0, 1.0e-6, 2.0e-6}, {0.1e-6, 0.5e-6, 1.0e-6}}, {{0.0, 5.0e-6}, {0.0, 0.2e-6}}};
  d.points_of_interest_m = {{1.25e-3, 0.5e-3}, {0.6e-3, 0.5e-3}};
  return d;
}

// Field by field, so that a failure names the field (exact: the reader must reproduce the
// written decimal values bit for bit).
void expect_same_design(const RailDesign& actual, const RailDesign& expected) {
  EXPECT_EQ(actual.length_m, expected.length_m);
  EXPECT_EQ(actual.width_m, expected.width_m);
  EXPECT_EQ(actual.thickness_m, expected.thickness_m);
  EXPECT_EQ(actual.crown_m, expected.crown_m);
  EXPECT_EQ(actual.camber_m, expected.camber_m);
  EXPECT_EQ(actual.twist_m, expected.twist_m);
  EXPECT_EQ(actual.taper_length_m, expected.taper_length_m);
  EXPECT_EQ(actual.taper_angle_rad, expected.taper_angle_rad);
  ASSERT_EQ(actual.layers.size(), expected.layers.size());
  for (std::size_t i = 0; i < expected.layers.size(); ++i) {
    SCOPED_TRACE("layer " + std::to_string(i));
    EXPECT_EQ(actual.layers[i].name, expected.layers[i].name);
    EXPECT_EQ(actual.layers[i].depth_m, expected.layers[i].depth_m);
    EXPECT_EQ(actual.layers[i].polygons, expected.layers[i].polygons);
    EXPECT_EQ(actual.layers[i].depth_plane, expected.layers[i].depth_plane);
    EXPECT_EQ(actual.layers[i].walls, expected.layers[i].walls);
  }
  ASSERT_EQ(actual.walls.size(), expected.walls.size());
  for (std::size_t i = 0; i < expected.walls.size(); ++i) {
    SCOPED_TRACE("wall " + std::to_string(i + 1));
    EXPECT_EQ(actual.walls[i].distances_m, expected.walls[i].distances_m);
    EXPECT_EQ(actual.walls[i].depths_m, expected.walls[i].depths_m);
  }
  EXPECT_EQ(actual.points_of_interest_m, expected.points_of_interest_m);
}

// The RailFileError message of parsing `text` as "design.dat"; fails the test if it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_rail_text(text, "design.dat");
  } catch (const RailFileError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a RailFileError for:\n" << text;
  return {};
}

// The suite's fixture (GoogleTest takes one per suite): a folder of its own per test, left
// empty by the tests that read no file.
class RailFile : public test_support::TempFolderTest {
 protected:
  RailFile() : TempFolderTest("opshock_test_rail_file_") {}
};

TEST_F(RailFile, FullDesignParsesIntoExactlyTheExpectedDesign) {
  expect_same_design(parse_rail_text(join(kFullLines), "design.dat"), expected_full_design());
}

TEST_F(RailFile, FortranFreeFormat) {
  // CR LF ends, D and d exponents, commas and tabs, blank lines (no values), a read that
  // continues on the next lines, and values beyond what a read needs dropped.
  const std::vector<std::string> lines = {
      "CML Air rail file",
      "version 7.0",
      "1.25D-3, 1.0d-3,\t0.3E-3   xl yl zl",  // commas, tabs, D exponents, trailing words
      "3,2",                                  // a comma with no blank
      "",                                     // a blank line holds no values
      "4 1 99 -5",
      "0.0 0.0 0 7.5",
      "0.2e-3",  // vertex 2: x, y and wall index on three lines
      "0.0",
      "1",
      "0.2e-3 1.0e-3 0",
      "0.0 1.0e-3 2",
      "0.2e-6 0.7e-6 the rest is dropped",
      "3 1",
      "0.5D-03 0.2D-03 0",
      "0.9e-3 0.5e-3 +0",
      "0.5e-3 0.8e-3 0",
      "0.0",
      "4 0",
      "1.0e-3 0.3e-3 0",
      "1.25e-3 0.3e-3 0",
      "1.25e-3 0.7e-3 0",
      "1.0e-3 0.7e-3 0",
      "1.0e-6",  // the ramp's depths continue on the next line
      "0.5e-6 0.5e-6",
      "3",  // and so do the wall point counts
      "2",
      "0.0 1.0e-6 2.0e-6",
      "0.1e-6, 0.5e-6, 1.0e-6",
      "0.0 5.0e-6",
      "0.0 0.2e-6",
      ".1e-3 1D-2 1.5e-6",
      "20E-9 3e-9 -1d-9",
      "1.25e-3,0.6e-3",
      "  0.5e-3\t0.5e-3  ",  // points of interest: commas, blanks, tabs
      "",
      "  ",  // blank lines after them
  };
  expect_same_design(parse_rail_text(join(lines, "\r\n"), "design.dat"), expected_full_design());
  // CR LF alone: the unchanged full design.
  expect_same_design(parse_rail_text(join(kFullLines, "\r\n"), "design.dat"),
                     expected_full_design());
  // The values a read drops are not parsed at all.
  const RailDesign design =
      parse_rail_text(full_with_line(27, "0.1e-3 0.01 1.5e-6 nan abc"), "design.dat");
  EXPECT_EQ(design.layers[0].depth_m, 1.5e-6);
}

TEST_F(RailFile, FileEndingAfterItemSevenHasNoPointsOfInterest) {
  RailDesign expected = expected_full_design();
  expected.points_of_interest_m.clear();
  expect_same_design(parse_rail_text(full_up_to_line(28), "design.dat"), expected);
  expect_same_design(parse_rail_text(full_up_to_line(28) + "\n  \n\n", "design.dat"), expected);
  // Two present but empty lines: no points either.
  expect_same_design(parse_rail_text(full_up_to_line(28) + "\n\n", "design.dat"), expected);
}

TEST_F(RailFile, VerticesWithinTheToleranceAreClampedOntoTheSlider) {
  // 5e-13 m past the trailing edge and below y = 0 (within kSliderOutlineTolerance_m).
  const RailDesign design =
      parse_rail_text(full_with_line(18, "1.2500000005e-3 0.3e-3 0"), "design.dat");
  EXPECT_EQ(design.layers[3].polygons[0][1], (Point2D{1.25e-3, 0.3e-3}));
  EXPECT_EQ(design.layers[3].depth_plane[1].x_m, 1.25e-3);
  const RailDesign below = parse_rail_text(full_with_line(6, "0.0 -5e-13 0"), "design.dat");
  EXPECT_EQ(below.layers[1].polygons[0][0], (Point2D{0.0, 0.0}));
}

TEST_F(RailFile, ZeroRailsLeaveTheBaseRecessOnly) {
  const std::string text = join({"h1", "h2", "1e-3 1e-3 0.2e-3", "0 0", "0 0 2e-6", "0 0 0"});
  const RailDesign design = parse_rail_text(text, "design.dat");
  ASSERT_EQ(design.layers.size(), 1u);
  EXPECT_EQ(design.layers[0].name, "base recess");
  EXPECT_EQ(design.layers[0].depth_m, 2e-6);
  EXPECT_TRUE(design.walls.empty());
  EXPECT_TRUE(design.points_of_interest_m.empty());
}

TEST_F(RailFile, TruncatedFilesNameWhatIsMissingAtTheLastLine) {
  EXPECT_EQ(parse_error(""),
            "design.dat:1: truncated: expected two header lines (item 1) (the file is empty)");
  EXPECT_EQ(parse_error(full_up_to_line(1)),
            "design.dat:1: truncated: expected two header lines (item 1) after line 1");
  EXPECT_EQ(parse_error(full_up_to_line(2)),
            "design.dat:2: truncated: expected the xl yl zl line (item 2) after line 2");
  EXPECT_EQ(parse_error(join({"h1", "h2", "1.25e-3 1.0e-3"})),
            "design.dat:3: truncated: slider size (item 2): expected the slider thickness zl (m) "
            "after line 3");
  EXPECT_EQ(parse_error(full_up_to_line(8)),
            "design.dat:8: truncated: expected the x y wallindex line of rail 1, vertex 4 "
            "(item 4) after line 8");
  EXPECT_EQ(parse_error(full_up_to_line(9)),
            "design.dat:9: truncated: expected the recess depth line of rail 1 (item 4) after "
            "line 9");
  EXPECT_EQ(parse_error(full_up_to_line(20)),
            "design.dat:20: truncated: expected the ramp depths line of rail 3 (item 4) after "
            "line 20");
  EXPECT_EQ(parse_error(full_up_to_line(21)),
            "design.dat:21: truncated: expected the line of the wall profiles' point counts "
            "(item 5) after line 21");
  EXPECT_EQ(parse_error(full_up_to_line(24)),
            "design.dat:24: truncated: expected the distances line of wall 2 (item 5) after "
            "line 24");
  EXPECT_EQ(parse_error(full_up_to_line(26)),
            "design.dat:26: truncated: expected the xt ht rebase line (item 6) after line 26");
  EXPECT_EQ(parse_error(full_up_to_line(27)),
            "design.dat:27: truncated: expected the crown camber twist line (item 7) after "
            "line 27");
  // Blank lines after the last value: the message names the file's last line.
  EXPECT_EQ(parse_error(full_up_to_line(27) + "\n\n"),
            "design.dat:29: truncated: expected the crown camber twist line (item 7) after "
            "line 29");
  EXPECT_EQ(parse_error(full_up_to_line(29)),
            "design.dat:29: truncated: expected the y line of the points of interest (item 8) "
            "after line 29");
}

TEST_F(RailFile, NonNumberNamesTheValueExpected) {
  EXPECT_EQ(parse_error(full_with_line(13, "0.9e-3 abc 0")),
            "design.dat:13: rail 2, vertex 2: expected the y coordinate (m), got 'abc'");
  // On the line a read continues on.
  EXPECT_EQ(parse_error(join({"h1", "h2", "1.25e-3 1.0e-3", "zl"})),
            "design.dat:4: slider size (item 2): expected the slider thickness zl (m), got 'zl'");
  EXPECT_EQ(parse_error(full_with_line(24, "0.1e-6 0.5e-6 1.0q-6")),
            "design.dat:24: wall 1: expected the depth at distance 3 (m), got '1.0q-6'");
  EXPECT_EQ(parse_error(full_with_line(29, "1.25e-3 x")),
            "design.dat:29: point of interest 2: expected the x coordinate (m), got 'x'");
}

TEST_F(RailFile, NonFiniteNumbersAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(3, "1.25e-3 nan 0.3e-3")),
            "design.dat:3: slider size (item 2): the slider width yl (m) is 'nan', not a finite "
            "number");
  EXPECT_EQ(parse_error(full_with_line(28, "20e-9 inf -1e-9")),
            "design.dat:28: crown, camber, twist (item 7): the camber (m) is 'inf', not a finite "
            "number");
  EXPECT_EQ(parse_error(full_with_line(30, "0.5e-3 -inf")),
            "design.dat:30: point of interest 2: the y coordinate (m) is '-inf', not a finite "
            "number");
}

// Found by the rail_file fuzz target: a wall depth of 4.9e-324 m, whose strip's plane
// underflowed to a depth of -4.9e-324 m that the slider geometry refused.
TEST_F(RailFile, SubnormalNumbersAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(24, "0.1e-6 4.9e-324 1.0e-6")),
            "design.dat:24: wall 1: the depth at distance 2 (m) is '4.9e-324', a subnormal "
            "number (nonzero but below 2.2250738585072014e-308 in magnitude), too small to "
            "compute with; write 0 instead");
  EXPECT_CONTAINS(parse_error(full_with_line(6, "0.0 -1e-310 0")),
                  "design.dat:6: rail 1, vertex 1: the y coordinate (m) is '-1e-310', a "
                  "subnormal number");
  // The smallest normal number and zeros are read.
  EXPECT_EQ(
      parse_rail_text(full_with_line(24, "0.1e-6 2.2250738585072014e-308 -0.0"), "design.dat")
          .walls[0]
          .depths_m[1],
      2.2250738585072014e-308);
}

TEST_F(RailFile, CountsMustBeIntegers) {
  EXPECT_EQ(parse_error(full_with_line(4, "3.5 2")),
            "design.dat:4: counts (item 3): expected the number of rails numRails (an integer), "
            "got '3.5'");
  EXPECT_EQ(parse_error(full_with_line(11, "3.0 1")),
            "design.dat:11: rail 2: expected the number of vertices npoints (an integer), got "
            "'3.0'");
  EXPECT_EQ(parse_error(full_with_line(7, "0.2e-3 0.0 1e0")),
            "design.dat:7: rail 1, vertex 2: expected the wall index (an integer), got '1e0'");
  EXPECT_EQ(parse_error(full_with_line(4, "3 99999999999")),
            "design.dat:4: counts (item 3): the number of wall profiles numWalls = 99999999999 "
            "is out of range");
  EXPECT_EQ(parse_error(full_with_line(4, "-1 2")),
            "design.dat:4: counts (item 3): the number of rails numRails = -1 must be >= 0");
  EXPECT_EQ(parse_error(full_with_line(11, "2 1")),
            "design.dat:11: rail 2: the number of vertices npoints = 2; a polygon needs at least "
            "3 vertices");
  EXPECT_EQ(parse_error(full_with_line(22, "3 1")),
            "design.dat:22: wall profiles (item 5): the number of points of wall 2 = 1 must be "
            "at least 2");
}

TEST_F(RailFile, NonPositiveSizesAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(3, "1.25e-3 1.0e-3 -0.3e-3")),
            "design.dat:3: slider size (item 2): the slider thickness zl (m) = -0.3e-3 must be "
            "positive");
  EXPECT_EQ(parse_error(full_with_line(3, "0 1.0e-3 0.3e-3")),
            "design.dat:3: slider size (item 2): the slider length xl (m) = 0 must be positive");
}

TEST_F(RailFile, DepthsOutOfRangeAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(10, "-0.2e-6")),
            "design.dat:10: rail 1: the recess depth (m) = -0.2e-6 must be at least 0 and less "
            "than the slider thickness zl = 0.0003 m");
  EXPECT_EQ(parse_error(full_with_line(21, "1.0e-6 0.5e-6 0.3e-3")),
            "design.dat:21: rail 3: the recess depth at vertex 3 (m) = 0.3e-3 must be at least "
            "0 and less than the slider thickness zl = 0.0003 m");
  EXPECT_EQ(parse_error(full_with_line(26, "0.0 -0.2e-6")),
            "design.dat:26: wall 2: the depth at distance 2 (m) = -0.2e-6 must be at least 0 "
            "and less than the slider thickness zl = 0.0003 m");
  EXPECT_EQ(parse_error(full_with_line(27, "0.1e-3 0.01 -1.5e-6")),
            "design.dat:27: taper and base recess (item 6): the base recess rebase (m) = "
            "-1.5e-6 must be at least 0 and less than the slider thickness zl = 0.0003 m");
}

TEST_F(RailFile, TaperAndProfileOutOfRangeAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(27, "1.3e-3 0.01 1.5e-6")),
            "design.dat:27: taper and base recess (item 6): the taper length xt (m) = 1.3e-3 "
            "must lie in [0, xl = 0.00125]");
  EXPECT_EQ(parse_error(full_with_line(27, "0.1e-3 1.5708 1.5e-6")),
            "design.dat:27: taper and base recess (item 6): the taper angle ht (rad) = 1.5708 "
            "must be at least 0 and less than pi/2");
  EXPECT_CONTAINS(parse_error(full_with_line(27, "1.0e-3 1.0 1.5e-6")),
                  "design.dat:27: taper and base recess (item 6): the taper's depth at the "
                  "leading edge xt * ht = 0.001 m must be less than the slider thickness");
  // Within the configuration's range, but a slider thinner than the crown.
  EXPECT_EQ(parse_error(join({"h1", "h2", "1e-3 1e-3 0.5e-6", "0 0", "0 0 0", "0 0.8e-6 0"})),
            "design.dat:6: crown, camber, twist (item 7): the camber (m) = 0.8e-6 must not "
            "exceed the slider thickness zl = 5e-07 m in magnitude");
}

// What the reader accepts, the configuration it goes into accepts (found by the rail_file
// fuzz target, tests/fuzz): its ranges of slider.length_m, width_m, thickness_m (0, 10 mm]
// and of crown_m, camber_m, twist_m [-1 um, 1 um], and a taper with both or neither of
// xt and ht.
TEST_F(RailFile, ValuesTheConfigurationRefusesAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(3, "20e-3 1.0e-3 0.3e-3")),
            "design.dat:3: slider size (item 2): the slider length xl (m) = 20e-3 is out of "
            "range; slider.length_m allows in (0, 0.01] m");
  EXPECT_EQ(parse_error(full_with_line(3, "1.25e-3 1.0e-3 10.5e-3")),
            "design.dat:3: slider size (item 2): the slider thickness zl (m) = 10.5e-3 is out "
            "of range; slider.thickness_m allows in (0, 0.01] m");
  EXPECT_EQ(parse_rail_text(full_with_line(3, "1.25e-3 10e-3 0.3e-3"), "design.dat").width_m,
            10e-3);
  EXPECT_EQ(parse_error(full_with_line(28, "20e-9 3e-9 -4e-4")),
            "design.dat:28: crown, camber, twist (item 7): the twist (m) = -4e-4 is out of "
            "range; slider.twist_m allows in [-1e-06, 1e-06] m");
  EXPECT_EQ(parse_error(full_with_line(28, "1.5e-6 3e-9 -1e-9")),
            "design.dat:28: crown, camber, twist (item 7): the crown (m) = 1.5e-6 is out of "
            "range; slider.crown_m allows in [-1e-06, 1e-06] m");
  EXPECT_EQ(parse_rail_text(full_with_line(28, "1e-6 -1e-6 1e-6"), "design.dat").camber_m, -1e-6);
  EXPECT_EQ(parse_error(full_with_line(27, "0.1e-3 0 1.5e-6")),
            "design.dat:27: taper and base recess (item 6): the taper length xt (m) = 0.1e-3 "
            "and the taper angle ht (rad) = 0: a taper needs both > 0, no taper both 0");
  EXPECT_CONTAINS(parse_error(full_with_line(27, "0.0 0.01 1.5e-6")),
                  "design.dat:27: taper and base recess (item 6): the taper length xt (m) = 0.0 "
                  "and the taper angle ht (rad) = 0.01: a taper needs both > 0");
  const RailDesign no_taper = parse_rail_text(full_with_line(27, "0 0 1.5e-6"), "design.dat");
  EXPECT_EQ(no_taper.taper_length_m, 0.0);
  EXPECT_EQ(no_taper.taper_angle_rad, 0.0);
}

// The configuration puts sloped walls on a step's edges only.
TEST_F(RailFile, WallOnARampIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(18, "1.25e-3 0.3e-3 1")),
            "design.dat:18: rail 3, vertex 2: the wall index = 1 puts a sloped wall on edge 2-3 "
            "of a ramp (istep = 0); opshock models sloped walls on a step's edges only (give 0, "
            "or istep != 0)");
  // As a step, the same edge carries the wall.
  std::vector<std::string> lines = kFullLines;
  lines[15] = "4 1";
  lines[17] = "1.25e-3 0.3e-3 1";
  const RailDesign step = parse_rail_text(join(lines), "design.dat");
  EXPECT_EQ(step.layers[3].walls, (std::vector<std::vector<int>>{{0, 1, 0, 0}}));
}

// The ramp's plane as the configuration computes it (depth_plane_coefficients) is >= 0 and
// shallower than the slider at every vertex, not only at the three whose depths are given.
TEST_F(RailFile, RampDeeperThanTheSliderOrAboveItAtAnyVertexIsRefused) {
  // Rail 3's plane through 0.2 um at (1.0, 0.3) mm, 0.5 um at (1.25, 0.3) mm and 0.1 um at
  // (1.25, 0.7) mm is -0.2 um at vertex 4 (1.0, 0.7) mm.
  EXPECT_CONTAINS(parse_error(full_with_line(21, "0.2e-6 0.5e-6 0.1e-6")),
                  "design.dat:20: rail 3, vertex 4: the ramp's depth there, -2");
  EXPECT_CONTAINS(parse_error(full_with_line(21, "0.2e-6 0.5e-6 0.1e-6")),
                  " m, must be at least 0 and less than the slider thickness zl = 0.0003 m (the "
                  "plane through the depths at vertices 1-3)");
  // A ramp falling to 0 at vertices 2 and 3, where its plane computes -5.3e-23 m: round-off,
  // which the configuration accepts, and so does the reader.
  const std::vector<std::string> ramp = {
      "h1", "h2", "0.85e-3 0.70e-3 0.23e-3", "1 0", "4 0", "0.0 0.0 0", "0.25e-3 0.0 0",
      "0.25e-3 0.70e-3 0", "0.0 0.70e-3 0", "0.3e-6 0 0", "0 0 2.3e-6", "0 0 0"};
  EXPECT_EQ(parse_rail_text(join(ramp), "design.dat").layers[1].depth_plane[1].depth_m, 0.0);
}

TEST_F(RailFile, RampThroughATinyTriangleIsRefused) {
  // Rail 3's first three vertices 10 nm apart: a triangle of 5e-17 m^2, less than 5e-10 of
  // the slider's 1.25e-6 m^2, which the configuration refuses as collinear.
  std::vector<std::string> lines = kFullLines;
  lines[16] = "1.0e-3 0.3e-3 0";
  lines[17] = "1.00001e-3 0.3e-3 0";
  lines[18] = "1.00001e-3 0.30001e-3 0";
  lines[19] = "1.0e-3 0.7e-3 0";
  EXPECT_CONTAINS(parse_error(join(lines)),
                  "design.dat:16: rail 3 is a ramp (istep = 0) whose first three vertices span a "
                  "triangle of 4.99999");  // 5e-17 m^2 but for the round-off of its vertices
  EXPECT_CONTAINS(parse_error(join(lines)),
                  "m^2, too small against the slider's 1.25e-06 m^2 to set the ramp's plane (at "
                  "least 5e-10 of it); give istep != 0 or reorder its vertices");
}

// The slider geometry's vertex tolerance (1e-12 m, models/slider_geometry.hpp): vertices
// closer are one, an area not above its square is zero; so for the slider and the taper.
TEST_F(RailFile, OutlinesWithinTheVertexToleranceAreRefused) {
  EXPECT_EQ(parse_error(full_with_line(13, "0.5000000005e-3 0.2e-3 0")),
            "design.dat:13: rail 2, vertex 2 lies within 1e-12 m of vertex 1 (on the slider, "
            "vertices that close are one; drop one of them)");
  std::vector<std::string> closing = kFullLines;
  closing[13] = "0.5e-3 0.2000000000005e-3 0";
  EXPECT_EQ(parse_error(join(closing)),
            "design.dat:14: rail 2, vertex 3 lies within 1e-12 m of vertex 1 (on the slider, "
            "vertices that close are one; drop one of them)");
  std::vector<std::string> sliver = kFullLines;
  sliver[11] = "0.0 0.0 0";
  sliver[12] = "1.0e-3 0.0 0";
  sliver[13] = "0.5e-3 1e-21 0";
  EXPECT_EQ(parse_error(join(sliver)),
            "design.dat:11: rail 2 has an area of 5e-25 m^2, not more than (1e-12 m)^2: zero on "
            "the slider");
  EXPECT_EQ(parse_error(full_with_line(3, "1e-12 1.0e-3 0.3e-3")),
            "design.dat:3: slider size (item 2): the slider length xl (m) = 1e-12 must be more "
            "than 1e-12 m, the distance within which vertices on the slider are one");
  EXPECT_EQ(parse_error(full_with_line(27, "1e-13 0.01 1.5e-6")),
            "design.dat:27: taper and base recess (item 6): the taper length xt (m) = 1e-13 is "
            "a taper too short to place on the slider (at most 1e-12 m, or xt * yl at most "
            "(1e-12 m)^2); give 0 0 for no taper");
}

TEST_F(RailFile, SelfIntersectingPolygonIsRefused) {
  // Rail 1's vertices 2 and 3 swapped: a bow tie.
  std::vector<std::string> lines = kFullLines;
  lines[6] = "0.2e-3 1.0e-3 1";
  lines[7] = "0.2e-3 0.0 0";
  EXPECT_EQ(parse_error(join(lines)),
            "design.dat:8: rail 1 is self-intersecting: edge 1-2 crosses edge 3-4 (vertices "
            "counted from 1)");
  // Rail 2's vertices on one line, vertex 3 back between 1 and 2: at vertex 2 the outline
  // turns back along itself.
  std::vector<std::string> folded = kFullLines;
  folded[12] = "0.9e-3 0.2e-3 0";
  folded[13] = "0.7e-3 0.2e-3 0";
  EXPECT_EQ(parse_error(join(folded)),
            "design.dat:13: rail 2 is self-intersecting: edge 2-3 folds back along edge 1-2 "
            "(vertices counted from 1)");
}

TEST_F(RailFile, RepeatedVertexIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(13, "0.5e-3 0.2e-3 0")),
            "design.dat:13: rail 2, vertex 2 repeats vertex 1");
  EXPECT_EQ(parse_error(full_with_line(20, "1.0e-3 0.3e-3 0")),
            "design.dat:20: rail 3, vertex 4 repeats vertex 1 (do not close the polygon by "
            "repeating its first vertex)");
}

TEST_F(RailFile, VertexOffTheSliderIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(13, "1.3e-3 0.5e-3 0")),
            "design.dat:13: rail 2, vertex 2: (1.3e-3, 0.5e-3) lies outside the slider "
            "[0, 0.00125] x [0, 0.001] m (tolerance 1e-12 m)");
  // 2e-12 m below y = 0: beyond the tolerance.
  EXPECT_CONTAINS(parse_error(full_with_line(6, "0.0 -2e-12 0")),
                  "design.dat:6: rail 1, vertex 1: (0.0, -2e-12) lies outside the slider");
}

TEST_F(RailFile, RampThroughCollinearVerticesIsRefused) {
  // Rail 3 a triangle with a fourth vertex on its first edge: vertices 1-3 on y = 0.3e-3.
  std::vector<std::string> lines = kFullLines;
  lines[16] = "1.0e-3 0.3e-3 0";
  lines[17] = "1.125e-3 0.3e-3 0";
  lines[18] = "1.25e-3 0.3e-3 0";
  lines[19] = "1.125e-3 0.7e-3 0";
  EXPECT_EQ(parse_error(join(lines)),
            "design.dat:16: rail 3 is a ramp (istep = 0) whose first three vertices are "
            "collinear; give istep != 0 or reorder its vertices");
  // The same outline as a step: its depth line's first value, the rest dropped.
  lines[15] = "4 1";
  const RailDesign step = parse_rail_text(join(lines), "design.dat");
  EXPECT_EQ(step.layers[3].depth_m, 1.0e-6);
  EXPECT_TRUE(step.layers[3].depth_plane.empty());
}

TEST_F(RailFile, WallIndexOutOfRangeIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(7, "0.2e-3 0.0 3")),
            "design.dat:7: rail 1, vertex 2: the wall index = 3 must lie in [0, 2] (0 a vertical "
            "edge, 1..numWalls = 2 a wall profile)");
  EXPECT_CONTAINS(parse_error(full_with_line(19, "1.25e-3 0.7e-3 -1")),
                  "design.dat:19: rail 3, vertex 3: the wall index = -1 must lie in [0, 2]");
}

TEST_F(RailFile, WallDistancesMustIncrease) {
  EXPECT_EQ(parse_error(full_with_line(23, "0.0 2.0e-6 2.0e-6")),
            "design.dat:23: wall 1: distance 3 (m) = 2.0e-6 must be greater than distance 2 = "
            "2.0e-6 (the distances increase)");
  EXPECT_EQ(parse_error(full_with_line(25, "-1e-6 5.0e-6")),
            "design.dat:25: wall 2: distance 1 (m) = -1e-6 must be >= 0");
}

// A wall reaching beyond the slider, which the slider geometry cannot clip (found by the
// rail_file fuzz target: 2147483648 m, 1e308 m).
TEST_F(RailFile, WallWiderThanTheSliderIsRefused) {
  const std::string wide = parse_error(full_with_line(23, "0.0 1.0e-6 2147483648"));
  EXPECT_CONTAINS(wide,
                  "design.dat:23: wall 1: distance 3 (m) = 2147483648 must not exceed the "
                  "slider's diagonal sqrt(xl^2 + yl^2) = 0.00160078");  // 1.6007810593582 mm
  EXPECT_CONTAINS(wide, " m (no point of the slider lies farther from an edge)");
  EXPECT_EQ(parse_rail_text(full_with_line(23, "0.0 1.0e-6 1.6e-3"), "design.dat")
                .walls[0]
                .distances_m[2],
            1.6e-3);
}

TEST_F(RailFile, PointsOfInterestCountMismatchIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(30, "0.5e-3")),
            "design.dat:30: points of interest (item 8): the y line holds 1 values but the x "
            "line (line 29) holds 2; give one x and one y per point");
  EXPECT_CONTAINS(parse_error(full_with_line(30, "")),
                  "design.dat:30: points of interest (item 8): the y line holds 0 values");
}

TEST_F(RailFile, PointOfInterestOffTheSliderIsRefused) {
  EXPECT_EQ(parse_error(full_with_line(30, "0.5e-3 1.5e-3")),
            "design.dat:30: point of interest 2: y = 1.5e-3 lies outside the slider's "
            "[0, 0.001] m (tolerance 1e-12 m)");
  EXPECT_CONTAINS(parse_error(full_with_line(29, "-1e-6 0.6e-3")),
                  "design.dat:29: point of interest 1: x = -1e-6 lies outside");
}

TEST_F(RailFile, ContentAfterThePointsOfInterestIsRefused) {
  EXPECT_EQ(parse_error(join(kFullLines) + "\n  \n1 0 0\n"),
            "design.dat:33: content after the points of interest (item 8) is not supported: "
            "opshock reads no user-defined geometry regions; remove these lines");
}

TEST_F(RailFile, FortranFeaturesOpshockDoesNotReadAreRefused) {
  // A null value (nothing between two commas) would keep an earlier value.
  EXPECT_CONTAINS(parse_error(full_with_line(3, "1.25e-3,,0.3e-3")),
                  "design.dat:3: slider size (item 2): expected the slider width yl (m), got an "
                  "empty value between commas");
  // A slash ends a read early.
  EXPECT_CONTAINS(parse_error(full_with_line(28, "20e-9 /")),
                  "design.dat:28: crown, camber, twist (item 7): expected the camber (m), got "
                  "'/'");
  EXPECT_CONTAINS(parse_error(full_with_line(23, "3*0.0")),
                  "design.dat:23: wall 1: expected distance 1 (m), got '3*0.0' (repeat counts");
  // Past what the read needs, they are dropped like any other value.
  EXPECT_EQ(parse_rail_text(full_with_line(10, "0.2e-6,, / 3*0"), "design.dat").layers[1].depth_m,
            0.2e-6);
}

TEST_F(RailFile, ReadsAFileAndNamesItInMessages) {
  expect_same_design(read_rail_file(write("rail.dat", join(kFullLines))), expected_full_design());
  const std::filesystem::path bad = write("bad.dat", full_with_line(13, "0.9e-3 abc 0"));
  try {
    read_rail_file(bad);
    ADD_FAILURE() << "bad.dat was read";
  } catch (const RailFileError& error) {
    EXPECT_EQ(std::string(error.what()),
              bad.string() + ":13: rail 2, vertex 2: expected the y coordinate (m), got 'abc'");
  }
}

TEST_F(RailFile, MissingFileIsRefused) {
  const std::filesystem::path missing = dir_ / "no_such_rail.dat";
  try {
    read_rail_file(missing);
    ADD_FAILURE() << "a missing file was read";
  } catch (const RailFileError& error) {
    EXPECT_EQ(std::string(error.what()),
              missing.string() + ": cannot read the rail file (no such file)");
  }
}

TEST_F(RailFile, ShippedFemtoExampleIsTheDefaultSlider) {
  const RailDesign design = read_rail_file(std::string(OPSHOCK_EXAMPLES_DIR) + "/femto_rail.dat");
  const SliderConfig slider = default_config().slider;
  EXPECT_EQ(design.length_m, slider.length_m);
  EXPECT_EQ(design.width_m, slider.width_m);
  EXPECT_EQ(design.thickness_m, slider.thickness_m);
  EXPECT_EQ(design.crown_m, slider.crown_m);
  EXPECT_EQ(design.camber_m, slider.camber_m);
  EXPECT_EQ(design.twist_m, slider.twist_m);
  EXPECT_EQ(design.taper_length_m, 0.0);
  EXPECT_EQ(design.taper_angle_rad, 0.0);
  EXPECT_TRUE(design.walls.empty());
  EXPECT_EQ(design.points_of_interest_m, std::vector<Point2D>{slider.nominal_point_m});

  // The default layers, one per polygon (the base recess is the default's first layer, the
  // whole slider), equal the design's apart from their names.
  std::vector<SurfaceLayer> expected;
  for (const SurfaceLayer& layer : slider.layers) {
    for (const Polygon& polygon : layer.polygons) {
      expected.push_back({"", layer.depth_m, {polygon}, layer.depth_plane, {}});
    }
  }
  ASSERT_EQ(slider.layers.front().polygons.size(), 1u);
  ASSERT_EQ(design.layers.size(), expected.size());
  EXPECT_EQ(design.layers.front().name, "base recess");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("layer " + std::to_string(i));
    SurfaceLayer unnamed = design.layers[i];
    unnamed.name.clear();
    EXPECT_EQ(unnamed.depth_m, expected[i].depth_m);
    EXPECT_EQ(unnamed.polygons, expected[i].polygons);
    EXPECT_TRUE(unnamed == expected[i]);
  }
}

}  // namespace
}  // namespace opshock
