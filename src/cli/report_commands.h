// The `qpole report` and `qpole reproduce` subcommands
// (report/study_report.h, experiment/reproduce.h).
//
//   qpole report DIR [--report-config FILE] [--claims FILE]
//   qpole reproduce [--out DIR] [--seeds N] [--jobs N] [--quick]
//                   [--studies DIR] [--only NAME,...] [--claims FILE]
//                   [--decide [--max-seeds N]] [-q]
//
// configs/report.toml, configs/claims.toml and configs/studies/ are looked
// up in the current directory first, then in the source tree qpole was built
// from (experiment/reproduce.h ResolveProjectPath).
#ifndef QPOLE_CLI_REPORT_COMMANDS_H_
#define QPOLE_CLI_REPORT_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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
  // report
  std::string report_dir_;
  std::string report_config_;
  std::string claims_;
  // reproduce
  std::string out_;
  int64_t seeds_ = -1;
  int jobs_ = 0;
  bool quick_ = false;
  std::string studies_;
  std::vector<std::string> only_;
  std::string reproduce_claims_;
  bool decide_ = false;
  int64_t max_seeds_ = 0;
  bool quiet_ = false;
};

}  // namespace qpole

#endif  // QPOLE_CLI_REPORT_COMMANDS_H_
