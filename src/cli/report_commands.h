// The `qpole report` and `qpole reproduce` subcommands: their arguments
// parsed into a ReportRequest or ReproduceRequest (jobs/report_job.h,
// jobs/reproduce_job.h) and the outcome printed.
//
//   qpole report DIR [--report-config FILE] [--claims FILE]
//   qpole reproduce [--out DIR] [--seeds N] [--jobs N] [--quick]
//                   [--studies DIR] [--only NAME,...] [--claims FILE]
//                   [--decide [--max-seeds N]] [-q]
//
// configs/report.toml, configs/claims.toml and configs/studies/ are looked
// up in the current directory first, then in the source tree qpole was built
// from (studies/project_paths.h ResolveProjectPath).
#ifndef QPOLE_CLI_REPORT_COMMANDS_H_
#define QPOLE_CLI_REPORT_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "jobs/report_job.h"
#include "jobs/reproduce_job.h"

namespace qpole {

class ReportCommands {
 public:
  // Registers both subcommands on `app` (before app.parse()).
  explicit ReportCommands(CLI::App& app);

  // After app.parse(): if one of the two subcommands was chosen, runs it and
  // returns its exit status (0, or 130 when reproduce was interrupted by
  // SIGINT/SIGTERM); otherwise nullopt. qpole::Error propagates to the
  // caller (exit status 2); so does NumericalError when runs diverged (after
  // the report of the others was written).
  std::optional<int> RunIfSelected(int argc, char** argv);

 private:
  int Report();
  int Reproduce(int argc, char** argv);

  CLI::App* report_;
  CLI::App* reproduce_;
  ReportRequest report_request_;
  std::string report_dir_, report_config_, claims_;
  ReproduceRequest reproduce_request_;
  std::string out_, studies_, reproduce_claims_;
  int64_t seeds_ = -1;
  int64_t max_seeds_ = 0;
  bool quiet_ = false;
};

}  // namespace qpole

#endif  // QPOLE_CLI_REPORT_COMMANDS_H_
