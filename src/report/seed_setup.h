// The seed report's Fig. 1 (the environment) and Fig. 5 (the network) as
// qpole has them, for the seed reproduction's page (report/study_report.h).
#ifndef QPOLE_REPORT_SEED_SETUP_H_
#define QPOLE_REPORT_SEED_SETUP_H_

#include <string>

namespace qpole {

// An HTML section of two tables: CartPole-v1's spaces, reward and episode
// end from env/cartpole.h's defaults (Fig. 1), and the Keras summary
// (nn/mlp.h) of the network that DqnConfig's defaults, the report's, build
// (Fig. 5).
std::string SeedSetupHtml();

}  // namespace qpole

#endif  // QPOLE_REPORT_SEED_SETUP_H_
