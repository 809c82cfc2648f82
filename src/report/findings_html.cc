#include "report/findings_html.h"

#include "core/error.h"
#include "report/html.h"
#include "studies/study_data.h"

namespace qpole {
using Json = nlohmann::ordered_json;

namespace {

std::string Esc(std::string_view s) { return HtmlEscape(s); }

std::string VerdictClass(Verdict v) {
  switch (v) {
    case Verdict::kHolds: return "holds";
    case Verdict::kDoesNotHold: return "does-not-hold";
    case Verdict::kNoDifference: return "no-difference";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kNotMeasured: return "not-measured";
  }
  return "";
}

// Where the claim comes from: "the seed report, Fig. 3", "Hessel et al.
// 2018", or without a source its figure ("Fig. 3") or `no_figure`.
std::string SourceCell(const Claim& c, const std::string& no_figure) {
  const std::string figure = c.figure.empty() ? "" : "Fig. " + Esc(c.figure);
  if (c.source.empty()) return figure.empty() ? no_figure : figure;
  return Esc(c.source) + (figure.empty() ? "" : ", " + figure);
}

}  // namespace

std::string StudyAnchor(const std::string& study) { return "study-" + study; }

Json FindingJson(const Claim& c, const Finding& f) {
  Json j;
  j["id"] = c.id;
  j["text"] = c.text;
  j["figure"] = c.figure;
  if (!c.source.empty()) j["source"] = c.source;
  j["study"] = c.study;
  j["metric"] = c.metric;
  j["kind"] = ClaimKindName(c.kind);
  j["verdict"] = VerdictName(f.verdict);
  j["reason"] = f.reason;
  j["alpha"] = f.alpha;
  j["margin"] = f.margin;
  j["seeds"] = f.seeds;
  if (f.looks > 0) {
    j["look"] = f.look;
    j["looks"] = f.looks;
  }
  if (f.seeds_needed) j["seeds_needed_estimate"] = *f.seeds_needed;
  j["measured"] = f.measured;
  Json comps = Json::array();
  for (const Comparison& cmp : f.comparisons) {
    comps.push_back({{"label", cmp.label},
                     {"probability_of_improvement", cmp.probability.point},
                     {"ci", Json::array({cmp.probability.lower, cmp.probability.upper})},
                     {"confidence", cmp.confidence},
                     {"p_value", cmp.p_value},
                     {"equivalence_ci",
                      Json::array({cmp.equivalence.lower, cmp.equivalence.upper})},
                     {"equivalence_confidence", cmp.equivalence_confidence},
                     {"equivalence_p_value", cmp.equivalence_p_value},
                     {"equivalent", cmp.equivalent}});
  }
  j["comparisons"] = comps;
  if (c.kind == ClaimKind::kRate && f.verdict != Verdict::kNotMeasured) {
    j["rate"] = {{"of", c.other.empty() ? "the rate" : "the difference of rates"},
                 {"at", c.at},
                 {"point", f.rate.point},
                 {"ci", Json::array({f.rate.lower, f.rate.upper})},
                 {"confidence", f.rate_confidence}};
    if (c.other.empty()) j["rate"]["threshold"] = c.threshold;
  }
  if (c.kind == ClaimKind::kRatio && f.verdict != Verdict::kNotMeasured) {
    j["ratio"] = {{"point", f.ratio.point},
                  {"ci", Json::array({f.ratio.lower, f.ratio.upper})},
                  {"claimed", Json::array({c.ratio_low, c.ratio_high})}};
  }
  return j;
}

std::string FindingsTableRowsHtml(const std::vector<Claim>& claims,
                                  const std::vector<Finding>& findings,
                                  const std::string& no_figure) {
  QPOLE_CHECK_EQ(claims.size(), findings.size());
  std::string h;
  for (size_t i = 0; i < claims.size(); ++i) {
    const Claim& c = claims[i];
    const Finding& f = findings[i];
    h += "<tr><td>" + std::to_string(i + 1) + "</td><td>" + Esc(c.text);
    if (!c.note.empty()) h += "<br><span class=\"small\">" + Esc(c.note) + "</span>";
    h += "<br><span class=\"small\">study <a href=\"#" + Esc(StudyAnchor(c.study)) + "\">" +
         Esc(c.study) + "</a>, metric <code>" + Esc(c.metric) + "</code>, kind " +
         Esc(ClaimKindName(c.kind)) +
         "</span></td><td>" + SourceCell(c, no_figure) +
         "</td><td><ul class=\"measured\">";
    for (const std::string& m : f.measured) h += "<li>" + Esc(m) + "</li>";
    h += "</ul>";
    if (!f.comparison_lines.empty()) {
      h += std::string("<details><summary class=\"small\">") +
           (c.kind == ClaimKind::kAbove  ? "means against the threshold ("
            : c.kind == ClaimKind::kRate ? "rates and their equivalence test ("
                                         : "probabilities of improvement (") +
           std::to_string(f.comparison_lines.size()) + ")</summary><ul class=\"measured\">";
      for (const std::string& m : f.comparison_lines) h += "<li>" + Esc(m) + "</li>";
      h += "</ul></details>";
    }
    std::string seeds_line;
    if (f.verdict != Verdict::kNotMeasured) {
      seeds_line = std::to_string(f.seeds) + " seeds per point";
      if (f.looks > 0) {
        seeds_line += ", look " + std::to_string(f.look) + " of " + std::to_string(f.looks);
      }
      seeds_line += "; level " + FormatShort(f.alpha) + "; margin " + f.margin;
      if (f.seeds_needed) {
        seeds_line += "; a decision would need about " + FormatShort(*f.seeds_needed) +
                      " seeds per point (an estimate at the observed effect and spread)";
      }
    }
    h += "</td><td><span class=\"verdict " + VerdictClass(f.verdict) + "\">" +
         Esc(VerdictName(f.verdict)) + "</span><br><span class=\"small\">" + Esc(f.reason) +
         "</span>" +
         (seeds_line.empty() ? std::string()
                             : "<br><span class=\"small\">" + Esc(seeds_line) + "</span>") +
         "</td></tr>\n";
  }
  return h;
}

}  // namespace qpole
