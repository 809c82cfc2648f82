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
  static constexpr int kColumns[4] = {12, 6, 4, 3};
  static constexpr int kTallRowVectors = 2;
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
  static void Store(float* p, Reg x) { _mm256_storeu_ps(p, x); }
  static void StoreMasked(Mask m, float* p, Reg x) {
    if (IsFull(m)) {
      _mm256_storeu_ps(p, x);
    } else {
      _mm256_maskstore_ps(p, m, x);
    }
  }
};

// t[0..7] (stride ldt) = transpose of the 8 x 8 block a (stride lda).
void Transpose8x8(const float* a, std::ptrdiff_t lda, float* t, std::ptrdiff_t ldt) {
  __m256 r[8], u[8];
  for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(a + i * lda);
  for (int i = 0; i < 8; i += 2) {
    u[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
    u[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 8; i += 4) {
    r[i] = _mm256_shuffle_ps(u[i], u[i + 2], 0x44);
    r[i + 1] = _mm256_shuffle_ps(u[i], u[i + 2], 0xEE);
    r[i + 2] = _mm256_shuffle_ps(u[i + 1], u[i + 3], 0x44);
    r[i + 3] = _mm256_shuffle_ps(u[i + 1], u[i + 3], 0xEE);
  }
  // r[4q + c] holds, in each 128-bit lane, column c of rows 4q..4q+3.
  for (int c = 0; c < 4; ++c) {
    _mm256_storeu_ps(t + c * ldt, _mm256_permute2f128_ps(r[c], r[4 + c], 0x20));
    _mm256_storeu_ps(t + (c + 4) * ldt, _mm256_permute2f128_ps(r[c], r[4 + c], 0x31));
  }
}

}  // namespace

void GemmAvx2(const GemmArgs& a) {
  gemm_tiles::Gemm<V256>(a);
  // Clean upper register halves before returning to baseline (SSE) code:
  // GCC did not emit vzeroupper in the tiles, and the dirty state made the
  // SSE code that follows (Adam, the losses) about 5x slower (measured).
  _mm256_zeroupper();
}

}  // namespace qpole::internal

namespace qpole::internal {

void TransposeAvx2(const float* a, int rows, int cols, float* t) {
  gemm_tiles::TransposeByBlocks<8>(a, rows, cols, t,
                                    [](const float* b, std::ptrdiff_t lda, float* u,
                                       std::ptrdiff_t ldt) { Transpose8x8(b, lda, u, ldt); });
  _mm256_zeroupper();
}

}  // namespace qpole::internal
