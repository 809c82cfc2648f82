// Shared pieces of the qpole Python module (_qpole): each Bind* function adds
// one concept's classes and functions to the module.
#ifndef QPOLE_PYTHON_BINDINGS_H_
#define QPOLE_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

#include <functional>

namespace qpole::python {

namespace py = pybind11;

void BindEnv(py::module_& m);     // env_bindings.cc: CartPole, VectorCartPole, render
void BindRuns(py::module_& m);    // run_bindings.cc: train, policies, sweeps

// Runs `work` on a C++ thread with the GIL released while the calling thread
// polls for Python signals (Ctrl-C) every 50 ms. On a signal it sets the
// stop flag that InterruptKeepGoing() reads, waits for `work` to finish (it
// writes its checkpoint), and rethrows the Python exception (KeyboardInterrupt).
// An exception thrown by `work` is rethrown in the caller. When
// `forward_stderr`, the C++ side's stderr (fd 2: progress displays) is
// copied to Python's sys.stderr meanwhile (for notebooks, whose sys.stderr
// is not fd 2). REQUIRES: the GIL is held; not reentrant.
void RunInterruptible(const std::function<void()>& work, bool forward_stderr);
// The keep_going callback for RunOptions, SweepOptions, ReproduceOptions:
// false once RunInterruptible saw a signal.
bool InterruptKeepGoing();

}  // namespace qpole::python

#endif  // QPOLE_PYTHON_BINDINGS_H_
