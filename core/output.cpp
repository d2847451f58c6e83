#include "core/output.hpp"

#include "core/number_format.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>

namespace opshock {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

}  // namespace

void write_text_file_atomically(const fs::path& path, std::string_view text) {
  fs::path temporary = path;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error("cannot write " + quoted(path) + ": " + std::strerror(errno));
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();  // a failed close (a full disk, a quota) is a failed write
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + quoted(path) + ": " + std::strerror(errno));
    }
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + quoted(path) + ": " + error.message());
  }
}

void write_json(const fs::path& path, const nlohmann::json& value) {
  write_text_file_atomically(path, value.dump(2) + "\n");
}

CsvWriter::CsvWriter(const fs::path& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CSV file " + quoted(path_) + ": no columns");
  std::set<std::string> seen;
  for (const std::string& column : columns_) {
    if (column.empty() || column.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument("CSV file " + quoted(path_) + ": bad column name '" + column +
                                  "' (empty, or with a comma, quote or line break)");
    }
    if (!seen.insert(column).second) {
      throw std::invalid_argument("CSV file " + quoted(path_) + ": column '" + column +
                                  "' appears twice");
    }
  }
  file_.reset(std::fopen(path_.c_str(), "w"));
  if (!file_) {
    throw std::runtime_error("cannot open CSV file " + quoted(path_) + " for writing: " +
                             std::strerror(errno));
  }
  std::string header;
  for (const std::string& column : columns_) header += (header.empty() ? "" : ",") + column;
  write_line(header);
}

void CsvWriter::write_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("CSV file " + quoted(path_) + ": row of " +
                                std::to_string(values.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  }
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) line += ',';
    line += format_shortest(values[i]);
  }
  write_line(line);
  ++rows_written_;
}

void CsvWriter::close() {
  if (!file_) return;
  const bool ok = std::fclose(file_.release()) == 0;
  if (!ok) {
    throw std::runtime_error("cannot write to CSV file " + quoted(path_) + ": " +
                             std::strerror(errno));
  }
}

void CsvWriter::write_line(const std::string& line) {
  if (!file_) throw std::logic_error("CSV file " + quoted(path_) + " written after close()");
  const bool ok = std::fputs(line.c_str(), file_.get()) >= 0 &&
                  std::fputc('\n', file_.get()) != EOF && std::fflush(file_.get()) == 0;
  if (!ok) {
    throw std::runtime_error("cannot write to CSV file " + quoted(path_) + ": " +
                             std::strerror(errno));
  }
}

}  // namespace opshock
