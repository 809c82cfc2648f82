#include "studies/sweep.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/error.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "run/progress.h"
#include "run/run.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr char kStudyJson[] = "study.json";
constexpr char kFormat[] = "qpole-study/1";

Json TomlToJson(const toml::node& node) {
  if (auto v = node.value_exact<bool>()) return *v;
  if (auto v = node.value_exact<int64_t>()) return *v;
  if (auto v = node.value_exact<double>()) return *v;
  if (auto v = node.value_exact<std::string>()) return *v;
  if (const toml::array* a = node.as_array()) {
    Json j = Json::array();
    for (const toml::node& e : *a) j.push_back(TomlToJson(e));
    return j;
  }
  QPOLE_CHECK(false);  // Study::Load accepts no other kinds
  return nullptr;
}

}  // namespace

Json TomlTextToJson(const std::string& text) {
  toml::table t = toml::parse("v = " + text);
  return TomlToJson(*t.get("v"));
}

namespace {

Json Identity(const Study& s) {
  Json points = Json::array();
  for (const StudyPoint& p : s.points()) {
    points.push_back({{"id", p.id}, {"label", p.label}, {"config", s.PointConfig(p.index)}});
  }
  Json seed_list = nullptr;
  if (s.uses_seed_list()) {
    seed_list = Json::array();
    for (size_t i = 0; i < s.seeds(); ++i) seed_list.push_back(s.runs()[i * s.points().size()].seed);
  }
  return {{"name", s.name()}, {"seed", s.seed()}, {"seed_list", seed_list}, {"points", points}};
}

// Identity of a parsed study.json, in the same layout as Identity().
Json IdentityOf(const Json& j) {
  Json points = Json::array();
  for (const Json& p : j.at("points")) {
    points.push_back({{"id", p.at("id")}, {"label", p.at("label")}, {"config", p.at("config")}});
  }
  return {{"name", j.at("name")}, {"seed", j.at("seed")}, {"seed_list", j.at("seed_list")},
          {"points", points}};
}

std::string Fingerprint(const Json& identity) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", Crc32c(identity.dump()));
  return buf;
}

// Why `have` (in the directory) and `want` (this study) differ, for an error.
std::string Difference(const Json& have, const Json& want) {
  if (have["name"] != want["name"]) {
    return "it holds study '" + have["name"].get<std::string>() + "', not '" +
           want["name"].get<std::string>() + "'";
  }
  if (have["seed"] != want["seed"]) {
    return "its study seed is " + have["seed"].dump() + ", this study's is " + want["seed"].dump();
  }
  if (have["seed_list"] != want["seed_list"]) {
    return "its seed_list is " + have["seed_list"].dump() + ", this study's is " +
           want["seed_list"].dump();
  }
  const Json& hp = have["points"];
  const Json& wp = want["points"];
  if (hp.size() != wp.size()) {
    return "it has " + std::to_string(hp.size()) + " grid points, this study has " +
           std::to_string(wp.size());
  }
  for (size_t i = 0; i < hp.size(); ++i) {
    if (hp[i]["label"] != wp[i]["label"]) {
      return "its point " + hp[i]["id"].get<std::string>() + " is " +
             hp[i]["label"].get<std::string>() + ", this study's is " +
             wp[i]["label"].get<std::string>();
    }
    if (hp[i]["config"] != wp[i]["config"]) {
      std::istringstream a(hp[i]["config"].get<std::string>());
      std::istringstream b(wp[i]["config"].get<std::string>());
      std::string la, lb, section;
      while (true) {
        bool ga = static_cast<bool>(std::getline(a, la));
        bool gb = static_cast<bool>(std::getline(b, lb));
        if (!ga && !gb) break;
        if (ga && !la.empty() && la[0] == '[') section = la + " ";
        if (!ga || !gb || la != lb) {
          return "the config of point " + hp[i]["id"].get<std::string>() + " differs: " +
                 section + "'" + (ga ? la : "") + "' there, '" + (gb ? lb : "") + "' here";
        }
      }
    }
  }
  return "its identity differs";
}


Json AxisValues(const Study& s, const StudyPoint& p) {
  Json axes = Json::object();
  for (size_t a = 0; a < s.axes().size(); ++a) {
    axes[s.axes()[a].key] = TomlTextToJson(p.values[a]);
  }
  return axes;
}

bool Finished(const fs::path& run_dir) {
  std::error_code ec;
  return fs::exists(run_dir / "summary.json", ec);
}

// Whether `dir` holds nothing but temporary files of a concurrent writer of
// study.json.
bool EmptyButForStudyTemp(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind(".study.json.tmp.", 0) != 0) return false;
  }
  return !ec;
}

}  // namespace

std::string ShellQuote(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              std::string("_./-=:+,@%").find(c) != std::string::npos;
    plain &= ok;
  }
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path DefaultStudyDir(const Study& study) {
  return fs::path("runs") / (study.name() + (study.quick() ? "-quick" : ""));
}

std::string StudyJson(const Study& s) {
  Json identity = Identity(s);
  Json j;
  j["format"] = kFormat;
  j["name"] = s.name();
  j["description"] = s.description();
  j["file"] = s.file().string();
  j["base"] = s.base().string();
  j["seed"] = s.seed();
  j["seeds"] = s.seeds();
  j["seed_list"] = identity["seed_list"];
  j["quick"] = s.quick();
  j["metrics"] = s.metrics();
  j["keep_checkpoints"] = s.keep_checkpoints();
  if (!s.tune_space().empty()) j["tune"] = s.tune_space().string();
  Json settings = Json::object();
  for (const auto& [key, text] : s.settings()) settings[key] = TomlTextToJson(text);
  j["settings"] = settings;
  Json axes = Json::array();
  for (const StudyAxis& a : s.axes()) {
    Json values = Json::array();
    for (const std::string& v : a.values) values.push_back(TomlTextToJson(v));
    axes.push_back({{"key", a.key}, {"values", values}});
  }
  j["axes"] = axes;
  j["fingerprint"] = Fingerprint(identity);
  Json points = Json::array();
  for (const StudyPoint& p : s.points()) {
    points.push_back({{"id", p.id},
                      {"index", p.index},
                      {"label", p.label},
                      {"axes", AxisValues(s, p)},
                      {"config", s.PointConfig(p.index)}});
  }
  j["points"] = points;
  Json runs = Json::array();
  for (const StudyRun& r : s.runs()) {
    runs.push_back({{"index", r.index}, {"id", r.id}, {"point", r.point},
                    {"seed_index", r.seed_index}, {"seed", r.seed}});
  }
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

namespace {

// A tuned study (study.tune) cannot be swept, listed or aggregated before
// its points have their tuned values (jobs/tune_study.h).
void RequireTuned(const Study& study) {
  if (!study.tuned()) {
    throw Error("study '" + study.name() + "' (" + study.file().string() +
                ") tunes its points first (study.tune = " + QuoteToml(study.tune_as_written()) +
                "): run it with 'qpole reproduce --only " + study.name() +
                "', which tunes and then trains it");
  }
}

}  // namespace

void PrepareStudyDirectory(const Study& study, const fs::path& dir) {
  RequireTuned(study);
  const std::string contents = StudyJson(study);
  const fs::path file = dir / kStudyJson;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw Error("output directory '" + dir.string() + "' exists and is not a directory");
  }
  if (!fs::exists(file, ec)) {
    if (!fs::exists(dir, ec) || EmptyButForStudyTemp(dir)) {
      EnsureWritableDirectory(dir);
      WriteFileAtomic(file, contents);  // concurrent writers write the same bytes
      return;
    }
    // Not empty: a study directory only if another sweep (--index) has just
    // written its study.json.
    if (!fs::exists(file, ec)) {
      throw Error("output directory '" + dir.string() +
                  "' is not empty and holds no study.json, so it is not a study "
                  "directory; choose another --out");
    }
  }
  const std::string old = ReadFile(file);
  if (old == contents) return;
  Json have;
  try {
    have = Json::parse(old);
    if (have.value("format", "") != kFormat) throw Error("");
    have = IdentityOf(have);
  } catch (const std::exception&) {
    throw Error("'" + file.string() + "' is not a qpole study file; choose another --out");
  }
  Json want = Identity(study);
  if (have != want) {
    throw Error("output directory '" + dir.string() + "' holds a different study: " +
                Difference(have, want) +
                "; nothing was changed. Choose another --out (or delete that directory)");
  }
  WriteFileAtomic(file, contents);
}

std::vector<std::string> ListRuns(const Study& s, const fs::path& out_dir,
                                  const std::string& program) {
  RequireTuned(s);
  std::vector<std::string> lines;
  for (const StudyRun& r : s.runs()) {
    const StudyPoint& p = s.points()[r.point];
    std::string cmd = ShellQuote(program) + " sweep " + ShellQuote(s.file().string()) +
                      " --out " + ShellQuote(out_dir.string()) +
                      (s.quick() ? " --quick" : "") + " --seeds " +
                      std::to_string(s.seeds()) + " --index " + std::to_string(r.index);
    Json j = {{"index", r.index},           {"id", r.id},
              {"point", r.point},           {"axes", AxisValues(s, p)},
              {"seed_index", r.seed_index}, {"seed", r.seed},
              {"command", cmd}};
    lines.push_back(j.dump());
  }
  return lines;
}

SweepResult RunSweep(const Study& study, const SweepOptions& opt) {
  const size_t total = study.runs().size();
  if (opt.index && *opt.index >= total) {
    throw Error("--index " + std::to_string(*opt.index) + " is out of range: study '" +
                study.name() + "' has " + std::to_string(total) + " runs, indices 0 to " +
                std::to_string(total - 1));
  }
  PrepareStudyDirectory(study, opt.out_dir);
  const fs::path runs_dir = opt.out_dir / "runs";
  EnsureWritableDirectory(runs_dir);

  SweepResult result;
  std::vector<size_t> pending;
  for (size_t i = 0; i < total; ++i) {
    if (opt.index && i != *opt.index) continue;
    ++result.selected;
    if (Finished(runs_dir / study.runs()[i].id)) {
      ++result.skipped;
    } else {
      pending.push_back(i);
    }
  }

  unsigned jobs = opt.jobs > 0 ? static_cast<unsigned>(opt.jobs)
                               : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<size_t>(jobs, pending.size()));

  Progress progress(opt.progress && !pending.empty());
  std::mutex mu;  // guards progress, result.failed, first_error, done
  size_t done = 0;
  std::exception_ptr first_error;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<size_t> trained{0};
  auto status = [&] {
    return "study " + study.name() + ": " + std::to_string(done) + "/" +
           std::to_string(pending.size()) + " runs" +
           (result.skipped ? " (" + std::to_string(result.skipped) + " already finished)" : "");
  };

  auto worker = [&] {
    while (!stop) {
      if (opt.keep_going && !opt.keep_going()) {
        stop = true;
        break;
      }
      size_t k = next++;
      if (k >= pending.size()) break;
      const StudyRun& run = study.runs()[pending[k]];
      const fs::path dir = runs_dir / run.id;
      bool ok = false;
      try {
        std::error_code ec;
        fs::remove_all(dir, ec);  // an unfinished run from an earlier sweep
        if (ec) throw Error("cannot remove the unfinished run '" + dir.string() + "': " + ec.message());
        BoundRunConfig bound;
        study.BuildRunConfig(run.index, bound);
        RunOptions ro;
        ro.out_dir = dir;
        ro.progress = false;
        ro.keep_going = opt.keep_going;
        ro.final_checkpoint = study.keep_checkpoints();
        RunResult r = TrainRun(bound, ro);
        if (!r.finished) {
          stop = true;
          break;
        }
        if (!study.keep_checkpoints()) fs::remove(dir / "checkpoint.bin", ec);
        ok = true;
      } catch (const NumericalError& e) {
        std::lock_guard<std::mutex> lock(mu);
        result.failed.push_back(run.id + ": " + e.what());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error) first_error = std::current_exception();
        stop = true;
      }
      std::lock_guard<std::mutex> lock(mu);
      if (ok) ++trained;
      ++done;
      progress.Update(static_cast<double>(done) / static_cast<double>(pending.size()), status());
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t + 1 < jobs; ++t) threads.emplace_back(worker);
  if (jobs > 0) worker();
  for (std::thread& t : threads) t.join();
  result.trained = trained;
  result.wall_seconds = progress.ElapsedSeconds();
  if (first_error) std::rethrow_exception(first_error);
  std::sort(result.failed.begin(), result.failed.end());
  result.stopped = stop && result.trained + result.failed.size() < pending.size();
  if (!pending.empty()) {
    if (result.stopped) {
      progress.Stop(status() + ", stopped");
    } else {
      progress.Finish(status());
    }
  }

  if (!opt.index && !result.stopped) {
    if (!pending.empty()) {
      Json timing;
      timing["wall_seconds"] = result.wall_seconds;
      timing["jobs"] = jobs;
      timing["runs_trained"] = result.trained;
      timing["runs_already_finished"] = result.skipped;
      WriteFileAtomic(opt.out_dir / "timing.json", timing.dump(2) + "\n");
    }
    if (opt.aggregate) {
      AggregateStudy(opt.out_dir);
      result.aggregated = true;
    }
  }
  return result;
}

LooksResult RunSweepLooks(const Study& study, const SweepOptions& options,
                          const std::vector<size_t>& looks,
                          const std::function<bool(const fs::path&)>& undecided) {
  QPOLE_CHECK(!looks.empty());
  QPOLE_CHECK(!options.index.has_value());
  LooksResult result;
  if (study.seeds_fixed()) {
    // Its own seeds, judged as fixed seeds (no decide plan is recorded).
    result.sweep = RunSweep(study, options);
    result.seeds = study.seeds();
    result.looks_run = 1;
    return result;
  }
  for (size_t k = 0; k < looks.size(); ++k) {
    QPOLE_CHECK(k == 0 || looks[k] > looks[k - 1]);
    const Study s = study.WithSeeds(looks[k]);
    const SweepResult r = RunSweep(s, options);
    result.sweep.selected = r.selected;
    // Finished before this call: what this look skipped, less what earlier
    // looks of this call trained.
    result.sweep.skipped = r.skipped - result.sweep.trained;
    result.sweep.trained += r.trained;
    result.sweep.failed = r.failed;
    result.sweep.stopped = r.stopped;
    result.sweep.aggregated = r.aggregated;
    result.sweep.wall_seconds += r.wall_seconds;
    result.seeds = looks[k];
    result.looks_run = k + 1;
    // A study that is not sequential keeps its first look's seeds: fixed
    // seeds, judged as such (no decide plan is recorded for it).
    if (r.stopped || !s.sequential() || !undecided(options.out_dir)) break;
  }
  return result;
}

}  // namespace qpole
