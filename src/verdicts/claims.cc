#include "verdicts/claims.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "config/schema.h"
#include "config/toml_doc.h"
#include "core/error.h"
#include "studies/aggregate.h"
#include "studies/study.h"

namespace qpole {
namespace fs = std::filesystem;

std::string ClaimKindName(ClaimKind kind) {
  switch (kind) {
    case ClaimKind::kBest: return "best";
    case ClaimKind::kWorst: return "worst";
    case ClaimKind::kBetter: return "better";
    case ClaimKind::kRatio: return "ratio";
    case ClaimKind::kAbove: return "above";
    case ClaimKind::kRate: return "rate";
  }
  return "";
}

namespace {

ClaimKind ParseKind(const std::string& s) {
  for (ClaimKind k : {ClaimKind::kBest, ClaimKind::kWorst, ClaimKind::kBetter, ClaimKind::kRatio,
                      ClaimKind::kAbove, ClaimKind::kRate}) {
    if (s == ClaimKindName(k)) return k;
  }
  QPOLE_CHECK(false);  // RequireString checked it is one of the names
  return ClaimKind::kBest;
}

const std::string kSelectorAllowed =
    "a non-empty table of config keys, e.g. { \"tabular.alpha\" = 0.5 }";

// A selector table's config keys and values (nested tables as dotted keys).
SettingValues Selector(const TomlTable& sel) {
  if (sel.empty()) ThrowKeyError(sel.Where(), sel.path(), "the table is empty", kSelectorAllowed);
  SettingValues out;
  for (const TomlTable::Leaf& leaf : sel.Leaves()) {
    // Round-trip through TOML text so the value parses exactly as a config
    // value does.
    std::ostringstream text;
    text << "v = " << toml::node_view<const toml::node>(leaf.node);
    SettingValues v = ParseConfigValues(text.str());
    if (!v.count("v")) {
      ThrowKeyError(leaf.where, sel.path() + "." + leaf.key,
                    DescribeTomlValue(*leaf.node) + " is not a config value",
                    "a boolean, number, string or list");
    }
    out[leaf.key] = v.at("v");
  }
  return out;
}

}  // namespace

std::vector<Claim> LoadClaims(const fs::path& file, const ClaimsFileOptions& options) {
  const TomlDoc doc = TomlDoc::Load(file, "claims file");
  const TomlTable root = doc.Root();
  root.AllowKeys({"claim"});
  static const std::vector<std::string> kKeys = {
      "id",    "text",  "figure", "study",     "metric",    "better",     "kind",
      "point", "other", "ratio",  "ratio_low", "ratio_high", "threshold", "note", "among",
      "margin", "source", "at"};
  std::vector<Claim> claims;
  std::set<std::string> ids;
  for (const TomlTable& t : root.GetTableArray("claim", 1)) {
    t.AllowKeys(kKeys);
    Claim c;
    c.table = t.path();
    c.where[""] = t.Where();
    for (const char* key : {"point", "other", "among", "metric", "kind"}) {
      if (t.Has(key)) c.where[key] = t.Where(key);
    }
    c.id = t.RequireString("id");
    if (!ids.insert(c.id).second) {
      t.Fail("id", "\"" + c.id + "\" is the id of an earlier claim", "an id no other claim has");
    }
    c.text = t.RequireString("text");
    c.figure = t.GetString("figure").value_or("");
    c.source = t.GetString("source").value_or("");
    c.study = options.require_study ? t.RequireString("study")
                                    : t.GetString("study").value_or("");
    c.metric = t.RequireString("metric");
    const std::string kind =
        t.RequireString("kind", {"best", "worst", "better", "ratio", "above", "rate"});
    c.kind = ParseKind(kind);
    const std::optional<std::string> better = t.GetString("better", {"higher", "lower"});
    c.higher_is_better = better ? *better == "higher" : !IsCensoredMetric(c.metric);
    if (auto sel = t.GetTable("point")) c.point = Selector(*sel);
    if (auto sel = t.GetTable("other")) c.other = Selector(*sel);
    c.ratio = t.GetDouble("ratio").value_or(2.0);
    c.ratio_low = t.GetDouble("ratio_low").value_or(c.ratio);
    c.ratio_high = t.GetDouble("ratio_high").value_or(c.ratio);
    c.threshold = t.GetDouble("threshold").value_or(0.0);
    c.at = t.GetDouble("at").value_or(0.0);
    c.margin = t.GetDouble("margin");
    c.note = t.GetString("note").value_or("");
    if (t.Has("among")) {
      for (const TomlTable& sel : t.GetTableArray("among", 2)) c.among.push_back(Selector(sel));
      if (c.kind != ClaimKind::kBest && c.kind != ClaimKind::kWorst) {
        t.Fail("among", "given for kind \"" + kind + "\"", "only with kind \"best\" or \"worst\"");
      }
    }
    const bool needs_point = c.kind != ClaimKind::kAbove;
    const bool needs_other = c.kind == ClaimKind::kBetter || c.kind == ClaimKind::kRatio;
    const bool rate = c.kind == ClaimKind::kRate;
    if (needs_point && c.point.empty()) {
      t.Fail("point", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (needs_other && c.other.empty()) {
      t.Fail("other", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (!needs_other && !rate && !c.other.empty()) {
      t.Fail("other", "given for kind \"" + kind + "\"",
             "only with kind \"better\", \"ratio\" or \"rate\"");
    }
    if (rate && !t.Has("at")) {
      t.Fail("kind", "a rate claim without 'at'",
             "'at', the metric value that counts as reaching, e.g. at = 475 (a run reaches "
             "when its metric is >= at, or <= at with better = \"lower\")");
    }
    if (!rate && t.Has("at")) {
      t.Fail("at", "given for kind \"" + kind + "\"", "only with kind \"rate\"");
    }
    if (rate && t.Has("threshold") == !c.other.empty()) {
      t.Fail(t.Has("threshold") ? "threshold" : "kind",
             t.Has("threshold") ? "given with 'other'"
                                : "a rate claim with neither 'threshold' nor 'other'",
             "exactly one of 'threshold' (the fraction of runs that the rate at 'point' "
             "exceeds, in (0, 1)) and 'other' (the point whose rate it exceeds)");
    }
    if (rate && t.Has("threshold") && !(c.threshold > 0 && c.threshold < 1)) {
      t.Fail("threshold", FormatDouble(c.threshold) + " is out of range",
             "a fraction of runs in (0, 1), e.g. 0.5");
    }
    if (c.kind == ClaimKind::kRatio &&
        !(c.ratio_low > 0 && c.ratio_low <= c.ratio && c.ratio <= c.ratio_high)) {
      t.Fail(t.Has("ratio_low") ? "ratio_low" : "ratio",
             "ratio_low, ratio, ratio_high = " + FormatDouble(c.ratio_low) + ", " +
                 FormatDouble(c.ratio) + ", " + FormatDouble(c.ratio_high),
             "0 < ratio_low <= ratio <= ratio_high");
    }
    if (c.kind == ClaimKind::kRatio && !t.Has("ratio_low") && !t.Has("ratio_high")) {
      t.Fail(t.Has("ratio") ? "ratio" : "kind",
             "a ratio claim without ratio_low and ratio_high (its range would be the single "
             "value " + FormatDouble(c.ratio) + ", which no interval can lie inside)",
             "ratio_low and ratio_high around ratio, e.g. ratio_low = 1.5, ratio_high = 2.5");
    }
    if (c.margin) {
      const bool probability = c.kind == ClaimKind::kBest || c.kind == ClaimKind::kWorst ||
                               c.kind == ClaimKind::kBetter;
      if (!(*c.margin > 0) || (probability && !(*c.margin < 0.5)) || (rate && !(*c.margin < 1))) {
        t.Fail("margin", FormatDouble(*c.margin) + " is out of range",
               probability ? "a number in (0, 0.5): the largest |P(X > Y) - 1/2| that counts as "
                             "no meaningful difference"
               : rate      ? "a number in (0, 1): the largest |rate - threshold| or |rate "
                             "difference| that counts as no meaningful difference"
                           : "a number > 0");
      }
    }
    if ((c.kind == ClaimKind::kRatio || c.kind == ClaimKind::kAbove) &&
        IsCensoredMetric(c.metric)) {
      t.Fail("metric", "'" + c.metric + "' is censored (a run may never reach it)",
             "a plain metric for kind \"ratio\" or \"above\"");
    }
    claims.push_back(std::move(c));
  }
  return claims;
}

namespace {

// "{ tabular.alpha = 0.5 }", strings quoted as claims.toml writes them.
std::string SelectorText(const SettingValues& sel) {
  std::string s;
  for (const auto& [k, v] : sel) {
    s += (s.empty() ? "" : ", ") + k + " = " +
         (v.kind == SettingValue::Kind::kString ? "\"" + v.string + "\"" : v.ToString());
  }
  return "{ " + s + " }";
}

// Point `p`'s value of config key or axis `key` (as StudyData::FindPoint
// matches it), if it has one.
std::optional<SettingValue> PointValue(const PointData& p, const std::string& key) {
  const auto it = p.config.find(key);
  if (it != p.config.end()) return it->second;
  if (p.axes.is_object() && p.axes.contains(key)) return SettingValue::FromJson(p.axes.at(key));
  return std::nullopt;
}

// The selector with `sel`'s keys that picks point `p`, and how far `sel` is
// from it: per key, 0 when equal, the relative difference (at most 1) of two
// numbers, 1/2 for a string that looks like a typo of the point's, else 1.
std::pair<SettingValues, double> SelectorOf(const PointData& p, const SettingValues& sel) {
  SettingValues own;
  double distance = 0;
  for (const auto& [key, want] : sel) {
    const std::optional<SettingValue> have = PointValue(p, key);
    if (!have) {
      distance += 1;
      continue;
    }
    own[key] = *have;
    if (*have == want) continue;
    const bool numbers = have->kind == SettingValue::Kind::kNumber &&
                         want.kind == SettingValue::Kind::kNumber;
    const bool strings = have->kind == SettingValue::Kind::kString &&
                         want.kind == SettingValue::Kind::kString;
    const double scale = std::max(std::fabs(have->number), std::fabs(want.number));
    if (numbers && scale > 0) {
      distance += std::min(1.0, std::fabs(have->number - want.number) / scale);
    } else if (strings && !NearestKey(want.string, {have->string}).empty()) {
      distance += 0.5;
    } else {
      distance += 1.0;
    }
  }
  return {own, distance};
}

[[noreturn]] void FailClaim(const Claim& c, const std::string& key, const std::string& what,
                            const std::string& allowed) {
  auto at = c.where.find(key);
  if (at == c.where.end()) at = c.where.find("");
  const std::string where = at != c.where.end() ? at->second : "claim '" + c.id + "'";
  ThrowKeyError(where, c.table.empty() ? key : c.table + "." + key,
                c.table.empty() ? what : what + " (claim '" + c.id + "')", allowed);
}

// The point `sel` (the claim's `key`) selects; throws naming the study's
// points, nearest first, when it selects none or several.
size_t RequirePoint(const Claim& c, const std::string& key, const SettingValues& sel,
                    const StudyData& study) {
  if (const std::optional<size_t> p = study.FindPoint(sel)) return *p;
  const std::string text = SelectorText(sel);
  const std::string of = " of study '" + study.name + "'";
  // A key that no point has: the nearest config key or axis.
  for (const auto& [k, v] : sel) {
    bool anywhere = false;
    for (const PointData& p : study.points) anywhere = anywhere || PointValue(p, k).has_value();
    if (anywhere || study.points.empty()) continue;
    std::vector<std::string> keys;
    for (const auto& [name, value] : study.points.front().config) keys.push_back(name);
    std::string axes;
    for (const auto& [name, value] : study.points.front().axes.items()) {
      keys.push_back(name);
      axes += (axes.empty() ? "" : ", ") + name;
    }
    const std::string near = NearestKey(k, keys);
    FailClaim(c, key,
              text + ": '" + k + "' is neither a config key nor an axis" + of +
                  (near.empty() ? "" : "; did you mean '" + near + "'?"),
              "a table of the points' config keys or axes" +
                  (axes.empty() ? std::string() : " (its axes: " + axes + ")"));
  }
  struct Candidate {
    double distance;
    std::string selector;  // `sel`'s keys with the point's values
    std::string label;
  };
  std::vector<Candidate> points;
  size_t matching = 0;
  for (const PointData& p : study.points) {
    auto [own, distance] = SelectorOf(p, sel);
    matching += distance == 0 ? 1 : 0;
    points.push_back({distance, SelectorText(own), p.label});
  }
  std::stable_sort(points.begin(), points.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance < b.distance;
  });
  constexpr size_t kListed = 12;
  std::string list;
  for (size_t i = 0; i < points.size() && i < kListed; ++i) {
    list += (i ? ", " : "") + points[i].selector + " (" + points[i].label + ")";
  }
  if (points.size() > kListed) {
    list += ", and " + std::to_string(points.size() - kListed) + " more";
  }
  if (matching > 1) {
    FailClaim(c, key, text + " selects " + std::to_string(matching) + " points" + of,
              "a table that selects one point: add the key that tells them apart (points: " +
                  list + ")");
  }
  FailClaim(c, key,
            text + " is no point" + of +
                (points.empty() ? "" : "; did you mean " + points.front().selector + "?"),
            "one of its " + std::to_string(points.size()) + " points, nearest first: " + list);
}

// Whether `metric` is recorded at point `p` of a study whose [study]
// metrics are `listed` (see CheckClaimsFitStudy).
bool Records(const PointData& p, const std::vector<std::string>& listed,
             const std::string& metric) {
  if (!p.run_summaries.empty()) {
    for (const nlohmann::ordered_json& s : p.run_summaries) {
      const RunMetric m = ReadSummaryMetric(s, metric);
      if (m.present || m.diverged) return true;
    }
    return false;
  }
  const auto positive = [&](const char* key) {
    const std::optional<SettingValue> v = PointValue(p, key);
    return v && v->kind == SettingValue::Kind::kNumber && v->number > 0;
  };
  if (const DerivedMetric* d = FindDerivedMetric(metric)) {
    return Records(p, listed, d->minuend) && Records(p, listed, d->subtrahend);
  }
  if (metric == "eval_auc") return positive("dqn.eval_every");
  if (metric == "eval_mean") return positive("eval.episodes");
  const std::vector<std::string>& standard = StandardMetrics();
  return std::find(standard.begin(), standard.end(), metric) != standard.end() ||
         std::find(listed.begin(), listed.end(), metric) != listed.end();
}

}  // namespace

void CheckClaimsFitStudy(const std::vector<Claim>& claims, const StudyData& study) {
  std::vector<std::string> listed;
  if (study.study.is_object() && study.study.contains("metrics") &&
      study.study.at("metrics").is_array()) {
    for (const auto& m : study.study.at("metrics")) {
      if (m.is_string()) listed.push_back(m.get<std::string>());
    }
  }
  for (const Claim& c : claims) {
    if (c.study != study.name) continue;
    // The points the claim compares, as JudgeClaim picks them.
    std::vector<size_t> compared;
    if (!c.point.empty()) compared.push_back(RequirePoint(c, "point", c.point, study));
    if (!c.other.empty()) compared.push_back(RequirePoint(c, "other", c.other, study));
    const bool extreme = c.kind == ClaimKind::kBest || c.kind == ClaimKind::kWorst;
    if (extreme && !c.among.empty()) {
      for (const SettingValues& sel : c.among) {
        const std::optional<size_t> p = study.FindPoint(sel);
        if (p && std::find(compared.begin(), compared.end(), *p) == compared.end()) {
          compared.push_back(*p);
        }
      }
      if (compared.size() < 2) {
        FailClaim(c, "among", "no point of 'among' but 'point' itself is in study '" +
                                  study.name + "'",
                  "points of the study (those it lacks are left out of the comparison)");
      }
    } else if (extreme || (c.kind == ClaimKind::kAbove && c.point.empty())) {
      compared.clear();
      for (size_t p = 0; p < study.points.size(); ++p) compared.push_back(p);
      if (extreme && compared.size() < 2) {
        FailClaim(c, "kind",
                  "\"" + ClaimKindName(c.kind) + "\" on study '" + study.name +
                      "', which has only one point",
                  "a study of two or more points for kind \"best\" or \"worst\"");
      }
    }
    for (size_t p : compared) {
      if (Records(study.points[p], listed, c.metric)) continue;
      std::vector<std::string> known = StandardMetrics();
      known.push_back("eval_auc");
      for (const DerivedMetric& d : DerivedMetrics()) known.push_back(d.name);
      for (const std::string& m : listed) {
        if (std::find(known.begin(), known.end(), m) == known.end()) known.push_back(m);
      }
      std::string recorded;
      for (const std::string& m : known) {
        if (Records(study.points[p], listed, m)) recorded += (recorded.empty() ? "" : ", ") + m;
      }
      const std::string near = NearestKey(c.metric, known);
      FailClaim(c, "metric",
                "'" + c.metric + "' is not recorded by study '" + study.name + "' at " +
                    study.points[p].label +
                    (near.empty() || near == c.metric ? "" : "; did you mean '" + near + "'?"),
                "a metric its runs record: " + recorded +
                    ", or a field of the runs' summary.json named in the study's [study] "
                    "metrics");
    }
  }
}

}  // namespace qpole
