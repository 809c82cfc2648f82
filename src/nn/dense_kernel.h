// The float kernel of Mlp on AVX-512: one register-blocked matrix product
// with the bias, ReLU, ReLU-mask and accumulate steps fused into it, so that
// a dense layer's forward pass, its weight gradient and the backpropagated
// delta are each one pass over memory. Internal to nn/mlp.cc.
//
// Determinism. Every output element is computed by the same sequence of
// operations, whatever the matrix shapes, the tiling, the position of the
// element in a tile or the alignment of any buffer:
//   acc = bias ? bias[i] : 0
//   for k = 0 .. p-1:  acc = fma(L(i, k), R(k, j), acc)     (one rounding)
// then the epilogue and the store. Row tails use masked loads and stores
// (lanes past the end compute on zeros and are never written), never a
// scalar loop, so no element takes a different path. Explicit FMA
// intrinsics are exact and unaffected by -ffp-contract.
#ifndef QPOLE_NN_DENSE_KERNEL_H_
#define QPOLE_NN_DENSE_KERNEL_H_

#include <cstddef>
#include <utility>

#if defined(__AVX512F__)
#include <immintrin.h>
#define QPOLE_NN_HAVE_AVX512 1
#endif

namespace qpole::internal {

// What happens to acc after the product.
enum class Epilogue {
  kNone,
  kRelu,      // max(acc, 0), NaN propagated (as std::max(acc, 0))
  kReluMask,  // mask(i, j) > 0 ? acc : 0 (ReLU'(z) from a = max(z, 0))
};

// C(i, j) (i < m, j < n) from the recurrence above, with
//   L(i, k) = l[i + k * ldl]        (columns of L contiguous)
//   R(k, j) = r[k * rk + j * rn]    (any strides: read by broadcast)
//   C(i, j) = c[i + j * ldc],  mask(i, j) = mask[i + j * ldm]
// stored as C = acc, or C = C + acc when accumulate. bias may be null (0).
// REQUIRES: m, n >= 1, p >= 0; C overlaps none of the inputs.
struct GemmArgs {
  int m = 0, n = 0, p = 0;
  const float* l = nullptr;
  std::ptrdiff_t ldl = 0;
  const float* r = nullptr;
  std::ptrdiff_t rk = 0, rn = 0;
  float* c = nullptr;
  std::ptrdiff_t ldc = 0;
  const float* bias = nullptr;
  Epilogue epilogue = Epilogue::kNone;
  const float* mask = nullptr;
  std::ptrdiff_t ldm = 0;
  bool accumulate = false;
};

#ifdef QPOLE_NN_HAVE_AVX512

namespace dense_kernel_detail {

// GCC 12 warns about the undefined pass-through operand inside
// _mm512_max_ps (a false positive).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

inline __mmask16 TailMask(int rows) {
  return rows >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << rows) - 1u);
}

// One tile of RV row vectors (16 rows each; the last one masked by `last`)
// by NC columns, starting at row i0, column j0.
template <int RV, int NC>
inline void Tile(const GemmArgs& a, int i0, int j0, __mmask16 last) {
  __mmask16 mk[RV];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) mk[v] = v == RV - 1 ? last : __mmask16(0xFFFF);
  __m512 acc[RV][NC];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) {
    const __m512 init = a.bias ? _mm512_maskz_loadu_ps(mk[v], a.bias + i0 + 16 * v)
                               : _mm512_setzero_ps();
  #pragma GCC unroll 16
    for (int c = 0; c < NC; ++c) acc[v][c] = init;
  }
  const float* lp = a.l + i0;
  const float* rp = a.r + j0 * a.rn;
  const std::ptrdiff_t rn = a.rn;
  for (int k = 0; k < a.p; ++k) {
    __m512 lv[RV];
  #pragma GCC unroll 16
    for (int v = 0; v < RV; ++v) {
      lv[v] = v == RV - 1 ? _mm512_maskz_loadu_ps(last, lp + 16 * v)
                          : _mm512_loadu_ps(lp + 16 * v);
    }
  #pragma GCC unroll 16
    for (int c = 0; c < NC; ++c) {
      const __m512 rv = _mm512_set1_ps(rp[c * rn]);
    #pragma GCC unroll 16
      for (int v = 0; v < RV; ++v) {
        acc[v][c] = _mm512_fmadd_ps(lv[v], rv, acc[v][c]);
      }
    }
    lp += a.ldl;
    rp += a.rk;
  }
  const __m512 zero = _mm512_setzero_ps();
#pragma GCC unroll 16
  for (int c = 0; c < NC; ++c) {
    float* cp = a.c + i0 + (j0 + c) * a.ldc;
  #pragma GCC unroll 16
    for (int v = 0; v < RV; ++v) {
      __m512 x = acc[v][c];
      if (a.epilogue == Epilogue::kRelu) {
        x = _mm512_max_ps(zero, x);  // second operand (x) on NaN
      } else if (a.epilogue == Epilogue::kReluMask) {
        const __m512 m = _mm512_maskz_loadu_ps(
            mk[v], a.mask + i0 + 16 * v + (j0 + c) * a.ldm);
        x = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(m, zero, _CMP_GT_OQ), x);
      }
      if (a.accumulate) {
        x = _mm512_add_ps(_mm512_maskz_loadu_ps(mk[v], cp + 16 * v), x);
      }
      _mm512_mask_storeu_ps(cp + 16 * v, mk[v], x);
    }
  }
}

#pragma GCC diagnostic pop

using TileFn = void (*)(const GemmArgs&, int, int, __mmask16);

template <int RV, int... NC>
constexpr void FillRow(TileFn* row, std::integer_sequence<int, NC...>) {
  ((row[NC] = &Tile<RV, NC + 1>), ...);
}

// kTiles[RV - 1][NC - 1], RV * NC <= 24 accumulators (plus RV + 1 operand
// registers, within the 32 zmm registers).
struct TileTable {
  TileFn fn[4][12] = {};
  constexpr TileTable() {
    FillRow<1>(fn[0], std::make_integer_sequence<int, 12>());
    FillRow<2>(fn[1], std::make_integer_sequence<int, 12>());
    FillRow<3>(fn[2], std::make_integer_sequence<int, 8>());
    FillRow<4>(fn[3], std::make_integer_sequence<int, 6>());
  }
};
inline constexpr TileTable kTiles;

}  // namespace dense_kernel_detail

inline void Gemm(const GemmArgs& a) {
  using namespace dense_kernel_detail;
  const int nvec = (a.m + 15) / 16;
  // Up to 64 rows: the whole column height in one tile (the weights of a
  // small layer stay in L1). Taller: 32-row tiles, 12 columns wide.
  const int rv_max = nvec <= 4 ? nvec : 2;
  const int nc_max = rv_max == 1 ? 12 : 24 / rv_max;
  for (int i0 = 0; i0 < a.m; i0 += 16 * rv_max) {
    const int rows = a.m - i0 < 16 * rv_max ? a.m - i0 : 16 * rv_max;
    const int rv = (rows + 15) / 16;
    const __mmask16 last = TailMask(rows - 16 * (rv - 1));
    for (int j0 = 0; j0 < a.n; j0 += nc_max) {
      const int nc = a.n - j0 < nc_max ? a.n - j0 : nc_max;
      kTiles.fn[rv - 1][nc - 1](a, i0, j0, last);
    }
  }
}

#endif  // QPOLE_NN_HAVE_AVX512

}  // namespace qpole::internal

#endif  // QPOLE_NN_DENSE_KERNEL_H_
