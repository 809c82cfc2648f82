#include "nn/exp_array.h"

#include "nn/kernel.h"

namespace qpole {

void ExpArray(const float* x, std::ptrdiff_t n, float* out) {
  switch (ActiveNnKernel()) {
#ifdef QPOLE_NN_X86_KERNELS
    case NnKernel::kAvx512: internal::ExpArrayAvx512(x, n, out); return;
    case NnKernel::kAvx2: internal::ExpArrayAvx2(x, n, out); return;
#endif
    default: internal::ExpArrayGeneric(x, n, out); return;
  }
}

}  // namespace qpole
