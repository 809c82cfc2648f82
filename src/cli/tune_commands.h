// The `qpole tune` subcommand: its arguments parsed into a TuneRequest
// (jobs/tune_job.h) and its outcome printed.
//
//   qpole tune SPACE.toml --out DIR [--jobs N] [--list] [--quiet]
#ifndef QPOLE_CLI_TUNE_COMMANDS_H_
#define QPOLE_CLI_TUNE_COMMANDS_H_

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "jobs/tune_job.h"

namespace qpole {

class TuneCommands {
 public:
  // Registers the subcommand on `app` (before app.parse()).
  explicit TuneCommands(CLI::App& app);

  // After app.parse(): if `tune` was chosen, runs it and returns its exit
  // status (0, or 130 when interrupted by SIGINT/SIGTERM); otherwise nullopt.
  // qpole::Error propagates to the caller, which reports it (exit status 2).
  std::optional<int> RunIfSelected();

 private:
  int Tune();

  CLI::App* tune_;
  TuneRequest request_;
  std::string space_, out_;
  bool quiet_ = false;
};

}  // namespace qpole

#endif  // QPOLE_CLI_TUNE_COMMANDS_H_
