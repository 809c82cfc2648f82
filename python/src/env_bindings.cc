// CartPole and VectorCartPole for Python: the numeric core behind
// qpole.CartPole and qpole.vector.CartPole (python/qpole/env.py, vector.py).
// Arrays are allocated once per call and written by C++ directly.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <string>

#include "bindings.h"
#include "core/error.h"
#include "env/cartpole.h"
#include "env/vector_cartpole.h"
#include "render/cartpole_frame.h"

namespace qpole::python {
namespace {

// The env parameters Python passes as keyword arguments, by name.
CartPoleConfig ConfigFromDict(const py::dict& d) {
  CartPoleConfig c;
  for (auto item : d) {
    const std::string key = py::str(item.first);
    py::handle v = item.second;
    auto number = [&]() {
      if (!PyFloat_Check(v.ptr()) && !PyLong_Check(v.ptr()) && !py::hasattr(v, "__float__")) {
        throw Error(key + " = " + std::string(py::repr(v)) + ", must be a number");
      }
      return v.cast<double>();
    };
    if (key == "gravity") c.gravity = number();
    else if (key == "masscart") c.masscart = number();
    else if (key == "masspole") c.masspole = number();
    else if (key == "length") c.length = number();
    else if (key == "force_mag") c.force_mag = number();
    else if (key == "tau") c.tau = number();
    else if (key == "theta_threshold_radians") c.theta_threshold_radians = number();
    else if (key == "x_threshold") c.x_threshold = number();
    else if (key == "reset_low") c.reset_low = number();
    else if (key == "reset_high") c.reset_high = number();
    else if (key == "sutton_barto_reward") c.sutton_barto_reward = v.cast<bool>();
    else if (key == "max_episode_steps") {
      if (v.is_none()) {
        c.max_episode_steps = 0;
      } else {
        if (!PyLong_Check(v.ptr()) && !PyIndex_Check(v.ptr())) {
          throw Error("max_episode_steps = " + std::string(py::repr(v)) +
                      ", must be an integer >= 0 or None (no time limit)");
        }
        c.max_episode_steps = v.cast<int64_t>();
      }
    } else if (key == "kinematics_integrator") {
      const std::string s = py::str(v);
      if (s == "euler") c.integrator = Integrator::kEuler;
      else if (s == "semi-implicit euler") c.integrator = Integrator::kSemiImplicitEuler;
      else throw Error("kinematics_integrator = '" + s + "', must be 'euler' or 'semi-implicit euler'");
    } else {
      throw Error("unknown CartPole parameter '" + key + "'");
    }
  }
  // Validate's messages say "cartpole config: <name> = <value>, must be ...".
  Validate(c);
  return c;
}

py::dict ConfigToDict(const CartPoleConfig& c) {
  py::dict d;
  d["gravity"] = c.gravity;
  d["masscart"] = c.masscart;
  d["masspole"] = c.masspole;
  d["length"] = c.length;
  d["force_mag"] = c.force_mag;
  d["tau"] = c.tau;
  d["kinematics_integrator"] = c.integrator == Integrator::kEuler ? "euler" : "semi-implicit euler";
  d["theta_threshold_radians"] = c.theta_threshold_radians;
  d["x_threshold"] = c.x_threshold;
  d["max_episode_steps"] = c.max_episode_steps;
  d["reset_low"] = c.reset_low;
  d["reset_high"] = c.reset_high;
  d["sutton_barto_reward"] = c.sutton_barto_reward;
  return d;
}

uint64_t SeedFromPython(py::handle seed) {
  if (!PyLong_Check(seed.ptr()) && !PyIndex_Check(seed.ptr())) {
    throw Error("seed = " + std::string(py::repr(seed)) + ", must be an integer in [0, 2**64)");
  }
  py::int_ s = py::reinterpret_steal<py::int_>(PyNumber_Index(seed.ptr()));
  if (py::int_(0) > s || s >= py::int_(py::module_::import("builtins").attr("pow")(2, 64))) {
    throw Error("seed = " + std::string(py::str(s)) + ", must be an integer in [0, 2**64)");
  }
  return s.cast<uint64_t>();
}

py::array_t<float> ObsArray(const Observation& o) {
  py::array_t<float> a(4);
  std::memcpy(a.mutable_data(), o.data(), sizeof(float) * 4);
  return a;
}

py::array_t<uint8_t> FrameArray(const Image& img) {
  py::array_t<uint8_t> a({img.height(), img.width(), 3});
  std::memcpy(a.mutable_data(), img.pixels().data(), img.pixels().size());
  return a;
}

// The action as a C long: Python ints and anything with __index__ (numpy
// integers, 0-d integer arrays); -1 for anything else.
long ActionValue(py::handle action, bool* ok) {
  *ok = true;
  if (PyLong_CheckExact(action.ptr())) return PyLong_AsLong(action.ptr());
  if (PyIndex_Check(action.ptr())) {
    PyObject* i = PyNumber_Index(action.ptr());
    if (i) {
      long v = PyLong_AsLong(i);
      Py_DECREF(i);
      if (!(v == -1 && PyErr_Occurred())) return v;
    }
    PyErr_Clear();
  }
  *ok = false;
  return -1;
}

[[noreturn]] void BadAction(py::handle action) {
  throw Error("action = " + std::string(py::repr(action)) +
              ", must be 0 (push left) or 1 (push right): action_space is Discrete(2)");
}

class PyCartPole {
 public:
  explicit PyCartPole(const py::dict& kwargs) : env_(ConfigFromDict(kwargs)) {}

  py::array_t<float> Reset(py::object seed) {
    reset_ = true;
    steps_beyond_terminated_ = false;
    return ObsArray(seed.is_none() ? env_.Reset() : env_.Reset(SeedFromPython(seed)));
  }

  py::tuple Step(py::handle action) {
    if (!reset_) {
      PyErr_SetString(PyExc_RuntimeError, "Cannot call env.step() before calling env.reset()");
      throw py::error_already_set();
    }
    bool ok;
    const long a = ActionValue(action, &ok);
    if (!ok || (a != 0 && a != 1)) BadAction(action);
    const StepResult r = env_.Step(static_cast<int>(a));
    if (r.terminated) {
      if (steps_beyond_terminated_ && !warn_.is_none()) {
        warn_(
            "You are calling 'step()' even though this environment has already returned "
            "terminated = True. You should always call 'reset()' once you receive "
            "'terminated = True' -- any further steps are undefined behavior.");
      }
      steps_beyond_terminated_ = true;
    }
    py::tuple t(5);
    t[0] = ObsArray(r.obs);
    t[1] = py::float_(r.reward);
    t[2] = py::bool_(r.terminated);
    t[3] = py::bool_(r.truncated);
    t[4] = py::dict();
    return t;
  }

  py::array_t<double> GetState() const {
    py::array_t<double> a(4);
    std::memcpy(a.mutable_data(), env_.state().data(), sizeof(double) * 4);
    return a;
  }
  void SetState(py::array_t<double, py::array::c_style | py::array::forcecast> s) {
    if (s.size() != 4) throw Error("state must have 4 values (x, x_dot, theta, theta_dot), got " + std::to_string(s.size()));
    State st;
    std::memcpy(st.data(), s.data(), sizeof(double) * 4);
    env_.set_state(st);
  }

  // (state, inc, has_uint32, uinteger): numpy's PCG64 bit_generator.state.
  py::tuple RngState() const {
    const Pcg64::State s = env_.rng_state();
    auto u128 = [](uint64_t hi, uint64_t lo) {
      return py::int_(hi).attr("__lshift__")(64).attr("__or__")(py::int_(lo));
    };
    return py::make_tuple(u128(s.state_hi, s.state_lo), u128(s.inc_hi, s.inc_lo),
                          s.has_uint32, s.uinteger);
  }
  void SetRngState(py::int_ state, py::int_ inc, bool has_uint32, uint32_t uinteger) {
    Pcg64::State s = env_.rng_state();
    py::int_ mask(~uint64_t{0});
    s.state_hi = state.attr("__rshift__")(64).cast<uint64_t>();
    s.state_lo = state.attr("__and__")(mask).cast<uint64_t>();
    s.inc_hi = inc.attr("__rshift__")(64).cast<uint64_t>();
    s.inc_lo = inc.attr("__and__")(mask).cast<uint64_t>();
    s.has_uint32 = has_uint32;
    s.uinteger = uinteger;
    env_.set_rng_state(s);
  }

  py::array_t<uint8_t> Render() const {
    Image img = [&] {
      py::gil_scoped_release release;
      return DrawCartPoleFrame(env_.state(), env_.config());
    }();
    return FrameArray(img);
  }

  CartPole env_;
  bool reset_ = false;
  bool steps_beyond_terminated_ = false;
  py::object warn_ = py::none();
};

class PyVectorCartPole {
 public:
  PyVectorCartPole(int64_t num_envs, const py::dict& kwargs, int threads)
      : env_(num_envs, ConfigFromDict(kwargs), threads) {}

  py::array_t<float> Reset(py::object seed) {
    const int64_t n = env_.num_envs();
    py::array_t<float> obs({n, int64_t{4}});
    if (seed.is_none()) {
      env_.Reset(std::nullopt, obs.mutable_data());
    } else if (PyLong_Check(seed.ptr()) || PyIndex_Check(seed.ptr())) {
      env_.Reset(SeedFromPython(seed), obs.mutable_data());
    } else {
      py::sequence seq = py::reinterpret_borrow<py::sequence>(seed);
      if (static_cast<int64_t>(py::len(seq)) != n) {
        throw Error("seed: a list of " + std::to_string(py::len(seq)) + " seeds for " +
                    std::to_string(n) + " environments; give one per environment, an int or None");
      }
      std::vector<std::optional<uint64_t>> seeds;
      for (py::handle s : seq) {
        seeds.push_back(s.is_none() ? std::nullopt : std::optional<uint64_t>(SeedFromPython(s)));
      }
      env_.Reset(seeds, obs.mutable_data());
    }
    return obs;
  }

  py::tuple Step(py::handle actions_in) {
    const int64_t n = env_.num_envs();
    auto actions = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(actions_in);
    if (!actions) {
      PyErr_Clear();
      throw Error("actions = " + std::string(py::repr(actions_in)) +
                  ", must be an array of " + std::to_string(n) + " integers in {0, 1}");
    }
    if (actions.ndim() != 1 || actions.shape(0) != n) {
      throw Error("actions has shape " + std::string(py::str(py::object(actions.attr("shape")))) +
                  ", must be (" + std::to_string(n) + ",)");
    }
    py::array_t<float> obs({n, int64_t{4}});
    py::array_t<double> reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    if (n >= VectorCartPole::kMinEnvsPerThread) {
      py::gil_scoped_release release;
      env_.Step(actions.data(), obs.mutable_data(), reward.mutable_data(),
                terminated.mutable_data(), truncated.mutable_data());
    } else {
      env_.Step(actions.data(), obs.mutable_data(), reward.mutable_data(),
                terminated.mutable_data(), truncated.mutable_data());
    }
    py::tuple t(5);
    t[0] = std::move(obs);
    t[1] = std::move(reward);
    t[2] = std::move(terminated);
    t[3] = std::move(truncated);
    t[4] = py::dict();
    return t;
  }

  py::array_t<double> GetState() {
    const int64_t n = env_.num_envs();
    py::array_t<double> a({n, int64_t{4}});
    for (int64_t i = 0; i < n; ++i) std::memcpy(a.mutable_data(i, 0), env_.env(i).state().data(), sizeof(double) * 4);
    return a;
  }

  py::tuple Render() {
    const int64_t n = env_.num_envs();
    py::tuple frames(n);
    for (int64_t i = 0; i < n; ++i) {
      frames[i] = FrameArray(DrawCartPoleFrame(env_.env(i).state(), env_.config()));
    }
    return frames;
  }

  VectorCartPole env_;
};

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<PyCartPole>(m, "CartPoleCore")
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def("reset", &PyCartPole::Reset, py::arg("seed") = py::none())
      .def("step", &PyCartPole::Step, py::arg("action"))
      .def("render", &PyCartPole::Render)
      .def_property("state", &PyCartPole::GetState, &PyCartPole::SetState)
      .def("rng_state", &PyCartPole::RngState)
      .def("set_rng_state", &PyCartPole::SetRngState)
      .def_property_readonly("elapsed_steps", [](const PyCartPole& e) { return e.env_.elapsed_steps(); })
      .def_property_readonly("config", [](const PyCartPole& e) { return ConfigToDict(e.env_.config()); })
      .def_readwrite("warn", &PyCartPole::warn_);
  py::class_<PyVectorCartPole>(m, "VectorCartPoleCore")
      .def(py::init<int64_t, const py::dict&, int>(), py::arg("num_envs"), py::arg("config"),
           py::arg("threads") = 0)
      .def("reset", &PyVectorCartPole::Reset, py::arg("seed") = py::none())
      .def("step", &PyVectorCartPole::Step, py::arg("actions"))
      .def("render", &PyVectorCartPole::Render)
      .def_property_readonly("state", &PyVectorCartPole::GetState)
      .def_property_readonly("num_envs", [](const PyVectorCartPole& e) { return e.env_.num_envs(); })
      .def_property_readonly("config", [](const PyVectorCartPole& e) { return ConfigToDict(e.env_.config()); });
  m.def("validate_env_config", [](const py::dict& d) { return ConfigToDict(ConfigFromDict(d)); },
        "Validates CartPole keyword arguments; returns the full parameter dict.");
}

}  // namespace qpole::python
