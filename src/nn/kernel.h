// Which implementation of the float network kernel (nn/dense_kernel.h) this
// process runs. All of them compute every output with the same IEEE-754
// operations, so the choice changes speed, never a bit of any result; it
// exists to pick the fastest one the CPU supports and to let tests and users
// check that claim.
//
// Selection, made once per process at the first call of ActiveNnKernel():
// the environment variable QPOLE_KERNEL (avx512, avx2 or generic) when set
// and non-empty, else the fastest kernel the CPU supports.
#ifndef QPOLE_NN_KERNEL_H_
#define QPOLE_NN_KERNEL_H_

#include <string_view>

namespace qpole {

enum class NnKernel {
  kGeneric,  // any CPU: one element at a time, std::fma
  kAvx2,     // x86-64 with AVX2 and FMA (x86-64-v3: Haswell, Zen and later)
  kAvx512,   // x86-64 with AVX-512F (Skylake-SP, Ice Lake, Zen 4 and later)
};

// "generic", "avx2" or "avx512".
std::string_view NnKernelName(NnKernel kernel);

// Whether this CPU (and OS) can run `kernel`.
bool NnKernelSupported(NnKernel kernel);

// The fastest kernel this CPU supports.
NnKernel BestNnKernel();

// The kernel in use: chosen at the first call as described at the top and
// fixed thereafter (unless SetNnKernel). Throws Error, at that call and
// every later one, when QPOLE_KERNEL names no kernel (the message lists the
// allowed values) or one this CPU cannot run (it lists those it can).
// Callers that print or validate at start call this before writing output.
NnKernel ActiveNnKernel();

// Replaces the kernel in use for the whole process (tests and benchmarks
// that compare kernels). REQUIRES: NnKernelSupported(kernel); no network is
// computing in another thread.
void SetNnKernel(NnKernel kernel);

}  // namespace qpole

#endif  // QPOLE_NN_KERNEL_H_
