#pragma once
// Measured modes of a suspension (laser Doppler vibrometer, shaker), the data the inverse tool
// (solvers/suspension_fit.hpp) fits the built-in suspension model to.
//
// File format (CSV, UTF-8, comma-separated):
//   # Lines starting with '#' are comments (provenance, units); blank lines are ignored.
//   frequency_Hz,weight,character,load_beam_tip_z,load_beam_tip_edge_z
//   300,1,first bending,1.0,1.0
//   500,1,torsion,0.001,0.8
//   ...
// - A header row, then one row per measured mode, in any order.
// - frequency_Hz (required): finite, > 0, no two rows alike.
// - weight (optional, default 1): the mode's weight in the misfit, finite and > 0.
// - character (optional): the mode's family, "bending", "torsion", "flexure bending" or
//   "flexure torsion", optionally after an ordinal ("first torsion", "2nd bending"); a family
//   without an ordinal takes the next one of its family in ascending frequency. An empty cell
//   leaves the mode to the other pairing rules. See parse_mode_character.
// - shape columns (optional): the mode shape's values at named points of the model
//   (suspension_shape_points(): dimple_z, slider_z, slider_pitch, slider_roll and points of
//   the load beam's axis and edge), in any consistent scale and sign (only MAC uses them). A row gives all of
//   them or leaves all of them empty (no shape measured for that mode).
// Files that break a rule are rejected with std::invalid_argument naming the file, the line
// and the column.

#include "models/suspension.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace opshock {

// A mode character: the family's word and its ordinal within the family (1 = the lowest).
struct ModeCharacter {
  std::string family;  // "bending", "torsion", "flexure bending", "flexure torsion"
  int ordinal = 1;
  bool operator==(const ModeCharacter& o) const {
    return family == o.family && ordinal == o.ordinal;
  }
};
std::string to_string(const ModeCharacter& character);  // "second bending"

// Parses "[ordinal] family" (case and repeated blanks ignored): ordinal words first..tenth or
// 1st, 2nd, 3rd, 4th, ...; family one of the four above. Returns the family and the ordinal,
// ordinal 0 when none was given; std::nullopt for any other text. The model's own characters
// (Suspension::mode_characters: "first bending", "flexure torsion", "second flexure torsion")
// parse to the same form, ordinal 0 read as 1, so measured and model modes match by equality.
std::optional<ModeCharacter> parse_mode_character(const std::string& text);

struct MeasuredMode {
  int line = 0;  // line of the file, for messages
  double frequency_Hz = 0.0;
  double weight = 1.0;
  std::optional<ModeCharacter> character;  // with its ordinal resolved (>= 1)
  std::vector<double> shape;  // empty, or one value per MeasuredModes::shape_points
};

struct MeasuredModes {
  std::string source;                     // the file, for messages and reports
  std::vector<std::string> shape_points;  // the shape columns, in file order
  std::vector<MeasuredMode> modes;        // in file order
  bool has_shapes() const;                // some mode has a shape
};

// Points of the built-in suspension at which measured shapes may be given, each a linear
// function of the model's DOFs: dimple_z, slider_z, slider_pitch, slider_roll (the modal
// import's DOFs); load_beam_{root,mid,tip}_z, the out-of-plane displacement u_z of the load
// beam's axis at its root, at the node nearest its middle and at its tip; and
// load_beam_{root,mid,tip}_edge_z, that of its +y edge, u_z + (width / 2) r_x, where a
// vibrometer sees the torsion modes. Translations and rotations differ in unit (1/sqrt(kg)
// against 1/(sqrt(kg) m)) and MAC weighs values as given: shapes should not mix them.
const std::vector<std::string>& suspension_shape_points();
// The row vector c (one entry per model DOF) with c phi = the point's value of mode shape phi;
// throws std::invalid_argument for a name not in suspension_shape_points().
Eigen::RowVectorXd suspension_shape_point(const Suspension& suspension, const std::string& point);

// Reads and checks a file of the format above, of at most kMeasuredModesFile.max_bytes
// (core/input_file.hpp).
MeasuredModes read_measured_modes_csv(const std::filesystem::path& path);
// The same from a stream; `source` names it in messages.
MeasuredModes parse_measured_modes_csv(std::istream& in, const std::string& source);

}  // namespace opshock
