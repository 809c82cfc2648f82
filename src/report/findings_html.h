// One claim's verdict as every page writes it (report.html and `qpole
// judge`'s page, report/judge_values.h), so that a verdict reads the same
// everywhere: its findings.json entry and its row of the findings table.
#ifndef QPOLE_REPORT_FINDINGS_HTML_H_
#define QPOLE_REPORT_FINDINGS_HTML_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verdicts/claims.h"
#include "verdicts/findings.h"

namespace qpole {

// findings.json's entry for one claim: id, text, figure, source (when
// given), study, metric,
// kind, verdict, reason, level, margin, seeds (and the look), the measured
// lines, each comparison with its intervals, and a ratio claim's interval.
nlohmann::ordered_json FindingJson(const Claim& claim, const Finding& finding);

// The findings table's rows (<tr> elements of five cells: number, claim,
// source, what was measured, verdict), one per claim (claims[i] judged as
// findings[i]), each linking its study to the anchor StudyAnchor(c.study).
// The source cell is the claim's source and figure ("the seed report, Fig.
// 3"), or `no_figure` (HTML) for a claim with neither.
// REQUIRES: claims.size() == findings.size().
std::string FindingsTableRowsHtml(const std::vector<Claim>& claims,
                                  const std::vector<Finding>& findings,
                                  const std::string& no_figure = "beyond the report");

// The id of a study's section on a page: "study-<name>".
std::string StudyAnchor(const std::string& study);

}  // namespace qpole

#endif  // QPOLE_REPORT_FINDINGS_HTML_H_
