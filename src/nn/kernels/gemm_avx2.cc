// nn/dense_kernel.h on AVX2 + FMA (8 float lanes; masks are integer vectors
// for vmaskmovps). This file alone is compiled with -mavx2 -mfma;
// nn/kernel.cc calls it only on CPUs that report both.
#include <immintrin.h>

#include "nn/dense_kernel.h"
#include "nn/kernels/gemm_tiles.h"

namespace qpole::internal {
namespace {

struct V256 {
  static constexpr int kLanes = 8;
  // 16 ymm registers: RV * NC accumulators plus RV operands and a broadcast.
  static constexpr int kMaxAccumulators = 12;
  using Reg = __m256;
  using Mask = __m256i;
  static Mask Full() { return _mm256_set1_epi32(-1); }
  static Mask Tail(int rows) {
    // Lane q is on when q < rows.
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(rows),
                              _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
  static Reg Load(const float* p) { return _mm256_loadu_ps(p); }
  // vmaskmovps is slow on some CPUs (a store takes tens of cycles on AMD
  // Zen), so full vectors take the plain instructions; same values.
  static bool IsFull(Mask m) { return _mm256_movemask_ps(_mm256_castsi256_ps(m)) == 0xFF; }
  static Reg LoadMasked(Mask m, const float* p) {
    return IsFull(m) ? _mm256_loadu_ps(p) : _mm256_maskload_ps(p, m);
  }
  static Reg Zero() { return _mm256_setzero_ps(); }
  static Reg Broadcast(float x) { return _mm256_set1_ps(x); }
#ifdef QPOLE_NN_UNFUSED  // measurement only (CMake QPOLE_NN_UNFUSED)
  static Reg Fma(Reg a, Reg b, Reg c) { return _mm256_add_ps(_mm256_mul_ps(a, b), c); }
#else
  static Reg Fma(Reg a, Reg b, Reg c) { return _mm256_fmadd_ps(a, b, c); }
#endif
  static Reg Relu(Reg x) { return _mm256_max_ps(_mm256_setzero_ps(), x); }
  static Reg KeepIfPositive(Reg m, Reg x) {
    return _mm256_and_ps(_mm256_cmp_ps(m, _mm256_setzero_ps(), _CMP_GT_OQ), x);
  }
  static Reg Add(Reg a, Reg b) { return _mm256_add_ps(a, b); }
  static void StoreMasked(Mask m, float* p, Reg x) {
    if (IsFull(m)) {
      _mm256_storeu_ps(p, x);
    } else {
      _mm256_maskstore_ps(p, m, x);
    }
  }
};

}  // namespace

void GemmAvx2(const GemmArgs& a) {
  gemm_tiles::Gemm<V256>(a);
  // Clean upper register halves before returning to baseline (SSE) code:
  // GCC did not emit vzeroupper in the tiles, and the dirty state made the
  // SSE code that follows (Adam, the losses) about 5x slower (measured).
  _mm256_zeroupper();
}

}  // namespace qpole::internal
