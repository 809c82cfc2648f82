// Fuzzes study files through Study::Load. The study sits beside a small valid
// base config, base.toml, that seed inputs name with base = "base.toml".
#include "studies/study.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  static const auto base = fuzz::WriteScratch(
      "base.toml", "[run]\nalgo = \"tabular\"\n[tabular]\nepisodes = 10\n[output]\nfigures = false\n");
  (void)base;
  const auto file =
      fuzz::WriteScratch("study.toml", {reinterpret_cast<const char*>(data), size});
  fuzz::AcceptsOrRejectsNaming(file.string(), [&] { Study::Load(file); });
  fuzz::AcceptsOrRejectsNaming(file.string(),
                               [&] { Study::Load(file, StudyOptions{.quick = true, .seeds = 3}); });
  return 0;
}
