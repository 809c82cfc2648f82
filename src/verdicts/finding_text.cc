#include "verdicts/finding_text.h"

#include <cstdio>

#include "studies/study_data.h"

namespace qpole {
namespace finding_text {

std::string Fmt(double v) { return FormatShort(v); }

std::string Interval(const Estimate& e) { return "[" + Fmt(e.lower) + ", " + Fmt(e.upper) + "]"; }

std::string Percent(double confidence) {
  char buf[32];
  const double pct = 100.0 * confidence;
  std::snprintf(buf, sizeof buf, pct > 99.9 && pct < 100.0 ? "%.2f%%" : "%.1f%%", pct);
  return buf;
}

bool TooFewRuns(const std::vector<const PointSample*>& samples, Finding& f) {
  for (const PointSample* s : samples) {
    if (s->values.size() < kMinRunsForVerdict) {
      f.verdict = Verdict::kInconclusive;
      f.reason = "only " + std::to_string(s->values.size()) + " run(s) at " + s->label +
                 "; a verdict needs at least " + std::to_string(kMinRunsForVerdict) +
                 " per point";
      return true;
    }
  }
  return false;
}

}  // namespace finding_text
}  // namespace qpole
