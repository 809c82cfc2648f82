#include "run/run.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <sstream>

#include "core/error.h"
#include "core/format.h"
#include "core/io.h"
#include "run/progress.h"
#include "nn/kernel.h"
#include "plot/figure.h"
#include "stats/stats.h"
#include "tabular/q_learning.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

constexpr char kCheckpoint[] = "checkpoint.bin";
constexpr char kEpisodes[] = "episodes.csv";
constexpr char kSummary[] = "summary.json";
constexpr char kStartConfig[] = "config.start.toml";

std::string CsvHeader(const Trainer& t) {
  std::string h = "episode,return,length,epsilon,terminated,truncated,total_steps";
  for (const auto& c : t.ExtraColumns()) h += "," + c;
  return h + "\n";
}

std::string CsvRow(const EpisodeStats& s) {
  std::string r = std::to_string(s.episode) + "," + FormatNumber(s.ret) + "," +
                  std::to_string(s.length) + "," + FormatNumber(s.epsilon) + "," +
                  (s.terminated ? "1" : "0") + "," + (s.truncated ? "1" : "0") +
                  "," + std::to_string(s.total_steps);
  for (double v : s.extra) r += "," + FormatNumber(v);
  return r + "\n";
}

std::vector<std::string> SplitRow(const std::string& row) {
  std::vector<std::string> f;
  size_t s = 0;
  while (true) {
    const size_t e = row.find(',', s);
    f.push_back(row.substr(s, e == std::string::npos ? std::string::npos : e - s));
    if (e == std::string::npos) return f;
    s = e + 1;
  }
}

// Cell `cell` of data row `row` (1-based; line row + 1) as a T, whole cell
// (std::from_chars). Throws Error naming `file`, the row and `column`.
template <typename T>
T ParseCell(const std::string& cell, const std::string& file, size_t row,
            const char* column) {
  T v{};
  auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) {
    throw Error("'" + file + "' row " + std::to_string(row) + " (line " +
                std::to_string(row + 1) + "), column '" + column + "': '" + cell +
                "' is not " + (std::is_integral_v<T> ? "an integer" : "a number"));
  }
  return v;
}

nlohmann::json Crossing(const std::vector<double>& returns,
                        const std::vector<int64_t>& steps, double threshold,
                        size_t window) {
  ThresholdCrossing c = FirstCrossing(returns, threshold, window);
  nlohmann::json j;
  j["reached"] = c.reached;
  j["episode"] = c.reached ? nlohmann::json(c.episode) : nlohmann::json(nullptr);
  j["env_steps"] =
      c.reached ? nlohmann::json(steps[c.episode]) : nlohmann::json(nullptr);
  return j;
}

bool IsEmptyDir(const fs::path& p) {
  std::error_code ec;
  return !fs::exists(p, ec) || (fs::is_directory(p, ec) && fs::is_empty(p, ec));
}

}  // namespace

namespace {
// The algorithms, one row each: run.algo's name, its config section, what
// its greedy policy acts from (as messages name it), and how to make a
// trainer, resume one from a checkpoint and load its policy.
struct Algorithm {
  const char* name;
  const char* section;
  const char* model;
  std::unique_ptr<Trainer> (*make)(const RunConfig&);
  std::unique_ptr<Trainer> (*resume)(const RunConfig&, const fs::path&);
  std::unique_ptr<Policy> (*load_policy)(const fs::path&, PolicyChoice);
};

const Algorithm kAlgorithms[] = {
    {"tabular", "tabular", "Q-table",
     [](const RunConfig& c) -> std::unique_ptr<Trainer> {
       return std::make_unique<TabularTrainer>(c.tabular, c.env,
                                               static_cast<uint64_t>(c.seed));
     },
     [](const RunConfig& c, const fs::path& ckpt) -> std::unique_ptr<Trainer> {
       return TabularTrainer::Resume(c.tabular, c.env, static_cast<uint64_t>(c.seed), ckpt);
     },
     // A Q-table has no best-evaluated copy: kept and final are the same.
     [](const fs::path& ckpt, PolicyChoice) { return LoadTabularGreedyPolicy(ckpt); }},
    // The whole DQN family (DQN, Double DQN, Rainbow's components) is one
    // algorithm whose variants are dqn.* keys.
    {"dqn", "dqn", "network",
     [](const RunConfig& c) -> std::unique_ptr<Trainer> {
       return std::make_unique<DqnTrainer>(c.dqn, c.env, static_cast<uint64_t>(c.seed));
     },
     [](const RunConfig& c, const fs::path& ckpt) -> std::unique_ptr<Trainer> {
       return DqnTrainer::Resume(c.dqn, c.env, static_cast<uint64_t>(c.seed), ckpt);
     },
     [](const fs::path& ckpt, PolicyChoice choice) { return LoadDqnPolicy(ckpt, choice); }},
};

const Algorithm& FindAlgorithm(const std::string& name) {
  for (const Algorithm& a : kAlgorithms) {
    if (name == a.name) return a;
  }
  throw Error("config key 'run.algo' = \"" + name + "\" is not implemented");
}
}  // namespace

std::unique_ptr<Trainer> MakeTrainer(const RunConfig& c) {
  return FindAlgorithm(c.algo).make(c);
}

std::unique_ptr<Trainer> ResumeTrainer(const RunConfig& c, const fs::path& ckpt) {
  return FindAlgorithm(c.algo).resume(c, ckpt);
}

std::unique_ptr<Policy> LoadPolicy(const RunConfig& c, const fs::path& ckpt,
                                   PolicyChoice choice) {
  return FindAlgorithm(c.algo).load_policy(ckpt, choice);
}

std::string DescribePolicy(const RunConfig& c, const std::string& which) {
  return which + " " + FindAlgorithm(c.algo).model;
}

void LoadRunConfig(const fs::path& run_dir, BoundRunConfig& bound,
                   const std::vector<std::string>& overrides) {
  fs::path file = run_dir / "config.toml";
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw Error("'" + run_dir.string() + "' is not a qpole run directory (no config.toml)");
  }
  bound.Load(file, overrides);
}

std::vector<GreedyEvalPoint> ParseEvalCsv(const std::string& csv, const std::string& file) {
  std::stringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return {};
  const std::vector<std::string> header = SplitRow(line);
  auto column = [&](const char* name) {
    auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      throw Error("'" + file + "': no '" + name + "' column in '" + line + "'");
    }
    return static_cast<size_t>(it - header.begin());
  };
  const size_t ep = column("episodes"), mean = column("eval_mean"),
               sd = column("eval_std");
  std::vector<GreedyEvalPoint> points;
  size_t row = 0;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> f = SplitRow(line);
    if (f.size() != header.size()) {
      throw Error("'" + file + "' row " + std::to_string(row) + " (line " +
                  std::to_string(row + 1) + "): " + std::to_string(f.size()) +
                  " cells, the header has " + std::to_string(header.size()));
    }
    GreedyEvalPoint p;
    p.episodes = ParseCell<double>(f[ep], file, row, "episodes");
    p.mean = ParseCell<double>(f[mean], file, row, "eval_mean");
    p.std = ParseCell<double>(f[sd], file, row, "eval_std");
    if (!std::isfinite(p.episodes) || !std::isfinite(p.mean) || !std::isfinite(p.std)) {
      throw Error("'" + file + "' row " + std::to_string(row) + " (line " +
                  std::to_string(row + 1) + "): a value is not finite");
    }
    points.push_back(p);
  }
  return points;
}

std::vector<EpisodeRow> ParseEpisodeRows(const std::string& csv, size_t count,
                                         const std::string& file) {
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<EpisodeRow> rows;
  while (rows.size() < count && std::getline(in, line)) {
    const size_t row = rows.size() + 1;
    const std::vector<std::string> f = SplitRow(line);
    if (f.size() < 7) {
      throw Error("'" + file + "' row " + std::to_string(row) + " (line " +
                  std::to_string(row + 1) + "): " + std::to_string(f.size()) +
                  " cells, need at least 7 (episode,...,total_steps): '" + line + "'");
    }
    EpisodeRow r;
    r.text = line + "\n";
    r.ret = ParseCell<double>(f[1], file, row, "return");
    r.total_steps = ParseCell<int64_t>(f[6], file, row, "total_steps");
    rows.push_back(std::move(r));
  }
  return rows;
}

void WriteLearningCurve(const std::vector<double>& returns, int64_t window,
                        const std::string& title, const fs::path& dir,
                        const std::vector<GreedyEvalPoint>& evals) {
  Figure f;
  f.title = title;
  f.x_label = "episode";
  f.y_label = "return over the last " + std::to_string(window) + " episodes";
  f.legend = LegendPosition::kTopLeft;
  std::vector<double> x(returns.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
  auto add = [&](std::string name, std::vector<double> y) {
    Series s;
    s.name = std::move(name);
    s.x = x;
    s.y = std::move(y);
    f.series.push_back(std::move(s));
  };
  add("average", RollingMean(returns, window));
  add("max", RollingMax(returns, window));
  add("min", RollingMin(returns, window));
  if (!evals.empty()) {
    // Training returns are epsilon-greedy; these are what the greedy policy
    // scored, the numbers the run's kept network was chosen by.
    Series e;
    e.name = "greedy evaluation (mean, +-1 std)";
    for (const GreedyEvalPoint& p : evals) {
      e.x.push_back(p.episodes);
      e.y.push_back(p.mean);
      e.lower.push_back(p.mean - p.std);
      e.upper.push_back(p.mean + p.std);
    }
    e.style = SeriesStyle::kLinesPoints;
    e.interval = IntervalStyle::kErrorBars;
    f.series.push_back(std::move(e));
  }
  WriteFigure(f, dir, "learning_curve");
}

namespace {

// What a run has logged: its episodes.csv rows and each episode's return and
// total env steps.
struct EpisodeLog {
  std::vector<std::string> rows;
  std::vector<double> returns;
  std::vector<int64_t> steps;
};

// The trainer of the unfinished run in `dir`, continued (RunOptions::resume),
// with the episodes it has logged in `log`. Throws Error for a finished run,
// one of another config (CheckResumable), or an episodes.csv that has fewer
// rows than its checkpoint. Rewrites config.toml where the resolved config
// changed.
std::unique_ptr<Trainer> ResumeRun(const BoundRunConfig& bound, const fs::path& dir,
                                   EpisodeLog& log) {
  std::error_code ec;
  if (fs::exists(dir / kSummary, ec)) {
    throw Error("run '" + dir.string() + "' is already finished (summary.json exists)");
  }
  // Compare with the config the run started with (runs made before
  // config.start.toml existed: with their config.toml).
  BoundRunConfig trained;
  trained.Load(fs::exists(dir / kStartConfig, ec) ? dir / kStartConfig
                                                   : dir / "config.toml",
               {});
  CheckResumable(trained, bound, dir.string());
  const std::string resolved = bound.ResolvedToml();
  if (ReadFile(dir / "config.toml") != resolved) {
    WriteFileAtomic(dir / "config.toml", resolved);
  }
  const RunConfig& c = bound.config();
  std::unique_ptr<Trainer> trainer = fs::exists(dir / kCheckpoint, ec)
                                         ? ResumeTrainer(c, dir / kCheckpoint)
                                         : MakeTrainer(c);
  if (trainer->episodes_done() > 0) {
    for (EpisodeRow& r : ParseEpisodeRows(ReadFile(dir / kEpisodes),
                                          static_cast<size_t>(trainer->episodes_done()),
                                          (dir / kEpisodes).string())) {
      log.rows.push_back(std::move(r.text));
      log.returns.push_back(r.ret);
      log.steps.push_back(r.total_steps);
    }
    if (static_cast<int64_t>(log.rows.size()) != trainer->episodes_done()) {
      throw Error("run '" + dir.string() + "': episodes.csv has fewer rows than the checkpoint");
    }
  }
  return trainer;
}

// The trainer of a new run in `dir`, which must be empty or absent; writes
// the run's config.start.toml and config.toml.
std::unique_ptr<Trainer> StartRun(const BoundRunConfig& bound, const fs::path& dir) {
  if (!IsEmptyDir(dir)) {
    throw Error("output directory '" + dir.string() +
                "' already exists and is not empty; choose another --out, or "
                "continue it with --resume");
  }
  EnsureWritableDirectory(dir);
  WriteFileAtomic(dir / kStartConfig, bound.ResolvedToml());
  WriteFileAtomic(dir / "config.toml", bound.ResolvedToml());
  return MakeTrainer(bound.config());
}

// The progress display's text after episode `s`.
std::string ProgressText(const EpisodeStats& s, const std::vector<double>& returns,
                         double elapsed, int64_t start_steps) {
  const size_t n = std::min<size_t>(returns.size(), 100);
  double avg = 0;
  for (size_t i = returns.size() - n; i < returns.size(); ++i) avg += returns[i];
  avg /= static_cast<double>(n);
  char text[160];
  std::snprintf(text, sizeof text, "episode %lld  eps %.3f  avg100 %.1f  %.2fM steps/s",
                static_cast<long long>(s.episode + 1), s.epsilon, avg,
                elapsed > 0 ? (s.total_steps - start_steps) / elapsed / 1e6 : 0.0);
  return text;
}

// Whether output.checkpoint_every (episodes) or checkpoint_every_steps
// falls due with episode `s`, the one `trainer` has just run.
bool CheckpointDue(const RunConfig& c, const Trainer& trainer, const EpisodeStats& s) {
  const bool by_episodes = c.output.checkpoint_every > 0 &&
                           trainer.episodes_done() % c.output.checkpoint_every == 0;
  const bool by_steps =
      c.output.checkpoint_every_steps > 0 &&
      trainer.total_steps() / c.output.checkpoint_every_steps !=
          (trainer.total_steps() - s.length) / c.output.checkpoint_every_steps;
  return by_episodes || by_steps;
}

// A finished run's summary.json (run.h), its greedy evaluations included:
// sets result.eval and result.eval_network.
nlohmann::ordered_json RunSummary(const RunConfig& c, Trainer& trainer, const EpisodeLog& log,
                                  RunResult& result) {
  const std::vector<double>& returns = log.returns;
  nlohmann::ordered_json j;
  j["algo"] = c.algo;
  j["seed"] = c.seed;
  j["episodes"] = result.episodes;
  j["env_steps"] = result.total_steps;
  const size_t window = static_cast<size_t>(c.output.window);
  const size_t n = std::min(returns.size(), window);
  std::vector<double> last(returns.end() - n, returns.end());
  std::vector<double> rolling = RollingMean(returns, window);
  j["final_avg_return"] = Mean(last);
  j["best_avg_return"] = returns.size() >= window
      ? *std::max_element(rolling.begin() + (window - 1), rolling.end())
      : Mean(returns);
  j["window"] = window;
  j["auc"] = AreaUnderCurve(returns);
  j["avg_195"] = Crossing(returns, log.steps, 195.0, window);
  j["avg_475"] = Crossing(returns, log.steps, 475.0, window);
  auto evaluate = [&](bool kept, const CartPoleConfig& env, int64_t episodes) {
    return EvaluatePolicy(
        [&](const Observation& o) {
          return kept ? trainer.BestGreedyAction(o) : trainer.GreedyAction(o);
        },
        env, episodes, static_cast<uint64_t>(c.eval.seed));
  };
  auto to_json = [&](const EvalResult& e, const char* network) {
    return nlohmann::ordered_json{{"network", network}, {"episodes", e.episodes},
                                  {"seed", c.eval.seed}, {"mean", e.mean},
                                  {"std", e.std},       {"min", e.min},
                                  {"max", e.max}};
  };
  // The run's result is the network it keeps (PolicyChoice::kKept): the
  // best-evaluated one where it kept one, else the final one.
  const bool best = trainer.HasBestPolicy();
  const char* kept = best ? "best" : "final";
  if (c.eval.episodes > 0) {
    result.eval = evaluate(best, EvalEnv(c), c.eval.episodes);
    result.eval_network = kept;
    j["eval"] = to_json(*result.eval, kept);
    if (best) j["eval_final"] = to_json(evaluate(false, EvalEnv(c), c.eval.episodes), "final");
  }
  if (c.eval.shift_episodes > 0) {
    // The same network and seeds on an env training never saw.
    const CartPoleConfig shifted = ShiftedEvalEnv(c);
    nlohmann::ordered_json s = to_json(evaluate(best, shifted, c.eval.shift_episodes), kept);
    s["length"] = shifted.length;
    s["masspole"] = shifted.masspole;
    s["force_mag"] = shifted.force_mag;
    s["gravity"] = shifted.gravity;
    j["eval_shift"] = std::move(s);
  }
  for (const auto& [name, value] : trainer.SummaryMetrics()) j[name] = value;
  return j;
}

}  // namespace

RunResult TrainRun(const BoundRunConfig& bound, const RunOptions& opt) {
  const RunConfig& c = bound.config();
  const fs::path& dir = opt.out_dir;
  // Validates QPOLE_KERNEL before anything is written (nn/kernel.h).
  const bool uses_nn = c.algo == "dqn";
  const NnKernel kernel = uses_nn ? ActiveNnKernel() : NnKernel::kGeneric;

  // Training needs every episode to end (see run.h); the schema's range says
  // so for configs, this for callers that fill a RunConfig themselves.
  if (c.env.max_episode_steps < 1) {
    throw Error("config key 'env.max_episode_steps' = " +
                std::to_string(c.env.max_episode_steps) +
                " is out of range: must be >= 1 (training needs a time limit)");
  }
  EpisodeLog log;
  std::unique_ptr<Trainer> trainer = opt.resume ? ResumeRun(bound, dir, log) : StartRun(bound, dir);

  const std::string header = CsvHeader(*trainer);
  auto write_logs = [&] {
    std::string csv = header;
    for (const auto& r : log.rows) csv += r;
    WriteFileAtomic(dir / kEpisodes, csv);
    for (const auto& [name, contents] : trainer->LogFiles()) {
      WriteFileAtomic(dir / name, contents);
    }
  };
  auto checkpoint = [&] {
    write_logs();  // first: they may hold more rows than the checkpoint
    trainer->SaveCheckpoint(dir / kCheckpoint);
  };

  Progress progress(opt.progress);
  std::string description = trainer->Describe();
  if (uses_nn) {
    description += (description.empty() ? "" : "\n") + std::string("nn kernel: ") +
                   std::string(NnKernelName(kernel)) + " (QPOLE_KERNEL=avx512|avx2|generic forces one; all give the same bits)";
  }
  if (opt.progress && !description.empty()) std::fprintf(stderr, "%s\n", description.c_str());
  const int64_t start_steps = trainer->total_steps();
  RunResult result;
  result.dir = dir;
  bool stopped = false;
  while (!trainer->Finished()) {
    EpisodeStats s;
    try {
      s = trainer->RunEpisode();
    } catch (const NumericalError&) {
      // Keep the last good checkpoint; save what was logged so far.
      write_logs();
      throw;
    }
    // An early stop inside an episode ends training without a finished
    // episode: no row (its steps count in the summary's env_steps).
    if (s.unfinished) break;
    log.rows.push_back(CsvRow(s));
    log.returns.push_back(s.ret);
    log.steps.push_back(s.total_steps);
    if (opt.progress) {
      progress.Update(trainer->Progress(),
                      ProgressText(s, log.returns, progress.ElapsedSeconds(), start_steps));
    }
    if (CheckpointDue(c, *trainer, s) && !trainer->Finished()) checkpoint();
    if (opt.keep_going && !opt.keep_going()) {
      stopped = true;
      break;
    }
  }
  if (stopped || opt.final_checkpoint) {
    checkpoint();
  } else {
    write_logs();
  }
  result.episodes = trainer->episodes_done();
  result.total_steps = trainer->total_steps();
  result.wall_seconds = progress.ElapsedSeconds();
  if (stopped) {
    progress.Stop("stopped; checkpoint written to " + (dir / kCheckpoint).string() +
                    " (continue with " + opt.resume_hint + ")");
    return result;
  }
  progress.Finish("trained " + std::to_string(result.episodes) + " episodes, " +
                  std::to_string(result.total_steps) + " steps");

  const nlohmann::ordered_json summary = RunSummary(c, *trainer, log, result);
  if (c.output.figures) {
    std::vector<GreedyEvalPoint> evals;
    for (const auto& [name, contents] : trainer->LogFiles()) {
      if (name == "eval.csv") evals = ParseEvalCsv(contents, (dir / name).string());
    }
    WriteLearningCurve(log.returns, c.output.window,
                       c.algo + " seed " + std::to_string(c.seed) + ": return over " +
                           std::to_string(static_cast<size_t>(c.output.window)) + " episodes",
                       dir, evals);
  }
  nlohmann::ordered_json timing;
  timing["wall_seconds"] = result.wall_seconds;
  timing["env_steps_per_second"] =
      result.wall_seconds > 0 ? (result.total_steps - start_steps) / result.wall_seconds : 0;
  WriteFileAtomic(dir / "timing.json", timing.dump(2) + "\n");
  WriteFileAtomic(dir / kSummary, summary.dump(2) + "\n");
  result.finished = true;
  return result;
}

}  // namespace qpole
