// Reading numeric columns of the CSV files qpole writes (episodes.csv,
// eval.csv, targets.csv, curves/*.csv): one header row, comma-separated
// cells, no quoting.
#ifndef QPOLE_CORE_CSV_H_
#define QPOLE_CORE_CSV_H_

#include <string>
#include <string_view>
#include <vector>

namespace qpole {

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

}  // namespace qpole

#endif  // QPOLE_CORE_CSV_H_
