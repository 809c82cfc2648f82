// Fuzzes run configs: a TOML file, then (after a line "--") one --set
// override per line, through BoundRunConfig::Load. A config that loads must
// resolve to TOML that loads again to the same resolved TOML.
#include <string>

#include "run/run_config.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  // Not a structured binding: clang 14 cannot capture one in a lambda.
  const auto parts = fuzz::SplitAtSeparator({reinterpret_cast<const char*>(data), size});
  const std::vector<std::string>& overrides = parts.second;
  const auto file = fuzz::WriteScratch("config.toml", parts.first);
  std::string resolved;
  const bool loaded = fuzz::AcceptsOrRejects([&] {
    BoundRunConfig bound;
    bound.Load(file, overrides);
    resolved = bound.ResolvedToml();
  });
  if (!loaded) return 0;
  const auto again = fuzz::WriteScratch("resolved.toml", resolved);
  std::string twice;
  const bool reloaded = fuzz::AcceptsOrRejects([&] {
    BoundRunConfig bound;
    bound.Load(again, {});
    twice = bound.ResolvedToml();
  });
  fuzz::Require(reloaded, "the resolved config of a loaded config loads");
  fuzz::Require(twice == resolved, "resolving a resolved config changes nothing");
  return 0;
}
