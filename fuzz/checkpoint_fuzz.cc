// Fuzzes checkpoint loading. The input is a whole checkpoint.bin; its last
// four bytes (the CRC-32C of everything before them) are recomputed first,
// so that mutations reach the payload decoders instead of stopping at the
// checksum. The first byte of the input picks the loader: tabular policy,
// DQN policy (kept or final network), or resuming a tabular or DQN trainer
// with a default config.
#include <cstring>

#include "agents/dqn.h"
#include "core/io.h"
#include "fuzz_support.h"
#include "tabular/q_learning.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace qpole;
  if (size < 2) return 0;
  const uint8_t which = data[0] % 5;
  std::string file(reinterpret_cast<const char*>(data + 1), size - 1);
  if (file.size() >= 4) {
    const uint32_t crc = Crc32c(std::string_view(file).substr(0, file.size() - 4));
    std::memcpy(file.data() + file.size() - 4, &crc, 4);  // the writer's byte order
  }
  const auto path = fuzz::WriteScratch("checkpoint.bin", file);
  fuzz::AcceptsOrRejects([&] {
    switch (which) {
      case 0: LoadTabularPolicy(path); break;
      case 1: LoadDqnPolicy(path, PolicyChoice::kKept); break;
      case 2: LoadDqnPolicy(path, PolicyChoice::kFinal); break;
      case 3: TabularTrainer::Resume(TabularConfig{}, CartPoleConfig{}, 0, path); break;
      default: DqnTrainer::Resume(DqnConfig{}, CartPoleConfig{}, 0, path); break;
    }
  });
  return 0;
}
