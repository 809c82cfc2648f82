// TrainRun and the run directory: what a resume may change, the time limit a
// training run needs, byte-identical checkpoints, the network a run's summary
// evaluates, and loaders that refuse damaged or hostile checkpoints with a
// message instead of reading out of bounds or allocating without bound.
#include "run/run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "nn/mlp.h"
#include "replay/replay_buffer.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

class RunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_run_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A config file for a run of a few seconds at most.
  fs::path Config(const std::string& algo, const std::string& extra = "") {
    const fs::path p = dir_ / (algo + ".toml");
    std::ofstream out(p);
    out << "[run]\nalgo = \"" << algo << "\"\nseed = 3\n"
        << "[eval]\nepisodes = 3\n[output]\nfigures = false\n";
    if (algo == "tabular") {
      out << "[tabular]\nepisodes = 40\nbins = [3, 3, 6, 6]\n";
    } else {
      out << "[dqn]\nepisodes = 8\nlearning_starts = 32\nbatch_size = 16\n"
          << "buffer_size = 500\nhidden = [8]\n";
    }
    out << extra;
    return p;
  }

  // Trains `config` into dir_/name, stopping after `stop_after` episodes
  // (0: to the end).
  RunResult Train(const fs::path& config, const std::string& name,
                  int stop_after = 0, std::vector<std::string> sets = {}) {
    BoundRunConfig bound;
    bound.Load(config, sets);
    RunOptions opt;
    opt.out_dir = dir_ / name;
    opt.progress = false;
    episodes_left_ = stop_after;
    if (stop_after > 0) opt.keep_going = [] { return --episodes_left_ > 0; };
    return TrainRun(bound, opt);
  }
  RunResult Resume(const std::string& name, std::vector<std::string> sets = {}) {
    BoundRunConfig bound;
    LoadRunConfig(dir_ / name, bound, sets);
    RunOptions opt;
    opt.out_dir = dir_ / name;
    opt.progress = false;
    opt.resume = true;
    return TrainRun(bound, opt);
  }
  std::string ResumeError(const std::string& name, std::vector<std::string> sets) {
    return ErrorOf([&] { Resume(name, std::move(sets)); });
  }

  static inline int episodes_left_ = 0;
  fs::path dir_;
};

// --- resume: only budget and output keys may change --------------------------

TEST_F(RunTest, ResumeRefusesEveryLearningChangeNamingKeyAndBothValues) {
  const fs::path cfg = Config("dqn", "replay = \"prioritized\"\n");
  ASSERT_FALSE(Train(cfg, "r", 3).finished);
  const std::vector<std::pair<std::string, std::string>> changes = {
      {"dqn.gamma=0.9", "'dqn.gamma' = 0.9, but the run was trained with 0.95"},
      {"dqn.n_step=3", "'dqn.n_step' = 3, but the run was trained with 1"},
      {"dqn.tau=0.5", "'dqn.tau' = 0.5"},
      {"dqn.per_alpha=0.2", "'dqn.per_alpha' = 0.2"},
      {"dqn.target=\"hard\"", "'dqn.target' = \"hard\""},
      {"dqn.train_freq=2", "'dqn.train_freq' = 2"},
      {"dqn.learning_rate=0.01", "'dqn.learning_rate' = 0.01"},
      {"env.gravity=10.0", "'env.gravity' = 10.0, but the run was trained with 9.8"},
      {"run.seed=4", "'run.seed' = 4, but the run was trained with 3"},
  };
  for (const auto& [set, needle] : changes) {
    const std::string msg = ResumeError("r", {set});
    EXPECT_NE(msg.find(needle), std::string::npos) << set << ": " << msg;
    EXPECT_NE(msg.find("only its budget and output keys"), std::string::npos) << msg;
  }
  // Two changes at once are both named.
  const std::string msg = ResumeError("r", {"dqn.gamma=0.9", "dqn.batch_size=32"});
  EXPECT_NE(msg.find("dqn.gamma"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dqn.batch_size"), std::string::npos) << msg;
  // Nothing was changed by the refusals: the run still resumes and finishes.
  EXPECT_TRUE(Resume("r").finished);
}

TEST_F(RunTest, ResumeRefusesAHandEditedConfigToml) {
  ASSERT_FALSE(Train(Config("tabular"), "r", 10).finished);
  const fs::path toml = dir_ / "r" / "config.toml";
  std::string text = ReadFile(toml);
  const size_t at = text.find("gamma = 0.95");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 12, "gamma = 0.5");
  WriteFileAtomic(toml, text);
  const std::string msg = ResumeError("r", {});
  EXPECT_NE(msg.find("'tabular.gamma' = 0.5, but the run was trained with 0.95"),
            std::string::npos)
      << msg;
}

TEST_F(RunTest, ResumeRefusesADamagedEpisodesCsvNamingFileRowAndColumn) {
  ASSERT_FALSE(Train(Config("tabular"), "r", 10).finished);
  const fs::path csv = dir_ / "r" / "episodes.csv";
  const std::string good = ReadFile(csv);
  // Row 3's return cell, then its total_steps cell, made unreadable. Before
  // the fix std::stod read "12x" as 12 and std::stoll threw
  // std::out_of_range / std::invalid_argument, not qpole::Error.
  std::vector<std::string> lines;
  for (size_t s = 0, e; (e = good.find('\n', s)) != std::string::npos; s = e + 1) {
    lines.push_back(good.substr(s, e - s));
  }
  ASSERT_GE(lines.size(), 4u);
  auto damaged = [&](size_t cell, const std::string& value) {
    std::vector<std::string> l = lines;
    std::vector<std::string> cells;
    for (size_t s = 0;;) {
      const size_t e = l[3].find(',', s);
      cells.push_back(l[3].substr(s, e == std::string::npos ? e : e - s));
      if (e == std::string::npos) break;
      s = e + 1;
    }
    cells[cell] = value;
    l[3].clear();
    for (size_t i = 0; i < cells.size(); ++i) l[3] += (i ? "," : "") + cells[i];
    std::string out;
    for (const std::string& x : l) out += x + "\n";
    return out;
  };
  WriteFileAtomic(csv, damaged(1, "12x"));
  std::string msg = ResumeError("r", {});
  EXPECT_NE(msg.find(csv.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("row 3 (line 4), column 'return': '12x' is not a number"),
            std::string::npos) << msg;
  WriteFileAtomic(csv, damaged(6, "99999999999999999999999"));
  msg = ResumeError("r", {});
  EXPECT_NE(msg.find("row 3 (line 4), column 'total_steps'"), std::string::npos) << msg;
  WriteFileAtomic(csv, damaged(6, ""));
  msg = ResumeError("r", {});
  EXPECT_NE(msg.find("column 'total_steps': '' is not an integer"), std::string::npos) << msg;
  // Restored, the run resumes and finishes.
  WriteFileAtomic(csv, good);
  EXPECT_TRUE(Resume("r").finished);
}

TEST(EpisodeRows, ReadsReturnAndStepsAndRefusesShortRows) {
  const std::string h = "episode,return,length,epsilon,terminated,truncated,total_steps\n";
  const auto rows = ParseEpisodeRows(h + "1,21,21,1,1,0,21\n2,9.5,9,0.9,1,0,30\n3,1,1,1,1,0,31\n",
                                     2, "e.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].ret, 9.5);
  EXPECT_EQ(rows[1].total_steps, 30);
  EXPECT_EQ(rows[1].text, "2,9.5,9,0.9,1,0,30\n");
  const std::string msg =
      ErrorOf([&] { ParseEpisodeRows(h + "1,21,21,1,1,0,21\n2,9.5\n", 5, "e.csv"); });
  EXPECT_FALSE(msg.empty()) << "a short row was accepted";
  EXPECT_NE(msg.find("'e.csv' row 2 (line 3): 2 cells"), std::string::npos) << msg;
}

TEST_F(RunTest, ResumeMayChangeBudgetAndOutputKeys) {
  ASSERT_FALSE(Train(Config("tabular"), "r", 10).finished);
  const RunResult r = Resume("r", {"tabular.episodes=55", "eval.episodes=2",
                                   "output.checkpoint_every=20"});
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.episodes, 55);
  // config.toml says what the run now is; the start config what it was.
  EXPECT_NE(ReadFile(dir_ / "r" / "config.toml").find("episodes = 55"), std::string::npos);
  EXPECT_NE(ReadFile(dir_ / "r" / "config.start.toml").find("episodes = 40"),
            std::string::npos);
  const auto j = nlohmann::json::parse(ReadFile(dir_ / "r" / "summary.json"));
  EXPECT_EQ(j["episodes"], 55);
  EXPECT_EQ(j["eval"]["episodes"], 2);
}

// --- item: a training episode must end ---------------------------------------

TEST_F(RunTest, UncappedEpisodesAreRefusedBeforeAnythingIsWritten) {
  BoundRunConfig bound;
  const std::string msg =
      ErrorOf([&] { bound.Load(Config("tabular"), {"env.max_episode_steps=0"}); });
  EXPECT_FALSE(msg.empty()) << "accepted env.max_episode_steps = 0";
  EXPECT_NE(msg.find("--set env.max_episode_steps=0: key "
                     "'env.max_episode_steps': 0 is out of range; allowed: "
                     "an integer >= 1"),
            std::string::npos)
      << msg;
  // A caller that fills the RunConfig itself is refused by TrainRun.
  BoundRunConfig direct;
  direct.Load(Config("tabular"), {});
  direct.config().env.max_episode_steps = 0;
  RunOptions opt;
  opt.out_dir = dir_ / "never";
  opt.progress = false;
  EXPECT_THROW(TrainRun(direct, opt), Error);
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

// --- item: same config and seed, same checkpoint bytes ------------------------

TEST_F(RunTest, SameConfigAndSeedGiveIdenticalCheckpoints) {
  for (const char* algo : {"tabular", "dqn"}) {
    const fs::path cfg = Config(algo);
    Train(cfg, std::string(algo) + "_a");
    // Another heap and stack history between the two runs.
    std::vector<std::vector<char>> noise;
    for (int i = 0; i < 64; ++i) noise.emplace_back(1000 + 37 * i, static_cast<char>(i));
    Train(cfg, std::string(algo) + "_b");
    EXPECT_EQ(ReadFile(dir_ / (std::string(algo) + "_a") / "checkpoint.bin"),
              ReadFile(dir_ / (std::string(algo) + "_b") / "checkpoint.bin"))
        << algo;
  }
}

// --- item: the summary and eval use the network the run keeps -----------------

TEST_F(RunTest, SummaryEvaluatesTheKeptNetworkAndSaysWhich) {
  const RunResult d = Train(Config("dqn", "eval_every = 40\neval_episodes = 2\n"), "d");
  ASSERT_TRUE(d.finished);
  ASSERT_TRUE(d.eval.has_value());
  EXPECT_EQ(d.eval_network, "best");
  auto j = nlohmann::json::parse(ReadFile(dir_ / "d" / "summary.json"));
  EXPECT_EQ(j["eval"]["network"], "best");
  EXPECT_EQ(j["eval"]["mean"].get<double>(), d.eval->mean);
  EXPECT_EQ(j["eval_final"]["network"], "final");
  EXPECT_FALSE(j.contains("eval_best"));

  BoundRunConfig bound;
  LoadRunConfig(dir_ / "d", bound);
  // The summary's number is what LoadPolicy's kept network scores.
  std::unique_ptr<Policy> kept = LoadPolicy(bound.config(), dir_ / "d" / "checkpoint.bin");
  EXPECT_EQ(kept->which(), "best");
  CartPoleConfig env = bound.config().env;
  env.max_episode_steps = bound.config().eval.max_episode_steps;
  const EvalResult again = EvaluatePolicy(
      [&](const Observation& o) { return kept->Act(o); }, env, 3,
      static_cast<uint64_t>(bound.config().eval.seed));
  EXPECT_EQ(again.mean, d.eval->mean);

  const RunResult t = Train(Config("tabular"), "t");
  EXPECT_EQ(t.eval_network, "final");
  j = nlohmann::json::parse(ReadFile(dir_ / "t" / "summary.json"));
  EXPECT_EQ(j["eval"]["network"], "final");
  EXPECT_FALSE(j.contains("eval_final"));
}

// --- item: the shifted evaluation (eval.shift_*) ------------------------------

// Without eval.shift_episodes a summary has no eval_shift; with it, the run
// writes exactly what it would have written, plus eval_shift: the kept
// network, evaluated from eval.seed on the training env with the shift.
TEST_F(RunTest, ShiftedEvaluationAddsEvalShiftAndChangesNothingElse) {
  const fs::path cfg = Config("dqn", "eval_every = 40\neval_episodes = 2\n");
  ASSERT_TRUE(Train(cfg, "plain").finished);
  auto plain = nlohmann::json::parse(ReadFile(dir_ / "plain" / "summary.json"));
  EXPECT_FALSE(plain.contains("eval_shift"));
  ASSERT_TRUE(Train(cfg, "shift", 0,
                    {"eval.shift_episodes=4", "eval.shift_length=1.0",
                     "eval.shift_force_mag=5"})
                  .finished);
  auto shift = nlohmann::json::parse(ReadFile(dir_ / "shift" / "summary.json"));
  ASSERT_TRUE(shift.contains("eval_shift"));
  const auto s = shift["eval_shift"];
  EXPECT_EQ(s["network"], "best");
  EXPECT_EQ(s["episodes"], 4);
  EXPECT_EQ(s["seed"], shift["eval"]["seed"]);
  EXPECT_EQ(s["length"].get<double>(), 1.0);
  EXPECT_EQ(s["force_mag"].get<double>(), 5.0);
  EXPECT_EQ(s["masspole"].get<double>(), 0.1);  // the training env's
  EXPECT_EQ(s["gravity"].get<double>(), 9.8);
  for (const char* k : {"std", "min", "max"}) EXPECT_TRUE(s[k].is_number()) << k;
  shift.erase("eval_shift");
  EXPECT_EQ(shift, plain);
  for (const char* file : {"episodes.csv", "eval.csv", "checkpoint.bin"}) {
    EXPECT_EQ(ReadFile(dir_ / "shift" / file), ReadFile(dir_ / "plain" / file)) << file;
  }

  // Its mean is what the kept network scores on that env, built here by hand.
  BoundRunConfig bound;
  LoadRunConfig(dir_ / "shift", bound);
  std::unique_ptr<Policy> kept = LoadPolicy(bound.config(), dir_ / "shift" / "checkpoint.bin");
  CartPoleConfig env = bound.config().env;
  env.length = 1.0;
  env.force_mag = 5.0;
  env.max_episode_steps = bound.config().eval.max_episode_steps;
  const EvalResult again = EvaluatePolicy(
      [&](const Observation& o) { return kept->Act(o); }, env, 4,
      static_cast<uint64_t>(bound.config().eval.seed));
  EXPECT_EQ(s["mean"].get<double>(), again.mean);
}

// A "shift" to the training env's own values is the same evaluation as
// eval's, to the bit; a tabular run's is of its (final) Q-table.
TEST_F(RunTest, AShiftToTheTrainingEnvScoresExactlyWhatEvalScores) {
  for (const char* algo : {"dqn", "tabular"}) {
    const std::string extra =
        std::string(algo) == "dqn" ? "eval_every = 40\neval_episodes = 2\n" : "";
    ASSERT_TRUE(Train(Config(algo, extra), algo, 0,
                      {"eval.shift_episodes=3", "eval.shift_length=0.5",
                       "eval.shift_gravity=9.8"})
                    .finished);
    const auto j = nlohmann::json::parse(ReadFile(dir_ / algo / "summary.json"));
    const auto& e = j["eval"];
    const auto& s = j["eval_shift"];
    EXPECT_EQ(s["network"], e["network"]) << algo;
    EXPECT_EQ(s["network"], std::string(algo) == "dqn" ? "best" : "final") << algo;
    for (const char* k : {"episodes", "seed", "mean", "std", "min", "max"}) {
      EXPECT_EQ(s[k], e[k]) << algo << " " << k;
    }
  }
}

// A tabular run's policy is its Q-table, not a network: the words qpole train
// and qpole eval print for it.
TEST_F(RunTest, DescribePolicyNamesTheQTableOrTheNetwork) {
  BoundRunConfig tab, dqn;
  tab.Load(Config("tabular"), {});
  dqn.Load(Config("dqn"), {});
  EXPECT_EQ(DescribePolicy(tab.config(), "final"), "final Q-table");
  EXPECT_EQ(DescribePolicy(dqn.config(), "final"), "final network");
  EXPECT_EQ(DescribePolicy(dqn.config(), "best"), "best network");
}

// --- item: an early stop ends the run at the evaluation that reached it -------

// The summary's env_steps is the stopping evaluation's step and its episodes
// the finished episodes before it, as eval.csv's last row says; the episode
// the stop cut has no row. Stopped before that and resumed, the run writes
// the same bytes.
TEST_F(RunTest, EarlyStopEndsAtTheEvaluationAndResumesExactly) {
  const fs::path cfg = Config("dqn", "total_steps = 5000\neval_every = 100\n"
                                     "eval_episodes = 1\nstop_at_eval_return = 1.0\n");
  const std::vector<std::string> no_episode_budget = {"dqn.episodes=0"};
  const RunResult full = Train(cfg, "full", 0, no_episode_budget);
  ASSERT_TRUE(full.finished);
  EXPECT_EQ(full.total_steps, 100);
  const auto j = nlohmann::json::parse(ReadFile(dir_ / "full" / "summary.json"));
  EXPECT_EQ(j["env_steps"], 100);
  const std::vector<GreedyEvalPoint> evals =
      ParseEvalCsv(ReadFile(dir_ / "full" / "eval.csv"), "eval.csv");
  ASSERT_EQ(evals.size(), 1u);
  EXPECT_EQ(j["episodes"].get<double>(), evals[0].episodes);
  const std::vector<EpisodeRow> rows =
      ParseEpisodeRows(ReadFile(dir_ / "full" / "episodes.csv"), 1000, "episodes.csv");
  ASSERT_EQ(static_cast<int64_t>(rows.size()), j["episodes"].get<int64_t>());
  ASSERT_GT(rows.size(), 2u);
  EXPECT_LT(rows.back().total_steps, 100);  // step 100 is inside an episode

  ASSERT_FALSE(Train(cfg, "cut", 2, no_episode_budget).finished);
  ASSERT_TRUE(Resume("cut").finished);
  for (const char* f : {"summary.json", "eval.csv", "episodes.csv", "checkpoint.bin"}) {
    EXPECT_EQ(ReadFile(dir_ / "cut" / f), ReadFile(dir_ / "full" / f)) << f;
  }
}

TEST(EvalCsv, ParsesAndRefusesMalformedRows) {
  const auto p = ParseEvalCsv("env_steps,episodes,eval_mean,eval_std\n100,7,21.5,3\n200,12,500,0\n");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].episodes, 12);
  EXPECT_EQ(p[1].mean, 500);
  EXPECT_EQ(p[0].std, 3);
  EXPECT_TRUE(ParseEvalCsv("").empty());
  EXPECT_THROW(ParseEvalCsv("env_steps,episodes,eval_mean,eval_std\n100,7,x,3\n"), Error);
  EXPECT_THROW(ParseEvalCsv("env_steps,episodes,eval_mean,eval_std\n100,7\n"), Error);
  EXPECT_THROW(ParseEvalCsv("env_steps,mean\n1,2\n"), Error);
  const std::string msg = ErrorOf([] {
    ParseEvalCsv("env_steps,episodes,eval_mean,eval_std\n100,7,21.5,3\n200,12,5e999,0\n",
                 "run/eval.csv");
  });
  EXPECT_FALSE(msg.empty()) << "an out-of-range cell was accepted";
  EXPECT_NE(msg.find("'run/eval.csv' row 2 (line 3), column 'eval_mean'"), std::string::npos)
      << msg;
}

// --- every numeric key refuses inf and nan -----------------------------------

TEST(RunConfigKeys, EveryNumericKeyRefusesNonFiniteValues) {
  BoundRunConfig bound;
  Schema& s = bound.schema();
  int numeric = 0;
  for (const std::string& key : s.Keys()) {
    const std::string v = s.ValueText(key);
    if (v == "true" || v == "false" || v[0] == '"') continue;
    for (const char* bad : {"inf", "-inf", "nan"}) {
      std::string text = bad;
      if (v[0] == '[') {  // same length, first element replaced
        const size_t comma = v.find(',');
        text = "[" + text + (comma == std::string::npos ? "]" : v.substr(comma));
      }
      EXPECT_THROW(s.SetFromText(key, text), Error) << key << " accepted " << text;
      EXPECT_EQ(s.ValueText(key), v) << key;
    }
    ++numeric;
  }
  EXPECT_GT(numeric, 50);
}

// --- crafted checkpoints: clear errors, bounded allocation --------------------

class CraftedCheckpointTest : public RunTest {
 protected:
  // Writes a tabular checkpoint payload made by `fill` and loads it through
  // LoadPolicy; returns the error.
  std::string LoadTabular(const std::function<void(BinaryWriter&)>& fill) {
    BinaryWriter w;
    fill(w);
    const fs::path p = dir_ / "crafted.bin";
    WriteChecksummedFile(p, "QPOLETAB", 1, w.buffer());
    BoundRunConfig bound;
    return ErrorOf([&] { LoadPolicy(bound.config(), p); });
  }
  std::string LoadDqn(const std::function<void(BinaryWriter&)>& fill) {
    BinaryWriter w;
    fill(w);
    const fs::path p = dir_ / "crafted.bin";
    WriteChecksummedFile(p, "QPOLEDQN", DqnVersion(), w.buffer());
    BoundRunConfig bound;
    bound.config().algo = "dqn";
    return ErrorOf([&] { LoadPolicy(bound.config(), p); });
  }
  static void Shape(BinaryWriter& w, std::vector<int64_t> bins) {
    w.PutVector(bins);
    w.PutVector(std::vector<double>{-1, -1, -1, -1});
    w.PutVector(std::vector<double>{1, 1, 1, 1});
  }
  // A plain (dense, scalar-head) Q-network as QNetwork::Save writes it.
  static void QNetHeader(BinaryWriter& w, int32_t actions) {
    w.PutString("qpole.QNetwork");
    w.Put<uint8_t>(0);      // not noisy
    w.Put<double>(0.5);     // sigma0
    w.Put<int32_t>(actions);
    w.Put<int32_t>(1);      // atoms: scalar head
    w.Put<uint8_t>(0);      // not dueling
    w.Put<int32_t>(1);
    w.Put<double>(0.0);
    w.Put<double>(1.0);
  }
  static void Net(BinaryWriter& w, const std::vector<int32_t>& sizes, size_t params,
                  float value = 0.5f) {
    QNetHeader(w, sizes.back());
    w.PutString("qpole.Mlp");
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(4);
    w.PutVector(sizes);
    w.PutVector(std::vector<float>(params, value));
  }
  // The version of the DQN checkpoints this build writes, read off one.
  uint32_t DqnVersion() {
    if (!fs::exists(dir_ / "version_probe")) {
      Train(Config("dqn"), "version_probe", 1);
    }
    const std::string f = ReadFile(dir_ / "version_probe" / "checkpoint.bin");
    uint32_t v;
    std::memcpy(&v, f.data() + 8, 4);
    return v;
  }
};

TEST_F(CraftedCheckpointTest, TabularShapesCountsAndTruncation) {
  auto needle = [](const std::string& msg, const std::string& n) {
    return msg.find(n) != std::string::npos && msg.find("crafted.bin") != std::string::npos;
  };
  std::string m = LoadTabular([](BinaryWriter& w) { Shape(w, {100000, 100000, 100000, 100000}); });
  EXPECT_TRUE(needle(m, "corrupt")) << m;
  // Built at run time: GCC 12.2 with -march=native on this project's AMD
  // machine (znver3) miscompiles the constant {2, 2, 2, 0} here into
  // {2, 2, 2, 2} (SLP vectorizer; -fno-tree-slp-vectorize avoids it).
  m = LoadTabular([](BinaryWriter& w) {
    std::vector<int64_t> bins(4, 2);
    bins[3] = 0;
    Shape(w, bins);
  });
  EXPECT_TRUE(needle(m, "corrupt")) << m;
  m = LoadTabular([](BinaryWriter& w) {
    w.PutVector(std::vector<int64_t>{2, 2, 2, 2});
    w.PutVector(std::vector<double>{-1, -1, std::nan(""), -1});
    w.PutVector(std::vector<double>{1, 1, 1, 1});
  });
  EXPECT_TRUE(needle(m, "corrupt")) << m;
  m = LoadTabular([](BinaryWriter& w) {
    Shape(w, {2, 2, 2, 2});
    w.Put<uint64_t>(uint64_t{1} << 62);  // a table of 2^62 values
  });
  EXPECT_TRUE(needle(m, "corrupt")) << m;
  m = LoadTabular([](BinaryWriter& w) {
    Shape(w, {2, 2, 2, 2});
    w.PutVector(std::vector<double>(31, 0.0));  // needs 32
  });
  EXPECT_TRUE(needle(m, "table size")) << m;
  m = LoadTabular([](BinaryWriter& w) {
    Shape(w, {2, 2, 2, 2});
    w.PutVector(std::vector<double>(32, 0.0));
    w.Put<int64_t>(1);  // then nothing
  });
  EXPECT_TRUE(needle(m, "truncated")) << m;
  m = LoadTabular([](BinaryWriter& w) {
    Shape(w, {2, 2, 2, 2});
    std::vector<double> q(32, 0.0);
    q[5] = std::numeric_limits<double>::infinity();
    w.PutVector(q);
    w.Put<int64_t>(1);
    w.Put<int64_t>(1);
    w.Put<uint64_t>(1);
    w.Put(Pcg64(1).GetState());
    w.Put(Pcg64(2).GetState());
  });
  EXPECT_TRUE(needle(m, "not finite")) << m;
}

TEST_F(CraftedCheckpointTest, DqnNetworksOfImpossibleSize) {
  // Layer sizes that would need 2^32 parameters, in a file of a few bytes.
  std::string m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    Net(w, {4, 65536, 65536, 2}, 3);
  });
  EXPECT_NE(m.find("corrupt network (layer sizes need"), std::string::npos) << m;
  m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    Net(w, {4, 8, 2}, 57);  // needs 58
  });
  EXPECT_NE(m.find("corrupt network"), std::string::npos) << m;
  m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    Net(w, {4, 8, 2}, 58, std::nanf(""));
  });
  EXPECT_NE(m.find("is not finite"), std::string::npos) << m;
  // Well-formed networks that do not fit CartPole: one output for its two
  // actions, three inputs for its four observations.
  m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    Net(w, {4, 8, 1}, 49);
    w.Put<uint8_t>(0);
  });
  EXPECT_NE(m.find("does not fit CartPole"), std::string::npos) << m;
  m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    Net(w, {3, 8, 2}, 50);
    w.Put<uint8_t>(0);
  });
  EXPECT_NE(m.find("does not fit CartPole"), std::string::npos) << m;
  m = LoadDqn([](BinaryWriter& w) {
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(1);
    QNetHeader(w, 2);
    w.PutString("qpole.Mlp");
    w.Put<uint32_t>(1);
    w.Put<uint32_t>(4);
    w.Put<uint64_t>(uint64_t{1} << 40);  // layer count
  });
  EXPECT_NE(m.find("corrupt"), std::string::npos) << m;
  m = LoadDqn([](BinaryWriter& w) { w.Put<uint32_t>(1); });
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
}

// A network of the wrong shape (e.g. one output for two actions) is refused
// by a loader that states the shape it needs.
TEST(MlpLoad, RefusesAnotherShapeWhenOneIsRequired) {
  Pcg64 rng(1);
  Mlp<float> one_output({4, 8, 1}, InitScheme::kGlorotUniform, rng);
  BinaryWriter w;
  one_output.Save(w);
  BinaryReader any(w.buffer(), "net");
  EXPECT_EQ(Mlp<float>::Load(any).layer_sizes(), (std::vector<int>{4, 8, 1}));
  BinaryReader two(w.buffer(), "net");
  const std::string msg = ErrorOf([&] { Mlp<float>::Load(two, 4, 2); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("net: network has 4 inputs and 1 outputs, "
                     "expected 4 and 2"),
            std::string::npos)
      << msg;
}

// Replay state with an action outside CartPole's two, or a non-finite reward.
TEST(ReplayLoad, RefusesImpossibleTransitions) {
  UniformReplay replay(8, 4);
  Observation o{0.1f, 0.2f, 0.3f, 0.4f};
  for (int i = 0; i < 5; ++i) replay.Add(o, i % 2, 1.0f, o, false, 0.99f);
  BinaryWriter w;
  replay.Save(w);
  const std::string good = w.buffer();
  // Layout: tag string, version, capacity, obs_dim, size, pos, obs, next_obs,
  // actions...
  const size_t actions = 8 + std::string("qpole.UniformReplay").size() + 4 + 8 + 4 +
                         8 + 8 + 2 * 5 * 4 * sizeof(float);
  std::string bad = good;
  const int32_t five = 5;
  std::memcpy(bad.data() + actions + 4, &five, 4);
  UniformReplay target(8, 4);
  BinaryReader r(bad, "replay");
  const std::string msg = ErrorOf([&] { target.Load(r); });
  EXPECT_FALSE(msg.empty()) << "accepted action 5";
  EXPECT_NE(msg.find("corrupt replay buffer (transition 1)"), std::string::npos) << msg;
  BinaryReader ok(good, "replay");
  target.Load(ok);
  EXPECT_EQ(target.size(), 5u);
}

}  // namespace
}  // namespace qpole
