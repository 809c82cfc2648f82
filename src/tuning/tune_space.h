// Space files of qpole tune: reading and checking one, and drawing its
// trials. A space file (TOML: [tune], [objective], [set], [space]) names a
// base run config, the successive-halving schedule (tuning/
// successive_halving.h), the seeds, the objective and the keys searched;
// docs/tuning.md describes its format. TuneSpace::Load checks all of it
// before anything runs, and a trial's values depend only on the space's
// seed, the trial's index and the [space] table, never on the other trials
// or on the number of threads.
#ifndef QPOLE_TUNING_TUNE_SPACE_H_
#define QPOLE_TUNING_TUNE_SPACE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tuning/successive_halving.h"

namespace qpole {

class Schema;          // config/schema.h
class TomlTable;       // config/toml_doc.h
struct RunConfig;      // run/run_config.h
class BoundRunConfig;  // run/run_config.h

// A config key added to a space's [set] by its caller (a point of a tuned
// study, jobs/tune_study.h): applied after the file's [set], replacing
// a key it sets.
struct SpaceSetting {
  std::string key, text;  // dotted config key and its TOML text
  std::string where;      // "FILE:LINE" for messages
};

// One searched key.
struct SearchKey {
  enum class Kind { kChoice, kUniform, kLogUniform, kInteger };
  std::string key;  // dotted config key
  Kind kind = Kind::kChoice;
  std::vector<std::string> choices;  // kChoice: each value's TOML text
  double low = 0, high = 0;          // kUniform, kLogUniform: [low, high]
  int64_t int_low = 0, int_high = 0; // kInteger: [int_low, int_high]
  std::string where;                 // "FILE:LINE" of its distribution
};

// The name a study's metrics list gives an objective metric ("eval.mean"
// is the study metric "eval_mean"; others are the same).
std::string TuneStudyMetric(const std::string& metric);

// A field that a finished run writes into its summary.json (run/run.h
// writes them, and ReadRunSummary adds eval_auc), as an objective may name
// it: the check of a space's metric before anything runs.
struct SummaryField {
  const char* name;  // dotted path: "eval.mean", "eval_final.mean", "q_bias"
  bool number;       // false: a string or a table ("algo", "eval")
  const char* when;  // when a run writes it, for messages ("" : always)
  bool (*written)(const RunConfig& config);  // whether a run of `config` does
};
// Every field, in summary.json's order.
const std::vector<SummaryField>& RunSummaryFields();

// "choice", "uniform", "log_uniform", "integer".
const char* SearchKindName(SearchKey::Kind kind);

// "t007" (at least three digits; more when `trials` needs them).
std::string TrialId(size_t trial, size_t trials);

class TuneSpace {
 public:
  // Reads and validates a space file and its base config: every key, every
  // bound and every choice is checked against the run config's schema, and
  // every trial's config is built and finalized. Throws Error naming
  // FILE:LINE, the key, the value and what is allowed for: invalid TOML, an
  // unknown table or key, a missing base or a base that does not exist, a
  // bad distribution (not exactly one of choice / uniform / log_uniform /
  // integer, empty or repeated choices, low >= high, log_uniform low <= 0),
  // a searched key given twice, or also in [set], or run.seed or the budget
  // key searched or set, a seed listed twice, held-out seeds that overlap the
  // tuning seeds or the last rung's, an objective metric that is unknown
  // (with the nearest name), censored (a time to a threshold), not a number
  // (a table such as "eval") or not written by some trial's runs (RunSummaryFields:
  // eval_final.mean of a tabular run), a schedule that leaves a rung empty
  // (HalvingRungs), objective.solve_threshold without aggregate
  // "solve_rate", "solve_rate" with direction "minimize", more trials than
  // the space has distinct configs when
  // no key is continuous, or a value some trial's config does not accept.
  // `extra` is added to [set] and
  // checked the same way (a searched, budget or run.seed key is refused); it
  // is recorded in text(), so a tuning directory of other extras is refused.
  // `trials`, where given, replaces tune.trials (qpole tune --trials); when
  // it differs from the file's, text() records it in a comment line.
  static TuneSpace Load(const std::filesystem::path& file,
                        const std::vector<SpaceSetting>& extra = {},
                        std::optional<size_t> trials = std::nullopt);

  // The trial count of a tuning directory's space.toml `copy` when it is this
  // space's text() with the same extras and another --trials (or none), so
  // that the tuning can be extended; nullopt for any other text.
  std::optional<size_t> TrialsOfCopy(const std::string& copy) const;

  const std::filesystem::path& file() const { return file_; }
  // The file's bytes, then a comment line per `extra` setting, then one for
  // a --trials other than the file's.
  const std::string& text() const { return text_; }
  const std::string& name() const { return name_; }
  const std::string& base_as_written() const { return base_as_written_; }
  const std::string& base_text() const { return base_text_; }
  uint64_t seed() const { return seed_; }
  // Configs drawn at random (tune.trials).
  size_t trials() const { return trials_; }
  // Every trial: trials(), plus the base when base_trial is set.
  size_t candidates() const { return trials_ + (base_trial_ ? 1 : 0); }
  bool base_trial() const { return base_trial_; }
  // "t007", or "base" for the base trial. REQUIRES: trial < candidates().
  std::string TrialName(size_t trial) const;
  int64_t eta() const { return eta_; }
  const std::string& budget_key() const { return budget_key_; }
  const std::vector<Rung>& rungs() const { return rungs_; }
  const std::vector<int64_t>& tuning_seeds() const { return tuning_seeds_; }
  // tune.last_rung_seeds as written; empty when the file does not set it.
  const std::vector<int64_t>& last_rung_seeds() const { return last_rung_seeds_; }
  // The seeds rung k trains on: last_rung_seeds for the last rung when set,
  // else tuning_seeds. REQUIRES: k < rungs().size().
  const std::vector<int64_t>& RungSeeds(size_t k) const;
  const std::vector<int64_t>& heldout_seeds() const { return heldout_seeds_; }
  const std::string& metric() const { return metric_; }
  bool maximize() const { return maximize_; }
  // "mean", "median", "iqm" or "solve_rate" (objective.aggregate).
  const std::string& aggregate() const { return aggregate_; }
  // objective.solve_threshold: the metric a seed must reach to count as
  // solved under aggregate "solve_rate" (default 475, CartPole-v1's reward
  // threshold); unused by the other aggregates.
  double solve_threshold() const { return solve_threshold_; }
  // The objective of one trial from its metric on each seed: the aggregate
  // of `values` (solve_rate: the fraction of them >= solve_threshold); NaN
  // when `values` is empty or holds a NaN (a failed run).
  double Score(const std::vector<double>& values) const;
  // Whether trials with equal Score are ranked by TieBreak (solve_rate:
  // by the mean), and that second key: the mean of `values`, NaN as Score.
  bool has_tie_break() const { return aggregate_ == "solve_rate"; }
  double TieBreak(const std::vector<double>& values) const;
  // [set] as (key, TOML text), in file order.
  const std::vector<std::pair<std::string, std::string>>& settings() const {
    return settings_;
  }
  const std::vector<SearchKey>& keys() const { return keys_; }

  // Trial `trial`'s value of each key (TOML text, keys() order), drawn from
  // Pcg64(SeedSequence(seed(), {1, trial})) (core/random.h), one value per
  // key in order (docs/tuning.md gives each distribution's draw); floats
  // rounded to 4 significant digits, kept inside [low, high]. The base
  // trial's are the base config's (after [set]).
  std::vector<std::string> Sample(size_t trial) const;
  // The base config's value of each key (after [set]), with or without
  // base_trial: the preset a tuning keeps when its winner falls short of the
  // base on the held-out seeds (tuning/tune.h).
  const std::vector<std::string>& base_values() const { return base_values_; }
  // Trial `trial`'s values as a TOML inline table's body:
  // "\"dqn.learning_rate\" = 0.001, ..."; empty for the base trial, which
  // runs the base config as it is.
  std::string TrialInlineTable(size_t trial) const;
  // The resolved config (BoundRunConfig::ResolvedToml) of the base with
  // [set], `values` (keys() order; empty: the base's own values) and the
  // budget `budget`, run.seed 0.
  std::string ResolvedConfig(const std::vector<std::string>& values, int64_t budget) const;

 private:
  TuneSpace() = default;
  // The steps of Load, in its order; each reads one part of the file into
  // this space and throws Load's errors for that part.
  void ReadTune(const TomlTable& tune, std::optional<size_t> trials);
  void ReadSeeds(const TomlTable& tune);
  void ReadSolveThreshold(const TomlTable& objective);
  void ReadSettings(const std::optional<TomlTable>& set_table,
                    const std::vector<SpaceSetting>& extra, const Schema& schema);
  void ReadSpace(const TomlTable& space, const Schema& schema);
  void CheckTrialConfigs(const TomlTable& objective, const SummaryField& objective_field) const;
  // Applies the base config and then [set] to `schema`.
  void ApplyBaseAndSet(Schema& schema) const;
  // Binds ResolvedConfig's config into `bound` and finalizes it.
  void Bind(const std::vector<std::string>& values, int64_t budget, BoundRunConfig& bound) const;
  std::filesystem::path file_;
  std::string plain_text_;  // text_ without the --trials line
  size_t file_trials_ = 0;   // tune.trials as the file writes it
  std::string text_, name_, base_as_written_, base_text_, budget_key_, metric_, aggregate_;
  uint64_t seed_ = 0;
  size_t trials_ = 0;
  bool base_trial_ = false;
  std::vector<std::string> base_values_;  // the base's value of each key
  int64_t eta_ = 3;
  std::vector<Rung> rungs_;
  std::vector<int64_t> tuning_seeds_, last_rung_seeds_, heldout_seeds_;
  bool maximize_ = true;
  double solve_threshold_ = 475.0;
  std::vector<std::pair<std::string, std::string>> settings_;
  std::vector<std::string> setting_where_;
  std::vector<SearchKey> keys_;
};

}  // namespace qpole

#endif  // QPOLE_TUNING_TUNE_SPACE_H_
