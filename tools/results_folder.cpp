#include "tools/results_folder.hpp"

#include "core/config_error.hpp"
#include "core/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace opshock::cli {

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

bool exists_no_follow(const fs::path& path) {
  std::error_code error;
  return fs::symlink_status(path, error).type() != fs::file_type::not_found;
}

// The folder may be replaced: empty, or it holds the marker.
bool replaceable(const fs::path& dir) {
  std::error_code error;
  return fs::is_empty(dir, error) || exists_no_follow(dir / ResultsFolder::kMarker);
}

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
    throw ConfigError(
        {"--out " + out_dir.string() + ": the root folder cannot be a results folder"});
  // A symbolic link to a folder: the folder itself is the results folder (its work folder and
  // lock beside it, on its file system), not the link.
  std::error_code error;
  if (fs::is_symlink(d, error) && fs::is_directory(d, error)) d = fs::canonical(d, error);
  return d;
}

// The folder opshock writes DIR.partial and DIR.lock into.
fs::path parent_of(const fs::path& dir) {
  return dir.has_parent_path() ? dir.parent_path() : fs::path(".");
}

fs::path with_suffix(const fs::path& path, const char* suffix) {
  fs::path p = path;
  p += suffix;
  return p;
}

// The names opshock gives the files beside a results folder DIR, and what each holds.
struct ReservedName {
  const char* suffix;
  const char* what;
};
constexpr ReservedName kReservedNames[] = {{".partial", "work folder"},
                                           {".failed", "files of a failed command"},
                                           {".lock", "lock"},
                                           {".earlier", "earlier results while they are replaced"}};

// The reserved name that `name` ends with (after at least one character), or nullptr.
const ReservedName* reserved_name(const std::string& name) {
  for (const ReservedName& reserved : kReservedNames) {
    const std::string_view s(reserved.suffix);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return &reserved;
  }
  return nullptr;
}

// A work folder holds nothing computed when it holds only the marker, config.toml and a
// history.csv of at most its header line (a command stopped before its first step).
bool nothing_computed(const fs::path& dir) {
  std::error_code error;
  fs::directory_iterator it(dir, error), end;
  for (; !error && it != end; it.increment(error)) {
    const std::string file = it->path().filename().string();
    if (file == ResultsFolder::kMarker || file == "config.toml") continue;
    if (file != "history.csv" || !it->is_regular_file(error)) return false;
    std::ifstream in(it->path(), std::ios::binary);
    std::string line;
    std::getline(in, line);  // the header
    if (in.peek() != std::ifstream::traits_type::eof()) return false;
  }
  return !error;
}

// DIR's name may not be one opshock gives the files beside another results folder: writing
// there would mix with, or replace, what that folder's command keeps.
void check_name(const fs::path& dir, const std::string& name) {
  const std::string file = dir.filename().string();
  const ReservedName* reserved = reserved_name(file);
  if (reserved == nullptr) return;
  const std::string base = file.substr(0, file.size() - std::strlen(reserved->suffix));
  throw ConfigError({name + ": a name ending in " + reserved->suffix + " is what opshock gives "
                     "the " + reserved->what + " of the results folder '" + base + "', and is "
                     "never a results folder itself: choose another --out"});
}

// Whether `folder` (an absolute, normal path) is the work folder of the study or sweep that
// started this process (a point run of it): the one it names in kStudyFolderVariable.
bool is_own_study_folder(const fs::path& folder) {
  const char* study = std::getenv(kStudyFolderVariable);
  if (study == nullptr || *study == '\0') return false;
  std::error_code error;
  return fs::weakly_canonical(fs::absolute(study), error) == folder;
}

// The refusals that do not depend on the lock: DIR must not be (or contain) the current folder,
// lie inside another results folder (which its next command replaces as a whole) or inside
// one's work folder, failed files or lock (except a point run in its own study's work folder),
// or be a mount point (it cannot be renamed).
void check_placement(const fs::path& dir, const std::string& name) {
  std::error_code error;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(dir), error);
  const fs::path here = fs::current_path(error);
  if (!absolute.empty() && !here.empty()) {
    const auto [a, h] = std::mismatch(absolute.begin(), absolute.end(), here.begin(), here.end());
    if (a == absolute.end())
      throw ConfigError({name + ": is the current folder or holds it; a results folder is "
                                "replaced as a whole: choose a folder beside or inside it"});
  }
  for (fs::path up = absolute.parent_path(); !up.empty() && up != up.root_path();
       up = up.parent_path()) {
    const std::string upper = up.filename().string();
    const ReservedName* reserved = reserved_name(upper);
    const bool own_study = reserved == &kReservedNames[0] && is_own_study_folder(up);
    if (reserved != nullptr && !own_study)
      throw ConfigError({name + ": lies inside " + quoted(up) + ", the " + reserved->what +
                         " of the results folder '" +
                         upper.substr(0, upper.size() - std::strlen(reserved->suffix)) +
                         "', which another command writes or keeps: choose a folder outside "
                         "it"});
    if (reserved == nullptr && exists_no_follow(up / ResultsFolder::kMarker))
      throw ConfigError({name + ": lies inside the results folder " + quoted(up) +
                         ", which the next opshock command on it replaces as a whole: choose a "
                         "folder outside it"});
  }
  struct stat inside {}, above {};
  if (::stat(dir.c_str(), &inside) == 0 && ::stat(parent_of(dir).c_str(), &above) == 0 &&
      inside.st_dev != above.st_dev)
    throw ConfigError({name + ": is a mount point, which cannot be replaced by a rename; choose "
                              "a folder inside it, e.g. --out " + (dir / "results").string()});
}

// The folder that holds DIR, created if missing.
void create_parent(const fs::path& dir, const std::string& name) {
  if (!dir.has_parent_path()) return;
  std::error_code error;
  fs::create_directories(dir.parent_path(), error);
  if (error)
    throw ConfigError({name + ": cannot create the folder " + quoted(dir.parent_path()) + ": " +
                       error.message()});
}

// The first folder in `dir` (itself included) whose entries this process may not remove (not
// writable), empty when every one may be removed: replacing `dir` removes them all.
fs::path first_unremovable_folder(const fs::path& dir) {
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return dir;
  std::error_code error;
  for (fs::recursive_directory_iterator it(dir, error), end; !error && it != end;
       it.increment(error))
    if (it->is_directory(error) && !it->is_symlink(error) &&
        ::access(it->path().c_str(), W_OK | X_OK) != 0)
      return it->path();
  return {};
}


// The text of a lock file (its holder's process id), at most 31 characters.
std::string lock_holder(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return {};
  std::string pid(text, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

ResultsFolder::ResultsFolder(const fs::path& out_dir, const std::string& command, Mode mode)
    : final_(folder_path(out_dir)),
      work_(with_suffix(final_, ".partial")),
      lock_path_(with_suffix(final_, ".lock")) {
  const std::string name = "--out " + out_dir.string();
  check_name(final_, name);
  check_placement(final_, name);
  create_parent(final_, name);
  take_lock(name);
  try {
    remove_work_folder_with_nothing_computed(name);
    if (mode == Mode::kResume && find_earlier_results()) return;
    check_replaceable(name);
    create_work_folder(command, name);
  } catch (...) {
    release_lock();
    throw;
  }
}

void ResultsFolder::take_lock(const std::string& name) {
  // Open (create) DIR.lock and take flock on it. A holder removes the file when it ends, so the
  // file locked must still be the one at the path (else retry on the new one).
  for (;;) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      throw ConfigError({name + ": cannot create the lock file " + quoted(lock_path_) + " (" +
                         std::strerror(errno) + "): opshock writes DIR.lock and DIR.partial "
                         "beside DIR, so the folder holding DIR must be writable"});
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
    if (::fstat(fd, &held) == 0 && ::lstat(lock_path_.c_str(), &at_path) == 0 &&
        held.st_dev == at_path.st_dev && held.st_ino == at_path.st_ino) {
      // A file of that name that opshock did not write is not taken over.
      const std::string text = lock_holder(fd);
      if (!S_ISREG(held.st_mode) ||
          text.find_first_not_of("0123456789") != std::string::npos) {
        ::close(fd);
        throw ConfigError({name + ": " + quoted(lock_path_) + " exists and is not an opshock "
                           "lock file; move it away or choose another --out"});
      }
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        const int write_error = errno;
        ::close(fd);
        throw ConfigError({name + ": cannot write the lock file " + quoted(lock_path_) + ": " +
                           std::strerror(write_error)});
      }
      lock_fd_ = fd;
      return;
    }
    ::close(fd);  // the holder removed it meanwhile: lock the file now at the path
  }
}

void ResultsFolder::remove_work_folder_with_nothing_computed(const std::string& name) {
  // This process holds the lock, so no other one writes the work folder.
  std::error_code error;
  if (fs::is_directory(work_, error) && !fs::is_symlink(work_, error) &&
      nothing_computed(work_))
    fs::remove_all(work_, error);
  if (exists_no_follow(work_) && !fs::is_directory(work_, error))
    throw ConfigError({name + ": " + quoted(work_) + " exists and is not opshock's work "
                       "folder; move it away or choose another --out"});
}

bool ResultsFolder::find_earlier_results() {
  std::error_code error;
  if (exists_no_follow(work_) && exists_no_follow(work_ / kMarker))
    earlier_ = work_;  // a killed command's: continued in place
  else if (!exists_no_follow(work_) && fs::is_directory(final_, error) &&
           exists_no_follow(final_ / kMarker))
    earlier_ = final_;
  if (earlier_.empty()) return false;
  done_ = true;  // until take_over_earlier(), nothing is moved
  return true;
}

void ResultsFolder::check_replaceable(const std::string& name) const {
  if (exists_no_follow(work_))
    throw ConfigError({name + ": " + quoted(work_) +
                       " holds the results of an earlier opshock command into this folder "
                       "that did not end (killed?); they are kept: look at them, then move "
                       "that folder away or remove it and run again (a study's or sweep's: "
                       "--resume continues it)"});
  if (!exists_no_follow(final_)) return;
  std::error_code error;
  if (!fs::is_directory(final_, error))
    throw ConfigError({name + ": " + quoted(final_) + " exists and is not a folder"});
  if (!replaceable(final_))
    throw ConfigError({name + ": the folder holds files opshock did not write (it has no " +
                       std::string(kMarker) + "), and a results folder is replaced as a "
                       "whole: choose another --out, or empty that folder"});
  const fs::path locked = first_unremovable_folder(final_);
  if (!locked.empty())
    throw ConfigError({name + ": " + quoted(locked) + " is not writable, so the earlier "
                       "results could not be removed when the new ones replace them: make it "
                       "writable (chmod -R u+w " + final_.string() + ") or choose another --out"});
}

void ResultsFolder::create_work_folder(const std::string& command, const std::string& name) {
  std::error_code error;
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
}

ResultsFolder::~ResultsFolder() {
  if (!done_) {
    // An exception left the command. With nothing computed, the work folder goes; else its
    // files are kept, in DIR if DIR held nothing before, else in DIR.failed: a failed command
    // never replaces earlier results.
    std::error_code error;
    if (nothing_computed(work_)) {
      fs::remove_all(work_, error);
    } else {
      const bool earlier = exists_no_follow(final_) && !fs::is_empty(final_, error);
      const fs::path target = earlier ? with_suffix(final_, ".failed") : final_;
      try {
        move_into_place(target);
        std::cerr << "opshock: the files written before the error are in " << quoted(target)
                  << (earlier ? " (" + quoted(final_) + " keeps the earlier results)" : "")
                  << "\n";
      } catch (const std::exception& e) {
        std::cerr << "opshock: " << e.what() << "\n";
      }
    }
  }
  release_lock();
}

void ResultsFolder::check_inputs_outside(const fs::path& out_dir,
                                         const std::vector<Input>& inputs) {
  const fs::path dir = folder_path(out_dir);
  std::error_code error;
  const auto inside = [](const fs::path& file, const fs::path& folder) {
    const auto [f, d] = std::mismatch(file.begin(), file.end(), folder.begin(), folder.end());
    return d == folder.end();
  };
  for (const char* suffix : {"", ".partial", ".failed"}) {
    const fs::path folder = fs::weakly_canonical(fs::absolute(with_suffix(dir, suffix)), error);
    for (const Input& input : inputs) {
      if (input.path.empty()) continue;
      const fs::path file = fs::weakly_canonical(fs::absolute(input.path), error);
      if (!folder.empty() && !file.empty() && inside(file, folder))
        throw ConfigError({"--out " + out_dir.string() + ": " + quoted(folder) + " holds " +
                           input.key + " " + quoted(input.path) + ", which this command reads "
                           "and which replacing the results folder would delete: move that "
                           "file out of it, or choose another --out"});
    }
  }
}

bool ResultsFolder::in_use(const fs::path& out_dir, std::string& holder) {
  const fs::path lock = with_suffix(folder_path(out_dir), ".lock");
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (held) holder = lock_holder(fd);
  ::close(fd);
  return held;
}

void ResultsFolder::take_over_earlier() {
  if (earlier_.empty() || !done_) return;
  if (earlier_ != work_) {
    std::error_code error;
    fs::rename(earlier_, work_, error);
    if (error)
      throw std::runtime_error("cannot move the earlier results " + quoted(earlier_) + " to " +
                               quoted(work_) + " to continue them: " + error.message());
  }
  done_ = false;
}

void ResultsFolder::publish() {
  if (done_) return;
  move_into_place(final_);
}

void ResultsFolder::move_into_place(const fs::path& target) {
  done_ = true;  // tried once: a failure is reported once, and the files stay in the work folder
  std::error_code error;
  if (exists_no_follow(target)) {
    if (fs::is_directory(target, error) && !replaceable(target))
      throw std::runtime_error(quoted(target) + " received files opshock did not write while "
                               "the command worked, so it is not replaced: the results are in " +
                               quoted(work_));
    const fs::path locked = fs::is_directory(target, error) ? first_unremovable_folder(target)
                                                            : fs::path();
    if (!locked.empty())
      throw std::runtime_error(quoted(locked) + " became read-only while the command worked, so " +
                               quoted(target) + " is not replaced: the results are in " +
                               quoted(work_));
    // One rename exchanges the folders; the earlier results are then at the work path.
    if (::renameat2(AT_FDCWD, work_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
      const int exchange_error = errno;
      if (exchange_error != EINVAL && exchange_error != ENOSYS)
        throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                                 quoted(target) + ": " + std::strerror(exchange_error));
      // A file system without the exchange: move the earlier folder aside, then this one in.
      const fs::path earlier = with_suffix(target, ".earlier");
      fs::rename(target, earlier, error);
      if (!error) fs::rename(work_, target, error);
      if (error)
        throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                                 quoted(target) + ": " + error.message());
      fs::remove_all(earlier, error);
    } else {
      fs::remove_all(work_, error);
    }
    if (error)
      throw std::runtime_error("the earlier results that " + quoted(target) +
                               " held could not be removed: " + error.message());
    return;
  }
  fs::rename(work_, target, error);
  if (error)
    throw std::runtime_error("cannot move the results " + quoted(work_) + " to " +
                             quoted(target) + ": " + error.message());
}

void ResultsFolder::discard() {
  if (done_) return;
  std::error_code error;
  fs::remove_all(work_, error);
  done_ = true;
}

void ResultsFolder::release_lock() noexcept {
  if (lock_fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still held: the next process creates a fresh one
  ::close(lock_fd_);
  lock_fd_ = -1;
}

}  // namespace opshock::cli
