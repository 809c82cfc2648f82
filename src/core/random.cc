#include "core/random.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/portable_math.h"
#include "core/portable_math_inl.h"

namespace qpole {
namespace {

// Constants of numpy/random/bit_generator.pyx.
constexpr uint32_t kInitA = 0x43b0d7e5;
constexpr uint32_t kMultA = 0x931e8875;
constexpr uint32_t kInitB = 0x8b51f9dd;
constexpr uint32_t kMultB = 0x58f38ded;
constexpr uint32_t kMixMultL = 0xca01f9dd;
constexpr uint32_t kMixMultR = 0x4973f715;
constexpr int kXShift = 16;
constexpr size_t kPoolSize = 4;

uint32_t HashMix(uint32_t value, uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  value ^= value >> kXShift;
  return value;
}

uint32_t Mix(uint32_t x, uint32_t y) {
  uint32_t result = kMixMultL * x - kMixMultR * y;
  result ^= result >> kXShift;
  return result;
}

// numpy's _coerce_to_uint32_array for one non-negative Python int.
void AppendWords(uint64_t value, std::vector<uint32_t>& out) {
  if (value == 0) {
    out.push_back(0);
    return;
  }
  while (value != 0) {
    out.push_back(static_cast<uint32_t>(value & 0xffffffffu));
    value >>= 32;
  }
}

constexpr unsigned __int128 kPcgMultiplier =
    (static_cast<unsigned __int128>(0x2360ED051FC65DA4ULL) << 64) |
    0x4385DF649FCCF645ULL;

}  // namespace

SeedSequence::SeedSequence(std::span<const uint32_t> entropy,
                           std::span<const uint64_t> spawn_key) {
  // get_assembled_entropy(): run entropy, zero-padded to the pool size when a
  // spawn key follows, then the spawn key's words.
  std::vector<uint32_t> words(entropy.begin(), entropy.end());
  if (words.empty()) words.push_back(0);
  if (!spawn_key.empty() && words.size() < kPoolSize) words.resize(kPoolSize, 0);
  for (uint64_t k : spawn_key) AppendWords(k, words);

  // mix_entropy().
  uint32_t hash_const = kInitA;
  for (size_t i = 0; i < kPoolSize; ++i) {
    pool_[i] = HashMix(i < words.size() ? words[i] : 0, hash_const);
  }
  for (size_t src = 0; src < kPoolSize; ++src) {
    for (size_t dst = 0; dst < kPoolSize; ++dst) {
      if (src != dst) pool_[dst] = Mix(pool_[dst], HashMix(pool_[src], hash_const));
    }
  }
  for (size_t src = kPoolSize; src < words.size(); ++src) {
    for (size_t dst = 0; dst < kPoolSize; ++dst) {
      pool_[dst] = Mix(pool_[dst], HashMix(words[src], hash_const));
    }
  }
}

namespace {
std::vector<uint32_t> WordsOf(uint64_t value) {
  std::vector<uint32_t> w;
  AppendWords(value, w);
  return w;
}
}  // namespace

SeedSequence::SeedSequence(uint64_t entropy, std::span<const uint64_t> spawn_key)
    : SeedSequence(WordsOf(entropy), spawn_key) {}

std::vector<uint32_t> SeedSequence::GenerateState32(size_t n_words) const {
  std::vector<uint32_t> state(n_words);
  uint32_t hash_const = kInitB;
  for (size_t i = 0; i < n_words; ++i) {
    uint32_t v = pool_[i % kPoolSize];
    v ^= hash_const;
    hash_const *= kMultB;
    v *= hash_const;
    v ^= v >> kXShift;
    state[i] = v;
  }
  return state;
}

std::vector<uint64_t> SeedSequence::GenerateState64(size_t n_words) const {
  std::vector<uint32_t> w = GenerateState32(2 * n_words);
  std::vector<uint64_t> out(n_words);
  // state.view(np.uint64) on a little-endian machine.
  for (size_t i = 0; i < n_words; ++i) {
    out[i] = static_cast<uint64_t>(w[2 * i]) |
             (static_cast<uint64_t>(w[2 * i + 1]) << 32);
  }
  return out;
}

Pcg64::Pcg64(const SeedSequence& seed_seq) {
  // numpy's pcg64_set_seed -> pcg_setseq_128_srandom_r.
  std::vector<uint64_t> v = seed_seq.GenerateState64(4);
  unsigned __int128 initstate =
      (static_cast<unsigned __int128>(v[0]) << 64) | v[1];
  unsigned __int128 initseq = (static_cast<unsigned __int128>(v[2]) << 64) | v[3];
  state_ = 0;
  inc_ = (initseq << 1) | 1;
  state_ = state_ * kPcgMultiplier + inc_;
  state_ += initstate;
  state_ = state_ * kPcgMultiplier + inc_;
}

Pcg64::Pcg64(uint64_t seed) : Pcg64(SeedSequence(seed)) {}

uint64_t Pcg64::NextUint64() {
  state_ = state_ * kPcgMultiplier + inc_;
  // XSL-RR output.
  uint64_t hi = static_cast<uint64_t>(state_ >> 64);
  uint64_t lo = static_cast<uint64_t>(state_);
  unsigned rot = static_cast<unsigned>(state_ >> 122);
  uint64_t x = hi ^ lo;
  return (x >> rot) | (x << ((-rot) & 63));
}

double Pcg64::NextDouble() {
  return static_cast<double>(NextUint64() >> 11) * (1.0 / 9007199254740992.0);
}

double Pcg64::Uniform(double low, double high) {
  return low + (high - low) * NextDouble();
}

float Pcg64::NextFloat() {
  uint32_t u;
  if (has_uint32_) {
    has_uint32_ = false;
    u = uinteger_;
  } else {
    uint64_t next = NextUint64();
    has_uint32_ = true;
    uinteger_ = static_cast<uint32_t>(next >> 32);
    u = static_cast<uint32_t>(next & 0xffffffffu);
  }
  return static_cast<float>(u >> 8) * (1.0f / 16777216.0f);
}

uint64_t Pcg64::UniformInt(uint64_t n) {
  QPOLE_CHECK_GE(n, uint64_t{1});
  // Lemire (2019), "Fast random integer generation in an interval".
  unsigned __int128 m = static_cast<unsigned __int128>(NextUint64()) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<unsigned __int128>(NextUint64()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

double Pcg64::Normal() {
  double z;
  FillNormal(std::span<double>(&z, 1));
  return z;
}

namespace {
// f[k] = sqrt(-2 Log(s) / s) for s = f[k], k < n: the polar method's
// factor. s is a sum of squares of multiples of 2^-52 in (0, 1), so normal,
// and Log(s) is LogNormal(s, 0). Every lane computes the same IEEE-754
// operations as the scalar code (elementwise; + - * / sqrt and exact integer
// steps), so every instruction set gives the same bits.
[[gnu::always_inline]] inline void PolarFactorsBody(double* f, size_t n) {
  for (size_t k = 0; k < n; ++k) {
    const double s = f[k];
    f[k] = std::sqrt(-2.0 * internal::LogNormal(s, 0) / s);
  }
}
void PolarFactorsBaseline(double* f, size_t n) { PolarFactorsBody(f, n); }
#if defined(__x86_64__)
// Baseline SSE2 cannot vectorise LogNormal's integer steps; AVX2 and
// AVX-512 can. Chosen once by CPU (no IFUNC: its resolver would run before
// the sanitizers' runtimes start).
[[gnu::target("avx2")]] void PolarFactorsAvx2(double* f, size_t n) {
  PolarFactorsBody(f, n);
  __builtin_ia32_vzeroupper();
}
[[gnu::target("avx512f")]] void PolarFactorsAvx512(double* f, size_t n) {
  PolarFactorsBody(f, n);
  __builtin_ia32_vzeroupper();
}
#endif

void PolarFactors(double* f, size_t n) {
#if defined(__x86_64__)
  static void (*const impl)(double*, size_t) = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return &PolarFactorsAvx512;
    if (__builtin_cpu_supports("avx2")) return &PolarFactorsAvx2;
    return &PolarFactorsBaseline;
  }();
  impl(f, n);
#else
  PolarFactorsBaseline(f, n);
#endif
}
}  // namespace

void Pcg64::FillNormal(std::span<double> out) {
  size_t i = 0;
  const size_t n = out.size();
  if (n > 0 && has_normal_) {
    has_normal_ = false;
    out[i++] = normal_;
  }
  constexpr size_t kChunk = 64;  // pairs per pass
  double u[kChunk], v[kChunk], f[kChunk];
  while (i < n) {
    const size_t pairs = std::min(kChunk, (n - i + 1) / 2);
    // 1. The accepted (u, v) of each pair, with Normal()'s draws and test.
    for (size_t k = 0; k < pairs; ++k) {
      double s;
      do {
        u[k] = 2.0 * NextDouble() - 1.0;
        v[k] = 2.0 * NextDouble() - 1.0;
        s = u[k] * u[k] + v[k] * v[k];
      } while (s >= 1.0 || s == 0.0);
      f[k] = s;
    }
    // 2. f = sqrt(-2 log(s) / s).
    PolarFactors(f, pairs);
    // 3. u f then v f. Like Normal(), every pair leaves v f in normal_
    //    (checkpoints store it even when consumed); a last one is buffered.
    for (size_t k = 0; k < pairs; ++k) {
      out[i++] = u[k] * f[k];
      normal_ = v[k] * f[k];
      if (i < n) {
        out[i++] = normal_;
      } else {
        has_normal_ = true;
      }
    }
  }
}

Pcg64::State Pcg64::GetState() const {
  State s;
  s.state_hi = static_cast<uint64_t>(state_ >> 64);
  s.state_lo = static_cast<uint64_t>(state_);
  s.inc_hi = static_cast<uint64_t>(inc_ >> 64);
  s.inc_lo = static_cast<uint64_t>(inc_);
  s.has_uint32 = has_uint32_;
  s.uinteger = uinteger_;
  s.has_normal = has_normal_;
  s.normal = normal_;
  return s;
}

void Pcg64::SetState(const State& s) {
  state_ = (static_cast<unsigned __int128>(s.state_hi) << 64) | s.state_lo;
  inc_ = (static_cast<unsigned __int128>(s.inc_hi) << 64) | s.inc_lo;
  has_uint32_ = s.has_uint32;
  uinteger_ = s.uinteger;
  has_normal_ = s.has_normal;
  normal_ = s.normal;
}

Pcg64 MakeStream(uint64_t run_seed, Stream stream, uint64_t index) {
  const uint64_t key[2] = {static_cast<uint64_t>(stream), index};
  return Pcg64(SeedSequence(run_seed, key));
}

uint64_t DeriveSeed(uint64_t parent, std::span<const uint64_t> path) {
  return SeedSequence(parent, path).GenerateState64(1)[0];
}

}  // namespace qpole
