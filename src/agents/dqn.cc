#include "agents/dqn.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/io.h"

namespace qpole {

namespace {
constexpr char kMagic[] = "QPOLEDQN";
// Version 3: self-describing Q-networks (dense or noisy trunk, head, support)
// and the noise streams. Version 2 added per-transition discounts (n-step
// returns) and prioritised replay.
constexpr uint32_t kVersion = 3;

std::unique_ptr<ReplayBuffer> MakeReplay(const DqnConfig& c, int obs_dim) {
  const size_t capacity = static_cast<size_t>(c.buffer_size);
  if (c.replay == "prioritized") {
    return std::make_unique<PrioritizedReplay>(capacity, obs_dim, c.per_alpha,
                                               c.per_epsilon);
  }
  return std::make_unique<UniformReplay>(capacity, obs_dim);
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

LrSchedule MakeLrSchedule(const DqnConfig& c) {
  LrSchedule s;
  s.kind = ParseLrSchedule(c.lr_schedule);
  s.start = c.learning_rate;
  s.end = c.learning_rate_final;
  s.span = c.total_steps;
  return s;
}

Exploration MakeExploration(const DqnConfig& c) {
  if (c.noisy) return Exploration::Noisy();
  return Exploration::EpsilonGreedy(
      c.epsilon_schedule, c.epsilon_start, c.epsilon_min, c.epsilon_decay,
      c.exploration_fraction * static_cast<double>(c.total_steps));
}

// The mean Q-values of the first `acting` networks into q (the first
// network's own values when acting == 1).
void MeanQValues(std::vector<QNetwork>& nets, size_t acting, const Observation& obs,
                 float* q, float* scratch) {
  const std::span<const float> s(obs.data(), obs.size());
  nets[0].QValuesOne(s, q);
  if (acting == 2) {
    nets[1].QValuesOne(s, scratch);
    for (int a = 0; a < nets[0].num_actions(); ++a) q[a] = 0.5f * (q[a] + scratch[a]);
  }
}

// Greedy action of the acting networks with their mean weights; *max_q its
// value when given.
int GreedyOf(std::vector<QNetwork>& nets, size_t acting, const Observation& obs,
             double* max_q) {
  float q[64], scratch[64];
  QPOLE_CHECK(nets[0].num_actions() <= 64);
  for (size_t k = 0; k < acting; ++k) nets[k].UseMeanWeights();
  MeanQValues(nets, acting, obs, q, scratch);
  const int a = FirstArgmax(q, nets[0].num_actions());
  if (max_q) *max_q = q[a];
  return a;
}
}  // namespace

QNetworkSpec MakeQNetworkSpec(const DqnConfig& c, const EnvSpec& env) {
  QNetworkSpec s;
  s.trunk = {env.obs_dim};
  for (int64_t h : c.hidden) s.trunk.push_back(static_cast<int>(h));
  s.head.num_actions = env.num_actions;
  s.head.num_atoms = c.distributional ? static_cast<int>(c.num_atoms) : 1;
  s.head.dueling = c.dueling;
  if (c.distributional) {
    s.support = {static_cast<int>(c.num_atoms), c.v_min, c.v_max};
  } else {
    s.support = {};
  }
  s.noisy = c.noisy;
  s.noisy_sigma0 = c.noisy ? c.noisy_sigma0 : 0.5;
  return s;
}

DqnTrainer::DqnTrainer(const DqnConfig& config, const CartPoleConfig& env_config,
                       uint64_t seed)
    : config_(config),
      rule_(TargetRule::Parse(config.target, config.double_q)),
      env_config_(env_config),
      env_(env_config),
      spec_(MakeQNetworkSpec(config, CartPoleSpec())),
      replay_(MakeReplay(config, CartPoleSpec().obs_dim)),
      nstep_(static_cast<int>(config.n_step), config.gamma),
      explore_(MakeStream(seed, Stream::kExploration)),
      replay_rng_(MakeStream(seed, Stream::kReplay)),
      agent_rng_(MakeStream(seed, Stream::kAgent)),
      env_seed_(MakeStream(seed, Stream::kEnvReset).NextUint64()),
      loss_kind_(config.loss == "mse" ? LossKind::kMse : LossKind::kHuber),
      loss_denominator_(config.loss_normalization == "keras"
                            ? KerasFullOutputDenominator(
                                  static_cast<int>(config.batch_size),
                                  CartPoleSpec().num_actions)
                            : static_cast<double>(config.batch_size)),
      exploration_(MakeExploration(config)),
      lr_schedule_(MakeLrSchedule(config)) {
  const InitScheme init = ParseInitScheme(config.init);
  Pcg64 init0 = MakeStream(seed, Stream::kNetworkInit, 0);
  nets_.emplace_back(spec_, init, init0);
  if (rule_.symmetric()) {
    Pcg64 init1 = MakeStream(seed, Stream::kNetworkInit, 1);
    nets_.emplace_back(spec_, init, init1);
  } else if (rule_.target != TargetKind::kOnline) {
    nets_.push_back(nets_[0]);  // the target network starts as a copy
  }
  for (size_t i = 0; i < rule_.num_trained(); ++i) {
    optimizers_.push_back(MakeOptimizer(config, nets_[i].num_parameters()));
  }
  for (size_t i = 0; i < nets_.size(); ++i) {
    noise_rngs_.push_back(MakeStream(seed, Stream::kNoise, i));
  }
  act_q_.resize(static_cast<size_t>(spec_.head.num_actions));
  act_q2_.resize(act_q_.size());
  batch_.Resize(static_cast<int>(config.batch_size), CartPoleSpec().obs_dim);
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

int DqnTrainer::Act(const Observation& obs, double* max_q) {
  const size_t acting = rule_.num_acting();
  const int na = spec_.head.num_actions;
  // Noisy networks: fresh noise for every acting step.
  for (size_t k = 0; k < acting; ++k) nets_[k].ResampleNoise(noise_rngs_[k]);
  MeanQValues(nets_, acting, obs, act_q_.data(), act_q2_.data());
  // Every value is checked: the max alone would hide a NaN (NaN compares
  // false).
  for (int a = 0; a < na; ++a) {
    if (!std::isfinite(act_q_[static_cast<size_t>(a)])) {
      throw NumericalError("env step " + std::to_string(total_steps_ + 1) +
                           ": a Q-value of the online network is " +
                           FormatNumber(act_q_[static_cast<size_t>(a)]) + " (action " +
                           std::to_string(a) + ")");
    }
  }
  int a = FirstArgmax(act_q_.data(), na);
  *max_q = act_q_[static_cast<size_t>(a)];
  if (!exploration_.noisy() && explore_.NextDouble() < exploration_.epsilon()) {
    a = static_cast<int>(explore_.UniformInt(static_cast<uint64_t>(na)));
  }
  return a;
}

int DqnTrainer::GreedyAction(const Observation& obs) {
  return GreedyOf(nets_, rule_.num_acting(), obs, nullptr);
}

int DqnTrainer::BestGreedyAction(const Observation& obs) {
  if (!best_) return GreedyAction(obs);
  return GreedyOf(*best_, best_->size(), obs, nullptr);
}

std::vector<std::pair<std::string, double>> DqnTrainer::SummaryMetrics() {
  CartPoleConfig ec = env_config_;
  if (ec.max_episode_steps == 0) ec.max_episode_steps = 500;
  CartPole env(ec);
  const size_t acting = rule_.num_acting();
  double q_sum = 0, g_sum = 0, q_start = 0, g_start = 0;
  int64_t n = 0;
  std::vector<double> q, r;
  for (int64_t e = 0; e < config_.eval_episodes; ++e) {
    Observation obs = e == 0 ? env.Reset(static_cast<uint64_t>(config_.eval_seed)) : env.Reset();
    q.clear();
    r.clear();
    while (true) {
      double max_q = 0;
      const int a = GreedyOf(nets_, acting, obs, &max_q);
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
    // The target this agent trained on: its own formula's.
    m.emplace_back("trained_target_mean",
                   (config_.double_q == "none" ? sum_dqn_target_ : sum_double_target_) / u);
  }
  return m;
}

void DqnTrainer::Update() {
  const DqnConfig& c = config_;
  // 1. A batch with importance weights (1 for uniform replay).
  replay_->set_beta(PerBeta());
  replay_->Sample(static_cast<int>(c.batch_size), replay_rng_, &batch_);
  // 2. Learner and evaluator by the target rule; the symmetric form flips a
  //    coin for which of its two networks learns.
  size_t x = 0;
  if (rule_.symmetric()) x = agent_rng_.NextDouble() < 0.5 ? 0 : 1;
  const size_t e = nets_.size() == 1 ? x : rule_.symmetric() ? 1 - x : 1;
  UpdateNets nets{&nets_[x], &nets_[e], rule_.double_q != DoubleKind::kNone};
  // 3. Noisy networks: fresh noise, the learner's and the evaluator's apart.
  nets_[x].ResampleNoise(noise_rngs_[x]);
  if (e != x) nets_[e].ResampleNoise(noise_rngs_[e]);
  // 4. The loss of the loss family, its gradient and per-sample priorities.
  const double loss =
      spec_.distributional()
          ? CategoricalLoss(batch_, nets, &scratch_)
          : ExpectedTdLoss(batch_, nets, loss_kind_, loss_denominator_, c.log_targets,
                           &scratch_);
  if (!std::isfinite(loss)) {
    bool targets_finite = true;
    for (Eigen::Index i = 0; i < scratch_.y.size(); ++i) {
      targets_finite = targets_finite && std::isfinite(scratch_.y(i));
    }
    throw NumericalError("env step " + std::to_string(total_steps_) + ", update " +
                         std::to_string(updates_ + 1) + ": the loss is " + FormatNumber(loss) +
                         (targets_finite ? "" : " (the TD targets are not finite)"));
  }
  if (c.log_targets) {
    const Eigen::VectorXf& dqn = nets.double_q ? scratch_.y_alt : scratch_.y;
    const Eigen::VectorXf& ddqn = nets.double_q ? scratch_.y : scratch_.y_alt;
    const float dqn_mean = LoggedBatchMean(dqn), ddqn_mean = LoggedBatchMean(ddqn);
    sum_dqn_target_ += dqn_mean;
    sum_double_target_ += ddqn_mean;
    targets_csv_ += std::to_string(updates_ + 1) + "," + std::to_string(total_steps_) +
                    "," + FormatNumber(dqn_mean) + "," + FormatNumber(ddqn_mean) + "\n";
  }
  // 5. New priorities (a no-op for uniform replay), then the step.
  const size_t b = static_cast<size_t>(c.batch_size);
  replay_->UpdatePriorities(batch_.indices,
                            std::span<const float>(scratch_.priority.data(), b));
  nets_[x].Backward(scratch_.grad_out);
  if (c.max_grad_norm > 0) ClipGradientNorm<float>(nets_[x].gradients(), c.max_grad_norm);
  if (lr_schedule_.kind != LrScheduleKind::kConstant) {
    optimizers_[x]->set_learning_rate(lr_schedule_.At(total_steps_));
  }
  optimizers_[x]->Step(nets_[x].parameters(), nets_[x].gradients());
  if (rule_.target == TargetKind::kSoft) {
    nets_[1].SoftUpdateFrom(nets_[0], static_cast<float>(c.tau));
  }
  ++updates_;
  ++ep_updates_;
  ep_loss_ += loss;
  ep_target_ += LoggedBatchMean(scratch_.y);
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
    const size_t acting = rule_.num_acting();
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
  for (const NStepTransition<Observation>& t : completed_) {
    replay_->Add(t.obs, t.action, static_cast<float>(t.ret), t.next_obs, t.done,
                 t.discount);
  }
}

double DqnTrainer::PerBeta() const {
  const DqnConfig& c = config_;
  // With a step budget, beta reaches 1 at the last step; with only an
  // episode budget, episodes_done / (episodes - 1) makes the last episode's
  // beta 1 (within an episode beta is constant).
  double f = 1.0;
  if (c.total_steps > 0) {
    f = static_cast<double>(total_steps_) / static_cast<double>(c.total_steps);
  } else if (c.episodes > 1) {
    f = static_cast<double>(episodes_done_) / static_cast<double>(c.episodes - 1);
  }
  return c.per_beta_start + std::min(1.0, f) * (1.0 - c.per_beta_start);
}

EpisodeStats DqnTrainer::RunEpisode() {
  QPOLE_CHECK(!Finished());
  const DqnConfig& c = config_;
  EpisodeStats st;
  st.episode = episodes_done_;
  st.epsilon = exploration_.epsilon();
  ep_loss_ = ep_target_ = 0;
  ep_updates_ = 0;
  double sum_max_q = 0;
  Observation obs = episodes_done_ == 0 ? env_.Reset(env_seed_) : env_.Reset();
  while (true) {
    double max_q = 0;
    const int action = Act(obs, &max_q);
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
      exploration_.AfterUpdateRound();
    }
    if (rule_.target == TargetKind::kHard && total_steps_ % c.target_update_interval == 0) {
      nets_[1].CopyParametersFrom(nets_[0]);
    }
    exploration_.AfterStep(total_steps_);
    if (c.eval_every > 0 && total_steps_ % c.eval_every == 0) Evaluate();
    if (step.terminated || step.truncated) {
      st.terminated = step.terminated;
      st.truncated = step.truncated;
      break;
    }
    if (stop_) {
      // The evaluation at this step reached stop_at_eval_return: training
      // ends here, not at the episode's end. The open n-step windows are
      // never stored (nothing trains on them any more).
      nstep_.Clear();
      st.unfinished = true;
      break;
    }
    obs = step.obs;
  }
  if (!st.unfinished) {
    exploration_.AfterEpisode();
    ++episodes_done_;
  }
  st.total_steps = total_steps_;
  const double nu = static_cast<double>(std::max<int64_t>(ep_updates_, 1));
  st.extra = {static_cast<double>(ep_updates_), ep_updates_ ? ep_loss_ / nu : 0.0,
              ep_updates_ ? ep_target_ / nu : 0.0,
              sum_max_q / static_cast<double>(st.length)};
  return st;
}

std::string DqnTrainer::Describe() const {
  const std::string target = config_.target;
  std::string variant =
      rule_.symmetric() ? "Double DQN, symmetric (two networks switching roles)"
      : rule_.double_q == DoubleKind::kTarget ? "Double DQN with a " + target + " target network"
      : rule_.target == TargetKind::kOnline   ? "DQN, targets from the online network"
                                              : "DQN with a " + target + " target network";
  if (config_.replay == "prioritized") variant += ", prioritized replay (Schaul et al. 2016)";
  if (config_.n_step > 1) variant += ", " + std::to_string(config_.n_step) + "-step returns";
  if (config_.dueling) variant += ", dueling (Wang et al. 2016)";
  if (config_.noisy) variant += ", noisy nets (Fortunato et al. 2018)";
  if (config_.distributional) variant += ", C51 (Bellemare et al. 2017)";
  return variant + "\n" + nets_[0].Summary();
}

std::vector<std::pair<std::string, std::string>> DqnTrainer::LogFiles() const {
  std::vector<std::pair<std::string, std::string>> files;
  if (config_.eval_every > 0) {
    std::string csv = "env_steps,episodes,eval_mean,eval_std\n";
    for (const EvalPoint& e : evals_) {
      csv += std::to_string(e.env_steps) + "," + std::to_string(e.episodes) + "," +
             FormatNumber(e.mean) + "," + FormatNumber(e.std) + "\n";
    }
    files.emplace_back("eval.csv", csv);
  }
  if (config_.log_targets) files.emplace_back("targets.csv", targets_csv_);
  return files;
}

void DqnTrainer::SaveCheckpoint(const std::filesystem::path& path) const {
  // Checkpoints fall between episodes, where the n-step window has been
  // flushed: it holds no state to save. Noise is redrawn before every use,
  // so only the noise streams are saved.
  QPOLE_CHECK(nstep_.empty());
  BinaryWriter w;
  w.Put<uint32_t>(static_cast<uint32_t>(rule_.num_acting()));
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
  w.Put<double>(exploration_.epsilon());
  w.Put<uint8_t>(stop_);
  w.Put<double>(best_score_);
  w.Put<uint64_t>(env_seed_);
  w.Put(explore_.GetState());
  w.Put(replay_rng_.GetState());
  w.Put(agent_rng_.GetState());
  w.Put(env_.rng_state());
  w.Put<uint32_t>(static_cast<uint32_t>(noise_rngs_.size()));
  for (const Pcg64& g : noise_rngs_) w.Put(g.GetState());
  w.PutVector(evals_);
  w.PutString(targets_csv_);
  w.Put<double>(sum_dqn_target_);
  w.Put<double>(sum_double_target_);
  WriteChecksummedFile(path, std::string_view(kMagic, 8), kVersion, w.buffer());
}

namespace {
struct PolicyNets {
  uint32_t acting;
  std::vector<QNetwork> nets;
  std::optional<std::vector<QNetwork>> best;
};

std::vector<QNetwork> ReadNets(BinaryReader& r) {
  uint32_t n = r.Get<uint32_t>();
  if (n < 1 || n > 2) throw Error(r.what() + ": corrupt (network count)");
  std::vector<QNetwork> nets;
  for (uint32_t i = 0; i < n; ++i) nets.push_back(QNetwork::Load(r));
  for (const QNetwork& q : nets) {
    if (!(q.spec() == nets[0].spec())) throw Error(r.what() + ": corrupt (network specs)");
  }
  // The networks must fit CartPole: acting reads obs_dim inputs and writes
  // num_actions values.
  const EnvSpec env = CartPoleSpec();
  const QNetworkSpec& spec = nets[0].spec();
  if (spec.trunk.empty() || spec.trunk.front() != env.obs_dim ||
      spec.head.num_actions != env.num_actions) {
    throw Error(r.what() + ": corrupt (the network does not fit CartPole: " +
                std::to_string(spec.trunk.empty() ? 0 : spec.trunk.front()) + " inputs, " +
                std::to_string(spec.head.num_actions) + " actions; expected " +
                std::to_string(env.obs_dim) + " and " + std::to_string(env.num_actions) + ")");
  }
  return nets;
}

PolicyNets ReadPolicy(BinaryReader& r) {
  PolicyNets p;
  p.acting = r.Get<uint32_t>();
  if (p.acting < 1 || p.acting > 2) throw Error(r.what() + ": corrupt (acting networks)");
  p.nets = ReadNets(r);
  if (p.nets.size() < p.acting) throw Error(r.what() + ": corrupt (network count)");
  if (r.Get<uint8_t>()) {
    p.best = ReadNets(r);
    if (p.best->size() != p.acting || !(p.best->at(0).spec() == p.nets[0].spec())) {
      throw Error(r.what() + ": corrupt (kept networks)");
    }
  }
  return p;
}

// The acting networks of a checkpoint with their mean weights: Q is the mean
// over the acting networks, as during training.
class DqnPolicy : public Policy {
 public:
  DqnPolicy(std::vector<QNetwork> nets, size_t acting, std::string which)
      : nets_(std::move(nets)), acting_(acting), which_(std::move(which)) {
    for (QNetwork& n : nets_) n.UseMeanWeights();
    q_.resize(static_cast<size_t>(num_actions()));
    scratch_.resize(q_.size());
  }
  int num_actions() const override { return nets_[0].num_actions(); }
  int Act(const Observation& obs) override {
    MeanQValues(nets_, acting_, obs, q_.data(), scratch_.data());
    return FirstArgmax(q_.data(), num_actions());
  }
  void QValues(const Observation& obs, double* q) override {
    MeanQValues(nets_, acting_, obs, q_.data(), scratch_.data());
    for (int a = 0; a < num_actions(); ++a) q[a] = q_[static_cast<size_t>(a)];
  }
  std::string which() const override { return which_; }

 private:
  std::vector<QNetwork> nets_;
  size_t acting_;
  std::string which_;
  std::vector<float> q_, scratch_;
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
  if (p.nets.size() != t->nets_.size() || !(p.nets[0].spec() == t->spec_) ||
      p.acting != t->rule_.num_acting()) {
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
  t->exploration_.set_epsilon(r.Get<double>());
  t->stop_ = r.Get<uint8_t>() != 0;
  t->best_score_ = r.Get<double>();
  t->env_seed_ = r.Get<uint64_t>();
  t->explore_.SetState(r.Get<Pcg64::State>());
  t->replay_rng_.SetState(r.Get<Pcg64::State>());
  t->agent_rng_.SetState(r.Get<Pcg64::State>());
  t->env_.set_rng_state(r.Get<Pcg64::State>());
  if (r.Get<uint32_t>() != t->noise_rngs_.size()) {
    throw Error(r.what() + ": corrupt (noise streams)");
  }
  for (Pcg64& g : t->noise_rngs_) g.SetState(r.Get<Pcg64::State>());
  t->evals_ = r.GetVector<EvalPoint>();
  t->targets_csv_ = r.GetString();
  t->sum_dqn_target_ = r.Get<double>();
  t->sum_double_target_ = r.Get<double>();
  if (!r.AtEnd()) throw Error(r.what() + ": corrupt (trailing data)");
  return t;
}

}  // namespace qpole
