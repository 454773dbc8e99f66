"""The grip-lift events on smds synth's realistic traces, against the contact and load-start
times the generator planted (truth from its formulas; the detector never sees them).

    python benchmarks/events_on_synth.py [--trials 120] [--seed 5] [--noise-gf 0.5]

Each trial draws a weight (300, 500, 700 gf), a CoF (0.07-0.75) and a margin of 40 gf, builds a
1 kHz bell trace (smds_cli.trials.traces.grip_lift_trace: a preload, bell-shaped loading, lift-off
while the load rises), adds Gaussian noise to every channel and analyses it.
"""

from __future__ import annotations

import argparse

import numpy as np

from smds_cli.errors import TrialRejected
from smds_cli.trials.logs import TrialLog
from smds_cli.trials.traces import grip_lift_trace
from smds_cli.trials.trial import analyse_log

COFS = (0.07, 0.14, 0.28, 0.5, 0.75)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=120)
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--noise-gf", type=float, default=0.5)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    errors = {cof: [] for cof in COFS}
    rejected = 0
    for _ in range(args.trials):
        weight, cof = float(rng.choice([300.0, 500.0, 700.0])), float(rng.choice(COFS))
        time_s, channels, times = grip_lift_trace(rng, weight, cof, weight / (2.0 * cof) + 40.0, 1000.0)
        noisy = [channels[name] + rng.normal(0.0, args.noise_gf, time_s.size) for name in channels]
        try:
            result = analyse_log(TrialLog(time_s, *noisy, 0), weight, cof)
        except TrialRejected:
            rejected += 1
            continue
        # The thumb's contact is planted at contact_s (the index's up to 15 ms later, not recorded).
        touch = abs(result["touch_thumb_s"] - times.contact_s)
        errors[cof].append((touch, abs(result["load_start_s"] - times.load_start_s)))
    print("| CoF | trials | thumb touch abs. error median / max (ms) | load start abs. error median / max (ms) |")
    print("|---|---|---|---|")
    for cof, rows in errors.items():
        ms = 1000.0 * np.array(rows)
        print(
            f"| {cof:g} | {len(rows)} | {np.median(ms[:, 0]):.1f} / {ms[:, 0].max():.1f} "
            f"| {np.median(ms[:, 1]):.1f} / {ms[:, 1].max():.1f} |"
        )
    print(f"{rejected} of {args.trials} trials rejected")


if __name__ == "__main__":
    main()
