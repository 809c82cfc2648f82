// Running a tuning: random search with successive halving over env steps
// (tuning/successive_halving.h) on a space file (tuning/
// tune_space.h), each rung an ordinary study swept by RunSweep
// (studies/sweep.h), then the best and the base config on the held-out
// seeds. docs/tuning.md is the manual.
//
// The tuning directory (TuneOptions::out_dir) holds:
//   space.toml, base.toml   copies of TuneSpace::text() and the base config;
//                           a rerun with another space, base or extras is
//                           refused
//   studies/rung-<k>.toml   the study file of rung k (studies/study.h),
//   rung-<k>/               and its study directory
//   studies/heldout.toml,   the held-out study (the best and the base config,
//   heldout/                or the base alone when it won) and its directory
//   tune.json               the trial table (format "qpole-tune/1")
//   best.toml               the preset: the best config, or the base when
//                           the best solves fewer held-out seeds than it
//                           (TuneResult::base_kept), with a comment header
//                           that records how it was tuned, the held-out
//                           seeds solved by each config's final and kept
//                           networks, and which config it holds and why
//   report.html, figures/   the trial table and the objective against each
//                           key, written by the tune job after RunTune
//                           (report/tune_report.h)
// Every study file is a function of the space and the earlier rungs'
// results, so a rerun keeps the finished runs, redoes the unfinished ones
// and writes the same bytes as an uninterrupted tuning, with any --jobs. A
// space of more trials than the directory's (qpole tune --trials) extends
// it to the bytes of a tuning that drew that many from the start; fewer are
// refused.
#ifndef QPOLE_TUNING_TUNE_H_
#define QPOLE_TUNING_TUNE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run/progress.h"
#include "tuning/successive_halving.h"
#include "tuning/tune_space.h"

namespace qpole {

struct TuneOptions : Execution {
  std::filesystem::path out_dir;  // the tuning directory (created if needed)
  // Train nothing: stop at the first study (rung, then held-out) with an
  // unfinished run and return its runs as sweep's --list lines (ListRuns),
  // each with the `qpole sweep ... --index I` command that runs only it,
  // `program` naming the binary. Once every run has finished, the tuning is
  // completed as without `list` (promotions, held-out summary, outputs).
  bool list = false;
  std::string program = "qpole";
};

struct HeldoutResult {
  std::vector<double> values;  // per held-out seed (NaN: failed)
  double score = 0;            // aggregate (mean / median / iqm) of values
  double mean = 0, ci_low = 0, ci_high = 0;  // mean and its 95% bootstrap interval
  // Held-out seeds whose final network (eval_final.mean) and whose kept
  // network (eval.mean: the best-evaluated network, or the final one where a
  // run keeps none) reach the space's solve_threshold; -1 where a run failed
  // or does not write the metric. best.toml's header and tune.json give
  // them, and the keep-base rule (TuneResult::base_kept) compares them.
  int64_t solved_final = -1, solved_kept = -1;
};

struct TuneResult {
  // keep_going returned false, or options.list found an unfinished study;
  // nothing below but `listed` and the run counts is set.
  bool stopped = false;
  std::vector<std::string> listed;  // options.list: that study's runs
  HalvingResult halving;
  std::string best_id;          // "t007", or "base" (base_won)
  bool base_won = false;        // the base trial is the best: held out once,
                                // and `best` and `base` are that one result
  HeldoutResult best, base;     // on the held-out seeds, at the full budget
                                // (empty values: no held-out seeds)
  size_t runs_trained = 0;      // by this call (all rungs and held-out)
  size_t runs_skipped = 0;      // already finished before this call
  // One line when the winner's held-out interval lies entirely below the
  // base's (above, minimizing; see docs/tuning.md), else empty. best.toml's
  // header, report.html and tune.json's heldout.warning carry it too.
  std::string warning;
  // A preset never gets worse than its base: when the winner is a drawn
  // trial held out beside the base, it becomes the preset only if on the
  // held-out seeds it solves at least as many as the base with its final
  // network and with its kept one (solved_final, solved_kept; a count that
  // either lacks is not compared, and with neither count the held-out score
  // decides). Otherwise best.toml holds the base config and base_kept is
  // set. `preset` says which, in one sentence, for best.toml's header, the
  // report page, tune.json and the command's summary.
  bool base_kept = false;
  std::string preset;
  std::vector<std::string> failed;  // "rung-1/p03-s001: <message>"
  double wall_seconds = 0;
};

// A score or interval bound as best.toml and the tuning's report page write
// it: "%.6g", and "n/a" for NaN (a failed trial).
std::string FormatScore(double v);

// A held-out result in words: "mean 181.9, 95% bootstrap interval [168.8,
// 194.1] over 20 seeds" (with the aggregate first when it is not the mean).
std::string DescribeHeldout(const TuneSpace& space, const HeldoutResult& h);

// The held-out seeds each network solved, in words: "solved on the
// held-out seeds (>= 475), final / kept network: this config 17 / 20 of 20,
// base config 12 / 19 of 20" (the final network is eval_final.mean's, the
// kept one eval.mean's; "n/a" where a run lacks the metric). best.toml's
// header, the report page and the command's summary carry it.
std::string DescribeHeldoutSolved(const TuneSpace& space, const TuneResult& r);

// The keep-base rule (TuneResult::base_kept): whether r.best, held out
// beside r.base, is at least as good on the held-out seeds: it solves at
// least as many on each count both have (solved_final, solved_kept);
// where it solves exactly as many on every one (or neither has a count),
// the held-out objective decides as the rungs' ranking does: the score,
// then under solve_rate the mean (a NaN loses).
bool WinnerHoldsUp(const TuneSpace& space, const TuneResult& r);

// The preset's value of each searched key (keys() order): the winner's, or
// the base's where the base won or was kept.
std::vector<std::string> PresetValues(const TuneSpace& space, const TuneResult& r);

// Runs the tuning of `space` into options.out_dir (the directory above).
// Throws Error, before anything is written, when out_dir holds a different
// tuning (another space, base or extras, or more trials) or something that
// is not one; and for I/O errors and a missing
// objective metric in a finished run's summary.json. Trial runs stopped by a
// numerical fault score NaN (ranked last) and are listed in `failed`.
TuneResult RunTune(const TuneSpace& space, const TuneOptions& options);

}  // namespace qpole

#endif  // QPOLE_TUNING_TUNE_H_
