"""The grip between control steps: it moves toward the command at the actuator's rate, at most
``rate`` gf/s, and then stays (a ramp, then a flat). Its value, its time integral and when it
passes a force have closed forms, which both the lift and the hold use."""

from __future__ import annotations

import numpy as np


def ramp_value(start_gf, command_gf, rate_gfs, time_s) -> np.ndarray:
    """The grip ``time_s`` after it set off from ``start_gf`` toward ``command_gf``."""
    step = np.asarray(rate_gfs, dtype=float) * np.asarray(time_s, dtype=float)
    return start_gf + np.clip(np.asarray(command_gf) - start_gf, -step, step)


def ramp_integral(start_gf, command_gf, rate_gfs, time_s) -> np.ndarray:
    """The integral of the grip over the first ``time_s`` of the ramp (gf s)."""
    start, command = np.asarray(start_gf, dtype=float), np.asarray(command_gf, dtype=float)
    time = np.asarray(time_s, dtype=float)
    reach = np.minimum(np.abs(command - start) / rate_gfs, time)  # while the grip still moves
    moving = start * reach + np.sign(command - start) * rate_gfs * reach**2 / 2.0
    return moving + command * (time - reach)


def ramp_crossing(start_gf, end_gf, rate_gfs, force_gf) -> np.ndarray:
    """When a rising grip from ``start_gf`` to ``end_gf`` first passes ``force_gf`` (0 if it starts
    above it; NaN if it never does)."""
    start, end = np.asarray(start_gf, dtype=float), np.asarray(end_gf, dtype=float)
    time = np.where(start > force_gf, 0.0, (force_gf - start) / rate_gfs)
    return np.where(np.maximum(start, end) > force_gf, time, np.nan)
