// Fuzzes the readers of files a run or a sweep wrote: CSV columns
// (core/csv.h, both cell modes), the rows --resume reads back from
// episodes.csv and eval.csv (run/run.h), and a run's summary.json
// (ReadMetric, every standard metric).
#include <cmath>

#include "core/csv.h"
#include "studies/aggregate.h"
#include "run/run.h"
#include "studies/study.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (CsvCells cells : {CsvCells::kNanIfMissing, CsvCells::kStrict}) {
    fuzz::AcceptsOrRejects([&] {
      const auto cols = ReadCsvColumns(text, {"return", "total_steps"}, "fuzz.csv", cells);
      fuzz::Require(cols.size() == 2 && cols[0].size() == cols[1].size(),
                    "one value per row in every column");
      if (cells == CsvCells::kStrict) {
        for (double v : cols[0]) fuzz::Require(!std::isnan(v) || text.find("nan") != std::string::npos,
                                                "strict cells are numbers");
      }
    });
  }
  fuzz::AcceptsOrRejects([&] {
    const auto rows = ParseEpisodeRows(text, 1000, "fuzz/episodes.csv");
    fuzz::Require(rows.size() <= 1000, "at most the rows asked for");
  });
  fuzz::AcceptsOrRejects([&] {
    for (const GreedyEvalPoint& p : ParseEvalCsv(text, "fuzz/eval.csv")) {
      fuzz::Require(std::isfinite(p.episodes) && std::isfinite(p.mean) && std::isfinite(p.std),
                    "eval points are finite");
    }
  });
  for (const std::string& metric : StandardMetrics()) {
    fuzz::AcceptsOrRejects([&] { ReadMetric(text, metric); });
  }
  fuzz::AcceptsOrRejects([&] { ReadMetric(text, "eval.std"); });
  return 0;
}
