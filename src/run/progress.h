// A progress display on stderr: one line redrawn in place on a terminal,
// plain periodic lines otherwise (logs, CI). Display only: wall-clock time
// never reaches learning logic or any output file.
#ifndef QPOLE_RUN_PROGRESS_H_
#define QPOLE_RUN_PROGRESS_H_

#include <chrono>
#include <cstdio>
#include <string>

namespace qpole {

class Progress {
 public:
  // `enabled` false prints nothing. On a non-terminal, a line is printed at
  // most every `plain_interval_s` seconds.
  explicit Progress(bool enabled, double plain_interval_s = 5.0);
  // Shows `text` with the fraction done and an ETA. Cheap to call often:
  // redraws at most 10 times a second.
  void Update(double fraction, const std::string& text);
  // Prints the final state (100%) and a newline.
  void Finish(const std::string& text);
  // Prints `text` at the fraction last given to Update (a run stopped early
  // is not done), without an ETA, and a newline.
  void Stop(const std::string& text);
  double ElapsedSeconds() const;

 private:
  std::string Line(double fraction, const std::string& text) const;
  bool enabled_;
  bool tty_;
  double plain_interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  double fraction_ = 0.0;  // the last fraction given to Update
};

// How a long call runs, shared by every options struct and job request
// that trains many runs (SweepOptions, TuneOptions, ReproduceOptions and
// their requests in jobs/): how many at once, whether it shows progress, and
// how Ctrl-C reaches it.
struct Execution {
  int jobs = 0;          // runs in parallel; 0: hardware_concurrency()
  bool progress = true;  // progress display on stderr
  // Polled after every episode of every run and before each new run;
  // returning false stops the call (runs in progress stay unfinished and
  // are redone by the next call with the same arguments).
  bool (*keep_going)() = nullptr;
};

// "1.2 s", "3 min 05 s".
std::string FormatDuration(double seconds);

}  // namespace qpole

#endif  // QPOLE_RUN_PROGRESS_H_
