#include "tabular/discretiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace qpole {
namespace {

Discretiser Report() {
  return Discretiser({20, 50, 20, 50}, {-4.8, -10, -0.4, -10}, {4.8, 10, 0.4, 10});
}

TEST(Discretiser, ExactEdgesOpenTheirBin) {
  Discretiser d = Report();
  // Every inner edge of every dimension lands in the bin it opens, and the
  // largest double below it in the bin before.
  for (int dim = 0; dim < 4; ++dim) {
    const auto& edges = d.edges(dim);
    for (size_t k = 0; k < edges.size(); ++k) {
      EXPECT_EQ(d.Bin(dim, edges[k]), static_cast<int64_t>(k + 1)) << dim << " " << k;
      EXPECT_EQ(d.Bin(dim, std::nextafter(edges[k], -INFINITY)),
                static_cast<int64_t>(k)) << dim << " " << k;
    }
  }
  // Velocity bin width 0.4: edge 1 is -10 + 0.4.
  EXPECT_EQ(d.edges(1)[0], -10 + 1 * (20.0 / 50));
}

TEST(Discretiser, OutsideTheBoundsClampsToEdgeBins) {
  Discretiser d = Report();
  EXPECT_EQ(d.Bin(1, -10.0), 0);
  EXPECT_EQ(d.Bin(1, -11.0), 0);
  EXPECT_EQ(d.Bin(1, 10.0), 49);
  EXPECT_EQ(d.Bin(1, 1e300), 49);
  EXPECT_EQ(d.Bin(1, std::numeric_limits<double>::infinity()), 49);
  EXPECT_EQ(d.Bin(1, -std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(d.Bin(0, 0.0), 10);
  EXPECT_EQ(d.Bin(0, -1e-9), 9);
}

TEST(Discretiser, IndexIsRowMajor) {
  Discretiser d = Report();
  EXPECT_EQ(d.num_cells(), 20 * 50 * 20 * 50);
  // Bins (10, 25, 10, 25) for the zero observation.
  EXPECT_EQ(d.Index({0, 0, 0, 0}), ((10 * 50 + 25) * 20 + 10) * 50 + 25);
  EXPECT_EQ(d.Index({-100, -100, -100, -100}), 0);
  EXPECT_EQ(d.Index({100, 100, 100, 100}), d.num_cells() - 1);
}

TEST(Discretiser, NanIsRejected) {
  Discretiser d = Report();
  EXPECT_THROW(d.Index({0, std::nanf(""), 0, 0}), Error);
}

TEST(Discretiser, SingleBinHoldsEverything) {
  Discretiser d({1, 1, 1, 2}, {0, 0, 0, 0}, {1, 1, 1, 1});
  EXPECT_EQ(d.Bin(0, -5), 0);
  EXPECT_EQ(d.Bin(0, 5), 0);
  EXPECT_EQ(d.Bin(3, 0.5), 1);
  EXPECT_EQ(d.Bin(3, 0.49), 0);
}

}  // namespace
}  // namespace qpole
