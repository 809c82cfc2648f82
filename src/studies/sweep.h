// Running a study (studies/study.h): every (point, seed) run in parallel
// threads, resumable, and splittable across machines.
//
// A study directory holds:
//   study.json          the study's identity and its list of runs (below)
//   runs/<id>/          one normal run directory per run (run/run.h),
//                       id "p03-s007"; finished when it holds summary.json
//   summary.json, summary.csv, curves/<point>.csv
//                       written by AggregateStudy (studies/aggregate.h)
//   timing.json         wall time of the last full sweep (not deterministic,
//                       so kept out of the summaries)
//
// Crash safety: every file is written atomically and a run's summary.json is
// written last, so after a kill -9 at any moment each run directory is either
// finished (kept) or not (deleted and trained again by the next sweep).
//
// Identity: two studies are the same when they have the same name, study
// seed, seed_list, and the same points with the same resolved configs
// (Study::PointConfig). The seed count, description and metrics are not part
// of it: more seeds may be added to a study directory later, and the labels
// of a summary may change. A sweep refuses, before writing anything, a
// directory that holds a different study or files that are not a study's.
#ifndef QPOLE_STUDIES_SWEEP_H_
#define QPOLE_STUDIES_SWEEP_H_

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "run/progress.h"
#include "studies/study.h"

namespace qpole {

struct SweepOptions : Execution {
  std::filesystem::path out_dir;  // the study directory (created if needed)
  std::optional<size_t> index;    // run only this run (--index); no aggregate
  bool aggregate = true;          // aggregate after a full sweep that finished
};

struct SweepResult {
  size_t selected = 0;  // runs this sweep was asked to have finished
  size_t skipped = 0;   // of those, already finished before it started
  size_t trained = 0;   // trained to the end by it
  // "p01-s003: <message>" for each run stopped by a numerical fault (its
  // directory is left unfinished; the other runs go on).
  std::vector<std::string> failed;
  bool stopped = false;     // keep_going returned false
  bool aggregated = false;  // AggregateStudy ran
  double wall_seconds = 0;
};

// "runs/<name>", or "runs/<name>-quick" for a --quick study.
std::filesystem::path DefaultStudyDir(const Study& study);

// The contents of study.json for `study`: format, name, description, file,
// base, seed, seeds, seed_list, quick, metrics, keep_checkpoints, settings,
// axes (key and values), fingerprint (CRC-32C of the identity, hex), points
// (id, index, label, axis values, resolved config) and runs (index, id,
// point, seed_index, seed).
std::string StudyJson(const Study& study);

// Makes `dir` a directory of `study`: creates it and writes study.json, or
// checks that the study.json there is the same study (see above) and rewrites
// it when its contents differ (e.g. another seed count). Concurrent calls
// with the same study are safe (identical atomic writes). Throws Error,
// having changed nothing, when `dir` holds a different study or is not empty
// and has no study.json.
void PrepareStudyDirectory(const Study& study, const std::filesystem::path& dir);

// `s` as one word for a POSIX shell: unchanged when it has only letters,
// digits and _./-=:+,@%, else in single quotes (embedded ' as '\'').
std::string ShellQuote(const std::string& s);

// One JSON object per run (for --list): index, id, point, the point's axis
// values as {key: value}, seed_index, seed, and the command that runs only
// it: "<program> sweep <study file> --out <out_dir> [--quick] --seeds N
// --index I", arguments shell-quoted where needed.
std::vector<std::string> ListRuns(const Study& study,
                                  const std::filesystem::path& out_dir,
                                  const std::string& program);

// Trains every selected run that is not finished yet into
// out_dir/runs/<id>/ (first deleting an unfinished directory), `jobs` at a
// time, each run's own progress display off (and its checkpoint.bin deleted
// once finished unless study.keep_checkpoints()). After a full sweep (no index)
// that was not stopped, aggregates when options.aggregate. Runs' outputs do
// not depend on `jobs`. Throws Error for an index out of range or a directory
// of another study (both before anything is written), or the first I/O error
// of a run (after the other threads have stopped).
SweepResult RunSweep(const Study& study, const SweepOptions& options);

// Seeds chosen by the data (--decide): sweeps `study` at looks[0]
// seeds per point, then, while `undecided(options.out_dir)` returns true,
// at each next look's seeds. A study with `sequential = false` stops at the
// first look without calling `undecided`. Runs are numbered seed-major, so seeds 0..n-1
// are the same runs at every look and a look only adds runs; which looks run
// depends only on what `undecided` says, never on time or the machine.
// Rerunning after an interruption skips every finished run and calls
// `undecided` again, so it reaches the same looks.
struct LooksResult {
  SweepResult sweep;     // selected, skipped and trained summed over the looks
  size_t seeds = 0;      // seeds per point of the last look run
  size_t looks_run = 0;  // looks swept (from 1)
};
// Look k sweeps study.WithSeeds(looks[k]): the study is read once, by the
// caller. A study whose seeds are fixed (Study::seeds_fixed: a seed_list, or
// tuned) is swept once at its own seeds. Throws Error as RunSweep does.
// REQUIRES: looks non-empty and increasing, options.index unset.
LooksResult RunSweepLooks(const Study& study, const SweepOptions& options,
                          const std::vector<size_t>& looks,
                          const std::function<bool(const std::filesystem::path&)>& undecided);

// The JSON form of a config value that Study (and TuneSpace) keep as TOML
// text (config/toml_doc.h TomlValueText): study.json and tune.json write
// values this way. REQUIRES: `text` is such a value.
nlohmann::ordered_json TomlTextToJson(const std::string& text);

}  // namespace qpole

#endif  // QPOLE_STUDIES_SWEEP_H_
