// Scoped flush-to-zero for the nn kernels.
//
// Subnormal floats (below ~1.2e-38) cost ~100x a normal operation on x86.
// They arise in training for real: a parameter whose gradient is exactly
// zero (a dead ReLU unit) has Adam moments that decay into the subnormal
// range and, through rounding, never reach zero, and tiny gradients square
// into it. TensorFlow runs its kernels with flush-to-zero and
// denormals-are-zero set for the same reason; the nn kernels do likewise,
// for the duration of one call only, so the CartPole physics and every other
// caller keep IEEE semantics. Results stay deterministic: a given binary
// flushes the same values every time.
#ifndef QPOLE_NN_FLUSH_DENORMALS_H_
#define QPOLE_NN_FLUSH_DENORMALS_H_

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define QPOLE_NN_HAVE_MXCSR 1
#elif defined(__aarch64__)
#define QPOLE_NN_HAVE_FPCR 1
#endif

namespace qpole::internal {

// Sets FTZ and DAZ in this thread's MXCSR on construction and restores the
// previous control bits on destruction (exception status flags raised in
// between are kept, as IEEE sticky flags should be). On aarch64 the same
// with FPCR.FZ (which flushes subnormal inputs and results alike; it judges
// tininess before rounding where x86 judges after, so a result that rounds
// up to the smallest normal is kept on x86 and flushed on aarch64). A no-op
// on other architectures.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals() {
#ifdef QPOLE_NN_HAVE_MXCSR
    saved_ = _mm_getcsr();
    _mm_setcsr(saved_ | kFtz | kDaz);
#elif defined(QPOLE_NN_HAVE_FPCR)
    saved_ = __builtin_aarch64_get_fpcr64();
    __builtin_aarch64_set_fpcr64(saved_ | kFz);
#endif
  }
  ~ScopedFlushDenormals() {
#ifdef QPOLE_NN_HAVE_MXCSR
    _mm_setcsr((saved_ & ~kStatusFlags) | (_mm_getcsr() & kStatusFlags));
#elif defined(QPOLE_NN_HAVE_FPCR)
    __builtin_aarch64_set_fpcr64(saved_);  // status flags live in FPSR
#endif
  }
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
#ifdef QPOLE_NN_HAVE_MXCSR
  static constexpr unsigned kFtz = 0x8000;  // flush-to-zero
  static constexpr unsigned kDaz = 0x0040;  // denormals-are-zero
  static constexpr unsigned kStatusFlags = 0x003f;  // IE DE ZE OE UE PE
  unsigned saved_ = 0;
#elif defined(QPOLE_NN_HAVE_FPCR)
  static constexpr unsigned long long kFz = 1ull << 24;  // flush-to-zero
  unsigned long long saved_ = 0;
#endif
};

}  // namespace qpole::internal

#endif  // QPOLE_NN_FLUSH_DENORMALS_H_
