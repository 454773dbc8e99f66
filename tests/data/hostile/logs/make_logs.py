"""Write the hostile logs of this folder from formulas (tests/trials/shapes.py), deterministically:

    python tests/data/hostile/logs/make_logs.py

Every log is one trial at 300 gf / CoF 0.55 (slip grip W / (2 mu) = 272.7 gf): the thumb reads the
slip grip + 60 gf at lift-off, the index + 20 gf (so the mean grip's margin is 40 gf, the thumb's
60, the index's 20), minimum-jerk forces at 500 Hz with 0.2 gf of noise; then each file breaks it
in one way (README.md lists what each exercises and what must happen).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[3]))

from smds_cli.trials.logs import GF_PER_NEWTON, TrialLog  # noqa: E402
from tests.trials.shapes import Profile, Trace, grip_scaled, sample  # noqa: E402

WEIGHT_GF, COF, RATE_HZ = 300.0, 0.55, 500
HEADER = "time_s,grip_thumb_gf,grip_index_gf,base_gf"


def reference() -> tuple[TrialLog, float]:
    load = Profile("minjerk", 0.45, 0.8, 1.3 * WEIGHT_GF)
    liftoff_s = load.when(WEIGHT_GF)
    slip = WEIGHT_GF / (2.0 * COF)
    thumb = grip_scaled(Profile("minjerk", 0.40, 1.0, 1.0), liftoff_s, slip + 60.0)
    index = grip_scaled(Profile("minjerk", 0.41, 0.99, 1.0), liftoff_s, slip + 20.0)
    return sample(Trace(load, thumb, index, WEIGHT_GF), RATE_HZ, 1.6, 0.2, seed=17), liftoff_s


def lines(log: TrialLog, order=(0, 1, 2, 3), fmt="{:.4f},{:.2f},{:.2f},{:.2f}") -> list[str]:
    columns = [log.time_s, log.grip_thumb_gf, log.grip_index_gf, log.base_gf]
    return [fmt.format(*(columns[k][i] for k in order)) for i in range(log.time_s.size)]


def keep(log: TrialLog, mask: np.ndarray) -> TrialLog:
    return TrialLog(log.time_s[mask], log.grip_thumb_gf[mask], log.grip_index_gf[mask], log.base_gf[mask], 0)


def write(name: str, header: str, body: list[str], note: str) -> None:
    text = f"# hostile case {name}: {note}\n{header}\n" + "\n".join(body) + "\n"
    (HERE / name).write_text(text)


def main() -> None:
    log, liftoff_s = reference()
    t = log.time_s
    write("reference.csv", HEADER, lines(log), "the unbroken trial")
    write(
        "columns_any_order.csv",
        "base_gf,grip_index_gf,grip_thumb_gf,time_s",
        lines(log, (3, 2, 1, 0), "{:.2f},{:.2f},{:.2f},{:.4f}"),
        "the four channels in reverse order",
    )
    write(
        "quoted_comma_header.csv",
        'time_s,"sync, V",grip_thumb_gf,grip_index_gf,base_gf',
        [f"{t[i]:.4f},{i % 2},{row.split(',', 1)[1]}" for i, row in enumerate(lines(log))],
        "a quoted comma in a column name",
    )
    write(
        "fully_quoted.csv",
        '"time_s","grip_thumb_gf","grip_index_gf","base_gf"',
        lines(log, fmt='"{:.4f}","{:.2f}","{:.2f}","{:.2f}"'),
        "every name and value quoted",
    )
    newtons = TrialLog(t, log.grip_thumb_gf / GF_PER_NEWTON, log.grip_index_gf / GF_PER_NEWTON, log.base_gf, 0)
    write(
        "thumb_in_newtons.csv",
        "time_s,grip_thumb_N,grip_index_N,base_gf",
        lines(newtons, fmt="{:.4f},{:.6f},{:.6f},{:.2f}"),
        "grips in newtons",
    )
    gap = (t > liftoff_s - 0.15) & (t < liftoff_s + 0.15)
    write("gap_at_liftoff.csv", HEADER, lines(keep(log, ~gap)), "no samples for 300 ms around lift-off")
    hold = (t > liftoff_s + 0.05) & (t < liftoff_s + 0.15)
    write("gap_in_hold.csv", HEADER, lines(keep(log, ~hold)), "no samples for 100 ms in the in-air hold")
    preload = (t > 0.25) & (t < 0.31)
    write("gap_in_preload.csv", HEADER, lines(keep(log, ~preload)), "no samples for 60 ms before contact")
    slower = (t < liftoff_s + 0.03) | (np.arange(t.size) % 5 == 0)
    write("rate_change.csv", HEADER, lines(keep(log, slower)), "500 Hz, then 100 Hz from 30 ms after lift-off")
    write(
        "milliseconds.csv",
        HEADER,
        lines(
            TrialLog(1000.0 * t, log.grip_thumb_gf, log.grip_index_gf, log.base_gf, 0),
            fmt="{:.1f},{:.2f},{:.2f},{:.2f}",
        ),
        "time_s in milliseconds",
    )
    seven = ["0,0,0,300", "0.1,0,0,300", "0.2,0,0,300", "0.3,0,0,300", "0.5,322.7,322.7,0", "0.51,322.7,322.7,0"]
    write("seven_rows.csv", HEADER, seven + ["0.71,322.7,322.7,0"], "no loading phase, a jump into the air")
    clipped = TrialLog(t, log.grip_index_gf, np.minimum(log.grip_thumb_gf, 320.0), log.base_gf, 0)
    write(
        "index_saturated.csv",
        HEADER,
        lines(clipped),
        "the digits' formulas swapped (the index the stronger) and the index clipped at 320 gf (--limit-gf 320)",
    )
    glitch = log.grip_thumb_gf.copy()
    glitch[int(np.searchsorted(t, 0.8))] = 5000.0
    write(
        "glitch_5000.csv",
        HEADER,
        lines(TrialLog(t, glitch, log.grip_index_gf, log.base_gf, 0)),
        "one 5000 gf sample in the thumb",
    )
    body = lines(log)
    write("duplicate_channel.csv", HEADER + ",base_gf", [f"{row},0" for row in body], "base_gf named twice")
    write("both_units.csv", HEADER + ",grip_thumb_N", [f"{row},0" for row in body], "grip_thumb in gf and in N")
    write("unclosed_quote.csv", 'time_s,"grip_thumb_gf,grip_index_gf,base_gf', body, "an unclosed quote in the header")
    huge = list(body)
    huge[400] = f"{t[400]:.4f},1e300,{log.grip_index_gf[400]:.2f},{log.base_gf[400]:.2f}"
    write("one_huge_value.csv", HEADER, huge, "one reading of 1e300 gf")
    holes = [row if i % 20 else row.rsplit(",", 1)[0] + "," for i, row in enumerate(body)]
    write("empty_cells.csv", HEADER, holes, "every 20th row's base missing")
    backwards = list(body)
    backwards[300], backwards[301] = backwards[301], backwards[300]
    write("out_of_order.csv", HEADER, backwards, "two rows swapped")
    flat = [row.rsplit(",", 1)[0] + ",300.00" for row in body]
    write("constant_base.csv", HEADER, flat, "the base never moves")
    write("three_rows.csv", HEADER, body[:3], "three samples")


if __name__ == "__main__":
    main()
