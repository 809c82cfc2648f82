#include "cli/interrupt.h"

#include <atomic>
#include <csignal>

namespace qpole {
namespace {

std::atomic<bool> interrupted{false};
void OnSignal(int) { interrupted = true; }
bool KeepGoing() { return !interrupted; }

}  // namespace

bool (*StopOnSignal())() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return KeepGoing;
}

}  // namespace qpole
