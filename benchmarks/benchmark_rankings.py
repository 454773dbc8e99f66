"""What in the benchmark's model could make its ranking come out otherwise: the default scenario
with one thing changed at a time (bump size, friction-loss probability, slip latency, servo gain,
fragility, carry, kinetic friction), every controller's success, drop and crush rates, and where
the paper's SMDS sits against the fixed:K curve at its own mean grip. Prints Markdown tables
(docs/benchmark.md has them as measured).

    python benchmarks/benchmark_rankings.py [--episodes 20000] [--seed 1]
"""

from __future__ import annotations

import argparse

import numpy as np

from smds_cli.control.benchmark import run_benchmark
from smds_cli.control.controllers import parse_controllers
from smds_cli.control.scenarios import load_scenario, override

SHOWN = "paper,hybrid:paper,human,reactive,reactive:gain_per_s=20,fixed:0.1,fixed:0.2,fixed:0.4,oracle"
CURVE = ",fixed:0.05,fixed:0.15,fixed:0.3,fixed:0.6,fixed:0.8"
VARIANTS = {  # name: parameters changed from the default (everyday)
    "default (everyday)": {},
    "no bumps": {"bump_probability": 0.0},
    "big bumps (p 0.8, 100-600 gf)": {"bump_probability": 0.8, "bump_gf": {"log_uniform": [100, 600]}},
    "no friction loss": {"friction_loss_probability": 0.0},
    "friction loss always (0-30 %)": {"friction_loss_probability": 1.0},
    "latency 10-20 ms": {"slip_latency_s": {"uniform": [0.01, 0.02]}},
    "latency 30-50 ms": {"slip_latency_s": {"uniform": [0.03, 0.05]}},
    "latency 150-200 ms": {"slip_latency_s": {"uniform": [0.15, 0.2]}},
    "nothing fragile": {"fragile_fraction": 0.0},
    "fragile 60 %": {"fragile_fraction": 0.6},
    "calm carry (peak <= 0.08 g)": {
        "move_distance_m": {"uniform": [0.05, 0.2]},
        "move_duration_s": {"uniform": [1.2, 2.0]},
    },
    "brisk carry (0.3-0.6 g)": {
        "move_distance_m": {"uniform": [0.2, 0.3]},
        "move_duration_s": {"uniform": [0.6, 0.75]},
    },
    "mu_k = mu_s (no kinetic drop)": {"kinetic_ratio": 1.0},
    "mu_k = mu_s, latency 10-20 ms": {"kinetic_ratio": 1.0, "slip_latency_s": {"uniform": [0.01, 0.02]}},
    "static (the paper's setting)": "static",
}


def curve_at(summary, excess: float, rate: str) -> float:
    """The fixed:K curve's ``rate`` at a mean excess grip (linear between its points)."""
    fixed = summary[summary["controller"].str.fullmatch(r"fixed:[0-9.]+")].sort_values("mean_excess_pct")
    return float(np.interp(excess, fixed["mean_excess_pct"], fixed[rate]))


def run(name: str, changes, episodes: int, seed: int):
    task = load_scenario(changes) if isinstance(changes, str) else override(load_scenario(), name, **changes)
    return run_benchmark(parse_controllers(SHOWN + CURVE), task, episodes, seed=seed, keep_episodes=False).summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    shown = SHOWN.split(",")
    print("success rate (drop / crush), over the feasible episodes; the last column: the paper's drop and")
    print("success rates minus the fixed:K curve's at the paper's own mean excess grip (a negative drop, a")
    print("positive success: the SMDS beats a constant margin of the same mean)\n")
    print("| scenario | " + " | ".join(shown) + " | ranking (success) | paper - curve: drop, success |")
    print("|---" * (len(shown) + 3) + "|")
    for name, changes in VARIANTS.items():
        summary = run(name, changes, args.episodes, args.seed).set_index("controller")
        rates = summary[["success_rate", "drop_rate", "crush_rate"]].to_numpy()
        index = {c: k for k, c in enumerate(summary.index)}
        cells = [f"{rates[index[c], 0]:.3f} ({rates[index[c], 1]:.3f} / {rates[index[c], 2]:.3f})" for c in shown]
        ranking = " > ".join(
            summary.loc[[c for c in shown if c != "oracle"], "success_rate"].sort_values(ascending=False).index
        )
        excess = summary.loc["paper", "mean_excess_pct"]
        gaps = [
            summary.loc["paper", r] - curve_at(summary.reset_index(), excess, r) for r in ("drop_rate", "success_rate")
        ]
        print(f"| {name} | " + " | ".join(cells) + f" | {ranking} | {gaps[0]:+.3f}, {gaps[1]:+.3f} |", flush=True)


if __name__ == "__main__":
    main()
