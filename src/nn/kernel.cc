#include "nn/kernel.h"

#include <atomic>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "nn/dense_kernel.h"

namespace qpole {
namespace {

struct KernelOps {
  NnKernel kernel;
  void (*gemm)(const internal::GemmArgs&);
  void (*transpose)(const float*, int, int, float*);
};

// Indexed by NnKernel. Without the x86 kernels (other architectures) the
// AVX entries are never selected (NnKernelSupported is false).
constexpr KernelOps kOps[] = {
    {NnKernel::kGeneric, internal::GemmGeneric, internal::TransposeGeneric},
#ifdef QPOLE_NN_X86_KERNELS
    {NnKernel::kAvx2, internal::GemmAvx2, internal::TransposeAvx2},
    {NnKernel::kAvx512, internal::GemmAvx512, internal::TransposeAvx512},
#else
    {NnKernel::kAvx2, internal::GemmGeneric, internal::TransposeGeneric},
    {NnKernel::kAvx512, internal::GemmGeneric, internal::TransposeGeneric},
#endif
};

constexpr NnKernel kAll[] = {NnKernel::kAvx512, NnKernel::kAvx2, NnKernel::kGeneric};

const KernelOps* OpsOf(NnKernel k) { return &kOps[static_cast<int>(k)]; }

std::string SupportedList() {
  std::string s;
  for (NnKernel k : kAll) {
    if (!NnKernelSupported(k)) continue;
    if (!s.empty()) s += ", ";
    s += NnKernelName(k);
  }
  return s;
}

// QPOLE_KERNEL, or the best kernel; throws Error for a bad value.
NnKernel FromEnvironment() {
  const char* env = std::getenv("QPOLE_KERNEL");
  if (env == nullptr || *env == '\0') return BestNnKernel();
  const std::string_view value = env;
  for (NnKernel k : kAll) {
    if (value != NnKernelName(k)) continue;
    if (!NnKernelSupported(k)) {
      throw Error("QPOLE_KERNEL = '" + std::string(value) +
                  "': this CPU cannot run that kernel; it can run: " + SupportedList());
    }
    return k;
  }
  throw Error("QPOLE_KERNEL = '" + std::string(value) +
              "': must be one of avx512, avx2, generic (or unset: the fastest this CPU "
              "supports, here " + std::string(NnKernelName(BestNnKernel())) + ")");
}

std::atomic<const KernelOps*> g_active{nullptr};

const KernelOps& Active() {
  const KernelOps* ops = g_active.load(std::memory_order_acquire);
  if (ops != nullptr) return *ops;
  const KernelOps* chosen = OpsOf(FromEnvironment());
  const KernelOps* expected = nullptr;
  g_active.compare_exchange_strong(expected, chosen, std::memory_order_acq_rel);
  return *g_active.load(std::memory_order_acquire);
}

}  // namespace

std::string_view NnKernelName(NnKernel kernel) {
  switch (kernel) {
    case NnKernel::kGeneric: return "generic";
    case NnKernel::kAvx2: return "avx2";
    case NnKernel::kAvx512: return "avx512";
  }
  return "?";
}

bool NnKernelSupported(NnKernel kernel) {
  switch (kernel) {
    case NnKernel::kGeneric: return true;
#ifdef QPOLE_NN_X86_KERNELS
    // libgcc's checks include the OS's XSAVE state (XCR0) for AVX / AVX-512.
    case NnKernel::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case NnKernel::kAvx512: return __builtin_cpu_supports("avx512f");
#else
    default: return false;
#endif
  }
  return false;
}

NnKernel BestNnKernel() {
  for (NnKernel k : kAll) {
    if (NnKernelSupported(k)) return k;
  }
  return NnKernel::kGeneric;
}

NnKernel ActiveNnKernel() { return Active().kernel; }

void SetNnKernel(NnKernel kernel) {
  QPOLE_CHECK(NnKernelSupported(kernel));
  g_active.store(OpsOf(kernel), std::memory_order_release);
}

namespace internal {

void Gemm(const GemmArgs& a) { Active().gemm(a); }

void Transpose(const float* a, int rows, int cols, float* t) {
  Active().transpose(a, rows, cols, t);
}

}  // namespace internal
}  // namespace qpole
