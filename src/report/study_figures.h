// The figures of a study in the report: which ones each study gets
// (configs/report.toml), how its points are named, and drawing them from a
// study directory with report/figure.h.
#ifndef QPOLE_REPORT_STUDY_FIGURES_H_
#define QPOLE_REPORT_STUDY_FIGURES_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "studies/study_data.h"
#include "plot/figure.h"
#include "report/report_config.h"

namespace qpole {

// The name of each point of `study` under spec.label (the sweep's labels
// when the template is empty, names a key no point has, or gives two points
// the same name).
std::vector<std::string> PointLabels(const StudySpec& spec, const StudyData& study);

struct DrawnFigure {
  const FigureSpec* spec = nullptr;
  std::string title;     // the drawn title (per_point panels add the point)
  std::string basename;  // files dir/basename.{csv,gp,png,svg}
  std::filesystem::path png;
  bool drawn = false;    // false: nothing to draw, see `note`
  std::string note;      // e.g. "no run has targets.csv"
  bool panel = false;    // one of several per_point panels
};

// Draws every figure of `spec` for `study` into `dir` (study/figures/ in the
// report), basenames "<nn>-<kind>[-<point>]". A figure with no data (e.g.
// no targets.csv) is returned undrawn with a note. Throws Error when a file
// cannot be read or written, or gnuplot fails.
std::vector<DrawnFigure> DrawStudyFigures(const StudyData& study, const StudySpec& spec,
                                          const std::vector<std::string>& labels,
                                          const std::filesystem::path& dir,
                                          const FigureOptions& options = {});

// A closed range of values; either end may be infinite.
struct ValueRange {
  double lo = 0;
  double hi = 0;
};

// The range an episode's return can take under a point's resolved config,
// so also the range of any mean of returns: with Gymnasium's reward (+1 per
// step) [0, env.max_episode_steps], [0, inf) without a time limit
// (max_episode_steps = 0 or absent); with env.sutton_barto_reward (0 per
// step, -1 at termination) [-1, 0]. This is episodes.csv's return, the one
// every curve shows: the tabular penalty (-300 for an early failure) changes
// only the reward the agent learns from (its shaped_return column).
ValueRange EpisodeReturnRange(const SettingValues& config);

// Sentences for a study's section on the statistics its runs leave without
// meaning, as quick mode's do (`qpole reproduce --quick`: 60-episode DQN
// runs, 2 seeds): runs with fewer episodes than their summary window
// (summary.json's "window", output.window) make the final window average
// the mean of all their episodes, the AUC's number, and the thresholds
// unreachable (only full windows count, stats.h FirstCrossing); fewer than 4
// seeds at a point make the IQM the mean (it trims floor(n / 4) from each
// end). Empty when neither applies.
std::vector<std::string> StatisticCaveats(const StudyData& study);

// The seed of the bootstrap intervals that figures compute themselves (for
// metrics that summary.json does not summarise).
inline constexpr uint64_t kFigureBootstrapSeed = 20231216;

}  // namespace qpole

#endif  // QPOLE_REPORT_STUDY_FIGURES_H_
