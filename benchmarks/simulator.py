"""Batched exact simulator against a scipy.signal.lsim loop on the same (load, trajectory) pairs.

    python benchmarks/simulator.py [--pairs 1000] [--batch 25] [--seed 0] [--smoke]

Measured side by side in one run:

* the memory-bandwidth bound: writing the simulator's five outputs (u, u'', y,
  y', y'', float64) for every pair and sample once, as plain ``fill``s of
  the same buffers the simulator writes;
* the exact simulator, ``batch`` pairs a call (each call's output, 20 MB for
  25 pairs, is reused memory), and ``scipy.signal.lsim`` pair by pair on the
  same 0.1 ms grid, batch after batch in turn, so both see the same load of
  a shared machine;
* the exact simulator once with all pairs in one call (whose fresh output of
  5 x 8 bytes x pairs x samples first has to be paged in).

Prints the times, the ratios (target: >= 200x) and the largest relative
difference of the object position (target: <= 1e-6; lsim interpolates u
linearly between its samples, so part of the difference is lsim's own).
``--smoke`` runs 3 pairs in a few seconds (CI: the benchmark cannot rot).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from scipy import signal

import elastolab as el

OUTPUTS = 5  # u, u'', y, y', y'' (a Response)


def random_pairs(n: int, seed: int):
    """n random plants and TCP designs (solid/fbc/fbc_damping for a random design load)."""
    rng = np.random.default_rng(seed)
    plants, designs = [], []
    for _ in range(n):
        m, c = rng.uniform(0.05, 1.0), rng.uniform(200.0, 2000.0)
        plant = el.ElasticLoad(m, c, 2.0 * rng.uniform(0.0, 0.1) * np.sqrt(c * m))
        believed = el.ElasticLoad(m * rng.uniform(0.5, 1.5), c, plant.damping)
        ref = el.rest_to_rest(rng.uniform(0.1, 0.8), rng.uniform(0.2, 1.0))
        designs.append(el.design(str(rng.choice(["solid", "fbc", "fbc_damping"])), ref, believed))
        plants.append(plant)
    return designs, plants


def bandwidth_bound(pairs: int, batch: int, samples: int) -> float:
    """Seconds to write every output sample once: fill a (5, batch, samples) buffer per batch."""
    buffer = np.empty((OUTPUTS, batch, samples))
    buffer.fill(0.0)  # page it in first, as the simulator's reused outputs are
    start = time.perf_counter()
    for first in range(0, pairs, batch):
        buffer[:, : min(batch, pairs - first)].fill(1.0)
    return time.perf_counter() - start


def interleaved(designs, plants, t, batch: int, positions: np.ndarray) -> tuple[float, float, float]:
    """Seconds of the exact simulator and of lsim over all pairs, batch by batch, side by side.

    Each batch is simulated exactly (``batch`` pairs in one call; the positions are then copied
    into ``positions``, outside the timing, as lsim's output is not copied either) and then by
    lsim pair by pair, so that both see the same machine load.
    Returns both times and the largest relative difference of y.
    """
    ours, theirs, worst = 0.0, 0.0, 0.0
    for first in range(0, len(designs), batch):
        rows = slice(first, first + batch)
        start = time.perf_counter()
        response = el.simulate(designs[rows], plants[rows], t)
        ours += time.perf_counter() - start
        positions[rows] = response.position  # kept for the comparison, outside the timing
        for i in range(first, min(first + batch, len(designs))):
            g = plants[i].transfer_function()
            start = time.perf_counter()
            _, y, _ = signal.lsim((g.num[0][0], g.den[0][0]), designs[i](t), t)
            theirs += time.perf_counter() - start
            worst = max(worst, np.max(np.abs(positions[i] - y)) / np.max(np.abs(y)))
    return ours, theirs, worst


def exact_in_one_call(designs, plants, t) -> tuple[float, np.ndarray]:
    start = time.perf_counter()
    response = el.simulate(designs, plants, t)
    return time.perf_counter() - start, response.position[:1].copy()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=1000)
    parser.add_argument("--batch", type=int, default=25, help="pairs per simulator call")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--smoke", action="store_true", help="3 pairs: a few seconds")
    args = parser.parse_args(argv)
    if args.smoke:
        args.pairs = 3
    if args.pairs < 1 or args.batch < 1:
        parser.error("--pairs and --batch must be >= 1")
    designs, plants = random_pairs(args.pairs, args.seed)
    t = np.arange(0.0, 2.0, 1e-4)  # every move ends by 1 s; 1 s of swing after
    positions = np.empty((args.pairs, t.size))
    positions.fill(0.0)  # paged in now: its first touch is not the simulator's time

    el.simulate(designs[: args.batch], plants[: args.batch], t)  # warm-up: imports, first buffers
    bound = bandwidth_bound(args.pairs, args.batch, t.size)
    ours, lsim, worst = interleaved(designs, plants, t, args.batch, positions)
    one_call, first_row = exact_in_one_call(designs, plants, t)
    assert np.array_equal(first_row[0], positions[0]), "one call and batches must agree exactly"

    megabytes = OUTPUTS * 8 * args.pairs * t.size / 1e6
    print(f"pairs: {args.pairs}, samples each: {t.size} (0.1 ms step over 2 s), "
          f"{OUTPUTS} outputs: {megabytes:.0f} MB")
    print(f"memory-bandwidth bound (write every output once): {bound:8.3f} s "
          f"({megabytes / 1e3 / bound:.1f} GB/s)")
    print(f"elastolab exact, {args.batch} pairs a call     : {ours:8.3f} s   ({ours / bound:.1f} x the bound)")
    print(f"elastolab exact, all pairs in one call  : {one_call:8.3f} s   (fresh {megabytes:.0f} MB output)")
    print(f"scipy.signal.lsim loop                  : {lsim:8.3f} s")
    print(f"speed ratio lsim / exact ({args.batch} a call)   : {lsim / ours:8.1f} x   (target >= 200 x)")
    print(f"speed ratio lsim / exact (one call)     : {lsim / one_call:8.1f} x")
    print(f"largest relative difference of y        : {worst:.2e}   (target <= 1e-6)")
    return 0 if worst <= 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
