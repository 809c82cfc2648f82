#include "config/schema.h"

#include <gtest/gtest.h>

#include "core/error_testing.h"

namespace qpole {
namespace {

struct Example {
  double alpha = 0.1;
  int64_t episodes = 100;
  bool flag = false;
  std::string mode = "euler";
  std::vector<int64_t> bins = {20, 50};
  std::vector<double> lows = {-1.0, -2.0};
};

void Describe(Example& e, Schema& s) {
  s.AddDouble("algo.alpha", &e.alpha, Range::LeftOpen(0, 1), "learning rate");
  s.AddInt("algo.episodes", &e.episodes, Range::AtLeast(1), "episodes");
  s.AddBool("algo.flag", &e.flag, "a flag");
  s.AddString("env.mode", &e.mode, {"euler", "semi-implicit euler"}, "integrator");
  s.AddIntList("algo.bins", &e.bins, Range::AtLeast(1), 1, 4, "bins");
  s.AddDoubleList("algo.lows", &e.lows, Range::Any(), 2, 2, "lows");
}

TEST(Schema, AppliesTomlAndRoundTrips) {
  Example e;
  Schema s;
  Describe(e, s);
  s.ApplyToml("[algo]\nalpha = 0.5\nepisodes = 7\nbins = [3]\n[env]\nmode = \"semi-implicit euler\"\n", "x.toml");
  EXPECT_EQ(e.alpha, 0.5);
  EXPECT_EQ(e.episodes, 7);
  EXPECT_EQ(e.bins, std::vector<int64_t>{3});
  EXPECT_EQ(e.mode, "semi-implicit euler");

  Example f;
  Schema t;
  Describe(f, t);
  t.ApplyToml(s.ToToml(), "resolved");
  EXPECT_EQ(t.ToToml(), s.ToToml());
  EXPECT_EQ(f.alpha, 0.5);
  EXPECT_EQ(f.lows, e.lows);
}

TEST(Schema, DoublesRoundTripExactly) {
  Example e;
  e.alpha = 0.1 + 0.2;  // not 0.3
  Schema s;
  Describe(e, s);
  Example f;
  Schema t;
  Describe(f, t);
  t.ApplyToml(s.ToToml(), "resolved");
  EXPECT_EQ(f.alpha, e.alpha);
  EXPECT_EQ(FormatDouble(1.0), "1.0");
  EXPECT_EQ(FormatDouble(-300), "-300.0");
}

TEST(Schema, IntegerAcceptedForNumber) {
  Example e;
  Schema s;
  Describe(e, s);
  s.SetAssignment("algo.alpha=1");
  EXPECT_EQ(e.alpha, 1.0);
}

TEST(Schema, UnknownKeySuggestsNearest) {
  Example e;
  Schema s;
  Describe(e, s);
  std::string msg = ErrorOf([&] { s.SetAssignment("algo.alpah=0.2"); });

  EXPECT_NE(msg.find("--set algo.alpah=0.2: key 'algo.alpah': unknown key (did you mean "
                     "'algo.alpha'?); allowed: the keys 'qpole keys' lists"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.ApplyToml("[algo]\nalpha = 0.5\n\nepisode = 3\n", "f.toml"); });
  EXPECT_NE(msg.find("f.toml:4: key 'algo.episode': unknown key (did you mean 'algo.episodes'?)"),
            std::string::npos)
      << msg;
}

TEST(Schema, OutOfRangeNamesKeyValueAndRange) {
  Example e;
  Schema s;
  Describe(e, s);
  std::string msg = ErrorOf([&] { s.SetAssignment("algo.alpha=-0.5"); });
  EXPECT_NE(msg.find("--set algo.alpha=-0.5: key 'algo.alpha': -0.5 is out of range; allowed: "
                     "a finite number in (0, 1]"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.SetAssignment("algo.episodes=0"); });
  EXPECT_NE(msg.find(">= 1"), std::string::npos) << msg;
  msg = ErrorOf([&] { s.SetAssignment("algo.bins=[20, 0]"); });
  EXPECT_NE(msg.find("key 'algo.bins[1]': 0 is out of range; allowed: an integer >= 1"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.SetAssignment("algo.lows=[1.0]"); });
  EXPECT_NE(msg.find("key 'algo.lows': the list has 1 element; allowed: a list of exactly 2 "
                     "finite numbers"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.ApplyToml("[algo]\nbins = [\n  3,\n  -1,\n]\n", "f.toml"); });
  EXPECT_NE(msg.find("f.toml:4: key 'algo.bins[1]': -1 is out of range"), std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.SetAssignment("algo.alpha=nan"); });
  EXPECT_NE(msg.find("key 'algo.alpha': nan is not finite"), std::string::npos) << msg;
  EXPECT_EQ(e.alpha, 0.1);  // unchanged by every failed assignment
}

// "Any finite number" means finite, and so does a range with an infinite
// end: inf and nan are refused from --set and from a file, in lists too.
TEST(Schema, NonFiniteNumbersRefusedForEveryRange) {
  Example e;
  Schema s;
  Describe(e, s);
  double low_inf = 0;
  s.AddDouble("algo.any", &low_inf, Range::Any(), "any");
  double at_least = 1;
  s.AddDouble("algo.at_least", &at_least, Range::AtLeast(0), "at least 0");
  for (const char* text : {"inf", "-inf", "nan", "+inf", "-nan"}) {
    std::string msg = ErrorOf([&] { s.SetFromText("algo.any", text); });
    EXPECT_NE(msg.find("is not finite; allowed: a finite number"), std::string::npos)
        << text << ": " << msg;
    msg = ErrorOf([&] { s.SetFromText("algo.at_least", text); });
    EXPECT_NE(msg.find("is not finite"), std::string::npos) << text << ": " << msg;
    msg = ErrorOf([&] { s.SetFromText("algo.lows", std::string("[0.0, ") + text + "]"); });
    EXPECT_NE(msg.find("'algo.lows[1]'"), std::string::npos) << text << ": " << msg;
    EXPECT_NE(msg.find("is not finite"), std::string::npos) << text << ": " << msg;
  }
  std::string msg =
      ErrorOf([&] { s.ApplyToml("[algo]\nat_least = inf\n", "f.toml"); });
  EXPECT_NE(msg.find("f.toml:2: key 'algo.at_least': inf is not finite; allowed: a finite "
                     "number >= 0"),
            std::string::npos)
      << msg;
  EXPECT_EQ(low_inf, 0);
  EXPECT_EQ(at_least, 1);
  EXPECT_EQ(e.lows, (std::vector<double>{-1.0, -2.0}));
  EXPECT_FALSE(Range::Any().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(Range::Any().Contains(-1e308));
}

TEST(Schema, WrongTypeNamesKey) {
  Example e;
  Schema s;
  Describe(e, s);
  std::string msg = ErrorOf([&] { s.SetAssignment("algo.episodes=2.5"); });
  EXPECT_NE(msg.find("--set algo.episodes=2.5: key 'algo.episodes': floating-point 2.5 is not "
                     "an integer; allowed: an integer >= 1"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.SetAssignment("algo.alpha=abc"); });
  EXPECT_NE(msg.find("key 'algo.alpha': string \"abc\" is not a number"), std::string::npos)
      << msg;
  msg = ErrorOf([&] { s.ApplyToml("[algo]\nflag = 1\n", "f.toml"); });
  EXPECT_NE(msg.find("f.toml:2: key 'algo.flag': integer 1 is not a boolean; allowed: true or "
                     "false"),
            std::string::npos)
      << msg;
}

TEST(Schema, EnumStringsChecked) {
  Example e;
  Schema s;
  Describe(e, s);
  s.SetAssignment("env.mode=euler");  // bare word accepted for strings
  std::string msg = ErrorOf([&] { s.SetAssignment("env.mode=rk4"); });
  EXPECT_NE(msg.find("key 'env.mode': \"rk4\" is not allowed; allowed: one of \"euler\", "
                     "\"semi-implicit euler\""),
            std::string::npos) << msg;
  msg = ErrorOf([&] { s.ApplyToml("[env]\nmode = \"rk4\"\n", "f.toml"); });
  EXPECT_NE(msg.find("f.toml:2: key 'env.mode': \"rk4\" is not allowed"), std::string::npos)
      << msg;
}

TEST(Schema, InvalidTomlReportsLine) {
  Example e;
  Schema s;
  Describe(e, s);
  std::string msg = ErrorOf([&] { s.ApplyToml("[algo]\nalpha = = 2\n", "bad.toml"); });
  EXPECT_NE(msg.find("bad.toml:2:"), std::string::npos) << msg;
  msg = ErrorOf([&] { s.ApplyTomlFile("/nonexistent/q.toml"); });
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST(Schema, ChecksRunOnValidate) {
  Example e;
  Schema s;
  Describe(e, s);
  s.AddCheck([&] {
    if (e.lows[0] >= e.lows[1]) throw Error("algo.lows must increase");
  });
  EXPECT_THROW(s.Validate(), Error);
  s.SetAssignment("algo.lows=[0, 1]");
  EXPECT_NO_THROW(s.Validate());
}

// A cross-field error names its keys; Validate adds where each was set, so
// that it carries the file and line like every per-key error.
TEST(Schema, CrossFieldErrorsSayWhereTheirKeysWereSet) {
  Example e;
  Schema s;
  Describe(e, s);
  s.AddCheck([&] {
    if (e.lows[0] >= e.lows[1]) {
      throw Error("key 'algo.lows' must increase (see also 'algo.alpha')");
    }
  });
  s.ApplyToml("[algo]\nalpha = 0.5\n\nlows = [3, 1]\n", "c.toml");
  std::string msg = ErrorOf([&] { s.Validate(); });
  ASSERT_FALSE(msg.empty()) << "no error";
  EXPECT_EQ(msg.rfind("c.toml:4, c.toml:2: key 'algo.lows'", 0), 0u) << msg;
  s.SetAssignment("algo.lows=[5, 1]");
  msg = ErrorOf([&] { s.Validate(); });
  ASSERT_FALSE(msg.empty()) << "no error";
  EXPECT_EQ(msg.rfind("--set algo.lows=[5, 1], c.toml:2: ", 0), 0u) << msg;
}

TEST(Schema, HelpListsEveryKeyWithDefault) {
  Example e;
  Schema s;
  Describe(e, s);
  std::string help = s.HelpText();
  for (const auto& k : s.Keys()) EXPECT_NE(help.find(k), std::string::npos);
  EXPECT_NE(help.find("default 0.1, in (0, 1]"), std::string::npos) << help;
}

}  // namespace
}  // namespace qpole
