#include "core/format.h"
#include "plot/figure.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

// A fresh empty directory per test, removed afterwards.
class FigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("qpole_figure_test_" + std::to_string(::getpid()) + "_" +
            info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  static bool HaveGnuplot() {
    return std::system("gnuplot -e 'exit' >/dev/null 2>&1") == 0;
  }

  // Names of all entries in dir_ (empty when it does not exist).
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    if (!fs::exists(dir_)) return names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

// A fake learning curve: two algorithms, one with a band.
Figure TwoSeriesFigure() {
  Figure f;
  f.title = "Learning curve, rolling mean over 100 episodes";
  f.x_label = "episode";
  f.y_label = "return (steps balanced)";
  f.y_range = AxisRange{0, 520};
  f.reference_lines = {{195, "v0 solved (195)"}, {475, "v1 solved (475)"}};
  Series dqn;
  dqn.name = "DQN, mean of 10 seeds (95% CI)";
  Series tab;
  tab.name = "tabular Q-learning \"binned\"";
  for (int i = 0; i < 300; ++i) {
    const double t = i;
    const double y = 480.0 / (1.0 + std::exp(-(t - 120.0) / 25.0)) + 10.0;
    const double half = 40.0 * std::exp(-std::pow((t - 120.0) / 80.0, 2)) + 8.0;
    dqn.x.push_back(t);
    dqn.y.push_back(y);
    dqn.lower.push_back(y - half);
    dqn.upper.push_back(std::min(500.0, y + half));
    tab.x.push_back(t);
    tab.y.push_back(200.0 * (1.0 - std::exp(-t / 90.0)) + 0.1 * (i % 7));
  }
  f.series = {dqn, tab};
  return f;
}

// Minimal reader for the CSV FigureCsv writes.
struct CsvRow {
  std::string series;
  double x, y;
  std::string lo, hi;
};
std::vector<CsvRow> ParseCsv(const std::string& text) {
  std::vector<CsvRow> rows;
  size_t pos = text.find('\n') + 1;  // skip the header
  while (pos < text.size()) {
    CsvRow row;
    if (text[pos] == '"') {
      ++pos;
      for (;;) {
        if (text[pos] == '"' && text[pos + 1] == '"') {
          row.series += '"';
          pos += 2;
        } else if (text[pos] == '"') {
          ++pos;
          break;
        } else {
          row.series += text[pos++];
        }
      }
    } else {
      const size_t comma = text.find(',', pos);
      row.series = text.substr(pos, comma - pos);
      pos = comma;
    }
    const size_t eol = text.find('\n', pos);
    std::string rest = text.substr(pos + 1, eol - pos - 1);  // after the comma
    std::vector<std::string> fields;
    size_t start = 0;
    for (;;) {
      const size_t comma = rest.find(',', start);
      fields.push_back(rest.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    EXPECT_EQ(fields.size(), 4u) << rest;
    row.x = std::strtod(fields[0].c_str(), nullptr);
    row.y = std::strtod(fields[1].c_str(), nullptr);
    row.lo = fields[2];
    row.hi = fields[3];
    rows.push_back(row);
    pos = eol + 1;
  }
  return rows;
}

TEST(FigureCsvTest, RoundTripsTheNumbersAndNames) {
  const Figure f = TwoSeriesFigure();
  const std::string csv = FigureCsv(f);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "series,x,y,lo,hi");
  EXPECT_EQ(csv, FigureCsv(TwoSeriesFigure()));  // deterministic bytes
  const std::vector<CsvRow> rows = ParseCsv(csv);
  ASSERT_EQ(rows.size(), f.series[0].x.size() + f.series[1].x.size());
  size_t r = 0;
  for (const Series& s : f.series) {
    for (size_t i = 0; i < s.x.size(); ++i, ++r) {
      EXPECT_EQ(rows[r].series, s.name);
      EXPECT_EQ(rows[r].x, s.x[i]);
      EXPECT_EQ(rows[r].y, s.y[i]);
      if (s.lower.empty()) {
        EXPECT_EQ(rows[r].lo, "");
        EXPECT_EQ(rows[r].hi, "");
      } else {
        EXPECT_EQ(std::strtod(rows[r].lo.c_str(), nullptr), s.lower[i]);
        EXPECT_EQ(std::strtod(rows[r].hi.c_str(), nullptr), s.upper[i]);
      }
    }
  }
}

TEST(FigureValidateTest, RejectsMalformedSeries) {
  Figure f = TwoSeriesFigure();
  f.series[1].y.pop_back();
  EXPECT_THROW(ValidateFigure(f), Error);

  f = TwoSeriesFigure();
  f.series[0].upper.clear();
  EXPECT_THROW(ValidateFigure(f), Error);

  f = TwoSeriesFigure();
  f.series[0].lower.pop_back();
  f.series[0].upper.pop_back();
  EXPECT_THROW(ValidateFigure(f), Error);

  f = TwoSeriesFigure();
  f.log_x = true;  // x starts at 0
  EXPECT_THROW(ValidateFigure(f), Error);

  f = TwoSeriesFigure();
  f.y_range = AxisRange{5, 5};
  EXPECT_THROW(ValidateFigure(f), Error);

  f = TwoSeriesFigure();
  f.series.clear();
  EXPECT_THROW(ValidateFigure(f), Error);

  EXPECT_NO_THROW(ValidateFigure(TwoSeriesFigure()));
}

TEST_F(FigureTest, WritesAllFourFiles) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const Figure f = TwoSeriesFigure();
  WriteFigure(f, dir_, "curve");
  EXPECT_EQ(Entries(), (std::vector<std::string>{"curve.csv", "curve.gp",
                                                 "curve.png", "curve.svg"}));

  const std::string png = ReadFile(dir_ / "curve.png");
  ASSERT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string svg = ReadFile(dir_ / "curve.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(ReadFile(dir_ / "curve.csv"), FigureCsv(f));
  const std::string gp = ReadFile(dir_ / "curve.gp");
  EXPECT_EQ(gp, FigureScript(f, "curve"));
  EXPECT_NE(gp.find("'curve.csv'"), std::string::npos);  // reads the CSV
  EXPECT_NE(gp.find("filledcurves"), std::string::npos);

  // The script kept beside the data re-renders by hand.
  fs::remove(dir_ / "curve.png");
  const std::string rerun =
      "cd '" + dir_.string() + "' && gnuplot curve.gp >/dev/null 2>&1";
  ASSERT_EQ(std::system(rerun.c_str()), 0);
  EXPECT_GT(fs::file_size(dir_ / "curve.png"), 10000u);
}

TEST_F(FigureTest, DrawsErrorBarsBarsPointsAndLogAxis) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  Figure f;
  f.title = "Final return against learning rate α";
  f.x_label = "learning rate α";
  f.y_label = "IQM return";
  f.log_x = true;
  f.legend = LegendPosition::kOutsideRight;
  Series points;
  points.name = "DQN";
  points.style = SeriesStyle::kLinesPoints;
  points.interval = IntervalStyle::kErrorBars;
  Series bars;
  bars.name = "tabular";
  bars.style = SeriesStyle::kBars;
  bars.interval = IntervalStyle::kErrorBars;
  for (double a : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2}) {
    points.x.push_back(a);
    points.y.push_back(100 + 1e4 * a);
    points.lower.push_back(80 + 1e4 * a);
    points.upper.push_back(130 + 1e4 * a);
    bars.x.push_back(a * 1.1);
    bars.y.push_back(50);
    bars.lower.push_back(40);
    bars.upper.push_back(60);
  }
  f.series = {points, bars};
  WriteFigure(f, dir_, "alpha");
  EXPECT_EQ(Entries().size(), 4u);
  EXPECT_NE(ReadFile(dir_ / "alpha.gp").find("yerrorbars"), std::string::npos);
}

// A threshold above the data (a 195 line over returns that stay below 150)
// must widen the automatic y range, not be drawn outside the plot.
TEST_F(FigureTest, AutomaticRangeReachesEveryReferenceLine) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  Figure f;
  f.title = "curve below its threshold";
  f.x_label = "episode";
  f.y_label = "return";
  f.reference_lines = {{195, "195"}};
  Series s;
  s.name = "run";
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(i);
    s.y.push_back(20.0 + 2.0 * i);  // 20 .. 118
  }
  f.series = {s};
  WriteFigure(f, dir_, "low");
  const fs::path printed = dir_ / "ymax.txt";
  const std::string cmd = "cd '" + dir_.string() +
                          "' && gnuplot low.gp -e 'set print \"ymax.txt\"; print GPVAL_Y_MAX'"
                          " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const double y_max = std::stod(ReadFile(printed));
  EXPECT_GE(y_max, 195.0);
  EXPECT_LT(y_max, 400.0);
}

TEST_F(FigureTest, MalformedFigureWritesNothing) {
  Figure f = TwoSeriesFigure();
  f.series[0].x.pop_back();
  EXPECT_THROW(WriteFigure(f, dir_, "bad"), Error);
  EXPECT_TRUE(Entries().empty());
}

TEST_F(FigureTest, RejectsBadBasename) {
  for (const char* name : {"", "a/b", ".hidden", "x y", "q'uote"}) {
    EXPECT_THROW(WriteFigure(TwoSeriesFigure(), dir_, name), Error) << name;
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(FigureTest, GnuplotFailureLeavesNoOutput) {
  // A stand-in gnuplot that writes half a PNG to its output argument and
  // fails, as gnuplot does when a script error stops it mid-way.
  fs::create_directories(dir_ / "bin");
  const fs::path fake = dir_ / "bin" / "gnuplot";
  WriteFileAtomic(fake,
                  "#!/bin/sh\n"
                  "# args: -c SCRIPT DATA PNG SVG\n"
                  "printf 'partial' > \"$4\"\n"
                  "echo 'line 7: undefined variable: boom' >&2\n"
                  "exit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path out = dir_ / "out";
  FigureOptions options;
  options.gnuplot = fake.string();
  const std::string msg = ErrorOf([&] { WriteFigure(TwoSeriesFigure(), out, "curve", options); });
  ASSERT_FALSE(msg.empty()) << "expected an Error";
  EXPECT_NE(msg.find("undefined variable: boom"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exit status 1"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(out));
}

TEST_F(FigureTest, FailureKeepsPreviousOutputIntact) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  WriteFigure(TwoSeriesFigure(), dir_, "curve");
  const std::string old_csv = ReadFile(dir_ / "curve.csv");
  const std::string old_png = ReadFile(dir_ / "curve.png");
  Figure changed = TwoSeriesFigure();
  changed.series[0].y[0] = 42;
  FigureOptions options;
  options.gnuplot = "false";  // exits 1 without output
  EXPECT_THROW(WriteFigure(changed, dir_, "curve", options), Error);
  EXPECT_EQ(Entries(), (std::vector<std::string>{"curve.csv", "curve.gp",
                                                 "curve.png", "curve.svg"}));
  EXPECT_EQ(ReadFile(dir_ / "curve.csv"), old_csv);
  EXPECT_EQ(ReadFile(dir_ / "curve.png"), old_png);
}

TEST_F(FigureTest, MissingGnuplotIsAClearError) {
  FigureOptions options;
  options.gnuplot = "qpole-no-such-gnuplot";
  const std::string msg = ErrorOf([&] { WriteFigure(TwoSeriesFigure(), dir_, "curve", options); });
  ASSERT_FALSE(msg.empty()) << "expected an Error";
  EXPECT_NE(msg.find("not installed"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace qpole
