// The register-blocked product of nn/dense_kernel.h, written once over a
// vector type V. Included only by the per-instruction-set sources in this
// folder, each of which defines its V in an anonymous namespace (so every
// instantiation is local to a translation unit compiled for one ISA).
//
// V provides: kLanes, kMaxAccumulators (registers left for the tile's
// accumulators), Reg, Mask, Full(), Tail(rows), Load(p), LoadMasked(mask, p),
// Zero(), Broadcast(x), Fma(a, b, c) = a * b + c with one rounding,
// Relu(x) = maxps(0, x), KeepIfPositive(m, x) = m > 0 ? x : +0,
// Add(a, b), StoreMasked(mask, p, x).
#ifndef QPOLE_NN_KERNELS_GEMM_TILES_H_
#define QPOLE_NN_KERNELS_GEMM_TILES_H_

#include <cstddef>
#include <utility>

#include "nn/dense_kernel.h"

namespace qpole::internal::gemm_tiles {

// One tile of RV row vectors (kLanes rows each; the last one masked by
// `last`) by NC columns, starting at row i0, column j0.
template <class V, int RV, int NC>
void Tile(const GemmArgs& a, int i0, int j0, typename V::Mask last) {
  using Reg = typename V::Reg;
  constexpr int L = V::kLanes;
  typename V::Mask mk[RV];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) mk[v] = v == RV - 1 ? last : V::Full();
  Reg acc[RV][NC];
#pragma GCC unroll 16
  for (int v = 0; v < RV; ++v) {
    const Reg init = a.bias ? V::LoadMasked(mk[v], a.bias + i0 + L * v) : V::Zero();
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
      lv[v] = v == RV - 1 ? V::LoadMasked(last, lp + L * v) : V::Load(lp + L * v);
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
        x = V::KeepIfPositive(
            V::LoadMasked(mk[v], a.mask + i0 + L * v + (j0 + c) * a.ldm), x);
      }
      if (a.accumulate) x = V::Add(V::LoadMasked(mk[v], cp + L * v), x);
      V::StoreMasked(mk[v], cp + L * v, x);
    }
  }
}

template <class V>
using TileFn = void (*)(const GemmArgs&, int, int, typename V::Mask);

constexpr int kMaxRowVectors = 4;
constexpr int kMaxColumns = 12;

template <class V, int RV>
constexpr int ColumnsFor() {
  const int nc = V::kMaxAccumulators / RV;
  return nc < kMaxColumns ? nc : kMaxColumns;
}

template <class V, int RV, int... NC>
constexpr void FillRow(TileFn<V>* row, std::integer_sequence<int, NC...>) {
  ((row[NC] = &Tile<V, RV, NC + 1>), ...);
}

// fn[RV - 1][NC - 1]: RV * NC <= kMaxAccumulators.
template <class V>
struct TileTable {
  TileFn<V> fn[kMaxRowVectors][kMaxColumns] = {};
  constexpr TileTable() {
    FillRow<V, 1>(fn[0], std::make_integer_sequence<int, ColumnsFor<V, 1>()>());
    FillRow<V, 2>(fn[1], std::make_integer_sequence<int, ColumnsFor<V, 2>()>());
    FillRow<V, 3>(fn[2], std::make_integer_sequence<int, ColumnsFor<V, 3>()>());
    FillRow<V, 4>(fn[3], std::make_integer_sequence<int, ColumnsFor<V, 4>()>());
  }
};

// Up to 4 row vectors: the whole column height in one tile (the weights of
// a small layer stay in L1). Taller: 2-vector tiles. The tiling changes
// only which elements are computed together, never an element's operations.
template <class V>
void Gemm(const GemmArgs& a) {
  static constexpr TileTable<V> kTiles;
  constexpr int L = V::kLanes;
  const int nvec = (a.m + L - 1) / L;
  const int rv_max = nvec <= kMaxRowVectors ? nvec : 2;
  int nc_max = V::kMaxAccumulators / rv_max;
  if (nc_max > kMaxColumns) nc_max = kMaxColumns;
  for (int i0 = 0; i0 < a.m; i0 += L * rv_max) {
    const int rows = a.m - i0 < L * rv_max ? a.m - i0 : L * rv_max;
    const int rv = (rows + L - 1) / L;
    const typename V::Mask last = V::Tail(rows - L * (rv - 1));
    for (int j0 = 0; j0 < a.n; j0 += nc_max) {
      const int nc = a.n - j0 < nc_max ? a.n - j0 : nc_max;
      kTiles.fn[rv - 1][nc - 1](a, i0, j0, last);
    }
  }
}

}  // namespace qpole::internal::gemm_tiles

#endif  // QPOLE_NN_KERNELS_GEMM_TILES_H_
