#pragma once
// SIGINT and SIGTERM while a run or a sweep works: the handler records the signal (and
// restores the default action, so a second one ends the process at once); the work stops at
// its next safe point (a run after its current step, a sweep after forwarding the signal to
// its level runs and waiting for them).

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

namespace opshock::cli {

inline volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" inline void record_stop_signal(int signal_number) { g_stop_signal = signal_number; }

// Installs record_stop_signal for SIGINT and SIGTERM while it lives.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = record_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // The signal received since construction, 0 if none.
  static int received() { return g_stop_signal; }

 private:
  struct sigaction old_int_ {}, old_term_ {};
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
  return signal_number == SIGINT ? "SIGINT" : signal_number == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace opshock::cli
