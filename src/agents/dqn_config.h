// The DQN family's configuration: one struct, one key per field ("dqn.<name>"),
// validated in one place (Describe).
#ifndef QPOLE_AGENTS_DQN_CONFIG_H_
#define QPOLE_AGENTS_DQN_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "config/schema.h"

namespace qpole {

// Defaults are the report's DQN (section V) where the report gives a value;
// the rest follow Keras' defaults and the common Keras CartPole agent (the
// report uses Keras but leaves them unsaid: configs/seed/dqn.toml).
struct DqnConfig {
  // Budget: training stops at the first episode boundary where either is
  // reached; 0 disables that budget (at least one must be set).
  int64_t episodes = 180;
  int64_t total_steps = 0;

  std::vector<int64_t> hidden = {24, 24};  // hidden layer widths (ReLU)
  std::string init = "glorot_uniform";     // glorot_uniform | he_uniform | torch_default
  double gamma = 0.95;
  double learning_rate = 0.001;
  // Learning-rate schedule over total_steps env steps (agents/lr_schedule.h):
  // constant | linear | cosine (Loshchilov & Hutter 2017), from
  // learning_rate down to learning_rate_final (the non-constant ones need
  // total_steps).
  std::string lr_schedule = "constant";
  double learning_rate_final = 0.0;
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
  double per_beta_start = 0.4;             // initial IS exponent, annealed to 1 (see Describe)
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
  // (the common Keras CartPole agent; the report gives no schedule); "episode": after every episode; "linear": from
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
  // Stop training at the periodic evaluation that reaches this mean return,
  // at its env step, mid-episode if need be (0: never).
  double stop_at_eval_return = 0.0;

  // Rainbow's network components (Hessel et al. 2018), all off by default.
  bool dueling = false;          // V + A - mean A (Wang et al. 2016)
  bool noisy = false;            // factorised noisy layers (Fortunato et al. 2018)
  double noisy_sigma0 = 0.5;     // sigma = sigma0 / sqrt(fan_in)
  bool distributional = false;   // C51 (Bellemare et al. 2017)
  int64_t num_atoms = 51;
  double v_min = 0.0;            // support of the return distribution
  double v_max = 100.0;          // CartPole: returns lie in [0, 1/(1-gamma)]

  // Log, for every update, the batch means of the DQN target and of the
  // Double DQN target computed on the same batch (targets.csv).
  bool log_targets = false;
};

// Binds every field to "dqn.<name>" keys, with ranges and cross-field checks.
void Describe(DqnConfig& config, Schema& schema);

}  // namespace qpole

#endif  // QPOLE_AGENTS_DQN_CONFIG_H_
