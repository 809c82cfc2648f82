// The DQN family on CartPole: DQN (Mnih et al. 2015), Double DQN in both
// forms the seed report discusses (section VI), and Rainbow's components
// (Hessel et al. 2018), each a config key, combined freely:
//
//   target network and double Q       agents/target_rule.h
//   exploration (epsilon or noise)    agents/exploration.h
//   replay (uniform or prioritised)   replay/replay_buffer.h (Schaul et al. 2016)
//   n-step returns                    replay/n_step.h
//   network: dense or noisy trunk,    agents/q_network.h, nn/noisy_mlp.h,
//     plain or dueling head, scalar   nn/q_head.h, nn/categorical.h
//     or categorical (C51)
//   the loss of an update             agents/learner.h (expected TD or C51)
//
// One update is the same short sequence for every combination: sample a
// batch (with importance weights, 1 for uniform replay), pick the learner and
// evaluator networks by the target rule, redraw noisy networks' noise, the
// loss of the loss family, new priorities, backpropagate, clip, step, soft
// target update. Bootstrapping never crosses a termination; a truncated
// transition bootstraps from its next state (Gymnasium's convention) unless
// truncation_as_terminal is set.
//
// Prioritised replay's beta is annealed linearly from per_beta_start to 1:
// over total_steps when that budget is set (beta = 1 at the last step), else
// over episodes (constant within an episode; 1 in the last episode).
//
// The learning rate follows lr_schedule (agents/lr_schedule.h): before each
// update the optimiser's rate is set from the env steps so far (constant:
// never set, the optimiser keeps learning_rate).
//
// Noisy networks: fresh noise before every acting step (the acting networks)
// and every update (the learner and, independently, the evaluator), each
// network k from Stream::kNoise index k; greedy actions (evaluation, eval,
// the summary's rollouts) use the mean weights.
#ifndef QPOLE_AGENTS_DQN_H_
#define QPOLE_AGENTS_DQN_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/dqn_config.h"
#include "agents/exploration.h"
#include "agents/learner.h"
#include "agents/lr_schedule.h"
#include "agents/q_network.h"
#include "agents/target_rule.h"
#include "agents/td_target.h"
#include "core/random.h"
#include "env/cartpole.h"
#include "nn/loss.h"
#include "nn/optimizer.h"
#include "replay/n_step.h"
#include "replay/replay_buffer.h"
#include "rl/policy.h"
#include "rl/trainer.h"

namespace qpole {

// Whether bootstrapping stops after this step: on termination always, on
// truncation only when truncation_as_terminal (Gymnasium's convention is to
// bootstrap from a truncated transition's next state).
inline bool StopsBootstrap(const StepResult& step, bool truncation_as_terminal) {
  return step.terminated || (truncation_as_terminal && step.truncated);
}

// The Q-network of a config, sized by the environment's spec.
QNetworkSpec MakeQNetworkSpec(const DqnConfig& config, const EnvSpec& env);

// One row of eval.csv.
struct EvalPoint {
  int64_t env_steps = 0;
  int64_t episodes = 0;
  double mean = 0, std = 0;
};

class DqnTrainer : public Trainer {
 public:
  // Streams: network n from Stream::kNetworkInit index n, exploration
  // kExploration, replay sampling kReplay, the symmetric coin kAgent, noise
  // of network n kNoise index n; the environment's first reset(seed) seed is
  // the first output of kEnvReset.
  DqnTrainer(const DqnConfig& config, const CartPoleConfig& env_config,
             uint64_t seed);
  ~DqnTrainer() override;
  // Continues the run saved in `checkpoint` (same config and seed). Throws
  // Error for a checkpoint of another format version (naming both) or of
  // another network than the config's.
  static std::unique_ptr<DqnTrainer> Resume(const DqnConfig& config,
                                            const CartPoleConfig& env_config,
                                            uint64_t seed,
                                            const std::filesystem::path& checkpoint);

  std::vector<std::string> ExtraColumns() const override;
  bool Finished() const override;
  double Progress() const override;
  // Throws NumericalError naming the env step and the quantity when a loss or
  // any Q-value of the acting networks becomes NaN or infinite.
  EpisodeStats RunEpisode() override;
  int64_t episodes_done() const override { return episodes_done_; }
  int64_t total_steps() const override { return total_steps_; }
  int GreedyAction(const Observation& obs) override;
  void SaveCheckpoint(const std::filesystem::path& path) const override;
  std::string Describe() const override;
  std::vector<std::pair<std::string, std::string>> LogFiles() const override;
  bool HasBestPolicy() const override { return best_.has_value(); }
  int BestGreedyAction(const Observation& obs) override;
  // Value estimates against the truth (the overestimation study, van Hasselt
  // et al. 2016 Sec. 5): greedy rollouts of the final policy on the
  // evaluation environment (eval_episodes episodes from reset(eval_seed),
  // CartPole-v1's 500-step limit). Over every visited state s_t with greedy
  // action a_t: q_estimate = mean Q(s_t, a_t) (the acting networks' value),
  // true_return = mean discounted return G_t = sum_k gamma^k r_{t+k} observed
  // from s_t to the episode's end, q_bias = their difference; and the same
  // at the start states only (q_start, return_start). G_t is cut at the time
  // limit, which underestimates the truth by at most gamma^(500-t)/(1-gamma).
  // With log_targets also dqn_target_mean, double_dqn_target_mean (means over
  // all updates of the batch means), target_gap (their difference) and
  // trained_target_mean (the mean of the formula this agent trained on:
  // dqn_target_mean with double_q = none, else double_dqn_target_mean).
  std::vector<std::pair<std::string, double>> SummaryMetrics() override;

  int64_t updates() const { return updates_; }
  double epsilon() const { return exploration_.epsilon(); }
  const QNetwork& online() const { return nets_[0]; }
  const std::vector<EvalPoint>& evaluations() const { return evals_; }
  // Importance-sampling exponent of the next update (prioritised replay).
  double PerBeta() const;
  // Learning rate of the next update (lr_schedule at the env steps so far).
  double LearningRate() const { return lr_schedule_.At(total_steps_); }

 private:
  void Update();
  void Evaluate();
  // The acting networks' mean Q-values of `obs` into act_q_ (noise redrawn
  // first unless greedy, when the mean weights are used); throws
  // NumericalError on a non-finite value when `check`.
  void ActingValues(std::vector<QNetwork>& nets, size_t acting,
                    const Observation& obs, bool greedy);
  int Act(const Observation& obs, double* max_q);
  // Stores one env step in the replay buffer: directly for n_step = 1, else
  // through the n-step window.
  void Store(const Observation& obs, int action, const StepResult& step, bool done);

  DqnConfig config_;
  TargetRule rule_;
  CartPoleConfig env_config_;
  CartPole env_;
  QNetworkSpec spec_;
  // nets_[0] online (A); nets_[1] the target network or B (symmetric);
  // absent for target = "online" without symmetric.
  std::vector<QNetwork> nets_;
  std::vector<std::unique_ptr<Optimizer<float>>> optimizers_;
  std::unique_ptr<ReplayBuffer> replay_;
  NStepWindow<Observation> nstep_;
  std::vector<NStepTransition<Observation>> completed_;
  Pcg64 explore_, replay_rng_, agent_rng_;
  std::vector<Pcg64> noise_rngs_;  // one per network
  uint64_t env_seed_;
  LossKind loss_kind_;
  double loss_denominator_;
  Exploration exploration_;
  LrSchedule lr_schedule_;

  int64_t episodes_done_ = 0, total_steps_ = 0, updates_ = 0;
  bool stop_ = false;
  std::vector<EvalPoint> evals_;
  std::optional<std::vector<QNetwork>> best_;
  double best_score_ = -1e300;
  std::string targets_csv_;
  // Sums over all updates of the batch-mean DQN and Double DQN targets
  // (log_targets), for the summary.
  double sum_dqn_target_ = 0, sum_double_target_ = 0;

  // Per-episode accumulators and scratch.
  double ep_loss_ = 0, ep_target_ = 0;
  int64_t ep_updates_ = 0;
  ReplayBatch batch_;
  LearnerScratch scratch_;
  std::vector<float> act_q_, act_q2_;
};

// The greedy policy of a DQN checkpoint: the best-evaluated networks when the
// run kept them and `choice` is kKept, else the final ones. Q-values are
// expected values for distributional networks; noisy networks act with their
// mean weights. Throws Error when the file is missing, truncated, corrupt or
// of another format version.
std::unique_ptr<Policy> LoadDqnPolicy(const std::filesystem::path& checkpoint,
                                      PolicyChoice choice);

}  // namespace qpole

#endif  // QPOLE_AGENTS_DQN_H_
