// Fuzzes report configs (configs/report.toml) through LoadReportConfig;
// every rejection names the file and a line.
#include "fuzz_support.h"
#include "report/study_figures.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  const auto file =
      fuzz::WriteScratch("report.toml", {reinterpret_cast<const char*>(data), size});
  fuzz::AcceptsOrRejectsNaming(file.string() + ":", [&] { LoadReportConfig(file); });
  return 0;
}
