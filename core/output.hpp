#pragma once
// Result files of a run, in its output folder: CSV time histories written and flushed row by
// row (an interrupted run leaves a valid partial file), and JSON / text files written
// atomically (a reader never sees half a file). Failures throw std::runtime_error naming the
// path and the system's reason.

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace opshock {

// Writes `text` to a temporary file beside `path`, then renames it over `path`.
void write_text_file_atomically(const std::filesystem::path& path, std::string_view text);

// Writes `value` (indented, newline-terminated) to `path` atomically. NaN and infinities
// become null, as JSON has no such numbers.
void write_json(const std::filesystem::path& path, const nlohmann::json& value);

// A CSV file with a header row of column names that carry their units (time_s,
// nominal_fly_height_nm), then one row of numbers per write_row(). Numbers are written in the
// shortest form that reads back exactly.
class CsvWriter {
 public:
  // Creates or truncates `path` and writes the header. Column names must be non-empty, unique
  // and free of commas, quotes and line breaks.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns);

  // Writes one row and flushes it to the file; values.size() must equal the column count.
  void write_row(const std::vector<double>& values);
  // Closes the file, checked (a failed close is a failed write: it throws naming the file).
  // The destructor closes an unclosed file without the check; no row may follow.
  void close();

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows_written() const { return rows_written_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };

  void write_line(const std::string& line);

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::size_t rows_written_ = 0;
};

}  // namespace opshock
