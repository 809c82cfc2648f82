#include "tabular/q_learning.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/io.h"

namespace qpole {

namespace {
constexpr char kMagic[] = "QPOLETAB";
constexpr uint32_t kVersion = 1;

std::string ListText(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatDouble(v[i]);
  return s + "]";
}
}  // namespace

void Describe(TabularConfig& c, Schema& s) {
  s.AddInt("tabular.episodes", &c.episodes, Range::AtLeast(1),
           "training episodes");
  s.AddDouble("tabular.alpha", &c.alpha, Range::LeftOpen(0, 1),
              "learning rate alpha of the Q update");
  s.AddDouble("tabular.gamma", &c.gamma, Range::Closed(0, 1), "discount factor");
  s.AddDouble("tabular.epsilon_start", &c.epsilon_start, Range::Closed(0, 1),
              "exploration rate of the first episode");
  s.AddDouble("tabular.epsilon_decay", &c.epsilon_decay, Range::AtLeast(0),
              "subtracted from epsilon after each episode (linear decay)");
  s.AddDouble("tabular.epsilon_min", &c.epsilon_min, Range::Closed(0, 1),
              "floor of the exploration rate");
  s.AddIntList("tabular.bins", &c.bins, Range::Closed(1, 100000), 4, 4,
               "bins per observation dimension (x, x_dot, theta, theta_dot)");
  s.AddDoubleList("tabular.lows", &c.lows, Range::Any(), 4, 4,
                  "lower bound of the binned range per dimension");
  s.AddDoubleList("tabular.highs", &c.highs, Range::Any(), 4, 4,
                  "upper bound of the binned range per dimension");
  s.AddDouble("tabular.q_init_low", &c.q_init_low, Range::Any(),
              "Q-table initialised uniform in [q_init_low, q_init_high)");
  s.AddDouble("tabular.q_init_high", &c.q_init_high, Range::Any(),
              "see q_init_low");
  s.AddDouble("tabular.penalty", &c.penalty, Range::Any(),
              "reward replacing the last one when an episode terminates early");
  s.AddDouble("tabular.penalty_threshold", &c.penalty_threshold,
              Range::AtLeast(0),
              "an episode terminating after fewer steps than this is penalised "
              "(0 disables the penalty, in both reward schemes)");
  s.AddCheck([&c] {
    for (int d = 0; d < 4; ++d) {
      if (!(c.lows[d] < c.highs[d])) {
        throw Error("config keys 'tabular.lows' = " + ListText(c.lows) +
                    " and 'tabular.highs' = " + ListText(c.highs) +
                    ": each low must be below its high (dimension " +
                    std::to_string(d) + ")");
      }
    }
    int64_t cells = 1;
    for (int64_t b : c.bins) {
      if (cells > (int64_t{1} << 31) / b) {
        throw Error("config key 'tabular.bins': the table would have more than "
                    "2^31 cells; use fewer bins");
      }
      cells *= b;
    }
    if (c.epsilon_min > c.epsilon_start) {
      throw Error("config key 'tabular.epsilon_min' = " +
                  FormatDouble(c.epsilon_min) +
                  " must not exceed 'tabular.epsilon_start' = " +
                  FormatDouble(c.epsilon_start));
    }
    if (!(c.q_init_low <= c.q_init_high)) {
      throw Error("config key 'tabular.q_init_low' = " +
                  FormatDouble(c.q_init_low) +
                  " must not exceed 'tabular.q_init_high' = " +
                  FormatDouble(c.q_init_high));
    }
    if (!std::isfinite(c.q_init_high - c.q_init_low)) {
      throw Error("config keys 'tabular.q_init_low' = " +
                  FormatDouble(c.q_init_low) + " and 'tabular.q_init_high' = " +
                  FormatDouble(c.q_init_high) +
                  ": their difference must be a finite number");
    }
  });
}

double TabularEpsilon(const TabularConfig& c, int64_t episode) {
  return std::max(c.epsilon_min,
                  c.epsilon_start - c.epsilon_decay * static_cast<double>(episode));
}

QTable::QTable(const TabularConfig& c)
    : disc_(c.bins, c.lows, c.highs), q_(disc_.num_cells() * 2) {}

TabularTrainer::TabularTrainer(const TabularConfig& config,
                               const CartPoleConfig& env_config, uint64_t seed)
    : config_(config),
      env_(env_config),
      table_(config),
      explore_(MakeStream(seed, Stream::kExploration)),
      env_seed_(MakeStream(seed, Stream::kEnvReset).NextUint64()) {
  Pcg64 init = MakeStream(seed, Stream::kTableInit);
  for (double& q : table_.values()) {
    q = init.Uniform(config.q_init_low, config.q_init_high);
  }
}

std::vector<std::string> TabularTrainer::ExtraColumns() const {
  return {"shaped_return", "mean_abs_td_error"};
}

double TabularTrainer::Progress() const {
  return static_cast<double>(episodes_done_) / static_cast<double>(config_.episodes);
}

EpisodeStats TabularTrainer::RunEpisode() {
  QPOLE_CHECK(!Finished());
  EpisodeStats st;
  st.episode = episodes_done_;
  st.epsilon = TabularEpsilon(config_, episodes_done_);
  Observation obs = episodes_done_ == 0 ? env_.Reset(env_seed_) : env_.Reset();
  int64_t cell = table_.Cell(obs);
  double shaped = 0, abs_td = 0;
  const double alpha = config_.alpha, gamma = config_.gamma;
  while (true) {
    int action = explore_.NextDouble() < st.epsilon
                     ? static_cast<int>(explore_.UniformInt(2))
                     : table_.Greedy(cell);
    StepResult step = env_.Step(action);
    st.ret += step.reward;
    ++st.length;
    const double reward =
        ShapedReward(config_, step.reward, step.terminated, st.length);
    shaped += reward;
    const int64_t next = table_.Cell(step.obs);
    const double* qn = table_.row(next);
    const double target =
        TabularTarget(reward, gamma, std::max(qn[0], qn[1]), step.terminated);
    double& q = table_.row(cell)[action];
    const double td = target - q;
    q += alpha * td;
    if (!std::isfinite(q)) {
      // As DQN does: stop with the last good checkpoint rather than go on
      // learning from inf or NaN.
      throw NumericalError("env step " + std::to_string(total_steps_ + st.length) +
                           " (episode " + std::to_string(episodes_done_ + 1) +
                           "): Q(cell " + std::to_string(cell) + ", action " +
                           std::to_string(action) + ") became " + FormatDouble(q) +
                           " (TD target " + FormatDouble(target) + ")");
    }
    abs_td += std::fabs(td);
    if (step.terminated || step.truncated) {
      st.terminated = step.terminated;
      st.truncated = step.truncated;
      break;
    }
    cell = next;
  }
  total_steps_ += st.length;
  st.total_steps = total_steps_;
  st.extra = {shaped, abs_td / static_cast<double>(st.length)};
  ++episodes_done_;
  return st;
}

std::string TabularTrainer::Describe() const {
  return "Q-table: " + std::to_string(table_.discretiser().num_cells()) +
         " cells x 2 actions (" +
         std::to_string(table_.values().size() * sizeof(double) / 1024) + " KiB)";
}

void TabularTrainer::SaveCheckpoint(const std::filesystem::path& path) const {
  BinaryWriter w;
  w.PutVector(config_.bins);
  w.PutVector(config_.lows);
  w.PutVector(config_.highs);
  w.PutVector(table_.values());
  w.Put<int64_t>(episodes_done_);
  w.Put<int64_t>(total_steps_);
  w.Put<uint64_t>(env_seed_);
  w.Put(explore_.GetState());
  w.Put(env_.rng_state());
  WriteChecksummedFile(path, std::string_view(kMagic, 8), kVersion, w.buffer());
}

namespace {
struct Loaded {
  TabularConfig shape;
  std::vector<double> q;
  int64_t episodes_done, total_steps;
  uint64_t env_seed;
  Pcg64::State explore, env_rng;
};

Loaded Load(const std::filesystem::path& path) {
  std::string payload = ReadChecksummedFile(path, std::string_view(kMagic, 8), kVersion);
  BinaryReader r(payload, "checkpoint '" + path.string() + "'");
  Loaded l;
  l.shape.bins = r.GetVector<int64_t>(4);
  l.shape.lows = r.GetVector<double>(4);
  l.shape.highs = r.GetVector<double>(4);
  if (l.shape.bins.size() != 4 || l.shape.lows.size() != 4 || l.shape.highs.size() != 4) {
    throw Error(r.what() + ": corrupt (discretiser shape)");
  }
  // The limits tabular.bins has as a config key: at most 2^31 cells.
  int64_t cells = 1;
  for (int d = 0; d < 4; ++d) {
    const int64_t b = l.shape.bins[d];
    if (b < 1 || b > 100000 || cells > (int64_t{1} << 31) / b) {
      throw Error(r.what() + ": corrupt (discretiser bins)");
    }
    if (!std::isfinite(l.shape.lows[d]) || !std::isfinite(l.shape.highs[d]) ||
        !(l.shape.lows[d] < l.shape.highs[d])) {
      throw Error(r.what() + ": corrupt (discretiser bounds)");
    }
    cells *= b;
  }
  l.q = r.GetVector<double>(static_cast<uint64_t>(cells) * 2);
  if (static_cast<int64_t>(l.q.size()) != cells * 2) {
    throw Error(r.what() + ": corrupt (table size)");
  }
  for (size_t i = 0; i < l.q.size(); ++i) {
    if (!std::isfinite(l.q[i])) {
      throw Error(r.what() + ": corrupt (Q-value " + std::to_string(i) +
                  " is not finite)");
    }
  }
  l.episodes_done = r.Get<int64_t>();
  l.total_steps = r.Get<int64_t>();
  l.env_seed = r.Get<uint64_t>();
  l.explore = r.Get<Pcg64::State>();
  l.env_rng = r.Get<Pcg64::State>();
  if (!r.AtEnd()) throw Error(r.what() + ": corrupt (trailing data)");
  return l;
}
}  // namespace

QTable LoadTabularPolicy(const std::filesystem::path& checkpoint) {
  Loaded l = Load(checkpoint);
  QTable table(l.shape);
  table.values() = std::move(l.q);
  return table;
}

namespace {
class TabularPolicy : public Policy {
 public:
  explicit TabularPolicy(QTable table) : table_(std::move(table)) {}
  int num_actions() const override { return 2; }
  int Act(const Observation& obs) override { return table_.Greedy(table_.Cell(obs)); }
  void QValues(const Observation& obs, double* q) override {
    const int64_t cell = table_.Cell(obs);
    q[0] = table_.row(cell)[0];
    q[1] = table_.row(cell)[1];
  }
  std::string which() const override { return "final"; }

 private:
  QTable table_;
};
}  // namespace

std::unique_ptr<Policy> LoadTabularGreedyPolicy(const std::filesystem::path& checkpoint) {
  return std::make_unique<TabularPolicy>(LoadTabularPolicy(checkpoint));
}

std::unique_ptr<TabularTrainer> TabularTrainer::Resume(
    const TabularConfig& config, const CartPoleConfig& env_config, uint64_t seed,
    const std::filesystem::path& checkpoint) {
  Loaded l = Load(checkpoint);
  if (l.shape.bins != config.bins || l.shape.lows != config.lows ||
      l.shape.highs != config.highs) {
    throw Error("checkpoint '" + checkpoint.string() +
                "' was made with other tabular.bins/lows/highs than the config");
  }
  auto t = std::make_unique<TabularTrainer>(config, env_config, seed);
  t->table_.values() = std::move(l.q);
  t->episodes_done_ = l.episodes_done;
  t->total_steps_ = l.total_steps;
  t->env_seed_ = l.env_seed;
  t->explore_.SetState(l.explore);
  t->env_.set_rng_state(l.env_rng);
  return t;
}

}  // namespace qpole
