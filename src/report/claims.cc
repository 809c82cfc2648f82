// Reading configs/claims.toml (report/findings.h LoadClaims).
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/error.h"
#include "experiment/aggregate.h"
#include "report/findings.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

ClaimKind ParseKind(const std::string& s) {
  for (ClaimKind k : {ClaimKind::kBest, ClaimKind::kWorst, ClaimKind::kBetter, ClaimKind::kRatio,
                      ClaimKind::kAbove}) {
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
      "margin"};
  std::vector<Claim> claims;
  std::set<std::string> ids;
  for (const TomlTable& t : root.GetTableArray("claim", 1)) {
    t.AllowKeys(kKeys);
    Claim c;
    c.id = t.RequireString("id");
    if (!ids.insert(c.id).second) {
      t.Fail("id", "\"" + c.id + "\" is the id of an earlier claim", "an id no other claim has");
    }
    c.text = t.RequireString("text");
    c.figure = t.GetString("figure").value_or("");
    c.study = options.require_study ? t.RequireString("study")
                                    : t.GetString("study").value_or("");
    c.metric = t.RequireString("metric");
    const std::string kind = t.RequireString("kind", {"best", "worst", "better", "ratio", "above"});
    c.kind = ParseKind(kind);
    const std::optional<std::string> better = t.GetString("better", {"higher", "lower"});
    c.higher_is_better = better ? *better == "higher" : !IsCensoredMetric(c.metric);
    if (auto sel = t.GetTable("point")) c.point = Selector(*sel);
    if (auto sel = t.GetTable("other")) c.other = Selector(*sel);
    c.ratio = t.GetDouble("ratio").value_or(2.0);
    c.ratio_low = t.GetDouble("ratio_low").value_or(c.ratio);
    c.ratio_high = t.GetDouble("ratio_high").value_or(c.ratio);
    c.threshold = t.GetDouble("threshold").value_or(0.0);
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
    if (needs_point && c.point.empty()) {
      t.Fail("point", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (needs_other && c.other.empty()) {
      t.Fail("other", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (!needs_other && !c.other.empty()) {
      t.Fail("other", "given for kind \"" + kind + "\"", "only with kind \"better\" or \"ratio\"");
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
      if (!(*c.margin > 0) || (probability && !(*c.margin < 0.5))) {
        t.Fail("margin", FormatDouble(*c.margin) + " is out of range",
               probability ? "a number in (0, 0.5): the largest |P(X > Y) - 1/2| that counts as "
                             "no meaningful difference"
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

}  // namespace qpole
