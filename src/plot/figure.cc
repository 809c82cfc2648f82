#include "plot/figure.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/error.h"
#include "core/format.h"
#include "core/io.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// Okabe & Ito (2008) colour-blind-safe palette, yellow last (weak on white).
constexpr std::array<const char*, 8> kColors = {
    "#0072B2", "#D55E00", "#009E73", "#CC79A7",
    "#E69F00", "#56B4E9", "#000000", "#F0E442"};
// gnuplot dash types: solid, dashed, dash-dot, dash-dot-dot, dotted.
constexpr std::array<int, 5> kDashTypes = {1, 2, 4, 5, 3};
// Filled circle, square, triangle, inverted triangle, diamond, pentagon.
constexpr std::array<int, 6> kPointTypes = {7, 5, 9, 11, 13, 15};

std::string FigureName(const Figure& figure) {
  return figure.title.empty() ? std::string("(untitled figure)")
                              : "figure '" + figure.title + "'";
}

// A gnuplot single-quoted string: no escapes are processed inside, '' is a
// literal quote. Newlines would end the command, so they become spaces.
std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

// A CSV field per RFC 4180: quoted when it holds a comma, quote or newline.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += "\"";
  return out;
}

bool IsPlainBasename(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                    (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool HasInterval(const Series& s) { return !s.lower.empty(); }

void ValidateRange(const Figure& figure, const std::optional<AxisRange>& range,
                   const char* axis) {
  if (!range) return;
  if (!std::isfinite(range->min) || !std::isfinite(range->max) ||
      !(range->min < range->max)) {
    throw Error(FigureName(figure) + ": " + axis + " range [" +
                FormatNumber(range->min) + ", " + FormatNumber(range->max) +
                "] must be finite with min < max");
  }
  if (std::string(axis) == "x" && figure.log_x && range->min <= 0.0) {
    throw Error(FigureName(figure) + ": x range starts at " +
                FormatNumber(range->min) + " on a log axis; must be > 0");
  }
}

// --- Running gnuplot -----------------------------------------------------

struct ProcessResult {
  bool started = false;  // false: the program could not be executed
  int exec_errno = 0;    // why, when !started
  int status = 0;        // waitpid status, when started
  std::string output;    // stdout and stderr together
};

void CloseIfOpen(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Runs argv[0] (searched on PATH) in directory `cwd` with stdin from
// /dev/null, capturing its stdout and stderr.
ProcessResult RunProcess(const std::vector<std::string>& args,
                         const fs::path& cwd) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string dir = cwd.string();

  int out_pipe[2] = {-1, -1};
  int err_pipe[2] = {-1, -1};  // carries errno from a failed exec
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    CloseIfOpen(out_pipe[0]);
    CloseIfOpen(out_pipe[1]);
    throw Error("cannot run " + args[0] + ": pipe: " + why);
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    for (int* fd : {&out_pipe[0], &out_pipe[1], &err_pipe[0], &err_pipe[1]}) {
      CloseIfOpen(*fd);
    }
    throw Error("cannot run " + args[0] + ": fork: " + why);
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls from here on.
    int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(out_pipe[1], STDERR_FILENO);
    if (::chdir(dir.c_str()) == 0) ::execvp(argv[0], argv.data());
    const int e = errno;
    ssize_t ignored = ::write(err_pipe[1], &e, sizeof(e));
    (void)ignored;
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);

  ProcessResult result;
  std::array<char, 4096> buffer;
  for (;;) {
    const ssize_t n = ::read(out_pipe[0], buffer.data(), buffer.size());
    if (n > 0) {
      result.output.append(buffer.data(), static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(out_pipe[0]);
  int child_errno = 0;
  ssize_t got;
  do {
    got = ::read(err_pipe[0], &child_errno, sizeof(child_errno));
  } while (got < 0 && errno == EINTR);
  ::close(err_pipe[0]);
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  result.started = got != static_cast<ssize_t>(sizeof(child_errno));
  result.exec_errno = result.started ? 0 : child_errno;
  return result;
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

std::atomic<uint64_t> temp_counter{0};

// Removes the files it holds unless released.
class TempFiles {
 public:
  ~TempFiles() {
    for (const fs::path& p : paths_) {
      std::error_code ec;
      fs::remove(p, ec);
    }
  }
  void Add(const fs::path& p) { paths_.push_back(p); }
  void Release() { paths_.clear(); }

 private:
  std::vector<fs::path> paths_;
};

}  // namespace

void ValidateFigure(const Figure& figure) {
  const std::string name = FigureName(figure);
  if (figure.series.empty()) throw Error(name + ": has no series to plot");
  for (const Series& s : figure.series) {
    const std::string where = name + ", series '" + s.name + "'";
    if (s.x.empty()) throw Error(where + ": has no points");
    if (s.y.size() != s.x.size()) {
      throw Error(where + ": " + std::to_string(s.x.size()) + " x values but " +
                  std::to_string(s.y.size()) + " y values");
    }
    if (s.lower.empty() != s.upper.empty()) {
      throw Error(where + ": has lower values but no upper values or the "
                          "reverse; give both or neither");
    }
    if (HasInterval(s) &&
        (s.lower.size() != s.x.size() || s.upper.size() != s.x.size())) {
      throw Error(where + ": " + std::to_string(s.x.size()) + " x values but " +
                  std::to_string(s.lower.size()) + " lower and " +
                  std::to_string(s.upper.size()) + " upper values");
    }
    if (figure.log_x) {
      for (double x : s.x) {
        if (!(x > 0.0)) {
          throw Error(where + ": x value " + FormatNumber(x) +
                      " on a log axis; every x must be > 0");
        }
      }
    }
  }
  ValidateRange(figure, figure.x_range, "x");
  ValidateRange(figure, figure.y_range, "y");
}

std::string FigureCsv(const Figure& figure) {
  std::string out = "series,x,y,lo,hi\n";
  for (const Series& s : figure.series) {
    const std::string name = CsvField(s.name);
    for (size_t i = 0; i < s.x.size(); ++i) {
      out += name;
      out += ',';
      out += FormatNumber(s.x[i]);
      out += ',';
      out += FormatNumber(s.y[i]);
      out += ',';
      if (HasInterval(s)) {
        out += FormatNumber(s.lower[i]);
        out += ',';
        out += FormatNumber(s.upper[i]);
      } else {
        out += ',';
      }
      out += '\n';
    }
  }
  return out;
}

namespace {

// The script's opening comment and its file variables (data, PNG and SVG
// paths, each overridable from the command line).
std::string ScriptHeader(const Figure& figure, const std::string& basename) {
  std::string s;
  s += "# " + FigureName(figure) + ", drawn by qpole.\n";
  s += "# Data: " + basename + ".csv (series,x,y,lo,hi). Re-run from this\n";
  s += "# directory with `gnuplot " + basename + ".gp`, or with other paths:\n";
  s += "# `gnuplot -c " + basename + ".gp DATA.csv OUT.png OUT.svg`.\n";
  s += "data_file = (exists(\"ARG1\") && ARG1 ne \"\") ? ARG1 : " +
       GnuplotString(basename + ".csv") + "\n";
  s += "png_file = (exists(\"ARG2\") && ARG2 ne \"\") ? ARG2 : " +
       GnuplotString(basename + ".png") + "\n";
  s += "svg_file = (exists(\"ARG3\") && ARG3 ne \"\") ? ARG3 : " +
       GnuplotString(basename + ".svg") + "\n\n";
  return s;
}

// The title, labels, grid, legend, ranges, ticks and reference lines.
std::string ScriptAxes(const Figure& figure, const FigureOptions& options) {
  std::string s;
  s += "set encoding utf8\n";
  s += "set datafile separator comma\n";
  s += "set title " + GnuplotString(figure.title) + " font '," +
       std::to_string(options.font_size + 2) + "'\n";
  s += "set xlabel " + GnuplotString(figure.x_label) + "\n";
  s += "set ylabel " + GnuplotString(figure.y_label) + "\n";
  s += "set grid xtics ytics back lt 1 lc rgb '#e3e3e3' lw 1\n";
  s += "set border lc rgb '#444444'\n";
  s += "set tics nomirror out\n";
  s += "set style fill transparent solid 0.22 noborder\n";
  s += "set boxwidth 0.7 relative\n";
  switch (figure.legend) {
    case LegendPosition::kTopLeft:
      s += "set key top left";
      break;
    case LegendPosition::kTopRight:
      s += "set key top right";
      break;
    case LegendPosition::kBottomLeft:
      s += "set key bottom left";
      break;
    case LegendPosition::kBottomRight:
      s += "set key bottom right";
      break;
    case LegendPosition::kOutsideRight:
      s += "set key outside right top";
      break;
    case LegendPosition::kHidden:
      s += "unset key";
      break;
  }
  if (figure.legend != LegendPosition::kHidden) {
    s += " Left reverse opaque box lc rgb '#bbbbbb' samplen 3 spacing 1.1";
  }
  s += "\n";
  if (figure.log_x) s += "set logscale x 10\nset format x '%g'\n";
  // x autoscales to the data, not to the next round tick; markers and bars
  // get a margin so that none sits on the border.
  s += "set autoscale xfix\n";
  bool has_markers = false;
  for (const Series& series : figure.series) {
    has_markers = has_markers || series.style != SeriesStyle::kLine ||
                  (HasInterval(series) &&
                   series.interval == IntervalStyle::kErrorBars);
  }
  if (has_markers) s += "set offsets graph 0.04, graph 0.04, 0, 0\n";
  if (figure.x_range) {
    s += "set xrange [" + FormatNumber(figure.x_range->min) + ":" +
         FormatNumber(figure.x_range->max) + "]\n";
  }
  if (figure.y_range) {
    s += "set yrange [" + FormatNumber(figure.y_range->min) + ":" +
         FormatNumber(figure.y_range->max) + "]\n";
  } else if (!figure.reference_lines.empty()) {
    // Autoscale, but never so tight that a reference line falls outside
    // the plot (gnuplot would draw it above the title): the range's ends
    // are constrained to reach at least the lowest and highest line.
    double lo = figure.reference_lines.front().y, hi = lo;
    for (const ReferenceLine& line : figure.reference_lines) {
      lo = std::min(lo, line.y);
      hi = std::max(hi, line.y);
    }
    s += "set yrange [*<" + FormatNumber(lo) + ":" + FormatNumber(hi) + "<*]\n";
  }
  if (!figure.x_ticks.empty()) {
    s += "set xtics (";
    for (size_t i = 0; i < figure.x_ticks.size(); ++i) {
      if (i > 0) s += ", ";
      s += GnuplotString(figure.x_ticks[i].second) + " " +
           FormatNumber(figure.x_ticks[i].first);
    }
    s += ")\n";
  }
  for (const ReferenceLine& line : figure.reference_lines) {
    const std::string y = FormatNumber(line.y);
    s += "set arrow from graph 0, first " + y + " to graph 1, first " + y +
         " nohead back lc rgb '#777777' lw 1.5 dt 2\n";
    if (!line.label.empty()) {
      s += "set label " + GnuplotString(line.label) +
           " at graph 0.99, first " + y +
           " right offset 0,0.7 back tc rgb '#555555'\n";
    }
  }
  return s;
}

// The plot command: bands first, then boxes, error bars and the lines and
// points, each series reading its rows of the CSV.
std::string ScriptPlot(const Figure& figure) {
  // Plot elements: all bands first so that no band covers another series'
  // line, then error bars, then the lines and points themselves. Series i is
  // rows [begin, end] of the CSV after its header.
  std::vector<std::string> bands, bars, mains;
  size_t begin = 0;
  for (size_t i = 0; i < figure.series.size(); ++i) {
    const Series& series = figure.series[i];
    const size_t end = begin + series.x.size() - 1;
    const std::string source = "data_file skip 1 every ::" +
                               std::to_string(begin) + "::" +
                               std::to_string(end);
    begin = end + 1;
    const std::string color =
        std::string("lc rgb '") + kColors[i % kColors.size()] + "'";
    const std::string dash =
        "dt " + std::to_string(kDashTypes[i % kDashTypes.size()]);
    const std::string point =
        "pt " + std::to_string(kPointTypes[i % kPointTypes.size()]);
    const std::string title = "title " + GnuplotString(series.name);
    if (HasInterval(series)) {
      if (series.interval == IntervalStyle::kBand) {
        bands.push_back(source + " using 2:4:5 with filledcurves " + color +
                        " notitle");
      } else {
        // Error bars on bars are dark so they read against the fill.
        const std::string bar_color = series.style == SeriesStyle::kBars
                                          ? std::string("lc rgb '#333333'")
                                          : color;
        bars.push_back(source + " using 2:3:4:5 with yerrorbars " + bar_color +
                       " lw 1.5 pt 7 ps 0.4 notitle");
      }
    }
    switch (series.style) {
      case SeriesStyle::kLine:
        mains.push_back(source + " using 2:3 with lines " + color +
                        " lw 2 " + dash + " " + title);
        break;
      case SeriesStyle::kPoints:
        mains.push_back(source + " using 2:3 with points " + color + " " +
                        point + " ps 1.3 " + title);
        break;
      case SeriesStyle::kLinesPoints:
        mains.push_back(source + " using 2:3 with linespoints " + color +
                        " lw 2 " + dash + " " + point + " ps 1.3 " + title);
        break;
      case SeriesStyle::kBars:
        mains.push_back(source + " using 2:3 with boxes " + color +
                        " fs solid 0.75 border lc rgb '#333333' " + title);
        break;
    }
  }
  // Bars go under error bars, so draw boxes before the error bars.
  std::vector<std::string> elements;
  elements.insert(elements.end(), bands.begin(), bands.end());
  for (const std::string& m : mains) {
    if (m.find(" with boxes ") != std::string::npos) elements.push_back(m);
  }
  elements.insert(elements.end(), bars.begin(), bars.end());
  for (const std::string& m : mains) {
    if (m.find(" with boxes ") == std::string::npos) elements.push_back(m);
  }
  std::string plot = "plot ";
  for (size_t i = 0; i < elements.size(); ++i) {
    if (i > 0) plot += ", \\\n     ";
    plot += elements[i];
  }
  plot += "\n";
  return plot;
}

// Draws `plot` to the PNG (pngcairo where gnuplot has it) and the SVG.
std::string ScriptTerminals(const FigureOptions& options, const std::string& plot) {
  const std::string size =
      std::to_string(options.width) + "," + std::to_string(options.height);
  const std::string font =
      "\"Sans," + std::to_string(options.font_size) + "\"";
  std::string s;
  s += "\nif (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n";
  s += "  set terminal pngcairo size " + size + " font " + font +
       " noenhanced background rgb 'white'\n";
  s += "} else {\n";
  s += "  set terminal png size " + size + " font " + font +
       " noenhanced background rgb 'white'\n";
  s += "}\n";
  s += "set output png_file\n";
  s += plot;
  s += "set terminal svg size " + size + " font " + font +
       " noenhanced background rgb 'white'\n";
  s += "set output svg_file\n";
  s += "replot\n";
  s += "unset output\n";
  return s;
}

}  // namespace

std::string FigureScript(const Figure& figure, const std::string& basename,
                         const FigureOptions& options) {
  return ScriptHeader(figure, basename) + ScriptAxes(figure, options) +
         ScriptTerminals(options, ScriptPlot(figure));
}

void WriteFigure(const Figure& figure, const fs::path& dir,
                 const std::string& basename, const FigureOptions& options) {
  if (!IsPlainBasename(basename)) {
    throw Error("figure file name '" + basename +
                "' must be a plain name of letters, digits, '.', '_' or '-', "
                "not starting with '.'");
  }
  ValidateFigure(figure);
  const std::string csv = FigureCsv(figure);
  const std::string script = FigureScript(figure, basename, options);
  EnsureWritableDirectory(dir);

  const std::string suffix = ".tmp." + std::to_string(::getpid()) + "." +
                             std::to_string(temp_counter++);
  const std::array<const char*, 4> kExtensions = {".csv", ".gp", ".png",
                                                  ".svg"};
  std::array<std::string, 4> temp_names;  // file names inside `dir`
  TempFiles temps;
  for (size_t i = 0; i < kExtensions.size(); ++i) {
    temp_names[i] = "." + basename + kExtensions[i] + suffix;
    temps.Add(dir / temp_names[i]);
  }
  WriteFileAtomic(dir / temp_names[0], csv);
  WriteFileAtomic(dir / temp_names[1], script);

  const ProcessResult run = RunProcess({options.gnuplot, "-c", temp_names[1],
                                        temp_names[0], temp_names[2],
                                        temp_names[3]},
                                       dir);
  const std::string what = "cannot draw " + FigureName(figure) + " into '" +
                           (dir / basename).string() + ".*'";
  if (!run.started) {
    if (run.exec_errno == ENOENT) {
      throw Error(what + ": gnuplot ('" + options.gnuplot +
                  "') is not installed or not on PATH; install it (e.g. "
                  "apt-get install gnuplot-nox)");
    }
    throw Error(what + ": cannot run '" + options.gnuplot +
                "': " + std::strerror(run.exec_errno));
  }
  constexpr size_t kMaxOutput = 4000;
  const std::string output = run.output.size() > kMaxOutput
                                 ? run.output.substr(0, kMaxOutput) + "..."
                                 : run.output;
  if (!WIFEXITED(run.status) || WEXITSTATUS(run.status) != 0) {
    throw Error(what + ": gnuplot failed (" + DescribeStatus(run.status) +
                "): " + output);
  }
  for (size_t i = 2; i < 4; ++i) {
    std::error_code ec;
    const auto size = fs::file_size(dir / temp_names[i], ec);
    if (ec || size == 0) {
      throw Error(what + ": gnuplot wrote no " + (kExtensions[i] + 1) +
                  " output: " + output);
    }
  }
  for (size_t i = 0; i < kExtensions.size(); ++i) {
    std::error_code ec;
    fs::rename(dir / temp_names[i], dir / (basename + kExtensions[i]), ec);
    if (ec) {
      throw Error(what + ": cannot rename '" + temp_names[i] +
                  "': " + ec.message());
    }
  }
  temps.Release();
}

}  // namespace qpole
