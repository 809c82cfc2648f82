#include "run/run_config.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "core/error.h"

namespace qpole {

const std::vector<std::string>& Algorithms() {
  static const std::vector<std::string> algos = {"tabular", "dqn"};
  return algos;
}

std::vector<std::string> SectionsUsedBy(const std::string& algo) {
  QPOLE_CHECK(std::find(Algorithms().begin(), Algorithms().end(), algo) != Algorithms().end());
  return {"run", "env", algo, "eval", "output"};
}

bool AlgoUsesKey(const std::string& algo, const std::string& key) {
  const size_t dot = key.find('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::vector<std::string> used = SectionsUsedBy(algo);
  return std::find(used.begin(), used.end(), section) != used.end();
}

namespace {

void DescribeEnv(RunConfig& c, Schema& s) {
  CartPoleConfig& e = c.env;
  s.AddDouble("env.gravity", &e.gravity, Range::Above(0), "gravity (m/s^2)");
  s.AddDouble("env.masscart", &e.masscart, Range::Above(0), "cart mass (kg)");
  s.AddDouble("env.masspole", &e.masspole, Range::Above(0), "pole mass (kg)");
  s.AddDouble("env.length", &e.length, Range::Above(0),
              "half the pole's length (m)");
  s.AddDouble("env.force_mag", &e.force_mag, Range::Above(0),
              "force of a push (N)");
  s.AddDouble("env.tau", &e.tau, Range::Above(0), "seconds between updates");
  s.AddString("env.integrator", &c.env_integrator, {"euler", "semi-implicit euler"},
              "integration scheme");
  s.AddDouble("env.theta_threshold_radians", &e.theta_threshold_radians,
              Range::Above(0), "pole angle beyond which the episode terminates");
  s.AddDouble("env.x_threshold", &e.x_threshold, Range::Above(0),
              "cart position beyond which the episode terminates (m)");
  // Training needs a time limit: budgets, checkpoints and Ctrl-C take effect
  // at episode ends, so an agent that balances forever would never stop.
  s.AddInt("env.max_episode_steps", &e.max_episode_steps, Range::AtLeast(1),
           "time limit: episodes are truncated after this many steps (Ctrl-C, "
           "budgets and checkpoints take effect at the next episode end)");
  s.AddDouble("env.reset_low", &e.reset_low, Range::Any(),
              "reset draws each state variable uniform in [reset_low, reset_high)");
  s.AddDouble("env.reset_high", &e.reset_high, Range::Any(), "see reset_low");
  s.AddBool("env.sutton_barto_reward", &e.sutton_barto_reward,
            "reward 0 per step and -1 on termination instead of +1 per step");
}

// The shift keys and their values in `e`, in declaration order.
std::vector<std::pair<const char*, double>> ShiftKeys(const EvalConfig& e) {
  return {{"eval.shift_length", e.shift_length},
          {"eval.shift_masspole", e.shift_masspole},
          {"eval.shift_force_mag", e.shift_force_mag},
          {"eval.shift_gravity", e.shift_gravity}};
}

// A shift without its evaluation would be ignored, and an evaluation without
// a shift would repeat `eval`: both are refused.
void CheckShift(const EvalConfig& e) {
  std::string names;
  for (const auto& [key, value] : ShiftKeys(e)) {
    names += (names.empty() ? "'" : ", '") + std::string(key) + "'";
    if (e.shift_episodes == 0 && value != 0) {
      throw Error("config key '" + std::string(key) + "' = " + FormatDouble(value) +
                  " is ignored: only the shifted evaluation reads it, and "
                  "'eval.shift_episodes' = 0 (none); allowed: eval.shift_episodes > 0 "
                  "with it, or " + key + " = 0");
    }
  }
  if (e.shift_episodes == 0) return;
  for (const auto& [key, value] : ShiftKeys(e)) {
    if (value != 0) return;
  }
  throw Error("config key 'eval.shift_episodes' = " + std::to_string(e.shift_episodes) +
              " asks for a shifted evaluation, but " + names +
              " are all 0 (the training env's values); allowed: at least one of "
              "them > 0, or eval.shift_episodes = 0");
}

}  // namespace

CartPoleConfig EvalEnv(const RunConfig& c) {
  CartPoleConfig env = c.env;
  env.max_episode_steps = c.eval.max_episode_steps;
  return env;
}

CartPoleConfig ShiftedEvalEnv(const RunConfig& c) {
  CartPoleConfig env = EvalEnv(c);
  const EvalConfig& e = c.eval;
  if (e.shift_length != 0) env.length = e.shift_length;
  if (e.shift_masspole != 0) env.masspole = e.shift_masspole;
  if (e.shift_force_mag != 0) env.force_mag = e.shift_force_mag;
  if (e.shift_gravity != 0) env.gravity = e.shift_gravity;
  return env;
}

BoundRunConfig::BoundRunConfig() {
  RunConfig& c = config_;
  schema_.AddString("run.algo", &c.algo, Algorithms(), "the learning algorithm");
  schema_.AddInt("run.seed", &c.seed, Range::AtLeast(0),
                 "seed of the run; every random stream derives from it");
  DescribeEnv(c, schema_);
  Describe(c.tabular, schema_);
  Describe(c.dqn, schema_);
  schema_.AddInt("eval.episodes", &c.eval.episodes, Range::AtLeast(0),
                 "episodes of the final greedy evaluation (0: none)");
  schema_.AddInt("eval.seed", &c.eval.seed, Range::AtLeast(0),
                 "seed of the evaluation environment's first reset");
  schema_.AddInt("eval.max_episode_steps", &c.eval.max_episode_steps,
                 Range::AtLeast(1), "time limit of evaluation episodes");
  schema_.AddInt("eval.shift_episodes", &c.eval.shift_episodes, Range::AtLeast(0),
                 "episodes of a second greedy evaluation of the same network on "
                 "the env shifted by eval.shift_* (0: none)");
  schema_.AddDouble("eval.shift_length", &c.eval.shift_length, Range::AtLeast(0),
                    "shifted evaluation: env.length (0: the training env's)");
  schema_.AddDouble("eval.shift_masspole", &c.eval.shift_masspole, Range::AtLeast(0),
                    "shifted evaluation: env.masspole (0: the training env's)");
  schema_.AddDouble("eval.shift_force_mag", &c.eval.shift_force_mag, Range::AtLeast(0),
                    "shifted evaluation: env.force_mag (0: the training env's)");
  schema_.AddDouble("eval.shift_gravity", &c.eval.shift_gravity, Range::AtLeast(0),
                    "shifted evaluation: env.gravity (0: the training env's)");
  schema_.AddInt("output.window", &c.output.window, Range::AtLeast(1),
                 "episodes in the rolling window of the learning-curve figure");
  schema_.AddBool("output.figures", &c.output.figures,
                  "draw figures with gnuplot (PNG and SVG)");
  schema_.AddInt("output.checkpoint_every", &c.output.checkpoint_every,
                 Range::AtLeast(0),
                 "episodes between checkpoints (0: only at the end)");
  schema_.AddInt("output.checkpoint_every_steps", &c.output.checkpoint_every_steps,
                 Range::AtLeast(0),
                 "env steps between checkpoints, written at the next episode end (0: off)");
  for (const std::string& key : ResumeSafeKeys()) schema_.MarkResumeSafe(key);
  schema_.AddCheck([&c] {
    if (!(c.env.reset_low < c.env.reset_high)) {
      throw Error("config keys 'env.reset_low' = " + FormatDouble(c.env.reset_low) +
                  " and 'env.reset_high' = " + FormatDouble(c.env.reset_high) +
                  ": reset_low must be below reset_high");
    }
  });
  schema_.AddCheck([&c] { CheckShift(c.eval); });
}

void BoundRunConfig::CheckKeysUsed() const {
  const std::string& algo = config_.algo;
  std::vector<std::string> ignored;
  for (const std::string& key : schema_.Keys()) {
    if (!schema_.Origin(key).empty() && !AlgoUsesKey(algo, key)) ignored.push_back(key);
  }
  if (ignored.empty()) return;
  const std::string& key = ignored[0];
  const std::string section = key.substr(0, key.find('.'));
  const std::string& algo_origin = schema_.Origin("run.algo");
  std::string used;
  for (const std::string& s : SectionsUsedBy(algo)) used += (used.empty() ? "" : ", ") + s + ".*";
  std::string also;
  for (size_t i = 1; i < ignored.size(); ++i) also += (also.empty() ? "" : ", ") + ignored[i];
  throw Error(schema_.Origin(key) + ": key '" + key + "' = " + schema_.ValueText(key) +
              " is ignored: run.algo = " + schema_.ValueText("run.algo") + " (" +
              (algo_origin.empty() ? "the default" : algo_origin) + ") does not use the [" +
              section + "] section" + (also.empty() ? "" : " (ignored too: " + also + ")") +
              "; allowed: the keys of the sections " + algo + " uses, " + used);
}

void BoundRunConfig::Finalize() {
  CheckKeysUsed();
  config_.env.integrator = config_.env_integrator == "euler"
                               ? Integrator::kEuler
                               : Integrator::kSemiImplicitEuler;
  schema_.Validate();
  Validate(config_.env);
}

void BoundRunConfig::Load(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides) {
  schema_.ApplyTomlFile(file);
  for (const std::string& o : overrides) schema_.SetAssignment(o);
  Finalize();
}

std::string BoundRunConfig::ResolvedToml() const {
  std::string toml = schema_.ToToml();
  // Keep only the sections that the chosen algorithm reads.
  std::string out;
  size_t pos = 0;
  bool keep = true;
  while (pos < toml.size()) {
    size_t end = toml.find('\n', pos);
    if (end == std::string::npos) end = toml.size();
    std::string line = toml.substr(pos, end - pos);
    if (!line.empty() && line[0] == '[') {
      keep = AlgoUsesKey(config_.algo, line.substr(1, line.size() - 2) + ".");
    }
    if (keep) out += line + "\n";
    pos = end + 1;
  }
  return out;
}

const std::vector<std::string>& BoundRunConfig::ResumeSafeKeys() {
  static const std::vector<std::string> keys = {
      "tabular.episodes",      "dqn.episodes",
      "dqn.total_steps",       "eval.episodes",
      "eval.seed",             "eval.max_episode_steps",
      "eval.shift_episodes",   "eval.shift_length",
      "eval.shift_masspole",   "eval.shift_force_mag",
      "eval.shift_gravity",
      "output.window",         "output.figures",
      "output.checkpoint_every", "output.checkpoint_every_steps"};
  return keys;
}

void CheckResumable(const BoundRunConfig& trained, const BoundRunConfig& now,
                    const std::string& run) {
  std::string changes;
  int n = 0;
  for (const std::string& key : now.schema().Keys()) {
    if (now.schema().IsResumeSafe(key)) continue;
    const std::string was = trained.schema().ValueText(key);
    const std::string is = now.schema().ValueText(key);
    if (was == is) continue;
    changes += std::string(n++ ? "; " : "") + "config key '" + key + "' = " + is +
               ", but the run was trained with " + was;
  }
  if (n == 0) return;
  std::string safe;
  for (const std::string& key : BoundRunConfig::ResumeSafeKeys()) {
    safe += (safe.empty() ? "" : ", ") + key;
  }
  throw Error("cannot resume run '" + run + "': " + changes +
              ". A resumed run may change only its budget and output keys (" +
              safe + "); start a new run to change anything else");
}

}  // namespace qpole
