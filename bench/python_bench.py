#!/usr/bin/env python3
"""Side-by-side throughput of qpole's Python envs and Gymnasium 1.4.0's.

The same loop drives both: the scalar env through a Python loop of
step() calls (resetting on terminated/truncated), and the vector envs with a
fixed pre-drawn action batch per step (their autoreset is internal). Prints one
line per measurement and a Markdown table. Not a test: timings are only
reported.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--quick] [--busy] [--trig]

--busy runs a busy-loop process beside the measurements (one core taken, as
when a user trains in the same process or runs two experiments at once).
The vector rows at 1,024 and 4,096 envs are measured in turn (qpole's
default, threads=1, Gymnasium, round by round, best of --repeats each), in
long loops and in short ones (1,000 qpole steps against 300 and 100
Gymnasium steps, each loop with its reset(seed=0)).

--trig measures only the cost of trig="numpy" (each step's cos and sin from
numpy instead of the C library): the scalar env's Python loop and the vector
env at 1,024 envs (long loop), default and trig="numpy" timed round by round.

Gymnasium is taken from ../shared/peers/gymnasium-1.4.0 beside the source
tree (or anywhere importable); without it only qpole is measured.
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PEER = ROOT.parent / "shared" / "peers" / "gymnasium-1.4.0"
if PEER.is_dir():
    sys.path.insert(0, str(PEER))

import qpole  # noqa: E402

try:
    import gymnasium  # noqa: E402
    from gymnasium.envs.classic_control.cartpole import CartPoleEnv, CartPoleVectorEnv  # noqa: E402
except ImportError:
    gymnasium = None


def best_of(fn, repeats):
    """The best of `repeats` timings (seconds) of fn()."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def best_in_turn(fns, repeats):
    """The best timing of each of fns, timed round by round (one of each per
    round), so that a change in the machine's load hits all of them alike."""
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def scalar_loop(env, steps):
    actions = np.random.default_rng(0).integers(0, 2, size=steps).tolist()

    def run():
        env.reset(seed=0)
        step = env.step
        reset = env.reset
        for a in actions:
            _, _, terminated, truncated, _ = step(a)
            if terminated or truncated:
                reset()

    return run


def vector_loop(env, n, steps):
    actions = np.random.default_rng(0).integers(0, 2, size=(steps, n))

    def run():
        env.reset(seed=0)
        step = env.step
        for a in actions:
            step(a)

    return run


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--busy", action="store_true", help="a busy-loop process runs beside the measurements")
    ap.add_argument("--trig", action="store_true", help='only the cost of trig="numpy" against the default')
    args = ap.parse_args()
    busy = None
    if args.busy:
        busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        print("(a busy-loop process runs beside every measurement)", flush=True)
    try:
        measure_trig(args) if args.trig else measure(args)
    finally:
        if busy:
            busy.kill()
            busy.wait()


def measure_trig(args):
    """Default (the C library's cos and sin) against trig="numpy"."""
    scale = 0.05 if args.quick else 1.0
    steps = int(200_000 * scale)
    n, vsteps = 1024, max(int(5_000 * scale), 10)
    cases = [
        ("scalar (Python loop)", steps, [scalar_loop(qpole.CartPole(max_episode_steps=500, trig=t), steps)
                                          for t in ("libm", "numpy")]),
        (f"vector, {n} envs", n * vsteps, [vector_loop(qpole.vector.CartPole(n, trig=t), n, vsteps)
                                            for t in ("libm", "numpy")]),
        (f"vector, {n} envs, threads=1", n * vsteps,
         [vector_loop(qpole.vector.CartPole(n, threads=1, trig=t), n, vsteps) for t in ("libm", "numpy")]),
    ]
    print('| loop | default (libm) | trig="numpy" | numpy / default |\n|---|---|---|---|', flush=True)
    for name, work, fns in cases:
        libm, numpy_trig = best_in_turn(fns, args.repeats)
        unit = "steps" if name.startswith("scalar") else "env-steps"
        print(f"| {name} | {work / libm / 1e6:.3f} M {unit}/s | {work / numpy_trig / 1e6:.3f} M {unit}/s "
              f"| {libm / numpy_trig:.2f} |", flush=True)
    print(f"\n(load average at the end: {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs)")


def measure(args):
    scale = 0.05 if args.quick else 1.0
    rows = []

    def report(name, impl, work, seconds, unit):
        rate = work / seconds
        rows.append((name, impl, rate, unit))
        print(f"{name:28s} {impl:10s} {rate / 1e6:10.3f} M {unit}/s", flush=True)

    steps = int(200_000 * scale)
    # qpole's own time limit and Gymnasium's TimeLimit (as gymnasium.make adds it).
    report("scalar (Python loop)", "qpole", steps, best_of(scalar_loop(qpole.CartPole(max_episode_steps=500), steps), args.repeats), "steps")
    if gymnasium:
        g = gymnasium.wrappers.TimeLimit(CartPoleEnv(), 500)
        report("scalar (Python loop)", "gymnasium", steps, best_of(scalar_loop(g, steps), args.repeats), "steps")
        report("scalar, bare CartPoleEnv", "gymnasium", steps, best_of(scalar_loop(CartPoleEnv(), steps), args.repeats), "steps")
    for n, vsteps in ((8, 100_000), (256, 10_000)):
        vsteps = max(int(vsteps * scale), 10)
        report(f"vector, {n} envs", "qpole", n * vsteps,
               best_of(vector_loop(qpole.vector.CartPole(n), n, vsteps), args.repeats), "env-steps")
        if gymnasium:
            report(f"vector, {n} envs", "gymnasium", n * vsteps,
                   best_of(vector_loop(CartPoleVectorEnv(num_envs=n), n, vsteps), args.repeats), "env-steps")
    # The default splits these over the cores; threads=1 for comparison.
    for n, vsteps, short_gym in ((1024, 5_000, 300), (4096, 2_000, 100)):
        for label, qsteps, gsteps in (("", vsteps, vsteps), (", short loop", 1000, short_gym)):
            qsteps = max(int(qsteps * scale), 10)
            gsteps = max(int(gsteps * scale), 10)
            fns = [vector_loop(qpole.vector.CartPole(n), n, qsteps),
                   vector_loop(qpole.vector.CartPole(n, threads=1), n, qsteps)]
            if gymnasium:
                fns.append(vector_loop(CartPoleVectorEnv(num_envs=n), n, gsteps))
            times = best_in_turn(fns, args.repeats)
            report(f"vector, {n} envs{label}", "qpole", n * qsteps, times[0], "env-steps")
            report(f"vector, {n} envs{label}, threads=1", "qpole", n * qsteps, times[1], "env-steps")
            if gymnasium:
                report(f"vector, {n} envs{label}", "gymnasium", n * gsteps, times[2], "env-steps")
                report(f"vector, {n} envs{label}, threads=1", "gymnasium", n * gsteps, times[2], "env-steps")

    print("\n| loop | qpole | Gymnasium 1.4.0 | ratio |\n|---|---|---|---|")
    by = {}
    for name, impl, rate, unit in rows:
        by.setdefault(name, {})[impl] = (rate, unit)
    for name, d in by.items():
        q = d.get("qpole")
        g = d.get("gymnasium")
        if q is None:
            continue
        unit = q[1]
        gtxt = f"{g[0] / 1e6:.3f} M {unit}/s" if g else "-"
        ratio = f"{q[0] / g[0]:.1f}x" if g else "-"
        print(f"| {name} | {q[0] / 1e6:.3f} M {unit}/s | {gtxt} | {ratio} |")
    print("\n| loop | default / threads=1 |\n|---|---|")
    for name, d in by.items():
        one = by.get(name + ", threads=1", {}).get("qpole")
        if one and "qpole" in d:
            print(f"| {name} | {d['qpole'][0] / one[0]:.2f} |")
    print(f"\n(load average at the end: {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
