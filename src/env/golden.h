// Replays golden trajectories recorded from Gymnasium's CartPole and reports
// whether qpole's CartPole reproduces them bit for bit.
//
// The format is that of tests/data/cartpole_golden_public.json: a JSON object
// with "constants" (Gymnasium's constants, every one compared with
// CartPoleConfig{}), "reset_examples" ([{seed, state[4], obs[4]}]: what
// reset(seed) gives), "cases" ([{id, integrator ("euler" or
// "semi-implicit euler"), init_range [low, high], sutton_barto_reward,
// initial_state[4], num_steps, policy (free text), steps: [{action, state[4],
// obs[4], reward, terminated, truncated}]}]) and free-text provenance
// (source, commit, env, numpy, numpy_cpu_dispatch_enabled, trig, notes).
// A verification that would check nothing is an error: constants must all be
// present, reset_examples and cases non-empty, every case must have a step,
// and a field of any other name is rejected (a misspelt key would otherwise
// go unchecked). A case is replayed as it was recorded: a
// CartPole-v1 config (time limit 500) with the case's integrator, init_range
// and sutton_barto_reward, Reset(id), initial_state written into the state,
// then the recorded actions. Used by `qpole verify-env FILE`.
#ifndef QPOLE_ENV_GOLDEN_H_
#define QPOLE_ENV_GOLDEN_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace qpole {

struct GoldenReport {
  std::string source;          // the file (or name) that was verified
  int64_t cases = 0;           // cases replayed
  int64_t steps = 0;           // steps replayed over all cases
  int64_t reset_examples = 0;  // reset examples checked
  int64_t constants = 0;       // constants compared with CartPoleConfig{}
  // Items that differed: one per mismatching step (after which the replay
  // continues from the recorded state), reset example or constant.
  int64_t mismatches = 0;
  // Description of the first mismatch: what differed, expected and actual
  // values to full precision (17 significant digits and hex for doubles, 9
  // for floats). Empty when there was none.
  std::string first_mismatch;
  // Where the first mismatch was: case id (-1 for a reset example or a
  // constant) and step index within the case (-1 when not a step).
  int64_t first_mismatch_case = -1;
  int64_t first_mismatch_step = -1;

  bool ok() const { return mismatches == 0; }
};

// Loads `path` and replays every case and reset example (see above). States
// are compared as float64 bit patterns, observations as float32, rewards and
// the terminated/truncated flags exactly. Throws qpole::Error naming the file
// and the offending field when it cannot be read or is not in the golden
// format; mismatches are reported, not thrown.
GoldenReport VerifyGoldenFile(const std::filesystem::path& path);

// As VerifyGoldenFile, on the file's contents; `source` names it in messages.
GoldenReport VerifyGoldenJson(std::string_view json_text,
                              const std::string& source);

// A human-readable summary, without a trailing newline: counts, then "all
// bit-exact" or the number of mismatches and, on a second line, the first.
std::string FormatReport(const GoldenReport& report);

}  // namespace qpole

#endif  // QPOLE_ENV_GOLDEN_H_
