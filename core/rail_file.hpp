#pragma once
// CML Air's rail.dat: the slider design file of CML Air / Quick4 and of CML's shock and
// load/unload simulators, read as Quick4 reads it (free-format Fortran numbers, lengths in
// metres, slider frame of DESIGN.md: x from the leading edge, y across the width).
//
//  1. two header lines (version text, ignored);
//  2. xl yl zl: slider length, width, thickness;
//  3. numRails numWalls;
//  4. per rail: npoints istep; npoints lines x y wallindex (a polygon; wallindex of vertex i
//     names the wall of the edge from vertex i to vertex i + 1, 0 a vertical edge); then,
//     istep != 0, one line with the rail's recess depth (a step), istep == 0, one line with
//     three depths, the recess at its first three vertices (a ramp: the plane through them);
//  5. numWalls > 0: one line with the number of points of each wall profile; per wall two
//     lines, the distances from the rail edge and the recess at those distances;
//  6. xt ht rebase: leading-edge taper length [m], taper angle [rad], base recess [m];
//  7. crown camber twist [m];
//  8. two lines: x and y of the points of interest [m].
//
// Free format as Fortran's list-directed READ: values separated by blanks or commas, a read
// that needs more values than its line holds continues on the next lines, and what a line
// holds beyond the values a read needs is ignored; exponents may be written with D as well
// as E. Anything the format holds that opshock does not model is refused, never dropped.

#include "core/config.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace opshock {

// What a rail.dat describes, in opshock's terms (core/config.hpp).
struct RailDesign {
  double length_m = 0.0;
  double width_m = 0.0;
  double thickness_m = 0.0;
  double crown_m = 0.0;
  double camber_m = 0.0;
  double twist_m = 0.0;
  double taper_length_m = 0.0;
  double taper_angle_rad = 0.0;
  // The base recess as a first layer over the whole slider (named "base recess"), then one
  // layer per rail in file order (named "rail 1", "rail 2", ...), each with one polygon.
  std::vector<SurfaceLayer> layers;
  std::vector<WallProfile> walls;
  std::vector<Point2D> points_of_interest_m;
};

// The design in place of the slider's size, crown, camber, twist, taper, points of interest,
// layers and walls; the nominal point becomes the trailing-edge centre when
// move_nominal_point (the default nominal point's meaning). The rest of the slider (density,
// edge blend) is kept.
inline void apply_rail_design(RailDesign design, SliderConfig& s, bool move_nominal_point) {
  s.length_m = design.length_m;
  s.width_m = design.width_m;
  s.thickness_m = design.thickness_m;
  s.crown_m = design.crown_m;
  s.camber_m = design.camber_m;
  s.twist_m = design.twist_m;
  s.taper_length_m = design.taper_length_m;
  s.taper_angle_rad = design.taper_angle_rad;
  s.points_of_interest_m = std::move(design.points_of_interest_m);
  s.layers = std::move(design.layers);
  s.walls = std::move(design.walls);
  if (move_nominal_point) s.nominal_point_m = {s.length_m, 0.5 * s.width_m};
}

// A bad file: what() is "<file>:<line>: <what is wrong>" (line 1-based; the last line for a
// truncated file).
class RailFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and checks a design. Throws RailFileError for a file that cannot be read or is bad:
// truncated, a non-number, non-finite or subnormal number, a non-integer count, counts out of
// range, a non-positive or non-finite size, a polygon with fewer than 3 vertices, a repeated
// vertex, self-intersecting, with zero area or leaving the slider, a wall index out of range, a
// ramp through collinear vertices, negative depths, wall distances not increasing, x and y lines
// of the points of interest of different lengths, a point of interest off the slider, or
// anything after the points of interest. What it accepts, the configuration and the slider
// geometry built from it accept (but for a wall wider than its corners allow, which only the
// built geometry tells), so it also refuses: a size, crown, camber or twist outside the range
// of its slider key (core/config_schema.cpp: sizes up to 10 mm, the profile within 1 um), a
// taper with only one of xt and ht > 0, vertices within kSliderOutlineTolerance_m (1e-12 m)
// of the next or an area within its square of 0 (the slider, a rail, the taper), a wall on a
// ramp, a ramp whose first three vertices span too small a triangle or whose plane (as
// depth_plane_coefficients computes it) is below 0 or as deep as the slider at any vertex,
// and a wall reaching farther than the slider's diagonal.
RailDesign read_rail_file(const std::filesystem::path& path);
// The same from text; source_name stands for the file in messages.
RailDesign parse_rail_text(std::string_view text, std::string_view source_name);

}  // namespace opshock
