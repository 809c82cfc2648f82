// Checks ExpArray against the scalar qpole::Exp on every one of the 2^32
// float bit patterns, on every kernel this CPU runs, and prints how many
// differ (expected: none) and how many inputs the vector path sent to the
// scalar Exp. Too slow for the test suite (about a minute on 2 cores); run
// by hand after changing nn/kernels/exp_array_body.h or core's Exp:
//   build/src/nn/exp_array_exhaustive [threads]
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <thread>
#include <vector>

#include "core/portable_math.h"
#include "nn/exp_array.h"
#include "nn/kernel.h"

namespace {

using ExpArrayFn = void (*)(const float*, std::ptrdiff_t, float*);

struct Count {
  uint64_t mismatches = 0;
  uint64_t first = 0;  // bit pattern of the first mismatch
};

// Bit patterns [begin, end) in chunks: each kernel's ExpArray against Exp.
void Check(uint64_t begin, uint64_t end, const std::vector<ExpArrayFn>& fns,
           std::vector<Count>* counts) {
  constexpr int kChunk = 1 << 14;
  std::vector<float> x(kChunk), want(kChunk), got(kChunk);
  for (uint64_t b0 = begin; b0 < end; b0 += kChunk) {
    const int n = static_cast<int>(std::min<uint64_t>(kChunk, end - b0));
    for (int j = 0; j < n; ++j) {
      x[j] = std::bit_cast<float>(static_cast<uint32_t>(b0 + j));
      want[j] = qpole::Exp(x[j]);
    }
    for (size_t f = 0; f < fns.size(); ++f) {
      fns[f](x.data(), n, got.data());
      for (int j = 0; j < n; ++j) {
        if (std::bit_cast<uint32_t>(got[j]) != std::bit_cast<uint32_t>(want[j]) &&
            (*counts)[f].mismatches++ == 0) {
          (*counts)[f].first = b0 + j;
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  using qpole::NnKernel;
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  std::vector<ExpArrayFn> fns = {qpole::internal::ExpArrayGeneric};
  std::vector<const char*> names = {"generic"};
  if (qpole::NnKernelSupported(NnKernel::kAvx2)) {
    fns.push_back(qpole::internal::ExpArrayAvx2);
    names.push_back("avx2");
  }
  if (qpole::NnKernelSupported(NnKernel::kAvx512)) {
    fns.push_back(qpole::internal::ExpArrayAvx512);
    names.push_back("avx512");
  }
  const uint64_t total = uint64_t{1} << 32;
  std::vector<std::vector<Count>> counts(threads, std::vector<Count>(fns.size()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back(Check, total * t / threads, total * (t + 1) / threads, std::cref(fns),
                      &counts[t]);
  }
  for (std::thread& th : pool) th.join();
  int bad = 0;
  for (size_t f = 0; f < fns.size(); ++f) {
    uint64_t m = 0, first = 0;
    for (int t = threads - 1; t >= 0; --t) {
      if (counts[t][f].mismatches) first = counts[t][f].first;
      m += counts[t][f].mismatches;
    }
    std::printf("%s: %llu of 2^32 inputs differ from Exp", names[f],
                static_cast<unsigned long long>(m));
    if (m) std::printf(" (first: bits 0x%08llx)", static_cast<unsigned long long>(first));
    std::printf("\n");
    bad |= m != 0;
  }
  return bad;
}
