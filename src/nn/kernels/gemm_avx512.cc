// nn/dense_kernel.h on AVX-512F (16 float lanes, mask registers). This file
// alone is compiled with -mavx512f -mfma; nn/kernel.cc calls it only on CPUs
// that report AVX-512F.
#include <immintrin.h>

#include "nn/dense_kernel.h"
#include "nn/kernels/gemm_tiles.h"

// GCC 12 warns about the undefined pass-through operand inside the
// intrinsics' headers (_mm512_max_ps and others; a false positive), at the
// point of instantiation, so for the whole file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace qpole::internal {
namespace {

struct V512 {
  static constexpr int kLanes = 16;
  // 32 zmm registers: RV * NC accumulators plus RV operands and a broadcast.
  // (At most 24 accumulators and 12 columns.)
  static constexpr int kColumns[4] = {12, 12, 8, 6};
  static constexpr int kTallRowVectors = 2;
  using Reg = __m512;
  using Mask = __mmask16;
  static Mask Full() { return Mask(0xFFFF); }
  static Mask Tail(int rows) {
    return rows >= 16 ? Mask(0xFFFF) : Mask((1u << rows) - 1u);
  }
  static Reg Load(const float* p) { return _mm512_loadu_ps(p); }
  static Reg LoadMasked(Mask m, const float* p) { return _mm512_maskz_loadu_ps(m, p); }
  static Reg Zero() { return _mm512_setzero_ps(); }
  static Reg Broadcast(float x) { return _mm512_set1_ps(x); }
#ifdef QPOLE_NN_UNFUSED  // measurement only (CMake QPOLE_NN_UNFUSED)
  static Reg Fma(Reg a, Reg b, Reg c) { return _mm512_add_ps(_mm512_mul_ps(a, b), c); }
#else
  static Reg Fma(Reg a, Reg b, Reg c) { return _mm512_fmadd_ps(a, b, c); }
#endif
  static Reg Relu(Reg x) { return _mm512_max_ps(_mm512_setzero_ps(), x); }
  static Reg KeepIfPositive(Reg m, Reg x) {
    return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(m, _mm512_setzero_ps(), _CMP_GT_OQ), x);
  }
  static Reg Add(Reg a, Reg b) { return _mm512_add_ps(a, b); }
  static void Store(float* p, Reg x) { _mm512_storeu_ps(p, x); }
  static void StoreMasked(Mask m, float* p, Reg x) { _mm512_mask_storeu_ps(p, m, x); }
};

// t[0..15] (stride ldt) = transpose of the 16 x 16 block a (stride lda).
void Transpose16x16(const float* a, std::ptrdiff_t lda, float* t, std::ptrdiff_t ldt) {
  __m512 r[16], u[16];
  for (int i = 0; i < 16; ++i) r[i] = _mm512_loadu_ps(a + i * lda);
  for (int i = 0; i < 16; i += 2) {
    u[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);
    u[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 16; i += 4) {
    const __m512d a0 = _mm512_castps_pd(u[i]), a1 = _mm512_castps_pd(u[i + 1]);
    const __m512d a2 = _mm512_castps_pd(u[i + 2]), a3 = _mm512_castps_pd(u[i + 3]);
    r[i] = _mm512_castpd_ps(_mm512_unpacklo_pd(a0, a2));
    r[i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(a0, a2));
    r[i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(a1, a3));
    r[i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(a1, a3));
  }
  // r[4q + c] holds, in each 128-bit lane, column c of rows 4q..4q+3;
  // gather the lanes across the four groups.
  for (int c = 0; c < 4; ++c) {
    const __m512 x0 = _mm512_shuffle_f32x4(r[c], r[4 + c], 0x88);
    const __m512 x1 = _mm512_shuffle_f32x4(r[c], r[4 + c], 0xdd);
    const __m512 x2 = _mm512_shuffle_f32x4(r[8 + c], r[12 + c], 0x88);
    const __m512 x3 = _mm512_shuffle_f32x4(r[8 + c], r[12 + c], 0xdd);
    u[c] = _mm512_shuffle_f32x4(x0, x2, 0x88);
    u[c + 8] = _mm512_shuffle_f32x4(x0, x2, 0xdd);
    u[c + 4] = _mm512_shuffle_f32x4(x1, x3, 0x88);
    u[c + 12] = _mm512_shuffle_f32x4(x1, x3, 0xdd);
  }
  for (int i = 0; i < 16; ++i) _mm512_storeu_ps(t + i * ldt, u[i]);
}

}  // namespace

void GemmAvx512(const GemmArgs& a) {
  gemm_tiles::Gemm<V512>(a);
  _mm256_zeroupper();  // as in gemm_avx2.cc: baseline SSE code follows
}

void TransposeAvx512(const float* a, int rows, int cols, float* t) {
  gemm_tiles::TransposeByBlocks<16>(a, rows, cols, t,
                                    [](const float* b, std::ptrdiff_t lda, float* u,
                                       std::ptrdiff_t ldt) { Transpose16x16(b, lda, u, ldt); });
  _mm256_zeroupper();
}

}  // namespace qpole::internal
