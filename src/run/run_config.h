// The complete configuration of one training run: which algorithm, its seed,
// the environment, each algorithm's settings, evaluation and output. One
// Schema binds every key (see `qpole train --help`).
#ifndef QPOLE_RUN_RUN_CONFIG_H_
#define QPOLE_RUN_RUN_CONFIG_H_

#include <cstdint>
#include <memory>
#include <string>

#include "agents/dqn.h"
#include "config/schema.h"
#include "env/cartpole.h"
#include "tabular/q_learning.h"

namespace qpole {

// Greedy evaluation of the trained policy on CartPole-v1.
struct EvalConfig {
  int64_t episodes = 100;  // episodes of the final greedy evaluation (0: none)
  // Seed of the evaluation environment's first reset; later resets continue
  // its generator. Kept apart from the training streams.
  int64_t seed = 1000003;
  // Time limit of evaluation episodes (CartPole-v1: 500).
  int64_t max_episode_steps = 500;
  // A second greedy evaluation of the same network on a shifted env, for
  // generalisation to states training never met (summary.json's eval_shift):
  // shift_episodes episodes from `seed` (0: none). Each shift_* below, when
  // not 0, replaces the training env's value in the shifted env; 0 keeps it.
  int64_t shift_episodes = 0;
  double shift_length = 0;     // env.length (half the pole's length, m)
  double shift_masspole = 0;   // env.masspole (kg)
  double shift_force_mag = 0;  // env.force_mag (N)
  double shift_gravity = 0;    // env.gravity (m/s^2)
};

struct OutputConfig {
  int64_t window = 100;          // episodes in the rolling window of the figure
  bool figures = true;           // draw the learning-curve figure with gnuplot
  int64_t checkpoint_every = 0;  // episodes between checkpoints (0: at the end only)
  // Env steps between checkpoints (0: off); checked at episode boundaries.
  int64_t checkpoint_every_steps = 0;
};

struct RunConfig {
  std::string algo = "tabular";  // which learner trains
  int64_t seed = 0;              // the run's seed; every stream derives from it
  CartPoleConfig env;
  std::string env_integrator = "euler";  // bound to env.integrator
  TabularConfig tabular;
  DqnConfig dqn;
  EvalConfig eval;
  OutputConfig output;
};

// The algorithms `run.algo` may name.
const std::vector<std::string>& Algorithms();

// The sections of the run config that a run of `algo` reads, in the order of
// config.toml: run, env, the algorithm's own ([tabular] or [dqn]), eval and
// output. The other algorithm's section is ignored by it. REQUIRES: `algo`
// is one of Algorithms().
std::vector<std::string> SectionsUsedBy(const std::string& algo);
// Whether a run of `algo` reads `key` ("section.name"): its section is one of
// SectionsUsedBy(algo). The one rule behind the resolved config's sections
// and the refusal of keys an algorithm ignores (BoundRunConfig::Finalize).
bool AlgoUsesKey(const std::string& algo, const std::string& key);

// The env of the final greedy evaluation: the training env with
// eval.max_episode_steps as its time limit.
CartPoleConfig EvalEnv(const RunConfig& config);
// The env of the shifted evaluation (eval.shift_episodes > 0): EvalEnv with
// each nonzero eval.shift_* in place of its env value.
CartPoleConfig ShiftedEvalEnv(const RunConfig& config);

// A RunConfig together with the Schema bound to it. Not copyable (the schema
// points into the config).
class BoundRunConfig {
 public:
  BoundRunConfig();
  RunConfig& config() { return config_; }
  const RunConfig& config() const { return config_; }
  Schema& schema() { return schema_; }
  const Schema& schema() const { return schema_; }
  // Applies a config file, then each "key=value" override, then validates
  // (including CartPole's own Validate()).
  void Load(const std::filesystem::path& file,
            const std::vector<std::string>& overrides);
  // Refuses any key set explicitly (by a file, --set or a study, tune or
  // Python setting) that run.algo ignores (AlgoUsesKey), naming the key, its
  // value and origin and the algorithm; then runs all cross-field checks and
  // copies env.integrator into the env config.
  void Finalize();
  // The resolved config as TOML: the sections SectionsUsedBy(run.algo).
  std::string ResolvedToml() const;
  // The keys a resumed run may change: the budgets (tabular.episodes,
  // dqn.episodes, dqn.total_steps), the final evaluation (eval.*) and the
  // outputs (output.*). Every other key alters what is learned.
  static const std::vector<std::string>& ResumeSafeKeys();

 private:
  // Throws Error for the first explicitly set key that run.algo ignores
  // (see Finalize).
  void CheckKeysUsed() const;

  RunConfig config_;
  Schema schema_;
};

// Throws Error when `now` differs from `trained` (the config a run was
// started with) in any key that is not resume-safe, naming every such key
// with both values; `run` names the run directory in the message.
void CheckResumable(const BoundRunConfig& trained, const BoundRunConfig& now,
                    const std::string& run);

}  // namespace qpole

#endif  // QPOLE_RUN_RUN_CONFIG_H_
