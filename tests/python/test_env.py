"""qpole.CartPole: the Gymnasium API, dtypes and shapes, seeding, golden
trajectories, errors."""

import json
import warnings

import numpy as np
import pytest

import qpole
from conftest import GOLDEN, replay_golden_cases


def test_types_shapes_and_spaces():
    env = qpole.CartPole()
    obs, info = env.reset(seed=0)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == (4,)
    assert info == {}
    out = env.step(1)
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.dtype == np.float32 and obs.shape == (4,)
    assert type(reward) is float and reward == 1.0
    assert type(terminated) is bool and type(truncated) is bool
    assert info == {}
    space = env.observation_space
    assert space.shape == (4,) and space.dtype == np.float32
    high = np.array([4.8, np.inf, 0.41887903213500977, np.inf], dtype=np.float32)
    np.testing.assert_array_equal(space.high, high)
    np.testing.assert_array_equal(space.low, -high)
    assert env.action_space.n == 2
    assert space.contains(obs)
    assert env.action_space.contains(0) and not env.action_space.contains(2)


def test_step_shows_its_signature_and_docstring():
    # env.step is the C++ method bound per instance (no Python frame per
    # step); inspect and help() read its signature and docstring all the same.
    import inspect
    import pydoc

    env, venv = qpole.CartPole(), qpole.vector.CartPole(2)
    assert list(inspect.signature(env.step).parameters) == ["action"]
    assert list(inspect.signature(venv.step).parameters) == ["actions"]
    assert env.step.__doc__.startswith("Returns (obs, reward, terminated, truncated, info)")
    assert venv.step.__doc__.startswith("actions: num_envs integers")
    assert "step(action)" in pydoc.render_doc(env.step, renderer=pydoc.plaintext)
    env.reset(seed=0)
    assert env.step(action=1)[1] == 1.0


def test_reset_seed_matches_gymnasium_recordings():
    golden = json.loads(GOLDEN.read_text())
    env = qpole.CartPole()
    for ex in golden["reset_examples"]:
        obs, _ = env.reset(seed=ex["seed"])
        np.testing.assert_array_equal(env.state, np.array(ex["state"]))
        np.testing.assert_array_equal(obs, np.array(ex["obs"], dtype=np.float32))


def test_golden_trajectories_bit_for_bit():
    assert replay_golden_cases() > 1000


def test_unseeded_reset_continues_the_generator():
    a, b = qpole.CartPole(), qpole.CartPole()
    a.reset(seed=5)
    second = a.reset()[0]
    b.reset(seed=5)
    gen = b.np_random  # the same PCG64 state as the env
    expected = gen.uniform(-0.05, 0.05, size=(4,))
    np.testing.assert_array_equal(second, expected.astype(np.float32))
    assert a.np_random_seed == 5


def test_large_seeds_and_bad_seeds():
    env = qpole.CartPole()
    obs, _ = env.reset(seed=2**64 - 1)
    gen = np.random.Generator(np.random.PCG64(np.random.SeedSequence(2**64 - 1)))
    np.testing.assert_array_equal(obs, gen.uniform(-0.05, 0.05, size=(4,)).astype(np.float32))
    with pytest.raises(ValueError, match="seed = -1"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=1.5)


def test_truncation_at_500_and_configurable():
    env = qpole.CartPole(max_episode_steps=500)  # CartPole-v1's limit (the class has none by default)
    env.reset(seed=0)
    t = 0
    while True:
        env.state = [0.0, 0.0, 0.0, 0.0]  # keep it balanced
        _, _, terminated, truncated, _ = env.step(t % 2)
        t += 1
        assert not terminated
        if truncated:
            break
    assert t == 500
    env = qpole.CartPole(max_episode_steps=3)
    env.reset(seed=0)
    assert [env.step(0)[3] for _ in range(3)] == [False, False, True]


def test_step_after_termination_warns_and_gives_zero_reward():
    env = qpole.CartPole()
    env.reset(seed=0)
    terminated = False
    while not terminated:
        _, reward, terminated, _, _ = env.step(1)
    assert reward == 1.0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _, reward, terminated, _, _ = env.step(1)
    assert reward == 0.0 and terminated
    assert any("already returned terminated = True" in str(w.message) for w in caught)


def test_errors_name_the_value():
    env = qpole.CartPole()
    with pytest.raises(qpole.ResetNeeded, match="before calling env.reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action = 2"):
        env.step(2)
    with pytest.raises(ValueError, match="action = 'a'"):
        env.step("a")
    assert env.step(np.int64(1))[1] == 1.0
    with pytest.raises(ValueError, match="gravity = -1"):
        qpole.CartPole(gravity=-1.0)
    with pytest.raises(ValueError, match="kinematics_integrator = 'rk4'"):
        qpole.CartPole(kinematics_integrator="rk4")
    with pytest.raises(ValueError, match="unknown CartPole parameter 'gravty'"):
        qpole.CartPole(gravty=9.8)
    with pytest.raises(ValueError, match="render_mode = 'human'"):
        qpole.CartPole(render_mode="human")
    assert isinstance(qpole.Error("x"), ValueError)


def test_parameters_change_the_physics():
    a, b = qpole.CartPole(), qpole.CartPole(gravity=20.0, length=1.0)
    a.reset(seed=1)
    b.reset(seed=1)
    assert not np.array_equal(a.step(0)[0], b.step(0)[0])
    assert b.gravity == 20.0 and b.length == 1.0
