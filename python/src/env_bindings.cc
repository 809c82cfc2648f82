// CartPole and VectorCartPole for Python: the numeric core behind
// qpole.CartPole and qpole.vector.CartPole (python/qpole/env.py, vector.py).
// Arrays are allocated once per call and written by C++ directly.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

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
    else if (key == "sutton_barto_reward") {
      // Python and numpy booleans only: "no" or 0 is a mistake, not False.
      const py::object numpy_bool = py::module_::import("numpy").attr("bool_");
      if (!PyBool_Check(v.ptr()) && PyObject_IsInstance(v.ptr(), numpy_bool.ptr()) != 1) {
        throw Error("sutton_barto_reward = " + std::string(py::repr(v)) + ", must be True or False");
      }
      c.sutton_barto_reward = PyObject_IsTrue(v.ptr()) == 1;
    }
    else if (key == "max_episode_steps") {
      // None is no limit (C++ and config files write 0); 0 is refused, as
      // Gymnasium's TimeLimit(env, 0) refuses it, rather than read as none.
      if (v.is_none()) {
        c.max_episode_steps = 0;
      } else {
        const auto bad = [&] {
          return Error("max_episode_steps = " + std::string(py::repr(v)) +
                       ", must be an integer >= 1 or None (no time limit)");
        };
        if (PyBool_Check(v.ptr()) || (!PyLong_Check(v.ptr()) && !PyIndex_Check(v.ptr()))) throw bad();
        py::int_ steps = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
        if (!steps) {
          PyErr_Clear();
          throw bad();
        }
        if (py::int_(1) > steps || steps > py::int_(INT64_MAX)) throw bad();
        c.max_episode_steps = steps.cast<int64_t>();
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
  // 0 (no limit) is None, as the constructors take it.
  d["max_episode_steps"] = c.max_episode_steps > 0 ? py::object(py::int_(c.max_episode_steps)) : py::object(py::none());
  d["reset_low"] = c.reset_low;
  d["reset_high"] = c.reset_high;
  d["sutton_barto_reward"] = c.sutton_barto_reward;
  return d;
}

// A seed: a Python int >= 0 or anything with __index__ (numpy integers), of
// any size, as numpy's SeedSequence takes it. `name` is the argument's name
// in the message.
py::int_ SeedFromPython(py::handle seed, const std::string& name = "seed") {
  if (PyBool_Check(seed.ptr()) || (!PyLong_Check(seed.ptr()) && !PyIndex_Check(seed.ptr()))) {
    throw Error(name + " = " + std::string(py::repr(seed)) + ", must be None or an integer >= 0");
  }
  py::int_ s = py::reinterpret_steal<py::int_>(PyNumber_Index(seed.ptr()));
  if (!s) {  // e.g. an array of several values: __index__ exists but fails
    PyErr_Clear();
    throw Error(name + " = " + std::string(py::repr(seed)) + ", must be None or an integer >= 0");
  }
  if (py::int_(0) > s) {
    throw Error(name + " = " + std::string(py::str(s)) + ", must be None or an integer >= 0");
  }
  return s;
}

// numpy's _coerce_to_uint32_array of a non-negative int: 32-bit words, least
// significant first (0 is {0}).
std::vector<uint32_t> SeedWords(const py::int_& seed) {
  std::vector<uint32_t> words;
  py::object v = seed;
  const py::int_ mask(0xffffffffu), zero(0);
  do {
    words.push_back(v.attr("__and__")(mask).cast<uint32_t>());
    v = v.attr("__rshift__")(32);
  } while (v.attr("__gt__")(zero).cast<bool>());
  return words;
}

// seed + i in the same words, carrying into a new most significant word
// where needed (Python's int arithmetic: 2**64 - 1 + 1 is 2**64, not 0).
std::vector<uint32_t> PlusWords(std::vector<uint32_t> words, uint64_t i) {
  uint64_t carry = i;
  for (size_t k = 0; k < words.size() && carry != 0; ++k) {
    const uint64_t sum = uint64_t{words[k]} + (carry & 0xffffffffu);
    words[k] = static_cast<uint32_t>(sum);
    carry = (carry >> 32) + (sum >> 32);
  }
  while (carry != 0) {
    words.push_back(static_cast<uint32_t>(carry));
    carry >>= 32;
  }
  return words;
}

// Pcg64(SeedSequence(seed)) for any non-negative integer seed, as
// np.random.PCG64(np.random.SeedSequence(seed)).
Pcg64::State SeededState(const py::int_& seed) {
  const std::vector<uint32_t> words = SeedWords(seed);
  return Pcg64(SeedSequence(std::span<const uint32_t>(words))).GetState();
}

Observation ToObs(const State& s) {
  return {static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]),
          static_cast<float>(s[3])};
}

// The error step() raises before reset(): qpole.ResetNeeded (set by the
// Python layer; RuntimeError until then).
py::object& ResetNeededType() {
  static py::object* type = new py::object(py::reinterpret_borrow<py::object>(PyExc_RuntimeError));
  return *type;
}

[[noreturn]] void ThrowResetNeeded(const char* what) {
  PyErr_SetString(ResetNeededType().ptr(), what);
  throw py::error_already_set();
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

// fn(theta, out) for a function given by set_trig (np.cos or np.sin), of a
// one-element float64 array, as a double: a ufunc writes into `out` and
// returns it, which costs half of what np.cos(float) does (no array made);
// another function may return a new array or a float instead. `name` (e.g.
// "cos") is in the message.
double TrigValue(const py::object& fn, const py::array_t<double>& theta, py::array_t<double>& out,
                 const char* name) {
  const py::object value = fn(theta, out);
  if (value.ptr() == out.ptr()) return out.data()[0];
  if (PyFloat_Check(value.ptr())) return PyFloat_AS_DOUBLE(value.ptr());
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array a = Array::ensure(value);
  if (!a || a.size() != 1) {
    PyErr_Clear();
    throw Error(std::string("trig: ") + name + " returned " + std::string(py::repr(value)) +
                ", must return a float or one float64 value");
  }
  return a.data()[0];
}

// cos(values) or sin(values) from a function given by set_trig, as a
// contiguous float64 array of n values.
py::array_t<double, py::array::c_style | py::array::forcecast> TrigArray(const py::object& fn,
                                                                        const py::array_t<double>& values,
                                                                        int64_t n, const char* name) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array out = Array::ensure(fn(values));
  if (!out || out.ndim() != 1 || out.shape(0) != n) {
    PyErr_Clear();
    throw Error(std::string("trig: ") + name + " of " + std::to_string(n) +
                " angles must return a float64 array of shape (" + std::to_string(n) + ",)");
  }
  return out;
}

class PyCartPole {
 public:
  explicit PyCartPole(const py::dict& kwargs) : env_(ConfigFromDict(kwargs)) {}

  // reset(seed=seed) (None: continue the generator) with the state drawn
  // uniform in [low, high).
  py::array_t<float> Reset(py::object seed, double low, double high) {
    if (!seed.is_none()) env_.set_rng_state(SeededState(SeedFromPython(seed)));
    has_state_ = true;
    return ObsArray(env_.Reset(low, high));
  }

  // A new episode from `state` (drawn by the Python layer from a numpy
  // Generator it handed out): counters reset as Reset() does.
  py::array_t<float> StartEpisode(py::array_t<double, py::array::c_style | py::array::forcecast> s) {
    SetState(s);
    env_.set_episode_counters(0, std::nullopt);
    return ObsArray(ToObs(env_.state()));
  }

  py::tuple Step(py::handle action) {
    if (!has_state_) ThrowResetNeeded("Cannot call env.step() before calling env.reset()");
    bool ok;
    const long a = ActionValue(action, &ok);
    if (!ok || (a != 0 && a != 1)) BadAction(action);
    const std::optional<int64_t> beyond = env_.steps_beyond_terminated();
    StepResult r;
    if (cos_.is_none()) {
      r = env_.Step(static_cast<int>(a));
    } else {
      // Gymnasium: costheta = np.cos(theta); sintheta = np.sin(theta).
      theta_.mutable_data()[0] = env_.state()[2];
      const double costheta = TrigValue(cos_, theta_, trig_out_, "cos");
      const double sintheta = TrigValue(sin_, theta_, trig_out_, "sin");
      r = env_.Step(static_cast<int>(a), costheta, sintheta);
    }
    // Gymnasium warns on the first step after termination only.
    if (r.terminated && beyond == int64_t{0} && !warn_.is_none()) {
      warn_(
          "You are calling 'step()' even though this environment has already returned "
          "terminated = True. You should always call 'reset()' once you receive "
          "'terminated = True' -- any further steps are undefined behavior.");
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
  // Writing the state (env.unwrapped.state = ...) makes the env steppable,
  // as in Gymnasium, whose step() needs only a state.
  void SetState(py::array_t<double, py::array::c_style | py::array::forcecast> s) {
    if (s.size() != 4) throw Error("state must have 4 values (x, x_dot, theta, theta_dot), got " + std::to_string(s.size()));
    State st;
    std::memcpy(st.data(), s.data(), sizeof(double) * 4);
    env_.set_state(st);
    has_state_ = true;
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

  // (elapsed_steps, steps_beyond_terminated or None, has_state): with state
  // and rng_state, everything pickling needs.
  py::tuple Episode() const {
    const std::optional<int64_t> beyond = env_.steps_beyond_terminated();
    return py::make_tuple(env_.elapsed_steps(), beyond ? py::object(py::int_(*beyond)) : py::object(py::none()),
                          has_state_);
  }
  void SetEpisode(int64_t elapsed, std::optional<int64_t> beyond, bool has_state) {
    if (elapsed < 0 || (beyond && *beyond < 0)) throw Error("episode counters must be >= 0");
    env_.set_episode_counters(elapsed, beyond);
    has_state_ = has_state;
  }

  py::array_t<uint8_t> Render() const {
    Image img = [&] {
      py::gil_scoped_release release;
      return DrawCartPoleFrame(env_.state(), env_.config());
    }();
    return FrameArray(img);
  }

  // Where the step's cos(theta) and sin(theta) come from: the C library
  // (None, the default) or these functions, called as fn(theta, out) with
  // one-element float64 arrays (np.cos and np.sin for trig="numpy").
  void SetTrig(py::object cos, py::object sin) {
    if (cos.is_none() != sin.is_none()) throw Error("set_trig: give both cos and sin, or neither (None)");
    cos_ = std::move(cos);
    sin_ = std::move(sin);
  }

  CartPole env_;
  // False until reset() or a state assignment: step() then raises.
  bool has_state_ = false;
  py::object warn_ = py::none();
  py::object cos_ = py::none(), sin_ = py::none();
  py::array_t<double> theta_ = py::array_t<double>(1);  // their arguments
  py::array_t<double> trig_out_ = py::array_t<double>(1);
};

// One CartPole's whole state for pickling: (state, rng words, elapsed_steps,
// steps_beyond_terminated or None), and its inverse.
py::tuple EnvSnapshot(const CartPole& env) {
  const Pcg64::State r = env.rng_state();
  const std::optional<int64_t> beyond = env.steps_beyond_terminated();
  return py::make_tuple(py::make_tuple(env.state()[0], env.state()[1], env.state()[2], env.state()[3]),
                        py::make_tuple(r.state_hi, r.state_lo, r.inc_hi, r.inc_lo, r.has_uint32, r.uinteger),
                        env.elapsed_steps(), beyond ? py::object(py::int_(*beyond)) : py::object(py::none()));
}

void RestoreEnv(CartPole& env, const py::tuple& t) {
  if (t.size() != 4) throw Error("a pickled sub-environment has " + std::to_string(t.size()) + " fields, must be 4");
  const py::tuple s = t[0].cast<py::tuple>(), r = t[1].cast<py::tuple>();
  env.set_state({s[0].cast<double>(), s[1].cast<double>(), s[2].cast<double>(), s[3].cast<double>()});
  Pcg64::State rng;
  rng.state_hi = r[0].cast<uint64_t>();
  rng.state_lo = r[1].cast<uint64_t>();
  rng.inc_hi = r[2].cast<uint64_t>();
  rng.inc_lo = r[3].cast<uint64_t>();
  rng.has_uint32 = r[4].cast<bool>();
  rng.uinteger = r[5].cast<uint32_t>();
  env.set_rng_state(rng);
  const int64_t elapsed = t[2].cast<int64_t>();
  const std::optional<int64_t> beyond = t[3].is_none() ? std::nullopt : std::optional<int64_t>(t[3].cast<int64_t>());
  if (elapsed < 0 || (beyond && *beyond < 0)) throw Error("a pickled sub-environment's counters must be >= 0");
  env.set_episode_counters(elapsed, beyond);
}

class PyVectorCartPole {
 public:
  PyVectorCartPole(int64_t num_envs, const py::dict& kwargs, int threads)
      : env_(num_envs, ConfigFromDict(kwargs), threads) {}

  // reset(seed=...): an int seeds sub-environment i with seed + i (as a
  // Python int, no wrapping), a list or tuple seeds each (None: continue);
  // states uniform in [low, high).
  py::array_t<float> Reset(py::object seed, double low, double high) {
    const int64_t n = env_.num_envs();
    const std::vector<std::optional<Pcg64::State>> states = SeedStates(seed);
    py::array_t<float> obs({n, int64_t{4}});
    for (int64_t i = 0; i < n; ++i) {
      if (states[i]) env_.env(i).set_rng_state(*states[i]);
    }
    env_.Reset(obs.mutable_data(), low, high);
    return obs;
  }

  // Gymnasium's partial reset (options["reset_mask"], as SyncVectorEnv's):
  // resets the sub-environments where mask is true, seeded as Reset seeds
  // them (the others' seeds are unused), and cancels their pending
  // autoresets; the others keep their state and pending autoreset, and
  // their rows are their current observations. REQUIRES: mask has num_envs
  // values (the Python layer checks it as Gymnasium does).
  py::array_t<float> ResetMasked(py::object seed, double low, double high,
                                 py::array_t<bool, py::array::c_style | py::array::forcecast> mask) {
    const int64_t n = env_.num_envs();
    if (mask.ndim() != 1 || mask.shape(0) != n) {
      throw Error("reset_mask must have shape (" + std::to_string(n) + ",)");
    }
    if (!env_.was_reset() && !std::all_of(mask.data(), mask.data() + n, [](bool b) { return b; })) {
      throw Error("options['reset_mask'] leaves sub-environments that were never reset: the first reset must "
                  "reset all of them (no reset_mask, or one of all True)");
    }
    const std::vector<std::optional<Pcg64::State>> states = SeedStates(seed);
    py::array_t<float> obs({n, int64_t{4}});
    float* out = obs.mutable_data();
    for (int64_t i = 0; i < n; ++i) {
      CartPole& env = env_.env(i);
      Observation o;
      if (mask.data()[i]) {
        if (states[i]) env.set_rng_state(*states[i]);
        o = env.Reset(low, high);
        env_.set_autoreset_pending(i, false);
      } else {
        o = ToObs(env.state());
      }
      std::copy(o.begin(), o.end(), out + 4 * i);
    }
    env_.set_was_reset(true);
    return obs;
  }

  // Each sub-environment's generator state from reset's seed argument
  // (nullopt: continue that generator).
  std::vector<std::optional<Pcg64::State>> SeedStates(py::object seed) {
    const int64_t n = env_.num_envs();
    std::vector<std::optional<Pcg64::State>> states(static_cast<size_t>(n));
    if (PyList_Check(seed.ptr()) || PyTuple_Check(seed.ptr())) {
      py::sequence seq = py::reinterpret_borrow<py::sequence>(seed);
      if (static_cast<int64_t>(py::len(seq)) != n) {
        throw Error("seed: a list of " + std::to_string(py::len(seq)) + " seeds for " +
                    std::to_string(n) + " environments; give one per environment, an int or None");
      }
      for (int64_t i = 0; i < n; ++i) {
        py::object s = seq[i];
        if (!s.is_none()) states[i] = SeededState(SeedFromPython(s, "seed[" + std::to_string(i) + "]"));
      }
    } else if (!seed.is_none()) {
      if (PyBool_Check(seed.ptr()) || (!PyLong_Check(seed.ptr()) && !PyIndex_Check(seed.ptr()))) {
        throw Error("seed = " + std::string(py::repr(seed)) + ", must be None, an integer >= 0 or a list of " +
                    std::to_string(n) + " of those");
      }
      const std::vector<uint32_t> first = SeedWords(SeedFromPython(seed));
      for (int64_t i = 0; i < n; ++i) {
        const std::vector<uint32_t> words = PlusWords(first, static_cast<uint64_t>(i));
        states[i] = Pcg64(SeedSequence(std::span<const uint32_t>(words))).GetState();
      }
    }
    return states;
  }

  py::tuple Step(py::handle actions_in) {
    const int64_t n = env_.num_envs();
    if (!env_.was_reset()) ThrowResetNeeded("Cannot call step() before calling reset()");
    using Int64Array = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;
    // (Not default-constructed: an empty array_t allocates a numpy array.)
    const Int64Array actions = [&]() -> Int64Array {
      if (py::isinstance<py::array_t<int64_t, py::array::c_style>>(actions_in)) {
        return py::reinterpret_borrow<Int64Array>(actions_in);  // the common case: no copy
      }
      // As the scalar env: integers only (no floats, strings or NaN cast to one).
      py::array any = py::array::ensure(actions_in);
      const char kind = any ? any.dtype().kind() : 'O';
      // Booleans too, as the scalar env takes True (an int) and
      // MultiDiscrete.contains a bool array.
      if (!any || (kind != 'i' && kind != 'u' && kind != 'b')) {
        PyErr_Clear();
        throw Error("actions = " + std::string(py::repr(actions_in)) + ", must be " + std::to_string(n) +
                    " integers in {0, 1} (an integer or bool array of shape (" + std::to_string(n) + ",))");
      }
      Int64Array cast = Int64Array::ensure(any);
      if (!cast) throw py::error_already_set();
      return cast;
    }();
    if (actions.ndim() != 1 || actions.shape(0) != n) {
      throw Error("actions has shape " + std::string(py::str(py::object(actions.attr("shape")))) +
                  ", must be (" + std::to_string(n) + ",)");
    }
    py::array_t<float> obs({n, int64_t{4}});
    // float32 rewards, as Gymnasium's make_vec("CartPole-v1") gives (exact:
    // they are 0, 1 or -1).
    py::array_t<float> reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    reward_buffer_.resize(static_cast<size_t>(n));
    // trig="numpy": the cosines and sines of every pole angle in one call
    // each, as Gymnasium's CartPoleVectorEnv computes them (np.cos(theta) of
    // the (num_envs,) array).
    using TrigArrayT = py::array_t<double, py::array::c_style | py::array::forcecast>;
    std::optional<TrigArrayT> cos_theta, sin_theta;
    if (!cos_.is_none()) {
      py::array_t<double> theta(n);
      double* th = theta.mutable_data();
      for (int64_t i = 0; i < n; ++i) th[i] = env_.env(i).state()[2];
      cos_theta = TrigArray(cos_, theta, n, "cos");
      sin_theta = TrigArray(sin_, theta, n, "sin");
    }
    const double* costheta = cos_theta ? cos_theta->data() : nullptr;
    const double* sintheta = sin_theta ? sin_theta->data() : nullptr;
    auto step = [&] {
      env_.Step(actions.data(), costheta, sintheta, obs.mutable_data(), reward_buffer_.data(),
                terminated.mutable_data(), truncated.mutable_data());
      float* r = reward.mutable_data();
      for (int64_t i = 0; i < n; ++i) r[i] = static_cast<float>(reward_buffer_[i]);
    };
    if (n >= VectorCartPole::kMinEnvsPerThread) {
      py::gil_scoped_release release;
      step();
    } else {
      step();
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

  // Writes every sub-environment's state (a (num_envs, 4) array; the Python
  // layer checks it); the env can then step, as the scalar env after its
  // state is set. Pending autoresets stay pending, as in CartPoleVectorEnv.
  void SetState(py::array_t<double, py::array::c_style | py::array::forcecast> s) {
    const int64_t n = env_.num_envs();
    if (s.ndim() != 2 || s.shape(0) != n || s.shape(1) != 4) {
      throw Error("state must have shape (" + std::to_string(n) + ", 4)");
    }
    for (int64_t i = 0; i < n; ++i) {
      State st;
      std::memcpy(st.data(), s.data(i, 0), sizeof(double) * 4);
      env_.env(i).set_state(st);
    }
    env_.set_was_reset(true);
  }

  py::tuple Render() {
    const int64_t n = env_.num_envs();
    py::tuple frames(n);
    for (int64_t i = 0; i < n; ++i) {
      frames[i] = FrameArray(DrawCartPoleFrame(env_.env(i).state(), env_.config()));
    }
    return frames;
  }

  // ([sub-env snapshots], [autoreset pending], was_reset): for pickling.
  py::tuple Snapshot() {
    py::list envs, pending;
    for (int64_t i = 0; i < env_.num_envs(); ++i) {
      envs.append(EnvSnapshot(env_.env(i)));
      pending.append(env_.autoreset_pending(i));
    }
    return py::make_tuple(envs, pending, env_.was_reset());
  }
  void Restore(const py::tuple& t) {
    const py::list envs = t[0].cast<py::list>(), pending = t[1].cast<py::list>();
    if (static_cast<int64_t>(envs.size()) != env_.num_envs() || pending.size() != envs.size()) {
      throw Error("a pickled vector env of " + std::to_string(envs.size()) + " sub-environments, this one has " +
                  std::to_string(env_.num_envs()));
    }
    for (int64_t i = 0; i < env_.num_envs(); ++i) {
      RestoreEnv(env_.env(i), envs[i].cast<py::tuple>());
      env_.set_autoreset_pending(i, pending[i].cast<bool>());
    }
    env_.set_was_reset(t[2].cast<bool>());
  }

  // As PyCartPole::SetTrig; the functions take and return (num_envs,)
  // float64 arrays.
  void SetTrig(py::object cos, py::object sin) {
    if (cos.is_none() != sin.is_none()) throw Error("set_trig: give both cos and sin, or neither (None)");
    cos_ = std::move(cos);
    sin_ = std::move(sin);
  }

  VectorCartPole env_;
  std::vector<double> reward_buffer_;
  py::object cos_ = py::none(), sin_ = py::none();
};

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<PyCartPole> env(m, "CartPoleCore");
  env
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def("reset", &PyCartPole::Reset, py::arg("seed"), py::arg("low"), py::arg("high"))
      .def("start_episode", &PyCartPole::StartEpisode, py::arg("state"))
      .def("render", &PyCartPole::Render)
      .def_property("state", &PyCartPole::GetState, &PyCartPole::SetState)
      .def("rng_state", &PyCartPole::RngState)
      .def("set_rng_state", &PyCartPole::SetRngState)
      .def("episode", &PyCartPole::Episode)
      .def("set_episode", &PyCartPole::SetEpisode)
      .def_property_readonly("has_state", [](const PyCartPole& e) { return e.has_state_; })
      .def_property_readonly("elapsed_steps", [](const PyCartPole& e) { return e.env_.elapsed_steps(); })
      .def_property_readonly("config", [](const PyCartPole& e) { return ConfigToDict(e.env_.config()); })
      .def_readwrite("warn", &PyCartPole::warn_)
      .def("set_trig", &PyCartPole::SetTrig, py::arg("cos"), py::arg("sin"),
           "The step's cos(theta) and sin(theta): these functions, called as fn(theta, out) with one-element "
           "float64 arrays (None, None: the C library's).");
  py::class_<PyVectorCartPole> vector_env(m, "VectorCartPoleCore");
  vector_env
      .def(py::init<int64_t, const py::dict&, int>(), py::arg("num_envs"), py::arg("config"),
           py::arg("threads") = 0)
      .def("reset", &PyVectorCartPole::Reset, py::arg("seed"), py::arg("low"), py::arg("high"))
      .def("reset_masked", &PyVectorCartPole::ResetMasked, py::arg("seed"), py::arg("low"), py::arg("high"),
           py::arg("mask"))
      .def("render", &PyVectorCartPole::Render)
      .def_property("state", &PyVectorCartPole::GetState, &PyVectorCartPole::SetState)
      .def_property_readonly("was_reset", [](PyVectorCartPole& e) { return e.env_.was_reset(); })
      .def("snapshot", &PyVectorCartPole::Snapshot)
      .def("restore", &PyVectorCartPole::Restore)
      .def("set_trig", &PyVectorCartPole::SetTrig, py::arg("cos"), py::arg("sin"),
           "The step's cos(theta) and sin(theta): these functions of a (num_envs,) float64 array, called once "
           "per step (None, None: the C library's).")
      .def_property_readonly("num_envs", [](const PyVectorCartPole& e) { return e.env_.num_envs(); })
      .def_property_readonly("config", [](const PyVectorCartPole& e) { return ConfigToDict(e.env_.config()); });
  {
    // qpole.CartPole and qpole.vector.CartPole install these bound methods as
    // each instance's step (no Python frame per step), so help(env.step) and
    // inspect.signature(env.step) read them: the docstrings are in CPython's
    // text-signature form ("name(params)\n--\n\n"), which inspect parses,
    // instead of pybind11's signature line, which it cannot. Only the
    // docstrings change; the call is the same.
    py::options options;
    options.disable_function_signatures();
    env.def("step", &PyCartPole::Step, py::arg("action"),
            "step(self, action)\n--\n\n"
            "Returns (obs, reward, terminated, truncated, info) after pushing left (action 0) or right "
            "(1); raises qpole.ResetNeeded before reset().");
    vector_env.def("step", &PyVectorCartPole::Step, py::arg("actions"),
                   "step(self, actions)\n--\n\n"
                   "actions: num_envs integers in {0, 1}. Returns (obs, rewards float32, terminated, "
                   "truncated, info); a sub-environment that ended at the previous step is reset instead "
                   "(next-step autoreset).");
  }
  m.def("set_reset_needed", [](py::object type) { ResetNeededType() = std::move(type); },
        "Sets the exception type step() raises before reset().");
  m.def("validate_env_config", [](const py::dict& d) { return ConfigToDict(ConfigFromDict(d)); },
        "Validates CartPole keyword arguments; returns the full parameter dict.");
}

}  // namespace qpole::python
