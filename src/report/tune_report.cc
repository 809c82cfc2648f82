#include "report/tune_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/io.h"
#include "plot/figure.h"
#include "report/html.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// "[0, 1, 2]".
std::string Seeds(const std::vector<int64_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

// Ticks of a logarithmic axis over [low, high]: 1, 2 and 5 times the powers
// of ten inside it, or every digit times them where that gives fewer than
// three (gnuplot's own log ticks are the powers of ten alone, often only one
// inside a searched range). REQUIRES: 0 < low < high.
std::vector<std::pair<double, std::string>> LogAxisTicks(double low, double high) {
  std::vector<std::pair<double, std::string>> ticks;
  const int first = static_cast<int>(std::floor(std::log10(low)));
  const int last = static_cast<int>(std::ceil(std::log10(high)));
  for (const std::vector<int>& mantissas : {std::vector<int>{1, 2, 5},
                                            std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    ticks.clear();
    for (int e = first; e <= last; ++e) {
      for (int m : mantissas) {
        char label[32];
        std::snprintf(label, sizeof label, "%g", m * std::pow(10.0, e));
        const double v = std::strtod(label, nullptr);  // 5e-06, not 4.99...e-06
        if (v < low * (1 - 1e-9) || v > high * (1 + 1e-9)) continue;
        ticks.emplace_back(v, label);
      }
    }
    if (ticks.size() >= 3) break;
  }
  return ticks;
}

// x position of a trial's value for key k's figure; choices are placed at
// their index, and a value that is none of them (the base trial's may not
// be) is NaN, left out of the figure.
double FigureX(const SearchKey& k, const std::string& text) {
  if (k.kind == SearchKey::Kind::kChoice) {
    const auto it = std::find(k.choices.begin(), k.choices.end(), text);
    return it == k.choices.end() ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(it - k.choices.begin());
  }
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

void WriteTuneReport(const TuneSpace& space, const TuneResult& r, const fs::path& dir) {
  const std::vector<Rung>& rungs = space.rungs();
  const HalvingResult& hr = r.halving;
  std::vector<std::vector<std::string>> values(space.candidates());
  for (size_t t = 0; t < space.candidates(); ++t) values[t] = space.Sample(t);
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>qpole tune " +
      HtmlEscape(space.name()) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
      "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px;"
      "text-align:right}tr.best{background:#e6f4ea}img{max-width:100%}</style></head><body>\n";
  html += "<h1>qpole tune " + HtmlEscape(space.name()) + "</h1>\n<p>Space file <code>" +
          HtmlEscape(space.file().string()) + "</code>, base <code>" +
          HtmlEscape(space.base_as_written()) + "</code>. Objective: " +
          (space.maximize() ? "maximize" : "minimize") + " the " + space.aggregate() +
          " of <code>" + HtmlEscape(space.metric()) + "</code> over tuning seeds " +
          Seeds(space.tuning_seeds()) +
          (space.last_rung_seeds().empty()
               ? std::string()
               : " (the last rung: " + Seeds(space.last_rung_seeds()) + ")") +
          ". Successive halving (Li et al. 2017), eta " +
          std::to_string(space.eta()) + ":";
  for (size_t k = 0; k < rungs.size(); ++k) {
    html += (k ? "," : "") + std::string(" ") + std::to_string(hr.trials[k].size()) + " trials at " +
            HtmlEscape(space.budget_key()) + " = " + std::to_string(rungs[k].budget);
  }
  html += ".</p>\n<p>Best: <b>" + r.best_id + "</b>. ";
  if (space.heldout_seeds().empty()) {
    html += "No held-out seeds.</p>\n";
  } else {
    html += "Held-out seeds " + Seeds(space.heldout_seeds()) + ": best config " +
            HtmlEscape(DescribeHeldout(space, r.best)) + "; base config " +
            (r.base_won ? std::string("the same (the base trial won)")
                        : HtmlEscape(DescribeHeldout(space, r.base))) +
            ".</p>\n";
    html += "<p>" + HtmlEscape(DescribeHeldoutSolved(space, r)) + ".</p>\n";
    if (!r.warning.empty()) {
      html += "<p class=\"warning\"><b>" + HtmlEscape(r.warning) + "</b></p>\n";
    }
  }
  html += "<p>" + HtmlEscape(r.preset) + "</p>\n";

  // Figures: the objective against each key, one series per rung.
  const fs::path figures = dir / "figures";
  for (const SearchKey& k : space.keys()) {
    Figure fig;
    fig.title = space.metric() + " against " + k.key;
    fig.x_label = k.key;
    fig.y_label = space.aggregate() + " of " + space.metric() + " over tuning seeds";
    fig.log_x = k.kind == SearchKey::Kind::kLogUniform;
    if (fig.log_x) {
      fig.x_ticks = LogAxisTicks(k.low, k.high);
      fig.x_range = AxisRange{k.low, k.high};
    }
    fig.legend = LegendPosition::kOutsideRight;
    if (k.kind == SearchKey::Kind::kChoice) {
      for (size_t i = 0; i < k.choices.size(); ++i) {
        fig.x_ticks.emplace_back(static_cast<double>(i), k.choices[i]);
      }
      fig.x_range = AxisRange{-0.5, static_cast<double>(k.choices.size()) - 0.5};
    }
    const size_t ki = static_cast<size_t>(&k - space.keys().data());
    for (size_t g = 0; g < hr.trials.size(); ++g) {
      Series s;
      s.name = "rung " + std::to_string(g) + " (" + std::to_string(rungs[g].budget) + ")";
      s.style = SeriesStyle::kPoints;
      for (size_t i = 0; i < hr.trials[g].size(); ++i) {
        const double x = FigureX(k, values[hr.trials[g][i]][ki]);
        if (std::isnan(hr.scores[g][i]) || std::isnan(x)) continue;
        s.x.push_back(x);
        s.y.push_back(hr.scores[g][i]);
      }
      if (!s.x.empty()) fig.series.push_back(std::move(s));
    }
    if (fig.series.empty()) continue;
    WriteFigure(fig, figures, k.key);
    html += "<h2>" + HtmlEscape(k.key) + "</h2>\n<img src=\"figures/" + HtmlEscape(k.key) +
            ".svg\" alt=\"" + HtmlEscape(fig.title) + "\">\n";
  }

  // The trial table.
  html += "<h2>Trials</h2>\n<table>\n<tr><th>trial</th>";
  for (const SearchKey& k : space.keys()) html += "<th>" + HtmlEscape(k.key) + "</th>";
  for (size_t g = 0; g < rungs.size(); ++g) {
    html += "<th>rung " + std::to_string(g) + "<br>" + std::to_string(rungs[g].budget) + "</th>";
  }
  html += "</tr>\n";
  for (size_t t = 0; t < space.candidates(); ++t) {
    html += std::string("<tr") + (t == hr.best ? " class=\"best\"" : "") + "><td>" +
            space.TrialName(t) + "</td>";
    for (const std::string& v : values[t]) html += "<td>" + HtmlEscape(v) + "</td>";
    for (size_t g = 0; g < hr.trials.size(); ++g) {
      auto it = std::find(hr.trials[g].begin(), hr.trials[g].end(), t);
      html += "<td>" +
              (it == hr.trials[g].end() ? std::string()
                                        : FormatScore(hr.scores[g][it - hr.trials[g].begin()])) +
              "</td>";
    }
    html += "</tr>\n";
  }
  html += "</table>\n<p>Machine-readable: <code>tune.json</code>; the preset: "
          "<code>best.toml</code>.</p>\n</body></html>\n";
  WriteFileAtomic(dir / "report.html", html);
}


}  // namespace qpole
