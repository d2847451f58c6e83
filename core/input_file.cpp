#include "core/input_file.hpp"

#include "core/number_format.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace opshock {


namespace {

[[noreturn]] void throw_too_large(const std::string& source, const InputFileKind& kind) {
  throw std::invalid_argument(source + ": larger than " + describe_bytes(kind.max_bytes) +
                              ", the limit of a " + std::string(kind.what) +
                              " (a real one is far smaller: is it the right file?)");
}

// The bytes from the read position to the end of a seekable stream (a regular file), or -1.
std::streamoff bytes_left(std::istream& in) {
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr) return -1;
  const std::streampos here = buffer->pubseekoff(0, std::ios::cur, std::ios::in);
  if (here == std::streampos(-1)) return -1;
  const std::streampos end = buffer->pubseekoff(0, std::ios::end, std::ios::in);
  buffer->pubseekpos(here, std::ios::in);
  return end == std::streampos(-1) ? -1 : std::streamoff(end - here);
}

// The reason of a failed open(2), in words.
std::string open_error_text(int error_number) {
  switch (error_number) {
    case ENOENT: return "no such file";
    case ELOOP: return "a loop of symbolic links, or too many links in a row";
    case EACCES:
    case EPERM: return "not readable (permission denied)";
    case ENOTDIR: return "a part of the path is not a folder";
    case ENAMETOOLONG: return "the path is too long";
    case EISDIR: return "a folder, not a file";
    default: return std::strerror(error_number);
  }
}

}  // namespace

std::string input_file_problem(const std::filesystem::path& path) {
  if (path.empty()) return "an empty path";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return open_error_text(errno);
  struct stat status {};
  const bool folder = ::fstat(fd, &status) == 0 && S_ISDIR(status.st_mode);
  ::close(fd);
  return folder ? open_error_text(EISDIR) : std::string();
}

std::string read_input_file(const std::filesystem::path& path, const InputFileKind& kind) {
  const std::string source = path.string();
  std::string problem = input_file_problem(path);
  std::ifstream file;
  if (problem.empty()) {
    file.open(path, std::ios::binary);
    if (!file) problem = "it cannot be opened";
  }
  if (!problem.empty())
    throw std::invalid_argument(source + ": cannot read the " + std::string(kind.what) + " (" +
                                problem + ")");
  return read_input_text(file, source, kind);
}

std::string read_input_text(std::istream& in, const std::string& source,
                            const InputFileKind& kind) {
  constexpr std::size_t kChunkBytes = std::size_t{64} << 10;
  std::vector<char> chunk(kChunkBytes);
  std::string text;
  bool size_checked = false;
  errno = 0;
  // One byte past the limit tells a file of exactly max_bytes from a larger one.
  while (in && text.size() <= kind.max_bytes) {
    const std::size_t wanted = std::min(kChunkBytes, kind.max_bytes + 1 - text.size());
    in.read(chunk.data(), static_cast<std::streamsize>(wanted));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    // Once a first read succeeded (a directory fails it), a regular file known to be too large
    // is refused unread; devices (/dev/zero: size 0), pipes and FIFOs are read to the limit.
    if (!size_checked && in) {
      size_checked = true;
      const std::streamoff left = bytes_left(in);
      if (left > 0 && static_cast<std::size_t>(left) > kind.max_bytes - text.size())
        throw_too_large(source, kind);
    }
  }
  if (in.bad())
    throw std::invalid_argument(source + ": read error" +
                                (errno != 0 ? " (" + std::string(std::strerror(errno)) + ")" : ""));
  if (text.size() > kind.max_bytes) throw_too_large(source, kind);
  return text;
}

}  // namespace opshock
