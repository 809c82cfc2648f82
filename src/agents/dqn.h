// Deep Q-learning on CartPole: DQN (Mnih et al. 2015) and Double DQN in both
// forms the seed report discusses (section VI):
//
//   target = "online": the bootstrap value comes from the online network
//       itself, as the report's Keras agent does (model.predict(next_state)).
//   target = "hard": a target network copied every target_update_interval
//       env steps (Mnih et al. 2015).       target = "soft": Polyak-averaged
//       after every update with rate tau (Lillicrap et al. 2016).
//   double = "none": y = r + gamma * max_a Q_E(s', a), E the evaluating
//       network (the target network, or the online one for target="online").
//   double = "target": van Hasselt, Guez & Silver (2016), eq. 4: the online
//       network selects, the target network evaluates:
//       y = r + gamma * Q_target(s', argmax_a Q_online(s', a)).
//   double = "symmetric": double Q-learning with two networks A and B
//       (van Hasselt 2010, Algorithm 1, with networks instead of tables), the
//       report's "two networks switching roles": each update picks A or B
//       with probability 1/2 (Stream::kAgent); the picked network X learns
//       towards y = r + gamma * Q_Y(s', argmax_a Q_X(s', a)) with Y the other
//       one. Acting is epsilon-greedy on (Q_A + Q_B) / 2. `target` must be
//       "online" (each network is the other's target).
//
// Bootstrapping never crosses a termination; a truncated transition
// bootstraps from its next state (Gymnasium's convention) unless
// truncation_as_terminal is set, so the difference can be measured.
//
// Two options from the seed report's future work, both off by default:
//   replay = "prioritized": proportional prioritised replay (Schaul, Quan,
//       Antonoglou & Silver 2016, Algorithm 1): transitions drawn with
//       probability proportional to (|delta| + per_epsilon)^per_alpha, each
//       sample's loss term and gradient multiplied by its importance weight
//       (N P(i))^-beta / max_k w_k, beta annealed linearly from
//       per_beta_start to 1 over the training budget (the fraction of
//       total_steps done when total_steps > 0, else of episodes), and the
//       batch's priorities updated from its TD errors y - Q(s, a).
//   n_step = n > 1: n-step returns (Sutton 1988; Hessel et al. 2018,
//       Rainbow, eq. 2): the stored transition from s_t is
//       (s_t, a_t, R = sum_{k<m} gamma^k r_{t+k}, s_{t+m}, done, gamma^m)
//       with m = n, or m < n for the windows cut by the episode's end; the
//       target is y = R + gamma^m (1 - done) * (bootstrap value of s_{t+m}).
//       `done` is StopsBootstrap of the episode's last step for the windows
//       that reach it (a truncated episode's windows bootstrap unless
//       truncation_as_terminal), false otherwise.
// With replay = "uniform" and n_step = 1 the code path and arithmetic are
// those of plain (Double) DQN.
#ifndef QPOLE_AGENTS_DQN_H_
#define QPOLE_AGENTS_DQN_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rl/policy.h"
#include "rl/trainer.h"
#include "config/schema.h"
#include "core/random.h"
#include "env/cartpole.h"
#include "nn/loss.h"
#include "nn/mlp.h"
#include "nn/optimizer.h"
#include "replay/replay_buffer.h"

namespace qpole {

// Defaults are the report's DQN (section V) where the report gives a value;
// the rest follow the Keras agent the report's description matches (see
// configs/seed/dqn.toml for what the report leaves unsaid).
struct DqnConfig {
  // Budget: training stops at the first episode boundary where either is
  // reached; 0 disables that budget (at least one must be set).
  int64_t episodes = 180;
  int64_t total_steps = 0;

  std::vector<int64_t> hidden = {24, 24};  // hidden layer widths (ReLU)
  std::string init = "glorot_uniform";     // glorot_uniform | he_uniform | torch_default
  double gamma = 0.95;
  double learning_rate = 0.001;
  std::string optimizer = "adam";          // adam | sgd
  double adam_epsilon = 1e-7;              // Keras' default
  std::string adam_mode = "keras";         // keras | pytorch (where epsilon goes)
  double sgd_momentum = 0.0;
  std::string loss = "mse";                // mse | huber
  // "keras": MSE over the full (batch, actions) output, i.e. the chosen-action
  // sum / (batch * actions); "mean": mean over the batch's chosen actions.
  std::string loss_normalization = "keras";
  double max_grad_norm = 0.0;              // global-norm clipping (0: off)

  int64_t buffer_size = 5000;
  std::string replay = "uniform";          // uniform | prioritized
  double per_alpha = 0.6;                  // priority exponent (Schaul: 0.6)
  double per_beta_start = 0.4;             // initial IS exponent, annealed to 1
  double per_epsilon = 1e-6;               // added to |delta| in priorities
  int64_t n_step = 1;                      // steps per return (1: one-step TD)
  int64_t batch_size = 64;
  int64_t learning_starts = 64;            // env steps stored before updates begin
  int64_t train_freq = 1;                  // env steps between update rounds
  int64_t gradient_steps = 1;              // updates per round

  std::string target = "online";           // online | hard | soft
  int64_t target_update_interval = 500;    // env steps between hard copies
  double tau = 0.005;                      // soft update rate
  std::string double_q = "none";           // none | target | symmetric
  bool truncation_as_terminal = false;

  // Exploration. "step": epsilon *= epsilon_decay after every update round
  // (the Keras agent); "episode": after every episode; "linear": from
  // epsilon_start to epsilon_min over exploration_fraction of the step budget
  // (SB3 / CleanRL; needs total_steps).
  std::string epsilon_schedule = "step";
  double epsilon_start = 1.0;
  double epsilon_min = 0.01;
  double epsilon_decay = 0.995;
  double exploration_fraction = 0.1;

  // Greedy evaluation during training on a separate environment: every
  // eval_every env steps (0: never), eval_episodes episodes from reset(seed =
  // eval_seed) each time; the best-scoring network is kept.
  int64_t eval_every = 0;
  int64_t eval_episodes = 10;
  int64_t eval_seed = 7919;
  // Stop once a periodic evaluation reaches this mean return (0: never).
  double stop_at_eval_return = 0.0;

  // Log, for every update, the batch means of the DQN target and of the
  // Double DQN target computed on the same batch (targets.csv).
  bool log_targets = false;
};

// Binds every field to "dqn.<name>" keys, with ranges and cross-field checks.
void Describe(DqnConfig& config, Schema& schema);

// Bootstrap targets of one batch. REQUIRES: equal sizes; next_eval,
// next_select are (n_actions x batch), one transition per column.
// y_i = r_i + gamma * (1 - done_i) * max_a next_eval(a, i)
void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, float gamma, Eigen::VectorXf* y);
// y_i = r_i + gamma * (1 - done_i) * next_eval(argmax_a next_select(a, i), i),
// ties to the lowest action.
void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval, float gamma,
                      Eigen::VectorXf* y);
// The same with a per-transition discount instead of gamma (n-step returns):
// y_i = r_i + discounts_i * (1 - done_i) * (bootstrap value). REQUIRES:
// discounts has the batch's size.
void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, const Eigen::VectorXf& discounts,
                Eigen::VectorXf* y);
void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval,
                      const Eigen::VectorXf& discounts, Eigen::VectorXf* y);

// One stored n-step transition (see the top of the file).
struct NStepTransition {
  Observation obs{}, next_obs{};
  int action = 0;
  double ret = 0;      // sum_{k<m} gamma^k r_{t+k}
  int steps = 0;       // m
  bool done = false;   // no bootstrapping from next_obs
  float discount = 0;  // gamma^m as float (0 when done)
};

// The window of the last n steps from which n-step transitions are cut
// (Sutton 1988; Hessel et al. 2018). Push one step at a time; it returns
// the transitions that became complete: the window starting n - 1 steps ago
// once n steps are held, or, at the episode's last step (terminal or
// truncated), every window still open, each ending at that step's next
// state. Empty again after an episode's last step.
class NStepWindow {
 public:
  // REQUIRES: n >= 1; 0 <= gamma <= 1.
  NStepWindow(int n, double gamma);
  // `last` marks the episode's last step and `done` whether bootstrapping
  // stops after it (StopsBootstrap). Appends the completed transitions to
  // *out (which it does not clear).
  void Push(const Observation& obs, int action, double reward,
            const Observation& next_obs, bool last, bool done,
            std::vector<NStepTransition>* out);
  bool empty() const { return steps_.empty(); }

 private:
  struct Step {
    Observation obs;
    int action;
    double reward;
  };
  void Emit(size_t first, const Observation& next_obs, bool done,
            std::vector<NStepTransition>* out) const;
  int n_;
  double gamma_;
  std::vector<Step> steps_;  // oldest first; at most n
};

// Whether bootstrapping stops after this step: on termination always, on
// truncation only when truncation_as_terminal (Gymnasium's convention is to
// bootstrap from a truncated transition's next state).
inline bool StopsBootstrap(const StepResult& step, bool truncation_as_terminal) {
  return step.terminated || (truncation_as_terminal && step.truncated);
}

// One row of eval.csv.
struct EvalPoint {
  int64_t env_steps = 0;
  int64_t episodes = 0;
  double mean = 0, std = 0;
};

class DqnTrainer : public Trainer {
 public:
  // Streams: network n from Stream::kNetworkInit index n, exploration
  // kExploration, replay sampling kReplay, the symmetric coin kAgent; the
  // environment's first reset(seed) seed is the first output of kEnvReset.
  DqnTrainer(const DqnConfig& config, const CartPoleConfig& env_config,
             uint64_t seed);
  ~DqnTrainer() override;
  // Continues the run saved in `checkpoint` (same config and seed).
  static std::unique_ptr<DqnTrainer> Resume(const DqnConfig& config,
                                            const CartPoleConfig& env_config,
                                            uint64_t seed,
                                            const std::filesystem::path& checkpoint);

  std::vector<std::string> ExtraColumns() const override;
  bool Finished() const override;
  double Progress() const override;
  // Throws NumericalError naming the env step and the quantity when a loss or
  // Q-value becomes NaN or infinite.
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
  // all updates of the batch means) and target_gap (their difference).
  std::vector<std::pair<std::string, double>> SummaryMetrics() override;

  int64_t updates() const { return updates_; }
  double epsilon() const { return epsilon_; }
  const Mlp<float>& online() const { return nets_[0]; }
  const std::vector<EvalPoint>& evaluations() const { return evals_; }

 private:
  struct BestNets;
  void Update();
  void Evaluate();
  int Act(const Observation& obs, bool greedy, double* max_q);
  void UpdateEpsilonAfterRound();
  // Stores one env step in the replay buffer: directly for n_step = 1, else
  // through the n-step window.
  void Store(const Observation& obs, int action, const StepResult& step, bool done);
  // Importance-sampling exponent of the next update (prioritised replay).
  double PerBeta() const;

  DqnConfig config_;
  CartPoleConfig env_config_;
  CartPole env_;
  // nets_[0] online (A); nets_[1] the target network or B (symmetric);
  // absent for target = "online" without symmetric.
  std::vector<Mlp<float>> nets_;
  std::vector<std::unique_ptr<Optimizer<float>>> optimizers_;
  std::unique_ptr<ReplayBuffer> replay_;
  PrioritizedReplay* prioritized_ = nullptr;  // replay_, when prioritised
  NStepWindow nstep_;
  std::vector<NStepTransition> completed_;
  Pcg64 explore_, replay_rng_, agent_rng_;
  uint64_t env_seed_;
  LossKind loss_kind_;
  double loss_denominator_;

  int64_t episodes_done_ = 0, total_steps_ = 0, updates_ = 0;
  double epsilon_;
  bool stop_ = false;
  std::vector<EvalPoint> evals_;
  std::optional<std::vector<Mlp<float>>> best_;
  double best_score_ = -1e300;
  std::string targets_csv_;
  // Sums over all updates of the batch-mean DQN and Double DQN targets
  // (log_targets), for the summary.
  double sum_dqn_target_ = 0, sum_double_target_ = 0;

  // Per-episode accumulators and update scratch.
  double ep_loss_ = 0, ep_target_ = 0;
  int64_t ep_updates_ = 0;
  ReplayBatch batch_;
  Eigen::MatrixXf next_a_, next_b_, grad_out_;
  Eigen::VectorXf y_, y_alt_, chosen_, grad_chosen_, done_, td_;
};

// The greedy policy of a DQN checkpoint: the best-evaluated networks when the
// run kept them and `choice` is kKept, else the final ones. Throws Error when
// the file is missing, truncated or corrupt.
std::unique_ptr<Policy> LoadDqnPolicy(const std::filesystem::path& checkpoint,
                                      PolicyChoice choice);

}  // namespace qpole

#endif  // QPOLE_AGENTS_DQN_H_
