#include "verdicts/decide_plan.h"

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/io.h"
#include "studies/study_data.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr char kDecideJson[] = "decide.json";
constexpr char kFormat[] = "qpole-decide/1";

}  // namespace

LookPlan DecidePlan(size_t first, size_t max_seeds) {
  if (first < kMinRunsForVerdict) {
    throw Error("--seeds " + std::to_string(first) + " with --decide: the first look needs at "
                "least " + std::to_string(kMinRunsForVerdict) + " seeds per point (no verdict "
                "is made on fewer)");
  }
  if (max_seeds < first) {
    throw Error("--max-seeds " + std::to_string(max_seeds) + " is below the first look's " +
                std::to_string(first) + " seeds; allowed: an integer >= " +
                std::to_string(first));
  }
  if (max_seeds > kMaxDecideSeeds) {
    throw Error("--max-seeds " + std::to_string(max_seeds) + " is out of range; allowed: at "
                "most " + std::to_string(kMaxDecideSeeds) + " (run ids have three digits of "
                "seed up to there, so that every look keeps the runs of the ones before)");
  }
  return DoublingLookPlan(first, max_seeds, kFamilyAlpha);
}

std::optional<LookPlan> ReadDecidePlan(const fs::path& study_dir) {
  const fs::path file = study_dir / kDecideJson;
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  try {
    const Json j = Json::parse(ReadFile(file));
    if (j.value("format", "") != kFormat) throw Error("");
    const size_t first = j.at("first_seeds").get<size_t>();
    const size_t max_seeds = j.at("max_seeds").get<size_t>();
    const double alpha = j.at("alpha").get<double>();
    if (first < 1 || max_seeds < first || !(alpha > 0 && alpha < 0.5)) throw Error("");
    return DoublingLookPlan(first, max_seeds, alpha);
  } catch (const std::exception&) {
    throw Error("'" + file.string() + "' is not a qpole decide file (format " + kFormat +
                " with first_seeds, max_seeds and alpha); rerun the sweep with --decide or "
                "delete it");
  }
}

namespace {

// "looks 10, 20, ..., 320 at alpha 0.05".
std::string PlanWords(const LookPlan& plan) {
  std::string looks;
  for (size_t k = 0; k < plan.seeds.size(); ++k) {
    looks += (k ? ", " : "") + std::to_string(plan.seeds[k]);
  }
  return "looks at " + looks + " seeds per point, alpha " + FormatShort(plan.alpha);
}

}  // namespace

void CheckDecidePlan(const fs::path& study_dir, const LookPlan& plan) {
  const std::optional<LookPlan> recorded = ReadDecidePlan(study_dir);
  if (!recorded || (recorded->seeds == plan.seeds && recorded->alpha == plan.alpha)) return;
  throw Error("'" + (study_dir / kDecideJson).string() + "' was judged under the plan set "
              "before its data (" + PlanWords(*recorded) + "), and this run asks for another (" +
              PlanWords(plan) + "); changing the plan after seeing verdicts voids their error "
              "rates, so it is refused: rerun with --seeds " +
              std::to_string(recorded->seeds.front()) + " --max-seeds " +
              std::to_string(recorded->seeds.back()) + ", or use a new --out directory");
}

void WriteDecidePlan(const fs::path& study_dir, const LookPlan& plan) {
  Json j;
  j["format"] = kFormat;
  j["rule"] = DescribePlan(plan);
  j["first_seeds"] = plan.seeds.front();
  j["max_seeds"] = plan.seeds.back();
  j["alpha"] = plan.alpha;
  j["looks"] = plan.seeds;
  j["levels"] = plan.levels;
  const std::string text = j.dump(2) + "\n";
  std::error_code ec;
  const fs::path file = study_dir / kDecideJson;
  if (fs::exists(file, ec) && ReadFile(file) == text) return;
  WriteFileAtomic(file, text);
}

}  // namespace qpole
