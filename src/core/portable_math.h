// Transcendental functions for every result that reaches an output (the
// softmax and log-softmax of distributional heads, Gaussian noise). All code
// outside the CartPole physics calls these, never std::exp or std::log
// directly, so that making them CPU-independent is done in one place.
#ifndef QPOLE_CORE_PORTABLE_MATH_H_
#define QPOLE_CORE_PORTABLE_MATH_H_

#include <cmath>

namespace qpole {

// e^x.
inline double Exp(double x) { return std::exp(x); }
inline float Exp(float x) { return std::exp(x); }
// Natural logarithm. REQUIRES: x > 0 (0 gives -inf).
inline double Log(double x) { return std::log(x); }
inline float Log(float x) { return std::log(x); }

}  // namespace qpole

#endif  // QPOLE_CORE_PORTABLE_MATH_H_
