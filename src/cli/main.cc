// qpole: the command line. Each subcommand parses its options with CLI11 and
// calls the library; qpole::Error is caught here, printed, and turned into
// exit status 2.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/interrupt.h"
#include "cli/judge_commands.h"
#include "cli/render_commands.h"
#include "cli/report_commands.h"
#include "cli/sweep_commands.h"
#include "cli/tune_commands.h"
#include "core/error.h"
#include "env/golden.h"
#include "run/run.h"
#include "jobs/policy_job.h"
#include "jobs/train_job.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

constexpr int kUserError = 2;

// Every --help ends with this pointer rather than all the keys.
constexpr char kKeysPointer[] =
    "\nConfig keys (set in a CONFIG file or with --set key=value): 'qpole keys' "
    "lists every key with its type, default, range and meaning.";

struct TrainArgs {
  std::string config;
  std::vector<std::string> sets;
  int64_t seed = -1;
  std::string out;
  std::string resume;
  bool quiet = false;
};

int Train(const TrainArgs& a) {
  TrainRequest r;
  r.config = a.config;
  r.sets = a.sets;
  if (a.seed >= 0) r.seed = a.seed;
  r.out = a.out;
  r.resume = a.resume;
  r.progress = !a.quiet;
  r.keep_going = StopOnSignal();
  const TrainOutcome o = qpole::Train(r, FrontEnd::kCli);
  if (!o.run.finished) {
    std::fprintf(stderr, "interrupted after %lld episodes; resume with: qpole train --resume %s\n",
                 static_cast<long long>(o.run.episodes), o.run.dir.c_str());
    return 130;
  }
  if (o.run.eval) {
    std::printf("greedy evaluation (%s): mean %.2f  std %.2f over %lld episodes\n",
                o.policy.c_str(), o.run.eval->mean, o.run.eval->std,
                static_cast<long long>(o.run.eval->episodes));
  }
  std::printf("run directory: %s\n", o.run.dir.c_str());
  std::printf("  summary:  %s\n", (o.run.dir / "summary.json").c_str());
  if (o.figures) std::printf("  figure:   %s\n", (o.run.dir / "learning_curve.png").c_str());
  return 0;
}

struct EvalArgs {
  std::string run_dir;
  int64_t episodes = -1;
  int64_t seed = -1;
  bool json = false;
  bool final_network = false;
  bool best = false;  // the default, accepted as before
};

int Eval(const EvalArgs& a) {
  RunPolicy p(a.run_dir, a.final_network ? PolicyChoice::kFinal : PolicyChoice::kKept);
  EvalRequest request;
  if (a.episodes >= 0) request.episodes = a.episodes;
  if (a.seed >= 0) request.seed = a.seed;
  const EvalOutcome o = Evaluate(p, request, FrontEnd::kCli);
  const EvalResult& r = o.result;
  if (a.json) {
    nlohmann::ordered_json j = {{"run", a.run_dir}, {"network", p.policy().which()},
                                {"episodes", r.episodes}, {"seed", o.seed},
                                {"mean", r.mean},         {"std", r.std},
                                {"min", r.min},           {"max", r.max}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("greedy evaluation of %s (%s): %lld episodes (seed %lld, limit %lld steps)\n",
                a.run_dir.c_str(), DescribePolicy(p.config(), p.policy().which()).c_str(),
                static_cast<long long>(r.episodes), static_cast<long long>(o.seed),
                static_cast<long long>(o.max_episode_steps));
    std::printf("  mean %.2f  std %.2f  min %.0f  max %.0f\n", r.mean, r.std, r.min, r.max);
  }
  return 0;
}

int VerifyEnv(const std::string& file) {
  GoldenReport r = VerifyGoldenFile(file);
  std::printf("%s\n", FormatReport(r).c_str());
  return r.ok() ? 0 : 1;
}

int Main(int argc, char** argv) {
  CLI::App app{"qpole: fast, reproducible value-based RL on CartPole "
               "(tabular Q-learning, DQN, Double DQN)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "qpole 0.1.0");
  app.footer(kKeysPointer);

  TrainArgs ta;
  CLI::App* train = app.add_subcommand("train", "train an agent and write a run directory");
  train->add_option("config", ta.config, "config file (TOML), e.g. configs/seed/tabular.toml");
  train->add_option("--set", ta.sets, "override a config key: --set tabular.alpha=0.5 (repeatable)");
  train->add_option("--seed", ta.seed, "the run's seed (same as --set run.seed=N)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--out", ta.out, "run directory to create (default runs/<config>-seed<N>)");
  train->add_option("--resume", ta.resume,
                    "continue the unfinished run in this directory; with --set, change "
                    "a budget or output key (any other change is refused)");
  train->add_flag("--quiet,-q", ta.quiet, "no progress display");
  train->footer(kKeysPointer);

  EvalArgs ea;
  CLI::App* eval = app.add_subcommand("eval", "evaluate a run's greedy policy on CartPole-v1");
  eval->add_option("run_dir", ea.run_dir, "a run directory written by qpole train")->required();
  eval->add_option("--episodes", ea.episodes, "episodes (default: the run's eval.episodes)");
  eval->add_option("--seed", ea.seed, "seed of the first reset (default: the run's eval.seed)")
      ->check(CLI::NonNegativeNumber);
  eval->add_flag("--json", ea.json, "print one JSON object");
  CLI::Option* final_flag = eval->add_flag(
      "--final", ea.final_network,
      "evaluate the last network instead of the run's result (the best one kept "
      "by periodic evaluation, DQN with dqn.eval_every > 0)");
  eval->add_flag("--best", ea.best, "the run's result (the default; kept for older scripts)")
      ->excludes(final_flag);

  CLI::App* keys = app.add_subcommand("keys", "list every config key with its type, default, range and meaning");

  std::string golden;
  CLI::App* verify = app.add_subcommand(
      "verify-env", "replay Gymnasium-recorded CartPole trajectories and compare bit for bit");
  verify->add_option("file", golden, "golden file, e.g. tests/data/cartpole_golden_public.json")
      ->required();

  SweepCommands sweep_commands(app);
  TuneCommands tune_commands(app);
  ReportCommands report_commands(app);
  JudgeCommands judge_commands(app);
  RenderCommands render_commands(app);
  // Every subcommand's --help ends by pointing to 'qpole keys', after its
  // own footer where it has one.
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    const std::string footer = sub->get_footer();
    if (footer.find("'qpole keys'") == std::string::npos) {
      sub->footer(footer.empty() ? std::string(kKeysPointer) : footer + "\n" + kKeysPointer);
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : kUserError;
  }
  try {
    if (*train) return Train(ta);
    if (*eval) return Eval(ea);
    if (*verify) return VerifyEnv(golden);
    if (*keys) {
      BoundRunConfig bound;
      std::printf("%s", bound.schema().HelpText().c_str());
      return 0;
    }
    if (auto rc = sweep_commands.RunIfSelected()) return *rc;
    if (auto rc = tune_commands.RunIfSelected()) return *rc;
    if (auto rc = report_commands.RunIfSelected(argc, argv)) return *rc;
    if (auto rc = judge_commands.RunIfSelected()) return *rc;
    if (auto rc = render_commands.RunIfSelected()) return *rc;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "\nqpole: numerical fault: %s\n", e.what());
    return 3;
  } catch (const Error& e) {
    std::fprintf(stderr, "\nqpole: error: %s\n", e.what());
    return kUserError;
  }
  return 0;
}

}  // namespace
}  // namespace qpole

int main(int argc, char** argv) { return qpole::Main(argc, argv); }
