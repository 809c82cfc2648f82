#include "cli/report_commands.h"

#include <cstdio>
#include <filesystem>

#include "cli/interrupt.h"
#include "run/progress.h"
#include "verdicts/decide_plan.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

void PrintReport(const ReportResult& r) {
  size_t counts[5] = {0, 0, 0, 0, 0};
  for (const auto& v : r.verdicts) ++counts[static_cast<int>(v.verdict)];
  std::printf("report: %s\n", r.html.c_str());
  std::printf("  %zu studies, %zu figures; %zu claims: %zu hold, %zu do not hold, %zu no "
              "meaningful difference, %zu inconclusive, %zu not measured\n",
              r.studies, r.figures, r.verdicts.size(), counts[0], counts[1], counts[2],
              counts[3], counts[4]);
  for (const auto& v : r.verdicts) {
    std::printf("  %-24s %-6s %s: %s\n", VerdictName(v.verdict).c_str(),
                v.seeds ? (std::to_string(v.seeds) + "s").c_str() : "", v.claim_id.c_str(),
                v.text.c_str());
  }
  std::printf("  findings: %s\n", r.findings.c_str());
}

}  // namespace

ReportCommands::ReportCommands(CLI::App& app) {
  report_ = app.add_subcommand(
      "report", "write report.html (figures, findings, summaries) for a study or reproduction directory");
  report_->add_option("dir", report_dir_,
                      "a study directory (qpole sweep) or a directory of them (qpole reproduce)")
      ->required();
  report_->add_option("--report-config", report_config_,
                      "which figures each study gets (default configs/report.toml)");
  report_->add_option("--claims", claims_, "the claims to judge (default configs/claims.toml)");

  reproduce_ = app.add_subcommand(
      "reproduce", "run every study of configs/studies/ (resumable), then write the report");
  reproduce_->add_option("--out", out_,
                         "reproduction directory (default runs/reproduce, or "
                         "runs/reproduce-quick with --quick)");
  reproduce_->add_option("--seeds", seeds_,
                         "seeds per configuration (default 10; with --quick each study's "
                         "quick_seeds)")
      ->check(CLI::PositiveNumber);
  reproduce_->add_option("--jobs,-j", reproduce_request_.jobs, "runs in parallel (default: all cores)")
      ->check(CLI::PositiveNumber);
  reproduce_->add_flag("--quick", reproduce_request_.quick,
                       "each study's [quick] settings: few seeds, short budgets (smoke test)");
  reproduce_->add_option("--studies", studies_,
                         "directory of study files (default configs/studies)");
  reproduce_->add_option("--only", reproduce_request_.only, "run only these studies (by name)")->delimiter(',');
  reproduce_->add_option("--claims", reproduce_claims_,
                         "the claims to judge (and with --decide, to decide; default "
                         "configs/claims.toml)");
  reproduce_->add_flag("--decide", reproduce_request_.decide,
                       "choose the seeds by the data: run each study at --seeds (default 10), "
                       "then double them at planned looks while one of its claims is "
                       "undecided, up to --max-seeds (group-sequential error control)");
  reproduce_->add_option("--max-seeds", max_seeds_,
                         "with --decide: the cap on seeds per configuration (default " +
                             std::to_string(kDefaultMaxSeeds) + ")")
      ->check(CLI::PositiveNumber);
  reproduce_->add_flag("--quiet,-q", quiet_, "no progress display");
  reproduce_->footer(
      "\nRe-running the same command skips finished runs, so an interrupted reproduction\n"
      "continues where it stopped. The report is DIR/report.html.");
}

std::optional<int> ReportCommands::RunIfSelected(int argc, char** argv) {
  if (*report_) return Report();
  if (*reproduce_) return Reproduce(argc, argv);
  return std::nullopt;
}

int ReportCommands::Report() {
  report_request_.dir = report_dir_;
  report_request_.report_config = report_config_;
  report_request_.claims = claims_;
  PrintReport(qpole::Report(report_request_));
  return 0;
}

int ReportCommands::Reproduce(int argc, char** argv) {
  ReproduceRequest& r = reproduce_request_;
  r.out = out_;
  r.studies = studies_;
  r.seeds = seeds_ > 0 ? static_cast<size_t>(seeds_) : 0;
  r.max_seeds = static_cast<size_t>(max_seeds_);
  r.claims = reproduce_claims_;
  r.progress = !quiet_;
  r.command = "qpole";
  for (int i = 1; i < argc; ++i) r.command += " " + ShellQuote(argv[i]);
  r.keep_going = StopOnSignal();
  const ReproduceOutcome o = qpole::Reproduce(r, FrontEnd::kCli);
  if (o.run.stopped) {
    std::fprintf(stderr, "interrupted: rerun the same command to continue\n");
    return 130;
  }
  size_t trained = 0, skipped = 0;
  for (const StudyOutcome& s : o.run.studies) {
    trained += s.sweep.trained;
    skipped += s.sweep.skipped;
  }
  std::printf("reproduction: %zu studies, %zu run(s) trained, %zu already finished (%s)\n",
              o.run.studies.size(), trained, skipped, FormatDuration(o.run.wall_seconds).c_str());
  PrintReport(*o.report);
  ThrowIfRunsFailed(o.run.failed, /*report_written=*/true);
  return 0;
}

}  // namespace qpole
