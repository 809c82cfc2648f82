// CartPole as gymnasium/envs/classic_control/cartpole.py (Gymnasium 1.4.0)
// computes it. Every expression below keeps Gymnasium's operand order; this
// file must be compiled with -ffp-contract=off (src/env/CMakeLists.txt sets
// it on the target) and never with -ffast-math.
#include "env/cartpole.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace qpole {
namespace {

// Default generator before the first seeded reset. Gymnasium seeds it from OS
// entropy; qpole uses seed 0 so that an unseeded Reset() is reproducible.
constexpr uint64_t kDefaultResetSeed = 0;

std::string Describe(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void RequirePositive(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw Error("cartpole config: " + std::string(name) + " = " +
                Describe(value) + ", must be finite and > 0");
  }
}

void RequireFinite(const char* name, double value) {
  if (!std::isfinite(value)) {
    throw Error("cartpole config: " + std::string(name) + " = " +
                Describe(value) + ", must be finite");
  }
}

}  // namespace

void Validate(const CartPoleConfig& c) {
  RequirePositive("gravity", c.gravity);
  RequirePositive("masscart", c.masscart);
  RequirePositive("masspole", c.masspole);
  RequirePositive("length", c.length);
  RequirePositive("force_mag", c.force_mag);
  RequirePositive("tau", c.tau);
  RequirePositive("theta_threshold_radians", c.theta_threshold_radians);
  RequirePositive("x_threshold", c.x_threshold);
  RequireFinite("reset_low", c.reset_low);
  RequireFinite("reset_high", c.reset_high);
  if (!(c.reset_low < c.reset_high)) {
    throw Error("cartpole config: reset_low = " + Describe(c.reset_low) +
                " and reset_high = " + Describe(c.reset_high) +
                ", must satisfy reset_low < reset_high");
  }
  if (!std::isfinite(c.reset_high - c.reset_low)) {
    // numpy's uniform() raises OverflowError for an infinite range.
    throw Error("cartpole config: reset_high - reset_low = " +
                Describe(c.reset_high - c.reset_low) + ", must be finite");
  }
  if (c.max_episode_steps < 0) {
    throw Error("cartpole config: max_episode_steps = " +
                std::to_string(c.max_episode_steps) +
                ", must be >= 0 (0 = no time limit)");
  }
  if (c.integrator != Integrator::kEuler &&
      c.integrator != Integrator::kSemiImplicitEuler) {
    throw Error("cartpole config: integrator = " +
                std::to_string(static_cast<int>(c.integrator)) +
                ", must be euler or semi-implicit euler");
  }
}

CartPole::CartPole(const CartPoleConfig& config)
    : config_(config),
      total_mass_(0.0),
      polemass_length_(0.0),
      rng_(SeedSequence(kDefaultResetSeed)) {
  Validate(config_);
  // Gymnasium: self.total_mass = self.masspole + self.masscart,
  //            self.polemass_length = self.masspole * self.length.
  total_mass_ = config_.masspole + config_.masscart;
  polemass_length_ = config_.masspole * config_.length;
}

Observation CartPole::Reset(uint64_t seed) {
  // Env.reset(seed=seed) -> seeding.np_random(seed):
  // Generator(PCG64(SeedSequence(seed))).
  rng_ = Pcg64(SeedSequence(seed));
  return Reset();
}

Observation CartPole::Reset() {
  return Reset(config_.reset_low, config_.reset_high);
}

Observation CartPole::Reset(double low, double high) {
  QPOLE_CHECK(std::isfinite(low) && std::isfinite(high) &&
              std::isfinite(high - low) && low <= high);
  // self.state = self.np_random.uniform(low=low, high=high, size=(4,))
  for (double& v : state_) v = rng_.Uniform(low, high);
  steps_beyond_terminated_.reset();
  elapsed_steps_ = 0;  // TimeLimit.reset
  return {static_cast<float>(state_[0]), static_cast<float>(state_[1]),
          static_cast<float>(state_[2]), static_cast<float>(state_[3])};
}

void CartPole::set_episode_counters(
    int64_t elapsed_steps, std::optional<int64_t> steps_beyond_terminated) {
  QPOLE_CHECK_GE(elapsed_steps, int64_t{0});
  elapsed_steps_ = elapsed_steps;
  steps_beyond_terminated_ = steps_beyond_terminated;
}

void CartPole::CosSin(double theta, double* costheta, double* sintheta) {
  *costheta = std::cos(theta);
  *sintheta = std::sin(theta);
}

StepResult CartPole::Step(int action) {
  double costheta, sintheta;
  CosSin(state_[2], &costheta, &sintheta);
  return Step(action, costheta, sintheta);
}

StepResult CartPole::Step(int action, double costheta, double sintheta) {
  QPOLE_CHECK(action == 0 || action == 1);
  double x = state_[0];
  double x_dot = state_[1];
  double theta = state_[2];
  double theta_dot = state_[3];
  const double force = action == 1 ? config_.force_mag : -config_.force_mag;

  // temp = (force + polemass_length * np.square(theta_dot) * sintheta)
  //        / total_mass
  const double theta_dot_sq = theta_dot * theta_dot;
  const double temp =
      (force + polemass_length_ * theta_dot_sq * sintheta) / total_mass_;
  // thetaacc = (gravity * sintheta - costheta * temp) / (length * (4.0 / 3.0
  //            - masspole * np.square(costheta) / total_mass))
  const double costheta_sq = costheta * costheta;
  const double thetaacc =
      (config_.gravity * sintheta - costheta * temp) /
      (config_.length *
       (4.0 / 3.0 - config_.masspole * costheta_sq / total_mass_));
  // xacc = temp - polemass_length * thetaacc * costheta / total_mass
  const double xacc =
      temp - polemass_length_ * thetaacc * costheta / total_mass_;

  const double tau = config_.tau;
  if (config_.integrator == Integrator::kEuler) {
    x = x + tau * x_dot;
    x_dot = x_dot + tau * xacc;
    theta = theta + tau * theta_dot;
    theta_dot = theta_dot + tau * thetaacc;
  } else {  // semi-implicit euler
    x_dot = x_dot + tau * xacc;
    x = x + tau * x_dot;
    theta_dot = theta_dot + tau * thetaacc;
    theta = theta + tau * theta_dot;
  }
  state_ = {x, x_dot, theta, theta_dot};

  StepResult result;
  result.terminated = x < -config_.x_threshold || x > config_.x_threshold ||
                      theta < -config_.theta_threshold_radians ||
                      theta > config_.theta_threshold_radians;
  const bool sutton_barto = config_.sutton_barto_reward;
  if (!result.terminated) {
    result.reward = sutton_barto ? 0.0 : 1.0;
  } else if (!steps_beyond_terminated_.has_value()) {
    steps_beyond_terminated_ = 0;
    result.reward = sutton_barto ? -1.0 : 1.0;
  } else {
    // Gymnasium logs a warning here: stepping after termination.
    ++*steps_beyond_terminated_;
    result.reward = sutton_barto ? -1.0 : 0.0;
  }

  // TimeLimit: truncated once elapsed_steps >= max_episode_steps.
  ++elapsed_steps_;
  result.truncated = config_.max_episode_steps > 0 &&
                     elapsed_steps_ >= config_.max_episode_steps;

  result.obs = {static_cast<float>(x), static_cast<float>(x_dot),
                static_cast<float>(theta), static_cast<float>(theta_dot)};
  return result;
}

}  // namespace qpole
