// Fuzzes the golden-trajectory JSON (qpole verify-env) through
// VerifyGoldenJson.
#include "env/golden.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  fuzz::AcceptsOrRejects([&] {
    VerifyGoldenJson({reinterpret_cast<const char*>(data), size}, "fuzz.json");
  });
  return 0;
}
