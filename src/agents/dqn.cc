#include "agents/dqn.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/io.h"

namespace qpole {

namespace {
constexpr char kMagic[] = "QPOLEDQN";
// Version 2: the replay buffer stores per-transition discounts (n-step
// returns) and may be a prioritised one.
constexpr uint32_t kVersion = 2;

std::string Num(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

bool Symmetric(const DqnConfig& c) { return c.double_q == "symmetric"; }
}  // namespace

void Describe(DqnConfig& c, Schema& s) {
  s.AddInt("dqn.episodes", &c.episodes, Range::AtLeast(0),
           "training episodes (0: no episode budget)");
  s.AddInt("dqn.total_steps", &c.total_steps, Range::AtLeast(0),
           "training env steps (0: no step budget); training ends at the first "
           "episode boundary past either budget");
  s.AddIntList("dqn.hidden", &c.hidden, Range::Closed(1, 4096), 1, 8,
               "hidden layer widths (ReLU), e.g. [24, 24]");
  s.AddString("dqn.init", &c.init, {"glorot_uniform", "he_uniform", "torch_default"},
              "weight initialisation (Keras' default: glorot_uniform, zero biases)");
  s.AddDouble("dqn.gamma", &c.gamma, Range::Closed(0, 1), "discount factor");
  s.AddDouble("dqn.learning_rate", &c.learning_rate, Range::Above(0),
              "optimiser learning rate");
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
  s.AddInt("dqn.buffer_size", &c.buffer_size, Range::Closed(1, 1 << 30),
           "replay capacity (transitions)");
  s.AddString("dqn.replay", &c.replay, {"uniform", "prioritized"},
              "uniform: sampled uniformly (SB3); prioritized: proportional "
              "prioritised replay with importance weights (Schaul et al. 2016)");
  s.AddDouble("dqn.per_alpha", &c.per_alpha, Range::Closed(0, 1),
              "prioritized replay: priority = (|TD error| + per_epsilon)^per_alpha");
  s.AddDouble("dqn.per_beta_start", &c.per_beta_start, Range::Closed(0, 1),
              "prioritized replay: importance-weight exponent at the start, "
              "annealed linearly to 1 over total_steps (else over episodes)");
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
  s.AddString("dqn.target", &c.target, {"online", "hard", "soft"},
              "bootstrap network: the online network itself (the report's Keras "
              "agent), a target network copied every target_update_interval "
              "steps, or Polyak-averaged with tau");
  s.AddInt("dqn.target_update_interval", &c.target_update_interval,
           Range::AtLeast(1), "env steps between hard target copies");
  s.AddDouble("dqn.tau", &c.tau, Range::LeftOpen(0, 1), "soft target update rate");
  s.AddString("dqn.double_q", &c.double_q, {"none", "target", "symmetric"},
              "none: DQN; target: Double DQN with a target network (van Hasselt "
              "et al. 2016); symmetric: two networks switching roles (the report)");
  s.AddBool("dqn.truncation_as_terminal", &c.truncation_as_terminal,
            "treat time-limit truncation as termination (not bootstrapped)");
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
  s.AddInt("dqn.eval_every", &c.eval_every, Range::AtLeast(0),
           "env steps between greedy evaluations during training (0: none)");
  s.AddInt("dqn.eval_episodes", &c.eval_episodes, Range::AtLeast(1),
           "episodes per evaluation during training");
  s.AddInt("dqn.eval_seed", &c.eval_seed, Range::AtLeast(0),
           "seed of each evaluation's first reset");
  s.AddDouble("dqn.stop_at_eval_return", &c.stop_at_eval_return, Range::AtLeast(0),
              "stop training once an evaluation reaches this mean return (0: never)");
  s.AddBool("dqn.log_targets", &c.log_targets,
            "write targets.csv: per update, the batch mean of the DQN and the "
            "Double DQN target on the same batch");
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
    if (c.epsilon_schedule == "linear" && c.total_steps == 0) {
      throw Error("config key 'dqn.epsilon_schedule' = \"linear\" needs "
                  "'dqn.total_steps' > 0");
    }
  });
}

void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, float gamma, Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    (*y)(i) = rewards(i) + gamma * (1.0f - done(i)) * next_eval.col(i).maxCoeff();
  }
}

void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval, float gamma,
                      Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < next_select.rows(); ++a) {
      if (next_select(a, i) > next_select(best, i)) best = a;
    }
    (*y)(i) = rewards(i) + gamma * (1.0f - done(i)) * next_eval(best, i);
  }
}

void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, const Eigen::VectorXf& discounts,
                Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  QPOLE_CHECK_EQ(discounts.size(), n);
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    (*y)(i) = rewards(i) + discounts(i) * (1.0f - done(i)) * next_eval.col(i).maxCoeff();
  }
}

void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval,
                      const Eigen::VectorXf& discounts, Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  QPOLE_CHECK_EQ(discounts.size(), n);
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < next_select.rows(); ++a) {
      if (next_select(a, i) > next_select(best, i)) best = a;
    }
    (*y)(i) = rewards(i) + discounts(i) * (1.0f - done(i)) * next_eval(best, i);
  }
}

NStepWindow::NStepWindow(int n, double gamma) : n_(n), gamma_(gamma) {
  QPOLE_CHECK_GE(n, 1);
  QPOLE_CHECK(gamma >= 0.0 && gamma <= 1.0);
  steps_.reserve(static_cast<size_t>(n));
}

void NStepWindow::Emit(size_t first, const Observation& next_obs, bool done,
                       std::vector<NStepTransition>* out) const {
  NStepTransition t;
  t.obs = steps_[first].obs;
  t.action = steps_[first].action;
  t.next_obs = next_obs;
  double g = 1.0;
  for (size_t k = first; k < steps_.size(); ++k) {
    t.ret += g * steps_[k].reward;
    g *= gamma_;
  }
  t.steps = static_cast<int>(steps_.size() - first);
  t.done = done;
  t.discount = done ? 0.0f : static_cast<float>(g);
  out->push_back(t);
}

void NStepWindow::Push(const Observation& obs, int action, double reward,
                       const Observation& next_obs, bool last, bool done,
                       std::vector<NStepTransition>* out) {
  steps_.push_back({obs, action, reward});
  if (last) {
    for (size_t first = 0; first < steps_.size(); ++first) {
      Emit(first, next_obs, done, out);
    }
    steps_.clear();
  } else if (steps_.size() == static_cast<size_t>(n_)) {
    // Not the last step, so bootstrapping continues past it.
    Emit(0, next_obs, /*done=*/false, out);
    steps_.erase(steps_.begin());
  }
}

namespace {
std::unique_ptr<ReplayBuffer> MakeReplay(const DqnConfig& c) {
  const size_t capacity = static_cast<size_t>(c.buffer_size);
  if (c.replay == "prioritized") {
    return std::make_unique<PrioritizedReplay>(capacity, 4, c.per_alpha, c.per_epsilon);
  }
  return std::make_unique<UniformReplay>(capacity);
}

std::unique_ptr<Optimizer<float>> MakeOptimizer(const DqnConfig& c, size_t n) {
  if (c.optimizer == "adam") {
    AdamConfig a;
    a.learning_rate = c.learning_rate;
    a.epsilon = c.adam_epsilon;
    a.epsilon_mode = c.adam_mode == "keras" ? AdamEpsilonMode::kKeras
                                            : AdamEpsilonMode::kPyTorch;
    return std::make_unique<Adam<float>>(n, a);
  }
  SgdConfig sc;
  sc.learning_rate = c.learning_rate;
  sc.momentum = c.sgd_momentum;
  return std::make_unique<Sgd<float>>(n, sc);
}

std::vector<int> LayerSizes(const DqnConfig& c) {
  std::vector<int> sizes = {4};
  for (int64_t h : c.hidden) sizes.push_back(static_cast<int>(h));
  sizes.push_back(2);
  return sizes;
}

// argmax of the mean of the acting networks' outputs; ties to action 0.
int ActingArgmax(const std::vector<Mlp<float>>& nets, size_t acting,
                 const Observation& obs, double* max_q) {
  const float* in = obs.data();
  std::span<const float> s(in, 4);
  float q0, q1;
  {
    auto q = nets[0].PredictOne(s);
    q0 = q[0];
    q1 = q[1];
  }
  if (acting == 2) {
    auto q = nets[1].PredictOne(s);
    q0 = 0.5f * (q0 + q[0]);
    q1 = 0.5f * (q1 + q[1]);
  }
  if (max_q) *max_q = std::max(q0, q1);
  return q1 > q0 ? 1 : 0;
}
}  // namespace

DqnTrainer::DqnTrainer(const DqnConfig& config, const CartPoleConfig& env_config,
                       uint64_t seed)
    : config_(config),
      env_config_(env_config),
      env_(env_config),
      replay_(MakeReplay(config)),
      nstep_(static_cast<int>(config.n_step), config.gamma),
      explore_(MakeStream(seed, Stream::kExploration)),
      replay_rng_(MakeStream(seed, Stream::kReplay)),
      agent_rng_(MakeStream(seed, Stream::kAgent)),
      env_seed_(MakeStream(seed, Stream::kEnvReset).NextUint64()),
      loss_kind_(config.loss == "mse" ? LossKind::kMse : LossKind::kHuber),
      loss_denominator_(config.loss_normalization == "keras"
                            ? KerasFullOutputDenominator(
                                  static_cast<int>(config.batch_size), 2)
                            : static_cast<double>(config.batch_size)),
      epsilon_(config.epsilon_start) {
  const InitScheme init = ParseInitScheme(config.init);
  const std::vector<int> sizes = LayerSizes(config);
  Pcg64 init0 = MakeStream(seed, Stream::kNetworkInit, 0);
  nets_.emplace_back(sizes, init, init0);
  if (Symmetric(config)) {
    Pcg64 init1 = MakeStream(seed, Stream::kNetworkInit, 1);
    nets_.emplace_back(sizes, init, init1);
  } else if (config.target != "online") {
    nets_.push_back(nets_[0]);  // the target network starts as a copy
  }
  const size_t trained = Symmetric(config) ? 2 : 1;
  for (size_t i = 0; i < trained; ++i) {
    optimizers_.push_back(MakeOptimizer(config, nets_[i].num_parameters()));
  }
  prioritized_ = dynamic_cast<PrioritizedReplay*>(replay_.get());
  batch_.Resize(static_cast<int>(config.batch_size), 4);
  if (config.log_targets) targets_csv_ = "update,env_steps,dqn_target,double_dqn_target\n";
}

DqnTrainer::~DqnTrainer() = default;

std::vector<std::string> DqnTrainer::ExtraColumns() const {
  return {"updates", "mean_loss", "mean_td_target", "mean_max_q"};
}

bool DqnTrainer::Finished() const {
  return stop_ || (config_.episodes > 0 && episodes_done_ >= config_.episodes) ||
         (config_.total_steps > 0 && total_steps_ >= config_.total_steps);
}

double DqnTrainer::Progress() const {
  if (stop_) return 1.0;
  double p = 0;
  if (config_.episodes > 0) p = std::max(p, double(episodes_done_) / config_.episodes);
  if (config_.total_steps > 0) {
    p = std::max(p, double(total_steps_) / config_.total_steps);
  }
  return std::min(p, 1.0);
}

int DqnTrainer::Act(const Observation& obs, bool greedy, double* max_q) {
  const size_t acting = Symmetric(config_) ? 2 : 1;
  int a = ActingArgmax(nets_, acting, obs, max_q);
  if (!greedy && explore_.NextDouble() < epsilon_) {
    a = static_cast<int>(explore_.UniformInt(2));
  }
  return a;
}

int DqnTrainer::GreedyAction(const Observation& obs) {
  return ActingArgmax(nets_, Symmetric(config_) ? 2 : 1, obs, nullptr);
}

std::vector<std::pair<std::string, double>> DqnTrainer::SummaryMetrics() {
  CartPoleConfig ec = env_config_;
  if (ec.max_episode_steps == 0) ec.max_episode_steps = 500;
  CartPole env(ec);
  const size_t acting = Symmetric(config_) ? 2 : 1;
  double q_sum = 0, g_sum = 0, q_start = 0, g_start = 0;
  int64_t n = 0;
  std::vector<double> q, r;
  for (int64_t e = 0; e < config_.eval_episodes; ++e) {
    Observation obs = e == 0 ? env.Reset(static_cast<uint64_t>(config_.eval_seed)) : env.Reset();
    q.clear();
    r.clear();
    while (true) {
      double max_q = 0;
      const int a = ActingArgmax(nets_, acting, obs, &max_q);
      q.push_back(max_q);  // Q(s, greedy a) = max_a Q(s, a)
      StepResult step = env.Step(a);
      r.push_back(step.reward);
      obs = step.obs;
      if (step.terminated || step.truncated) break;
    }
    double g = 0;
    for (size_t t = r.size(); t-- > 0;) {
      g = r[t] + config_.gamma * g;
      q_sum += q[t];
      g_sum += g;
      if (t == 0) {
        q_start += q[0];
        g_start += g;
      }
    }
    n += static_cast<int64_t>(r.size());
  }
  const double episodes = static_cast<double>(config_.eval_episodes);
  std::vector<std::pair<std::string, double>> m = {
      {"q_estimate", q_sum / n},         {"true_return", g_sum / n},
      {"q_bias", (q_sum - g_sum) / n},   {"q_start", q_start / episodes},
      {"return_start", g_start / episodes}, {"updates", static_cast<double>(updates_)}};
  if (config_.log_targets && updates_ > 0) {
    const double u = static_cast<double>(updates_);
    m.emplace_back("dqn_target_mean", sum_dqn_target_ / u);
    m.emplace_back("double_dqn_target_mean", sum_double_target_ / u);
    m.emplace_back("target_gap", (sum_dqn_target_ - sum_double_target_) / u);
  }
  return m;
}

int DqnTrainer::BestGreedyAction(const Observation& obs) {
  if (!best_) return GreedyAction(obs);
  return ActingArgmax(*best_, best_->size(), obs, nullptr);
}

void DqnTrainer::Update() {
  const DqnConfig& c = config_;
  if (prioritized_) prioritized_->set_beta(PerBeta());
  replay_->Sample(static_cast<int>(c.batch_size), replay_rng_, &batch_);
  const float gamma = static_cast<float>(c.gamma);
  // n_step = 1 keeps the scalar-gamma targets (the stored discounts are all
  // gamma then); n-step transitions carry their own gamma^m.
  const bool per_discount = c.n_step > 1;
  size_t x = 0;
  if (Symmetric(c)) x = agent_rng_.NextDouble() < 0.5 ? 0 : 1;
  Mlp<float>& net = nets_[x];

  // next_a_: the selecting network's values (the trained one); next_b_: the
  // evaluating network's, when it is another network.
  net.Predict(batch_.next_obs, &next_a_);
  const bool other_eval = nets_.size() == 2;
  if (other_eval) nets_[Symmetric(c) ? 1 - x : 1].Predict(batch_.next_obs, &next_b_);
  const Eigen::MatrixXf& eval = other_eval ? next_b_ : next_a_;
  const Eigen::VectorXf& r = batch_.rewards;
  const Eigen::VectorXf& done = batch_.terminated;
  const Eigen::VectorXf& disc = batch_.discounts;
  if (c.double_q == "none") {
    if (per_discount) {
      DqnTargets(r, done, eval, disc, &y_);
    } else {
      DqnTargets(r, done, eval, gamma, &y_);
    }
  } else if (per_discount) {
    DoubleDqnTargets(r, done, next_a_, eval, disc, &y_);
  } else {
    DoubleDqnTargets(r, done, next_a_, eval, gamma, &y_);
  }
  if (c.log_targets) {
    if (c.double_q == "none") {
      if (per_discount) {
        DoubleDqnTargets(r, done, next_a_, eval, disc, &y_alt_);
      } else {
        DoubleDqnTargets(r, done, next_a_, eval, gamma, &y_alt_);
      }
    } else if (per_discount) {
      DqnTargets(r, done, eval, disc, &y_alt_);
    } else {
      DqnTargets(r, done, eval, gamma, &y_alt_);
    }
    const Eigen::VectorXf& dqn = c.double_q == "none" ? y_ : y_alt_;
    const Eigen::VectorXf& ddqn = c.double_q == "none" ? y_alt_ : y_;
    sum_dqn_target_ += dqn.mean();
    sum_double_target_ += ddqn.mean();
    targets_csv_ += std::to_string(updates_ + 1) + "," + std::to_string(total_steps_) +
                    "," + Num(dqn.mean()) + "," + Num(ddqn.mean()) + "\n";
  }

  const Eigen::MatrixXf& q = net.Forward(batch_.obs);
  const size_t b = static_cast<size_t>(c.batch_size);
  chosen_.resize(static_cast<Eigen::Index>(b));
  grad_chosen_.resize(static_cast<Eigen::Index>(b));
  GatherChosen<float>(q, batch_.actions, std::span<float>(chosen_.data(), b));
  const std::span<const float> chosen(chosen_.data(), b), y(y_.data(), b);
  const std::span<float> grad(grad_chosen_.data(), b);
  // Prioritised replay: importance-weighted loss (Schaul et al. 2016,
  // Algorithm 1 line 12); uniform replay: the plain loss.
  const double loss =
      prioritized_ ? ComputeWeightedLoss<float>(
                         loss_kind_, chosen, y,
                         std::span<const float>(batch_.weights.data(), b), grad,
                         loss_denominator_)
                   : ComputeLoss<float>(loss_kind_, chosen, y, grad, loss_denominator_);
  if (!std::isfinite(loss)) {
    throw NumericalError("env step " + std::to_string(total_steps_) + ", update " +
                         std::to_string(updates_ + 1) + ": the loss is " + Num(loss) +
                         (std::isfinite(y_.sum()) ? "" : " (the TD targets are not finite)"));
  }
  ScatterChosen<float>(std::span<const float>(grad_chosen_.data(), b), batch_.actions, 2,
                       &grad_out_);
  if (prioritized_) {
    // New priorities from the TD errors of the batch, before the step
    // (Algorithm 1 lines 11-12).
    td_ = y_ - chosen_;
    prioritized_->UpdatePriorities(batch_.indices,
                                   std::span<const float>(td_.data(), b));
  }
  net.Backward(grad_out_);
  if (c.max_grad_norm > 0) ClipGradientNorm<float>(net.gradients(), c.max_grad_norm);
  optimizers_[x]->Step(net.parameters(), net.gradients());
  if (c.target == "soft") nets_[1].SoftUpdateFrom(nets_[0], static_cast<float>(c.tau));
  ++updates_;
  ++ep_updates_;
  ep_loss_ += loss;
  ep_target_ += y_.mean();
}

void DqnTrainer::Evaluate() {
  CartPoleConfig ec = env_config_;
  if (ec.max_episode_steps == 0) ec.max_episode_steps = 500;
  EvalResult r = EvaluatePolicy(
      [this](const Observation& o) { return GreedyAction(o); }, ec,
      config_.eval_episodes, static_cast<uint64_t>(config_.eval_seed));
  evals_.push_back({total_steps_, episodes_done_, r.mean, r.std});
  if (r.mean > best_score_) {
    best_score_ = r.mean;
    const size_t acting = Symmetric(config_) ? 2 : 1;
    best_.emplace(nets_.begin(), nets_.begin() + static_cast<long>(acting));
  }
  if (config_.stop_at_eval_return > 0 && r.mean >= config_.stop_at_eval_return) {
    stop_ = true;
  }
}

void DqnTrainer::Store(const Observation& obs, int action, const StepResult& step,
                       bool done) {
  if (config_.n_step == 1) {
    replay_->Add(obs, action, static_cast<float>(step.reward), step.obs, done,
                 static_cast<float>(config_.gamma));
    return;
  }
  completed_.clear();
  nstep_.Push(obs, action, step.reward, step.obs, step.terminated || step.truncated,
              done, &completed_);
  for (const NStepTransition& t : completed_) {
    replay_->Add(t.obs, t.action, static_cast<float>(t.ret), t.next_obs, t.done,
                 t.discount);
  }
}

double DqnTrainer::PerBeta() const {
  const DqnConfig& c = config_;
  const double f =
      c.total_steps > 0
          ? static_cast<double>(total_steps_) / static_cast<double>(c.total_steps)
          : static_cast<double>(episodes_done_) / static_cast<double>(c.episodes);
  return c.per_beta_start + std::min(1.0, f) * (1.0 - c.per_beta_start);
}

void DqnTrainer::UpdateEpsilonAfterRound() {
  epsilon_ = std::max(config_.epsilon_min, epsilon_ * config_.epsilon_decay);
}

EpisodeStats DqnTrainer::RunEpisode() {
  QPOLE_CHECK(!Finished());
  const DqnConfig& c = config_;
  EpisodeStats st;
  st.episode = episodes_done_;
  st.epsilon = epsilon_;
  ep_loss_ = ep_target_ = 0;
  ep_updates_ = 0;
  double sum_max_q = 0;
  Observation obs = episodes_done_ == 0 ? env_.Reset(env_seed_) : env_.Reset();
  while (true) {
    double max_q = 0;
    const int action = Act(obs, /*greedy=*/false, &max_q);
    if (!std::isfinite(max_q)) {
      throw NumericalError("env step " + std::to_string(total_steps_ + 1) +
                           ": a Q-value of the online network is " + Num(max_q));
    }
    sum_max_q += max_q;
    StepResult step = env_.Step(action);
    ++total_steps_;
    ++st.length;
    st.ret += step.reward;
    const bool done = StopsBootstrap(step, c.truncation_as_terminal);
    Store(obs, action, step, done);
    if (total_steps_ >= c.learning_starts &&
        replay_->size() >= static_cast<size_t>(c.batch_size) &&
        total_steps_ % c.train_freq == 0) {
      for (int64_t g = 0; g < c.gradient_steps; ++g) Update();
      if (c.epsilon_schedule == "step") UpdateEpsilonAfterRound();
    }
    if (c.target == "hard" && total_steps_ % c.target_update_interval == 0) {
      nets_[1].CopyParametersFrom(nets_[0]);
    }
    if (c.epsilon_schedule == "linear") {
      const double span = c.exploration_fraction * static_cast<double>(c.total_steps);
      const double f = std::min(1.0, static_cast<double>(total_steps_) / span);
      epsilon_ = c.epsilon_start + f * (c.epsilon_min - c.epsilon_start);
    }
    if (c.eval_every > 0 && total_steps_ % c.eval_every == 0) Evaluate();
    if (step.terminated || step.truncated) {
      st.terminated = step.terminated;
      st.truncated = step.truncated;
      break;
    }
    obs = step.obs;
  }
  if (c.epsilon_schedule == "episode") UpdateEpsilonAfterRound();
  ++episodes_done_;
  st.total_steps = total_steps_;
  const double nu = static_cast<double>(std::max<int64_t>(ep_updates_, 1));
  st.extra = {static_cast<double>(ep_updates_), ep_updates_ ? ep_loss_ / nu : 0.0,
              ep_updates_ ? ep_target_ / nu : 0.0,
              sum_max_q / static_cast<double>(st.length)};
  return st;
}

std::string DqnTrainer::Describe() const {
  std::string variant =
      Symmetric(config_) ? "Double DQN, symmetric (two networks switching roles)"
      : config_.double_q == "target" ? "Double DQN with a " + config_.target + " target network"
      : config_.target == "online" ? "DQN, targets from the online network"
                                   : "DQN with a " + config_.target + " target network";
  if (prioritized_) variant += ", prioritized replay (Schaul et al. 2016)";
  if (config_.n_step > 1) variant += ", " + std::to_string(config_.n_step) + "-step returns";
  return variant + "\n" + nets_[0].KerasSummary();
}

std::vector<std::pair<std::string, std::string>> DqnTrainer::LogFiles() const {
  std::vector<std::pair<std::string, std::string>> files;
  if (config_.eval_every > 0) {
    std::string csv = "env_steps,episodes,eval_mean,eval_std\n";
    for (const EvalPoint& e : evals_) {
      csv += std::to_string(e.env_steps) + "," + std::to_string(e.episodes) + "," +
             Num(e.mean) + "," + Num(e.std) + "\n";
    }
    files.emplace_back("eval.csv", csv);
  }
  if (config_.log_targets) files.emplace_back("targets.csv", targets_csv_);
  return files;
}

void DqnTrainer::SaveCheckpoint(const std::filesystem::path& path) const {
  // Checkpoints fall between episodes, where the n-step window has been
  // flushed: it holds no state to save.
  QPOLE_CHECK(nstep_.empty());
  BinaryWriter w;
  w.Put<uint32_t>(Symmetric(config_) ? 2 : 1);  // acting networks
  w.Put<uint32_t>(static_cast<uint32_t>(nets_.size()));
  for (const auto& n : nets_) n.Save(w);
  w.Put<uint8_t>(best_.has_value());
  if (best_) {
    w.Put<uint32_t>(static_cast<uint32_t>(best_->size()));
    for (const auto& n : *best_) n.Save(w);
  }
  w.Put<uint32_t>(static_cast<uint32_t>(optimizers_.size()));
  for (const auto& o : optimizers_) o->Save(w);
  replay_->Save(w);
  w.Put<int64_t>(episodes_done_);
  w.Put<int64_t>(total_steps_);
  w.Put<int64_t>(updates_);
  w.Put<double>(epsilon_);
  w.Put<uint8_t>(stop_);
  w.Put<double>(best_score_);
  w.Put<uint64_t>(env_seed_);
  w.Put(explore_.GetState());
  w.Put(replay_rng_.GetState());
  w.Put(agent_rng_.GetState());
  w.Put(env_.rng_state());
  w.PutVector(evals_);
  w.PutString(targets_csv_);
  w.Put<double>(sum_dqn_target_);
  w.Put<double>(sum_double_target_);
  WriteChecksummedFile(path, std::string_view(kMagic, 8), kVersion, w.buffer());
}

namespace {
struct PolicyNets {
  uint32_t acting;
  std::vector<Mlp<float>> nets;
  std::optional<std::vector<Mlp<float>>> best;
};

std::vector<Mlp<float>> ReadNets(BinaryReader& r) {
  uint32_t n = r.Get<uint32_t>();
  if (n < 1 || n > 2) throw Error(r.what() + ": corrupt (network count)");
  std::vector<Mlp<float>> nets;
  for (uint32_t i = 0; i < n; ++i) nets.push_back(Mlp<float>::Load(r));
  return nets;
}

PolicyNets ReadPolicy(BinaryReader& r) {
  PolicyNets p;
  p.acting = r.Get<uint32_t>();
  if (p.acting < 1 || p.acting > 2) throw Error(r.what() + ": corrupt (acting networks)");
  p.nets = ReadNets(r);
  if (p.nets.size() < p.acting) throw Error(r.what() + ": corrupt (network count)");
  if (r.Get<uint8_t>()) p.best = ReadNets(r);
  return p;
}
}  // namespace

namespace {
// The acting networks of a checkpoint: Q is the mean over the acting
// networks, as during training.
class DqnPolicy : public Policy {
 public:
  DqnPolicy(std::vector<Mlp<float>> nets, size_t acting, std::string which)
      : nets_(std::move(nets)), acting_(acting), which_(std::move(which)) {}
  int num_actions() const override { return 2; }
  int Act(const Observation& obs) override {
    return ActingArgmax(nets_, acting_, obs, nullptr);
  }
  void QValues(const Observation& obs, double* q) override {
    std::span<const float> s(obs.data(), 4);
    float q0, q1;
    {
      auto out = nets_[0].PredictOne(s);
      q0 = out[0];
      q1 = out[1];
    }
    if (acting_ == 2) {
      auto out = nets_[1].PredictOne(s);
      q0 = 0.5f * (q0 + out[0]);
      q1 = 0.5f * (q1 + out[1]);
    }
    q[0] = q0;
    q[1] = q1;
  }
  std::string which() const override { return which_; }

 private:
  std::vector<Mlp<float>> nets_;
  size_t acting_;
  std::string which_;
};
}  // namespace

std::unique_ptr<Policy> LoadDqnPolicy(const std::filesystem::path& checkpoint,
                                      PolicyChoice choice) {
  std::string payload =
      ReadChecksummedFile(checkpoint, std::string_view(kMagic, 8), kVersion);
  BinaryReader r(payload, "checkpoint '" + checkpoint.string() + "'");
  PolicyNets p = ReadPolicy(r);
  const bool best = choice == PolicyChoice::kKept && p.best.has_value();
  return std::make_unique<DqnPolicy>(best ? std::move(*p.best) : std::move(p.nets),
                                     p.acting, best ? "best" : "final");
}

std::unique_ptr<DqnTrainer> DqnTrainer::Resume(const DqnConfig& config,
                                               const CartPoleConfig& env_config,
                                               uint64_t seed,
                                               const std::filesystem::path& checkpoint) {
  auto t = std::make_unique<DqnTrainer>(config, env_config, seed);
  std::string payload =
      ReadChecksummedFile(checkpoint, std::string_view(kMagic, 8), kVersion);
  BinaryReader r(payload, "checkpoint '" + checkpoint.string() + "'");
  PolicyNets p = ReadPolicy(r);
  if (p.nets.size() != t->nets_.size() ||
      p.nets[0].layer_sizes() != t->nets_[0].layer_sizes()) {
    throw Error("checkpoint '" + checkpoint.string() +
                "' was made with another network layout than the config");
  }
  t->nets_ = std::move(p.nets);
  t->best_ = std::move(p.best);
  uint32_t n_opt = r.Get<uint32_t>();
  if (n_opt != t->optimizers_.size()) throw Error(r.what() + ": corrupt (optimizers)");
  for (auto& o : t->optimizers_) o->Load(r);
  t->replay_->Load(r);
  t->episodes_done_ = r.Get<int64_t>();
  t->total_steps_ = r.Get<int64_t>();
  t->updates_ = r.Get<int64_t>();
  t->epsilon_ = r.Get<double>();
  t->stop_ = r.Get<uint8_t>() != 0;
  t->best_score_ = r.Get<double>();
  t->env_seed_ = r.Get<uint64_t>();
  t->explore_.SetState(r.Get<Pcg64::State>());
  t->replay_rng_.SetState(r.Get<Pcg64::State>());
  t->agent_rng_.SetState(r.Get<Pcg64::State>());
  t->env_.set_rng_state(r.Get<Pcg64::State>());
  t->evals_ = r.GetVector<EvalPoint>();
  t->targets_csv_ = r.GetString();
  t->sum_dqn_target_ = r.Get<double>();
  t->sum_double_target_ = r.Get<double>();
  if (!r.AtEnd()) throw Error(r.what() + ": corrupt (trailing data)");
  return t;
}

}  // namespace qpole
