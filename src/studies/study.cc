#include "studies/study.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <toml++/toml.h>

#include "config/schema.h"
#include "config/toml_doc.h"
#include "core/error.h"
#include "core/io.h"
#include "core/random.h"
#include "studies/loader_checks.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// A config key `leaf.key` given in table `table` ("set", "variants.a"):
// it must be a key of the run config's schema, and not run.seed.
void CheckConfigKey(const Schema& schema, const TomlTable::Leaf& leaf,
                    const std::string& table) {
  const std::string shown = table + "." + leaf.key;
  RequireRunConfigKey(schema, leaf.key, leaf.where, shown, "unknown key");
  if (leaf.key == "run.seed") {
    ThrowKeyError(leaf.where, shown,
                  "run.seed may not be set here: each run's seed is derived from "
                  "[study] seed (see 'seed' and 'seed_list')",
                  "any run config key but run.seed");
  }
}

// `prefix` and i in at least min_width digits, more only when count - 1 has
// more digits: so adding seeds below 10^min_width keeps every id (and so
// every run directory) as it was.
std::string PaddedIndex(char prefix, size_t i, size_t count, int min_width) {
  int digits = 1;
  for (size_t n = count > 0 ? count - 1 : 0; n >= 10 && digits < 20; n /= 10) ++digits;
  const int width = std::max(digits, min_width);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%0*zu", prefix, width, i);
  return buf;
}

}  // namespace

const std::vector<std::string>& StandardMetrics() {
  static const std::vector<std::string> metrics = {
      "final_avg_return", "best_avg_return",  "auc",
      "eval_mean",        "episodes_to_195",  "episodes_to_475",
      "env_steps_to_195", "env_steps_to_475"};
  return metrics;
}

std::vector<std::vector<size_t>> ExpandGrid(const std::vector<size_t>& sizes) {
  size_t total = 1;
  for (size_t s : sizes) {
    QPOLE_CHECK_GE(s, size_t{1});
    total *= s;
  }
  std::vector<std::vector<size_t>> points;
  points.reserve(total);
  std::vector<size_t> digit(sizes.size(), 0);
  for (size_t p = 0; p < total; ++p) {
    points.push_back(digit);
    for (size_t a = sizes.size(); a-- > 0;) {  // last axis fastest
      if (++digit[a] < sizes[a]) break;
      digit[a] = 0;
    }
  }
  return points;
}

int64_t DeriveRunSeed(uint64_t study_seed, size_t point, size_t seed_index) {
  const std::array<uint64_t, 2> path = {point, seed_index};
  return static_cast<int64_t>(DeriveSeed(study_seed, path) &
                              0x7fffffffffffffffULL);
}

namespace {

// [study] metrics, or StandardMetrics() where it has none.
std::vector<std::string> ReadMetrics(const TomlTable& study) {
  const auto metrics = study.GetStringList("metrics", 1);
  if (!metrics) return StandardMetrics();
  const auto& standard = StandardMetrics();
  std::string standard_list;
  for (const std::string& m : standard) standard_list += (standard_list.empty() ? "" : ", ") + m;
  std::vector<std::string> out;
  for (const std::string& v : *metrics) {
    if (std::find(standard.begin(), standard.end(), v) == standard.end()) {
      std::string near = NearestKey(v, standard);
      if (!near.empty() || v.empty()) {
        study.Fail("metrics", UnknownMetric(v, near),
                   standard_list + ", or a field of the runs' summary.json");
      }
      // Otherwise a field of the runs' summary.json (e.g. an algorithm's
      // own metric); aggregate checks that the runs have it.
    }
    if (std::find(out.begin(), out.end(), v) != out.end()) {
      study.Fail("metrics", "names '" + v + "' twice", "distinct metric names");
    }
    out.push_back(v);
  }
  return out;
}

// The variant axis of [variants]: each variant name = { keys }, in file
// order; no values where the table is empty. A variant's `config` is the
// run config it starts from (relative to `file`, the study file) instead of
// the study's base (refused in a `tuned` study). Records where each key is written in `where`
// (Study::where_).
StudyAxis ReadVariants(const TomlTable& variants, const Schema& schema, const fs::path& file,
                       bool tuned, std::map<std::string, std::string>& where) {
  StudyAxis axis{kVariantAxis, {}, {}, {}, {}};
  for (const auto& [name, node] : variants.Entries()) {
    RequirePlainName(variants, name, name, "'" + name + "'");
    if (!node->is_table()) {
      variants.Fail(name, DescribeTomlValue(*node) + " is not a table of config keys",
                    "a table of config keys, e.g. { \"dqn.n_step\" = 3 } ({} for none)");
    }
    const TomlTable keys = *variants.GetTable(name);
    std::vector<std::pair<std::string, std::string>> settings;
    fs::path config;
    std::string config_text;
    for (const TomlTable::Leaf& leaf : keys.Leaves()) {
      if (leaf.key == "config") {
        if (tuned) {
          keys.Fail("config", "a variant of a tuned study cannot start from its own config",
                    "no 'config' with study.tune: the space tunes the study's base");
        }
        config = RequireFileBeside(keys, "config", keys.RequireString("config"), file,
                                   "a run config file, relative to the study file");
        config_text = ReadFile(config);
        continue;
      }
      CheckConfigKey(schema, leaf, keys.path());
      where["v" + name + "." + std::to_string(settings.size())] = leaf.where;
      settings.emplace_back(leaf.key, TomlValueText(*leaf.node, leaf.where, leaf.key));
    }
    axis.values.push_back(QuoteToml(name));
    axis.variant_settings.push_back(std::move(settings));
    axis.variant_config.push_back(std::move(config));
    axis.variant_config_text.push_back(std::move(config_text));
  }
  return axis;
}

// Appends the axes of [axes] to `axes`, in file order, recording where each
// is written in `where` (Study::where_).
void ReadAxes(const TomlTable& axes_table, const Schema& schema, std::vector<StudyAxis>& axes,
              std::map<std::string, std::string>& where) {
  const std::string list_allowed = "a non-empty list of distinct values, e.g. [0.1, 0.5]";
  for (const TomlTable::Leaf& leaf : axes_table.Leaves()) {
    const std::string shown = "axes." + leaf.key;
    CheckConfigKey(schema, leaf, "axes");
    for (const StudyAxis& a : axes) {
      if (a.key == leaf.key) {
        ThrowKeyError(leaf.where, shown, "the axis is given twice", "each config key once");
      }
    }
    const toml::array* values = leaf.node->as_array();
    if (!values) {
      ThrowKeyError(leaf.where, shown, DescribeTomlValue(*leaf.node) + " is not a list of values",
                    list_allowed);
    }
    if (values->empty()) ThrowKeyError(leaf.where, shown, "the list is empty", list_allowed);
    StudyAxis axis{leaf.key, {}, {}, {}, {}};
    for (size_t i = 0; i < values->size(); ++i) {
      axis.values.push_back(
          TomlValueText(*values->get(i), leaf.where, shown + "[" + std::to_string(i) + "]"));
    }
    for (size_t i = 0; i < axis.values.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (axis.values[i] == axis.values[j]) {
          ThrowKeyError(leaf.where, shown, "the list has " + axis.values[i] + " twice",
                        list_allowed);
        }
      }
    }
    where["a" + leaf.key] = leaf.where;
    axes.push_back(std::move(axis));
  }
}

// The points of the grid of `axes` (ExpandGrid), with their ids and labels.
std::vector<StudyPoint> GridPoints(const std::vector<StudyAxis>& axes) {
  auto named_variant = [](const StudyAxis& axis, size_t i) {
    const std::string& quoted = axis.values[i];  // a ValidName: no escapes
    return quoted.substr(1, quoted.size() - 2);
  };
  std::vector<size_t> sizes;
  for (const StudyAxis& a : axes) sizes.push_back(a.values.size());
  std::vector<std::vector<size_t>> grid = ExpandGrid(sizes);
  std::vector<StudyPoint> points;
  for (size_t p = 0; p < grid.size(); ++p) {
    StudyPoint point;
    point.index = p;
    point.id = PaddedIndex('p', p, grid.size(), 2);
    point.value_index = grid[p];
    for (size_t a = 0; a < axes.size(); ++a) {
      const StudyAxis& axis = axes[a];
      point.values.push_back(axis.values[grid[p][a]]);
      point.label += a ? ", " : "";
      if (axis.is_variant()) {
        point.label += named_variant(axis, grid[p][a]);
      } else {
        point.label += axis.key + "=" + point.values.back();
      }
    }
    if (point.label.empty()) point.label = "base";
    points.push_back(std::move(point));
  }
  return points;
}

// The runs of `seeds` seeds at every point, seed-major (see study.h).
std::vector<StudyRun> SeedMajorRuns(const std::vector<StudyPoint>& points, size_t seeds,
                                    const std::vector<int64_t>& seed_list, uint64_t study_seed) {
  std::vector<StudyRun> runs;
  const size_t n_points = points.size();
  for (size_t si = 0; si < seeds; ++si) {
    for (size_t p = 0; p < n_points; ++p) {
      StudyRun r;
      r.index = si * n_points + p;
      r.point = p;
      r.seed_index = si;
      r.seed = seed_list.empty() ? DeriveRunSeed(study_seed, p, si) : seed_list[si];
      r.id = points[p].id + "-" + PaddedIndex('s', si, seeds, 3);
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

}  // namespace

Study Study::Load(const fs::path& file, const StudyOptions& options) {
  const TomlDoc doc = TomlDoc::Load(file, "study file");
  const TomlTable root = doc.Root();
  root.AllowKeys({"study", "set", "axes", "quick", "variants"});
  const std::optional<TomlTable> set_table = root.GetTable("set");
  const std::optional<TomlTable> quick_table = root.GetTable("quick");
  const std::optional<TomlTable> axes_table = root.GetTable("axes");
  const std::optional<TomlTable> variants_table = root.GetTable("variants");
  const TomlTable study = root.RequireTable("study");

  Study s;
  s.file_ = file;
  s.quick_ = options.quick;
  s.ReadStudy(study);
  s.ReadSeeds(study, options);
  s.metrics_ = ReadMetrics(study);

  // [set], [quick], [variants] and [axes]: keys checked against the run
  // config's schema.
  BoundRunConfig probe;
  const Schema& schema = probe.schema();
  s.ReadSettings(set_table, schema);
  if (options.quick) s.ReadSettings(quick_table, schema);
  if (variants_table) {
    StudyAxis axis = ReadVariants(*variants_table, schema, s.file_, !s.tune_space_.empty(), s.where_);
    if (!axis.values.empty()) s.axes_.push_back(std::move(axis));
  }
  if (axes_table) ReadAxes(*axes_table, schema, s.axes_, s.where_);

  s.points_ = GridPoints(s.axes_);
  s.tuned_values_.resize(s.points_.size());
  s.tuned_source_.resize(s.points_.size());
  // Every point is built and finalized now, so that a bad value is reported
  // before anything runs.
  for (size_t p = 0; p < s.points_.size(); ++p) s.point_configs_.push_back(s.ResolvePoint(p, ""));
  s.runs_ = SeedMajorRuns(s.points_, s.seeds_, s.seed_list_, s.seed_);
  return s;
}

Study Study::WithSeeds(size_t seeds) const {
  QPOLE_CHECK(seeds >= 1);
  QPOLE_CHECK(!uses_seed_list());
  Study s = *this;
  s.seeds_ = seeds;
  s.runs_ = SeedMajorRuns(s.points_, s.seeds_, s.seed_list_, s.seed_);
  return s;
}

void Study::ReadStudy(const TomlTable& study) {
  study.AllowKeys({"name", "description", "base", "seed", "seeds", "seed_list", "quick_seeds",
                   "metrics", "keep_checkpoints", "sequential", "tune", "on_request"});
  name_ = study.RequireString("name");
  RequirePlainName(study, "name", name_, QuoteToml(name_), " (it names the output directory)");
  description_ = study.GetString("description").value_or("");
  if (description_.find('\n') != std::string::npos) {
    study.Fail("description", "the text has a line break", "one line of text");
  }
  base_as_written_ = study.RequireString("base");
  base_ = RequireFileBeside(study, "base", base_as_written_, file_,
                            "a run config file, relative to the study file");
  base_text_ = ReadFile(base_);
  seed_ = static_cast<uint64_t>(study.GetInt("seed", Range::AtLeast(0)).value_or(0));
  keep_checkpoints_ = study.GetBool("keep_checkpoints").value_or(keep_checkpoints_);
  sequential_ = study.GetBool("sequential").value_or(sequential_);
  on_request_ = study.GetBool("on_request").value_or(false);
  if (std::optional<std::string> tune = study.GetString("tune")) {
    tune_as_written_ = *tune;
    tune_space_ = RequireFileBeside(study, "tune", *tune, file_,
                                    "a space file (qpole tune), relative to the study file");
    if (sequential_) {
      study.Fail("tune", "a tuned study must set 'study.sequential = false'",
                 "sequential = false: --decide cannot add seeds to it (its points' values come "
                 "from tuning, which a new look would not repeat)");
    }
  }
}

void Study::ReadSeeds(const TomlTable& study, const StudyOptions& options) {
  const bool has_list = study.Has("seed_list");
  const std::string seeds_allowed = "either 'study.seeds' (a count) or 'study.seed_list', not both";
  if (has_list && study.Has("seeds")) {
    study.Fail("seed_list", "given together with 'study.seeds'", seeds_allowed);
  }
  if (!has_list && !study.Has("seeds")) study.Fail("seeds", "missing (required)", seeds_allowed);
  int64_t seeds = 0;
  if (has_list) {
    if (study.GetBool("sequential").value_or(false)) {
      study.Fail("sequential", "true with 'study.seed_list'",
                 "false or absent: a seed_list's seeds are run as listed, so --decide cannot "
                 "add seeds to it (give 'study.seeds' instead for seeds chosen by the data)");
    }
    sequential_ = false;
    seed_list_ = RequireDistinctSeeds(study, "seed_list", 1);
    seeds = static_cast<int64_t>(seed_list_.size());
  } else {
    seeds = *study.GetInt("seeds", Range::AtLeast(1));
  }
  if (options.quick) {
    seeds = study.GetInt("quick_seeds", Range::AtLeast(1)).value_or(std::min<int64_t>(seeds, 2));
  }
  if (options.seeds < 0) throw Error("--seeds must be >= 1");
  if (options.seeds > 0) {
    if (has_list && options.seeds > static_cast<int64_t>(seed_list_.size())) {
      throw Error("--seeds " + std::to_string(options.seeds) + ": " + study.Where("seed_list") +
                  ": key 'study.seed_list' lists only " + std::to_string(seed_list_.size()) +
                  " seeds");
    }
    seeds = options.seeds;
  }
  if (has_list && seeds > static_cast<int64_t>(seed_list_.size())) {
    study.Fail("quick_seeds",
               std::to_string(seeds) + " exceeds the length of 'study.seed_list'",
               "an integer in [1, " + std::to_string(seed_list_.size()) + "]");
  }
  seeds_ = static_cast<size_t>(seeds);
  if (has_list) seed_list_.resize(seeds_);
}

void Study::ReadSettings(const std::optional<TomlTable>& table, const Schema& schema) {
  if (!table) return;
  for (const TomlTable::Leaf& leaf : table->Leaves()) {
    CheckConfigKey(schema, leaf, table->path());
    where_["s" + std::to_string(settings_.size())] = leaf.where;
    settings_.emplace_back(leaf.key, TomlValueText(*leaf.node, leaf.where, leaf.key));
  }
}

std::string Study::WhereOf(const std::string& id) const {
  auto it = where_.find(id);
  return it == where_.end() ? file_.string() : it->second;
}

std::string Study::ResolvePoint(size_t point, const std::string& context) const {
  BoundRunConfig bound;
  try {
    ApplyPoint(point, bound);
    bound.schema().SetFromText("run.seed", "0");
    bound.Finalize();
  } catch (const NumericalError&) {
    throw;
  } catch (const Error& e) {
    throw Error(file_.string() + ", point " + points_[point].id + " (" + points_[point].label +
                ")" + context + ": " + e.what());
  }
  return bound.ResolvedToml();
}

void Study::ApplyPoint(size_t point, BoundRunConfig& bound) const {
  Schema& schema = bound.schema();
  // The point's variant's own config, or the study's base.
  const fs::path* start = &base_;
  const std::string* start_text = &base_text_;
  for (size_t a = 0; a < axes_.size(); ++a) {
    const size_t v = points_[point].value_index[a];
    if (axes_[a].is_variant() && !axes_[a].variant_config[v].empty()) {
      start = &axes_[a].variant_config[v];
      start_text = &axes_[a].variant_config_text[v];
    }
  }
  schema.ApplyToml(*start_text, start->string());
  schema.SetFromText("output.figures", "false", "a study's runs");
  for (size_t i = 0; i < settings_.size(); ++i) {
    schema.SetFromText(settings_[i].first, settings_[i].second, WhereOf("s" + std::to_string(i)));
  }
  for (const std::vector<std::string>& k : PointSettings(point)) {
    schema.SetFromText(k[0], k[1], k[2]);
  }
  for (const auto& [key, text] : tuned_values_[point]) {
    schema.SetFromText(key, text, tuned_source_[point]);
  }
}

std::vector<std::vector<std::string>> Study::PointSettings(size_t point) const {
  QPOLE_CHECK_LT(point, points_.size());
  std::vector<std::vector<std::string>> out;
  const StudyPoint& p = points_[point];
  for (size_t a = 0; a < axes_.size(); ++a) {
    if (axes_[a].is_variant()) {
      const std::string& quoted = axes_[a].values[p.value_index[a]];
      const std::string name = quoted.substr(1, quoted.size() - 2);
      const auto& settings = axes_[a].variant_settings[p.value_index[a]];
      for (size_t j = 0; j < settings.size(); ++j) {
        out.push_back({settings[j].first, settings[j].second,
                       WhereOf("v" + name + "." + std::to_string(j))});
      }
    } else {
      out.push_back({axes_[a].key, p.values[a], WhereOf("a" + axes_[a].key)});
    }
  }
  return out;
}

void Study::SetTunedValues(size_t point,
                           const std::vector<std::pair<std::string, std::string>>& values,
                           const std::string& source) {
  QPOLE_CHECK(!tune_space_.empty());
  QPOLE_CHECK_LT(point, points_.size());
  QPOLE_CHECK(tuned_source_[point].empty());
  tuned_values_[point] = values;
  tuned_source_[point] = source;
  point_configs_[point] = ResolvePoint(point, ", tuned values from " + source);
  ++tuned_points_;
}

void Study::BuildRunConfig(size_t run_index, BoundRunConfig& bound) const {
  QPOLE_CHECK_LT(run_index, runs_.size());
  const StudyRun& r = runs_[run_index];
  ApplyPoint(r.point, bound);
  bound.schema().SetFromText("run.seed", std::to_string(r.seed));
  bound.Finalize();
}

}  // namespace qpole
