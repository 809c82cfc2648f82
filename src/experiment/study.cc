#include "experiment/study.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <toml++/toml.h>

#include "config/schema.h"
#include "core/error.h"
#include "core/io.h"
#include "core/random.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// A leaf of a TOML table with its dotted key and where it was written.
struct Leaf {
  std::string key;
  const toml::node* node;
  uint32_t line, column;
};

void Flatten(const toml::table& table, const std::string& prefix,
             std::vector<Leaf>& out) {
  for (const auto& [k, v] : table) {
    std::string key = prefix.empty() ? std::string(k.str())
                                     : prefix + "." + std::string(k.str());
    if (const toml::table* t = v.as_table()) {
      Flatten(*t, key, out);
    } else {
      out.push_back({key, &v, v.source().begin.line, v.source().begin.column});
    }
  }
}

// The leaves of `table` in the order they appear in the file.
std::vector<Leaf> LeavesInFileOrder(const toml::table& table) {
  std::vector<Leaf> leaves;
  Flatten(table, "", leaves);
  std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return leaves;
}

std::string QuoteToml(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

// A float as TOML text that reads back to exactly `v`: plain decimals
// ("0.0005", not "5e-04") where that is short, as a study's reader wrote them.
std::string FloatText(double v) {
  const double a = std::fabs(v);
  if (!(a >= 1e-6 && a < 1e15)) return FormatDouble(v);
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  std::string s(buf, r.ptr);
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

// A TOML value written back as TOML text, numbers in their shortest
// round-trip form. Throws Error (naming `what`) for tables and dates.
std::string TomlText(const toml::node& node, const std::string& what) {
  if (auto v = node.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = node.value_exact<int64_t>()) return std::to_string(*v);
  if (auto v = node.value_exact<double>()) return FloatText(*v);
  if (auto v = node.value_exact<std::string>()) return QuoteToml(*v);
  if (const toml::array* a = node.as_array()) {
    std::string s = "[";
    for (size_t i = 0; i < a->size(); ++i) {
      if (i) s += ", ";
      s += TomlText(*a->get(i), what);
    }
    return s + "]";
  }
  std::ostringstream type;
  type << node.type();
  throw Error(what + ": a " + type.str() + " is not a config value");
}

std::string Where(const fs::path& file, const Leaf& leaf) {
  return file.string() + ":" + std::to_string(leaf.line);
}

void CheckConfigKey(const Schema& schema, const std::string& key,
                    const std::string& where, const std::string& table) {
  if (!schema.HasKey(key)) {
    std::string msg = where + ": unknown config key '" + key + "' in [" + table + "]";
    std::string near = NearestKey(key, schema.Keys());
    if (!near.empty()) msg += "; did you mean '" + near + "'?";
    msg += " ('qpole keys' lists every key)";
    throw Error(msg);
  }
  if (key == "run.seed") {
    throw Error(where + ": [" + table + "] may not set 'run.seed': each run's seed "
                "is derived from [study] seed (see 'seed' and 'seed_list')");
  }
}

bool ValidName(const std::string& s) {
  if (s.empty() || s[0] == '.' || s[0] == '-') return false;
  for (char c : s) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
              (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string PaddedIndex(char prefix, size_t i, size_t count, int min_width) {
  int width = min_width;
  for (size_t n = count > 0 ? count - 1 : 0, p = 1; n / p >= 10; p *= 10) {
    if (++width > 19) break;
  }
  width = std::max(width, min_width);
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

Study Study::Load(const fs::path& file, const StudyOptions& options) {
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw Error("study file '" + file.string() + "' does not exist");
  }
  const std::string text = ReadFile(file);
  const std::string f = file.string();
  toml::table doc;
  try {
    doc = toml::parse(text, f);
  } catch (const toml::parse_error& err) {
    throw Error(f + ":" + std::to_string(err.source().begin.line) + ":" +
                std::to_string(err.source().begin.column) +
                ": invalid TOML: " + std::string(err.description()));
  }

  Study s;
  s.file_ = file;
  s.quick_ = options.quick;
  for (const auto& [k, v] : doc) {
    static const std::vector<std::string> tables = {"study", "set", "axes", "quick",
                                                    "variants"};
    std::string key(k.str());
    if (std::find(tables.begin(), tables.end(), key) == tables.end()) {
      std::string msg = f + ": unknown table or key '" + key +
                        "': a study file has [study], [set], [axes], [quick] and [variants]";
      std::string near = NearestKey(key, tables);
      if (!near.empty()) msg += "; did you mean [" + near + "]?";
      throw Error(msg);
    }
    if (!v.is_table()) throw Error(f + ": '" + key + "' must be a table ([" + key + "])");
  }
  const toml::table* study = doc["study"].as_table();
  if (!study) throw Error(f + ": no [study] table");

  // [study]
  static const std::vector<std::string> study_keys = {
      "name", "description", "base", "seed", "seeds", "seed_list", "quick_seeds", "metrics",
      "keep_checkpoints"};
  for (const auto& [k, v] : *study) {
    std::string key(k.str());
    if (std::find(study_keys.begin(), study_keys.end(), key) == study_keys.end()) {
      std::string msg = f + ": unknown key 'study." + key + "'";
      std::string near = NearestKey(key, study_keys);
      if (!near.empty()) msg += "; did you mean 'study." + near + "'?";
      throw Error(msg);
    }
  }
  auto string_key = [&](const char* key, bool required) -> std::string {
    const toml::node* n = study->get(key);
    if (!n) {
      if (required) throw Error(f + ": [study] needs '" + key + "'");
      return "";
    }
    auto v = n->value_exact<std::string>();
    if (!v) throw Error(f + ": 'study." + key + "' must be a string");
    return *v;
  };
  auto int_key = [&](const char* key, int64_t min, int64_t fallback) -> int64_t {
    const toml::node* n = study->get(key);
    if (!n) return fallback;
    auto v = n->value_exact<int64_t>();
    if (!v) throw Error(f + ": 'study." + key + "' must be an integer");
    if (*v < min) {
      throw Error(f + ": 'study." + key + "' = " + std::to_string(*v) +
                  " is out of range: must be >= " + std::to_string(min));
    }
    return *v;
  };
  s.name_ = string_key("name", true);
  if (!ValidName(s.name_)) {
    throw Error(f + ": 'study.name' = \"" + s.name_ +
                "\" must be a plain name of [A-Za-z0-9_.-] (it names the output directory)");
  }
  s.description_ = string_key("description", false);
  if (s.description_.find('\n') != std::string::npos) {
    throw Error(f + ": 'study.description' must be one line");
  }
  s.base_as_written_ = string_key("base", true);
  s.base_ = (file.parent_path() / s.base_as_written_).lexically_normal();
  if (!fs::exists(s.base_, ec) || fs::is_directory(s.base_, ec)) {
    throw Error(f + ": base config '" + s.base_as_written_ + "' (" + s.base_.string() +
                ") does not exist");
  }
  s.base_text_ = ReadFile(s.base_);
  s.seed_ = static_cast<uint64_t>(int_key("seed", 0, 0));
  if (const toml::node* n = study->get("keep_checkpoints")) {
    auto v = n->value_exact<bool>();
    if (!v) throw Error(f + ": 'study.keep_checkpoints' must be true or false");
    s.keep_checkpoints_ = *v;
  }

  const bool has_list = study->contains("seed_list");
  if (has_list && study->contains("seeds")) {
    throw Error(f + ": give either 'study.seeds' (a count) or 'study.seed_list', not both");
  }
  if (!has_list && !study->contains("seeds")) {
    throw Error(f + ": [study] needs 'seeds' (a count) or 'seed_list'");
  }
  int64_t seeds = 0;
  if (has_list) {
    const toml::array* list = study->get("seed_list")->as_array();
    if (!list || list->empty()) {
      throw Error(f + ": 'study.seed_list' must be a non-empty list of integers >= 0");
    }
    for (const toml::node& n : *list) {
      auto v = n.value_exact<int64_t>();
      if (!v || *v < 0) throw Error(f + ": 'study.seed_list' must hold integers >= 0");
      if (std::find(s.seed_list_.begin(), s.seed_list_.end(), *v) != s.seed_list_.end()) {
        throw Error(f + ": 'study.seed_list' names seed " + std::to_string(*v) + " twice");
      }
      s.seed_list_.push_back(*v);
    }
    seeds = static_cast<int64_t>(s.seed_list_.size());
  } else {
    seeds = int_key("seeds", 1, 0);
  }
  if (options.quick) seeds = int_key("quick_seeds", 1, std::min<int64_t>(seeds, 2));
  if (options.seeds < 0) throw Error("--seeds must be >= 1");
  if (options.seeds > 0) {
    if (has_list && options.seeds > static_cast<int64_t>(s.seed_list_.size())) {
      throw Error("--seeds " + std::to_string(options.seeds) + ": " + f + " lists only " +
                  std::to_string(s.seed_list_.size()) + " seeds in 'study.seed_list'");
    }
    seeds = options.seeds;
  }
  if (has_list && seeds > static_cast<int64_t>(s.seed_list_.size())) {
    throw Error(f + ": 'study.quick_seeds' = " + std::to_string(seeds) +
                " exceeds the length of 'study.seed_list'");
  }
  s.seeds_ = static_cast<size_t>(seeds);
  if (has_list) s.seed_list_.resize(s.seeds_);

  if (const toml::node* m = study->get("metrics")) {
    const toml::array* list = m->as_array();
    if (!list || list->empty()) {
      throw Error(f + ": 'study.metrics' must be a non-empty list of metric names");
    }
    for (const toml::node& n : *list) {
      auto v = n.value_exact<std::string>();
      if (!v) throw Error(f + ": 'study.metrics' must hold strings");
      const auto& standard = StandardMetrics();
      if (std::find(standard.begin(), standard.end(), *v) == standard.end()) {
        std::string near = NearestKey(*v, standard);
        if (!near.empty() || v->empty()) {
          throw Error(f + ": unknown metric '" + *v + "'" +
                      (near.empty() ? "" : "; did you mean '" + near + "'?"));
        }
        // Otherwise a field of the runs' summary.json (e.g. an algorithm's
        // own metric); aggregate checks that the runs have it.
      }
      if (std::find(s.metrics_.begin(), s.metrics_.end(), *v) != s.metrics_.end()) {
        throw Error(f + ": 'study.metrics' names '" + *v + "' twice");
      }
      s.metrics_.push_back(*v);
    }
  } else {
    s.metrics_ = StandardMetrics();
  }

  // [set], [quick] and [axes]: keys checked against the run config's schema.
  BoundRunConfig probe;
  const Schema& schema = probe.schema();
  auto read_settings = [&](const char* table) {
    const toml::table* t = doc[table].as_table();
    if (!t) return;
    for (const Leaf& leaf : LeavesInFileOrder(*t)) {
      CheckConfigKey(schema, leaf.key, Where(file, leaf), table);
      s.settings_.emplace_back(leaf.key, TomlText(*leaf.node, Where(file, leaf)));
    }
  };
  read_settings("set");
  if (options.quick) read_settings("quick");

  if (const toml::table* variants = doc["variants"].as_table()) {
    // Each variant name = { keys }, in file order.
    std::vector<std::pair<std::string, const toml::node*>> named;
    for (const auto& [k, v] : *variants) named.emplace_back(std::string(k.str()), &v);
    std::stable_sort(named.begin(), named.end(), [](const auto& a, const auto& b) {
      const auto& sa = a.second->source().begin;
      const auto& sb = b.second->source().begin;
      return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
    });
    StudyAxis axis{kVariantAxis, {}, {}};
    for (const auto& [name, node] : named) {
      const std::string where = f + ":" + std::to_string(node->source().begin.line);
      if (!ValidName(name)) {
        throw Error(where + ": variant '" + name + "' must be a plain name of [A-Za-z0-9_.-]");
      }
      const toml::table* keys = node->as_table();
      if (!keys) {
        throw Error(where + ": variant '" + name +
                    "' must be a table of config keys, e.g. { \"dqn.n_step\" = 3 } ({} for none)");
      }
      std::vector<std::pair<std::string, std::string>> settings;
      for (const Leaf& leaf : LeavesInFileOrder(*keys)) {
        CheckConfigKey(schema, leaf.key, Where(file, leaf), "variants");
        settings.emplace_back(leaf.key, TomlText(*leaf.node, Where(file, leaf)));
      }
      axis.values.push_back(QuoteToml(name));
      axis.variant_settings.push_back(std::move(settings));
    }
    if (!axis.values.empty()) s.axes_.push_back(std::move(axis));
  }

  if (const toml::table* axes = doc["axes"].as_table()) {
    for (const Leaf& leaf : LeavesInFileOrder(*axes)) {
      const std::string where = Where(file, leaf);
      CheckConfigKey(schema, leaf.key, where, "axes");
      for (const StudyAxis& a : s.axes_) {
        if (a.key == leaf.key) throw Error(where + ": axis '" + leaf.key + "' given twice");
      }
      const toml::array* values = leaf.node->as_array();
      if (!values) {
        throw Error(where + ": axis '" + leaf.key +
                    "' must be a list of values, e.g. [0.1, 0.5]");
      }
      if (values->empty()) {
        throw Error(where + ": axis '" + leaf.key + "' is empty: give at least one value");
      }
      StudyAxis axis{leaf.key, {}, {}};
      for (const toml::node& v : *values) axis.values.push_back(TomlText(v, where));
      for (size_t i = 0; i < axis.values.size(); ++i) {
        for (size_t j = 0; j < i; ++j) {
          if (axis.values[i] == axis.values[j]) {
            throw Error(where + ": axis '" + leaf.key + "' lists " + axis.values[i] + " twice");
          }
        }
      }
      s.axes_.push_back(std::move(axis));
    }
  }

  // The grid.
  auto named_variant = [](const StudyAxis& axis, size_t i) {
    const std::string& quoted = axis.values[i];  // a ValidName: no escapes
    return quoted.substr(1, quoted.size() - 2);
  };
  std::vector<size_t> sizes;
  for (const StudyAxis& a : s.axes_) sizes.push_back(a.values.size());
  std::vector<std::vector<size_t>> grid = ExpandGrid(sizes);
  for (size_t p = 0; p < grid.size(); ++p) {
    StudyPoint point;
    point.index = p;
    point.id = PaddedIndex('p', p, grid.size(), 2);
    point.value_index = grid[p];
    for (size_t a = 0; a < s.axes_.size(); ++a) {
      const StudyAxis& axis = s.axes_[a];
      point.values.push_back(axis.values[grid[p][a]]);
      point.label += a ? ", " : "";
      if (axis.is_variant()) {
        point.label += named_variant(axis, grid[p][a]);
      } else {
        point.label += axis.key + "=" + point.values.back();
      }
    }
    if (point.label.empty()) point.label = "base";
    s.points_.push_back(std::move(point));
  }
  // Every point is built and finalized now, so that a bad value is reported
  // before anything runs.
  for (size_t p = 0; p < s.points_.size(); ++p) {
    BoundRunConfig bound;
    try {
      s.ApplyPoint(p, bound);
      bound.schema().SetFromText("run.seed", "0");
      bound.Finalize();
    } catch (const NumericalError&) {
      throw;
    } catch (const Error& e) {
      throw Error(f + ", point " + s.points_[p].id + " (" + s.points_[p].label +
                  "): " + e.what());
    }
    s.point_configs_.push_back(bound.ResolvedToml());
  }

  const size_t n_points = s.points_.size();
  for (size_t si = 0; si < s.seeds_; ++si) {
    for (size_t p = 0; p < n_points; ++p) {
      StudyRun r;
      r.index = si * n_points + p;
      r.point = p;
      r.seed_index = si;
      r.seed = s.seed_list_.empty() ? DeriveRunSeed(s.seed_, p, si) : s.seed_list_[si];
      r.id = s.points_[p].id + "-" + PaddedIndex('s', si, s.seeds_, 3);
      s.runs_.push_back(std::move(r));
    }
  }
  return s;
}

void Study::ApplyPoint(size_t point, BoundRunConfig& bound) const {
  Schema& schema = bound.schema();
  schema.ApplyToml(base_text_, base_.string());
  schema.SetFromText("output.figures", "false");
  const std::string f = file_.string();
  for (const auto& [key, text] : settings_) {
    schema.ApplyToml(key + " = " + text, f);
  }
  const StudyPoint& p = points_[point];
  for (size_t a = 0; a < axes_.size(); ++a) {
    if (axes_[a].is_variant()) {
      for (const auto& [key, text] : axes_[a].variant_settings[p.value_index[a]]) {
        schema.ApplyToml(key + " = " + text, f);
      }
    } else {
      schema.ApplyToml(axes_[a].key + " = " + p.values[a], f);
    }
  }
}

void Study::BuildRunConfig(size_t run_index, BoundRunConfig& bound) const {
  QPOLE_CHECK_LT(run_index, runs_.size());
  const StudyRun& r = runs_[run_index];
  ApplyPoint(r.point, bound);
  bound.schema().SetFromText("run.seed", std::to_string(r.seed));
  bound.Finalize();
}

}  // namespace qpole
