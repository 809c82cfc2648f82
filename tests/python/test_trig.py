"""trig="numpy": the envs take each step's cos(theta) and sin(theta) from
numpy, as Gymnasium's CartPole computes them, instead of the C library.

Where numpy's float64 cos and sin are the C library's (here: numpy with its
AVX-512 loops disabled), the option changes nothing: the golden trajectories
and the default path, bit for bit. Where they are not (numpy 1.24's SVML loops
on an AVX-512 CPU, as on this project's machine), it gives Gymnasium's bytes
in the same process. The counting and perturbing hooks prove that the values
come from numpy, not from a silent fallback to the C library.
"""

import copy
import math
import os
import pickle

import numpy as np
import pytest

import qpole
import qpole.vector
from conftest import HAVE_GYMNASIUM, needs_gymnasium, run_python

if HAVE_GYMNASIUM:
    import gymnasium
    from gymnasium.envs.classic_control.cartpole import CartPoleVectorEnv

NO_AVX512 = {"NPY_DISABLE_CPU_FEATURES": "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"}


def numpy_differs_from_libm() -> bool:
    """Whether this process's np.cos/np.sin differ from the C library's
    somewhere on the angles CartPole sees."""
    theta = np.random.default_rng(0).uniform(-0.21, 0.21, 2000)
    return any(np.cos(t) != math.cos(t) or np.sin(t) != math.sin(t) for t in theta)


def heuristic(obs) -> np.ndarray:
    """The golden file's balancing policy (long episodes): 1 if theta + 0.5 theta_dot > 0."""
    obs = np.asarray(obs, dtype=np.float64)
    return (obs[..., 2] + 0.5 * obs[..., 3] > 0).astype(np.int64)


def scalar_trajectory(env, seed: int, steps: int) -> list:
    """obs, float64 state, reward and flags of `steps` steps of the
    heuristic policy with 10 % random actions, resetting after each episode."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        a = int(rng.integers(2)) if rng.random() < 0.1 else int(heuristic(obs))
        obs, r, te, tr, _ = env.step(a)
        out.append(np.concatenate([obs, env.unwrapped.state, [r, te, tr]]))
        if te or tr:
            obs, _ = env.reset()
            out.append(obs)
    return out


def vector_trajectory(venv, seed: int, steps: int) -> list:
    rng = np.random.default_rng(seed)
    obs, _ = venv.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        actions = np.where(rng.random(venv.num_envs) < 0.1, rng.integers(0, 2, venv.num_envs), heuristic(obs))
        obs, r, te, tr, _ = venv.step(actions)
        out.append(np.concatenate([obs, r[:, None], te[:, None], tr[:, None]], axis=1))
    return out


def assert_trajectories_equal(a: list, b: list) -> None:
    assert len(a) == len(b)
    for t, (x, y) in enumerate(zip(a, b)):
        np.testing.assert_array_equal(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64), err_msg=f"t {t}")


def test_numpy_trig_equals_golden_and_default_where_numpy_is_libm():
    # A fresh interpreter with numpy's AVX-512 loops disabled: its np.cos and
    # np.sin are the C library's (checked), as when the golden file was made.
    code = """
import json, math, sys
import numpy as np, qpole, qpole.vector
sys.path.insert(0, %r)
from conftest import GOLDEN, replay_golden_cases
from test_trig import numpy_differs_from_libm, scalar_trajectory, vector_trajectory, assert_trajectories_equal
assert not numpy_differs_from_libm(), "NPY_DISABLE_CPU_FEATURES left numpy's AVX-512 cos/sin on"
checked = replay_golden_cases(trig="numpy")
assert checked > 1000
assert_trajectories_equal(scalar_trajectory(qpole.CartPole(trig="numpy"), 3, 6000),
                          scalar_trajectory(qpole.CartPole(), 3, 6000))
assert_trajectories_equal(vector_trajectory(qpole.vector.CartPole(1100, trig="numpy"), 5, 300),
                          vector_trajectory(qpole.vector.CartPole(1100), 5, 300))
print("equal", checked)
""" % os.path.dirname(__file__)
    r = run_python(code, NO_AVX512)
    assert r.returncode == 0, r.stderr
    assert "equal" in r.stdout


@needs_gymnasium
def test_numpy_trig_equals_gymnasium_cartpole_with_this_numpy():
    # In this process, numpy's AVX-512 loops on (where the CPU has them).
    steps = 6000
    ref = scalar_trajectory(gymnasium.make("CartPole-v1").unwrapped, 11, steps)
    assert_trajectories_equal(scalar_trajectory(qpole.CartPole(trig="numpy"), 11, steps), ref)
    if numpy_differs_from_libm():
        # The comparison can fail: the C library's path leaves Gymnasium's here.
        with pytest.raises(AssertionError):
            assert_trajectories_equal(scalar_trajectory(qpole.CartPole(), 11, steps), ref)


@needs_gymnasium
def test_numpy_trig_vector_equals_gymnasium_vector_envs_with_this_numpy():
    n, steps = 64, 1500
    # SyncVectorEnv: sub-env i is Gymnasium's CartPoleEnv seeded with seed + i.
    sync = gymnasium.make_vec("CartPole-v1", num_envs=n, vectorization_mode="sync")
    assert_trajectories_equal(vector_trajectory(qpole.vector.CartPole(n, trig="numpy"), 2, steps),
                              vector_trajectory(sync, 2, steps))
    # CartPoleVectorEnv (make_vec's vector entry point) computes np.cos and np.sin of
    # the (num_envs,) array, as trig="numpy" does; its resets draw from one
    # generator, so both start from its states and are compared until each
    # sub-environment's first episode ends.
    def drift_free(trig):
        ref = CartPoleVectorEnv(num_envs=n, max_episode_steps=10**6)
        ref_obs, _ = ref.reset(seed=4)
        venv = qpole.vector.CartPole(n, trig=trig, max_episode_steps=None)
        venv.reset(seed=0)
        venv.state = ref.state.T
        alive = np.ones(n, dtype=bool)
        equal = True
        for _ in range(steps):
            actions = heuristic(ref_obs)
            ref_obs, _, ref_te, _, _ = ref.step(actions)
            obs, _, te, _, _ = venv.step(actions)
            equal &= bool(np.array_equal(obs[alive], ref_obs[alive]) and np.array_equal(te[alive], ref_te[alive])
                          and np.array_equal(venv.state[alive], ref.state.T[alive]))
            alive &= ~ref_te
        return equal, alive
    equal, alive = drift_free("numpy")
    assert equal
    assert alive.sum() > 0  # some episodes ran all the steps
    if numpy_differs_from_libm():
        assert not drift_free("libm")[0]


class Counting:
    """np.cos or np.sin, counted (and moved by `offset`)."""

    def __init__(self, fn, offset=0.0):
        self.fn, self.offset, self.calls, self.shapes = fn, offset, 0, set()

    def __call__(self, x, *out):
        self.calls += 1
        self.shapes.add(np.shape(x))
        y = self.fn(x, *out)
        return y + self.offset if self.offset else y


def hooks(monkeypatch, sin_offset=0.0):
    cos, sin = Counting(np.cos), Counting(np.sin, sin_offset)
    monkeypatch.setattr(np, "cos", cos)
    monkeypatch.setattr(np, "sin", sin)
    return cos, sin


def test_numpy_trig_calls_numpy_once_per_step(monkeypatch):
    cos, sin = hooks(monkeypatch)
    env = qpole.CartPole(trig="numpy")
    venv = qpole.vector.CartPole(1030, trig="numpy")  # split over threads
    env.reset(seed=1)
    venv.reset(seed=1)
    for t in range(50):
        if env.step(t % 2)[2]:
            env.reset()
    for t in range(20):
        venv.step(np.full(1030, t % 2))
    assert cos.calls == sin.calls == 70
    assert cos.shapes == sin.shapes == {(1,), (1030,)}
    # The default path makes no numpy call.
    libm = qpole.CartPole()
    libm.reset(seed=1)
    libm.step(0)
    libm_vector = qpole.vector.CartPole(3)
    libm_vector.reset(seed=1)
    libm_vector.step(np.zeros(3, dtype=np.int64))
    assert cos.calls == sin.calls == 70


@pytest.mark.parametrize("vector", [False, True])
def test_numpy_trig_uses_the_values_numpy_returns(monkeypatch, vector):
    def run():
        env = qpole.vector.CartPole(8, trig="numpy") if vector else qpole.CartPole(trig="numpy")
        env.reset(seed=9)
        env.step(np.ones(8, dtype=np.int64) if vector else 1)
        return env.state

    plain = run()
    hooks(monkeypatch, sin_offset=1e-9)
    assert not np.array_equal(run(), plain)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
@pytest.mark.parametrize("vector", [False, True])
def test_numpy_trig_survives_copies_resets_and_state_setting(monkeypatch, how, vector):
    env = qpole.vector.CartPole(6, trig="numpy") if vector else qpole.CartPole(trig="numpy")
    act = (lambda e: heuristic(e.state)) if vector else (lambda e: int(heuristic(e.state)))
    env.reset(seed=4)
    for _ in range(30):
        env.step(act(env))
    cos, sin = hooks(monkeypatch)
    twin = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    assert twin.trig == "numpy"
    for _ in range(40):
        a = act(env)
        np.testing.assert_array_equal(twin.step(a)[0], env.step(a)[0])
    np.testing.assert_array_equal(twin.state, env.state)
    # The copy looked numpy's functions up when it was made (the original
    # before the hooks): only its steps count.
    assert cos.calls == sin.calls == 40
    twin.reset(seed=5)
    twin.state = twin.state  # the setter keeps the option
    twin.step(act(twin))
    assert cos.calls == sin.calls == 41


@needs_gymnasium
def test_env_checker_and_make_accept_numpy_trig():
    from gymnasium.utils.env_checker import check_env

    check_env(qpole.CartPole(trig="numpy"))
    env = gymnasium.make("qpole/CartPole-v1", trig="numpy")
    assert env.unwrapped.trig == "numpy"
    venv = gymnasium.make_vec("qpole/CartPole-v1", num_envs=3, vectorization_mode="vector_entry_point", trig="numpy")
    assert venv.trig == "numpy"
    venv.reset(seed=0)
    venv.step(np.zeros(3, dtype=np.int64))


@pytest.mark.parametrize("value", ["NumPy", "math", "", None, 1, b"numpy", ["numpy"]])
@pytest.mark.parametrize("vector", [False, True])
def test_bad_trig_is_refused_naming_it(value, vector):
    with pytest.raises(qpole.Error) as e:
        qpole.vector.CartPole(2, trig=value) if vector else qpole.CartPole(trig=value)
    msg = str(e.value)
    assert msg.startswith(f"trig = {value!r}, must be 'libm'"), msg
    assert "'numpy'" in msg


def test_default_is_libm():
    assert qpole.CartPole().trig == "libm"
    assert qpole.vector.CartPole(2).trig == "libm"
