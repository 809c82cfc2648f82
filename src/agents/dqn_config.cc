#include "agents/dqn_config.h"

#include "core/error.h"

namespace qpole {

namespace {

// The keys of the training budget.
void DescribeBudget(DqnConfig& c, Schema& s) {
  s.AddInt("dqn.episodes", &c.episodes, Range::AtLeast(0),
           "training episodes (0: no episode budget)");
  s.AddInt("dqn.total_steps", &c.total_steps, Range::AtLeast(0),
           "training env steps (0: no step budget); training ends at the first "
           "episode boundary past either budget");
}

// The keys of the network, its optimiser and its loss.
void DescribeNetworkAndOptimiser(DqnConfig& c, Schema& s) {
  s.AddIntList("dqn.hidden", &c.hidden, Range::Closed(1, 4096), 1, 8,
               "hidden layer widths (ReLU), e.g. [24, 24]");
  s.AddString("dqn.init", &c.init, {"glorot_uniform", "he_uniform", "torch_default"},
              "weight initialisation (Keras' default: glorot_uniform, zero biases)");
  s.AddDouble("dqn.gamma", &c.gamma, Range::Closed(0, 1), "discount factor");
  s.AddDouble("dqn.learning_rate", &c.learning_rate, Range::Above(0),
              "optimiser learning rate (the start of lr_schedule)");
  s.AddString("dqn.lr_schedule", &c.lr_schedule, {"constant", "linear", "cosine"},
              "learning-rate schedule over total_steps env steps: constant; "
              "linear from learning_rate to learning_rate_final; cosine "
              "annealing between them (Loshchilov & Hutter 2017), "
              "learning_rate_final from total_steps on");
  s.AddDouble("dqn.learning_rate_final", &c.learning_rate_final, Range::AtLeast(0),
              "the rate lr_schedule reaches at total_steps (linear, cosine; "
              "at most learning_rate)");
  s.AddString("dqn.optimizer", &c.optimizer, {"adam", "sgd"}, "optimiser");
  s.AddDouble("dqn.adam_epsilon", &c.adam_epsilon, Range::Above(0),
              "Adam's epsilon (Keras 1e-7, PyTorch 1e-8)");
  s.AddString("dqn.adam_mode", &c.adam_mode, {"keras", "pytorch"},
              "where Adam adds epsilon: Keras' epsilon-hat or PyTorch's form");
  s.AddDouble("dqn.sgd_momentum", &c.sgd_momentum, Range{0, 1, false, true},
              "SGD momentum (0: plain SGD)");
  s.AddString("dqn.loss", &c.loss, {"mse", "huber"}, "regression loss on TD targets");
  s.AddString("dqn.loss_normalization", &c.loss_normalization, {"keras", "mean"},
              "keras: MSE over the full (batch, actions) output as Keras' fit; "
              "mean: mean over chosen actions (SB3, CleanRL)");
  s.AddDouble("dqn.max_grad_norm", &c.max_grad_norm, Range::AtLeast(0),
              "clip the global gradient norm to this (0: no clipping)");
}

// The keys of the replay buffer and the update schedule.
void DescribeReplay(DqnConfig& c, Schema& s) {
  s.AddInt("dqn.buffer_size", &c.buffer_size, Range::Closed(1, 1 << 30),
           "replay capacity (transitions)");
  s.AddString("dqn.replay", &c.replay, {"uniform", "prioritized"},
              "uniform: sampled uniformly (SB3); prioritized: proportional "
              "prioritised replay with importance weights (Schaul et al. 2016)");
  s.AddDouble("dqn.per_alpha", &c.per_alpha, Range::Closed(0, 1),
              "prioritized replay: priority = (|TD error| + per_epsilon)^per_alpha");
  s.AddDouble("dqn.per_beta_start", &c.per_beta_start, Range::Closed(0, 1),
              "prioritized replay: importance-weight exponent at the start, "
              "annealed linearly to 1 over total_steps (reached at the last "
              "step); with only an episode budget, constant within an episode "
              "and 1 in the last one");
  s.AddDouble("dqn.per_epsilon", &c.per_epsilon, Range::Above(0),
              "prioritized replay: added to |TD error| so no priority is 0");
  s.AddInt("dqn.n_step", &c.n_step, Range::Closed(1, 100),
           "steps per bootstrapped return (1: one-step TD; n: n-step returns, "
           "Rainbow)");
  s.AddInt("dqn.batch_size", &c.batch_size, Range::Closed(1, 1 << 20),
           "transitions per update");
  s.AddInt("dqn.learning_starts", &c.learning_starts, Range::AtLeast(0),
           "env steps before updates begin (and at least batch_size stored)");
  s.AddInt("dqn.train_freq", &c.train_freq, Range::AtLeast(1),
           "env steps between update rounds");
  s.AddInt("dqn.gradient_steps", &c.gradient_steps, Range::AtLeast(1),
           "updates per round");
}

// The keys of the bootstrap target.
void DescribeTargets(DqnConfig& c, Schema& s) {
  s.AddString("dqn.target", &c.target, {"online", "hard", "soft"},
              "bootstrap network: the online network itself (the report's DQN, "
              "one set of weights), a target network copied every target_update_interval "
              "steps, or Polyak-averaged with tau");
  s.AddInt("dqn.target_update_interval", &c.target_update_interval,
           Range::AtLeast(1), "env steps between hard target copies");
  s.AddDouble("dqn.tau", &c.tau, Range::LeftOpen(0, 1), "soft target update rate");
  s.AddString("dqn.double_q", &c.double_q, {"none", "target", "symmetric"},
              "none: DQN; target: Double DQN with a target network (van Hasselt "
              "et al. 2016); symmetric: two networks switching roles (the report)");
  s.AddBool("dqn.truncation_as_terminal", &c.truncation_as_terminal,
            "treat time-limit truncation as termination (not bootstrapped)");
}

// The keys of epsilon-greedy exploration.
void DescribeExploration(DqnConfig& c, Schema& s) {
  s.AddString("dqn.epsilon_schedule", &c.epsilon_schedule, {"step", "episode", "linear"},
              "step/episode: multiply by epsilon_decay after each update round / "
              "episode; linear: over exploration_fraction of total_steps");
  s.AddDouble("dqn.epsilon_start", &c.epsilon_start, Range::Closed(0, 1),
              "initial exploration rate");
  s.AddDouble("dqn.epsilon_min", &c.epsilon_min, Range::Closed(0, 1),
              "floor of the exploration rate");
  s.AddDouble("dqn.epsilon_decay", &c.epsilon_decay, Range::LeftOpen(0, 1),
              "multiplicative decay factor (step and episode schedules)");
  s.AddDouble("dqn.exploration_fraction", &c.exploration_fraction,
              Range::LeftOpen(0, 1), "fraction of total_steps for the linear schedule");
}

// The keys of greedy evaluations during training.
void DescribeEvaluation(DqnConfig& c, Schema& s) {
  s.AddInt("dqn.eval_every", &c.eval_every, Range::AtLeast(0),
           "env steps between greedy evaluations during training (0: none)");
  s.AddInt("dqn.eval_episodes", &c.eval_episodes, Range::AtLeast(1),
           "episodes per evaluation during training");
  s.AddInt("dqn.eval_seed", &c.eval_seed, Range::AtLeast(0),
           "seed of each evaluation's first reset");
  s.AddDouble("dqn.stop_at_eval_return", &c.stop_at_eval_return, Range::AtLeast(0),
              "stop training at the evaluation that reaches this mean return (0: never)");
}

// The keys of Rainbow's network components and the targets log.
void DescribeRainbowParts(DqnConfig& c, Schema& s) {
  s.AddBool("dqn.dueling", &c.dueling,
            "dueling head: Q = V + A - mean over actions of A (Wang et al. 2016), "
            "per atom with distributional");
  s.AddBool("dqn.noisy", &c.noisy,
            "noisy linear layers, factorised Gaussian (Fortunato et al. 2018): "
            "exploration by fresh noise at every step and update; the epsilon "
            "keys are then ignored (epsilon 0); evaluation uses the mean weights");
  s.AddDouble("dqn.noisy_sigma0", &c.noisy_sigma0, Range::AtLeast(0),
              "noisy layers: initial sigma = noisy_sigma0 / sqrt(fan_in)");
  s.AddBool("dqn.distributional", &c.distributional,
            "C51 (Bellemare et al. 2017): a categorical return distribution per "
            "action on num_atoms atoms in [v_min, v_max], cross-entropy loss "
            "(the loss and loss_normalization keys do not apply)");
  s.AddInt("dqn.num_atoms", &c.num_atoms, Range::Closed(2, 1001),
           "distributional: atoms of the support");
  s.AddDouble("dqn.v_min", &c.v_min, Range::Any(),
              "distributional: lowest atom (CartPole's returns are >= 0)");
  s.AddDouble("dqn.v_max", &c.v_max, Range::Any(),
              "distributional: highest atom (CartPole: 1/(1-gamma) = 100 for gamma 0.99)");
  s.AddBool("dqn.log_targets", &c.log_targets,
            "write targets.csv: per update, the batch mean of the DQN and the "
            "Double DQN target on the same batch");
}

// The checks across fields, run once every key is read.
void AddCrossFieldChecks(DqnConfig& c, Schema& s) {
  s.AddCheck([&c] {
    if (c.episodes == 0 && c.total_steps == 0) {
      throw Error("config keys 'dqn.episodes' and 'dqn.total_steps' are both 0: "
                  "set at least one training budget");
    }
    if (c.batch_size > c.buffer_size) {
      throw Error("config key 'dqn.batch_size' = " + std::to_string(c.batch_size) +
                  " exceeds 'dqn.buffer_size' = " + std::to_string(c.buffer_size) +
                  ": a batch must fit in the replay buffer");
    }
    if (c.epsilon_min > c.epsilon_start) {
      throw Error("config key 'dqn.epsilon_min' = " + FormatDouble(c.epsilon_min) +
                  " must not exceed 'dqn.epsilon_start' = " +
                  FormatDouble(c.epsilon_start));
    }
    if (c.double_q == "symmetric" && c.target != "online") {
      throw Error("config key 'dqn.double_q' = \"symmetric\" needs 'dqn.target' = "
                  "\"online\" (each network is the other's target), got \"" +
                  c.target + "\"");
    }
    if (c.double_q == "target" && c.target == "online") {
      throw Error("config key 'dqn.double_q' = \"target\" needs a target network: "
                  "set 'dqn.target' to \"hard\" or \"soft\"");
    }
    if (c.v_min >= c.v_max) {
      throw Error("config key 'dqn.v_min' = " + FormatDouble(c.v_min) +
                  " must be below 'dqn.v_max' = " + FormatDouble(c.v_max));
    }
    if (c.distributional && c.log_targets) {
      throw Error("config key 'dqn.log_targets' = true is for expected-value "
                  "targets; it cannot be combined with 'dqn.distributional' = true");
    }
    if (c.lr_schedule != "constant" && c.total_steps == 0) {
      throw Error("config key 'dqn.lr_schedule' = \"" + c.lr_schedule +
                  "\" needs 'dqn.total_steps' > 0 (the rate decays over the step "
                  "budget); with only an episode budget the allowed value is "
                  "\"constant\"");
    }
    if (c.lr_schedule != "constant" && c.learning_rate_final > c.learning_rate) {
      throw Error("config key 'dqn.learning_rate_final' = " +
                  FormatDouble(c.learning_rate_final) + " must not exceed "
                  "'dqn.learning_rate' = " + FormatDouble(c.learning_rate) +
                  " (lr_schedule \"" + c.lr_schedule + "\" decays to it)");
    }
    if (c.epsilon_schedule == "linear" && c.total_steps == 0) {
      throw Error("config key 'dqn.epsilon_schedule' = \"linear\" needs "
                  "'dqn.total_steps' > 0");
    }
  });
}

}  // namespace

void Describe(DqnConfig& c, Schema& s) {
  DescribeBudget(c, s);
  DescribeNetworkAndOptimiser(c, s);
  DescribeReplay(c, s);
  DescribeTargets(c, s);
  DescribeExploration(c, s);
  DescribeEvaluation(c, s);
  DescribeRainbowParts(c, s);
  AddCrossFieldChecks(c, s);
}

}  // namespace qpole
