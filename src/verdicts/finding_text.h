// The text and the guard that every verdict's finding shares (findings.cc,
// judge_rate.cc): numbers, intervals and confidence levels as findings print
// them, and the too-few-runs guard.
#ifndef QPOLE_VERDICTS_FINDING_TEXT_H_
#define QPOLE_VERDICTS_FINDING_TEXT_H_

#include <string>
#include <vector>

#include "stats/stats.h"
#include "verdicts/findings.h"

namespace qpole {
namespace finding_text {

// A number as findings print it (FormatShort).
std::string Fmt(double v);

// "[lower, upper]".
std::string Interval(const Estimate& e);

// "98.3%": a confidence level to one decimal (two below 1%, as 99.95%).
std::string Percent(double confidence);

// Makes `f` inconclusive when a sample has fewer than kMinRunsForVerdict
// runs; returns whether it did.
bool TooFewRuns(const std::vector<const PointSample*>& samples, Finding& f);

}  // namespace finding_text
}  // namespace qpole

#endif  // QPOLE_VERDICTS_FINDING_TEXT_H_
