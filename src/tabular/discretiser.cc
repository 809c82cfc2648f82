#include "tabular/discretiser.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace qpole {

Discretiser::Discretiser(const std::vector<int64_t>& bins,
                         const std::vector<double>& lows,
                         const std::vector<double>& highs)
    : bins_(bins), lows_(lows) {
  QPOLE_CHECK_EQ(bins.size(), size_t{4});
  QPOLE_CHECK_EQ(lows.size(), size_t{4});
  QPOLE_CHECK_EQ(highs.size(), size_t{4});
  for (int d = 0; d < 4; ++d) {
    QPOLE_CHECK_GE(bins[d], int64_t{1});
    QPOLE_CHECK_LT(lows[d], highs[d]);
    const double width = (highs[d] - lows[d]) / static_cast<double>(bins[d]);
    std::vector<double> e;
    for (int64_t k = 1; k < bins[d]; ++k) e.push_back(lows[d] + k * width);
    edges_.push_back(std::move(e));
    scale_.push_back(static_cast<double>(bins[d]) / (highs[d] - lows[d]));
    num_cells_ *= bins[d];
  }
}

int64_t Discretiser::Bin(int d, double v) const {
  const std::vector<double>& e = edges_[d];
  const int64_t n = bins_[d];
  // A first guess by arithmetic, corrected against the exact edges so that
  // values on an edge always land in the bin the edge opens.
  double guess = (v - lows_[d]) * scale_[d];
  int64_t k;
  if (!(guess > 0)) {
    k = 0;
  } else if (guess >= static_cast<double>(n)) {
    k = n - 1;
  } else {
    k = static_cast<int64_t>(guess);
  }
  while (k > 0 && v < e[k - 1]) --k;
  while (k < n - 1 && v >= e[k]) ++k;
  return k;
}

int64_t Discretiser::Index(const Observation& obs) const {
  int64_t index = 0;
  for (int d = 0; d < 4; ++d) {
    double v = obs[d];
    if (std::isnan(v)) {
      throw Error("observation component " + std::to_string(d) +
                  " is NaN: cannot discretise");
    }
    index = index * bins_[d] + Bin(d, v);
  }
  return index;
}

}  // namespace qpole
