#pragma once
// Input files read whole into memory with a size limit, so that a wrong file (a device such as
// /dev/zero, a FIFO that never ends, a disk image) is refused before it exhausts memory. Every
// reader of opshock's input files (the TOML configuration, the shock table, the imported and
// the measured modes) reads through read_input_text.

#include <cstddef>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>

namespace opshock {

// What a kind of input file is, for messages, and the most it may hold.
struct InputFileKind {
  std::string_view what;  // e.g. "configuration file"
  std::size_t max_bytes;
};

// The limits lie far above any real case, so they stop wrong files only:
// - a configuration: the default case, every key with its comment, is about 14 kB; 1 MiB also
//   holds a slider of 20 000 polygon vertices (~40 bytes each).
inline constexpr InputFileKind kConfigFile{"configuration file", std::size_t{1} << 20};
// - a CML Air rail.dat design: ~30-70 bytes a polygon vertex, so 1 MiB holds 15 000 or more
//   vertices, far more than a real slider design has.
inline constexpr InputFileKind kRailFile{"rail file", std::size_t{1} << 20};
// - a CSV table (shock table, imported or measured modes): a 100 000-row shock table is ~4 MB,
//   a modal file of 1000 modes ~0.1 MB; 64 MiB.
inline constexpr InputFileKind kShockTableFile{"shock table", std::size_t{64} << 20};
inline constexpr InputFileKind kModalFile{"suspension modal file", std::size_t{64} << 20};
inline constexpr InputFileKind kMeasuredModesFile{"measured-modes file", std::size_t{64} << 20};

// What remains of `in`, read in chunks: at most kind.max_bytes + 1 bytes are read, so an endless
// stream stops at the limit (a regular file known to be larger is not read). Throws
// std::invalid_argument "SOURCE: ..." naming the limit and the kind when `in` holds more than
// kind.max_bytes, and "SOURCE: read error (REASON)" when reading fails (badbit; a directory).
std::string read_input_text(std::istream& in, const std::string& source, const InputFileKind& kind);

// Why the file at `path` cannot be opened for reading, in words ("no such file", "a loop of
// symbolic links", "a folder, not a file", "not readable (permission denied)", ...); empty when
// it can be opened.
std::string input_file_problem(const std::filesystem::path& path);

// The file at `path`, read whole as read_input_text reads it. Throws std::invalid_argument
// "PATH: cannot read the KIND (REASON)" when it cannot be opened or read (input_file_problem),
// and read_input_text's errors.
std::string read_input_file(const std::filesystem::path& path, const InputFileKind& kind);


}  // namespace opshock
