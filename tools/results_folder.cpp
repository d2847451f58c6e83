#include "tools/results_folder.hpp"

#include "core/config_error.hpp"
#include "core/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <system_error>

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

// DIR as a path whose last part names the folder: "results/" -> "results", "." -> the
// current folder's absolute path.
fs::path folder_path(const fs::path& out_dir) {
  if (out_dir.empty()) throw ConfigError({"--out: an empty folder name"});
  fs::path d = out_dir.lexically_normal();
  if (!d.has_filename()) d = d.parent_path();
  if (d.filename() == "." || d.filename() == "..") {
    d = fs::absolute(d).lexically_normal();
    if (!d.has_filename()) d = d.parent_path();
  }
  if (!d.has_filename() || d == d.root_path())
    throw ConfigError({"--out " + out_dir.string() + ": the root folder cannot be a results folder"});
  return d;
}

fs::path with_suffix(const fs::path& path, const char* suffix) {
  fs::path p = path;
  p += suffix;
  return p;
}

bool exists_no_follow(const fs::path& path) {
  std::error_code error;
  return fs::symlink_status(path, error).type() != fs::file_type::not_found;
}

// The folder may be replaced: empty, or it holds the marker.
bool replaceable(const fs::path& dir) {
  std::error_code error;
  return fs::is_empty(dir, error) || exists_no_follow(dir / ResultsFolder::kMarker);
}

// The process id written into a lock file by its holder, or "" if unreadable.
std::string lock_holder(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

ResultsFolder::ResultsFolder(const fs::path& out_dir, const std::string& command)
    : final_(folder_path(out_dir)),
      work_(with_suffix(final_, ".partial")),
      lock_path_(with_suffix(final_, ".lock")) {
  const std::string name = "--out " + out_dir.string();
  std::error_code error;
  if (final_.has_parent_path()) {
    fs::create_directories(final_.parent_path(), error);
    if (error)
      throw ConfigError({name + ": cannot create the folder " + quoted(final_.parent_path()) +
                         ": " + error.message()});
  }

  // The lock: open (create) DIR.lock and take flock on it. A holder removes the file when it
  // ends, so the file locked must still be the one at the path (else retry on the new one).
  for (;;) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw ConfigError({name + ": cannot create the lock file " + quoted(lock_path_) + ": " +
                         std::strerror(errno)});
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int flock_error = errno;
      const std::string holder = lock_holder(fd);
      ::close(fd);
      if (flock_error == EWOULDBLOCK)
        throw ConfigError({name + ": another opshock process" +
                           (holder.empty() ? std::string() : " (pid " + holder + ")") +
                           " is writing this results folder (it holds " + quoted(lock_path_) +
                           "); wait for it to end, or choose another --out"});
      throw std::runtime_error("cannot lock " + quoted(lock_path_) + ": " +
                               std::strerror(flock_error));
    }
    struct stat held {}, at_path {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &at_path) == 0 &&
        held.st_dev == at_path.st_dev && held.st_ino == at_path.st_ino) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        const int write_error = errno;
        ::close(fd);
        throw ConfigError({name + ": cannot write the lock file " + quoted(lock_path_) + ": " +
                           std::strerror(write_error)});
      }
      lock_fd_ = fd;
      break;
    }
    ::close(fd);  // the holder removed it meanwhile: lock the file now at the path
  }

  try {
    if (exists_no_follow(work_))
      throw ConfigError({name + ": " + quoted(work_) +
                         " holds the results of an earlier opshock command into this folder "
                         "that did not end (killed?); they are kept: move that folder away or "
                         "remove it, then run again"});
    if (exists_no_follow(final_)) {
      if (!fs::is_directory(final_, error))
        throw ConfigError({name + ": " + quoted(final_) + " exists and is not a folder"});
      if (!replaceable(final_))
        throw ConfigError({name + ": the folder holds files opshock did not write (it has no " +
                           std::string(kMarker) + "), and a results folder is replaced as a "
                           "whole: choose another --out, or empty that folder"});
    }
    fs::create_directory(work_, error);
    if (error)
      throw ConfigError({name + ": cannot create the folder " + quoted(work_) + ": " +
                         error.message()});
    try {
      write_text_file_atomically(
          work_ / kMarker, "written by 'opshock " + command +
                               "'; the next opshock command with --out on this folder replaces "
                               "it as a whole\n");
    } catch (const std::runtime_error& e) {
      fs::remove_all(work_, error);
      throw ConfigError({name + ": " + e.what()});
    }
  } catch (...) {
    release_lock();
    throw;
  }
}

ResultsFolder::~ResultsFolder() {
  if (!published_) {
    // Anything beyond the marker and config.toml is a result worth keeping.
    bool results = false;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(work_, error)) {
      const std::string file = entry.path().filename().string();
      if (file != kMarker && file != "config.toml") results = true;
    }
    if (results) {
      try {
        publish();
        std::cerr << "opshock: the files written before the error are in " << quoted(final_)
                  << "\n";
      } catch (const std::exception& e) {
        std::cerr << "opshock: " << e.what() << "\n";
      }
    } else {
      fs::remove_all(work_, error);
    }
  }
  release_lock();
}

void ResultsFolder::publish() {
  if (published_) return;
  std::error_code error;
  if (exists_no_follow(final_)) {
    if (fs::is_directory(final_, error) && !replaceable(final_))
      throw std::runtime_error(quoted(final_) + " received files opshock did not write while "
                               "the command worked, so it is not replaced: the results are in " +
                               quoted(work_));
    // One rename exchanges the folders; the earlier results are then at the work path.
    if (::renameat2(AT_FDCWD, work_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
      const int exchange_error = errno;
      if (exchange_error != EINVAL && exchange_error != ENOSYS)
        throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                                 quoted(final_) + ": " + std::strerror(exchange_error));
      // A file system without the exchange: move the earlier folder aside, then this one in.
      const fs::path earlier = with_suffix(final_, ".earlier");
      fs::rename(final_, earlier, error);
      if (!error) fs::rename(work_, final_, error);
      if (error)
        throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                                 quoted(final_) + ": " + error.message());
      published_ = true;
      fs::remove_all(earlier, error);
    } else {
      published_ = true;
      fs::remove_all(work_, error);
    }
    if (error)
      throw std::runtime_error("the earlier results that " + quoted(final_) +
                               " held could not be removed: " + error.message());
    return;
  }
  fs::rename(work_, final_, error);
  if (error)
    throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                             quoted(final_) + ": " + error.message());
  published_ = true;
}

void ResultsFolder::discard() {
  if (published_) return;
  std::error_code error;
  fs::remove_all(work_, error);
  published_ = true;  // nothing left to publish
}

void ResultsFolder::release_lock() noexcept {
  if (lock_fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still held: the next process creates a fresh one
  ::close(lock_fd_);
  lock_fd_ = -1;
}

}  // namespace opshock::cli
