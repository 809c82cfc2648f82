// The report of tiny real studies (a tabular one and a DQN one with logged
// targets): report.html is written, is self-contained and holds every
// figure; findings.json is deterministic; the shipped report.toml loads and
// names shipped studies.
#include "report/study_report.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "report/study_figures.h"
#include "verdicts/claims.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot = QPOLE_SOURCE_DIR;

size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(HtmlEscapeTest, EscapesMarkup) {
  EXPECT_EQ(HtmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
}

TEST(ShippedReportConfigTest, LoadsAndNamesShippedStudies) {
  const ReportConfig config = LoadReportConfig(kRoot / "configs/report.toml");
  EXPECT_GE(config.studies.size(), 10u);
  std::set<std::string> numbers;
  for (const StudySpec& s : config.studies) {
    SCOPED_TRACE(s.name);
    const fs::path file = kRoot / "configs/studies" / (s.name + ".toml");
    ASSERT_TRUE(fs::exists(file));
    const Study study = Study::Load(file);
    EXPECT_FALSE(s.figures.empty());
    for (const FigureSpec& f : s.figures) {
      numbers.insert(f.number);
      if (f.kind == FigureKind::kMetric && !f.axis.empty()) {
        bool found = false;
        for (const StudyAxis& a : study.axes()) found = found || a.key == f.axis;
        EXPECT_TRUE(found) << "axis " << f.axis;
      }
    }
  }
  // The seed report's Figures 2, 3, 4, 6, 7, 8 and 9 are all drawn.
  for (const char* n : {"2", "3", "4", "6", "7", "8", "9"}) {
    EXPECT_TRUE(numbers.count(n)) << "Fig. " << n;
  }
}

// Each claim's figure is one the page names, in the claim's study.
TEST(ShippedReportConfigTest, ClaimsNameFiguresOfTheirStudy) {
  const ReportConfig config = LoadReportConfig(kRoot / "configs/report.toml");
  size_t named = 0;
  for (const Claim& c : LoadClaims(kRoot / "configs/claims.toml")) {
    if (c.figure.empty()) continue;
    SCOPED_TRACE(c.id);
    ++named;
    const StudySpec* s = config.Find(c.study);
    ASSERT_NE(s, nullptr);
    bool found = false;
    for (const FigureSpec& f : s->figures) found = found || f.report_label == c.figure;
    EXPECT_TRUE(found) << "Fig. " << c.figure;
  }
  EXPECT_GE(named, 10u);
  // The report's Fig. 8 is shown by six figures of two studies.
  const StudySpec* target = config.Find("dqn_vs_ddqn_target");
  ASSERT_NE(target, nullptr);
  EXPECT_EQ(target->figures.back().report_label, "8f");
}

TEST(LoadReportConfigTest, FiguresSharingANumberGetLettersInFileOrder) {
  const fs::path file = fs::path(::testing::TempDir()) / "letters_report.toml";
  std::string toml = "[[study]]\nname = \"a\"\n"
                     "[[study.figure]]\nkind = \"curves\"\nnumber = \"3\"\n"
                     "[[study.figure]]\nkind = \"curves\"\nnumber = \"2\"\n"
                     "[[study.figure]]\nkind = \"curves\"\n"
                     "[[study]]\nname = \"b\"\n";
  for (int i = 0; i < 26; ++i) toml += "[[study.figure]]\nkind = \"curves\"\nnumber = \"3\"\n";
  std::ofstream(file) << toml;
  const ReportConfig config = LoadReportConfig(file);
  ASSERT_EQ(config.studies.size(), 2u);
  const std::vector<FigureSpec>& a = config.studies[0].figures;
  EXPECT_EQ(a[0].report_label, "3a");
  EXPECT_EQ(a[1].report_label, "2");  // alone with its number: no letter
  EXPECT_EQ(a[2].report_label, "");   // beyond the report
  const std::vector<FigureSpec>& b = config.studies[1].figures;
  EXPECT_EQ(b[0].report_label, "3b");
  EXPECT_EQ(b[24].report_label, "3z");
  EXPECT_EQ(b[25].report_label, "3aa");
  fs::remove(file);
}

TEST(LoadReportConfigTest, BadInputIsAnErrorNamingFileLineAndKey) {
  const fs::path f = fs::path(testing::TempDir()) / "bad_report.toml";
  // `needle` with "@" standing for the file's path.
  auto expect_error = [&](const std::string& body, std::string needle) {
    std::ofstream(f) << body;
    for (size_t at; (at = needle.find('@')) != std::string::npos;) {
      needle.replace(at, 1, f.string());
    }
    const std::string msg = ErrorOf([&] { LoadReportConfig(f); });
    EXPECT_FALSE(msg.empty()) << "no error for: " << body;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  };
  const std::string fig = "[[study]]\nname = \"a\"\n[[study.figure]]\n";  // lines 1-3
  // Bad value.
  expect_error(fig + "kind = \"pie\"\n",
               "@:4: key 'study[1].figure[1].kind': \"pie\" is not allowed; allowed: one of "
               "\"curves\", \"metric\"");
  expect_error(fig + "kind = \"curves\"\nx = \"time\"\n",
               "@:5: key 'study[1].figure[1].x': \"time\" is not allowed; allowed: one of "
               "\"episode\", \"env_steps\"");
  expect_error("[[study]]\nname = \"a\"\n[[study]]\nname = \"a\"\n",
               "@:4: key 'study[2].name': study \"a\" is listed twice");
  expect_error(fig + "kind = \"metric\"\nmetric = \"episodes_to_195\"\n",
               "@:5: key 'study[1].figure[1].metric': 'episodes_to_195' is censored");
  // Unknown key.
  expect_error("[[study]]\nname = \"a\"\nwidth = 3\n",
               "@:3: key 'study[1].width': unknown key; allowed: name, title, label, note, names, figure");
  expect_error(fig + "kind = \"curves\"\nlogx = true\n",
               "@:5: key 'study[1].figure[1].logx': unknown key (did you mean "
               "'study[1].figure[1].log_x'?)");
  expect_error("[report]\n", "@:1: key 'report': unknown key; allowed: study");
  // Missing key: the line of the table that lacks it.
  expect_error("[[study]]\ntitle = \"a\"\n",
               "@:1: key 'study[1].name': missing (required); allowed: a string");
  expect_error("[[study]]\nname = \"a\"\n\n[[study.figure]]\ntitle = \"t\"\n",
               "@:4: key 'study[1].figure[1].kind': missing (required)");
  // Wrong type.
  expect_error(fig + "kind = \"curves\"\nlog_x = \"yes\"\n",
               "@:5: key 'study[1].figure[1].log_x': string \"yes\" is not a boolean; allowed: "
               "true or false");
  expect_error(fig + "kind = \"curves\"\nthresholds = [195, \"x\"]\n",
               "@:5: key 'study[1].figure[1].thresholds[1]': string \"x\" is not a number");
  expect_error("[[study]]\nname = \"a\"\nnames = { variant = 3 }\n",
               "@:3: key 'study[1].names.variant': integer 3 is not a table");
  expect_error("[[study]]\nname = 7\n",
               "@:2: key 'study[1].name': integer 7 is not a string");
  expect_error("[[study]\n", "@:1:");
}

// Two tiny studies swept into one reproduction-style directory, built once.
class StudyReportTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: CTest runs each test in its own process,
    // several at a time.
    dir_ = new fs::path(fs::path(testing::TempDir()) /
                        ("qpole_study_report_test_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_ / "studies");
    const fs::path tab = *dir_ / "studies" / "tiny_tab.toml";
    std::ofstream(tab) << "[study]\nname = \"tiny_tab\"\ndescription = \"tiny tabular\"\n"
                          "base = \"" << (kRoot / "configs/seed/tabular.toml").string()
                       << "\"\nseeds = 3\nkeep_checkpoints = false\n"
                          "[set]\n\"tabular.episodes\" = 150\n\"eval.episodes\" = 3\n"
                          "\"output.window\" = 50\n"
                          "[axes]\n\"tabular.alpha\" = [0.1, 0.5]\n";
    const fs::path dqn = *dir_ / "studies" / "tiny_dqn.toml";
    std::ofstream(dqn) << "[study]\nname = \"tiny_dqn\"\ndescription = \"tiny DQN\"\n"
                          "base = \"" << (kRoot / "configs/seed/dqn.toml").string()
                       << "\"\nseeds = 2\nkeep_checkpoints = false\n"
                          "[set]\n\"dqn.episodes\" = 6\n\"eval.episodes\" = 2\n"
                          "\"dqn.target\" = \"hard\"\n\"dqn.target_update_interval\" = 50\n"
                          "\"dqn.log_targets\" = true\n"
                          "[axes]\n\"dqn.double_q\" = [\"none\", \"target\"]\n";
    for (const fs::path& f : {tab, dqn}) {
      Study s = Study::Load(f);
      SweepOptions o;
      o.out_dir = *dir_ / "out" / s.name();
      o.jobs = 2;
      o.progress = false;
      RunSweep(s, o);
    }
    std::ofstream(*dir_ / "report.toml") << R"(
[[study]]
name = "tiny_tab"
title = "Tiny tabular"
label = "α = {tabular.alpha}"
note = "A note on <departures>."
[[study.figure]]
kind = "metric"
number = "3"
metric = "final_avg_return"
axis = "tabular.alpha"
log_x = true
title = "final vs alpha"
[[study.figure]]
kind = "curves"
number = "3"
per_point = true
title = "curve"
[[study.figure]]
kind = "curves"
number = "2"
minmax = true
title = "avg max min"

[[study]]
name = "tiny_dqn"
label = "{dqn.double_q}"
[study.names."dqn.double_q"]
none = "DQN"
target = "Double DQN"
[[study.figure]]
kind = "targets"
number = "9"
per_point = true
title = "targets"
[[study.figure]]
kind = "targets"
gap = true
title = "gap"
[[study.figure]]
kind = "q_vs_return"
title = "q vs return"
[[study.figure]]
kind = "curves"
x = "env_steps"
title = "curves by steps"
[[study.figure]]
kind = "metric"
metric = "auc"
title = "auc by agent"
)";
    std::ofstream(*dir_ / "claims.toml") << R"(
[[claim]]
id = "alpha"
text = "alpha 0.5 is best"
figure = "3a"
source = "the seed report"
study = "tiny_tab"
metric = "final_avg_return"
kind = "best"
point = { "tabular.alpha" = 0.5 }

[[claim]]
id = "gap"
text = "DQN targets are higher"
figure = "9"
study = "tiny_dqn"
metric = "target_gap"
kind = "above"
point = { "dqn.double_q" = "none" }

[[claim]]
id = "absent"
text = "a study that was not run"
study = "nowhere"
metric = "auc"
kind = "best"
point = { x = 1 }
)";
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }

  static ReportOptions Options() {
    ReportOptions o;
    o.report_config = *dir_ / "report.toml";
    o.claims = *dir_ / "claims.toml";
    return o;
  }

  static fs::path* dir_;
};
fs::path* StudyReportTest::dir_ = nullptr;

TEST_F(StudyReportTest, WritesASelfContainedReportWithEveryFigure) {
  const fs::path out = *dir_ / "out";
  ReportResult r = WriteReport(out, Options());
  EXPECT_EQ(r.html, out / "report.html");
  EXPECT_EQ(r.studies, 2u);
  // tiny_tab: 1 metric + 2 panels + 1 curves; tiny_dqn: 2 target panels,
  // the gap, Q vs return, curves, metric.
  EXPECT_EQ(r.figures, 10u);
  const std::string html = ReadFile(r.html);

  // Every drawn figure is inline, once, as a PNG data URI, and its files
  // exist beside the study.
  EXPECT_EQ(Count(html, "<img class=\"figure\""), r.figures);
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,iVBORw0KGgo"), r.figures);
  EXPECT_EQ(Count(html, "not drawn"), 0u);
  for (const char* f : {"tiny_tab/figures/01-metric.png", "tiny_tab/figures/02-curves-p00.png",
                        "tiny_tab/figures/02-curves-p01.png", "tiny_tab/figures/03-curves.csv",
                        "tiny_dqn/figures/01-targets-p00.csv", "tiny_dqn/figures/01-targets-p01.png",
                        "tiny_dqn/figures/02-targets.csv", "tiny_dqn/figures/03-q-vs-return.svg",
                        "tiny_dqn/figures/04-curves.gp", "tiny_dqn/figures/05-metric.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // Self-contained: no external resource of any kind.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  std::regex src("src=\"([^\"]{0,12})");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[1].str().rfind("data:", 0), 0u) << (*it)[0].str();
  }
  // The findings table opens the page; a section per study follows, with its
  // summary table, command and configs; the machine and version close it.
  const size_t findings = html.find("id=\"findings\"");
  ASSERT_NE(findings, std::string::npos);
  EXPECT_LT(findings, html.find("id=\"study-tiny_tab\""));
  EXPECT_LT(html.find("id=\"study-tiny_tab\""), html.find("id=\"study-tiny_dqn\""));
  EXPECT_NE(html.find("alpha 0.5 is best"), std::string::npos);
  EXPECT_NE(html.find("class=\"verdict not-measured\""), std::string::npos);  // "absent"
  EXPECT_NE(html.find("qpole sweep"), std::string::npos);
  EXPECT_NE(html.find("resolved config of α = 0.5"), std::string::npos);
  EXPECT_NE(html.find("Double DQN"), std::string::npos);  // names from report.toml
  // Figures are named as the seed report's, with letters where several
  // share one of its numbers and the panels of one figure numbered; the
  // others are qpole's Q1, Q2, ...
  EXPECT_EQ(html.find("the seed report's Fig."), std::string::npos);
  EXPECT_EQ(html.find("<figcaption>Figure"), std::string::npos);
  for (const char* c : {"<figcaption>Fig. 3a. final vs alpha", "<figcaption>Fig. 3b.1. curve",
                        "<figcaption>Fig. 3b.2. curve", "<figcaption>Fig. 2. avg max min",
                        "<figcaption>Fig. 9.1. targets", "<figcaption>Fig. 9.2. targets",
                        "<figcaption>Fig. Q1. gap", "<figcaption>Fig. Q2. q vs return",
                        "<figcaption>Fig. Q4. auc by agent", "<figure id=\"fig-3b.2\">"}) {
    EXPECT_EQ(Count(html, c), 1u) << c;
  }
  EXPECT_EQ(html.find("Fig. Q5"), std::string::npos);
  // The summary table and the section's note name each study's window
  // (output.window), not always 100.
  const size_t dqn_section = html.find("id=\"study-tiny_dqn\"");
  const size_t tab_window = html.find("<th>final 50-episode average return: mean [95% CI]</th>");
  EXPECT_LT(tab_window, dqn_section);
  EXPECT_LT(html.find("Curves: the rolling 50-episode average return"), dqn_section);
  EXPECT_NE(html.find("<th>final 100-episode average return: mean [95% CI]</th>", dqn_section),
            std::string::npos);
  EXPECT_NE(html.find("qpole's figures beyond the report are Fig. Q1, Q2"), std::string::npos);
  // The report's Fig. 1 and Fig. 5 are on its reproduction's page only.
  EXPECT_EQ(html.find("id=\"setup\""), std::string::npos);
  EXPECT_EQ(html.find("Fig. 5."), std::string::npos);
  EXPECT_NE(html.find(QpoleVersion()), std::string::npos);
  EXPECT_NE(html.find("hardware threads"), std::string::npos);
  EXPECT_NE(html.find("id=\"render-check\""), std::string::npos);

  // findings.json: a verdict per claim.
  nlohmann::json f = nlohmann::json::parse(ReadFile(r.findings));
  ASSERT_EQ(f["claims"].size(), 3u);
  for (const auto& c : f["claims"]) {
    const std::string v = c["verdict"];
    EXPECT_TRUE(v == "holds" || v == "does not hold" || v == "inconclusive" ||
                v == "not measured")
        << v;
  }
  EXPECT_NE(f["claims"][0]["verdict"], "not measured");  // measured from the runs
  EXPECT_NE(f["claims"][1]["verdict"], "not measured");  // target_gap from log_targets
  EXPECT_EQ(f["claims"][2]["verdict"], "not measured");
  // The claim quotes the summary's interval of each point (one interval per
  // point and metric in the whole report).
  nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "tiny_tab/summary.json"));
  const auto& m = summary["points"][1]["metrics"]["final_avg_return"];
  const std::string quoted = "mean " + FormatShort(m["mean"].get<double>()) + " [" +
                             FormatShort(m["mean_ci"][0].get<double>()) + ", " +
                             FormatShort(m["mean_ci"][1].get<double>()) + "]";
  EXPECT_NE(f["claims"][0]["measured"][1].get<std::string>().find(quoted), std::string::npos)
      << f["claims"][0]["measured"][1] << " lacks " << quoted;
  ASSERT_EQ(r.verdicts.size(), 3u);
  EXPECT_EQ(r.verdicts[0].claim_id, "alpha");
}

TEST_F(StudyReportTest, DeterministicOutputsDoNotChange) {
  const fs::path out = *dir_ / "out";
  WriteReport(out, Options());
  const std::string findings = ReadFile(out / "findings.json");
  const std::string summary = ReadFile(out / "tiny_tab/summary.json");
  const std::string csv = ReadFile(out / "tiny_dqn/figures/02-targets.csv");
  WriteReport(out, Options());
  EXPECT_EQ(ReadFile(out / "findings.json"), findings);
  EXPECT_EQ(ReadFile(out / "tiny_tab/summary.json"), summary);
  EXPECT_EQ(ReadFile(out / "tiny_dqn/figures/02-targets.csv"), csv);
}

TEST_F(StudyReportTest, ReportOfOneStudyDirectory) {
  const fs::path one = *dir_ / "out" / "tiny_tab";
  // The report renders; it does not aggregate: a missing summary is refused
  // by name, before anything is written (the report job aggregates first).
  const std::string summary = ReadFile(one / "summary.json");
  fs::remove(one / "summary.json");
  fs::remove(one / "report.html");
  const std::string msg = ErrorOf([&] { WriteReport(one, Options()); });
  EXPECT_NE(msg.find("tiny_tab/summary.json' is missing or does not cover the runs finished now"),
            std::string::npos)
      << msg;
  EXPECT_FALSE(fs::exists(one / "report.html"));
  AggregateStudy(one);
  EXPECT_EQ(ReadFile(one / "summary.json"), summary);
  ReportResult r = WriteReport(one, Options());
  EXPECT_EQ(r.studies, 1u);
  EXPECT_EQ(r.html, one / "report.html");
  const std::string html = ReadFile(r.html);
  EXPECT_EQ(Count(html, "<img class=\"figure\""), 4u);
  // Only the claim about this study is judged.
  ASSERT_EQ(r.verdicts.size(), 1u);
  EXPECT_EQ(r.verdicts[0].claim_id, "alpha");
  EXPECT_NE(html.find("id=\"study-tiny_tab\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"study-tiny_dqn\""), std::string::npos);
}

// Only the seed report's reproduction (a reproduction directory of the
// project's configs/studies) is titled as its recheck; a user's study is
// titled by its name. On both, each claim's row names where it comes from.
TEST_F(StudyReportTest, OnlyTheSeedReproductionIsTitledAsTheSeedReport) {
  const fs::path out = *dir_ / "out";
  const std::string seed_title =
      "<h1>Cart-Pole control using Q-learning: the findings, rechecked with many seeds</h1>";
  const std::string seed_column = "<th style=\"width:28%\">claim</th><th>source</th>";
  std::string html = ReadFile(WriteReport(out / "tiny_tab", Options()).html);
  EXPECT_NE(html.find("<title>qpole: tiny_tab: findings</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>tiny_tab: findings</h1>"), std::string::npos);
  EXPECT_NE(html.find(seed_column), std::string::npos);
  EXPECT_NE(html.find("</td><td>the seed report, Fig. 3a</td>"), std::string::npos);
  EXPECT_EQ(html.find(seed_title), std::string::npos);
  EXPECT_EQ(html.find("Each experiment of the seed report"), std::string::npos);
  EXPECT_EQ(html.find("Where qpole departs from the report"), std::string::npos);
  // A study's note from report.toml stands under its description, escaped.
  EXPECT_NE(html.find("<p class=\"note\">A note on &lt;departures&gt;.</p>"), std::string::npos);
  html = ReadFile(WriteReport(out, Options()).html);
  EXPECT_NE(html.find("<h1>tiny_tab, tiny_dqn: findings</h1>"), std::string::npos);
  // A claim without a source is its figure's, or nobody's.
  EXPECT_NE(html.find("</td><td>Fig. 9</td>"), std::string::npos);
  // A reproduction of other study files is the user's too.
  auto write_reproduce = [&](const std::string& studies_dir) {
    nlohmann::ordered_json j = {{"format", "qpole-reproduce/1"}, {"studies_dir", studies_dir}};
    std::ofstream(out / "reproduce.json") << j.dump(2) << "\n";
  };
  write_reproduce((*dir_ / "studies").string());
  html = ReadFile(WriteReport(out, Options()).html);
  EXPECT_EQ(html.find(seed_title), std::string::npos);
  // The project's own studies: the seed report's title, label and wording.
  for (const std::string& studies : {std::string("configs/studies"),
                                     (kRoot / "configs/studies").string()}) {
    write_reproduce(studies);
    html = ReadFile(WriteReport(out, Options()).html);
    EXPECT_NE(html.find(seed_title), std::string::npos) << studies;
    EXPECT_NE(html.find(seed_column), std::string::npos) << studies;
    EXPECT_NE(html.find("</td><td>the seed report, Fig. 3a</td>"), std::string::npos) << studies;
    EXPECT_NE(html.find("<title>qpole: reproduction of the CartPole Q-learning report</title>"),
              std::string::npos);
    EXPECT_NE(html.find("<p>Each experiment of the seed report (<i>AMS 691.04"),
              std::string::npos);
    EXPECT_NE(html.find("<i>Where qpole departs from the report</i> in qpole's "
                        "docs/reproduction.md"),
              std::string::npos);
    // The report's Fig. 1 and Fig. 5 from the code's values, before the
    // studies.
    const size_t setup = html.find("<h2 id=\"setup\">");
    ASSERT_NE(setup, std::string::npos);
    EXPECT_LT(setup, html.find("id=\"study-tiny_tab\""));
    for (const char* c :
         {"<figure id=\"fig-1\">", "<tr><th>Action Space</th><td>Discrete(2)",
          "<tr><th>Observation Shape</th><td>(4,)",
          "<tr><th>Observation High</th><td>[4.8 inf 0.41887902047863906 inf]</td>",
          "<tr><th>Observation Low</th><td>[-4.8 -inf -0.41887902047863906 -inf]</td>",
          "truncated after 500 steps", "<figcaption>Fig. 1. The CartPole environment",
          "<figure id=\"fig-5\">",
          "<tr><th>Layer (type)</th><th>Output Shape</th><th>Param #</th></tr>",
          "<tr><td><code>dense (Dense)</code></td><td><code>(None, 24)</code></td>"
          "<td class=\"num\">120</td></tr>",
          "<tr><td><code>dense_1 (Dense)</code></td><td><code>(None, 24)</code></td>"
          "<td class=\"num\">600</td></tr>",
          "<tr><td><code>dense_2 (Dense)</code></td><td><code>(None, 2)</code></td>"
          "<td class=\"num\">50</td></tr>",
          "<tr><td colspan=\"3\">Total params: 770</td></tr>",
          "<figcaption>Fig. 5. The learning network"}) {
      EXPECT_EQ(Count(html, c), 1u) << c;
    }
  }
  fs::remove(out / "reproduce.json");
}

// A claim naming a point its study lacks is refused before the report draws
// or writes anything.
TEST_F(StudyReportTest, ClaimThatDoesNotFitIsRefusedBeforeAnythingIsWritten) {
  const fs::path one = *dir_ / "out" / "tiny_tab";
  WriteReport(one, Options());
  const std::string html = ReadFile(one / "report.html");
  const fs::path figure = one / "figures" / "01-metric.png";
  ASSERT_TRUE(fs::exists(figure));
  const auto drawn = fs::last_write_time(figure);
  const fs::path claims = *dir_ / "bad_claims.toml";
  std::ofstream(claims) << "[[claim]]\nid = \"typo\"\ntext = \"t\"\nstudy = \"tiny_tab\"\n"
                           "metric = \"auc\"\nkind = \"best\"\n"
                           "point = { \"tabular.alpha\" = 0.05 }\n";
  ReportOptions o = Options();
  o.claims = claims;
  const std::string msg = ErrorOf([&] { WriteReport(one, o); });
  EXPECT_NE(msg.find("key 'claim[1].point': { tabular.alpha = 0.05 } is no point of study "
                     "'tiny_tab'; did you mean { tabular.alpha = 0.1 }? (claim 'typo')"),
            std::string::npos)
      << msg;
  EXPECT_EQ(ReadFile(one / "report.html"), html);
  ASSERT_TRUE(fs::exists(figure));
  EXPECT_EQ(fs::last_write_time(figure), drawn);
}

TEST_F(StudyReportTest, UnlistedStudyGetsItsCurves) {
  const fs::path empty = *dir_ / "empty_report.toml";
  std::ofstream(empty) << "# no studies listed\n";
  ReportOptions o = Options();
  o.report_config = empty;
  ReportResult r = WriteReport(*dir_ / "out" / "tiny_dqn", o);
  EXPECT_EQ(r.figures, 1u);
}

TEST_F(StudyReportTest, FindStudyDirectoriesOrdersByReportConfig) {
  auto dirs = FindStudyDirectories(*dir_ / "out", {"tiny_tab"});
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_EQ(dirs[0].filename(), "tiny_tab");
  dirs = FindStudyDirectories(*dir_ / "out", {"tiny_dqn", "tiny_tab"});
  EXPECT_EQ(dirs[0].filename(), "tiny_dqn");
  EXPECT_THROW(FindStudyDirectories(*dir_ / "studies"), Error);
  EXPECT_THROW(WriteReport(*dir_ / "studies", Options()), Error);
}

}  // namespace
}  // namespace qpole
