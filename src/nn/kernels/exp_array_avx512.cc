// nn/exp_array.h's ExpArray for the avx512 kernel (see exp_array_body.h).
#include "nn/exp_array.h"
#include "nn/kernels/exp_array_body.h"

namespace qpole::internal {

void ExpArrayAvx512(const float* x, std::ptrdiff_t n, float* out) { ExpArrayBody(x, n, out); }

}  // namespace qpole::internal
