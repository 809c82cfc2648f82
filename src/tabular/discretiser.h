// Equal-width binning of CartPole observations for tabular Q-learning
// (report section IV.A: bins [20, 50, 20, 50], velocities bounded to +-10).
#ifndef QPOLE_TABULAR_DISCRETISER_H_
#define QPOLE_TABULAR_DISCRETISER_H_

#include <cstdint>
#include <vector>

#include "env/cartpole.h"

namespace qpole {

class Discretiser {
 public:
  // bins[d] >= 1 equal-width bins over [lows[d], highs[d]] for each of the 4
  // dimensions. REQUIRES: 4 entries each, lows[d] < highs[d], all finite
  // (validated by the config; checked here).
  Discretiser(const std::vector<int64_t>& bins, const std::vector<double>& lows,
              const std::vector<double>& highs);

  // Bin of value v in dimension d: bin k holds edge[k] <= v < edge[k+1] with
  // edge[k] = low + k * (high - low) / bins (numpy.digitize on the inner
  // edges). Values below low go to bin 0, at or above high to the last bin;
  // +-inf likewise. REQUIRES: v is not NaN (checked by Index()).
  int64_t Bin(int d, double v) const;
  // Row-major index of the observation's cell: ((b0 * n1 + b1) * n2 + b2) *
  // n3 + b3. Throws qpole::Error if any component is NaN.
  int64_t Index(const Observation& obs) const;
  int64_t num_cells() const { return num_cells_; }
  // Inner edges of dimension d (bins[d] - 1 values).
  const std::vector<double>& edges(int d) const { return edges_[d]; }

 private:
  std::vector<int64_t> bins_;
  std::vector<double> lows_, scale_;
  std::vector<std::vector<double>> edges_;
  int64_t num_cells_ = 1;
};

}  // namespace qpole

#endif  // QPOLE_TABULAR_DISCRETISER_H_
