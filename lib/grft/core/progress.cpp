#include "grft/core/progress.hpp"

#include <cstdio>
#include <cstdlib>

#include <unistd.h>

namespace grft {

ProgressLine::ProgressLine(double tty_interval_s, double file_interval_s)
    : tty_(::isatty(::fileno(stderr)) == 1),
      interval_s_(tty_ ? tty_interval_s : file_interval_s),
      last_(std::chrono::steady_clock::now()) {
  // GRFT_PROGRESS_INTERVAL_S=T overrides both intervals (0: every update).
  if (const char* env = std::getenv("GRFT_PROGRESS_INTERVAL_S")) {
    char* end = nullptr;
    const double t = std::strtod(env, &end);
    if (end != env && *end == '\0' && t >= 0 && t < 1e6) interval_s_ = t;
  }
}

bool ProgressLine::Due() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= interval_s_;
}

void ProgressLine::Print(const std::string& text, bool force) {
  if (!force && !Due()) return;
  last_ = std::chrono::steady_clock::now();
  if (tty_) {
    std::fprintf(stderr, "\r%s ", text.c_str());
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
  printed_ = true;
}

void ProgressLine::Finish() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
  printed_ = false;
}

}  // namespace grft
