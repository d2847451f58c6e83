// Input files read with a size limit (core/input_file.hpp): streams and files up to the limit
// read whole, one byte more refused naming the source, the kind and the limit, endless devices
// stopped at the limit, a regular file too large refused unread, a directory a read error; a
// path that cannot be opened named with the reason in words.

#include "core/input_file.hpp"
#include "core/number_format.hpp"
#include "support/temp_folder_test.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace opshock {
namespace {

namespace fs = std::filesystem;

constexpr InputFileKind kTiny{"test table", 10};

// The std::invalid_argument message of reading `in`, or "(read)".
std::string error_of(std::istream& in, const InputFileKind& kind = kTiny) {
  try {
    read_input_text(in, "src", kind);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(read)";
}

// The suite's fixture (GoogleTest takes one per suite): a folder of its own per test, left
// empty by the tests that read no file.
class InputFile : public test_support::TempFolderTest {
 protected:
  InputFile() : TempFolderTest("opshock_test_input_file_") {}
};

TEST_F(InputFile, StreamsUpToTheLimitReadWhole) {
  std::istringstream empty("");
  EXPECT_EQ(read_input_text(empty, "src", kTiny), "");
  std::istringstream full("0123456789");
  EXPECT_EQ(read_input_text(full, "src", kTiny), "0123456789");
  std::istringstream over("0123456789A");
  EXPECT_EQ(error_of(over),
            "src: larger than 10 bytes, the limit of a test table (a real one is far smaller: is "
            "it the right file?)");
}

TEST_F(InputFile, LimitsReadInMessages) {
  EXPECT_EQ(describe_bytes(std::size_t{1} << 20), "1 MiB");
  EXPECT_EQ(describe_bytes(std::size_t{64} << 20), "64 MiB");
  EXPECT_EQ(describe_bytes(2048), "2 KiB");
  EXPECT_EQ(describe_bytes(1500), "1500 bytes");
  EXPECT_EQ(kConfigFile.max_bytes, std::size_t{1} << 20);
  EXPECT_EQ(kShockTableFile.max_bytes, std::size_t{64} << 20);
}

TEST_F(InputFile, FilesAtAndOverTheLimit) {
  std::ifstream at(write("at.csv", "0123456789"), std::ios::binary);
  EXPECT_EQ(read_input_text(at, "src", kTiny), "0123456789");
  std::ifstream over(write("over.csv", "0123456789A"), std::ios::binary);
  EXPECT_NE(error_of(over).find("larger than 10 bytes"), std::string::npos);
}

TEST_F(InputFile, LargeRegularFileIsRefusedUnread) {
  // A sparse file of 1 GiB: refused from its size, long before 1 GiB could be read.
  const fs::path path = write("huge.csv", "time_s,acceleration_G\n");
  fs::resize_file(path, std::uintmax_t{1} << 30);
  std::ifstream in(path, std::ios::binary);
  EXPECT_NE(error_of(in, kShockTableFile).find("src: larger than 64 MiB, the limit of a shock "
                                               "table"),
            std::string::npos);
}

TEST_F(InputFile, EndlessDeviceStopsAtTheLimit) {
  std::ifstream zero("/dev/zero", std::ios::binary);
  if (!zero) GTEST_SKIP() << "no /dev/zero";
  EXPECT_NE(error_of(zero, InputFileKind{"test table", 1 << 20}).find("larger than 1 MiB"),
            std::string::npos);
}

TEST_F(InputFile, DirectoryIsAReadError) {
  std::ifstream in(dir_, std::ios::binary);
  if (!in) GTEST_SKIP() << "this platform does not open a directory as a file";
  EXPECT_NE(error_of(in).find("src: read error"), std::string::npos) << error_of(in);
}

// read_input_file: why a path cannot be opened, in words, after the path and the kind.
TEST_F(InputFile, PathsThatCannotBeOpenedSayWhy) {
  const fs::path loop_a = dir_ / "loop_a", loop_b = dir_ / "loop_b";
  fs::create_symlink(loop_b, loop_a);
  fs::create_symlink(loop_a, loop_b);
  const auto error_reading = [](const fs::path& path) {
    try {
      read_input_file(path, kTiny);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("(read)");
  };
  EXPECT_EQ(error_reading(loop_a),
            loop_a.string() + ": cannot read the test table (a loop of symbolic links, or too "
                              "many links in a row)");
  EXPECT_EQ(error_reading(dir_), dir_.string() + ": cannot read the test table (a folder, not a file)");
  EXPECT_EQ(error_reading(dir_ / "missing.csv"),
            (dir_ / "missing.csv").string() + ": cannot read the test table (no such file)");
  EXPECT_EQ(input_file_problem(write("ok.csv", "0123")), "");
  EXPECT_EQ(read_input_file(dir_ / "ok.csv", kTiny), "0123");
  EXPECT_EQ(input_file_problem(dir_ / "ok.csv" / "below"), "a part of the path is not a folder");
  EXPECT_EQ(input_file_problem(""), "an empty path");
}

}  // namespace
}  // namespace opshock
