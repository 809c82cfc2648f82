// A study: one base run config, a grid of config values and a number of
// seeds; every (grid point, seed) pair is one training run.
//
// A study file is TOML:
//
//   [study]
//   name = "tabular_alpha"            # [A-Za-z0-9_.-]+; names the default --out
//   description = "..."               # one line, shown in the report
//   base = "../seed/tabular.toml"     # run config, relative to the study file
//   seed = 1                          # the study seed (default 0)
//   seeds = 10                        # seed count; or seed_list = [0, 1, 2]
//   quick_seeds = 2                   # seed count of --quick (default min(seeds, 2))
//   metrics = ["final_avg_return"]    # optional; default StandardMetrics()
//   keep_checkpoints = false          # delete each finished run's checkpoint.bin
//                                     # (default true; a tabular one is 16 MB)
//   sequential = false                # --decide runs it at its first look only
//                                     # (fixed seeds; default true), for studies
//                                     # whose runs cost too much for more looks
//   tune = "../tune/ablation.toml"    # tune every point first, on this space file
//                                     # (jobs/tune_study.h); its runs then
//                                     # use their point's best values
//   on_request = true                 # reproduce runs it only when --only names it
//                                     # (default false)
//
//   [set]                             # config keys applied to every run
//   output.figures = false
//
//   [axes]                            # the grid: dotted config key = values
//   "tabular.alpha" = [0.01, 0.1, 0.5]
//   "tabular.bins" = [[10, 10, 10, 10], [20, 50, 20, 50]]
//
//   [quick]                           # config keys applied only with --quick
//   tabular.episodes = 300
//
//   [variants]                        # named points that are no product of
//   base = {}                         # axes (an ablation): name = { config
//   double = { "dqn.double_q" = "target" }  # keys }, in file order
//   peer = { config = "../peers/rlzoo_dqn.toml" }  # `config`: this variant
//                                     # starts from another run config (a
//                                     # peer's) in place of `base`
//
// Keys may be quoted ("tabular.alpha") or dotted (tabular.alpha); both name
// the same config key. Axes are taken in the order they appear in the file
// (toml++ sorts a table's keys, so the order comes from each value's source
// position); several axes make their Cartesian product, the first axis
// varying slowest (itertools.product order). A study without axes has one
// point. Each value is applied as TOML text through the run config's Schema,
// so it may be anything a config key takes (number, string, list).
//
// Variants form one more axis, named "variant" and taken before (slower
// than) every [axes] axis; its values are the variant names ([A-Za-z0-9_.-]+)
// and a point of variant v applies v's keys where an axis would apply its
// value. Its label part is the bare name ("rainbow", not variant="rainbow").
//
// The config of a run is built in this order: the base file (or its
// variant's `config`), then
// output.figures = false (so sweeps draw no per-run figures unless [set] turns
// them on), then [set], then [quick] (with --quick), then the point's variant
// keys and axis values, then run.seed. run.seed may not appear in [set], [quick] or [axes].
//
// Seeds. Runs are numbered seed-major: run index = seed_index * points +
// point, so adding seeds only appends runs. With `seeds = N` the run seed is
//   DeriveSeed(study_seed, {point, seed_index}) & (2^63 - 1)
// (core/random.h; the top bit is cleared because run.seed is a TOML integer),
// which depends only on the study seed, the point and the seed index: not on
// the thread count, the number of seeds or the order runs execute in. With
// `seed_list` the i-th seed of every point is seed_list[i], used verbatim
// (common random numbers across points).
#ifndef QPOLE_STUDIES_STUDY_H_
#define QPOLE_STUDIES_STUDY_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "run/run_config.h"

namespace qpole {

class TomlTable;  // config/toml_doc.h

// One grid axis: a config key and the values it takes.
struct StudyAxis {
  std::string key;                  // dotted config key, e.g. "tabular.alpha"
  std::vector<std::string> values;  // TOML text of each value: "0.5", "[20, 50]"
  // The variant axis (key kVariantAxis, values the quoted names): per value,
  // the (config key, TOML text) pairs it applies. Empty for a grid axis.
  std::vector<std::vector<std::pair<std::string, std::string>>> variant_settings;
  // The variant axis: per value, the run config it starts from in place of
  // the study's base (its `config` key: a peer's or another preset's
  // config, relative to the study file) and that file's text; empty paths
  // where it gives none.
  std::vector<std::filesystem::path> variant_config;
  std::vector<std::string> variant_config_text;
  bool is_variant() const { return !variant_settings.empty(); }
};

// The key of the axis that [variants] makes.
inline constexpr char kVariantAxis[] = "variant";

// One grid point: one value of each axis.
struct StudyPoint {
  size_t index = 0;                  // position in the product
  std::string id;                    // "p03" (at least two digits)
  std::vector<size_t> value_index;   // per axis, the index of its value
  std::vector<std::string> values;   // per axis, the value's TOML text
  std::string label;                 // "tabular.alpha=0.5, env.length=1.0"; "base" without axes
};

// One (point, seed) pair.
struct StudyRun {
  size_t index = 0;       // seed_index * points + point (for --index)
  size_t point = 0;
  size_t seed_index = 0;
  int64_t seed = 0;       // the run's run.seed
  std::string id;         // "p03-s007": the run directory's name; at least two
                          // digits of point and three of seed, more only past
                          // 100 points or 1,000 seeds, so adding seeds keeps ids
};

// How a study file is read.
struct StudyOptions {
  bool quick = false;  // apply [quick] and use quick_seeds
  int64_t seeds = 0;   // > 0: this many seeds instead of the file's (with
                       // seed_list: its first `seeds` entries)
};

// The metrics a study summarises by default, in report order:
// final_avg_return, best_avg_return, auc, eval_mean, episodes_to_195,
// episodes_to_475, env_steps_to_195, env_steps_to_475.
const std::vector<std::string>& StandardMetrics();

// The points of a product grid with axes of the given sizes, first axis
// slowest: for sizes {2, 3}, {0,0} {0,1} {0,2} {1,0} {1,1} {1,2}. No axes:
// one point with no coordinates. REQUIRES: every size >= 1.
std::vector<std::vector<size_t>> ExpandGrid(const std::vector<size_t>& sizes);

// run.seed of seed `seed_index` at point `point` of a study seeded with
// `study_seed` (see the file comment).
int64_t DeriveRunSeed(uint64_t study_seed, size_t point, size_t seed_index);

class Study {
 public:
  // Reads a study file and its base config and validates everything: every
  // point's config is built and finalized, so a bad key or value anywhere in
  // the grid is reported before any run starts. Throws Error naming the file
  // and the key for: invalid TOML, an unknown table or [study] key, a missing
  // name or base, a base file that does not exist, seeds = 0 (or neither
  // seeds nor seed_list), an empty axis, an unknown config key (suggesting
  // the nearest), a value a key does not accept, run.seed set by the study,
  // a metric name that looks like a typo of a standard one, or a variant
  // that is not an inline table or has an invalid name.
  static Study Load(const std::filesystem::path& file,
                    const StudyOptions& options = {});

  // This study with `seeds` seeds per point instead (its runs renumbered
  // seed-major, so the first seeds keep their runs and ids): one look of
  // seeds chosen by the data. REQUIRES: seeds >= 1, !uses_seed_list().
  Study WithSeeds(size_t seeds) const;

  const std::filesystem::path& file() const { return file_; }
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  // The base config's path: as written in the study file, and resolved
  // against the study file's directory.
  const std::string& base_as_written() const { return base_as_written_; }
  const std::filesystem::path& base() const { return base_; }
  uint64_t seed() const { return seed_; }
  bool quick() const { return quick_; }
  // Whether the seeds come from seed_list (verbatim) rather than DeriveRunSeed.
  bool uses_seed_list() const { return !seed_list_.empty(); }
  const std::vector<std::string>& metrics() const { return metrics_; }
  // false: a sweep deletes checkpoint.bin of each run it finishes (the run
  // can then no longer be evaluated or resumed).
  bool keep_checkpoints() const { return keep_checkpoints_; }
  // false: seeds chosen by the data (RunSweepLooks) stop at the first look.
  bool sequential() const { return sequential_; }
  // Whether the study's seeds are its own, not --decide's: a seed_list (run
  // verbatim), or a tuned study (its points' values come from tuning, which a
  // new look would not repeat). RunSweepLooks runs such a study once, at its
  // seeds; Load refuses a tuned study without 'sequential = false' and a
  // seed_list with 'sequential = true'.
  bool seeds_fixed() const { return uses_seed_list() || !tune_space_.empty(); }
  // [study] tune: the space file every point is tuned on, resolved against
  // the study file's directory (empty: none), and as written.
  const std::filesystem::path& tune_space() const { return tune_space_; }
  const std::string& tune_as_written() const { return tune_as_written_; }
  // Whether every point of a tuned study has its tuned values (always true
  // for a study without `tune`); RunSweep refuses a study for which not.
  bool tuned() const { return tune_space_.empty() || tuned_points_ == points_.size(); }
  // [study] on_request: reproduce skips it unless --only names it.
  bool on_request() const { return on_request_; }
  // The keys a point applies over [set]: its variant's keys, then its axis
  // values, as (key, TOML text, FILE:LINE).
  std::vector<std::vector<std::string>> PointSettings(size_t point) const;
  // Sets point `point`'s tuned values, applied after its variant and axis
  // keys, and rebuilds its PointConfig; Error (naming `source`) when the
  // config does not accept them. REQUIRES: tune_space() non-empty, point <
  // points().size(), set at most once per point.
  void SetTunedValues(size_t point, const std::vector<std::pair<std::string, std::string>>& values,
                      const std::string& source);

  // [set] (and, with --quick, [quick]) as (key, TOML text), in file order.
  const std::vector<std::pair<std::string, std::string>>& settings() const {
    return settings_;
  }
  const std::vector<StudyAxis>& axes() const { return axes_; }
  const std::vector<StudyPoint>& points() const { return points_; }
  size_t seeds() const { return seeds_; }
  // All points() * seeds() runs, ordered by index.
  const std::vector<StudyRun>& runs() const { return runs_; }

  // Builds the config of run `run_index` into `bound` (a freshly constructed
  // BoundRunConfig) and finalizes it. REQUIRES: run_index < runs().size().
  void BuildRunConfig(size_t run_index, BoundRunConfig& bound) const;
  // The resolved config of a point with run.seed = 0: what makes two studies
  // the same (see sweep.h).
  const std::string& PointConfig(size_t point) const {
    return point_configs_[point];
  }

 private:
  Study() = default;
  // The steps of Load that fill this study: [study] but its seeds and
  // metrics, the seeds (with `options`), and the settings of [set] or
  // [quick] (`table`), each checked against `schema`.
  void ReadStudy(const TomlTable& study);
  void ReadSeeds(const TomlTable& study, const StudyOptions& options);
  void ReadSettings(const std::optional<TomlTable>& table, const Schema& schema);
  void ApplyPoint(size_t point, BoundRunConfig& bound) const;
  // Point `point`'s resolved config with run.seed 0 (PointConfig), built and
  // finalized; Error names the file, the point and `context`.
  std::string ResolvePoint(size_t point, const std::string& context) const;
  // where_[id], or the study file when there is none.
  std::string WhereOf(const std::string& id) const;

  std::filesystem::path file_;
  std::string name_, description_, base_as_written_;
  std::filesystem::path base_;
  std::string base_text_;
  uint64_t seed_ = 0;
  bool quick_ = false;
  bool keep_checkpoints_ = true;
  bool sequential_ = true;
  bool on_request_ = false;
  std::filesystem::path tune_space_;
  std::string tune_as_written_;
  size_t tuned_points_ = 0;
  // Per point, its tuned values and where they came from.
  std::vector<std::vector<std::pair<std::string, std::string>>> tuned_values_;
  std::vector<std::string> tuned_source_;
  std::vector<int64_t> seed_list_;
  std::vector<std::string> metrics_;
  std::vector<std::pair<std::string, std::string>> settings_;
  // "FILE:LINE" of each value applied by ApplyPoint, for its messages:
  // settings_[i] at "s<i>", axis key k at "a<k>", setting j of variant v at
  // "v<v>.<j>".
  std::map<std::string, std::string> where_;
  std::vector<StudyAxis> axes_;
  std::vector<StudyPoint> points_;
  std::vector<std::string> point_configs_;
  size_t seeds_ = 0;
  std::vector<StudyRun> runs_;
};

}  // namespace qpole

#endif  // QPOLE_STUDIES_STUDY_H_
