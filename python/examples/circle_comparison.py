"""The circle of Sec. 4.1 (Fig. 1) from Python: the hybrid law against the non-hybrid one from the
bad point p# = (0, -1), and their Monte Carlo success rates from uniformly drawn initial states.

    python examples/circle_comparison.py [figure.png] [--runs N] [--record circle.rrd]

In a notebook, the recording opens inline in Rerun's viewer (rerun-sdk==0.36.3):

    import rerun as rr
    rr.init("synseek", spawn=False)
    rr.log_file_from_path("circle.rrd")
    rr.notebook_show(width=1000, height=600)
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; a notebook shows the figure itself
import matplotlib.pyplot as plt

import synseek

HYBRID, NONHYBRID = "hybrid", "nonhybrid"
COLOURS = {HYBRID: "tab:red", NONHYBRID: "tab:blue"}  # the paper's: hybrid red, non-hybrid blue


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", nargs="?", default="circle_comparison.png", type=Path)
    parser.add_argument("--runs", type=int, default=200, help="Monte Carlo initial states")
    parser.add_argument("--record", type=Path, default=None, help="also write the run's Rerun recording")
    args = parser.parse_args()

    result = synseek.run("circle", controllers=[HYBRID, NONHYBRID], record=args.record)
    study = synseek.monte_carlo("circle", args.runs, controllers=[HYBRID, NONHYBRID])

    fig, (ax_angle, ax_theta, ax_rates) = plt.subplots(1, 3, figsize=(15, 4.5), width_ratios=[3, 2, 1.4])
    for controller in (HYBRID, NONHYBRID):
        arc = result.arcs[controller].to_pydict()
        # In [0, 2π): neither law's path crosses the angle 0, so the curves are continuous.
        angle = [math.atan2(x2, x1) % (2 * math.pi) for x1, x2 in zip(arc["x1"], arc["x2"])]
        ax_angle.plot(arc["t"], angle, color=COLOURS[controller], label=controller, linewidth=1)
        if controller == HYBRID:
            ax_theta.step(arc["t"], arc["theta_1"], where="post", color="black", linewidth=1)
    ax_angle.axhline(math.pi / 2, color="grey", linestyle="--", linewidth=1, label="target p* = (0, 1)")
    ax_angle.axhline(3 * math.pi / 2, color="grey", linestyle=":", linewidth=1, label="bad point p# = (0, -1)")
    ax_angle.set(xlabel="t (s)", ylabel="angle of p on S1 (rad, in [0, 2π))", title="circle: hybrid vs non-hybrid")
    ax_angle.legend(loc="center right", fontsize="small")
    ax_theta.set(xlabel="t (s)", ylabel="θ1", title="the unknown control direction θ1(t)", yticks=[-1, 0, 1])

    stats = {c["controller"]: c for c in study.summary["controllers"]}
    names = [HYBRID, NONHYBRID]
    rates = [stats[c]["success_rate"] for c in names]
    low = [r - stats[c]["wilson_95"][0] for c, r in zip(names, rates)]
    high = [stats[c]["wilson_95"][1] - r for c, r in zip(names, rates)]
    ax_rates.bar(names, rates, color=[COLOURS[c] for c in names], yerr=[low, high], capsize=6)
    ax_rates.set(ylim=(0, 1.05), ylabel="success rate (95% Wilson)", title=f"Monte Carlo, {args.runs} starts")

    fig.tight_layout()
    fig.savefig(args.figure, dpi=110)
    verdicts = {r["controller"]: r["final_distance"] for r in result.summary["runs"]}
    print(f"final distance {verdicts}; success rates {dict(zip(names, rates))}; figure {args.figure}")


if __name__ == "__main__":
    main()
