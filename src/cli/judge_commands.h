// The `qpole judge` subcommand (report/judge_values.h): the verdict rules of
// `qpole report` on runs given as numbers, e.g. per-seed results of another
// library.
//
//   qpole judge VALUES.csv --claims CLAIMS.toml [--decide] [--seeds N]
//               [--max-seeds N] [--json] [--out DIR]
#ifndef QPOLE_CLI_JUDGE_COMMANDS_H_
#define QPOLE_CLI_JUDGE_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace qpole {

class JudgeCommands {
 public:
  // Registers the subcommand on `app` (before app.parse()).
  explicit JudgeCommands(CLI::App& app);

  // After app.parse(): if `judge` was chosen, runs it and returns its exit
  // status (0); otherwise nullopt. qpole::Error propagates to the caller,
  // which reports it (exit status 2); nothing is written then.
  std::optional<int> RunIfSelected();

 private:
  int Judge();

  CLI::App* judge_;
  std::string values_;
  std::string claims_;
  bool decide_ = false;
  int64_t seeds_ = 0;      // 0: not given
  int64_t max_seeds_ = 0;  // 0: not given
  bool json_ = false;
  std::string out_;
};

}  // namespace qpole

#endif  // QPOLE_CLI_JUDGE_COMMANDS_H_
