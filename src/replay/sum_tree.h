// A sum tree (and min tree) over n non-negative priorities, the data
// structure of proportional prioritised replay (Schaul et al. 2016, Sec. 3.3
// and Appendix B.2.1): O(log n) update of one priority, O(1) total and
// minimum, O(log n) search of the slot whose prefix-sum interval contains a
// given mass.
//
// Every internal node is recomputed as left + right (never adjusted by a
// difference), so the tree is a pure function of its leaves: rebuilding it
// from saved leaves reproduces every node bit for bit.
#ifndef QPOLE_REPLAY_SUM_TREE_H_
#define QPOLE_REPLAY_SUM_TREE_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/error.h"

namespace qpole {

class SumTree {
 public:
  // n leaves, all 0. REQUIRES: n >= 1.
  explicit SumTree(size_t n) : n_(n) {
    QPOLE_CHECK_GE(n, 1u);
    while (leaves_ < n) leaves_ *= 2;
    sum_.assign(2 * leaves_, 0.0);
    min_.assign(2 * leaves_, kInf);
  }

  size_t size() const { return n_; }

  // Sets leaf i to p. A leaf set to 0 counts as empty: it is left out of
  // Min() and never found by Find. REQUIRES: i < size(); p >= 0, finite.
  void Set(size_t i, double p) { SetMany(&i, &p, 1); }

  // Set(i[c], p[c]) for c < count, in order (a repeated leaf keeps its last
  // value): the leaves first, then their ancestors level by level, each
  // recomputed once its children are final. The nodes end as count Set
  // calls one after another leave them (each is left + right of its final
  // children), but the recomputations of one level are independent, not a
  // chain through the shared upper nodes. REQUIRES: as Set, for every pair.
  void SetMany(const size_t* i, const double* p, size_t count) {
    path_.resize(count);
    for (size_t c = 0; c < count; ++c) {
      QPOLE_CHECK_LT(i[c], n_);
      QPOLE_CHECK(p[c] >= 0.0 && std::isfinite(p[c]));
      const size_t j = leaves_ + i[c];
      sum_[j] = p[c];
      min_[j] = p[c] > 0.0 ? p[c] : kInf;
      path_[c] = j;
    }
    for (size_t level = 1; level < leaves_; level *= 2) {
      for (size_t c = 0; c < count; ++c) {
        const size_t j = path_[c] /= 2;
        sum_[j] = sum_[2 * j] + sum_[2 * j + 1];
        min_[j] = std::min(min_[2 * j], min_[2 * j + 1]);
      }
    }
  }

  // Leaf i's value. REQUIRES: i < size().
  double Get(size_t i) const {
    QPOLE_CHECK_LT(i, n_);
    return sum_[leaves_ + i];
  }

  // Sum of all leaves.
  double Total() const { return sum_[1]; }
  // Smallest positive leaf; +infinity when every leaf is 0.
  double Min() const { return min_[1]; }

  // The leaf i with prefix(i) <= mass < prefix(i) + leaf(i), where
  // prefix(i) is the sum of leaves before i; rounding can only move the
  // answer to a neighbouring positive leaf, never to a zero one (a mass at
  // or past Total() gives the last positive leaf).
  // REQUIRES: Total() > 0; mass >= 0.
  size_t Find(double mass) const {
    size_t leaf;
    FindMany(&mass, 1, &leaf);
    return leaf;
  }

  // out[c] = Find(mass[c]) for c < count: the descents run side by side,
  // level by level, without branches, so that their memory reads overlap.
  // From the root: go left when mass < the left sum (or the right one is
  // empty), else subtract the left sum and go right. REQUIRES: as Find, for
  // every mass.
  void FindMany(const double* mass, size_t count, size_t* out) const {
    QPOLE_CHECK(sum_[1] > 0.0);
    constexpr size_t kLanes = 16;
    size_t j[kLanes];
    double m[kLanes];
    for (size_t c0 = 0; c0 < count; c0 += kLanes) {
      const size_t g = std::min(kLanes, count - c0);
      for (size_t c = 0; c < g; ++c) {
        QPOLE_CHECK(mass[c0 + c] >= 0.0);
        j[c] = 1;
        m[c] = mass[c0 + c];
      }
      for (size_t level = 1; level < leaves_; level *= 2) {
        for (size_t c = 0; c < g; ++c) {
          const size_t left = 2 * j[c];
          const double l = sum_[left];
          const bool go_left = m[c] < l || sum_[left + 1] <= 0.0;
          m[c] = go_left ? m[c] : m[c] - l;
          j[c] = go_left ? left : left + 1;
        }
      }
      for (size_t c = 0; c < g; ++c) out[c0 + c] = j[c] - leaves_;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  size_t n_;
  size_t leaves_ = 1;  // n rounded up to a power of two
  std::vector<double> sum_;  // 1-based heap layout; leaves at [leaves_, 2 leaves_)
  std::vector<double> min_;  // same layout; empty leaves are +inf
  std::vector<size_t> path_;  // SetMany's current node per pair
};

}  // namespace qpole

#endif  // QPOLE_REPLAY_SUM_TREE_H_
