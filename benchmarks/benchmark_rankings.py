"""What in the benchmark's model could make its ranking come out otherwise: the default scenario
with one thing changed at a time (carry, bumps, friction loss, slip latency and kinetic friction,
the sensors' noise, the hold's control step, fragility), every controller's success, drop and
crush rates, the best of each kind of controller, and where the paper's SMDS and its load
follower sit against the constant margins at their own mean grip. Prints Markdown tables
(docs/benchmark.md has them as measured).

    python benchmarks/benchmark_rankings.py [--episodes 20000] [--seed 1] [--only NAME ...]
"""

from __future__ import annotations

import argparse

import numpy as np

from smds_cli.control.benchmark import run_benchmark
from smds_cli.control.controllers import parse_controllers
from smds_cli.control.scenarios import load_scenario, override

KINDS = {  # kind of controller: its members here
    "constant margin": [f"fixed:{k:g}" for k in (0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.6, 0.8)],
    "SMDS, open-loop": ["paper"],
    "slip feedback": ["reactive", "paper+reactive", "fixed:0.2+reactive"],
    "load feed-forward + feedback": ["hybrid:paper"] + [f"hybrid:fixed:{k:g}" for k in (0.1, 0.15, 0.2, 0.3, 0.4)],
}  # hybrid:fixed:0.15 and 0.3: the curve bends between 0.1 and 0.2, where hybrid:paper's grip falls
SHOWN = ["paper", "paper+reactive", "hybrid:paper", "hybrid:fixed:0.2", "human", "reactive"]
SHOWN += ["fixed:0.1", "fixed:0.2", "fixed:0.4", "fixed:0.6"]
FAST_CARRY = {"move_distance_m": {"uniform": [0.2, 0.3]}, "move_duration_s": {"uniform": [0.6, 0.75]}}
QUICK_SLIP = {"kinetic_ratio": 1.0, "slip_latency_s": {"uniform": [0.01, 0.02]}}
GOOD_SENSOR = {"noise_relative": 0.005, "noise_gf": 0.5}
VARIANTS = {  # name: parameters changed from the default (everyday), or a named scenario
    "default (everyday)": {},
    "static (the paper's setting)": "static",
    "static, fragile 60 %": ("static", {"fragile_fraction": 0.6}),
    "no carry": {"move_distance_m": 0.0},
    "fast carry (0.3-0.6 g)": FAST_CARRY,
    "fast carry, good sensor (0.5 % + 0.5 gf)": {**FAST_CARRY, **GOOD_SENSOR},
    "carry 0.6-1.6 s (0.01-0.48 g), good sensor, fragile 60 %": {
        "move_duration_s": {"uniform": [0.6, 1.6]},
        "fragile_fraction": 0.6,
        **GOOD_SENSOR,
    },
    "no bumps": {"bump_probability": 0.0},
    "big bumps (p 0.8, 100-600 gf)": {"bump_probability": 0.8, "bump_gf": {"log_uniform": [100, 600]}},
    "no friction loss": {"friction_loss_probability": 0.0},
    "friction loss always (0-30 %)": {"friction_loss_probability": 1.0},
    "latency 10-20 ms": {"slip_latency_s": {"uniform": [0.01, 0.02]}},
    "mu_k = mu_s": {"kinetic_ratio": 1.0},
    "mu_k = mu_s, latency 10-20 ms": QUICK_SLIP,
    "mu_k = mu_s, latency 10-20 ms, fragile 60 %": {**QUICK_SLIP, "fragile_fraction": 0.6},
    "sensor noise 0": {"noise_relative": 0.0, "noise_gf": 0.0},
    "sensor noise 5 % + 5 gf": {"noise_relative": 0.05, "noise_gf": 5.0},
    "hold control step 50 ms": {"hold_step_s": 0.05},
    "nothing fragile": {"fragile_fraction": 0.0},
}


def curve_at(summary, excess: float, rate: str, prefix: str = "fixed:") -> float:
    """The ``prefix``K curve's ``rate`` at a mean excess grip (linear between its points)."""
    pattern = prefix.replace("+", r"\+") + r"[0-9.]+"
    fixed = summary[summary["controller"].str.fullmatch(pattern)].sort_values("mean_excess_pct")
    return float(np.interp(excess, fixed["mean_excess_pct"], fixed[rate]))


def scenario_of(name: str, changes):
    if isinstance(changes, str):
        return load_scenario(changes)
    if isinstance(changes, tuple):
        return override(load_scenario(changes[0]), name, **changes[1])
    return override(load_scenario(), name, **changes)


def run(name: str, changes, episodes: int, seed: int):
    labels = list(dict.fromkeys(SHOWN + [c for members in KINDS.values() for c in members] + ["oracle"]))
    task = scenario_of(name, changes)
    return run_benchmark(parse_controllers(",".join(labels)), task, episodes, seed=seed, keep_episodes=False).summary


def cell(summary, label: str) -> str:
    row = summary.loc[label]
    return f"{row['success_rate']:.3f} ({row['drop_rate']:.3f} / {row['crush_rate']:.3f})"


def best_of_kinds(summary) -> list[str]:
    """Per kind, its best member by success rate and that rate; the kind that wins is in bold."""
    best = {kind: summary.loc[members, "success_rate"].idxmax() for kind, members in KINDS.items()}
    top = max(best.values(), key=lambda label: summary.loc[label, "success_rate"])
    cells = []
    for label in best.values():
        text = f"{label} {summary.loc[label, 'success_rate']:.3f}"
        cells.append(f"**{text}**" if label == top else text)
    return cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--only", nargs="*", help="variants to run (default: all)")
    args = parser.parse_args()
    print("success rate (drop / crush) over the feasible episodes, then the best of each kind of controller")
    print("(the winner in bold), then the success rate minus the constant-margin curve's at the same mean")
    print("excess grip: paper against fixed:K, hybrid:paper against hybrid:fixed:K (positive: above it)\n")
    print("| scenario | " + " | ".join(SHOWN) + " | " + " | ".join(KINDS) + " | paper - curve | hybrid - curve |")
    print("|---" * (len(SHOWN) + len(KINDS) + 3) + "|")
    for name, changes in VARIANTS.items():
        if args.only and name not in args.only:
            continue
        summary = run(name, changes, args.episodes, args.seed)
        indexed = summary.set_index("controller")
        gaps = []
        for label, prefix in (("paper", "fixed:"), ("hybrid:paper", "hybrid:fixed:")):
            excess = indexed.loc[label, "mean_excess_pct"]
            gaps.append(indexed.loc[label, "success_rate"] - curve_at(summary, excess, "success_rate", prefix))
        cells = [cell(indexed, label) for label in SHOWN] + best_of_kinds(indexed)
        print(f"| {name} | " + " | ".join(cells) + f" | {gaps[0]:+.3f} | {gaps[1]:+.3f} |", flush=True)


if __name__ == "__main__":
    main()
