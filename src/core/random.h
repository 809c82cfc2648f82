// Random numbers for qpole: numpy's SeedSequence and PCG64, bit for bit.
//
// Every random stream in qpole is a Pcg64 seeded through SeedSequence, the
// same construction numpy uses, so that
//   * CartPole's reset(seed) reproduces Gymnasium's
//     np.random.Generator(PCG64(SeedSequence(seed))).uniform(-0.05, 0.05, 4),
//   * the project's own streams are derived from one run seed by SeedSequence
//     spawn keys (numpy's SeedSequence.spawn), documented in MakeStream().
// No std::*_distribution is used anywhere: their output differs between
// standard libraries.
#ifndef QPOLE_CORE_RANDOM_H_
#define QPOLE_CORE_RANDOM_H_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace qpole {

// numpy.random.SeedSequence (numpy/random/bit_generator.pyx), pool size 4.
class SeedSequence {
 public:
  // entropy: a non-negative integer given as 32-bit words, least significant
  // first (numpy's _coerce_to_uint32_array of a Python int; 0 is {0}).
  // spawn_key: appended to the entropy words like numpy's spawn_key, each
  // element converted to uint32 words the same way.
  SeedSequence(std::span<const uint32_t> entropy,
               std::span<const uint64_t> spawn_key = {});
  // Convenience: entropy given as one 64-bit integer.
  explicit SeedSequence(uint64_t entropy,
                        std::span<const uint64_t> spawn_key = {});

  // SeedSequence.generate_state(n_words, dtype=np.uint32).
  std::vector<uint32_t> GenerateState32(size_t n_words) const;
  // SeedSequence.generate_state(n_words, dtype=np.uint64).
  std::vector<uint64_t> GenerateState64(size_t n_words) const;

 private:
  std::array<uint32_t, 4> pool_;
};

// numpy.random.PCG64: 128-bit LCG with the XSL-RR output function.
class Pcg64 {
 public:
  // PCG64(seed_seq): state from seed_seq.generate_state(4, uint64), seeded
  // as numpy's pcg64_set_seed does.
  explicit Pcg64(const SeedSequence& seed_seq);
  // PCG64(SeedSequence(seed)).
  explicit Pcg64(uint64_t seed);

  // Next raw 64-bit output (bit_generator.random_raw()).
  uint64_t NextUint64();
  // numpy's next_double: (NextUint64() >> 11) * 2^-53, in [0, 1).
  double NextDouble();
  // Generator.uniform(low, high) for one value: low + (high - low) * NextDouble().
  double Uniform(double low, double high);
  // numpy's next_float: (NextUint32() >> 8) * 2^-24, in [0, 1). NextUint32
  // follows numpy's buffered 32-bit draw (one 64-bit output gives two).
  float NextFloat();
  // Uniform integer in [0, n), n >= 1, unbiased (Lemire's multiply-and-reject
  // on 64-bit outputs). Not numpy-compatible, but portable and deterministic.
  uint64_t UniformInt(uint64_t n);
  // Standard normal via the Marsaglia polar method on NextDouble(); portable
  // (its log is qpole::Log, the same bits on every CPU).
  double Normal();
  // out.size() draws of Normal(), in order, with the same values and the
  // same state afterwards (the buffered second normal included); faster
  // for many draws: per chunk of pairs, the polar method's uniforms are
  // drawn first (u, v = 2 NextDouble() - 1 until 0 < s = u^2 + v^2 < 1),
  // then f = sqrt(-2 Log(s) / s) in one branch-free loop; a pair gives
  // u f then v f.
  void FillNormal(std::span<double> out);
  // True with probability p (NextDouble() < p).
  bool Bernoulli(double p) { return NextDouble() < p; }

  // The complete generator state, for checkpoints: state (hi, lo), increment
  // (hi, lo), and the buffered 32-bit half (has_uint32, uinteger).
  struct State {
    uint64_t state_hi = 0, state_lo = 0, inc_hi = 0, inc_lo = 0;
    bool has_uint32 = false;
    uint32_t uinteger = 0;
    bool has_normal = false;
    double normal = 0.0;
    bool operator==(const State&) const = default;
  };
  State GetState() const;
  void SetState(const State& state);

 private:
  unsigned __int128 state_;
  unsigned __int128 inc_;
  bool has_uint32_ = false;
  uint32_t uinteger_ = 0;
  bool has_normal_ = false;
  double normal_ = 0.0;
};

// Named random streams of a run. Each stream of a run is
//   Pcg64(SeedSequence(run_seed, spawn_key = {stream, index}))
// so streams are independent of each other and of how many draws any other
// stream made (numpy's recommended SeedSequence.spawn construction).
enum class Stream : uint64_t {
  kEnvReset = 1,      // training environment: first reset(seed) uses a seed
                      // drawn from this stream, later resets continue it
  kExploration = 2,   // epsilon-greedy coin flips and random actions
  kTableInit = 3,     // tabular Q-table initialisation
  kNetworkInit = 4,   // neural network weights (index = network number)
  kReplay = 5,        // replay sampling
  kEvalEnv = 6,       // evaluation environments
  kAgent = 7,         // agent-internal choices (e.g. which network updates)
  kNoise = 8,         // noisy-net noise
  kBootstrap = 9,     // statistics bootstrap resampling
};

Pcg64 MakeStream(uint64_t run_seed, Stream stream, uint64_t index = 0);

// Derives a child seed from a parent seed and a path of integers (e.g. study
// seed, grid point, seed index): the first 64-bit word of
// SeedSequence(parent, spawn_key = path).generate_state(1, uint64).
uint64_t DeriveSeed(uint64_t parent, std::span<const uint64_t> path);

}  // namespace qpole

#endif  // QPOLE_CORE_RANDOM_H_
