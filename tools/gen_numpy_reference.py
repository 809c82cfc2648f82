#!/usr/bin/python3
"""Records numpy's SeedSequence / PCG64 / Generator outputs for qpole's tests.

Run with Debian's numpy (the default `python3` on PATH may lack numpy):

    /usr/bin/python3 tools/gen_numpy_reference.py > tests/data/numpy_reference.json

What it records (checked by src/core/random_test.cc and src/env/cartpole_test.cc):
  * cartpole_resets: Gymnasium's CartPole reset(seed=s) draws
    Generator(PCG64(SeedSequence(s))).uniform(-0.05, 0.05, size=4), for seeds
    spread over [0, 2^64 - 1].
  * cartpole_reset_chains: reset(seed=s) followed by three unseeded resets,
    which continue the same generator (Gymnasium's np_random).
  * random_raw: PCG64(SeedSequence(s)).random_raw(n).
  * spawned: SeedSequence(s, spawn_key=key).generate_state(4, np.uint64) and
    the first raw outputs of PCG64 on it (qpole's MakeStream derivation).
  * generate_state32: SeedSequence(entropy).generate_state(n, np.uint32),
    entropy given both as an int and as its 32-bit words (least significant
    first), including entropy longer than the pool.
  * doubles / floats: Generator.random() and Generator.random(dtype=float32),
    and an interleaved sequence that exercises the buffered 32-bit half.
Everything is deterministic: the "random" seeds come from a fixed generator.
"""

import json
import sys

import numpy as np


def words_of(value):
    """numpy's _int_to_uint32_array: 32-bit words, least significant first."""
    if value == 0:
        return [0]
    words = []
    while value > 0:
        words.append(value & 0xFFFFFFFF)
        value >>= 32
    return words


def generator(seed, spawn_key=()):
    return np.random.Generator(
        np.random.PCG64(np.random.SeedSequence(seed, spawn_key=spawn_key)))


def main():
    fixed_seeds = [0, 1, 2, 3, 42, 1234, 2**31 - 1, 2**31, 2**32 - 1, 2**32,
                   2**32 + 1, 2**53 - 1, 2**53, 2**53 + 1, 2**63 - 1, 2**63,
                   2**63 + 1, 2**64 - 2, 2**64 - 1]
    picker = np.random.default_rng(20240612)
    random_seeds = [int(v) for v in picker.integers(
        0, 2**64 - 1, size=8, dtype=np.uint64, endpoint=True)]
    random_seeds += [int(v) for v in picker.integers(0, 2**32, size=4)]
    seeds = fixed_seeds + random_seeds

    out = {
        "generated_by": "tools/gen_numpy_reference.py",
        "numpy": np.__version__,
    }

    out["cartpole_resets"] = [
        {"seed": s, "state": [float(v) for v in generator(s).uniform(
            low=-0.05, high=0.05, size=(4,))]}
        for s in seeds
    ]

    chains = []
    for s in [0, 7, 42, 2**32 + 5, 2**64 - 1]:
        rng = generator(s)
        states = [[float(v) for v in rng.uniform(low=-0.05, high=0.05, size=(4,))]
                  for _ in range(4)]
        chains.append({"seed": s, "states": states})
    out["cartpole_reset_chains"] = chains

    out["random_raw"] = [
        {"seed": s, "values": [int(v) for v in
                               np.random.PCG64(np.random.SeedSequence(s)).random_raw(8)]}
        for s in [0, 1, 42, 2**32, 2**64 - 1]
    ]

    spawned = []
    for s, key in [(0, (1, 0)), (0, (2, 0)), (42, (1, 0)), (42, (4, 3)),
                   (12345, (9, 2**32 + 7)), (2**64 - 1, (5, 0)),
                   (2**40 + 3, (7, 3, 2)), (42, (0,))]:
        seq = np.random.SeedSequence(s, spawn_key=key)
        state = [int(v) for v in seq.generate_state(4, np.uint64)]
        raw = [int(v) for v in np.random.PCG64(seq).random_raw(4)]
        spawned.append({"seed": s, "spawn_key": list(key), "state64": state,
                        "raw": raw})
    out["spawned"] = spawned

    gen32 = []
    for entropy, n in [(0, 1), (0, 4), (1, 3), (42, 5), (42, 8), (2**32, 4),
                       (2**64 - 1, 17), (2**200 + 12345, 6),
                       (3 * 2**160 + 2**33 + 1, 9)]:
        seq = np.random.SeedSequence(entropy)
        gen32.append({"entropy_words": words_of(entropy), "n": n,
                      "values": [int(v) for v in seq.generate_state(n, np.uint32)]})
    out["generate_state32"] = gen32

    out["doubles"] = [
        {"seed": s, "values": [float(v) for v in generator(s).random(6)]}
        for s in [0, 1, 42, 2**63]
    ]
    out["floats"] = [
        {"seed": s, "values": [float(v) for v in
                               generator(s).random(7, dtype=np.float32)]}
        for s in [0, 1, 42, 2**63]
    ]
    # float32, double, float32, float32, double: the second float32 comes from
    # the buffered upper half of the first 64-bit output.
    mixed = []
    for s in [0, 42]:
        rng = generator(s)
        seq = []
        for kind in ["f", "d", "f", "f", "d", "f"]:
            if kind == "f":
                seq.append({"float": float(rng.random(dtype=np.float32))})
            else:
                seq.append({"double": float(rng.random())})
        mixed.append({"seed": s, "sequence": seq})
    out["mixed"] = mixed

    # json.dumps prints floats with repr(): the shortest decimal that parses
    # back to the same double, so the C++ side reads them bit-exactly.
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
