// Reading numeric columns of the CSV files qpole writes (episodes.csv,
// eval.csv, targets.csv, curves/*.csv), and the text cells of a CSV file a
// user gives (`qpole judge`'s values): one header row, comma-separated
// cells, no quoting.
#ifndef QPOLE_CORE_CSV_H_
#define QPOLE_CORE_CSV_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace qpole {

// A number as a CSV cell qpole writes: FormatNumber (core/format.h), and an
// empty cell for NaN (which ReadCsvColumns reads back as NaN).
std::string CsvNumber(double value);

// How a cell that is not a number is read.
enum class CsvCells {
  kNanIfMissing,  // an empty, non-numeric or missing cell reads as NaN
  kStrict,        // any such cell throws Error naming the row and column
};

// The columns `names` of `text` (a header row, then one row per line; empty
// lines are skipped), in the order of `names`, each with one value per row.
// A number is what std::from_chars reads for a double, whole cell. Throws
// Error starting with `what` when there is no header row, a column is
// missing, or (kStrict) a cell of a requested column is not a number.
std::vector<std::vector<double>> ReadCsvColumns(std::string_view text,
                                                const std::vector<std::string>& names,
                                                const std::string& what,
                                                CsvCells cells = CsvCells::kNanIfMissing);

// A CSV text as text cells: the header's names and each non-empty row's
// cells, with the 1-based line of the file each row is on.
struct CsvTable {
  struct Row {
    size_t line = 0;
    std::vector<std::string> cells;
  };
  std::vector<std::string> header;
  std::vector<Row> rows;
};

// Splits `text` into a header row and rows of cells. A line's trailing '\r'
// (a file written on Windows) and the spaces and tabs around each cell are
// dropped; empty lines are skipped. A row may hold fewer or more cells than
// the header (the caller decides). Throws Error starting with `what` when
// there is no header row (the text has no non-empty line).
CsvTable ReadCsvTable(std::string_view text, const std::string& what);

}  // namespace qpole

#endif  // QPOLE_CORE_CSV_H_
