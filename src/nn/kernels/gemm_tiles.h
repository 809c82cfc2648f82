// The register-blocked product of nn/dense_kernel.h, written once over a
// vector type V. Included only by the per-instruction-set sources in this
// folder, each of which defines its V in an anonymous namespace (so every
// instantiation is local to a translation unit compiled for one ISA).
//
// V provides: kLanes, kColumns[RV - 1] (a tile's columns at RV row vectors),
// kTallRowVectors (the tile height for matrices over 4 vectors tall), Reg, Mask, Full(), Tail(rows), Load(p), LoadMasked(mask, p),
// Zero(), Broadcast(x), Fma(a, b, c) = a * b + c with one rounding,
// Relu(x) = maxps(0, x), KeepIfPositive(m, x) = m > 0 ? x : +0,
// Add(a, b), Store(p, x), StoreMasked(mask, p, x).
#ifndef QPOLE_NN_KERNELS_GEMM_TILES_H_
#define QPOLE_NN_KERNELS_GEMM_TILES_H_

#include <cstddef>
#include <utility>

#include "nn/dense_kernel.h"

namespace qpole::internal::gemm_tiles {

// One tile of RV row vectors (kLanes rows each; the last one masked by
// `last`, unless kFull: then every vector is whole and `last` is unused, so
// the inner loop holds no mask and tests none) by NC columns, starting at
// row i0, column j0.
template <class V, int RV, int NC, bool kFull>
void Tile(const GemmArgs& a, int i0, int j0, typename V::Mask last) {
  using Reg = typename V::Reg;
  constexpr int L = V::kLanes;
  typename V::Mask mk[RV];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) mk[v] = v == RV - 1 && !kFull ? last : V::Full();
  Reg acc[RV][NC];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) {
    const float* bp = a.bias + i0 + L * v;
    const Reg init = a.bias ? (kFull ? V::Load(bp) : V::LoadMasked(mk[v], bp)) : V::Zero();
#pragma GCC unroll 16
    for (int c = 0; c < NC; ++c) acc[v][c] = init;
  }
  const float* lp = a.l + i0;
  const float* rp = a.r + j0 * a.rn;
  const std::ptrdiff_t rn = a.rn;
  for (int k = 0; k < a.p; ++k) {
    Reg lv[RV];
#pragma GCC unroll 16
    for (int v = 0; v < RV; ++v) {
      lv[v] = v == RV - 1 && !kFull ? V::LoadMasked(last, lp + L * v) : V::Load(lp + L * v);
    }
#pragma GCC unroll 16
    for (int c = 0; c < NC; ++c) {
      const Reg rv = V::Broadcast(rp[c * rn]);
#pragma GCC unroll 16
      for (int v = 0; v < RV; ++v) acc[v][c] = V::Fma(lv[v], rv, acc[v][c]);
    }
    lp += a.ldl;
    rp += a.rk;
  }
#pragma GCC unroll 16
  for (int c = 0; c < NC; ++c) {
    float* cp = a.c + i0 + (j0 + c) * a.ldc;
#pragma GCC unroll 16
    for (int v = 0; v < RV; ++v) {
      Reg x = acc[v][c];
      if (a.epilogue == Epilogue::kRelu) {
        x = V::Relu(x);
      } else if (a.epilogue == Epilogue::kReluMask) {
        const float* mp = a.mask + i0 + L * v + (j0 + c) * a.ldm;
        x = V::KeepIfPositive(kFull ? V::Load(mp) : V::LoadMasked(mk[v], mp), x);
      }
      if (a.accumulate) {
        x = V::Add(kFull ? V::Load(cp + L * v) : V::LoadMasked(mk[v], cp + L * v), x);
      }
      if (kFull) {
        V::Store(cp + L * v, x);
      } else {
        V::StoreMasked(mk[v], cp + L * v, x);
      }
    }
  }
}

template <class V>
using TileFn = void (*)(const GemmArgs&, int, int, typename V::Mask);

constexpr int kMaxRowVectors = 4;
constexpr int kMaxColumns = 12;

// Columns of a tile RV vectors tall: V::kColumns[RV - 1] (<= kMaxColumns),
// chosen per instruction set so that the accumulators, the RV operands and
// the broadcast fit the vector registers.
template <class V, int RV>
constexpr int ColumnsFor() {
  static_assert(V::kColumns[RV - 1] >= 1 && V::kColumns[RV - 1] <= kMaxColumns);
  return V::kColumns[RV - 1];
}

template <class V, int RV, bool kFull, int... NC>
constexpr void FillRow(TileFn<V>* row, std::integer_sequence<int, NC...>) {
  ((row[NC] = &Tile<V, RV, NC + 1, kFull>), ...);
}

// fn[kFull][RV - 1][NC - 1]: NC <= ColumnsFor<V, RV>().
template <class V>
struct TileTable {
  TileFn<V> fn[2][kMaxRowVectors][kMaxColumns] = {};
  template <bool kFull>
  constexpr void Fill() {
    FillRow<V, 1, kFull>(fn[kFull][0], std::make_integer_sequence<int, ColumnsFor<V, 1>()>());
    FillRow<V, 2, kFull>(fn[kFull][1], std::make_integer_sequence<int, ColumnsFor<V, 2>()>());
    FillRow<V, 3, kFull>(fn[kFull][2], std::make_integer_sequence<int, ColumnsFor<V, 3>()>());
    FillRow<V, 4, kFull>(fn[kFull][3], std::make_integer_sequence<int, ColumnsFor<V, 4>()>());
  }
  constexpr TileTable() {
    Fill<false>();
    Fill<true>();
  }
};

// Up to 4 row vectors: the whole column height in one tile (the weights of
// a small layer stay in L1). Taller: tiles V::kTallRowVectors vectors tall.
// The tiling changes only which elements are computed together, never an
// element's operations.
template <class V>
void Gemm(const GemmArgs& a) {
  static constexpr TileTable<V> kTiles;
  constexpr int L = V::kLanes;
  const int nvec = (a.m + L - 1) / L;
  const int rv_max = nvec <= kMaxRowVectors ? nvec : V::kTallRowVectors;
  const int nc_max = V::kColumns[rv_max - 1];
  for (int i0 = 0; i0 < a.m; i0 += L * rv_max) {
    const int rows = a.m - i0 < L * rv_max ? a.m - i0 : L * rv_max;
    const int rv = (rows + L - 1) / L;
    const int tail_rows = rows - L * (rv - 1);
    const typename V::Mask last = V::Tail(tail_rows);
    const bool full = tail_rows == L;
    for (int j0 = 0; j0 < a.n; j0 += nc_max) {
      const int nc = a.n - j0 < nc_max ? a.n - j0 : nc_max;
      kTiles.fn[full][rv - 1][nc - 1](a, i0, j0, last);
    }
  }
}

// t (cols x rows, column-major) = the transpose of a (rows x cols,
// column-major): the B x B blocks by block(a_block, lda, t_block, ldt), the
// edges element by element. Each ISA's file passes its own block transpose
// (a lambda, so every file gets its own instantiation).
template <int B, typename Block>
void TransposeByBlocks(const float* a, int rows, int cols, float* t, Block block) {
  const int rows_b = rows - rows % B, cols_b = cols - cols % B;
  for (int j0 = 0; j0 < cols_b; j0 += B) {
    for (int i0 = 0; i0 < rows_b; i0 += B) {
      // Columns j0.. of a are rows of the block; they become columns of t.
      block(a + i0 + static_cast<std::ptrdiff_t>(j0) * rows, rows,
            t + j0 + static_cast<std::ptrdiff_t>(i0) * cols, cols);
    }
  }
  auto scalar = [&](int i_begin, int i_end, int j_begin, int j_end) {
    for (int j = j_begin; j < j_end; ++j) {
      for (int i = i_begin; i < i_end; ++i) {
        t[j + static_cast<std::ptrdiff_t>(i) * cols] = a[i + static_cast<std::ptrdiff_t>(j) * rows];
      }
    }
  };
  scalar(rows_b, rows, 0, cols);
  scalar(0, rows_b, cols_b, cols);
}

}  // namespace qpole::internal::gemm_tiles

#endif  // QPOLE_NN_KERNELS_GEMM_TILES_H_
