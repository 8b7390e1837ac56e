"""Diamond-square in plain numpy, the yardstick terrain_bench times the engine's generator against.

The method of docs/terrain.md with the edge boundary: float32 heights, normal displacements of
deviation d_k = 2^(-k H / 2) d at stage k, from numpy's default generator (so not the engine's
heights, only the same amount of work). Each stage is a few whole-array operations on strided
views, as a numpy user would write it; one thread.

    python3 bench/terrain_numpy.py [EXPONENT] [REPEATS]   # prints the best time in seconds

terrain_bench imports it and calls diamond_square(exponent, H, d, seed).
"""
import sys
import time

import numpy as np


def diamond_square(exponent, H, d, seed=0):
    n = 2 ** exponent
    rng = np.random.default_rng(seed)
    h = np.zeros((n + 1, n + 1), dtype=np.float32)
    h[::n, ::n] = rng.normal(0.0, d, (2, 2))
    half = n // 2
    stage = 1
    while half >= 1:
        step = 2 * half
        deviation = d * 0.5 ** (stage * H / 2)
        # Square step: centres of the squares of side `step`.
        corners = h[::step, ::step]
        means = (corners[:-1, :-1] + corners[:-1, 1:] + corners[1:, :-1] + corners[1:, 1:]) * 0.25
        h[half::step, half::step] = means + rng.normal(0.0, deviation, means.shape)
        # Diamond step, rows on the old lattice (points between two corners along x) ...
        rows = h[::step]
        left, right = rows[:, 0:-1:step], rows[:, step::step]
        sums = left + right
        counts = np.full(sums.shape, 2.0, dtype=np.float32)
        sums[1:] += h[half::step, half::step]      # the centre above
        sums[:-1] += h[half::step, half::step]     # the centre below
        counts[1:] += 1
        counts[:-1] += 1
        h[::step, half::step] = sums / counts + rng.normal(0.0, deviation, sums.shape)
        # ... and rows between them (points between two corners along y).
        columns = h[:, ::step]
        up, down = columns[0:-1:step], columns[step::step]
        sums = up + down
        counts = np.full(sums.shape, 2.0, dtype=np.float32)
        sums[:, 1:] += h[half::step, half::step]   # the centre to the left
        sums[:, :-1] += h[half::step, half::step]  # the centre to the right
        counts[:, 1:] += 1
        counts[:, :-1] += 1
        h[half::step, ::step] = sums / counts + rng.normal(0.0, deviation, sums.shape)
        half //= 2
        stage += 1
    return h


if __name__ == "__main__":
    exponent = int(sys.argv[1]) if len(sys.argv) > 1 else 12
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        diamond_square(exponent, 1.25, 15.0, 1)
        best = min(best, time.perf_counter() - start)
    print(f"{best:.4f}")
