#include "tuning/tune_space.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <toml++/toml.h>

#include "config/schema.h"
#include "config/toml_doc.h"
#include "core/error.h"
#include "core/io.h"
#include "core/portable_math.h"
#include "core/random.h"
#include "studies/aggregate.h"
#include "studies/loader_checks.h"
#include "run/run_config.h"
#include "studies/study.h"
#include "stats/stats.h"

// Space files of qpole tune (tune_space.h): reading and checking one, and drawing
// its trials. The tuning itself is in tune.cc.

namespace qpole {
namespace fs = std::filesystem;

namespace {

// `v` rounded to 4 significant digits, or `v` itself where rounding would
// leave [lo, hi].
double Round4(double v, double lo, double hi) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4).ptr;
  double r = v;
  std::from_chars(buf, end, r);
  return r >= lo && r <= hi ? r : v;
}

// Refuses (through `tune`, key "trials") more trials than a space without
// continuous keys has distinct configs: the extra draws would train
// duplicates.
void RefuseMoreTrialsThanConfigs(const TomlTable& tune, size_t trials,
                                 const std::vector<SearchKey>& keys) {
  size_t configs = 1;
  std::string product;
  for (const SearchKey& k : keys) {
    size_t n = 0;
    if (k.kind == SearchKey::Kind::kChoice) {
      n = k.choices.size();
    } else if (k.kind == SearchKey::Kind::kInteger) {
      const uint64_t span = static_cast<uint64_t>(k.int_high - k.int_low);
      n = span >= SIZE_MAX - 1 ? SIZE_MAX : static_cast<size_t>(span) + 1;
    } else {
      return;  // a continuous key: as many configs as draws
    }
    configs = configs > SIZE_MAX / n ? SIZE_MAX : configs * n;
    product += (product.empty() ? "" : " x ") + std::to_string(n) + " (" + k.key + ")";
  }
  if (trials <= configs) return;
  tune.Fail("trials",
            std::to_string(trials) + " trials drawn from a space of " + std::to_string(configs) +
                " distinct configs (" + product + ") would train the same configs more than once",
            "at most " + std::to_string(configs) +
                " trials for this space, or a uniform or log_uniform key");
}

}  // namespace

std::string TuneStudyMetric(const std::string& metric) {
  return metric == "eval.mean" ? "eval_mean" : metric;
}

namespace {

bool Always(const RunConfig&) { return true; }
bool Evaluates(const RunConfig& c) { return c.eval.episodes > 0; }
bool EvaluatesPeriodically(const RunConfig& c) { return c.algo == "dqn" && c.dqn.eval_every > 0; }
bool KeepsABestNetwork(const RunConfig& c) { return Evaluates(c) && EvaluatesPeriodically(c); }
bool IsDqn(const RunConfig& c) { return c.algo == "dqn"; }
bool LogsTargets(const RunConfig& c) { return IsDqn(c) && c.dqn.log_targets; }

constexpr char kEval[] = "eval.episodes > 0";
constexpr char kKept[] =
    "run.algo = \"dqn\" with dqn.eval_every > 0 (a kept network) and eval.episodes > 0";
constexpr char kPeriodic[] = "run.algo = \"dqn\" with dqn.eval_every > 0";
constexpr char kDqn[] = "run.algo = \"dqn\"";
constexpr char kTargets[] = "run.algo = \"dqn\" with dqn.log_targets = true";

}  // namespace

const std::vector<SummaryField>& RunSummaryFields() {
  // run/run.cc (TrainRun) writes these, DqnTrainer::SummaryMetrics
  // the DQN ones; RunSummaryFieldsTest trains runs and compares.
  static const std::vector<SummaryField> fields = {
      {"algo", false, "", Always},
      {"seed", true, "", Always},
      {"episodes", true, "", Always},
      {"env_steps", true, "", Always},
      {"final_avg_return", true, "", Always},
      {"best_avg_return", true, "", Always},
      {"window", true, "", Always},
      {"auc", true, "", Always},
      {"avg_195", false, "", Always},
      {"avg_475", false, "", Always},
      {"eval", false, kEval, Evaluates},
      {"eval.network", false, kEval, Evaluates},
      {"eval.episodes", true, kEval, Evaluates},
      {"eval.seed", true, kEval, Evaluates},
      {"eval.mean", true, kEval, Evaluates},
      {"eval.std", true, kEval, Evaluates},
      {"eval.min", true, kEval, Evaluates},
      {"eval.max", true, kEval, Evaluates},
      {"eval_final", false, kKept, KeepsABestNetwork},
      {"eval_final.network", false, kKept, KeepsABestNetwork},
      {"eval_final.episodes", true, kKept, KeepsABestNetwork},
      {"eval_final.seed", true, kKept, KeepsABestNetwork},
      {"eval_final.mean", true, kKept, KeepsABestNetwork},
      {"eval_final.std", true, kKept, KeepsABestNetwork},
      {"eval_final.min", true, kKept, KeepsABestNetwork},
      {"eval_final.max", true, kKept, KeepsABestNetwork},
      {"q_estimate", true, kDqn, IsDqn},
      {"true_return", true, kDqn, IsDqn},
      {"q_bias", true, kDqn, IsDqn},
      {"q_start", true, kDqn, IsDqn},
      {"return_start", true, kDqn, IsDqn},
      {"updates", true, kDqn, IsDqn},
      {"dqn_target_mean", true, kTargets, LogsTargets},
      {"double_dqn_target_mean", true, kTargets, LogsTargets},
      {"target_gap", true, kTargets, LogsTargets},
      {"trained_target_mean", true, kTargets, LogsTargets},
      {"eval_auc", true, kPeriodic, EvaluatesPeriodically},
  };
  return fields;
}

namespace {

// Checks an objective metric against the summary.json fields: a known name
// (eval_mean, a study metric, is the field eval.mean) that holds a number.
// Returns the field. Throws through `objective` (its key "metric") otherwise.
const SummaryField& ObjectiveField(const TomlTable& objective, const std::string& metric) {
  std::vector<std::string> numbers = {"eval_mean"};
  for (const SummaryField& f : RunSummaryFields()) {
    if (f.number) numbers.emplace_back(f.name);
  }
  std::string allowed = "a number a run writes into summary.json: ";
  for (size_t i = 0; i < numbers.size(); ++i) allowed += (i ? ", " : "") + numbers[i];
  if (IsCensoredMetric(metric)) {
    objective.Fail("metric",
                   "'" + metric + "' is a time to a threshold, undefined for runs that "
                   "never reach it, so it cannot rank trials",
                   allowed);
  }
  const std::string path = metric == "eval_mean" ? "eval.mean" : metric;
  const auto& fields = RunSummaryFields();
  const auto it = std::find_if(fields.begin(), fields.end(),
                               [&](const SummaryField& f) { return path == f.name; });
  if (it == fields.end()) {
    const std::string near = NearestKey(metric, numbers);
    objective.Fail("metric", UnknownMetric(metric, near), allowed);
  }
  if (!it->number) {
    // A table: suggest its mean where it has one (eval.mean), else its first number.
    std::string inside;
    for (const std::string& n : numbers) {
      if (n.rfind(path + ".", 0) != 0) continue;
      if (inside.empty() || n == path + ".mean") inside = n;
    }
    objective.Fail("metric",
                   "'" + metric + "' is not a number but a " +
                       (inside.empty() ? std::string("string") : "table") + " of summary.json" +
                       (inside.empty() ? "" : "; did you mean '" + inside + "'?"),
                   allowed);
  }
  return *it;
}

}  // namespace

// ---------------------------------------------------------------------------
// Space files.

const char* SearchKindName(SearchKey::Kind kind) {
  switch (kind) {
    case SearchKey::Kind::kChoice: return "choice";
    case SearchKey::Kind::kUniform: return "uniform";
    case SearchKey::Kind::kLogUniform: return "log_uniform";
    case SearchKey::Kind::kInteger: return "integer";
  }
  return "";
}

std::string TrialId(size_t trial, size_t trials) {
  int width = 3;
  for (size_t n = trials > 0 ? trials - 1 : 0; n >= 1000; n /= 10) ++width;
  char buf[32];
  std::snprintf(buf, sizeof buf, "t%0*zu", width, trial);
  return buf;
}

namespace {

// The comment line that records a --trials override in a space's text().
std::string TrialsLine(size_t trials) {
  return "# [tune] trials = " + std::to_string(trials) + " (--trials)\n";
}

}  // namespace

std::optional<size_t> TuneSpace::TrialsOfCopy(const std::string& copy) const {
  if (copy == plain_text_) return file_trials_;
  if (copy.size() <= plain_text_.size() || copy.compare(0, plain_text_.size(), plain_text_) != 0) {
    return std::nullopt;
  }
  const std::string rest = copy.substr(plain_text_.size());
  size_t n = 0;
  const char* digits = rest.c_str() + std::string("# [tune] trials = ").size();
  if (rest.rfind("# [tune] trials = ", 0) != 0 ||
      std::from_chars(digits, rest.c_str() + rest.size(), n).ec != std::errc() ||
      rest != TrialsLine(n)) {
    return std::nullopt;
  }
  return n;
}

namespace {

// The required integer `key` of `tune`, in `range`.
int64_t RequireInt(const TomlTable& tune, const std::string& key, const Range& range,
                   const std::string& allowed) {
  std::optional<int64_t> v = tune.GetInt(key, range);
  if (!v) tune.Fail(key, "missing (required)", allowed);
  return *v;
}

// The rungs of the schedule, refused through tune.rungs where HalvingRungs
// refuses them.
std::vector<Rung> ScheduleRungs(const TomlTable& tune, size_t trials, int64_t eta,
                                int64_t rungs, int64_t steps) {
  try {
    return HalvingRungs(trials, steps, static_cast<size_t>(rungs), eta);
  } catch (const Error& e) {
    tune.Fail("rungs",
              std::to_string(rungs) + " rungs with trials = " + std::to_string(trials) +
                  ", eta = " + std::to_string(eta) + " and steps = " + std::to_string(steps) +
                  ": " + e.what(),
              "rungs, trials, eta and steps with trials >= eta^(rungs - 1) and "
              "steps / eta^(rungs - 1) >= 1 (every rung trains a trial with a budget >= 1)");
  }
}

// The required seed list `key` of `tune`.
std::vector<int64_t> RequireSeeds(const TomlTable& tune, const std::string& key, size_t min_size) {
  if (!tune.Has(key)) tune.Fail(key, "missing (required)", "a list of distinct integers >= 0");
  return RequireDistinctSeeds(tune, key, min_size);
}

// Refuses a held-out seed that is also a tuning or a last-rung seed.
void RefuseHeldoutOverlap(const TomlTable& tune, const std::vector<int64_t>& heldout,
                          const std::vector<int64_t>& tuning,
                          const std::vector<int64_t>& last_rung) {
  for (const bool last : {false, true}) {
    const std::vector<int64_t>& seen = last ? last_rung : tuning;
    const std::string key = last ? "last_rung_seeds" : "tuning_seeds";
    for (int64_t v : heldout) {
      if (std::find(seen.begin(), seen.end(), v) == seen.end()) continue;
      tune.Fail("heldout_seeds",
                "seed " + std::to_string(v) + " is also a " +
                    (last ? "last-rung seed" : "tuning seed") + " (" + tune.Where(key) +
                    "): a held-out evaluation must use seeds that tuning never saw",
                "seeds disjoint from 'tune.tuning_seeds' and 'tune.last_rung_seeds'");
    }
  }
}

// A key that [set], an extra setting or [space] names: a run config key,
// and neither run.seed nor the budget key.
void CheckSpaceKey(const Schema& schema, const std::string& budget_key, const std::string& key,
                   const std::string& where, const std::string& shown) {
  RequireRunConfigKey(schema, key, where, shown, "unknown config key '" + key + "'");
  if (key == "run.seed") {
    ThrowKeyError(where, shown, "run.seed is set from 'tune.tuning_seeds' and 'tune.heldout_seeds'",
                  "any run config key but run.seed and the budget key");
  }
  if (key == budget_key) {
    ThrowKeyError(where, shown,
                  "the budget key '" + key + "' is set by successive halving (see 'tune.steps')",
                  "any run config key but run.seed and the budget key");
  }
}

constexpr char kDistributionAllowed[] =
    "KEY = { choice = [v1, v2, ...] }, { uniform = [low, high] }, "
    "{ log_uniform = [low, high] } (0 < low) or { integer = [low, high] } (inclusive)";

// The searched key and the kind of distribution of a [space] leaf
// KEY.<distribution>, without its values.
SearchKey SearchKeyOf(const TomlTable::Leaf& leaf, const std::string& shown) {
  const size_t dot = leaf.key.rfind('.');
  const std::string dist = dot == std::string::npos ? "" : leaf.key.substr(dot + 1);
  SearchKey k;
  if (dist == "choice") {
    k.kind = SearchKey::Kind::kChoice;
  } else if (dist == "uniform") {
    k.kind = SearchKey::Kind::kUniform;
  } else if (dist == "log_uniform") {
    k.kind = SearchKey::Kind::kLogUniform;
  } else if (dist == "integer") {
    k.kind = SearchKey::Kind::kInteger;
  } else {
    ThrowKeyError(leaf.where, shown, "not a distribution ('" + dist + "')", kDistributionAllowed);
  }
  k.key = leaf.key.substr(0, dot);
  k.where = leaf.where;
  return k;
}

// Reads the choices or the bounds of `k` from its leaf, each checked as a
// value of the config key.
void ReadDistribution(const TomlTable::Leaf& leaf, const std::string& shown, SearchKey& k) {
  BoundRunConfig one;
  if (k.kind == SearchKey::Kind::kChoice) {
    const toml::array* a = leaf.node->as_array();
    if (!a || a->empty()) {
      ThrowKeyError(leaf.where, shown, DescribeTomlValue(*leaf.node) + " is not a non-empty list",
                    "a non-empty list of distinct values, e.g. [32, 64, 128]");
    }
    for (size_t i = 0; i < a->size(); ++i) {
      std::string text = TomlValueText(*a->get(i), leaf.where, shown + "[" + std::to_string(i) + "]");
      if (std::find(k.choices.begin(), k.choices.end(), text) != k.choices.end()) {
        ThrowKeyError(leaf.where, shown, "the list has " + text + " twice",
                      "a non-empty list of distinct values");
      }
      one.schema().SetFromText(k.key, text, leaf.where);
      k.choices.push_back(std::move(text));
    }
  } else if (k.kind == SearchKey::Kind::kInteger) {
    std::vector<int64_t> b = ReadTomlIntList(*leaf.node, leaf.where, shown, Range::Any(), 2, 2);
    if (b[0] >= b[1]) {
      ThrowKeyError(leaf.where, shown,
                    "[" + std::to_string(b[0]) + ", " + std::to_string(b[1]) +
                        "] is not an interval with low < high",
                    "[low, high] with low < high (both included)");
    }
    k.int_low = b[0];
    k.int_high = b[1];
    one.schema().SetFromText(k.key, std::to_string(b[0]), leaf.where);
    one.schema().SetFromText(k.key, std::to_string(b[1]), leaf.where);
  } else {
    std::vector<double> b =
        ReadTomlDoubleList(*leaf.node, leaf.where, shown, Range::Any(), 2, 2);
    const bool log = k.kind == SearchKey::Kind::kLogUniform;
    if (b[0] >= b[1] || (log && b[0] <= 0)) {
      ThrowKeyError(leaf.where, shown,
                    "[" + FormatDouble(b[0]) + ", " + FormatDouble(b[1]) +
                        "] is not an interval with " + (log ? "0 < low < high" : "low < high"),
                    log ? "[low, high] with 0 < low < high" : "[low, high] with low < high");
    }
    k.low = b[0];
    k.high = b[1];
    one.schema().SetFromText(k.key, FormatDouble(b[0]), leaf.where);
    one.schema().SetFromText(k.key, FormatDouble(b[1]), leaf.where);
  }
}

}  // namespace

TuneSpace TuneSpace::Load(const fs::path& file, const std::vector<SpaceSetting>& extra,
                          std::optional<size_t> trials) {
  const TomlDoc doc = TomlDoc::Load(file, "space file");
  const TomlTable root = doc.Root();
  root.AllowKeys({"tune", "objective", "set", "space"});
  const TomlTable tune = root.RequireTable("tune");
  const TomlTable objective = root.RequireTable("objective");
  const std::optional<TomlTable> set_table = root.GetTable("set");
  const TomlTable space = root.RequireTable("space");

  TuneSpace s;
  s.file_ = file;
  s.text_ = ReadFile(file);
  s.ReadTune(tune, trials);
  s.ReadSeeds(tune);

  // [objective]
  objective.AllowKeys({"metric", "direction", "aggregate", "solve_threshold"});
  s.metric_ = objective.RequireString("metric");
  const SummaryField& objective_field = ObjectiveField(objective, s.metric_);
  s.maximize_ = objective.RequireString("direction", {"maximize", "minimize"}) == "maximize";
  s.aggregate_ = objective.GetString("aggregate", {"mean", "median", "iqm", "solve_rate"})
                     .value_or("mean");
  s.ReadSolveThreshold(objective);

  BoundRunConfig probe;
  s.ReadSettings(set_table, extra, probe.schema());
  s.plain_text_ = s.text_;
  if (s.trials_ != s.file_trials_) s.text_ += TrialsLine(s.trials_);
  s.ReadSpace(space, probe.schema());
  RefuseMoreTrialsThanConfigs(tune, s.trials_, s.keys_);

  // The base's value of each searched key: the base trial's row, and the
  // preset when the held-out seeds keep the base.
  {
    BoundRunConfig bound;
    s.ApplyBaseAndSet(bound.schema());
    for (const SearchKey& k : s.keys_) s.base_values_.push_back(bound.schema().ValueText(k.key));
  }
  s.CheckTrialConfigs(objective, objective_field);
  return s;
}

void TuneSpace::ReadSolveThreshold(const TomlTable& objective) {
  const std::optional<double> threshold = objective.GetDouble("solve_threshold");
  if (aggregate_ != "solve_rate") {
    if (threshold) {
      objective.Fail("solve_threshold",
                     "is only read with aggregate = \"solve_rate\"; this objective's "
                     "aggregate is \"" + aggregate_ + "\"",
                     "remove it, or set aggregate = \"solve_rate\"");
    }
    return;
  }
  if (!maximize_) {
    objective.Fail("direction",
                   "\"minimize\" with aggregate = \"solve_rate\": a solve rate counts "
                   "the seeds whose " + metric_ + " reaches solve_threshold, the higher the "
                   "better",
                   "\"maximize\"");
  }
  if (threshold) solve_threshold_ = *threshold;
}

double TuneSpace::Score(const std::vector<double>& values) const {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double v : values) {
    if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
  }
  if (aggregate_ == "median") return Median(values);
  if (aggregate_ == "iqm") return InterquartileMean(values);
  if (aggregate_ == "solve_rate") {
    size_t solved = 0;
    for (double v : values) solved += v >= solve_threshold_ ? 1 : 0;
    return static_cast<double>(solved) / static_cast<double>(values.size());
  }
  return Mean(values);
}

double TuneSpace::TieBreak(const std::vector<double>& values) const {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double v : values) {
    if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
  }
  return Mean(values);
}

void TuneSpace::ReadTune(const TomlTable& tune, std::optional<size_t> trials) {
  tune.AllowKeys({"name", "base", "seed", "trials", "eta", "rungs", "steps", "budget_key",
                  "tuning_seeds", "last_rung_seeds", "heldout_seeds", "base_trial"});
  name_ = tune.RequireString("name");
  RequirePlainName(tune, "name", name_, QuoteToml(name_));
  base_as_written_ = tune.RequireString("base");
  base_text_ = ReadFile(RequireFileBeside(tune, "base", base_as_written_, file_,
                                          "a run config file, relative to the space file"));
  seed_ = static_cast<uint64_t>(tune.GetInt("seed", Range::AtLeast(0)).value_or(0));
  file_trials_ =
      static_cast<size_t>(RequireInt(tune, "trials", Range::AtLeast(1), "an integer >= 1"));
  trials_ = trials.value_or(file_trials_);
  if (trials_ < 1) throw Error("--trials 0: allowed: an integer >= 1");
  base_trial_ = tune.GetBool("base_trial").value_or(false);
  eta_ = tune.GetInt("eta", Range::Closed(2, 1000)).value_or(3);
  const int64_t rungs = RequireInt(tune, "rungs", Range::AtLeast(1), "an integer >= 1");
  const int64_t steps = RequireInt(tune, "steps", Range::AtLeast(1), "an integer >= 1");
  budget_key_ = tune.GetString("budget_key", {"dqn.total_steps", "dqn.episodes",
                                              "tabular.episodes"})
                    .value_or("dqn.total_steps");
  rungs_ = ScheduleRungs(tune, trials_, eta_, rungs, steps);
}

void TuneSpace::ReadSeeds(const TomlTable& tune) {
  tuning_seeds_ = RequireSeeds(tune, "tuning_seeds", 1);
  if (tune.Has("last_rung_seeds")) last_rung_seeds_ = RequireSeeds(tune, "last_rung_seeds", 1);
  heldout_seeds_ = RequireSeeds(tune, "heldout_seeds", 0);
  RefuseHeldoutOverlap(tune, heldout_seeds_, tuning_seeds_, last_rung_seeds_);
}

void TuneSpace::ReadSettings(const std::optional<TomlTable>& set_table,
                             const std::vector<SpaceSetting>& extra, const Schema& schema) {
  if (set_table) {
    for (const TomlTable::Leaf& leaf : set_table->Leaves()) {
      CheckSpaceKey(schema, budget_key_, leaf.key, leaf.where, "set." + leaf.key);
      settings_.emplace_back(leaf.key, TomlValueText(*leaf.node, leaf.where, leaf.key));
      setting_where_.push_back(leaf.where);
    }
  }
  for (const SpaceSetting& e : extra) {
    CheckSpaceKey(schema, budget_key_, e.key, e.where, e.key);
    text_ += "# [set] " + e.key + " = " + e.text + " (" + e.where + ")\n";
    auto it = std::find_if(settings_.begin(), settings_.end(),
                           [&](const auto& kv) { return kv.first == e.key; });
    if (it == settings_.end()) {
      settings_.emplace_back(e.key, e.text);
      setting_where_.push_back(e.where);
    } else {
      it->second = e.text;
      setting_where_[it - settings_.begin()] = e.where;
    }
  }
}

void TuneSpace::ReadSpace(const TomlTable& space, const Schema& schema) {
  for (const TomlTable::Leaf& leaf : space.Leaves()) {
    const std::string shown = "space." + leaf.key;
    SearchKey k = SearchKeyOf(leaf, shown);
    CheckSpaceKey(schema, budget_key_, k.key, leaf.where, shown);
    for (const SearchKey& other : keys_) {
      if (other.key == k.key) {
        ThrowKeyError(leaf.where, shown,
                      "'" + k.key + "' is searched twice (also at " + other.where + ")",
                      "one distribution per key");
      }
    }
    for (size_t i = 0; i < settings_.size(); ++i) {
      if (settings_[i].first == k.key) {
        ThrowKeyError(leaf.where, shown,
                      "'" + k.key + "' is also set in [set] (" + setting_where_[i] + ")",
                      "a key either searched or set, not both");
      }
    }
    ReadDistribution(leaf, shown, k);
    keys_.push_back(std::move(k));
  }
  if (keys_.empty()) {
    ThrowKeyError(space.Where(), "space", "no key to search", kDistributionAllowed);
  }
}

void TuneSpace::CheckTrialConfigs(const TomlTable& objective,
                                  const SummaryField& objective_field) const {
  // Every trial's config, and the base's at the full budget, built and
  // finalized now, so that a bad combination, or an objective that some
  // trial's runs would not write, is reported before anything runs.
  for (size_t t = 0; t <= trials_; ++t) {
    const bool is_base = t == trials_;
    const std::string which = is_base ? std::string("the base config")
                                      : "trial " + TrialId(t, trials_) + " (" +
                                            TrialInlineTable(t) + ")";
    BoundRunConfig bound;
    try {
      Bind(is_base ? std::vector<std::string>{} : Sample(t), rungs_.back().budget, bound);
    } catch (const NumericalError&) {
      throw;
    } catch (const Error& e) {
      throw Error(file_.string() + ", " + which + ": " + e.what());
    }
    const RunConfig& c = bound.config();
    if (!objective_field.written(c)) {
      std::string written;
      for (const SummaryField& field : RunSummaryFields()) {
        if (field.number && field.written(c)) written += (written.empty() ? "" : ", ") + std::string(field.name);
      }
      objective.Fail("metric",
                     "'" + metric_ + "' is not in the summary.json of a run of " + which +
                         ", a run.algo = \"" + c.algo + "\" run: a run writes it only with " +
                         objective_field.when,
                     "a number these runs write: " + written);
    }
  }
}

const std::vector<int64_t>& TuneSpace::RungSeeds(size_t k) const {
  QPOLE_CHECK_LT(k, rungs_.size());
  return k + 1 == rungs_.size() && !last_rung_seeds_.empty() ? last_rung_seeds_ : tuning_seeds_;
}

std::string TuneSpace::TrialName(size_t trial) const {
  QPOLE_CHECK_LT(trial, candidates());
  return trial == trials_ ? "base" : TrialId(trial, trials_);
}

std::vector<std::string> TuneSpace::Sample(size_t trial) const {
  if (base_trial_ && trial == trials_) return base_values_;
  const std::array<uint64_t, 2> key = {1, trial};
  Pcg64 rng(SeedSequence(seed_, key));
  std::vector<std::string> values;
  for (const SearchKey& k : keys_) {
    switch (k.kind) {
      case SearchKey::Kind::kChoice:
        values.push_back(k.choices[rng.UniformInt(k.choices.size())]);
        break;
      case SearchKey::Kind::kInteger: {
        const uint64_t span = static_cast<uint64_t>(k.int_high - k.int_low) + 1;
        values.push_back(std::to_string(k.int_low + static_cast<int64_t>(rng.UniformInt(span))));
        break;
      }
      case SearchKey::Kind::kUniform: {
        const double v = std::clamp(rng.Uniform(k.low, k.high), k.low, k.high);
        values.push_back(FormatDouble(Round4(v, k.low, k.high)));
        break;
      }
      case SearchKey::Kind::kLogUniform: {
        const double lo = Log(k.low), hi = Log(k.high);
        const double v = std::clamp(Exp(lo + (hi - lo) * rng.NextDouble()), k.low, k.high);
        values.push_back(FormatDouble(Round4(v, k.low, k.high)));
        break;
      }
    }
  }
  return values;
}

std::string TuneSpace::TrialInlineTable(size_t trial) const {
  if (base_trial_ && trial == trials_) return "";
  const std::vector<std::string> values = Sample(trial);
  std::string s;
  for (size_t i = 0; i < keys_.size(); ++i) {
    s += (i ? ", " : "") + QuoteToml(keys_[i].key) + " = " + values[i];
  }
  return s;
}

void TuneSpace::ApplyBaseAndSet(Schema& schema) const {
  schema.ApplyToml(base_text_, (file_.parent_path() / base_as_written_).lexically_normal().string());
  for (size_t i = 0; i < settings_.size(); ++i) {
    schema.SetFromText(settings_[i].first, settings_[i].second, setting_where_[i]);
  }
}

void TuneSpace::Bind(const std::vector<std::string>& values, int64_t budget,
                     BoundRunConfig& bound) const {
  Schema& schema = bound.schema();
  ApplyBaseAndSet(schema);
  for (size_t i = 0; i < values.size(); ++i) {
    schema.SetFromText(keys_[i].key, values[i], keys_[i].where);
  }
  schema.SetFromText(budget_key_, std::to_string(budget), file_.string() + " (tune.steps)");
  schema.SetFromText("run.seed", "0");
  bound.Finalize();
}

std::string TuneSpace::ResolvedConfig(const std::vector<std::string>& values,
                                      int64_t budget) const {
  BoundRunConfig bound;
  Bind(values, budget, bound);
  return bound.ResolvedToml();
}

}  // namespace qpole
