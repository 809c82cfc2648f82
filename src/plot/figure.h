// Figures: a small description of a 2-D plot, written as data (CSV), a
// gnuplot script that reads it, and the rendered PNG and SVG.
//
// Every figure qpole draws goes through WriteFigure, so all share one look:
// 900x560 pixels, 12-point font, a light grid, the Okabe-Ito colour-blind-safe
// palette with a distinct dash type and point type per series, and
// translucent confidence bands.
#ifndef QPOLE_PLOT_FIGURE_H_
#define QPOLE_PLOT_FIGURE_H_

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/format.h"  // FormatNumber, the form of every number in a figure's CSV

namespace qpole {

// How a series' (x, y) points are drawn.
enum class SeriesStyle { kLine, kPoints, kLinesPoints, kBars };

// How a series' lower/upper values are drawn, when it has them.
enum class IntervalStyle {
  kBand,       // translucent filled band between lower and upper (filledcurves)
  kErrorBars,  // vertical error bars at each x (yerrorbars)
};

enum class LegendPosition {
  kTopLeft,
  kTopRight,
  kBottomLeft,
  kBottomRight,
  kOutsideRight,  // to the right of the plot area
  kHidden,
};

// One named series.
struct Series {
  std::string name;       // legend entry; any text (drawn literally)
  std::vector<double> x;  // REQUIRES: non-empty; same size as y
  std::vector<double> y;
  // Interval around y: both empty (none) or both of x's size.
  std::vector<double> lower;
  std::vector<double> upper;
  SeriesStyle style = SeriesStyle::kLine;
  IntervalStyle interval = IntervalStyle::kBand;
};

struct AxisRange {
  double min = 0.0;  // REQUIRES: finite, min < max
  double max = 1.0;
};

// A dashed grey horizontal line across the plot, e.g. a "solved" threshold.
struct ReferenceLine {
  double y = 0.0;
  std::string label;  // drawn just above the line at the left; may be empty
};

struct Figure {
  std::string title;
  std::string x_label;  // with units, e.g. "episode"
  std::string y_label;  // with units, e.g. "return (steps balanced)"
  bool log_x = false;   // logarithmic x axis; REQUIRES then: every x > 0
  std::optional<AxisRange> x_range;  // automatic when absent
  std::optional<AxisRange> y_range;  // automatic when absent
  LegendPosition legend = LegendPosition::kTopLeft;
  // Custom x tick marks (position, label), e.g. for a categorical axis;
  // automatic ticks when empty.
  std::vector<std::pair<double, std::string>> x_ticks;
  std::vector<ReferenceLine> reference_lines;
  std::vector<Series> series;  // REQUIRES: non-empty
};

struct FigureOptions {
  // The gnuplot program, looked up on PATH when it has no '/'.
  std::string gnuplot = "gnuplot";
  int width = 900;     // pixels (PNG and SVG)
  int height = 560;    // pixels
  int font_size = 12;  // points
};

// Checks that `figure` can be drawn. Throws Error naming the figure, the
// series and the problem: no series, an empty series, x/y/lower/upper of
// mismatched sizes, only one of lower/upper, a non-positive x on a log axis,
// or a bad axis range. Malformed figures are reported as Error rather than a
// check failure so that a report step fails with a message, after the
// study's results are already saved.
void ValidateFigure(const Figure& figure);

// The data behind `figure` as tidy CSV: header "series,x,y,lo,hi", then one
// row per point, series after series in order; lo and hi are empty for
// series without an interval. Numbers are the shortest strings that read
// back to the same double (std::to_chars), so the same figure gives the same
// bytes. Series names are quoted per RFC 4180 when needed.
// REQUIRES: ValidateFigure(figure) does not throw.
std::string FigureCsv(const Figure& figure);

// The gnuplot script for `figure`, reading `basename`.csv and writing
// `basename`.png and `basename`.svg in the current directory. It can be run
// again by hand: `cd DIR && gnuplot BASENAME.gp`, or with other paths,
// `gnuplot -c BASENAME.gp DATA.csv OUT.png OUT.svg`. It uses the pngcairo
// terminal when gnuplot has it and falls back to png.
// REQUIRES: ValidateFigure(figure) does not throw.
std::string FigureScript(const Figure& figure, const std::string& basename,
                         const FigureOptions& options = {});

// Writes dir/basename.{csv,gp,png,svg}, creating `dir` if needed. The CSV and
// script are written to temporary files, gnuplot renders to temporary files,
// and all four are renamed into place only after gnuplot succeeded; on any
// failure the temporary files are removed and no output (new or partial) is
// left behind. Throws Error if the figure is invalid (see ValidateFigure,
// checked before anything is written), `basename` is not a plain file name
// of [A-Za-z0-9._-] (not starting with '.'), gnuplot is not installed,
// gnuplot fails (the message includes its output), or a file cannot be
// written.
void WriteFigure(const Figure& figure, const std::filesystem::path& dir,
                 const std::string& basename,
                 const FigureOptions& options = {});

}  // namespace qpole

#endif  // QPOLE_PLOT_FIGURE_H_
