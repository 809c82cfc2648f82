#include "env/golden.h"

#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <initializer_list>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/io.h"
#include "env/cartpole.h"

namespace qpole {
namespace {

using nlohmann::json;

// Time limit of gymnasium.make("CartPole-v1"), under which cases were recorded.
constexpr int64_t kGoldenTimeLimit = 500;

constexpr const char* kStateNames[4] = {"x", "x_dot", "theta", "theta_dot"};

std::string FormatDouble(double v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.17g (%a)", v, v);
  return buf;
}

std::string FormatFloat(float f) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.9g (%a)", static_cast<double>(f),
                static_cast<double>(f));
  return buf;
}

bool SameBits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

// Reads the golden JSON, throwing Error("golden file 'F': WHERE: WHAT").
class Parser {
 public:
  explicit Parser(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& where,
                         const std::string& what) const {
    throw Error("golden file '" + source_ + "': " + where + ": " + what);
  }

  const json& Field(const json& obj, const char* key,
                    const std::string& where) const {
    if (!obj.is_object()) Fail(where, "expected a JSON object");
    auto it = obj.find(key);
    if (it == obj.end())
      Fail(where, std::string("missing field \"") + key + "\"");
    return *it;
  }

  double Number(const json& v, const std::string& where) const {
    if (!v.is_number()) Fail(where, "expected a number, got " + v.dump());
    return v.get<double>();
  }

  uint64_t Unsigned(const json& v, const std::string& where) const {
    if (v.is_number_unsigned()) return v.get<uint64_t>();
    if (v.is_number_integer() && v.get<int64_t>() >= 0) {
      return static_cast<uint64_t>(v.get<int64_t>());
    }
    Fail(where, "expected a non-negative integer, got " + v.dump());
  }

  bool Bool(const json& v, const std::string& where) const {
    if (!v.is_boolean()) Fail(where, "expected true or false, got " + v.dump());
    return v.get<bool>();
  }

  // Fails on a key of `obj` not in `allowed`: a misspelt key would otherwise
  // leave what it names unchecked.
  void OnlyKeys(const json& obj, std::initializer_list<const char*> allowed,
                const std::string& where) const {
    if (!obj.is_object()) Fail(where, "expected a JSON object");
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || it.key() == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!known) {
        Fail(where, "unknown field \"" + it.key() + "\" (allowed: " + list +
                        ")");
      }
    }
  }

  const json& Array(const json& v, const std::string& where) const {
    if (!v.is_array()) Fail(where, "expected an array");
    return v;
  }

  std::array<double, 4> Four(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 4) {
      Fail(where, "expected an array of 4 numbers");
    }
    std::array<double, 4> out;
    for (size_t i = 0; i < 4; ++i) {
      out[i] = Number(v[i], where + "[" + std::to_string(i) + "]");
    }
    return out;
  }

 private:
  std::string source_;
};

// Collects the mismatches of one item (a step, a reset example, a constant).
class ItemCheck {
 public:
  void State(const State& expected, const State& actual) {
    for (size_t i = 0; i < 4; ++i) {
      if (!SameBits(expected[i], actual[i])) {
        Add(std::string("state[") + std::to_string(i) + "] (" + kStateNames[i] +
            "): expected " + FormatDouble(expected[i]) + ", got " +
            FormatDouble(actual[i]));
      }
    }
  }
  // The recorded observation is a float32 printed as a double.
  void Obs(const std::array<double, 4>& expected, const Observation& actual) {
    for (size_t i = 0; i < 4; ++i) {
      if (!SameBits(expected[i], static_cast<double>(actual[i]))) {
        Add(std::string("obs[") + std::to_string(i) + "] (" + kStateNames[i] +
            "): expected " + FormatDouble(expected[i]) + ", got float32 " +
            FormatFloat(actual[i]));
      }
    }
  }
  void Double(const std::string& what, double expected, double actual) {
    if (!SameBits(expected, actual)) {
      Add(what + ": expected " + FormatDouble(expected) + ", got " +
          FormatDouble(actual));
    }
  }
  void Flag(const char* what, bool expected, bool actual) {
    if (expected != actual) {
      Add(std::string(what) + ": expected " + (expected ? "true" : "false") +
          ", got " + (actual ? "true" : "false"));
    }
  }
  void Add(const std::string& text) {
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  bool failed() const { return !text_.empty(); }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

void Record(GoldenReport& report, const ItemCheck& check,
            const std::string& where, int64_t case_id, int64_t step) {
  if (!check.failed()) return;
  if (report.mismatches == 0) {
    report.first_mismatch = where + ": " + check.text();
    report.first_mismatch_case = case_id;
    report.first_mismatch_step = step;
  }
  ++report.mismatches;
}

void CheckConstants(const Parser& p, const json& constants,
                    GoldenReport& report) {
  if (!constants.is_object()) p.Fail("constants", "expected a JSON object");
  const CartPoleConfig def;
  const struct {
    const char* key;
    double value;
  } expected[] = {
      {"gravity", def.gravity},
      {"masscart", def.masscart},
      {"masspole", def.masspole},
      {"total_mass", def.masspole + def.masscart},
      {"length", def.length},
      {"polemass_length", def.masspole * def.length},
      {"force_mag", def.force_mag},
      {"tau", def.tau},
      {"theta_threshold_radians", def.theta_threshold_radians},
      {"x_threshold", def.x_threshold},
      {"reset_low", def.reset_low},
      {"reset_high", def.reset_high},
      {"max_episode_steps_v1", static_cast<double>(def.max_episode_steps)},
  };
  // Recorded for reference, not compared: v0's time limit and the float32
  // observation-space bounds.
  p.OnlyKeys(constants,
             {"gravity", "masscart", "masspole", "total_mass", "length",
              "polemass_length", "force_mag", "tau", "theta_threshold_radians",
              "x_threshold", "reset_low", "reset_high", "max_episode_steps_v1",
              "kinematics_integrator_default", "max_episode_steps_v0",
              "observation_space_high_float32",
              "observation_space_low_float32"},
             "constants");
  for (const auto& e : expected) {
    const std::string where = std::string("constants.") + e.key;
    const json& value = p.Field(constants, e.key, "constants");
    ItemCheck check;
    check.Double("CartPoleConfig value", p.Number(value, where), e.value);
    Record(report, check, where, -1, -1);
    ++report.constants;
  }
  const json& integrator =
      p.Field(constants, "kinematics_integrator_default", "constants");
  ItemCheck check;
  if (integrator != "euler") {
    check.Add("expected CartPoleConfig's default \"euler\", file says " +
              integrator.dump());
  }
  Record(report, check, "constants.kinematics_integrator_default", -1, -1);
  ++report.constants;
}

void CheckResetExamples(const Parser& p, const json& examples,
                        GoldenReport& report) {
  p.Array(examples, "reset_examples");
  if (examples.empty()) p.Fail("reset_examples", "empty: nothing to check");
  for (size_t i = 0; i < examples.size(); ++i) {
    const std::string where = "reset_examples[" + std::to_string(i) + "]";
    const json& e = examples[i];
    p.OnlyKeys(e, {"seed", "state", "obs"}, where);
    const uint64_t seed =
        p.Unsigned(p.Field(e, "seed", where), where + ".seed");
    const State state = p.Four(p.Field(e, "state", where), where + ".state");
    const auto obs = p.Four(p.Field(e, "obs", where), where + ".obs");
    CartPole env;
    const Observation got_obs = env.Reset(seed);
    ItemCheck check;
    check.State(state, env.state());
    check.Obs(obs, got_obs);
    Record(report, check, where + " (reset seed " + std::to_string(seed) + ")",
           -1, -1);
    ++report.reset_examples;
  }
}

void ReplayCase(const Parser& p, const json& c, const std::string& where,
                GoldenReport& report) {
  const uint64_t id = p.Unsigned(p.Field(c, "id", where), where + ".id");
  const std::string cwhere = where + " (id " + std::to_string(id) + ")";
  p.OnlyKeys(c,
             {"id", "integrator", "policy", "init_range", "sutton_barto_reward",
              "initial_state", "num_steps", "steps"},
             cwhere);

  CartPoleConfig config;
  config.max_episode_steps = kGoldenTimeLimit;
  const json& integrator = p.Field(c, "integrator", cwhere);
  if (integrator == "euler") {
    config.integrator = Integrator::kEuler;
  } else if (integrator == "semi-implicit euler") {
    config.integrator = Integrator::kSemiImplicitEuler;
  } else {
    p.Fail(cwhere + ".integrator",
           "expected \"euler\" or \"semi-implicit euler\", got " +
               integrator.dump());
  }
  const json& range = p.Field(c, "init_range", cwhere);
  if (!range.is_array() || range.size() != 2) {
    p.Fail(cwhere + ".init_range", "expected [low, high]");
  }
  config.reset_low = p.Number(range[0], cwhere + ".init_range[0]");
  config.reset_high = p.Number(range[1], cwhere + ".init_range[1]");
  config.sutton_barto_reward = p.Bool(p.Field(c, "sutton_barto_reward", cwhere),
                                      cwhere + ".sutton_barto_reward");
  try {
    Validate(config);
  } catch (const Error& e) {
    p.Fail(cwhere, e.what());
  }
  const State initial =
      p.Four(p.Field(c, "initial_state", cwhere), cwhere + ".initial_state");
  const json& steps = p.Array(p.Field(c, "steps", cwhere), cwhere + ".steps");
  if (steps.empty()) p.Fail(cwhere + ".steps", "empty: nothing to check");
  const uint64_t num_steps =
      p.Unsigned(p.Field(c, "num_steps", cwhere), cwhere + ".num_steps");
  if (num_steps != steps.size()) {
    p.Fail(cwhere, "num_steps is " + std::to_string(num_steps) + " but " +
                       std::to_string(steps.size()) + " steps are recorded");
  }

  CartPole env(config);
  env.Reset(id);
  env.set_state(initial);
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string swhere = cwhere + ".steps[" + std::to_string(i) + "]";
    const json& s = steps[i];
    p.OnlyKeys(s, {"action", "state", "obs", "reward", "terminated", "truncated"},
               swhere);
    const uint64_t action =
        p.Unsigned(p.Field(s, "action", swhere), swhere + ".action");
    if (action > 1) p.Fail(swhere + ".action", "expected 0 or 1");
    const State state = p.Four(p.Field(s, "state", swhere), swhere + ".state");
    const auto obs = p.Four(p.Field(s, "obs", swhere), swhere + ".obs");
    const double reward =
        p.Number(p.Field(s, "reward", swhere), swhere + ".reward");
    const bool terminated =
        p.Bool(p.Field(s, "terminated", swhere), swhere + ".terminated");
    const bool truncated =
        p.Bool(p.Field(s, "truncated", swhere), swhere + ".truncated");

    const StepResult r = env.Step(static_cast<int>(action));
    ItemCheck check;
    check.State(state, env.state());
    check.Obs(obs, r.obs);
    check.Double("reward", reward, r.reward);
    check.Flag("terminated", terminated, r.terminated);
    check.Flag("truncated", truncated, r.truncated);
    if (check.failed()) {
      Record(report, check,
             "case " + std::to_string(id) + " step " + std::to_string(i) +
                 " (action " + std::to_string(action) + ")",
             static_cast<int64_t>(id), static_cast<int64_t>(i));
      // Continue from the recorded state, so that later steps are judged on
      // their own rather than on an inherited difference.
      env.set_state(state);
    }
    ++report.steps;
  }
  ++report.cases;
}

}  // namespace

GoldenReport VerifyGoldenJson(std::string_view json_text,
                              const std::string& source) {
  const Parser p(source);
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {
    p.Fail("not valid JSON", e.what());
  }
  if (!doc.is_object()) p.Fail("top level", "expected a JSON object");
  // Provenance fields are free text, kept for the reader.
  p.OnlyKeys(doc,
             {"source", "commit", "env", "numpy", "numpy_cpu_dispatch_enabled",
              "trig", "notes", "constants", "reset_examples", "cases"},
             "top level");

  GoldenReport report;
  report.source = source;
  CheckConstants(p, p.Field(doc, "constants", "top level"), report);
  CheckResetExamples(p, p.Field(doc, "reset_examples", "top level"), report);
  const json& cases = p.Array(p.Field(doc, "cases", "top level"), "cases");
  if (cases.empty()) p.Fail("cases", "empty: nothing to check");
  for (size_t i = 0; i < cases.size(); ++i) {
    ReplayCase(p, cases[i], "cases[" + std::to_string(i) + "]", report);
  }
  return report;
}

GoldenReport VerifyGoldenFile(const std::filesystem::path& path) {
  return VerifyGoldenJson(ReadFile(path), path.string());
}

std::string FormatReport(const GoldenReport& report) {
  std::ostringstream out;
  out << report.source << ": " << report.cases << " cases, " << report.steps
      << " steps, " << report.reset_examples << " reset examples, "
      << report.constants << " constants: ";
  if (report.ok()) {
    out << "all bit-exact";
  } else {
    out << report.mismatches
        << (report.mismatches == 1 ? " mismatch" : " mismatches")
        << "\nfirst mismatch: " << report.first_mismatch;
  }
  return out.str();
}

}  // namespace qpole
