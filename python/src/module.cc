// The compiled core of the qpole Python package (python/qpole/): CartPole
// and its batched form, rendering, training runs, policies and studies. The
// pure-Python layer (python/qpole/*.py) gives them the Gymnasium API.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "bindings.h"
#include "core/error.h"

namespace qpole::python {
namespace {

std::atomic<bool> g_stop{false};
std::mutex g_running;

// Copies what is readable from `fd` to sys.stderr. REQUIRES: the GIL.
void Drain(int fd) {
  char buf[4096];
  std::string text;
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  if (text.empty()) return;
  py::object err = py::module_::import("sys").attr("stderr");
  err.attr("write")(py::reinterpret_steal<py::str>(
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "replace")));
  err.attr("flush")();
}

}  // namespace

bool InterruptKeepGoing() { return !g_stop.load(); }

void RunInterruptible(const std::function<void()>& work, bool forward_stderr) {
  std::unique_lock<std::mutex> lock(g_running, std::try_to_lock);
  if (!lock.owns_lock()) throw Error("another qpole training call is running in this process");
  g_stop = false;
  int saved_fd = -1, pipe_fds[2] = {-1, -1};
  if (forward_stderr && ::pipe(pipe_fds) == 0) {
    std::fflush(stderr);
    saved_fd = ::dup(2);
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[1]);
    ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  }
  std::exception_ptr failure;
  std::atomic<bool> done{false};
  bool interrupted = false;
  py::error_already_set* pending = nullptr;
  {
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      {
        py::gil_scoped_release release;
        for (int i = 0; i < 10 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (pipe_fds[0] >= 0) Drain(pipe_fds[0]);
      if (!interrupted && PyErr_CheckSignals() != 0) {
        interrupted = true;
        g_stop = true;
        pending = new py::error_already_set();  // fetches and clears the error
      }
    }
    worker.join();
  }
  if (pipe_fds[0] >= 0) {
    std::fflush(stderr);
    ::dup2(saved_fd, 2);
    ::close(saved_fd);
    Drain(pipe_fds[0]);
    ::close(pipe_fds[0]);
  }
  if (pending) {
    py::error_already_set e = std::move(*pending);
    delete pending;
    throw e;
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace qpole::python

PYBIND11_MODULE(_qpole, m) {
  namespace py = pybind11;
  m.doc() = "qpole's compiled core; use the qpole package.";
  static py::exception<qpole::Error> error(m, "Error", PyExc_ValueError);
  static py::exception<qpole::NumericalError> numerical(m, "NumericalError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const qpole::NumericalError& e) {
      PyErr_SetString(numerical.ptr(), e.what());
    } catch (const qpole::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  qpole::python::BindEnv(m);
  qpole::python::BindRuns(m);
}
