#pragma once
// Suspension modal data seen from the slider: per mode its frequency, damping and the values of
// its mass-normalized shape at the points the shock run couples to, imported from an external
// FE program (config suspension.modal_file) or taken from the built-in model
// (solvers/analysis/suspension_modes.hpp), so the shock run has one modal path for both.
//
// File format (CSV, UTF-8, comma-separated):
//   # Lines starting with '#' are comments (provenance, units); blank lines are ignored.
//   frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,slider_roll,participation_z
//   299.9,0.02,-820.0,-820.0,1.003e5,-608.3,-1.817e-3
//   500.2,0.02,-1.133,-1.133,187.1,1.3995e6,6.547e-5
//   ...
// - The header names the seven columns, each once, in any order, and optionally columns
//   load_beam_z@NAME (NAME letters, digits, '_' or '-'), the load beam's z (1/sqrt(kg)) where
//   limiter NAME acts (the [[suspension.limiters]] of the configuration); no other columns.
// - One row per mode, frequencies strictly ascending and > 0 (a clamped suspension has no
//   rigid-body mode); damping ratio in [0, 1); every value a finite number.
// - Shapes are mass-normalized (phi' M phi = 1 over the whole FE model): translations dimple_z,
//   slider_z in 1/sqrt(kg) (m per sqrt(kg) m of modal coordinate), rotations slider_pitch,
//   slider_roll in 1/(sqrt(kg) m) (rad per sqrt(kg) m). participation_z = phi' M r in sqrt(kg),
//   r the rigid unit translation along z of every mass, so the shock a(t) of DESIGN.md 1 (body
//   force +m a(t) z-hat) drives the mode, relative to the casing, as
//   q'' + 2 zeta omega q' + omega^2 q = participation_z a(t).
// - Axes and signs of DESIGN.md 1: z normal to the disk, away from it; pitch > 0 raises the
//   slider's leading edge, roll > 0 its y = W side; slider_* at the slider centre, dimple_z at
//   the load point.
// Files that break a rule are rejected with std::invalid_argument naming the file, the line
// and the column.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace opshock {

struct SuspensionModeData {
  double frequency_Hz = 0.0;
  double damping_ratio = 0.0;
  double dimple_z = 0.0;
  double slider_z = 0.0;
  double slider_pitch = 0.0;
  double slider_roll = 0.0;
  double participation_z = 0.0;
  // The load beam's z at the points SuspensionModalData::load_beam_points names (the limiters'
  // load-beam side), in 1/sqrt(kg).
  std::vector<double> load_beam_z;
};

struct SuspensionModalData {
  std::string source;  // the file it came from, or the model that computed it
  std::vector<SuspensionModeData> modes;  // ascending frequency
  std::vector<std::string> load_beam_points;  // names of the load_beam_z values of each mode
};

// The optional column of a load-beam point, "load_beam_z@" + name (a limiter's name).
std::string load_beam_column(const std::string& name);

// The header row, in the order the writer uses.
const std::vector<std::string>& suspension_modal_columns();

// Reads and checks a file of the format above, of at most kModalFile.max_bytes
// (core/input_file.hpp).
SuspensionModalData read_suspension_modal_csv(const std::filesystem::path& path);
// The same from a stream; `source` names it in messages and in the result.
SuspensionModalData parse_suspension_modal_csv(std::istream& in, const std::string& source);

// The file text of `data` (a comment line naming data.source, the header, one row per mode,
// numbers in shortest round-trip form), readable by parse_suspension_modal_csv.
std::string suspension_modal_csv(const SuspensionModalData& data);

}  // namespace opshock
