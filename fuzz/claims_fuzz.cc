// Fuzzes claims files (configs/claims.toml) through LoadClaims; every
// rejection names the file and a line.
#include "fuzz_support.h"
#include "verdicts/claims.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  const auto file =
      fuzz::WriteScratch("claims.toml", {reinterpret_cast<const char*>(data), size});
  fuzz::AcceptsOrRejectsNaming(file.string() + ":", [&] { LoadClaims(file); });
  return 0;
}
