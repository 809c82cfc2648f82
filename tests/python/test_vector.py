"""qpole.vector.CartPole: Gymnasium VectorEnv semantics, and every
sub-environment equal to the scalar env bit for bit."""

import numpy as np
import pytest

import qpole


def scalar_reference(n, seed, actions, **params):
    """What SyncVectorEnv([CartPole] * n) with next-step autoreset returns."""
    envs = [qpole.CartPole(**params) for _ in range(n)]
    obs0 = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    done = [False] * n
    out = []
    for a in actions:
        o, r, te, tr = [], [], [], []
        for i, e in enumerate(envs):
            if done[i]:
                o.append(e.reset()[0]); r.append(0.0); te.append(False); tr.append(False)
                done[i] = False
            else:
                ob, rew, t1, t2, _ = e.step(int(a[i]))
                o.append(ob); r.append(rew); te.append(t1); tr.append(t2)
                done[i] = t1 or t2
        out.append((np.stack(o), np.array(r), np.array(te), np.array(tr)))
    return obs0, out


@pytest.mark.parametrize("n,threads", [(3, 1), (7, 0), (1100, 2)])
def test_vector_equals_scalar_with_autoreset(n, threads):
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 2, size=(150, n))
    obs0, ref = scalar_reference(n, 42, actions, max_episode_steps=60)
    venv = qpole.vector.CartPole(n, threads=threads, max_episode_steps=60)
    obs, info = venv.reset(seed=42)
    assert info == {}
    np.testing.assert_array_equal(obs, obs0)
    resets = 0
    for a, (o, r, te, tr) in zip(actions, ref):
        obs, rew, term, trunc, info = venv.step(a)
        assert obs.dtype == np.float32 and obs.shape == (n, 4)
        assert rew.dtype == np.float32 and term.dtype == np.bool_ and trunc.dtype == np.bool_
        np.testing.assert_array_equal(obs, o)
        np.testing.assert_array_equal(rew, r)
        np.testing.assert_array_equal(term, te)
        np.testing.assert_array_equal(trunc, tr)
        resets += int(np.sum(rew == 0.0))
    assert resets > 0


def test_reset_seed_lists_and_unseeded():
    venv = qpole.vector.CartPole(3)
    a, _ = venv.reset(seed=[10, None, 12])
    env = qpole.CartPole()
    np.testing.assert_array_equal(a[0], env.reset(seed=10)[0])
    np.testing.assert_array_equal(a[2], env.reset(seed=12)[0])
    b, _ = venv.reset()
    env.reset(seed=10)
    np.testing.assert_array_equal(b[0], env.reset()[0])
    with pytest.raises(ValueError, match="a list of 2 seeds for 3"):
        venv.reset(seed=[1, 2])


def test_vector_errors_and_spaces():
    venv = qpole.vector.CartPole(4)
    with pytest.raises(qpole.ResetNeeded, match="before calling reset"):
        venv.step(np.zeros(4, dtype=np.int64))
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions\[2\] = 5"):
        venv.step(np.array([0, 1, 5, 0]))
    with pytest.raises(ValueError, match=r"must be \(4,\)"):
        venv.step(np.zeros(3, dtype=np.int64))
    with pytest.raises(ValueError, match="num_envs = 0"):
        qpole.vector.CartPole(0)
    assert venv.num_envs == 4
    assert venv.single_observation_space.shape == (4,)
    assert venv.observation_space.shape == (4, 4)
    assert venv.action_space.shape == (4,)
    assert venv.action_space.contains(venv.action_space.sample())
    venv.step([1, 0, 1, 0])  # lists are accepted
