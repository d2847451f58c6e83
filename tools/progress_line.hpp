#pragma once
// Progress on standard error, in the form the reader of standard error can use. A terminal
// gets one line rewritten in place (a carriage return before each update, a few a second); a
// file or a pipe (nohup, a batch job's log, `2> log`) gets a plain line at every tenth of the
// work done and at least every 30 s of wall time, so that the log reads line by line.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace opshock::cli {

class ProgressLine {
 public:
  enum class Mode { kTerminal, kLog };

  // kTerminal when standard error is a terminal, else kLog.
  static Mode mode_of_standard_error() { return isatty(STDERR_FILENO) ? Mode::kTerminal : Mode::kLog; }

  // `terminal_interval_s`: the least wall time between two updates of a terminal's line.
  ProgressLine(Mode mode, double terminal_interval_s)
      : mode_(mode), terminal_interval_s_(terminal_interval_s) {}

  // Shows `text` (one line, without a line break) for the fraction `done` of the work at wall
  // time `wall_s` when an update is due; `last` shows it in any case and ends the line.
  void update(double done, double wall_s, const std::string& text, bool last) {
    if (!last && !due(done, wall_s)) return;
    shown_wall_s_ = wall_s;
    if (std::isfinite(done)) shown_tenths_ = std::floor(10.0 * done);
    if (mode_ == Mode::kTerminal) {
      std::fprintf(stderr, "\r%s", text.c_str());
      open_ = !last;
      if (last) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "%s\n", text.c_str());
    }
    std::fflush(stderr);
  }

  // Ends a terminal's line that is still open (the work stopped before its last update).
  void finish() {
    if (!open_) return;
    std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  bool due(double done, double wall_s) const {
    if (shown_wall_s_ < 0.0) return true;  // the first update
    const double since_s = wall_s - shown_wall_s_;
    if (mode_ == Mode::kTerminal) return since_s >= terminal_interval_s_;
    return since_s >= kLogInterval_s || std::floor(10.0 * done) > shown_tenths_;
  }

  static constexpr double kLogInterval_s = 30.0;
  Mode mode_;
  double terminal_interval_s_;
  double shown_wall_s_ = -1.0;
  double shown_tenths_ = -1.0;
  bool open_ = false;
};

}  // namespace opshock::cli
