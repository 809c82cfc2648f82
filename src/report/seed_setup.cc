#include "report/seed_setup.h"

#include <regex>
#include <sstream>
#include <vector>

#include "agents/dqn_config.h"
#include "core/format.h"
#include "core/random.h"
#include "env/cartpole.h"
#include "nn/mlp.h"
#include "report/html.h"

namespace qpole {
namespace {

std::string Esc(std::string_view s) { return HtmlEscape(s); }

}  // namespace

std::string SeedSetupHtml() {
  const CartPoleConfig env;
  const EnvSpec spec = CartPoleSpec();
  const std::string high = "[" + FormatNumber(2 * env.x_threshold) + " inf " +
                           FormatNumber(2 * env.theta_threshold_radians) + " inf]";
  const std::string low = "[" + FormatNumber(-2 * env.x_threshold) + " -inf " +
                          FormatNumber(-2 * env.theta_threshold_radians) + " -inf]";
  std::string h = "<h2 id=\"setup\">The environment and the network</h2>\n";
  h += "<p>The report's Fig. 1 and Fig. 5, from the values qpole runs with.</p>\n";
  h += "<figure id=\"fig-1\"><table>\n";
  auto row = [&](const std::string& name, const std::string& value) {
    h += "<tr><th>" + name + "</th><td>" + value + "</td></tr>\n";
  };
  row("Action Space", "Discrete(" + std::to_string(spec.num_actions) +
                          "): 0 pushes the cart left, 1 right, with " +
                          FormatNumber(env.force_mag) + " N");
  row("Observation Shape", "(" + std::to_string(spec.obs_dim) +
                               ",): cart position, cart velocity, pole angle, pole angular "
                               "velocity");
  row("Observation High", Esc(high));
  row("Observation Low", Esc(low));
  row("Reward", env.sutton_barto_reward ? "0 per step, -1 on termination"
                                        : "+1 per step, the terminating step included");
  row("Episode End", "terminated when |pole angle| &gt; " +
                         FormatNumber(env.theta_threshold_radians) + " rad (12&deg;) or |cart "
                         "position| &gt; " + FormatNumber(env.x_threshold) +
                         "; truncated after " + std::to_string(env.max_episode_steps) + " steps");
  row("Import", "<code>gym.make(\"CartPole-v1\")</code>; in qpole <code>env/cartpole.h</code>, "
                "Gymnasium 1.4.0's CartPole-v1 bit for bit");
  h += "</table><figcaption>Fig. 1. The CartPole environment (observation bounds as Gymnasium's "
       "float32 box holds them, here in double; the report prints 0.42 for the angle's).</figcaption></figure>\n";

  std::vector<int> sizes = {spec.obs_dim};
  for (int64_t n : DqnConfig().hidden) sizes.push_back(static_cast<int>(n));
  sizes.push_back(spec.num_actions);
  Pcg64 rng(0);  // the summary shows no parameter value
  const Mlp<float> net(sizes, InitScheme::kGlorotUniform, rng);
  h += "<figure id=\"fig-5\"><table>\n";
  // The summary's parts: 0 its heading, 1 the layers (between the two rules
  // of '='), 2 the totals. Its columns are separated by 2 or more spaces.
  int part = 0;
  static const std::regex kCell(R"(\S+(?: \S+)*)");
  std::istringstream summary(net.KerasSummary());
  for (std::string line; std::getline(summary, line);) {
    if (line.rfind("==", 0) == 0) {
      ++part;
      continue;
    }
    std::vector<std::string> cells;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), kCell);
         it != std::sregex_iterator(); ++it) {
      cells.push_back(Esc(it->str()));
    }
    if (part == 0 && cells.size() == 3) {
      h += "<tr><th>" + cells[0] + "</th><th>" + cells[1] + "</th><th>" + cells[2] + "</th></tr>\n";
    } else if (part == 1 && cells.size() == 3) {
      h += "<tr><td><code>" + cells[0] + "</code></td><td><code>" + cells[1] +
           "</code></td><td class=\"num\">" + cells[2] + "</td></tr>\n";
    } else if (part == 2 && line.find(':') != std::string::npos) {
      h += "<tr><td colspan=\"3\">" + Esc(line) + "</td></tr>\n";
    }
  }
  h += "</table><figcaption>Fig. 5. The learning network: Keras' <code>model.summary()</code> of "
       "the DQN's network with DqnConfig's defaults (the report's: two hidden layers of 24, "
       "ReLU, Adam, learning rate " + FormatNumber(DqnConfig().learning_rate) +
       ").</figcaption></figure>\n";
  return h;
}

}  // namespace qpole
