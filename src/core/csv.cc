#include "core/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"

namespace qpole {

std::string CsvNumber(double value) { return std::isnan(value) ? "" : FormatNumber(value); }

namespace {

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t s = 0;
  while (true) {
    const size_t e = line.find(',', s);
    if (e == std::string_view::npos) {
      cells.push_back(line.substr(s));
      return cells;
    }
    cells.push_back(line.substr(s, e - s));
    s = e + 1;
  }
}

std::string Trimmed(std::string_view cell) {
  const size_t first = cell.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const size_t last = cell.find_last_not_of(" \t");
  return std::string(cell.substr(first, last - first + 1));
}

}  // namespace

std::vector<std::vector<double>> ReadCsvColumns(std::string_view text,
                                                const std::vector<std::string>& names,
                                                const std::string& what, CsvCells cells) {
  size_t pos = text.find('\n');
  if (pos == std::string_view::npos) throw Error(what + ": no header row");
  const std::vector<std::string_view> header = SplitCells(text.substr(0, pos));
  std::vector<size_t> cols;
  for (const std::string& n : names) {
    auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) throw Error(what + ": no '" + n + "' column");
    cols.push_back(static_cast<size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> out(names.size());
  size_t row = 0;
  ++pos;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty()) continue;
    ++row;
    const std::vector<std::string_view> row_cells = SplitCells(line);
    for (size_t i = 0; i < cols.size(); ++i) {
      double v = std::numeric_limits<double>::quiet_NaN();
      bool ok = false;
      if (cols[i] < row_cells.size()) {
        const std::string_view c = row_cells[cols[i]];
        double parsed;
        auto r = std::from_chars(c.data(), c.data() + c.size(), parsed);
        ok = r.ec == std::errc() && r.ptr == c.data() + c.size();
        if (ok) v = parsed;
      }
      if (!ok && cells == CsvCells::kStrict) {
        throw Error(what + ": row " + std::to_string(row) + ", column '" + names[i] +
                    "': not a number");
      }
      out[i].push_back(v);
    }
  }
  return out;
}

CsvTable ReadCsvTable(std::string_view text, const std::string& what) {
  CsvTable table;
  bool have_header = false;
  size_t pos = 0, line_number = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    std::vector<std::string> cells;
    for (std::string_view c : SplitCells(line)) cells.push_back(Trimmed(c));
    if (!have_header) {
      table.header = std::move(cells);
      have_header = true;
    } else {
      table.rows.push_back({line_number, std::move(cells)});
    }
  }
  if (!have_header) throw Error(what + ": no header row (the file is empty)");
  return table;
}

}  // namespace qpole
