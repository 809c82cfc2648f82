#include "jobs/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/io.h"
#include "run/progress.h"
#include "studies/study.h"
#include "studies/project_paths.h"
#include "jobs/tune_study.h"
#include "verdicts/claims.h"
#include "studies/study_data.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr char kReproduceJson[] = "reproduce.json";
constexpr char kFormat[] = "qpole-reproduce/1";

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Refuses an out_dir that is not empty and was not made by a reproduction.
void CheckOutDirectory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) {
    throw Error("output directory '" + dir.string() + "' exists and is not a directory");
  }
  if (fs::exists(dir / kReproduceJson, ec)) {
    Json j;
    try {
      j = Json::parse(ReadFile(dir / kReproduceJson));
    } catch (const Json::exception&) {
    }
    if (!j.is_object() || j.value("format", "") != kFormat) {
      throw Error("'" + (dir / kReproduceJson).string() +
                  "' is not a qpole reproduction file; choose another --out");
    }
    return;
  }
  if (fs::directory_iterator(dir, ec) != fs::directory_iterator()) {
    throw Error("output directory '" + dir.string() +
                "' is not empty and holds no reproduce.json, so it is not a reproduction "
                "directory; choose another --out (or an empty directory)");
  }
}

}  // namespace

std::vector<fs::path> ListStudyFiles(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error("studies directory '" + dir.string() + "' is not a directory");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path());
  }
  if (ec) throw Error("cannot list '" + dir.string() + "': " + ec.message());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  if (files.empty()) throw Error("studies directory '" + dir.string() + "' holds no *.toml file");
  return files;
}

ReproduceOptions DefaultReproduceOptions(const std::string& out, const std::string& studies,
                                         bool quick, int64_t seeds) {
  ReproduceOptions o;
  o.studies_dir = studies.empty() ? ResolveProjectPath("configs/studies") : fs::path(studies);
  o.out_dir = out.empty() ? fs::path(quick ? "runs/reproduce-quick" : "runs/reproduce")
                          : fs::path(out);
  o.quick = quick;
  o.seeds = seeds > 0 ? seeds : (quick ? 0 : 10);
  return o;
}

namespace {

// Every study file of the directory, loaded and validated (names unique,
// `only` known), less the on-request studies unless `only` names them.
std::vector<Study> LoadStudies(const ReproduceOptions& options, const StudyOptions& so) {
  const std::vector<fs::path> files = ListStudyFiles(options.studies_dir);
  std::vector<Study> studies;
  std::set<std::string> names;
  for (const fs::path& f : files) {
    Study s = Study::Load(f, so);
    if (!options.looks.empty() && s.uses_seed_list() && !so.quick && so.seeds > 0) {
      // Under --decide, --seeds is the first look's size; a seed_list study's
      // seeds are its own (Study::seeds_fixed), so it runs all of them.
      StudyOptions all = so;
      all.seeds = 0;
      s = Study::Load(f, all);
    }
    if (!names.insert(s.name()).second) {
      throw Error("two study files in '" + options.studies_dir.string() + "' are named '" +
                  s.name() + "' (the second is '" + f.string() + "')");
    }
    studies.push_back(std::move(s));
  }
  if (!options.only.empty()) {
    for (const std::string& n : options.only) {
      if (!names.count(n)) {
        std::string all;
        for (const std::string& k : names) all += (all.empty() ? "" : ", ") + k;
        throw Error("no study named '" + n + "' in '" + options.studies_dir.string() +
                    "' (studies: " + all + ")");
      }
    }
    std::erase_if(studies, [&](const Study& s) {
      return std::find(options.only.begin(), options.only.end(), s.name()) == options.only.end();
    });
  } else {
    std::erase_if(studies, [](const Study& s) { return s.on_request(); });
  }

  return studies;
}

// reproduce.json: what this reproduction runs.
void WriteReproduceJson(const ReproduceOptions& options, const std::vector<Study>& studies) {
  Json record;
  record["format"] = kFormat;
  record["quick"] = options.quick;
  record["seeds"] = options.seeds;
  record["command"] = options.command;
  record["studies_dir"] = options.studies_dir.string();
  if (!options.looks.empty()) record["decide"] = {{"looks", options.looks}};
  Json list = Json::array();
  for (const Study& s : studies) {
    list.push_back({{"name", s.name()},
                    {"file", s.file().string()},
                    {"dir", s.name()},
                    {"points", s.points().size()},
                    {"seeds", s.seeds()}});
  }
  record["studies"] = list;
  EnsureWritableDirectory(options.out_dir);
  WriteFileAtomic(options.out_dir / kReproduceJson, record.dump(2) + "\n");

}

// Sweeps one study into OUT/<name>/: at fixed seeds, or look by look.
StudyOutcome SweepStudy(const Study& s, const ReproduceOptions& options) {
  SweepOptions sw;
  sw.out_dir = options.out_dir / s.name();
  static_cast<Execution&>(sw) = options;
  StudyOutcome outcome;
  outcome.name = s.name();
  outcome.file = s.file();
  outcome.dir = sw.out_dir;
  outcome.points = s.points().size();
  outcome.seeds = s.seeds();
  if (options.looks.empty()) {
    outcome.sweep = RunSweep(s, sw);
  } else {
    // A study whose seeds are fixed (tuned, or a seed_list as rlzoo_peer's)
    // is swept once at them: RunSweepLooks.
    QPOLE_CHECK(options.undecided != nullptr);
    const LooksResult looks = RunSweepLooks(s, sw, options.looks, options.undecided);
    outcome.sweep = looks.sweep;
    outcome.seeds = looks.seeds;
  }
  return outcome;
}

}  // namespace

ReproduceResult RunReproduction(const ReproduceOptions& options) {
  QPOLE_CHECK(!options.studies_dir.empty());
  QPOLE_CHECK(!options.out_dir.empty());
  const auto start = std::chrono::steady_clock::now();

  // Every study is loaded and validated before anything runs.
  StudyOptions so;
  so.quick = options.quick;
  so.seeds = options.seeds;
  std::vector<Study> studies = LoadStudies(options, so);
  if (options.check_studies) options.check_studies(studies);
  CheckOutDirectory(options.out_dir);
  // Refuse a directory of another study before any run starts (a tuned
  // study's once its points are tuned, below).
  for (const Study& s : studies) {
    if (s.tune_space().empty()) PrepareStudyDirectory(s, options.out_dir / s.name());
  }
  WriteReproduceJson(options, studies);

  ReproduceResult result;
  // Tuned studies (study.tune, jobs/tune_study.h): every point is
  // tuned first, into OUT/tune/<study>/<point>/.
  for (Study& s : studies) {
    if (s.tune_space().empty()) continue;
    if (options.progress) {
      std::fprintf(stderr, "%s: tuning its %zu point(s) on %s first\n", s.name().c_str(),
                   s.points().size(), s.tune_as_written().c_str());
    }
    TuneOptions t;
    static_cast<Execution&>(t) = options;
    const TunedStudyResult tr = TuneStudyPoints(s, options.out_dir / "tune" / s.name(), t);
    for (const std::string& f : tr.failed) result.failed.push_back("tune/" + s.name() + "/" + f);
    if (tr.stopped) {
      result.stopped = true;
      result.wall_seconds = SecondsSince(start);
      return result;
    }
    PrepareStudyDirectory(s, options.out_dir / s.name());
  }
  Json timing_studies = Json::array();
  for (size_t i = 0; i < studies.size(); ++i) {
    const Study& s = studies[i];
    if (options.progress) {
      std::fprintf(stderr, "[%zu/%zu] %s: %zu point(s) x %zu seed(s)\n", i + 1, studies.size(),
                   s.name().c_str(), s.points().size(), s.seeds());
    }
    StudyOutcome outcome = SweepStudy(s, options);
    for (const std::string& f : outcome.sweep.failed) result.failed.push_back(s.name() + "/" + f);
    timing_studies.push_back({{"name", s.name()},
                              {"wall_seconds", outcome.sweep.wall_seconds},
                              {"seeds", outcome.seeds},
                              {"runs_trained", outcome.sweep.trained},
                              {"runs_already_finished", outcome.sweep.skipped}});
    const bool stopped = outcome.sweep.stopped;
    result.studies.push_back(std::move(outcome));
    if (stopped) {
      result.stopped = true;
      break;
    }
  }
  result.wall_seconds = SecondsSince(start);
  size_t trained = 0;
  for (const StudyOutcome& o : result.studies) trained += o.sweep.trained;
  if (!result.stopped && trained > 0) {
    Json timing;
    timing["wall_seconds"] = result.wall_seconds;
    timing["jobs"] = options.jobs;
    timing["studies"] = timing_studies;
    WriteFileAtomic(options.out_dir / "timing.json", timing.dump(2) + "\n");
  }
  return result;
}

void SetClaimsCheck(ReproduceOptions& options, const fs::path& claims_file) {
  options.check_studies = [claims = LoadClaims(claims_file)](const std::vector<Study>& studies) {
    for (const Study& s : studies) CheckClaimsFitStudy(claims, PlannedStudyData(s));
  };
}

}  // namespace qpole
