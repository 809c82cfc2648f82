// Categorical (distributional) value functions, C51 (Bellemare, Dabney &
// Munos 2017): a return distribution on a fixed support of num_atoms atoms
// z_j = v_min + j * (v_max - v_min) / (num_atoms - 1), j = 0..num_atoms-1.
//
// Every function here is pure and sums in one fixed, sequential order (atom 0
// first), so that its results do not depend on vector width; exp and log are
// qpole::Exp / qpole::Log (core/portable_math.h), the float exponentials
// computed in vector lanes by nn/exp_array.h (the same bits).
#ifndef QPOLE_NN_CATEGORICAL_H_
#define QPOLE_NN_CATEGORICAL_H_

#include <cstddef>

namespace qpole {

struct CategoricalSupport {
  int num_atoms = 51;
  double v_min = 0.0;
  double v_max = 100.0;

  double delta() const { return (v_max - v_min) / (num_atoms - 1); }
  // z_j, computed in double.
  double atom(int j) const { return v_min + j * delta(); }
  bool operator==(const CategoricalSupport&) const = default;
};

// Bellemare et al. 2017, Algorithm 1: projects the distribution of
// reward + discount * Z, Z with probabilities probs[j] on the atoms, onto the
// support and writes it to m[0..num_atoms): each T z_j = clamp(reward +
// discount * z_j, v_min, v_max) at b_j = (T z_j - v_min) / delta gives mass
// probs[j] * (u - b_j) to atom l = floor(b_j) and probs[j] * (b_j - l) to
// u = ceil(b_j), all of probs[j] to l when b_j falls exactly on an atom
// (l == u). A terminal transition passes discount = 0: all mass at reward.
// For n-step returns discount = gamma^n. The mass is kept: sum m = sum probs.
// REQUIRES: support.num_atoms >= 2; v_min < v_max; discount >= 0.
template <typename Scalar>
void ProjectDistribution(const CategoricalSupport& support, Scalar reward,
                         Scalar discount, const Scalar* probs, Scalar* m);

// ProjectDistribution of `count` samples: sample c's reward rewards[c],
// discount discounts[c], probabilities probs[c][0..num_atoms), projected
// into m + c * ldm. The same bits as one call per sample (several samples'
// additions interleaved, each in atom order). REQUIRES: as
// ProjectDistribution, for each sample; ldm >= num_atoms; no m block
// overlaps an input.
template <typename Scalar>
void ProjectDistributions(const CategoricalSupport& support, std::ptrdiff_t count,
                          const Scalar* rewards, const Scalar* discounts,
                          const Scalar* const* probs, Scalar* m, std::ptrdiff_t ldm);

// Numerically stable softmax of x[0..n): exp(x - max) / sum exp(x - max).
template <typename Scalar>
void Softmax(const Scalar* x, int n, Scalar* p);
// Softmax of each of `count` consecutive blocks of n values of x, in place:
// the same bits as Softmax(x + c * n, n, x + c * n) for each block c, with
// the exponentials of all blocks computed in one pass.
template <typename Scalar>
void SoftmaxBlocks(Scalar* x, int n, std::ptrdiff_t count);
// log_softmax: x - max - log(sum exp(x - max)).
template <typename Scalar>
void LogSoftmax(const Scalar* x, int n, Scalar* out);

// Cross-entropy of a target distribution m against softmax(logits):
// returns -sum_j m_j log p_j (in double) and sets
// grad[j] = scale * (p_j - m_j), the gradient of scale * loss with respect
// to the logits (for a target that sums to 1). REQUIRES: n >= 1.
template <typename Scalar>
double CategoricalCrossEntropy(const Scalar* logits, const Scalar* m, int n,
                               Scalar scale, Scalar* grad);
// CategoricalCrossEntropy of each of `count` samples at once, the same bits:
// sample c's logits are x + c * n, its target m + c * n, its scale
// scale[c]; writes its gradient to grad + c * n and its loss to loss[c].
// The exponentials of several samples are computed in one pass and their
// sums interleaved (each in its own order). REQUIRES: n >= 1; grad overlaps
// neither x nor m.
template <typename Scalar>
void CategoricalCrossEntropyBlocks(const Scalar* x, const Scalar* m, int n,
                                   std::ptrdiff_t count, const Scalar* scale, Scalar* grad,
                                   double* loss);

// Expected value sum_j p_j z_j of softmax(logits) on `support`.
template <typename Scalar>
Scalar ExpectedValue(const CategoricalSupport& support, const Scalar* probs);
// q[c] = ExpectedValue(support, probs + c * num_atoms) for c < count, the
// same bits, with several blocks' sums interleaved.
template <typename Scalar>
void ExpectedValues(const CategoricalSupport& support, const Scalar* probs,
                    std::ptrdiff_t count, Scalar* q);

}  // namespace qpole

#endif  // QPOLE_NN_CATEGORICAL_H_
