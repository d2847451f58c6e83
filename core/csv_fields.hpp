#pragma once
// What every CSV reader of opshock shares (shock tables, imported and measured modes): the
// lines that carry data, the field splitting (fields separated by commas, blanks and tabs
// around each field dropped), the error of one place in a file, and its numbers.

#include "core/number_format.hpp"

#include <cmath>
#include <istream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace opshock {

// `text` without leading and trailing blanks and tabs.
inline std::string trim_blanks(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// The lines of a CSV text that carry data: a carriage return before each line end and a UTF-8
// byte-order mark at the start of the first line are dropped, and blank lines and comment
// lines (first non-blank character '#') are skipped.
class CsvLines {
 public:
  explicit CsvLines(std::istream& in) : in_(in) {}
  // The next such line without leading and trailing blanks and tabs into `content`; false at
  // the end of the text.
  bool next(std::string& content) {
    std::string line;
    while (std::getline(in_, line)) {
      ++number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (number_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      content = trim_blanks(line);
      if (!content.empty() && content[0] != '#') return true;
    }
    return false;
  }
  // The 1-based number of the line next() gave last.
  int number() const { return number_; }

 private:
  std::istream& in_;
  int number_ = 0;
};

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

// Throws the std::invalid_argument of one place in a file: "SOURCE: line 3, column \"x\": ...".
class CsvErrorReporter {
 public:
  explicit CsvErrorReporter(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& message) const {
    throw std::invalid_argument(source_ + ": " + message);
  }
  [[noreturn]] void fail_at(int line, const std::string& column, const std::string& message) const {
    fail("line " + std::to_string(line) + ", column \"" + column + "\": " + message);
  }
  // The finite number of a field, or the error naming its line and column.
  double finite_number(int line, const std::string& column, const std::string& text) const {
    double value = 0.0;
    if (!parse_number(text, value)) fail_at(line, column, "\"" + text + "\" is not a number");
    if (!std::isfinite(value)) fail_at(line, column, "\"" + text + "\" is not a finite number");
    return value;
  }

 private:
  std::string source_;
};

}  // namespace opshock
