#pragma once
// The field splitting every CSV reader of opshock shares (shock tables, imported and measured
// modes): fields separated by commas, blanks and tabs around each field dropped.

#include <string>
#include <vector>

namespace opshock {

// `text` without leading and trailing blanks and tabs.
inline std::string trim_blanks(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// The comma-separated fields of one line, each trimmed; an empty line is one empty field.
inline std::vector<std::string> split_csv_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    const auto length = comma == std::string::npos ? comma : comma - start;
    fields.push_back(trim_blanks(line.substr(start, length)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace opshock
