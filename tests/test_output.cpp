// The output writers (core/output.hpp): the CSV writer's header, rows flushed as written, its
// checks of rows and columns and of unwritable paths, and JSON written whole through a
// temporary file.

#include "core/output.hpp"

#include "support/expect_contains.hpp"
#include "support/temp_folder_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace opshock {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class Output : public test_support::TempFolderTest {
 protected:
  Output() : TempFolderTest("opshock_test_output_") {}
};

TEST_F(Output, CsvWriterFlushesHeaderAndEveryRow) {
  const fs::path path = dir_ / "history.csv";
  CsvWriter csv(path, {"time_s", "nominal_fly_height_nm", "newton_iterations"});
  EXPECT_EQ(read_file(path), "time_s,nominal_fly_height_nm,newton_iterations\n");
  csv.write_row({0.0, 10.25, 3});
  csv.write_row({1e-7, 0.1 + 0.2, 4});
  // Read back while the writer is still open: the rows must already be on disk.
  const std::string text = read_file(path);
  EXPECT_EQ(text, "time_s,nominal_fly_height_nm,newton_iterations\n0,10.25,3\n"
                  "1e-07,0.30000000000000004,4\n");
  EXPECT_EQ(csv.rows_written(), 2u);
  EXPECT_EQ(std::strtod("0.30000000000000004", nullptr), 0.1 + 0.2);
}

TEST_F(Output, CsvWriterChecksTheRowLength) {
  CsvWriter csv(dir_ / "a.csv", {"time_s", "z_m", "pitch_rad"});
  try {
    csv.write_row({1.0, 2.0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_CONTAINS(error.what(), ("row of 2 values for 3 columns"));
  }
}

TEST_F(Output, CsvWriterRejectsBadColumnsAndUnwritablePaths) {
  EXPECT_THROW(CsvWriter(dir_ / "a.csv", {"time_s", "time_s"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(dir_ / "a.csv", {"time,s"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(dir_ / "a.csv", {}), std::invalid_argument);
  try {
    CsvWriter(dir_ / "missing" / "a.csv", {"time_s"});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_CONTAINS(error.what(), ("cannot open CSV file"));
    EXPECT_CONTAINS(error.what(), ((dir_ / "missing" / "a.csv").string()));
    EXPECT_CONTAINS(error.what(), ("No such file or directory"));
  }
}

TEST_F(Output, JsonIsWrittenWholeWithNoTemporaryLeft) {
  const fs::path path = dir_ / "summary.json";
  write_json(path, {{"shock_g", -200.0}, {"first_impact_time_s", nullptr}, {"steps", 812}});
  write_json(path, {{"shock_g", 600.0}, {"nan_value", std::nan("")}});
  const auto reread = nlohmann::json::parse(read_file(path));
  EXPECT_EQ(reread.at("shock_g"), 600.0);
  EXPECT_TRUE(reread.at("nan_value").is_null());
  EXPECT_FALSE(reread.contains("steps"));
  EXPECT_FALSE(fs::exists(dir_ / "summary.json.partial"));
  EXPECT_THROW(write_json(dir_ / "missing" / "x.json", {}), std::runtime_error);
}

}  // namespace
}  // namespace opshock
