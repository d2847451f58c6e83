#pragma once
// The results folder of one command (--out DIR), so that DIR holds one run's files or
// another's, never a mix, and two processes never write into one folder:
//
// - A lock (DIR.lock beside DIR, held with flock while the command works, so a crashed or
//   killed process releases it): a second process on the same DIR is refused at once.
// - The command writes into a work folder beside DIR, DIR.partial, which publish() moves into
//   place as DIR (exchanged with an earlier DIR in one rename, then the earlier one removed):
//   readers of DIR see the earlier results whole until the new ones are whole.
// - DIR is replaced only if it is missing, an empty folder, or a folder opshock wrote (it holds
//   the marker file .opshock-results): a folder with other files is never deleted. DIR may not
//   be (or hold) the current folder, lie inside another results folder or inside the work
//   folder, failed files or lock beside one (except a point run of a study or sweep in that
//   study's own work folder, kStudyFolderVariable), or be a mount point; a symbolic link to a
//   folder stands for that folder. Its name may not end in .partial, .failed, .lock or
//   .earlier, the names opshock gives those files beside a results folder.
// - DIR is replaced only if this process may remove every file in it (each folder in it
//   writable), so a replaced folder never leaves its earlier results half removed.
// - A DIR.partial left by a process that was killed (SIGKILL) holds that run's results up to
//   its end; it is never deleted: the next command on DIR refuses to start until the user
//   moves or removes it. One with nothing computed in it (config.toml, and history.csv with
//   its header line alone) is removed.
// - A command that fails with an exception never replaces earlier results: its files go to
//   DIR.failed when DIR held results.
//
// - A study resumed (Mode::kResume) continues the earlier study's folder instead: DIR.partial
//   left by a killed study, else DIR; take_over_earlier() makes it the work folder.
//
// Refusals throw ConfigError (bad input, exit status 2) naming DIR and what to do; a failure of
// the file system (cannot create, rename) throws std::runtime_error.

#include <filesystem>
#include <string>
#include <vector>

namespace opshock::cli {

// The environment variable a study or sweep sets in every point run it starts: its work
// folder (absolute), inside which the point runs write their own results folders.
inline constexpr char kStudyFolderVariable[] = "OPSHOCK_STUDY_FOLDER";

class ResultsFolder {
 public:
  enum class Mode {
    kStartAnew,  // an empty work folder
    kResume,     // the earlier results, if any, become the work folder (take_over_earlier)
  };
  // Locks DIR, checks that it may be replaced and creates the empty work folder (with the
  // marker). `command` names the writer in the marker ("run", "sweep", ...). With kResume and
  // earlier results (earlier() not empty) no work folder is made yet: nothing is moved or
  // removed until take_over_earlier().
  ResultsFolder(const std::filesystem::path& out_dir, const std::string& command,
                Mode mode = Mode::kStartAnew);
  // Neither published nor discarded (an exception left the command): a work folder with
  // nothing beyond config.toml is removed; one with results is moved to DIR if DIR held nothing
  // before, else to DIR.failed (an earlier DIR stays as it was). The lock is released.
  ~ResultsFolder();
  ResultsFolder(const ResultsFolder&) = delete;
  ResultsFolder& operator=(const ResultsFolder&) = delete;

  // kResume: the folder holding the earlier results (DIR.partial of a killed command, else
  // DIR), empty when there were none (then the work folder is new and empty).
  const std::filesystem::path& earlier() const { return earlier_; }
  // kResume: makes the earlier folder the work folder (DIR is moved to DIR.partial), whose
  // files the command then continues. Throws std::runtime_error when the rename fails.
  void take_over_earlier();

  // Where the command writes its files while it works (DIR.partial).
  const std::filesystem::path& work() const { return work_; }
  // DIR, where the files are after publish().
  const std::filesystem::path& final() const { return final_; }
  // Moves the work folder into place as DIR (replacing an earlier DIR as a whole). Throws
  // std::runtime_error when the file system refuses.
  void publish();
  // Removes the work folder: the command wrote nothing worth keeping (it was refused before it
  // computed). An earlier DIR stays as it was.
  void discard();

  // An input file of the command: the key or option that names it, and its path.
  struct Input {
    std::string key;  // "slider.rail_file", "the configuration file", "--modes"
    std::filesystem::path path;
  };
  // Refuses (ConfigError) an --out DIR that holds, or whose work folder or failed files hold,
  // one of `inputs`: replacing DIR would delete a file the case reads. Call before the
  // ResultsFolder of DIR is made.
  static void check_inputs_outside(const std::filesystem::path& out_dir,
                                   const std::vector<Input>& inputs);

  // Whether a process holds DIR's lock now (it is writing DIR); its pid in `holder` if known.
  static bool in_use(const std::filesystem::path& out_dir, std::string& holder);

  // The marker file's name: a folder holding it was written by opshock and may be replaced.
  static constexpr const char* kMarker = ".opshock-results";

 private:
  // The steps of the constructor, in order after the checks of DIR's name and place: the lock
  // (ConfigError when another process holds it or DIR.lock is not opshock's), the removal of a
  // work folder with nothing computed in it, with kResume the earlier results to continue
  // (true when there are some: earlier_ set), the refusals of a DIR that may not be replaced,
  // and the new work folder with the marker.
  void take_lock(const std::string& name);
  void remove_work_folder_with_nothing_computed(const std::string& name);
  bool find_earlier_results();
  void check_replaceable(const std::string& name) const;
  void create_work_folder(const std::string& command, const std::string& name);
  void release_lock() noexcept;
  // Moves the work folder to `target`, replacing an earlier folder there as a whole.
  void move_into_place(const std::filesystem::path& target);

  std::filesystem::path final_;
  std::filesystem::path work_;
  std::filesystem::path lock_path_;
  std::filesystem::path earlier_;
  int lock_fd_ = -1;
  bool done_ = false;  // published, discarded, a move tried, or earlier results not taken over
};

}  // namespace opshock::cli
