"""A study split over worker processes, as on a cluster's nodes, put back together with
``synseek.merge``: the grid of where the non-hybrid law is held on the circle (the README's grid),
each shard in a process of its own, and a Monte Carlo from a ball around the bad point p#.

    python examples/sharded_study.py [--workers N] [--seeds N] [--runs N]

``concurrent.futures`` here; with Dask, ``client.map(shard, range(1, n + 1))`` and
``client.gather`` are the same two lines. Each shard is a pure function of (scenario, study, k, n),
so the merged result is the single machine's, byte for byte, whatever ran where (the script checks
it against one call on this machine).
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from functools import partial

import synseek

VARY = {"perturbation.amplitude": [2, 3, 4, 5, 6], "perturbation.radius": [0.2, 0.3, 0.4]}
CONTROLLERS = ["nonhybrid", "hybrid"]


def grid_shard(k: int, n: int, seeds: int) -> synseek.StudyResult:
    """Shard k of n of the grid, on one thread (the processes share the cores)."""
    return synseek.sweep_grid("circle", VARY, seeds=range(1, seeds + 1), controllers=CONTROLLERS, threads=1, shard=(k, n))


def ball_shard(k: int, n: int, runs: int) -> synseek.StudyResult:
    """Shard k of n of a Monte Carlo from the ball of radius 0.2 around p#."""
    return synseek.monte_carlo("circle", runs, start="ball:bad:0.2", controllers=CONTROLLERS, threads=1, shard=(k, n))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=4, help="worker processes, one shard each")
    parser.add_argument("--seeds", type=int, default=10, help="seeds per grid cell")
    parser.add_argument("--runs", type=int, default=1000, help="starts of the Monte Carlo")
    args = parser.parse_args()
    n = args.workers
    with ProcessPoolExecutor(max_workers=n) as pool:
        grid = synseek.merge(list(pool.map(partial(grid_shard, n=n, seeds=args.seeds), range(1, n + 1))))
        ball = synseek.merge(list(pool.map(partial(ball_shard, n=n, runs=args.runs), range(1, n + 1))))

    table = grid.to_pandas()
    rates = table.pivot_table(index=["perturbation.amplitude"], columns=["controller", "perturbation.radius"], values="success_rate")
    print("success rate per cell (rows: the pull's amplitude a; columns: controller, radius r)")
    print(rates.to_string(float_format=lambda x: f"{x:.1f}"))
    for c in ball.summary["controllers"]:
        low, high = c["wilson_95"]
        print(f"{c['controller']:>10} from the ball around p#: {100 * c['success_rate']:.1f} % reach the target [{100 * low:.1f}, {100 * high:.1f}]")

    # The same studies in one call on this machine: byte for byte the merged ones.
    one = synseek.sweep_grid("circle", VARY, seeds=range(1, args.seeds + 1), controllers=CONTROLLERS)
    assert grid.summary == one.summary and grid.table.equals(one.table), "the merged grid differs from one call's"
    one = synseek.monte_carlo("circle", args.runs, start="ball:bad:0.2", controllers=CONTROLLERS)
    assert ball.summary == one.summary and ball.table.equals(one.table), "the merged Monte Carlo differs from one call's"
    print(f"merged from {n} processes: identical to one call")


if __name__ == "__main__":
    main()
