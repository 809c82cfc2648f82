// Transcendental functions for every result that reaches an output (the
// softmax and log-softmax of distributional heads, Gaussian noise). All code
// outside the CartPole physics calls these, never std::exp or std::log
// directly.
//
// The same bits on every CPU. glibc chooses its exp/log code by CPU at run
// time (FMA and non-FMA variants) and neither is correctly rounded, so
// std::exp / std::log may return different bits on different machines.
// These are qpole's own: range reduction and polynomials written with
// + - * / and bit operations only, in binary64, in a fixed order, in
// portable_math.cc (compiled like the rest of qpole with -ffp-contract=off,
// never -ffast-math), so every IEEE-754 machine computes the same bits.
// Accuracy, checked against glibc on 10^7 inputs in portable_math_test.cc:
// never more than 1 ulp from std::exp / std::log in double (glibc's are
// within 0.52 ulp of the exact value); they differ on about 8-10 % of
// inputs. The float overloads round the double result once.
#ifndef QPOLE_CORE_PORTABLE_MATH_H_
#define QPOLE_CORE_PORTABLE_MATH_H_

#include <cstddef>

namespace qpole {

// e^x. +inf for x > 709.78..., +0 for x < -745.13..., NaN for NaN;
// subnormal results are rounded twice (deterministic, not correctly rounded).
double Exp(double x);
inline float Exp(float x) { return static_cast<float>(Exp(static_cast<double>(x))); }

// Natural logarithm: -inf for +-0, NaN for x < 0 or NaN, +inf for +inf.
double Log(double x);
inline float Log(float x) { return static_cast<float>(Log(static_cast<double>(x))); }

// x^y for x > 0, as Exp(y * Log(x)): the same bits on every CPU, unlike
// std::pow (glibc picks its pow by CPU too). Its relative error grows with
// |y * log(x)| (about that many ulp of y * log(x)); fine for exponents of
// priorities and importance weights, not a replacement for a correctly
// rounded pow. REQUIRES: x > 0.
inline double Pow(double x, double y) { return Exp(y * Log(x)); }

// out[k] = Pow(x[k], y) for k < n, the same bits, computed side by side
// without branches for the usual inputs (x[k] positive, normal and finite,
// y log x[k] in Exp's range without special cases); the rest through Pow.
// x and out may be the same array. REQUIRES: x[k] > 0.
void PowArray(const double* x, double y, std::ptrdiff_t n, double* out);

}  // namespace qpole

#endif  // QPOLE_CORE_PORTABLE_MATH_H_
