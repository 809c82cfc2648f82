#include "jobs/decide.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "studies/study_data.h"

namespace qpole {
namespace fs = std::filesystem;

std::function<bool(const fs::path&)> UndecidedCheck(std::vector<Claim> claims, LookPlan plan) {
  return [claims = std::move(claims), plan = std::move(plan)](const fs::path& dir) {
    WriteDecidePlan(dir, plan);
    const StudyData data = LoadStudyData(dir);
    std::vector<std::string> labels;
    for (const PointData& p : data.points) labels.push_back(p.label);
    for (const Claim& c : claims) {
      if (c.study != data.name) continue;
      const Finding f = JudgeClaimSequential(c, ClaimStreamIndex(c), &data, labels, plan);
      if (f.verdict == Verdict::kInconclusive && f.look < f.looks) return true;
    }
    return false;
  };
}

LooksResult DecideSweep(const Study& study, const SweepOptions& options, size_t first,
                        size_t max_seeds, const fs::path& claims_file) {
  const LookPlan plan = DecidePlan(first, max_seeds);
  std::vector<Claim> claims = LoadClaims(claims_file);
  std::erase_if(claims, [&](const Claim& c) { return c.study != study.name(); });
  if (claims.empty()) {
    throw Error("no claim in '" + claims_file.string() + "' is about study '" + study.name() +
                "', so there is nothing to decide; give --claims FILE or run without --decide");
  }
  CheckClaimsFitStudy(claims, PlannedStudyData(study));
  CheckDecidePlan(options.out_dir, plan);
  return RunSweepLooks(study, options, plan.seeds, UndecidedCheck(std::move(claims), plan));
}

void SetDecideLooks(ReproduceOptions& options, int64_t seeds, int64_t max_seeds,
                    const fs::path& claims_file) {
  options.seeds = seeds > 0 ? seeds : 10;
  const LookPlan plan =
      DecidePlan(static_cast<size_t>(options.seeds),
                 max_seeds > 0 ? static_cast<size_t>(max_seeds) : kDefaultMaxSeeds);
  // Every study directory this reproduction will run must hold this plan or
  // none, checked before anything runs.
  std::error_code ec;
  if (fs::is_directory(options.out_dir, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(options.out_dir)) {
      if (!e.is_directory()) continue;
      const std::string name = e.path().filename().string();
      if (!options.only.empty() &&
          std::find(options.only.begin(), options.only.end(), name) == options.only.end()) {
        continue;
      }
      CheckDecidePlan(e.path(), plan);
    }
  }
  options.looks = plan.seeds;
  options.undecided = UndecidedCheck(LoadClaims(claims_file), plan);
}

}  // namespace qpole
