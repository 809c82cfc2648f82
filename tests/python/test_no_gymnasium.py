"""Without gymnasium (hidden from the import system), qpole still works and
its spaces have the same attributes and methods."""

from conftest import run_python

CODE = r"""
import sys
sys.modules["gymnasium"] = None  # any `import gymnasium` now raises ImportError
import numpy as np
import qpole
assert not qpole.HAVE_GYMNASIUM
env = qpole.CartPole(render_mode="rgb_array")
obs, info = env.reset(seed=0)
assert obs.dtype == np.float32 and obs.shape == (4,)
o = env.observation_space
a = env.action_space
assert o.shape == (4,) and o.dtype == np.float32 and o.low.shape == (4,) and o.high.shape == (4,)
assert a.n == 2 and a.shape == ()
a.seed(1); s1 = [a.sample() for _ in range(20)]
a.seed(1); s2 = [a.sample() for _ in range(20)]
assert s1 == s2 and set(int(x) for x in s1) <= {0, 1}
assert all(a.contains(x) for x in s1) and not a.contains(2)
o.seed(0); x = o.sample()
assert o.contains(x) and x.dtype == np.float32
assert o.contains(obs) and not o.contains(np.zeros(3, dtype=np.float32))
ret = 0
while True:
    obs, r, te, tr, _ = env.step(int(a.sample()))
    ret += r
    if te or tr:
        break
assert ret > 0
frame = env.render()
assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8
v = qpole.vector.CartPole(3)
obs, _ = v.reset(seed=0)
assert obs.shape == (3, 4)
assert v.action_space.contains(v.action_space.sample())
assert v.observation_space.shape == (3, 4)
v.step(np.array([0, 1, 0]))
import warnings
with warnings.catch_warnings(record=True) as w:
    warnings.simplefilter("always")
    while not env.step(1)[2]:
        pass
    env.step(1)
assert any("terminated = True" in str(m.message) for m in w)
# Issue 18's behaviours hold without gymnasium too.
assert not np.array_equal(qpole.CartPole().reset()[0], qpole.CartPole().reset()[0])
s1 = [int(x) for x in qpole.vector.CartPole(8).action_space.sample()] + [int(qpole.CartPole().action_space.sample()) for _ in range(32)]
s2 = [int(x) for x in qpole.vector.CartPole(8).action_space.sample()] + [int(qpole.CartPole().action_space.sample()) for _ in range(32)]
assert s1 != s2
import pickle
e = qpole.CartPole(); e.reset(seed=4); e.step(1)
twin = pickle.loads(pickle.dumps(e))
assert [twin.step(0)[0].tobytes() for _ in range(5)] == [e.step(0)[0].tobytes() for _ in range(5)]
assert e.np_random is e.np_random
try:
    qpole.CartPole().step(0)
    raise AssertionError("no error")
except qpole.ResetNeeded as err:
    assert isinstance(err, RuntimeError)
v.reset(seed=0)
assert v.step(np.array([0, 1, 0]))[1].dtype == np.float32
print("ok without gymnasium")
"""


def test_works_without_gymnasium():
    r = run_python(CODE)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "ok without gymnasium" in r.stdout
