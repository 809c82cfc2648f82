#include "jobs/tune_study.h"

#include <algorithm>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/error.h"
#include "core/io.h"
#include "report/tune_report.h"

namespace qpole {

namespace fs = std::filesystem;

fs::path PointTuneDirectory(const Study& study, size_t point, const fs::path& tune_dir) {
  const std::vector<StudyAxis>& axes = study.axes();
  if (axes.size() == 1 && axes[0].is_variant()) return tune_dir / study.points()[point].label;
  return tune_dir / study.points()[point].id;
}

namespace {

// The value of dotted `key` in a resolved config, as an integer (the budget).
int64_t ConfigInt(const std::string& resolved_toml, const std::string& key) {
  const toml::table t = toml::parse(resolved_toml);
  const std::optional<int64_t> v = t.at_path(key).value<int64_t>();
  QPOLE_CHECK(v.has_value());
  return *v;
}

// The space file of point `p`: the study's [set] (less the budget key) and
// the point's own keys added to the space's [set].
TuneSpace PointSpace(const Study& study, size_t p, const std::string& budget_key) {
  std::vector<SpaceSetting> extra;
  for (const auto& [key, text] : study.settings()) {
    if (key != budget_key) extra.push_back({key, text, study.file().string() + " ([set])"});
  }
  for (const std::vector<std::string>& s : study.PointSettings(p)) {
    if (s[0] != budget_key) extra.push_back({s[0], s[1], s[2]});
  }
  return TuneSpace::Load(study.tune_space(), extra);
}

}  // namespace

std::vector<TuneSpace> PointSpaces(const Study& study) {
  QPOLE_CHECK(!study.tune_space().empty());
  const std::string what = "study '" + study.name() + "' (" + study.file().string() +
                           "), study.tune = " + QuoteToml(study.tune_as_written());
  const TuneSpace plain = TuneSpace::Load(study.tune_space());
  if (plain.base_text() != ReadFile(study.base())) {
    throw Error(what + ": the space tunes " + plain.base_as_written() +
                ", not the study's base " + study.base_as_written() +
                "; a tuned study's points are tuned on its own base config");
  }
  for (const StudyRun& r : study.runs()) {
    const auto& ts = plain.tuning_seeds();
    const auto& ls = plain.last_rung_seeds();
    const bool tuning = std::find(ts.begin(), ts.end(), r.seed) != ts.end();
    if (tuning || std::find(ls.begin(), ls.end(), r.seed) != ls.end()) {
      throw Error(what + ": run " + r.id + " has seed " + std::to_string(r.seed) + ", one of " +
                  (tuning ? "the space's tuning seeds (tune.tuning_seeds)"
                          : "the space's last-rung seeds (tune.last_rung_seeds)") +
                  "; the study's runs must use seeds that tuning never saw");
    }
  }
  std::vector<TuneSpace> spaces;
  for (size_t p = 0; p < study.points().size(); ++p) {
    const int64_t budget = ConfigInt(study.PointConfig(p), plain.budget_key());
    if (budget != plain.rungs().back().budget) {
      throw Error(what + ": point " + study.points()[p].label + " trains " +
                  plain.budget_key() + " = " + std::to_string(budget) +
                  " but the space tunes at " + std::to_string(plain.rungs().back().budget) +
                  " (tune.steps); tune at the budget the study trains");
    }
    spaces.push_back(PointSpace(study, p, plain.budget_key()));
  }
  return spaces;
}

TunedStudyResult TuneStudyPoints(Study& study, const fs::path& tune_dir,
                                 const TuneOptions& options, bool write_reports) {
  QPOLE_CHECK(!options.list);
  // Everything is checked before the first tuning starts.
  const std::vector<TuneSpace> spaces = PointSpaces(study);

  TunedStudyResult result;
  std::vector<std::vector<std::pair<std::string, std::string>>> values(spaces.size());
  for (size_t p = 0; p < spaces.size(); ++p) {
    const TuneSpace& space = spaces[p];
    TuneOptions o = options;
    o.out_dir = PointTuneDirectory(study, p, tune_dir);
    if (o.progress) {
      std::fprintf(stderr, "tuning %s, point %s (%zu of %zu) into %s\n", study.name().c_str(),
                   study.points()[p].label.c_str(), p + 1, spaces.size(), o.out_dir.c_str());
    }
    const TuneResult r = RunTune(space, o);
    if (write_reports && !r.stopped) WriteTuneReport(space, r, o.out_dir);
    result.runs_trained += r.runs_trained;
    result.runs_skipped += r.runs_skipped;
    const std::string point_dir = o.out_dir.filename().string();
    for (const std::string& f : r.failed) result.failed.push_back(point_dir + "/" + f);
    if (r.stopped) {
      result.stopped = true;
      return result;
    }
    result.best_ids.push_back(r.base_kept ? "base, kept over " + r.best_id : r.best_id);
    const std::vector<std::string> best = PresetValues(space, r);
    for (size_t i = 0; i < space.keys().size(); ++i) {
      values[p].emplace_back(space.keys()[i].key, best[i]);
    }
  }
  for (size_t p = 0; p < spaces.size(); ++p) {
    study.SetTunedValues(p, values[p],
                         (PointTuneDirectory(study, p, tune_dir) / "best.toml").string() +
                             " (trial " + result.best_ids[p] + ")");
  }
  return result;
}

}  // namespace qpole
