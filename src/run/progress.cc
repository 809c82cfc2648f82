#include "run/progress.h"

#include <unistd.h>

#include <cmath>

namespace qpole {

Progress::Progress(bool enabled, double plain_interval_s)
    : enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) != 0),
      plain_interval_s_(plain_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
      .count();
}

std::string FormatDuration(double s) {
  char buf[64];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  } else {
    int total = static_cast<int>(std::lround(s));
    std::snprintf(buf, sizeof buf, "%d min %02d s", total / 60, total % 60);
  }
  return buf;
}

std::string Progress::Line(double fraction, const std::string& text) const {
  double elapsed = ElapsedSeconds();
  std::string eta = "--";
  if (fraction > 0.001) eta = FormatDuration(elapsed * (1 - fraction) / fraction);
  char pct[32];
  std::snprintf(pct, sizeof pct, "%5.1f%%", 100 * fraction);
  return std::string(pct) + "  " + text + "  elapsed " + FormatDuration(elapsed) +
         "  ETA " + eta;
}

void Progress::Update(double fraction, const std::string& text) {
  if (!enabled_) return;
  fraction_ = fraction;
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  if (tty_) {
    if (drawn_ && since < 0.1) return;
    std::fprintf(stderr, "\r\033[K%s", Line(fraction, text).c_str());
  } else {
    if (since < plain_interval_s_) return;
    std::fprintf(stderr, "%s\n", Line(fraction, text).c_str());
  }
  std::fflush(stderr);
  drawn_ = true;
  last_ = now;
}

void Progress::Finish(const std::string& text) {
  if (!enabled_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", Line(1.0, text).c_str());
  std::fflush(stderr);
}

void Progress::Stop(const std::string& text) {
  if (!enabled_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  char pct[32];
  std::snprintf(pct, sizeof pct, "%5.1f%%", 100 * fraction_);
  std::fprintf(stderr, "%s  %s  elapsed %s\n", pct, text.c_str(),
               FormatDuration(ElapsedSeconds()).c_str());
  std::fflush(stderr);
}

}  // namespace qpole
