// Ctrl-C for every command: SIGINT and SIGTERM ask the running job to stop
// after its current episodes (it writes checkpoints, and a rerun of the same
// command continues).
#ifndef QPOLE_CLI_INTERRUPT_H_
#define QPOLE_CLI_INTERRUPT_H_

namespace qpole {

// Installs the handlers and returns the keep_going callback that jobs poll:
// true until a signal arrived.
bool (*StopOnSignal())();

}  // namespace qpole

#endif  // QPOLE_CLI_INTERRUPT_H_
