#pragma once
// The stop signals while a run or a sweep works: SIGINT and SIGTERM, and the ones a terminal or
// a pipe sends (SIGHUP when the terminal closes, SIGPIPE when a reader of its output goes away,
// SIGUSR1 as a user's own). The handler records the first; the work stops at its next safe
// point (a run after its current step, a sweep after forwarding the signal to its level runs
// and waiting for them) and keeps its results. A second one ends the process at once, saying
// on standard error where the results so far are and what to do; a second SIGPIPE is ignored
// (the write that raised it fails with EPIPE, which the writer reports).

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdlib>
#include <string>

namespace opshock::cli {

inline volatile std::sig_atomic_t g_stop_signal = 0;

inline constexpr std::array<int, 5> kStopSignals{SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGPIPE};

extern "C" inline void record_stop_signal(int signal_number) {
  if (g_stop_signal == 0) {
    g_stop_signal = signal_number;
    return;
  }
  if (signal_number == SIGPIPE) return;
  static const char kMessage[] =
      "\nopshock: a second stop signal: ending at once. The results so far stay in the work "
      "folder DIR.partial beside --out DIR: look at them, then move or remove that folder before "
      "the next command on DIR (a study's or sweep's: --resume continues it)\n";
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  signal(signal_number, SIG_DFL);
  raise(signal_number);
}

// Installs record_stop_signal for kStopSignals while it lives.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = record_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    for (std::size_t k = 0; k < kStopSignals.size(); ++k)
      sigaction(kStopSignals[k], &action, &old_[k]);
  }
  ~StopSignals() {
    for (std::size_t k = 0; k < kStopSignals.size(); ++k)
      sigaction(kStopSignals[k], &old_[k], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // The signal received since construction, 0 if none.
  static int received() { return g_stop_signal; }

 private:
  std::array<struct sigaction, kStopSignals.size()> old_{};
};

// The environment variable a study or sweep sets in every point run it starts: its own pid.
inline constexpr char kStudyPidVariable[] = "OPSHOCK_STUDY_PID";

// In a point run of a study (kStudyPidVariable set): the run gets SIGTERM when the study ends
// without stopping it (killed), so no point run outlives its study and writes into a folder
// no one watches. Call once StopSignals is installed (the run then stops after its current
// step and keeps its results); raises SIGTERM at once when the study has already ended.
inline void stop_with_study() {
  const char* study = std::getenv(kStudyPidVariable);
  if (study == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (std::to_string(getppid()) != study) raise(SIGTERM);
}

inline const char* signal_name(int signal_number) {
  switch (signal_number) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGUSR1: return "SIGUSR1";
    case SIGPIPE: return "SIGPIPE";
    default: return "a signal";
  }
}

}  // namespace opshock::cli
