#include "studies/study_data.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <toml++/toml.h>

#include "config/toml_doc.h"

#include "core/error.h"
#include "core/format.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "plot/figure.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json ParseJsonFile(const fs::path& file) {
  try {
    return Json::parse(ReadFile(file));
  } catch (const Json::exception& e) {
    throw Error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

std::optional<SettingValue> FromToml(const toml::node& node) {
  SettingValue v;
  if (auto i = node.value_exact<int64_t>()) {
    v.number = static_cast<double>(*i);
  } else if (auto d = node.value_exact<double>()) {
    v.number = *d;
  } else if (auto b = node.value_exact<bool>()) {
    v.kind = SettingValue::Kind::kBool;
    v.boolean = *b;
  } else if (auto s = node.value_exact<std::string>()) {
    v.kind = SettingValue::Kind::kString;
    v.string = *s;
  } else if (const toml::array* a = node.as_array()) {
    v.kind = SettingValue::Kind::kArray;
    for (const toml::node& e : *a) {
      auto ev = FromToml(e);
      if (!ev) return std::nullopt;
      v.elements.push_back(*ev);
    }
  } else {
    return std::nullopt;
  }
  return v;
}

}  // namespace

bool SettingValue::operator==(const SettingValue& other) const {
  if (kind != other.kind) return false;
  switch (kind) {
    case Kind::kNumber: return number == other.number;
    case Kind::kString: return string == other.string;
    case Kind::kBool: return boolean == other.boolean;
    case Kind::kArray: return elements == other.elements;
  }
  return false;
}

std::string SettingValue::ToString() const {
  switch (kind) {
    case Kind::kNumber: {
      // Fixed notation for ordinary magnitudes ("0.0001", not "1e-04").
      const double a = std::fabs(number);
      if (a != 0 && (a < 1e-6 || a >= 1e15)) return FormatNumber(number);
      char buf[64];
      auto r = std::to_chars(buf, buf + sizeof buf, number, std::chars_format::fixed);
      return std::string(buf, r.ptr);
    }
    case Kind::kString: return string;
    case Kind::kBool: return boolean ? "true" : "false";
    case Kind::kArray: {
      std::string s = "[";
      for (size_t i = 0; i < elements.size(); ++i) {
        if (i) s += ", ";
        s += elements[i].ToString();
      }
      return s + "]";
    }
  }
  return "";
}

SettingValue SettingValue::FromJson(const Json& value) {
  SettingValue v;
  if (value.is_number()) {
    v.number = value.get<double>();
  } else if (value.is_string()) {
    v.kind = Kind::kString;
    v.string = value.get<std::string>();
  } else if (value.is_boolean()) {
    v.kind = Kind::kBool;
    v.boolean = value.get<bool>();
  } else if (value.is_array()) {
    v.kind = Kind::kArray;
    for (const Json& e : value) v.elements.push_back(FromJson(e));
  } else {
    throw Error("config value " + value.dump() + " is not a number, string, boolean or array");
  }
  return v;
}

SettingValues ParseConfigValues(const std::string& toml_text, const std::string& origin) {
  const TomlDoc doc = TomlDoc::Parse(toml_text, origin);
  SettingValues out;
  for (const TomlTable::Leaf& leaf : doc.Root().Leaves()) {
    if (auto v = FromToml(*leaf.node)) out[leaf.key] = *v;
  }
  return out;
}

std::optional<size_t> StudyData::FindPoint(const SettingValues& selector) const {
  std::optional<size_t> found;
  for (size_t p = 0; p < points.size(); ++p) {
    bool all = true;
    for (const auto& [key, value] : selector) {
      auto it = points[p].config.find(key);
      if (it == points[p].config.end()) {
        const Json& axes = points[p].axes;
        if (axes.is_object() && axes.contains(key) &&
            SettingValue::FromJson(axes.at(key)) == value) {
          continue;
        }
        all = false;
        break;
      }
      if (!(it->second == value)) {
        all = false;
        break;
      }
    }
    if (!all) continue;
    if (found) return std::nullopt;  // ambiguous
    found = p;
  }
  return found;
}

bool IsStudyDirectory(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "study.json", ec);
}

std::vector<fs::path> FindStudyDirectories(const fs::path& dir,
                                           const std::vector<std::string>& order) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error("'" + dir.string() + "' is not a directory");
  if (IsStudyDirectory(dir)) return {dir};
  std::vector<fs::path> found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory() && IsStudyDirectory(e.path())) found.push_back(e.path());
  }
  if (found.empty()) {
    throw Error("'" + dir.string() + "' is neither a study directory nor holds any (no "
                "study.json in it or its subdirectories); run 'qpole sweep' or 'qpole "
                "reproduce' first");
  }
  auto rank = [&](const fs::path& p) {
    auto it = std::find(order.begin(), order.end(), p.filename().string());
    return static_cast<size_t>(it - order.begin());
  };
  std::sort(found.begin(), found.end(), [&](const fs::path& a, const fs::path& b) {
    const size_t ra = rank(a), rb = rank(b);
    if (ra != rb) return ra < rb;
    return a.filename() < b.filename();
  });
  return found;
}

namespace {

// A point of study.json (its id, label, axes and config), without runs;
// `origin` names the file for a config that is not TOML.
PointData PlannedPoint(const Json& sp, size_t index, const std::string& origin) {
  PointData point;
  point.id = sp.at("id").get<std::string>();
  point.index = index;
  point.label = sp.at("label").get<std::string>();
  point.axes = sp.at("axes");
  point.config = ParseConfigValues(sp.at("config").get<std::string>(),
                                   origin + " (point " + point.id + " config)");
  return point;
}

}  // namespace

StudyData PlannedStudyData(const Study& study) {
  StudyData d;
  d.name = study.name();
  d.description = study.description();
  d.study = Json::parse(StudyJson(study));
  const Json& points = d.study.at("points");
  for (size_t p = 0; p < points.size(); ++p) {
    d.points.push_back(PlannedPoint(points[p], p, study.file().string()));
  }
  d.runs_planned = study.runs().size();
  return d;
}

StudyData LoadStudyData(const fs::path& dir) {
  if (!IsStudyDirectory(dir)) {
    throw Error("'" + dir.string() + "' is not a study directory (no study.json)");
  }
  StudyData d;
  d.dir = dir;
  d.study = ParseJsonFile(dir / "study.json");
  const fs::path summary_file = dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(summary_file, ec)) {
    throw Error("'" + dir.string() + "' has no summary.json; run 'qpole aggregate " +
                dir.string() + "' first");
  }
  d.summary = ParseJsonFile(summary_file);
  try {
    d.name = d.study.at("name").get<std::string>();
    d.description = d.study.value("description", "");
    d.runs_planned = d.summary.at("runs_planned").get<size_t>();
    d.runs_finished = d.summary.at("runs_finished").get<size_t>();
    const Json& study_points = d.study.at("points");
    const Json& summary_points = d.summary.at("points");
    if (study_points.size() != summary_points.size()) {
      throw Error("'" + summary_file.string() + "' does not match study.json (points); run "
                  "'qpole aggregate " + dir.string() + "'");
    }
    for (size_t p = 0; p < study_points.size(); ++p) {
      const Json& sp = study_points[p];
      const Json& mp = summary_points[p];
      PointData point = PlannedPoint(sp, p, (dir / "study.json").string());
      point.summary = mp;
      if (mp.contains("curve") && mp.at("curve").is_object()) {
        point.curve_file = mp.at("curve").at("file").get<std::string>();
      }
      for (const Json& id : mp.at("runs")) {
        const std::string run = id.get<std::string>();
        point.run_ids.push_back(run);
        point.run_summaries.push_back(ReadRunSummary(dir / "runs" / run));
      }
      d.points.push_back(std::move(point));
    }
  } catch (const Json::exception& e) {
    throw Error("'" + dir.string() + "': malformed study.json or summary.json (" + e.what() +
                ")");
  }
  return d;
}

std::optional<double> RunMetricValue(const Json& run_summary, const std::string& metric) {
  RunMetric m = ReadMetric(run_summary.dump(), metric);
  if (!m.present) return std::nullopt;
  if (!m.reached) return std::numeric_limits<double>::infinity();
  return m.value;
}

std::vector<double> PointMetricValues(const PointData& point, const std::string& metric) {
  std::vector<double> out;
  for (const Json& s : point.run_summaries) {
    if (auto v = RunMetricValue(s, metric)) out.push_back(*v);
  }
  return out;
}

std::optional<size_t> RunSeedIndex(const std::string& run_id) {
  const size_t at = run_id.rfind("-s");
  if (at == std::string::npos || at + 2 >= run_id.size()) return std::nullopt;
  size_t index = 0;
  const char* first = run_id.data() + at + 2;
  const char* last = run_id.data() + run_id.size();
  auto r = std::from_chars(first, last, index);
  if (r.ec != std::errc() || r.ptr != last) return std::nullopt;
  return index;
}

PointMetric PointMetricSample(const PointData& point, const std::string& metric,
                              size_t seed_limit) {
  PointMetric out;
  for (size_t i = 0; i < point.run_summaries.size(); ++i) {
    if (seed_limit != SIZE_MAX) {
      const std::optional<size_t> seed =
          i < point.run_ids.size() ? RunSeedIndex(point.run_ids[i]) : std::nullopt;
      if (!seed || *seed >= seed_limit) continue;
    }
    const RunMetric m = ReadMetric(point.run_summaries[i].dump(), metric);
    if (m.diverged) {
      ++out.diverged;
    } else if (m.present) {
      out.values.push_back(m.reached ? m.value : std::numeric_limits<double>::infinity());
    }
  }
  return out;
}

std::string FormatShort(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const double a = std::fabs(v);
  if (a >= 1000) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else if (a >= 100) {
    std::snprintf(buf, sizeof buf, "%.1f", v);
  } else if (a >= 1 || a == 0) {
    std::snprintf(buf, sizeof buf, "%.2f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

}  // namespace qpole
