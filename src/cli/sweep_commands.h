// The `qpole sweep` and `qpole aggregate` subcommands: their arguments parsed
// into a SweepRequest (jobs/sweep_job.h) and its outcome printed.
//
//   qpole sweep STUDY [--out DIR] [--jobs N] [--seeds N] [--quick]
//                     [--list | --index I] [--decide [--max-seeds N] [--claims FILE]] [-q]
//   qpole aggregate DIR
#ifndef QPOLE_CLI_SWEEP_COMMANDS_H_
#define QPOLE_CLI_SWEEP_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "jobs/sweep_job.h"

namespace qpole {

class SweepCommands {
 public:
  // Registers both subcommands on `app` (before app.parse()).
  explicit SweepCommands(CLI::App& app);

  // After app.parse(): if one of the two subcommands was chosen, runs it and
  // returns its exit status (0, or 130 when interrupted by SIGINT/SIGTERM);
  // otherwise nullopt. qpole::Error propagates to the caller, which reports
  // it (exit status 2); so does NumericalError when runs diverged (the other
  // runs finished and were aggregated).
  std::optional<int> RunIfSelected();

 private:
  int Sweep();
  int Aggregate();

  CLI::App* app_;
  CLI::App* sweep_;
  CLI::App* aggregate_;
  SweepRequest request_;
  std::string study_, out_, claims_;
  int64_t seeds_ = 0;
  int64_t index_ = -1;
  int64_t max_seeds_ = 0;
  bool quiet_ = false;
  std::string aggregate_dir_;
};

}  // namespace qpole

#endif  // QPOLE_CLI_SWEEP_COMMANDS_H_
