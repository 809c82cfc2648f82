#include "report/study_figures.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "stats/stats.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// Curves are drawn with at most this many points per series (every k-th
// episode, the last one always kept): a rolling-100 mean is smooth, and
// 10,000-point series would make the SVGs needlessly large.
constexpr size_t kMaxCurvePoints = 1000;
// Targets are averaged into at most this many bins of each run's updates.
constexpr size_t kMaxTargetBins = 400;

// Columns `names` of a CSV file with a header row, as numbers ("" or a
// non-number reads as NaN): core/csv.h's reader, the one aggregate uses.
std::vector<std::vector<double>> ReadCsvColumns(const fs::path& file,
                                                const std::vector<std::string>& names) {
  return qpole::ReadCsvColumns(ReadFile(file), names, "'" + file.string() + "'",
                               CsvCells::kNanIfMissing);
}

// Indices 0, k, 2k, ... and always the last one, at most about `max` of them.
std::vector<size_t> Decimate(size_t n, size_t max) {
  std::vector<size_t> idx;
  if (n == 0) return idx;
  const size_t step = (n + max - 1) / max;
  for (size_t i = 0; i < n; i += step) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

std::string KindName(FigureKind k) {
  switch (k) {
    case FigureKind::kCurves: return "curves";
    case FigureKind::kMetric: return "metric";
    case FigureKind::kTargets: return "targets";
    case FigureKind::kQVsReturn: return "q-vs-return";
    case FigureKind::kEvalCurves: return "eval-curves";
  }
  return "";
}

std::string TwoDigits(size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02zu", i);
  return buf;
}

// The value of config key `key` at a point, named by spec.names.
// A key that is no config key is looked up among the point's axes ("variant").
std::optional<SettingValue> PointValue(const PointData& p, const std::string& key) {
  auto it = p.config.find(key);
  if (it != p.config.end()) return it->second;
  if (p.axes.is_object() && p.axes.contains(key)) return SettingValue::FromJson(p.axes.at(key));
  return std::nullopt;
}

std::string NamedValue(const StudySpec& spec, const PointData& p, const std::string& key) {
  const std::optional<SettingValue> value = PointValue(p, key);
  if (!value) return "";
  const std::string v = value->ToString();
  auto n = spec.names.find(key);
  if (n != spec.names.end()) {
    auto m = n->second.find(v);
    if (m != n->second.end()) return m->second;
  }
  return v;
}

// Mean of `metric` at a point with its 95% interval: from summary.json when
// it summarises the metric, else bootstrapped here. nullopt when no finished
// run has it.
std::optional<Estimate> PointMean(const StudyData& study, const PointData& p,
                                  const std::string& metric, uint64_t stream) {
  const Json& metrics = p.summary.contains("metrics") ? p.summary.at("metrics") : Json();
  if (metrics.is_object() && metrics.contains(metric)) {
    const Json& m = metrics.at(metric);
    if (m.contains("mean") && m.at("mean").is_number() && m.at("mean_ci").is_array() &&
        m.at("mean_ci")[0].is_number()) {
      return Estimate{m.at("mean").get<double>(), m.at("mean_ci")[0].get<double>(),
                      m.at("mean_ci")[1].get<double>()};
    }
  }
  std::vector<double> v = PointMetricValues(p, metric);
  if (v.empty()) return std::nullopt;
  for (double x : v) {
    if (!std::isfinite(x)) return std::nullopt;
  }
  BootstrapOptions b;
  b.seed = kFigureBootstrapSeed;
  b.stream_index = stream;
  (void)study;
  return StratifiedBootstrapCi(v, Aggregate::kMean, b);
}

void AddThresholds(const FigureSpec& spec, double y_max, Figure& fig) {
  for (double t : spec.thresholds) {
    if (t <= y_max * 1.6) {
      fig.reference_lines.push_back({t, FormatNumber(t)});
    }
  }
}

struct CurveData {
  std::vector<double> episode, mean, lower, upper, env_steps;
  ValueRange range;    // the band is clamped to it
  bool clamped = false;  // some end of the band was outside it
};

// "[0, 500]", "[-1, 0]", "[0, inf)".
std::string RangeText(const ValueRange& r) {
  return "[" + FormatNumber(r.lo) + ", " + FormatNumber(r.hi) + (std::isinf(r.hi) ? ")" : "]");
}

// A point's mean curve (curves/<point>.csv) with its Student-t band clamped
// to the returns an episode can have (EpisodeReturnRange): with 2-10 seeds
// the t band of a curve near 0 or near the cap reaches past what any mean of
// returns can be (Fig. 2's band went to -60, Fig. 8's to -200). Clamping to
// the possible range, not to the seeds' observed range, keeps the band a 95%
// band: the true mean always lies in the possible range, so intersecting the
// interval with it can only raise its coverage, while the observed range of a
// few seeds can miss the true mean. curves/<point>.csv itself keeps the
// unclamped band (studies/aggregate.h).
CurveData ReadCurve(const StudyData& study, const PointData& p) {
  auto cols = ReadCsvColumns(study.dir / p.curve_file,
                             {"episode", "mean", "lower", "upper", "env_steps_mean"});
  CurveData c{cols[0], cols[1], cols[2], cols[3], cols[4], EpisodeReturnRange(p.config)};
  CurveBand band = ClampBand({c.mean, c.lower, c.upper}, c.range.lo, c.range.hi);
  c.clamped = band.lower != c.lower || band.upper != c.upper;
  c.lower = std::move(band.lower);
  c.upper = std::move(band.upper);
  return c;
}

// Mean over the point's runs of the rolling max and min of the return (the
// seed report's Figure 2 shows both beside the average).
std::pair<std::vector<double>, std::vector<double>> RollingMaxMin(const StudyData& study,
                                                                  const PointData& p,
                                                                  size_t window) {
  std::vector<std::vector<double>> maxes, mins;
  size_t length = std::numeric_limits<size_t>::max();
  for (const std::string& run : p.run_ids) {
    auto cols = ReadCsvColumns(study.dir / "runs" / run / "episodes.csv", {"return"});
    maxes.push_back(RollingMax(cols[0], window));
    mins.push_back(RollingMin(cols[0], window));
    length = std::min(length, cols[0].size());
  }
  std::vector<double> mx(length, 0.0), mn(length, 0.0);
  for (size_t r = 0; r < maxes.size(); ++r) {
    for (size_t i = 0; i < length; ++i) {
      mx[i] += maxes[r][i] / static_cast<double>(maxes.size());
      mn[i] += mins[r][i] / static_cast<double>(mins.size());
    }
  }
  return {mx, mn};
}

Series CurveSeries(const std::string& name, const CurveData& c, bool env_steps) {
  Series s;
  s.name = name;
  for (size_t i : Decimate(c.mean.size(), kMaxCurvePoints)) {
    s.x.push_back(env_steps ? c.env_steps[i] : c.episode[i]);
    s.y.push_back(c.mean[i]);
    s.lower.push_back(c.lower[i]);
    s.upper.push_back(c.upper[i]);
  }
  return s;
}

class Drawer {
 public:
  Drawer(const StudyData& study, const StudySpec& spec, const std::vector<std::string>& labels,
         const fs::path& dir, const FigureOptions& options)
      : study_(study), spec_(spec), labels_(labels), dir_(dir), options_(options) {}

  std::vector<DrawnFigure> DrawAll() {
    for (size_t i = 0; i < spec_.figures.size(); ++i) {
      const FigureSpec& f = spec_.figures[i];
      const std::string base = TwoDigits(i + 1) + "-" + KindName(f.kind);
      switch (f.kind) {
        case FigureKind::kCurves: Curves(f, base); break;
        case FigureKind::kMetric: Metric(f, base, i); break;
        case FigureKind::kTargets: Targets(f, base); break;
        case FigureKind::kQVsReturn: QVsReturn(f, base, i); break;
        case FigureKind::kEvalCurves: EvalCurves(f, base, i); break;
      }
    }
    return std::move(out_);
  }

 private:
  void Emit(const FigureSpec& spec, Figure fig, const std::string& basename, bool panel = false) {
    DrawnFigure d;
    d.spec = &spec;
    d.title = fig.title;
    d.basename = basename;
    d.panel = panel;
    WriteFigure(fig, dir_, basename, options_);
    d.png = dir_ / (basename + ".png");
    d.drawn = true;
    out_.push_back(std::move(d));
  }

  void Skip(const FigureSpec& spec, const std::string& basename, const std::string& note) {
    DrawnFigure d;
    d.spec = &spec;
    d.title = spec.title;
    d.basename = basename;
    d.note = note;
    out_.push_back(std::move(d));
  }

  Figure Base(const FigureSpec& spec) const {
    Figure fig;
    fig.title = spec.title;
    fig.x_label = spec.x_label;
    fig.y_label = spec.y_label;
    return fig;
  }

  void Curves(const FigureSpec& spec, const std::string& base) {
    const bool steps = spec.x == "env_steps";
    std::vector<std::pair<size_t, CurveData>> curves;
    for (size_t p : Selected(spec)) {
      const PointData& pd = study_.points[p];
      if (!pd.curve_file.empty()) curves.emplace_back(p, ReadCurve(study_, pd));
    }
    if (curves.empty()) return Skip(spec, base, "no finished run yet");
    double y_min = 0, y_max = 1;
    for (const auto& [p, c] : curves) {
      for (double v : c.upper) y_max = std::max(y_max, v);
      for (double v : c.lower) y_min = std::min(y_min, v);
    }
    if (spec.per_point) {
      for (const auto& [p, c] : curves) {
        Figure fig = Base(spec);
        fig.title = spec.title + ": " + labels_[p];
        fig.series.push_back(CurveSeries(
            "mean over " + std::to_string(study_.points[p].run_ids.size()) + " seeds (95% band" +
                (c.clamped ? " clamped to " + RangeText(c.range) : "") + ")",
            c, steps));
        fig.y_range = AxisRange{y_min, y_max * 1.05};
        AddThresholds(spec, y_max, fig);
        Emit(spec, fig, base + "-" + study_.points[p].id, true);
      }
      return;
    }
    Figure fig = Base(spec);
    for (const auto& [p, c] : curves) {
      std::string name = labels_[p];
      if (spec.minmax) {
        name = "average over 100 episodes (mean over seeds, 95% band" +
               (c.clamped ? " clamped to " + RangeText(c.range) : "") + ")";
      } else if (c.clamped) {
        name += " (band clamped to " + RangeText(c.range) + ")";
      }
      fig.series.push_back(CurveSeries(name, c, steps));
      if (spec.minmax) {
        const PointData& pd = study_.points[p];
        const int64_t window = pd.summary.contains("curve") && pd.summary.at("curve").is_object()
                                   ? pd.summary.at("curve").value("window", int64_t{100})
                                   : 100;
        auto [mx, mn] = RollingMaxMin(study_, pd, static_cast<size_t>(std::max<int64_t>(window, 1)));
        Series smax, smin;
        smax.name = "maximum over 100 episodes (mean over seeds)";
        smin.name = "minimum over 100 episodes (mean over seeds)";
        for (size_t i : Decimate(std::min(mx.size(), c.mean.size()), kMaxCurvePoints)) {
          const double x = steps ? c.env_steps[i] : c.episode[i];
          smax.x.push_back(x);
          smax.y.push_back(mx[i]);
          smin.x.push_back(x);
          smin.y.push_back(mn[i]);
          y_max = std::max(y_max, mx[i]);
        }
        if (!smax.x.empty()) {
          fig.series.push_back(smax);
          fig.series.push_back(smin);
        }
      }
    }
    AddThresholds(spec, y_max, fig);
    Emit(spec, fig, base);
  }

  // The points a figure draws: spec.only's, in its order, else all.
  std::vector<size_t> Selected(const FigureSpec& spec) const {
    std::vector<size_t> out;
    if (spec.only.empty()) {
      for (const PointData& p : study_.points) out.push_back(p.index);
      return out;
    }
    for (const std::string& label : spec.only) {
      for (const PointData& p : study_.points) {
        if (p.label == label) out.push_back(p.index);
      }
    }
    return out;
  }

  void EvalCurves(const FigureSpec& spec, const std::string& base, size_t figure_index) {
    Figure fig = Base(spec);  // legend top left: curves start low and rise
    double y_max = 1, x_max = 0;
    for (size_t p : Selected(spec)) {
      const PointData& pd = study_.points[p];
      std::vector<EvalCurve> runs;
      for (const std::string& run : pd.run_ids) {
        const fs::path file = study_.dir / "runs" / run / "eval.csv";
        std::error_code ec;
        if (fs::exists(file, ec)) runs.push_back(ReadEvalCurve(file));
      }
      if (runs.empty()) continue;
      EvalGrid g = CommonEvalGrid(runs);
      if (g.grid.empty()) continue;
      BootstrapOptions b;
      b.seed = kFigureBootstrapSeed;
      b.stream_index = (figure_index << 32) + (static_cast<uint64_t>(p) << 20);
      const CurveBand band = IqmBand(g.values, b);
      Series s;
      s.name = labels_[p] + " (IQM of " + std::to_string(runs.size()) + " seeds)";
      s.x = g.grid;
      s.y = band.mean;
      s.lower = band.lower;
      s.upper = band.upper;
      for (double v : s.upper) y_max = std::max(y_max, v);
      x_max = std::max(x_max, g.grid.back());
      fig.series.push_back(std::move(s));
    }
    if (fig.series.empty()) {
      return Skip(spec, base, "no run has eval.csv (set dqn.eval_every > 0)");
    }
    fig.x_range = AxisRange{0, std::max(1.0, x_max)};
    fig.y_range = AxisRange{0, std::max(1.0, y_max) * 1.05};
    // Many long legend entries (the ablation's eight variants) would cover
    // the curves inside the plot.
    if (fig.series.size() > 4) fig.legend = LegendPosition::kOutsideRight;
    AddThresholds(spec, y_max, fig);
    Emit(spec, fig, base);
  }

  void Metric(const FigureSpec& spec, const std::string& base, size_t figure_index) {
    const Json& axes = study_.study.at("axes");
    std::string axis = spec.axis;
    if (axis.empty() && !axes.empty()) axis = axes[0].at("key").get<std::string>();
    // Numeric x when every point's value of the axis is a number.
    bool numeric = !axis.empty();
    for (const PointData& p : study_.points) {
      auto it = p.config.find(axis);
      if (it == p.config.end() || it->second.kind != SettingValue::Kind::kNumber) numeric = false;
      if (numeric && spec.log_x && it->second.number <= 0) numeric = false;
    }
    // Series: one per combination of the other axes' values.
    std::vector<std::string> other_axes;
    for (const Json& a : axes) {
      const std::string k = a.at("key").get<std::string>();
      if (k != axis) other_axes.push_back(k);
    }
    std::vector<std::string> series_keys;
    std::map<std::string, Series> series;
    Figure fig = Base(spec);
    fig.log_x = numeric && spec.log_x;
    std::vector<std::string> categories;
    double y_max = 0, x_min = 0, x_max = 0;
    bool any = false;
    for (size_t pi : Selected(spec)) {
      const PointData& p = study_.points[pi];
      auto est = PointMean(study_, p, spec.metric, (figure_index << 16) + p.index);
      if (!est) continue;
      std::string group;
      for (const std::string& k : other_axes) {
        group += (group.empty() ? "" : ", ") + k + " = " + NamedValue(spec_, p, k);
      }
      if (!series.count(group)) {
        series_keys.push_back(group);
        Series s;
        s.name = group.empty() ? "mean over seeds, 95% bootstrap interval" : group;
        s.style = SeriesStyle::kLinesPoints;
        s.interval = IntervalStyle::kErrorBars;
        series[group] = s;
      }
      double x;
      if (numeric) {
        x = p.config.at(axis).number;
      } else {
        const std::string cat = axis.empty() ? labels_[p.index] : NamedValue(spec_, p, axis);
        auto it = std::find(categories.begin(), categories.end(), cat);
        if (it == categories.end()) {
          categories.push_back(cat);
          it = categories.end() - 1;
        }
        x = static_cast<double>(it - categories.begin());
      }
      Series& s = series[group];
      s.x.push_back(x);
      s.y.push_back(est->point);
      s.lower.push_back(est->lower);
      s.upper.push_back(est->upper);
      y_max = std::max(y_max, est->upper);
      x_min = any ? std::min(x_min, x) : x;
      x_max = any ? std::max(x_max, x) : x;
      any = true;
    }
    if (!any) return Skip(spec, base, "no finished run has metric '" + spec.metric + "'");
    for (const std::string& k : series_keys) {
      Series& s = series[k];
      if (!numeric) s.style = SeriesStyle::kPoints;
      fig.series.push_back(s);
    }
    if (numeric) {
      if (fig.log_x) {
        fig.x_range = AxisRange{x_min / 1.5, x_max * 1.5};
      } else {
        const double pad = x_max > x_min ? 0.06 * (x_max - x_min) : 0.5;
        fig.x_range = AxisRange{x_min - pad, x_max + pad};
      }
      if (study_.points.size() <= 12) {
        for (const PointData& p : study_.points) {
          const double x = p.config.at(axis).number;
          if (std::none_of(fig.x_ticks.begin(), fig.x_ticks.end(),
                           [&](const auto& t) { return t.first == x; })) {
            fig.x_ticks.emplace_back(x, FormatNumber(x));
          }
        }
      }
    } else {
      for (size_t i = 0; i < categories.size(); ++i) {
        fig.x_ticks.emplace_back(static_cast<double>(i), categories[i]);
      }
      fig.x_range = AxisRange{-0.5, static_cast<double>(categories.size()) - 0.5};
    }
    fig.y_range = AxisRange{0, std::max(1.0, y_max * 1.12)};
    if (spec.metric.find("return") != std::string::npos || spec.metric == "auc") {
      AddThresholds(spec, y_max, fig);
    }
    Emit(spec, fig, base);
  }

  // Per update, the DQN target (eq. 2) and the Double DQN target (eq. 3) on
  // the same batch, or their gap, against the fraction of training: each
  // run's updates are cut into `bins` equal shares of its own training (bin
  // k holds updates [k n / bins, (k + 1) n / bins) of a run of n updates), so
  // that runs of different lengths meet on one x axis. A study with a fixed
  // episode count gives an agent whose episodes last longer more updates
  // (the overestimation study's DQN agent about 650 in quick mode, its
  // Double DQN agent 3,200): on an update axis their lines would end far
  // apart and compare early training with late. `bins` is the same for every
  // point (at most kMaxTargetBins, at most the fewest updates of any run), so
  // all series share their x values.
  void Targets(const FigureSpec& spec, const std::string& base) {
    Figure all = Base(spec);
    all.legend = LegendPosition::kBottomRight;
    if (spec.gap) {
      all.reference_lines.push_back({0.0, "equal targets"});
      all.legend = LegendPosition::kTopRight;
    }
    struct PointTargets {
      size_t point = 0;
      std::vector<std::vector<double>> dqn, ddqn;  // per run, per update
    };
    std::vector<PointTargets> points;
    size_t fewest = std::numeric_limits<size_t>::max();
    for (const PointData& p : study_.points) {
      PointTargets t;
      t.point = p.index;
      for (const std::string& run : p.run_ids) {
        const fs::path file = study_.dir / "runs" / run / "targets.csv";
        std::error_code ec;
        if (!fs::exists(file, ec)) continue;
        auto cols = ReadCsvColumns(file, {"dqn_target", "double_dqn_target"});
        if (cols[0].empty()) continue;
        fewest = std::min(fewest, cols[0].size());
        t.dqn.push_back(std::move(cols[0]));
        t.ddqn.push_back(std::move(cols[1]));
      }
      if (!t.dqn.empty()) points.push_back(std::move(t));
    }
    if (points.empty()) {
      return Skip(spec, base, "no run has targets.csv (set dqn.log_targets = true)");
    }
    const size_t bins = std::min(kMaxTargetBins, fewest);
    std::vector<double> x;
    for (size_t k = 0; k < bins; ++k) {
      x.push_back((static_cast<double>(k) + 0.5) / static_cast<double>(bins));
    }
    std::vector<std::pair<size_t, Figure>> panels;
    for (const PointTargets& t : points) {
      // Per run, the mean of each bin, in update order; with `gap`, of
      // DQN target - Double DQN target.
      auto binned = [&](const std::vector<std::vector<double>>& runs, bool gap) {
        std::vector<std::vector<double>> out;
        for (size_t r = 0; r < runs.size(); ++r) {
          const size_t n = runs[r].size();
          std::vector<double> b;
          for (size_t k = 0; k < bins; ++k) {
            const size_t s = k * n / bins, e = (k + 1) * n / bins;
            double sum = 0;
            for (size_t i = s; i < e; ++i) sum += gap ? runs[r][i] - t.ddqn[r][i] : runs[r][i];
            b.push_back(sum / static_cast<double>(e - s));
          }
          out.push_back(std::move(b));
        }
        return out;
      };
      size_t lo = std::numeric_limits<size_t>::max(), hi = 0;
      for (const auto& run : t.dqn) {
        lo = std::min(lo, run.size());
        hi = std::max(hi, run.size());
      }
      const std::string runs = std::to_string(t.dqn.size()) + " seeds, " +
                               (lo == hi ? std::to_string(lo)
                                         : std::to_string(lo) + "-" + std::to_string(hi)) +
                               " updates";
      auto series = [&](const std::string& name, const CurveBand& band) {
        Series s;
        s.name = name;
        s.x = x;
        s.y = band.mean;
        s.lower = band.lower;
        s.upper = band.upper;
        return s;
      };
      const std::string& label = labels_[t.point];
      if (spec.gap) {
        // On one batch the DQN target is never below the Double DQN target:
        // both evaluate with the same network, and a max over actions is at
        // least the value of any one action (so is each logged batch mean,
        // rounding being monotone). The band is clamped at 0 for that reason.
        const CurveBand band = MeanBand(binned(t.dqn, true));
        const CurveBand clamped =
            ClampBand(band, 0.0, std::numeric_limits<double>::infinity());
        all.series.push_back(series(label + " (" + runs + "; 95% band" +
                                        (clamped.lower != band.lower ? " clamped at 0" : "") + ")",
                                    clamped));
        continue;
      }
      const std::string who = spec.per_point ? std::string() : label + ": ";
      Series sa = series(who + "DQN target, eq. 2 (mean of " + runs + ", 95% band)",
                         MeanBand(binned(t.dqn, false)));
      Series sb = series(who + "Double DQN target, eq. 3 (mean of " + runs + ", 95% band)",
                         MeanBand(binned(t.ddqn, false)));
      if (spec.per_point) {
        Figure fig = Base(spec);
        fig.title = spec.title + ": " + label;
        fig.legend = LegendPosition::kBottomRight;
        fig.series = {std::move(sa), std::move(sb)};
        panels.emplace_back(t.point, std::move(fig));
      } else {
        all.series.push_back(std::move(sa));
        all.series.push_back(std::move(sb));
      }
    }
    if (!panels.empty()) {
      for (auto& [p, fig] : panels) {
        fig.x_range = AxisRange{0, 1};
        Emit(spec, std::move(fig), base + "-" + study_.points[p].id, true);
      }
      return;
    }
    all.x_range = AxisRange{0, 1};
    Emit(spec, all, base);
  }

  void QVsReturn(const FigureSpec& spec, const std::string& base, size_t figure_index) {
    Figure fig = Base(spec);
    Series q, g;
    q.name = "greedy Q estimate, max_a Q(s, a)";
    g.name = "true discounted return (greedy rollouts)";
    for (Series* s : {&q, &g}) {
      s->style = SeriesStyle::kPoints;
      s->interval = IntervalStyle::kErrorBars;
    }
    double y_max = 1, y_min = 0;
    size_t k = 0;
    for (const PointData& p : study_.points) {
      auto eq = PointMean(study_, p, "q_estimate", (figure_index << 16) + 2 * p.index);
      auto eg = PointMean(study_, p, "true_return", (figure_index << 16) + 2 * p.index + 1);
      if (!eq || !eg) continue;
      const double x = static_cast<double>(k);
      fig.x_ticks.emplace_back(x, labels_[p.index]);
      q.x.push_back(x - 0.08);
      g.x.push_back(x + 0.08);
      for (auto [s, e] : {std::pair{&q, *eq}, std::pair{&g, *eg}}) {
        s->y.push_back(e.point);
        s->lower.push_back(e.lower);
        s->upper.push_back(e.upper);
        y_max = std::max(y_max, e.upper);
        y_min = std::min(y_min, e.lower);
      }
      ++k;
    }
    if (k == 0) return Skip(spec, base, "no finished run has q_estimate and true_return (DQN only)");
    fig.series = {q, g};
    fig.x_range = AxisRange{-0.5, static_cast<double>(k) - 0.5};
    fig.y_range = AxisRange{y_min, y_max * 1.25};
    Emit(spec, fig, base);
  }

  const StudyData& study_;
  const StudySpec& spec_;
  const std::vector<std::string>& labels_;
  fs::path dir_;
  const FigureOptions& options_;
  std::vector<DrawnFigure> out_;
};

}  // namespace

ValueRange EpisodeReturnRange(const SettingValues& config) {
  auto it = config.find("env.sutton_barto_reward");
  if (it != config.end() && it->second.kind == SettingValue::Kind::kBool && it->second.boolean) {
    return {-1.0, 0.0};
  }
  ValueRange r{0.0, std::numeric_limits<double>::infinity()};
  it = config.find("env.max_episode_steps");
  if (it != config.end() && it->second.kind == SettingValue::Kind::kNumber &&
      it->second.number > 0) {
    r.hi = it->second.number;
  }
  return r;
}

std::vector<std::string> StatisticCaveats(const StudyData& study) {
  std::vector<std::string> out;
  size_t runs = 0, short_runs = 0;
  int64_t fewest = std::numeric_limits<int64_t>::max(), most = 0, window = 0;
  size_t fewest_seeds = std::numeric_limits<size_t>::max();
  for (const PointData& p : study.points) {
    if (!p.run_ids.empty()) fewest_seeds = std::min(fewest_seeds, p.run_ids.size());
    for (const Json& r : p.run_summaries) {
      if (!r.is_object() || !r.contains("episodes") || !r.contains("window")) continue;
      ++runs;
      const int64_t episodes = r.at("episodes").get<int64_t>();
      const int64_t w = r.at("window").get<int64_t>();
      if (episodes >= w) continue;
      ++short_runs;
      fewest = std::min(fewest, episodes);
      most = std::max(most, episodes);
      window = std::max(window, w);
    }
  }
  if (short_runs > 0) {
    const std::string w = std::to_string(window);
    const std::string episodes =
        fewest == most ? std::to_string(fewest) : std::to_string(fewest) + "-" + std::to_string(most);
    out.push_back(
        (short_runs == runs ? std::string("Every run") : std::to_string(short_runs) + " of " +
                                                             std::to_string(runs) + " runs") +
        " of this study " + (short_runs == runs ? "has" : "have") + " fewer episodes (" +
        episodes + ") than the " + w +
        "-episode window (output.window), so for them some statistics mean nothing: the final " +
        w + "-episode average return (final_avg_return, and best_avg_return) is the mean over "
        "all of a run's episodes, the same number as its AUC (claims on final_avg_return and on "
        "auc judge the same values); each point of the learning curves is the mean of the episodes so far; and no "
        "such run can reach 195 or 475 (episodes_to_195, episodes_to_475), since only full " +
        w + "-episode windows count." +
        (study.study.value("quick", false) ? " Quick mode shortened the runs." : ""));
  }
  if (fewest_seeds < 4) {
    out.push_back("With " + std::to_string(fewest_seeds) + " seed(s) at a point, its IQM trims "
                  "nothing (a quarter of fewer than 4 runs rounds down to none): it is the "
                  "mean, and the IQM column repeats the mean column.");
  }
  return out;
}

std::vector<std::string> PointLabels(const StudySpec& spec, const StudyData& study) {
  std::vector<std::string> sweep_labels;
  for (const PointData& p : study.points) sweep_labels.push_back(p.label);
  if (spec.label.empty()) return sweep_labels;
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const PointData& p : study.points) {
    std::string label;
    size_t i = 0;
    while (i < spec.label.size()) {
      const size_t open = spec.label.find('{', i);
      if (open == std::string::npos) {
        label += spec.label.substr(i);
        break;
      }
      const size_t close = spec.label.find('}', open);
      if (close == std::string::npos) return sweep_labels;
      label += spec.label.substr(i, open - i);
      const std::string key = spec.label.substr(open + 1, close - open - 1);
      if (!PointValue(p, key)) return sweep_labels;
      label += NamedValue(spec, p, key);
      i = close + 1;
    }
    if (!seen.insert(label).second) return sweep_labels;
    out.push_back(label);
  }
  return out;
}

std::vector<DrawnFigure> DrawStudyFigures(const StudyData& study, const StudySpec& spec,
                                          const std::vector<std::string>& labels,
                                          const fs::path& dir, const FigureOptions& options) {
  QPOLE_CHECK_EQ(labels.size(), study.points.size());
  return Drawer(study, spec, labels, dir, options).DrawAll();
}

}  // namespace qpole
