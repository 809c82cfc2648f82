#include "report/animation.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/io.h"
#include "run/run.h"
#include "render/animation.h"
#include "render/recording.h"
#include "report/html.h"

namespace qpole {
namespace fs = std::filesystem;
namespace {

double Score(const nlohmann::ordered_json& summary, bool* ok) {
  *ok = true;
  auto e = summary.find("eval");
  if (e != summary.end() && e->is_object()) {
    auto m = e->find("mean");
    if (m != e->end() && m->is_number()) return m->get<double>();
  }
  auto f = summary.find("final_avg_return");
  if (f != summary.end() && f->is_number()) return f->get<double>();
  *ok = false;
  return 0;
}

std::string Esc(const std::string& s) { return HtmlEscape(s); }

}  // namespace

std::optional<std::string> BestDqnRun(const StudyData& study) {
  std::optional<std::string> best;
  double best_score = 0;
  for (const PointData& p : study.points) {
    auto algo = p.config.find("run.algo");
    if (algo == p.config.end() || algo->second.string == "tabular") continue;
    for (size_t r = 0; r < p.run_ids.size(); ++r) {
      bool ok;
      const double s = Score(p.run_summaries[r], &ok);
      if (ok && (!best || s > best_score)) {
        best = p.run_ids[r];
        best_score = s;
      }
    }
  }
  return best;
}

namespace {

std::string AnimationOfRun(const StudyData& study, const std::string& run_id,
                           const std::string& id) {
  const std::optional<std::string> run = run_id;
  const fs::path run_dir = study.dir / "runs" / *run;
  BoundRunConfig bound;
  LoadRunConfig(run_dir, bound);
  const RunConfig& c = bound.config();
  fs::path checkpoint = run_dir / "checkpoint.bin";
  fs::path retrained;
  if (!fs::exists(checkpoint)) {
    retrained = fs::temp_directory_path() /
                ("qpole-report-" + std::to_string(::getpid()) + "-" + study.name + "-" + *run);
    std::error_code ec;
    fs::remove_all(retrained, ec);
    BoundRunConfig again;
    LoadRunConfig(run_dir, again);
    again.config().output.figures = false;
    RunOptions opt;
    opt.out_dir = retrained;
    opt.progress = false;
    TrainRun(again, opt);
    checkpoint = retrained / "checkpoint.bin";
  }
  std::unique_ptr<Policy> policy = LoadPolicy(c, checkpoint, PolicyChoice::kKept);
  CartPoleConfig env = c.env;
  env.max_episode_steps = c.eval.max_episode_steps > 0 ? c.eval.max_episode_steps : 500;
  const std::vector<RecordedEpisode> eps =
      RecordGreedyEpisodes(*policy, env, 1, static_cast<uint64_t>(c.eval.seed));
  const std::string which = policy->which();
  policy.reset();
  if (!retrained.empty()) {
    std::error_code ec;
    fs::remove_all(retrained, ec);
  }
  char ret[32];
  std::snprintf(ret, sizeof ret, "%.0f", eps[0].returns.back());
  return "<h3>The best run playing</h3>\n<p class=\"small\">Run <code>" + Esc(*run) +
         "</code> (the highest greedy evaluation), its " +
         (which == "best" ? "best-evaluated" : "final") +
         " network, one greedy episode from the evaluation seed " + std::to_string(c.eval.seed) +
         ": return " + ret + (retrained.empty() ? "" : " (retrained: the sweep did not keep its checkpoint)") +
         ".</p>\n" + HtmlAnimationFragment(eps, env, id);
}

}  // namespace

std::string BestRunAnimationHtml(const StudyData& study, const std::string& id) {
  const std::optional<std::string> run = BestDqnRun(study);
  if (!run) return "";
  try {
    return AnimationOfRun(study, *run, id);
  } catch (const Error& e) {
    return "<p class=\"note\">No animation of run " + Esc(*run) + ": " + Esc(e.what()) + "</p>\n";
  }
}

}  // namespace qpole
