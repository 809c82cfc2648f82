#include "studies/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/random.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

// A fresh directory per test, removed at the end.
class StudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_study_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    base_ = fs::path(QPOLE_SOURCE_DIR) / "configs/seed/tabular.toml";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // A study text with `body` after a [study] table naming the seed config.
  std::string Header(const std::string& extra = "seeds = 3\n") {
    return "[study]\nname = \"t\"\nbase = \"" + base_.string() + "\"\nseed = 11\n" + extra;
  }
  // "FILE:LINE" of line `line` of the file LoadError writes.
  std::string At(int line) const { return (dir_ / "bad.toml").string() + ":" + std::to_string(line); }
  std::string LoadError(const std::string& text, const StudyOptions& opt = {}) {
    const std::string msg = ErrorOf([&] { Study::Load(Write("bad.toml", text), opt); });
    return msg.empty() ? "(no error)" : msg;
  }

  fs::path dir_, base_;
};

TEST(ExpandGridTest, FirstAxisSlowest) {
  std::vector<std::vector<size_t>> want = {{0, 0}, {0, 1}, {0, 2},
                                           {1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(ExpandGrid({2, 3}), want);
}

TEST(ExpandGridTest, ThreeAxesAndDegenerateCases) {
  auto g = ExpandGrid({2, 1, 2});
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[1], (std::vector<size_t>{0, 0, 1}));
  EXPECT_EQ(g[2], (std::vector<size_t>{1, 0, 0}));
  EXPECT_EQ(ExpandGrid({}), (std::vector<std::vector<size_t>>{{}}));
  EXPECT_EQ(ExpandGrid({3}).size(), 3u);
}

TEST(DeriveRunSeedTest, IsDeriveSeedOfPointAndSeedIndexWithTopBitCleared) {
  for (uint64_t study : {0ull, 11ull, 123456789ull}) {
    for (size_t p = 0; p < 3; ++p) {
      for (size_t s = 0; s < 3; ++s) {
        const std::array<uint64_t, 2> path = {p, s};
        EXPECT_EQ(static_cast<uint64_t>(DeriveRunSeed(study, p, s)),
                  DeriveSeed(study, path) & 0x7fffffffffffffffULL);
        EXPECT_GE(DeriveRunSeed(study, p, s), 0);
      }
    }
  }
  // Distinct across points, seeds and study seeds.
  EXPECT_NE(DeriveRunSeed(11, 0, 1), DeriveRunSeed(11, 1, 0));
  EXPECT_NE(DeriveRunSeed(11, 0, 0), DeriveRunSeed(12, 0, 0));
}

TEST_F(StudyTest, AxesInFileOrderAndProductOfPoints) {
  // gamma before alpha in the file: toml++ would iterate alpha first.
  Study s = Study::Load(Write("s.toml", Header() +
                                            "[axes]\n"
                                            "\"tabular.gamma\" = [0.9, 0.99]\n"
                                            "tabular.alpha = [0.1, 0.5, 1.0]\n"));
  ASSERT_EQ(s.axes().size(), 2u);
  EXPECT_EQ(s.axes()[0].key, "tabular.gamma");
  EXPECT_EQ(s.axes()[1].key, "tabular.alpha");
  ASSERT_EQ(s.points().size(), 6u);
  EXPECT_EQ(s.points()[0].id, "p00");
  EXPECT_EQ(s.points()[4].label, "tabular.gamma=0.99, tabular.alpha=0.5");
  EXPECT_EQ(s.points()[4].value_index, (std::vector<size_t>{1, 1}));
  EXPECT_NE(s.PointConfig(4).find("gamma = 0.99\n"), std::string::npos);
  EXPECT_NE(s.PointConfig(4).find("alpha = 0.5\n"), std::string::npos);

  // Runs are seed-major, seeded by DeriveRunSeed.
  ASSERT_EQ(s.runs().size(), 18u);
  const StudyRun& r = s.runs()[7];  // seed 1, point 1
  EXPECT_EQ(r.point, 1u);
  EXPECT_EQ(r.seed_index, 1u);
  EXPECT_EQ(r.id, "p01-s001");
  EXPECT_EQ(r.seed, DeriveRunSeed(11, 1, 1));

  BoundRunConfig bound;
  s.BuildRunConfig(7, bound);
  EXPECT_DOUBLE_EQ(bound.config().tabular.gamma, 0.9);
  EXPECT_DOUBLE_EQ(bound.config().tabular.alpha, 0.5);
  EXPECT_EQ(bound.config().seed, r.seed);
  EXPECT_FALSE(bound.config().output.figures);  // sweeps' default
}

TEST_F(StudyTest, VariantsAreNamedPointsInFileOrderBeforeTheAxes) {
  // "slow" before "fast" in the file: toml++ would iterate "fast" first.
  Study s = Study::Load(Write("s.toml", Header() +
                                            "[variants]\n"
                                            "slow = { \"tabular.alpha\" = 0.01 }\n"
                                            "fast = { tabular.alpha = 0.9, tabular.gamma = 0.5 }\n"
                                            "plain = {}\n"
                                            "[axes]\n"
                                            "tabular.epsilon_min = [0.1, 0.2]\n"));
  ASSERT_EQ(s.axes().size(), 2u);
  EXPECT_EQ(s.axes()[0].key, kVariantAxis);
  EXPECT_TRUE(s.axes()[0].is_variant());
  EXPECT_FALSE(s.axes()[1].is_variant());
  EXPECT_EQ(s.axes()[0].values, (std::vector<std::string>{"\"slow\"", "\"fast\"", "\"plain\""}));
  ASSERT_EQ(s.points().size(), 6u);
  EXPECT_EQ(s.points()[3].label, "fast, tabular.epsilon_min=0.2");
  EXPECT_EQ(s.points()[4].label, "plain, tabular.epsilon_min=0.1");
  BoundRunConfig fast, plain, slow;
  s.BuildRunConfig(3, fast);
  EXPECT_DOUBLE_EQ(fast.config().tabular.alpha, 0.9);
  EXPECT_DOUBLE_EQ(fast.config().tabular.gamma, 0.5);
  EXPECT_DOUBLE_EQ(fast.config().tabular.epsilon_min, 0.2);
  s.BuildRunConfig(4, plain);  // the base's values
  EXPECT_DOUBLE_EQ(plain.config().tabular.alpha, 0.1);
  EXPECT_DOUBLE_EQ(plain.config().tabular.gamma, 0.95);
  s.BuildRunConfig(0, slow);
  EXPECT_DOUBLE_EQ(slow.config().tabular.alpha, 0.01);

  EXPECT_NE(LoadError(Header() + "[variants]\nx = 3\n")
                .find(At(7) + ": key 'variants.x': integer 3 is not a table of config keys"),
            std::string::npos);
  EXPECT_NE(LoadError(Header() + "[variants]\n\"a b\" = {}\n").find("plain name"),
            std::string::npos);
  const std::string typo = LoadError(Header() + "[variants]\nx = { tabular.alpah = 0.5 }\n");
  EXPECT_NE(typo.find(At(7) + ": key 'variants.x.tabular.alpah': unknown key (did you mean "
                      "'tabular.alpha'?)"),
            std::string::npos)
      << typo;
  EXPECT_NE(LoadError(Header() + "[variants]\nx = { tabular.alpha = 5.0 }\n").find("point p00"),
            std::string::npos);
}

// A variant's `config` starts its points from another run config (a
// peer's, another preset) in place of the study's base, relative to the
// study file; [set] and the variant's keys still apply on top of it.
TEST_F(StudyTest, AVariantMayStartFromItsOwnConfig) {
  const std::string other =
      ReadFile(base_).replace(ReadFile(base_).find("\nalpha = 0.1\n"), 13, "\nalpha = 0.7\n");
  Write("other.toml", other);
  Study s = Study::Load(Write("s.toml", Header() +
                                            "[set]\ntabular.gamma = 0.9\n"
                                            "[variants]\n"
                                            "own = {}\n"
                                            "peer = { config = \"other.toml\" }\n"
                                            "peer_fast = { config = \"other.toml\", tabular.epsilon_min = 0.2 }\n"));
  ASSERT_EQ(s.points().size(), 3u);
  BoundRunConfig own, peer, fast;
  s.BuildRunConfig(0, own);
  s.BuildRunConfig(1, peer);
  s.BuildRunConfig(2, fast);
  EXPECT_DOUBLE_EQ(own.config().tabular.alpha, 0.1);
  EXPECT_DOUBLE_EQ(peer.config().tabular.alpha, 0.7);
  EXPECT_DOUBLE_EQ(peer.config().tabular.gamma, 0.9);  // [set] on top
  EXPECT_DOUBLE_EQ(fast.config().tabular.alpha, 0.7);
  EXPECT_DOUBLE_EQ(fast.config().tabular.epsilon_min, 0.2);
  EXPECT_NE(s.PointConfig(1).find("alpha = 0.7\n"), std::string::npos);

  const std::string missing = LoadError(Header() + "[variants]\nx = { config = \"none.toml\" }\n");
  EXPECT_NE(missing.find(At(7) + ": key 'variants.x.config': \"none.toml\""), std::string::npos)
      << missing;
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  EXPECT_NE(LoadError(Header() + "[variants]\nx = { config = 3 }\n").find("variants.x.config"),
            std::string::npos);
}

TEST_F(StudyTest, SetQuickListValuesAndStrings) {
  const std::string text = Header("seeds = 4\nquick_seeds = 1\n") +
                           "[set]\n"
                           "tabular.episodes = 500\n"
                           "output.figures = true\n"
                           "[quick]\n"
                           "tabular.episodes = 50\n"
                           "[axes]\n"
                           "tabular.bins = [[6, 6, 12, 12], [20, 50, 20, 50]]\n"
                           "env.integrator = [\"euler\", \"semi-implicit euler\"]\n";
  Study full = Study::Load(Write("s.toml", text));
  EXPECT_EQ(full.seeds(), 4u);
  EXPECT_EQ(full.points()[1].values[1], "\"semi-implicit euler\"");
  BoundRunConfig a;
  full.BuildRunConfig(3, a);  // point 3: bins [20,50,20,50], semi-implicit
  EXPECT_EQ(a.config().tabular.episodes, 500);
  EXPECT_TRUE(a.config().output.figures);
  EXPECT_EQ(a.config().tabular.bins, (std::vector<int64_t>{20, 50, 20, 50}));
  EXPECT_EQ(a.config().env_integrator, "semi-implicit euler");

  StudyOptions quick;
  quick.quick = true;
  Study q = Study::Load(Write("s.toml", text), quick);
  EXPECT_TRUE(q.quick());
  EXPECT_EQ(q.seeds(), 1u);
  BoundRunConfig b;
  q.BuildRunConfig(0, b);
  EXPECT_EQ(b.config().tabular.episodes, 50);
  EXPECT_NE(q.PointConfig(0), full.PointConfig(0));
}

TEST_F(StudyTest, SeedCountDoesNotChangeExistingRuns) {
  StudyOptions two, five;
  two.seeds = 2;
  five.seeds = 5;
  const std::string text = Header() + "[axes]\ntabular.alpha = [0.1, 0.5]\n";
  Study a = Study::Load(Write("s.toml", text), two);
  Study b = Study::Load(Write("s.toml", text), five);
  ASSERT_EQ(a.runs().size(), 4u);
  ASSERT_EQ(b.runs().size(), 10u);
  for (size_t i = 0; i < a.runs().size(); ++i) {
    EXPECT_EQ(a.runs()[i].id, b.runs()[i].id);
    EXPECT_EQ(a.runs()[i].seed, b.runs()[i].seed);
  }
}

// A look of --decide: the loaded study with more seeds is the study loaded
// with them, run for run, without reading the file again.
TEST_F(StudyTest, WithSeedsIsTheStudyLoadedWithThatManySeeds) {
  StudyOptions five;
  five.seeds = 5;
  const fs::path file = Write("s.toml", Header() + "[axes]\ntabular.alpha = [0.1, 0.5]\n");
  const Study a = Study::Load(file);
  const Study b = Study::Load(file, five);
  fs::remove(file);
  const Study c = a.WithSeeds(5);
  EXPECT_EQ(c.seeds(), 5u);
  ASSERT_EQ(c.runs().size(), b.runs().size());
  for (size_t i = 0; i < b.runs().size(); ++i) {
    EXPECT_EQ(c.runs()[i].id, b.runs()[i].id);
    EXPECT_EQ(c.runs()[i].seed, b.runs()[i].seed);
    EXPECT_EQ(c.runs()[i].point, b.runs()[i].point);
  }
  EXPECT_EQ(a.WithSeeds(a.seeds()).runs().size(), a.runs().size());
}

TEST_F(StudyTest, SeedListIsUsedVerbatimAtEveryPoint) {
  Study s = Study::Load(Write("s.toml", Header("seed_list = [0, 42, 7]\n") +
                                            "[axes]\ntabular.alpha = [0.1, 0.5]\n"));
  ASSERT_EQ(s.runs().size(), 6u);
  EXPECT_EQ(s.runs()[0].seed, 0);
  EXPECT_EQ(s.runs()[1].seed, 0);
  EXPECT_EQ(s.runs()[2].seed, 42);
  EXPECT_EQ(s.runs()[5].seed, 7);
  StudyOptions two;
  two.seeds = 2;
  EXPECT_EQ(Study::Load(Write("s.toml", Header("seed_list = [0, 42, 7]\n")), two).seeds(), 2u);
  // Its seeds are fixed: --decide runs them as listed and adds none.
  EXPECT_TRUE(s.seeds_fixed());
  EXPECT_FALSE(s.sequential());
  EXPECT_FALSE(Study::Load(Write("s.toml", Header())).seeds_fixed());
}

TEST_F(StudyTest, NoAxesIsOnePoint) {
  Study s = Study::Load(Write("s.toml", Header()));
  ASSERT_EQ(s.points().size(), 1u);
  EXPECT_EQ(s.points()[0].label, "base");
  EXPECT_EQ(s.runs().size(), 3u);
  EXPECT_EQ(s.metrics(), StandardMetrics());
}

TEST_F(StudyTest, BaseIsRelativeToTheStudyFile) {
  fs::create_directories(dir_ / "studies");
  fs::copy_file(base_, dir_ / "base.toml");
  Study s = Study::Load(
      Write("studies/s.toml", "[study]\nname = \"t\"\nbase = \"../base.toml\"\nseeds = 1\n"));
  EXPECT_EQ(s.base(), (dir_ / "base.toml").lexically_normal());
}

TEST_F(StudyTest, BadInputIsAClearError) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string e;
  e = LoadError(Header() + "[axes]\ntabular.alpah = [0.1]\n");
  EXPECT_TRUE(has(e, At(7) + ": key 'axes.tabular.alpah': unknown key") &&
              has(e, "did you mean 'tabular.alpha'")) << e;
  e = LoadError(Header() + "[set]\ntabular.epsilondecay = 0.1\n");
  EXPECT_TRUE(has(e, "did you mean 'tabular.epsilon_decay'")) << e;
  e = LoadError(Header() + "[axes]\ntabular.alpha = []\n");
  EXPECT_TRUE(has(e, At(7) + ": key 'axes.tabular.alpha': the list is empty; allowed: a "
                     "non-empty list")) << e;
  e = LoadError(Header() + "[axes]\ntabular.alpha = 0.5\n");
  EXPECT_TRUE(has(e, At(7) + ": key 'axes.tabular.alpha': floating-point 0.5 is not a list of "
                     "values")) << e;
  e = LoadError(Header("seeds = 0\n"));
  EXPECT_TRUE(has(e, At(5) + ": key 'study.seeds': 0 is out of range; allowed: an integer >= 1"))
      << e;
  e = LoadError(Header(""));
  EXPECT_TRUE(has(e, At(1) + ": key 'study.seeds': missing (required); allowed: either "
                     "'study.seeds' (a count) or 'study.seed_list'")) << e;
  e = LoadError(Header("seeds = 2\nseed_list = [1]\n"));
  EXPECT_TRUE(has(e, "not both")) << e;
  e = LoadError("[study]\nname = \"t\"\nbase = \"missing.toml\"\nseeds = 1\n");
  EXPECT_TRUE(has(e, At(3) + ": key 'study.base': \"missing.toml\" (") &&
              has(e, "does not exist; allowed: a run config file")) << e;
  e = LoadError(Header() + "[axes]\ntabular.alpha = [0.5, 2.0]\n");
  EXPECT_TRUE(has(e, "point p01 (tabular.alpha=2.0)") &&
              has(e, At(7) + ": key 'tabular.alpha': 2.0 is out of range")) << e;
  e = LoadError(Header() + "[set]\n\"tabular.episodes\" = \"many\"\n");
  EXPECT_TRUE(has(e, At(7) + ": key 'tabular.episodes': string \"many\" is not an integer"))
      << e;
  e = LoadError(Header() + "[axes]\n\"run.seed\" = [1, 2]\n");
  EXPECT_TRUE(has(e, At(7) + ": key 'axes.run.seed': run.seed may not be set here")) << e;
  e = LoadError(Header() + "[axis]\ntabular.alpha = [0.5]\n");
  EXPECT_TRUE(has(e, At(6) + ": key 'axis': unknown key (did you mean 'axes'?); allowed: study, "
                     "set, axes, quick, variants")) << e;
  e = LoadError(Header() + "colour = 3\n");
  EXPECT_TRUE(has(e, At(6) + ": key 'study.colour': unknown key")) << e;
  e = LoadError(Header() + "keep_checkpoints = 1\n");
  EXPECT_TRUE(has(e, At(6) + ": key 'study.keep_checkpoints': integer 1 is not a boolean")) << e;
  e = LoadError("[set]\nx = 1\n");
  EXPECT_TRUE(has(e, At(1) + ": key 'study': missing (required)")) << e;
  e = LoadError(Header("seeds = 1\nmetrics = [\"final_avg_retrun\"]\n"));
  EXPECT_TRUE(has(e, At(6) + ": key 'study.metrics': unknown metric 'final_avg_retrun'; did you "
                     "mean 'final_avg_return'?")) << e;
  e = LoadError("[study]\nname = \"a b\"\nbase = \"" + base_.string() + "\"\nseeds = 1\n");
  EXPECT_TRUE(has(e, At(2) + ": key 'study.name': \"a b\" is not a plain name")) << e;
  e = LoadError(Header() + "[axes\n");
  EXPECT_TRUE(has(e, At(6) + ":") && has(e, "invalid TOML")) << e;
  StudyOptions too_many;
  too_many.seeds = 4;
  e = LoadError(Header("seed_list = [1, 2]\n"), too_many);
  EXPECT_TRUE(has(e, "lists only 2 seeds")) << e;
  e = LoadError(Header("seed_list = [1, 2]\nsequential = true\n"));
  EXPECT_TRUE(has(e, At(6) + ": key 'study.sequential': true with 'study.seed_list'; allowed: "
                     "false or absent")) << e;
  const std::string msg = ErrorOf([&] { Study::Load(dir_ / "none.toml"); });
  EXPECT_FALSE(msg.empty());
  EXPECT_TRUE(has(msg, "does not exist"));
}

// A key that a point's algorithm ignores is refused at load, naming the point:
// from [set], from a variant, and where an axis varies run.algo.
TEST_F(StudyTest, AKeyThePointsAlgorithmIgnoresIsRefusedNamingThePoint) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string e = LoadError(Header() + "[set]\n\"dqn.gamma\" = 0.9\n");
  EXPECT_TRUE(has(e, "point p00 (base)") &&
              has(e, At(7) + ": key 'dqn.gamma' = 0.9 is ignored: run.algo = \"tabular\" (" +
                         base_.string() + ":")) << e;
  e = LoadError(Header() + "[variants]\na = {}\nb = { \"dqn.n_step\" = 3 }\n");
  EXPECT_TRUE(has(e, "point p01 (b)") && has(e, At(8) + ": key 'dqn.n_step' = 3 is ignored")) << e;
  // A base without algorithm keys; the grid varies run.algo: the [set] key
  // is used at p00 (dqn) and ignored at p01 (tabular).
  std::ofstream(dir_ / "shared.toml") << "[eval]\nepisodes = 1\n";
  const std::string grid = "[study]\nname = \"t\"\nbase = \"shared.toml\"\nseeds = 1\n"
                           "[set]\n\"dqn.episodes\" = 3\n[axes]\n\"run.algo\" = [\"dqn\", \"tabular\"]\n";
  e = LoadError(grid);
  EXPECT_TRUE(has(e, "point p01 (run.algo=\"tabular\")") &&
              has(e, At(6) + ": key 'dqn.episodes' = 3 is ignored: run.algo = \"tabular\" (" +
                         At(8) + ")")) << e;
  EXPECT_EQ(LoadError(Header() + "[set]\n\"tabular.alpha\" = 0.2\n"), "(no error)");
}

// Every shipped study loads, in full and in --quick mode, and its points'
// configs validate (Study::Load builds every one).
TEST(ShippedStudiesTest, EveryStudyLoads) {
  int n = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(QPOLE_SOURCE_DIR) / "configs/studies")) {
    if (entry.path().extension() != ".toml") continue;
    StudyOptions quick;
    quick.quick = true;
    EXPECT_NO_THROW(Study::Load(entry.path())) << entry.path();
    EXPECT_NO_THROW(Study::Load(entry.path(), quick)) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(ShippedStudiesTest, TabularStudiesUseTheReportsValues) {
  const fs::path dir = fs::path(QPOLE_SOURCE_DIR) / "configs/studies";
  Study alpha = Study::Load(dir / "tabular_alpha.toml");
  ASSERT_EQ(alpha.axes().size(), 1u);
  EXPECT_EQ(alpha.axes()[0].key, "tabular.alpha");
  EXPECT_EQ(alpha.axes()[0].values,
            (std::vector<std::string>{"0.01", "0.05", "0.1", "0.5", "1.0"}));
  EXPECT_EQ(alpha.seeds(), 10u);
  BoundRunConfig b;
  alpha.BuildRunConfig(0, b);
  EXPECT_EQ(b.config().tabular.episodes, 10000);  // the report's budget
  Study decay = Study::Load(dir / "tabular_epsilon_decay.toml");
  ASSERT_EQ(decay.axes().size(), 1u);
  EXPECT_EQ(decay.axes()[0].key, "tabular.epsilon_decay");
  bool has_best = false;
  for (const std::string& v : decay.axes()[0].values) has_best |= v == "0.0005";
  EXPECT_TRUE(has_best);
}

}  // namespace
}  // namespace qpole
