// Progress lines on stderr for long runs (DEM beds, runs, experiments, the
// angle of repose), written so that both a terminal and a log file read
// well: on a terminal one line rewritten in place ("\r...") at most once a
// second; when stderr is a file or a pipe, whole newline-terminated lines at
// most once every `file_interval_s` (a log of one bed preparation is then a
// few lines, not one line of carriage returns). GRFT_PROGRESS_INTERVAL_S=T
// in the environment sets both intervals (0: a line at every update).
#pragma once

#include <chrono>
#include <string>

namespace grft {

class ProgressLine {
 public:
  /// `tty_interval_s` and `file_interval_s`: least time between two lines.
  explicit ProgressLine(double tty_interval_s = 1.0, double file_interval_s = 10.0);
  /// Whether a line is due now (call before formatting an expensive line).
  bool Due() const;
  /// Writes the line if due (or always with force), as described above.
  void Print(const std::string& text, bool force = false);
  /// Ends the in-place line on a terminal (a newline); nothing on a file.
  void Finish();
  bool to_terminal() const { return tty_; }

 private:
  bool tty_;
  double interval_s_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace grft
