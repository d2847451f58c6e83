#include "models/modal_import.hpp"

#include "core/csv_fields.hpp"
#include "core/input_file.hpp"
#include "core/number_format.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace opshock {
namespace {

constexpr int kColumns = 7;

using Field = double SuspensionModeData::*;
constexpr std::array<Field, kColumns> kFields = {
    &SuspensionModeData::frequency_Hz, &SuspensionModeData::damping_ratio,
    &SuspensionModeData::dimple_z,     &SuspensionModeData::slider_z,
    &SuspensionModeData::slider_pitch, &SuspensionModeData::slider_roll,
    &SuspensionModeData::participation_z,
};

std::string expected_header() {
  std::string text;
  for (const std::string& name : suspension_modal_columns())
    text += (text.empty() ? "" : ",") + name;
  return text;
}

using Reporter = CsvErrorReporter;

constexpr char kLoadBeamPrefix[] = "load_beam_z@";

}  // namespace

std::string load_beam_column(const std::string& name) { return kLoadBeamPrefix + name; }

const std::vector<std::string>& suspension_modal_columns() {
  static const std::vector<std::string> columns = {
      "frequency_Hz", "damping_ratio", "dimple_z",       "slider_z",
      "slider_pitch", "slider_roll",   "participation_z",
  };
  return columns;
}

namespace {

// Where the header puts each column.
struct ModalHeader {
  std::array<int, kColumns> position{};  // field position of each column
  std::vector<int> load_beam_position;   // field position of each load_beam_z@ column
  std::size_t fields = 0;
  int line = 0;
};

// The header at line `number`: each of suspension_modal_columns() once, and any
// load_beam_z@NAME columns (NAME letters, digits, '_' or '-'), whose names go to
// data.load_beam_points; reports an unknown, repeated or missing column.
ModalHeader read_modal_header(const std::vector<std::string>& fields, int number,
                              const Reporter& report, SuspensionModalData& data) {
  const std::vector<std::string>& names = suspension_modal_columns();
  ModalHeader header;
  header.position.fill(-1);
  for (std::size_t f = 0; f < fields.size(); ++f) {
    int column = -1;
    for (int c = 0; c < kColumns; ++c)
      if (fields[f] == names[c]) column = c;
    const std::string prefix = kLoadBeamPrefix;
    const auto is_word = [](const std::string& name) {
      return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      });
    };
    if (column < 0 && fields[f].rfind(prefix, 0) == 0 &&
        is_word(fields[f].substr(prefix.size()))) {
      const std::string name = fields[f].substr(prefix.size());
      for (const std::string& seen : data.load_beam_points)
        if (seen == name) report.fail_at(number, fields[f], "appears twice in the header");
      data.load_beam_points.push_back(name);
      header.load_beam_position.push_back(static_cast<int>(f));
      continue;
    }
    if (column < 0)
      report.fail("line " + std::to_string(number) + " (header), field " +
                  std::to_string(f + 1) + ": unknown column \"" + fields[f] +
                  "\"; the header is " + expected_header() +
                  ", and optionally load_beam_z@NAME columns");
    if (header.position[column] >= 0)
      report.fail_at(number, fields[f], "appears twice in the header");
    header.position[column] = static_cast<int>(f);
  }
  for (int c = 0; c < kColumns; ++c)
    if (header.position[c] < 0)
      report.fail("line " + std::to_string(number) + " (header): column \"" + names[c] +
                  "\" is missing; the header is " + expected_header());
  header.fields = fields.size();
  header.line = number;
  return header;
}

// The mode on row `number`: as many fields as the header, finite numbers, frequency_Hz > 0
// and above the previous mode's (data.modes.back()), damping_ratio in [0, 1).
SuspensionModeData read_modal_row(const std::vector<std::string>& fields, int number,
                                  const ModalHeader& header, const Reporter& report,
                                  const SuspensionModalData& data) {
  const std::vector<std::string>& names = suspension_modal_columns();
  if (fields.size() != header.fields)
    report.fail("line " + std::to_string(number) + ": " + std::to_string(fields.size()) +
                " fields, the header (line " + std::to_string(header.line) + ") has " +
                std::to_string(header.fields));
  SuspensionModeData mode;
  for (int c = 0; c < kColumns; ++c) {
    mode.*kFields[c] = report.finite_number(number, names[c], fields[header.position[c]]);
  }
  for (std::size_t p = 0; p < header.load_beam_position.size(); ++p)
    mode.load_beam_z.push_back(report.finite_number(
        number, load_beam_column(data.load_beam_points[p]),
        fields[static_cast<std::size_t>(header.load_beam_position[p])]));
  if (!(mode.frequency_Hz > 0.0))
    report.fail_at(number, "frequency_Hz", format_shortest(mode.frequency_Hz) + " must be > 0");
  if (!data.modes.empty() && !(mode.frequency_Hz > data.modes.back().frequency_Hz))
    report.fail_at(number, "frequency_Hz",
                   format_shortest(mode.frequency_Hz) + " is not above the previous mode's " +
                       format_shortest(data.modes.back().frequency_Hz) +
                       ": frequencies must ascend");
  if (!(mode.damping_ratio >= 0.0 && mode.damping_ratio < 1.0))
    report.fail_at(number, "damping_ratio",
                   format_shortest(mode.damping_ratio) + " is outside [0, 1)");
  return mode;
}

}  // namespace

SuspensionModalData parse_suspension_modal_csv(std::istream& file, const std::string& source) {
  std::istringstream in(read_input_text(file, source, kModalFile));
  const Reporter report(source);
  SuspensionModalData data;
  data.source = source;
  std::optional<ModalHeader> header;
  CsvLines lines(in);
  for (std::string content; lines.next(content);) {
    const int number = lines.number();
    const std::vector<std::string> fields = split_csv_fields(content);
    if (!header)
      header = read_modal_header(fields, number, report, data);
    else
      data.modes.push_back(read_modal_row(fields, number, *header, report, data));
  }
  if (!header) report.fail("empty: expected the header " + expected_header());
  if (data.modes.empty()) report.fail("no modes: the header (line " +
                                      std::to_string(header->line) + ") is not followed by a row");
  return data;
}

SuspensionModalData read_suspension_modal_csv(const std::filesystem::path& path) {
  const std::string problem = input_file_problem(path);
  if (!problem.empty())
    throw std::invalid_argument(path.string() + ": cannot read the suspension modal file (" +
                                problem + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::invalid_argument(path.string() + ": cannot open the suspension modal file");
  return parse_suspension_modal_csv(in, path.string());
}

std::string suspension_modal_csv(const SuspensionModalData& data) {
  std::ostringstream out;
  out << "# suspension modes from " << data.source
      << "; mass-normalized shapes (1/sqrt(kg), 1/(sqrt(kg) m)), participation in sqrt(kg)\n";
  out << expected_header();
  for (const std::string& name : data.load_beam_points) out << "," << load_beam_column(name);
  out << "\n";
  for (const SuspensionModeData& mode : data.modes) {
    for (int c = 0; c < kColumns; ++c) out << (c ? "," : "") << format_shortest(mode.*kFields[c]);
    for (const double z : mode.load_beam_z) out << "," << format_shortest(z);
    out << "\n";
  }
  return out.str();
}

}  // namespace opshock
