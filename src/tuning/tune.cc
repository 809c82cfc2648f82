#include "tuning/tune.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "config/schema.h"
#include "config/toml_doc.h"
#include "core/error.h"
#include "core/io.h"
#include "core/portable_math.h"
#include "core/random.h"
#include "studies/aggregate.h"
#include "run/progress.h"
#include "run/run_config.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "plot/figure.h"
#include "stats/stats.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr char kFormat[] = "qpole-tune/1";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string JoinInts(const std::vector<int64_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}


// The text of a generated study file.
std::string StudyFileText(const TuneSpace& space, const std::string& name,
                          const std::string& description, const std::vector<int64_t>& seeds,
                          int64_t budget,
                          const std::vector<std::pair<std::string, std::string>>& variants) {
  std::string t = "# Written by qpole tune from " + space.file().string() +
                  "; rerun 'qpole tune' rather than editing it.\n";
  t += "[study]\n";
  t += "name = " + QuoteToml(name) + "\n";
  t += "description = " + QuoteToml(description) + "\n";
  t += "base = \"../base.toml\"\n";
  t += "seed_list = " + JoinInts(seeds) + "\n";
  t += "metrics = [" + QuoteToml(TuneStudyMetric(space.metric())) + "]\n";
  t += "keep_checkpoints = false\n\n[set]\n";
  for (const auto& [key, text] : space.settings()) t += QuoteToml(key) + " = " + text + "\n";
  t += QuoteToml(space.budget_key()) + " = " + std::to_string(budget) + "\n\n[variants]\n";
  for (const auto& [vname, body] : variants) t += vname + " = { " + body + " }\n";
  return t;
}

std::string RungDescription(const TuneSpace& space, size_t k, size_t trials) {
  return "qpole tune " + space.name() + ": rung " + std::to_string(k + 1) + " of " +
         std::to_string(space.rungs().size()) + ", " + std::to_string(trials) + " trials at " +
         space.budget_key() + " = " + std::to_string(space.rungs()[k].budget);
}

// The study file of rung k, training `trials` (trial indices).
std::string RungStudyText(const TuneSpace& space, size_t k, const std::vector<size_t>& trials) {
  std::vector<std::pair<std::string, std::string>> variants;
  for (size_t t : trials) variants.emplace_back(space.TrialName(t), space.TrialInlineTable(t));
  return StudyFileText(space, space.name() + ".rung-" + std::to_string(k),
                       RungDescription(space, k, trials.size()), space.RungSeeds(k),
                       space.rungs()[k].budget, variants);
}

// Turns `dir`, a tuning of `space` with fewer trials (another --trials),
// into the start of one with space.trials(): rung 0 keeps its finished runs,
// since a trial's values, the rung-0 budget and seeds do not depend on the
// trial count, and gets the new rung-0 study; everything after rung 0 (whose
// promotions change) and the outputs are removed, to be made again. Each
// step can be redone, so a run killed here is finished by the next.
void ExtendTuning(const TuneSpace& space, const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "space.toml" || name == "base.toml" || name == "studies" || name == "rung-0") continue;
    fs::remove_all(e.path());
  }
  for (const auto& e : fs::directory_iterator(dir / "studies")) {
    if (e.path().filename() != "rung-0.toml") fs::remove_all(e.path());
  }
  const fs::path file = dir / "studies" / "rung-0.toml", rung0 = dir / "rung-0";
  if (!fs::exists(file, ec)) {
    fs::remove_all(rung0);
    return;
  }
  std::vector<size_t> first(space.rungs()[0].trials);
  for (size_t i = 0; i < first.size(); ++i) first[i] = i;
  if (space.base_trial() && space.rungs().size() == 1) first.push_back(space.trials());
  const Study old = Study::Load(file);
  WriteFileAtomic(file, RungStudyText(space, 0, first));
  const Study now = Study::Load(file);
  // An old run is kept where the new study has the same run (id, trial and
  // seed): always, unless the point ids grew a digit (past 100 trials) or
  // a one-rung tuning's base trial moved.
  bool same = old.seeds() == now.seeds();
  for (const StudyRun& r : old.runs()) {
    if (!same || r.point >= now.points().size()) {
      same = false;
      break;
    }
    const StudyRun& n = now.runs()[r.seed_index * now.points().size() + r.point];
    same = n.id == r.id && n.seed == r.seed &&
           now.points()[r.point].label == old.points()[r.point].label;
  }
  if (!same || !fs::exists(rung0 / "runs", ec)) {
    fs::remove_all(rung0);
    return;
  }
  for (const auto& e : fs::directory_iterator(rung0)) {
    if (e.path().filename() != "runs") fs::remove_all(e.path());
  }
  WriteFileAtomic(rung0 / "study.json", StudyJson(now));
}

// Runs the study in `study_file` (written first when its contents changed)
// into `dir`; returns, per point, the metric's value for each seed (NaN for a
// failed run). `stopped` is set when keep_going stopped it.
struct GeneratedStudyResult {
  std::vector<std::vector<double>> values;  // points x seeds
  // The same for the final network's and the kept network's mean return
  // (eval_final.mean, eval.mean), NaN where a run writes none.
  std::vector<std::vector<double>> final_values, kept_values;
  bool stopped = false;
};

GeneratedStudyResult RunGeneratedStudy(const TuneSpace& space, const std::string& text,
                               const fs::path& study_file, const fs::path& dir,
                               const TuneOptions& opt, TuneResult& result) {
  if (!fs::exists(study_file) || ReadFile(study_file) != text) {
    WriteFileAtomic(study_file, text);
  }
  const Study study = Study::Load(study_file);
  GeneratedStudyResult out;
  if (opt.list) {
    std::error_code ec;
    for (const StudyRun& r : study.runs()) {
      if (fs::exists(dir / "runs" / r.id / "summary.json", ec)) continue;
      PrepareStudyDirectory(study, dir);
      result.listed = ListRuns(study, dir, opt.program);
      out.stopped = true;
      return out;
    }
  }
  SweepOptions so;
  so.out_dir = dir;
  static_cast<Execution&>(so) = opt;
  SweepResult sr = RunSweep(study, so);
  result.runs_trained += sr.trained;
  result.runs_skipped += sr.skipped;
  for (const std::string& f : sr.failed) result.failed.push_back(dir.filename().string() + "/" + f);
  if (sr.stopped) {
    out.stopped = true;
    return out;
  }
  const size_t points = study.points().size();
  out.values.assign(points, std::vector<double>(study.seeds(), kNaN));
  out.final_values = out.kept_values = out.values;
  for (const StudyRun& r : study.runs()) {
    const fs::path summary = dir / "runs" / r.id / "summary.json";
    std::error_code ec;
    if (!fs::exists(summary, ec)) continue;  // a failed run
    const auto run_summary = ReadRunSummary(dir / "runs" / r.id);
    const RunMetric final_mean = ReadSummaryMetric(run_summary, "eval_final.mean");
    const RunMetric kept_mean = ReadSummaryMetric(run_summary, TuneStudyMetric("eval.mean"));
    if (final_mean.present) out.final_values[r.point][r.seed_index] = final_mean.value;
    if (kept_mean.present) out.kept_values[r.point][r.seed_index] = kept_mean.value;
    RunMetric m = ReadSummaryMetric(run_summary, TuneStudyMetric(space.metric()));
    if (!m.present) {
      throw Error("objective metric '" + space.metric() + "' (" + space.file().string() +
                  ", objective.metric) is not in " + summary.string());
    }
    out.values[r.point][r.seed_index] = m.value;
  }
  return out;
}

// The base config as the space file names it: "../base/dqn.toml (relative
// to the space file)", or an absolute path as it is.
std::string BaseAsNamed(const TuneSpace& space) {
  return space.base_as_written() + (fs::path(space.base_as_written()).is_absolute()
                                        ? std::string(" (an absolute path)")
                                        : std::string(" (relative to the space file)"));
}

void PrepareTuneDirectory(const TuneSpace& space, const fs::path& dir) {
  std::error_code ec;
  const fs::path copy = dir / "space.toml";
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw Error("output directory '" + dir.string() + "' exists and is not a directory");
  }
  bool extend = false;
  if (fs::exists(copy, ec)) {
    const std::string held = ReadFile(copy);
    const std::optional<size_t> had = held == space.text() ? std::nullopt : space.TrialsOfCopy(held);
    if (held != space.text() && !had) {
      throw Error("output directory '" + dir.string() + "' holds a tuning of another space "
                  "file (its space.toml differs from " + space.file().string() +
                  "); nothing was changed. Choose another --out (or delete that directory)");
    }
    if (had && *had > space.trials()) {
      throw Error("output directory '" + dir.string() + "' holds a tuning of " +
                  std::to_string(*had) + " trials, more than " + std::to_string(space.trials()) +
                  "; --trials can add trials to a tuning, not remove them: give --trials " +
                  std::to_string(*had) + " or more (or choose another --out)");
    }
    extend = had.has_value();
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    throw Error("output directory '" + dir.string() + "' is not empty and holds no space.toml, "
                "so it is not a tuning directory; choose another --out");
  }
  const fs::path base = dir / "base.toml";
  if (fs::exists(base, ec) && ReadFile(base) != space.base_text()) {
    throw Error("output directory '" + dir.string() + "' holds a tuning of another base config "
                "(its base.toml differs from " + space.base_as_written() +
                (fs::path(space.base_as_written()).is_absolute()
                     ? std::string()
                     : ", relative to " + space.file().string()) +
                "); nothing was changed. Choose another --out");
  }
  EnsureWritableDirectory(dir);
  EnsureWritableDirectory(dir / "studies");
  if (!fs::exists(base, ec)) WriteFileAtomic(base, space.base_text());
  if (extend) {
    ExtendTuning(space, dir);
    WriteFileAtomic(copy, space.text());  // last: until then a rerun extends again
  }
  if (!fs::exists(copy, ec)) WriteFileAtomic(copy, space.text());
}

// The warning a tuning gives when its winner does worse on the held-out
// seeds than the base: the winner's 95% bootstrap interval of the held-out
// mean lies entirely below the base's (entirely above when minimizing).
// Empty otherwise, and when the base won or an interval is undefined.
std::string HeldoutWarning(const TuneSpace& space, const TuneResult& r) {
  if (r.base_won || space.heldout_seeds().empty()) return "";
  const bool worse = space.maximize() ? r.best.ci_high < r.base.ci_low
                                      : r.best.ci_low > r.base.ci_high;  // false on NaN
  if (!worse) return "";
  auto interval = [](const HeldoutResult& h) {
    return FormatScore(h.mean) + " [" + FormatScore(h.ci_low) + ", " + FormatScore(h.ci_high) +
           "]";
  };
  return "Warning: on the held-out seeds the winner " + r.best_id + " does worse than the base "
         "config: its mean " + space.metric() + " " + interval(r.best) + " lies entirely " +
         (space.maximize() ? "below" : "above") + " the base's " + interval(r.base) +
         " (95% bootstrap intervals); the base may be the better preset.";
}

// How many of `values` reach `threshold`; -1 when one is NaN (a run that
// failed or does not write the metric).
int64_t CountSolved(const std::vector<double>& values, double threshold) {
  int64_t solved = 0;
  for (double v : values) {
    if (std::isnan(v)) return -1;
    solved += v >= threshold ? 1 : 0;
  }
  return solved;
}

HeldoutResult ReadHeldout(const Json& summary, size_t point, const TuneSpace& space,
                          const GeneratedStudyResult& held) {
  HeldoutResult h;
  h.values = held.values[point];
  h.score = space.Score(h.values);
  h.solved_final = CountSolved(held.final_values[point], space.solve_threshold());
  h.solved_kept = CountSolved(held.kept_values[point], space.solve_threshold());
  const Json& m =
      summary.at("points").at(point).at("metrics").at(TuneStudyMetric(space.metric()));
  auto num = [](const Json& j) { return j.is_number() ? j.get<double>() : kNaN; };
  h.mean = num(m.at("mean"));
  if (m.at("mean_ci").is_array()) {
    h.ci_low = num(m.at("mean_ci").at(0));
    h.ci_high = num(m.at("mean_ci").at(1));
  } else {
    h.ci_low = h.ci_high = kNaN;
  }
  return h;
}

Json NumJson(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

Json HeldoutJson(const HeldoutResult& h) {
  Json values = Json::array();
  for (double v : h.values) values.push_back(NumJson(v));
  Json j = {{"score", NumJson(h.score)},
            {"mean", NumJson(h.mean)},
            {"mean_ci", Json::array({NumJson(h.ci_low), NumJson(h.ci_high)})},
            {"values", values}};
  auto count = [](int64_t n) { return n < 0 ? Json(nullptr) : Json(n); };
  j["solved_final"] = count(h.solved_final);
  j["solved_kept"] = count(h.solved_kept);
  return j;
}

// The held-out solve counts (final network, kept network) that both the
// winner and the base have: the ones the keep-base rule compares.
std::vector<std::pair<int64_t, int64_t>> ComparedCounts(const TuneResult& r) {
  std::vector<std::pair<int64_t, int64_t>> counts;
  for (auto count : {&HeldoutResult::solved_final, &HeldoutResult::solved_kept}) {
    if (r.best.*count >= 0 && r.base.*count >= 0) counts.emplace_back(r.best.*count, r.base.*count);
  }
  return counts;
}

// `text` as comment lines of at most 80 columns ("# " and words; a word
// longer than a line gets its own).
std::string CommentLines(const std::string& text) {
  std::string out, line = "#";
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (line.size() > 1 && line.size() + 1 + word.size() > 80) {
      out += line + "\n";
      line = "#";
    }
    line += " " + word;
    start = end + 1;
  }
  return out + line + "\n";
}

// The sentence that says which config best.toml holds and why.
std::string DescribePreset(const TuneSpace& space, const TuneResult& r) {
  if (r.base_won) return "Preset: the base config (the base trial won the tuning).";
  if (space.heldout_seeds().empty()) {
    return "Preset: trial " + r.best_id + " (no held-out seeds to check it against the base).";
  }
  auto compare = [](int64_t best, int64_t base) {
    if (best < 0 || base < 0) return std::string("n/a");
    return std::to_string(best) + (best >= base ? " >= " : " < ") + std::to_string(base);
  };
  // The objective that breaks a tie of the counts: the score, or under
  // solve_rate (whose score is a count's share) the mean.
  const bool rate = space.aggregate() == "solve_rate";
  const std::string objective =
      "held-out " + std::string(rate ? "mean" : space.aggregate()) + " " +
      FormatScore(rate ? r.best.mean : r.best.score) + " against the base's " +
      FormatScore(rate ? r.base.mean : r.base.score);
  const std::string measure =
      ComparedCounts(r).empty()
          ? objective
          : "held-out seeds solved, the winner's against the base's: final network " +
                compare(r.best.solved_final, r.base.solved_final) + ", kept network " +
                compare(r.best.solved_kept, r.base.solved_kept) + "; " + objective;
  if (r.base_kept) {
    return "Preset: the base config, kept: the winner " + r.best_id +
           " does worse than the base on the held-out seeds (" + measure +
           "); a tuned config replaces its base only when it solves at least as many "
           "held-out seeds with its final network and with its kept one, and on a tie "
           "scores at least as well (docs/tuning.md).";
  }
  return "Preset: trial " + r.best_id + ", at least as good as the base on the held-out seeds (" +
         measure + ").";
}

Json PresetJson(const TuneSpace& space, const TuneResult& r) {
  const std::vector<std::string> v = PresetValues(space, r);
  Json values = Json::object();
  for (size_t i = 0; i < v.size(); ++i) values[space.keys()[i].key] = TomlTextToJson(v[i]);
  return values;
}

std::string Describe(const SearchKey& k) {
  std::string s = std::string(SearchKindName(k.kind)) + " ";
  if (k.kind == SearchKey::Kind::kChoice) {
    s += "[";
    for (size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + k.choices[i];
    return s + "]";
  }
  if (k.kind == SearchKey::Kind::kInteger) {
    return s + "[" + std::to_string(k.int_low) + ", " + std::to_string(k.int_high) + "]";
  }
  return s + "[" + FormatDouble(k.low) + ", " + FormatDouble(k.high) + "]";
}

}  // namespace

std::string FormatScore(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::vector<std::string> PresetValues(const TuneSpace& space, const TuneResult& r) {
  if (r.base_kept) return space.base_values();
  return space.Sample(r.halving.best);
}

bool WinnerHoldsUp(const TuneSpace& space, const TuneResult& r) {
  bool tied = true;
  for (const auto& [best, base] : ComparedCounts(r)) {
    if (best < base) return false;
    tied = tied && best == base;
  }
  if (!tied) return true;
  auto at_least = [&](double best, double base) {
    return space.maximize() ? best >= base : best <= base;
  };
  if (r.best.score != r.base.score || space.aggregate() != "solve_rate") {
    return at_least(r.best.score, r.base.score);
  }
  return r.best.mean >= r.base.mean;
}

std::string DescribeHeldoutSolved(const TuneSpace& space, const TuneResult& r) {
  auto count = [](int64_t n) { return n < 0 ? std::string("n/a") : std::to_string(n); };
  auto both = [&](const HeldoutResult& h) {
    return count(h.solved_final) + " / " + count(h.solved_kept) + " of " +
           std::to_string(h.values.size());
  };
  return "solved on the held-out seeds (>= " + FormatScore(space.solve_threshold()) +
         "), final / kept network: this config " + both(r.best) +
         (r.base_won ? std::string(" (the base trial won)") : ", base config " + both(r.base));
}

std::string DescribeHeldout(const TuneSpace& space, const HeldoutResult& h) {
  std::string s =
      space.aggregate() == "mean" ? "" : space.aggregate() + " " + FormatScore(h.score) + ", ";
  if (space.aggregate() == "solve_rate") {
    size_t solved = 0;
    for (double v : h.values) solved += v >= space.solve_threshold() ? 1 : 0;
    s += std::to_string(solved) + " of " + std::to_string(h.values.size()) + " seeds with " +
         space.metric() + " >= " + FormatScore(space.solve_threshold()) + ", ";
  }
  return s + "mean " + FormatScore(h.mean) + ", 95% bootstrap interval [" +
         FormatScore(h.ci_low) + ", " + FormatScore(h.ci_high) + "] over " +
         std::to_string(h.values.size()) + " seeds";
}

namespace {

std::string BestToml(const TuneSpace& space, const TuneResult& r) {
  const std::vector<Rung>& rungs = space.rungs();
  const size_t best = r.halving.best;
  std::string h;
  h += "# Made by 'qpole tune " + space.file().string() + "': random search with successive\n";
  h += "# halving (Li et al. 2017), the best of " + std::to_string(space.trials()) +
       " configs drawn with seed " + std::to_string(space.seed()) +
       (space.base_trial() ? ",\n# and the base config" : "") + ".\n";
  h += "# Base: " + BaseAsNamed(space) + ".\n";
  h += "# Searched:\n";
  for (const SearchKey& k : space.keys()) h += "#   " + k.key + ": " + Describe(k) + "\n";
  h += "# Budget (" + space.budget_key() + ", eta " + std::to_string(space.eta()) + "):";
  for (size_t k = 0; k < rungs.size(); ++k) {
    h += (k ? "," : "") + std::string(" ") + std::to_string(r.halving.trials[k].size()) + " x " +
         std::to_string(rungs[k].budget);
  }
  h += "\n# Tuning seeds: " + JoinInts(space.tuning_seeds()) + "\n";
  if (!space.last_rung_seeds().empty()) {
    h += "# Last rung's seeds: " + JoinInts(space.last_rung_seeds()) + "\n";
  }
  const std::string rung_seeds =
      space.last_rung_seeds().empty() ? "the tuning seeds" : "each rung's seeds";
  if (space.aggregate() == "solve_rate") {
    h += "# Objective: maximize the solve rate, the fraction of " + rung_seeds + " whose " +
         space.metric() + " >= " + FormatScore(space.solve_threshold()) +
         " (ties: the higher mean)\n";
  } else {
    h += "# Objective: " + std::string(space.maximize() ? "maximize" : "minimize") + " the " +
         space.aggregate() + (space.last_rung_seeds().empty() ? " over the tuning" : " over each rung's") +
         " seeds of " + space.metric() + "\n";
  }
  const auto& last_trials = r.halving.trials.back();
  const size_t at = std::find(last_trials.begin(), last_trials.end(), best) - last_trials.begin();
  h += "# Best: trial " + r.best_id + ", objective " +
       FormatScore(r.halving.scores.back()[at]) + " at " +
       space.budget_key() + " = " + std::to_string(rungs.back().budget) + "\n";
  if (space.heldout_seeds().empty()) {
    h += "# Held-out seeds: none (not evaluated here)\n";
  } else {
    h += "# Held-out seeds: " + JoinInts(space.heldout_seeds()) + "\n";
    h += "# Held-out " + space.metric() + " at " + space.budget_key() + " = " +
         std::to_string(rungs.back().budget) + ":\n";
    h += "#   this config: " + DescribeHeldout(space, r.best) + "\n";
    h += "#   base config: " +
         (r.base_won ? std::string("this config (the base trial won)")
                     : DescribeHeldout(space, r.base)) +
         "\n";
    h += "#   " + DescribeHeldoutSolved(space, r) + "\n";
    if (!r.warning.empty()) h += "# " + r.warning + "\n";
  }
  h += CommentLines(r.preset);
  return h + space.ResolvedConfig(PresetValues(space, r), rungs.back().budget);
}

}  // namespace

namespace {

// Per trial, per rung, the objective's values over the rung's seeds.
using SeedValues = std::vector<std::vector<std::vector<double>>>;

// Runs successive halving on `space`, each rung a generated study in `dir`.
// Sets `stopped` when a rung's study stopped (keep_going, options.list);
// the scores of that rung and the later ones are then NaN.
HalvingResult HalveTrials(const TuneSpace& space, const TuneOptions& opt, TuneResult& result,
                          SeedValues& seed_values, bool& stopped) {
  const fs::path& dir = opt.out_dir;
  RungEvaluator evaluate = [&](size_t k, const std::vector<size_t>& trials) -> RungScores {
    std::vector<double> scores(trials.size(), kNaN);
    std::vector<double> tie_breaks(space.has_tie_break() ? trials.size() : 0, kNaN);
    if (stopped) return {scores, tie_breaks};
    const std::string rung = "rung-" + std::to_string(k);
    const std::vector<int64_t>& seeds = space.RungSeeds(k);
    if (opt.progress) {
      std::fprintf(stderr, "%s (%zu seeds, %zu runs)\n", RungDescription(space, k, trials.size()).c_str(),
                   seeds.size(), trials.size() * seeds.size());
    }
    GeneratedStudyResult o = RunGeneratedStudy(space, RungStudyText(space, k, trials),
                                       dir / "studies" / (rung + ".toml"), dir / rung, opt, result);
    if (o.stopped) {
      stopped = true;
      return {scores, tie_breaks};
    }
    for (size_t i = 0; i < trials.size(); ++i) {
      seed_values[trials[i]][k] = o.values[i];
      scores[i] = space.Score(o.values[i]);
      if (space.has_tie_break()) tie_breaks[i] = space.TieBreak(o.values[i]);
    }
    return {scores, tie_breaks};
  };
  std::optional<size_t> finalist;
  if (space.base_trial()) finalist = space.trials();
  return SuccessiveHalving(space.rungs(), space.maximize(), evaluate, finalist);
}

// Held-out: the best and the base config at the full budget; the base
// alone when it is the best, rather than the same runs twice. Fills
// result.best, result.base and result.warning; returns false when the
// held-out study stopped (keep_going, options.list).
bool RunHeldout(const TuneSpace& space, const TuneOptions& opt, TuneResult& result) {
  const fs::path& dir = opt.out_dir;
  const size_t best = result.halving.best;
  if (opt.progress) {
    if (result.base_won) {
      std::fprintf(stderr, "held-out: the base config (the best) on %zu seeds\n",
                   space.heldout_seeds().size());
    } else {
      std::fprintf(stderr, "held-out: best (%s) and base on %zu seeds\n",
                   result.best_id.c_str(), space.heldout_seeds().size());
    }
  }
  std::vector<std::pair<std::string, std::string>> variants = {{"base", ""}};
  if (!result.base_won) variants.insert(variants.begin(), {"best", space.TrialInlineTable(best)});
  GeneratedStudyResult held = RunGeneratedStudy(
      space,
      StudyFileText(space, space.name() + ".heldout",
                    "qpole tune " + space.name() +
                        (result.base_won ? ": the base config, the best, on the held-out seeds"
                                         : ": best (" + result.best_id +
                                               ") and base on the held-out seeds"),
                    space.heldout_seeds(), space.rungs().back().budget, variants),
      dir / "studies" / "heldout.toml", dir / "heldout", opt, result);
  if (held.stopped) return false;
  const Json summary = Json::parse(ReadFile(dir / "heldout" / "summary.json"));
  result.best = ReadHeldout(summary, 0, space, held);
  result.base = result.base_won ? result.best : ReadHeldout(summary, 1, space, held);
  result.warning = HeldoutWarning(space, result);
  result.base_kept = !result.base_won && !WinnerHoldsUp(space, result);
  return true;
}

// tune.json's "keys": each searched key and its distribution.
Json KeysJson(const TuneSpace& space) {
  Json keys = Json::array();
  for (const SearchKey& k : space.keys()) {
    Json jk = {{"key", k.key}, {"kind", SearchKindName(k.kind)}};
    if (k.kind == SearchKey::Kind::kChoice) {
      Json c = Json::array();
      for (const std::string& v : k.choices) c.push_back(TomlTextToJson(v));
      jk["choices"] = c;
    } else if (k.kind == SearchKey::Kind::kInteger) {
      jk["low"] = k.int_low;
      jk["high"] = k.int_high;
    } else {
      jk["low"] = k.low;
      jk["high"] = k.high;
    }
    keys.push_back(jk);
  }
  return keys;
}

// tune.json's "trials": per trial its values, the rungs it reached and its
// scores and per-seed values there.
Json TrialsJson(const TuneSpace& space, const TuneResult& result, const SeedValues& seed_values) {
  Json trials = Json::array();
  for (size_t t = 0; t < space.candidates(); ++t) {
    const std::vector<std::string> v = space.Sample(t);
    Json values = Json::object();
    for (size_t i = 0; i < v.size(); ++i) values[space.keys()[i].key] = TomlTextToJson(v[i]);
    Json scores = Json::array(), per_seed = Json::array();
    size_t last = 0;
    for (size_t k = 0; k < space.rungs().size(); ++k) {
      const auto& ts = result.halving.trials[k];
      auto it = std::find(ts.begin(), ts.end(), t);
      if (it == ts.end() && t == space.trials()) {
        // The base trial skips the rungs before the last: null there.
        scores.push_back(nullptr);
        per_seed.push_back(Json::array());
        continue;
      }
      if (it == ts.end()) break;
      last = k;
      scores.push_back(NumJson(result.halving.scores[k][it - ts.begin()]));
      Json sv = Json::array();
      for (double x : seed_values[t][k]) sv.push_back(NumJson(x));
      per_seed.push_back(sv);
    }
    trials.push_back({{"id", space.TrialName(t)}, {"index", t}, {"values", values},
                      {"last_rung", last}, {"scores", scores}, {"seed_values", per_seed}});
  }
  return trials;
}

// The text of tune.json (format kFormat).
std::string TuneJson(const TuneSpace& space, const TuneResult& result,
                     const SeedValues& seed_values) {
  const std::vector<Rung>& rungs = space.rungs();
  Json j;
  j["format"] = kFormat;
  j["name"] = space.name();
  j["space"] = space.file().string();
  j["base"] = space.base_as_written();
  j["seed"] = space.seed();
  j["eta"] = space.eta();
  j["budget_key"] = space.budget_key();
  Json jr = Json::array();
  for (size_t k = 0; k < rungs.size(); ++k) {
    jr.push_back({{"rung", k}, {"trials", result.halving.trials[k].size()},
                  {"budget", rungs[k].budget},
                  {"study", "rung-" + std::to_string(k)}});
  }
  j["rungs"] = jr;
  j["tuning_seeds"] = space.tuning_seeds();
  if (!space.last_rung_seeds().empty()) j["last_rung_seeds"] = space.last_rung_seeds();
  j["heldout_seeds"] = space.heldout_seeds();
  j["objective"] = {{"metric", space.metric()},
                    {"direction", space.maximize() ? "maximize" : "minimize"},
                    {"aggregate", space.aggregate()}};
  if (space.aggregate() == "solve_rate") {
    j["objective"]["solve_threshold"] = space.solve_threshold();
  }
  j["keys"] = KeysJson(space);
  const Json trials = TrialsJson(space, result, seed_values);
  j["trials"] = trials;
  const size_t best = result.halving.best;
  j["best"] = {{"id", result.best_id},
               {"index", best},
               {"values", trials[best]["values"]},
               {"base_won", result.base_won}};
  j["preset"] = {{"id", result.base_won || result.base_kept ? "base" : result.best_id},
                 {"base_kept", result.base_kept},
                 {"values", PresetJson(space, result)},
                 {"why", result.preset}};
  if (space.heldout_seeds().empty()) {
    j["heldout"] = nullptr;
  } else {
    j["heldout"] = {{"study", "heldout"},
                    {"seeds", space.heldout_seeds()},
                    {"best", HeldoutJson(result.best)},
                    {"base", HeldoutJson(result.base)}};
    if (!result.warning.empty()) j["heldout"]["warning"] = result.warning;
  }
  return j.dump(2) + "\n";
}

}  // namespace

TuneResult RunTune(const TuneSpace& space, const TuneOptions& opt) {
  const fs::path& dir = opt.out_dir;
  PrepareTuneDirectory(space, dir);
  Progress clock(false);
  TuneResult result;
  SeedValues seed_values(space.candidates(),
                         std::vector<std::vector<double>>(space.rungs().size()));
  bool stopped = false;
  result.halving = HalveTrials(space, opt, result, seed_values, stopped);
  if (stopped) {
    result.stopped = true;
    return result;
  }
  result.best_id = space.TrialName(result.halving.best);
  result.base_won = space.base_trial() && result.halving.best == space.trials();
  if (!space.heldout_seeds().empty() && !RunHeldout(space, opt, result)) {
    result.stopped = true;
    return result;
  }
  result.preset = DescribePreset(space, result);
  WriteFileAtomic(dir / "tune.json", TuneJson(space, result, seed_values));
  WriteFileAtomic(dir / "best.toml", BestToml(space, result));
  result.wall_seconds = clock.ElapsedSeconds();
  std::sort(result.failed.begin(), result.failed.end());
  return result;
}

}  // namespace qpole
