"""The state at lift-off: where the lift-off came from, each digit's grip and the load at that
instant (read from the samples up to it, :mod:`smds_cli.trials.reading`), the margin of eq. 5
and its standard error.

Eq. 5: Sm = F_n - F_t / (2 mu), F_n the grip per digit and F_t the load at lift-off. With a base
cell, F_t is the weight W (the paper's: nominal, or as the base measured it); with load sensors
it is the load they read at lift-off (from the load itself: the level it reached). The margin's
standard error adds, as independent parts:

- each grip's reading: the fit's noise and its shape bias, and its tare's error;
- the load's reading likewise over 2 mu (or the measured weight's error over 2 mu);
- the lift-off's error times what the margin does per second there: the grip's rate less the
  load's over 2 mu where the load is read at that instant (grip and load rising in proportion
  cancel), the grip's rate where F_t is W; on the load-force lift-off, whose instant moves
  with the level it crossed, that level's error enters through both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smds_cli.errors import TrialRejected
from smds_cli.trials.channels import Channels
from smds_cli.trials.liftoff import Liftoff, detect_liftoff, level_error
from smds_cli.trials.liftoff_load import detect_load_liftoff
from smds_cli.trials.liftoff_motion import detect_acceleration_liftoff, detect_position_liftoff
from smds_cli.trials.logs import TrialLog
from smds_cli.trials.reading import Reading, read_at
from smds_cli.trials.rig import LIFTOFF_SOURCES
from smds_cli.trials.sampling import TimeBase

SOURCE_CHANNEL = {"base": "base_gf", "position": "position_m", "acceleration": "acceleration_ms2", "load": "load_gf"}


def liftoff_source(log: TrialLog, source: str | None = None) -> str:
    """The lift-off's source: ``source`` (which the log must have), else the first of
    base, position, acceleration and load the log has."""
    have = [kind for kind in LIFTOFF_SOURCES if getattr(log, SOURCE_CHANNEL[kind]) is not None]
    if source is None:
        if not have:
            raise TrialRejected("bad_columns", "the log has no channel that gives the lift-off")
        return have[0]
    if source not in have:
        raise TrialRejected("bad_columns", f"the lift-off comes from the {source} channel, and the log has none")
    return source


def find_liftoff(
    source: str, time_s: np.ndarray, channels: Channels, baseline_s: float, hold_s: float, timing: TimeBase
) -> Liftoff:
    """The lift-off from its source's detector (each on the despiked channel)."""
    name = SOURCE_CHANNEL[source]
    values, noise, after = channels.values[name], channels.noise[name], channels.baseline
    if source == "base":
        return detect_liftoff(time_s, values, baseline_s, hold_s, True, noise, timing)
    detector = {"position": detect_position_liftoff, "acceleration": detect_acceleration_liftoff}
    return detector.get(source, detect_load_liftoff)(time_s, values, after, hold_s, noise, timing)


@dataclass(frozen=True, kw_only=True)
class LiftoffState:
    """Each digit's grip at lift-off, the chosen F_nm with its rate and its error from the
    readings (noise, bias, tare), F_t (gf), the margin and its standard error, and the samples
    read [start, stop) (never past the lift-off)."""

    thumb_gf: float
    index_gf: float
    grip_gf: float
    ft_gf: float
    margin_gf: float
    margin_error_gf: float
    start: int
    stop: int


def _tare_error(channels: Channels, name: str) -> float:
    return level_error(channels.noise[name], channels.baseline) if channels.baseline else 0.0


def _grip(readings: dict[str, Reading], channels: Channels, grip: str) -> tuple[float, float, float]:
    """F_nm by ``grip`` (thumb, index, mean or min), its rate, and its reading's standard error
    (the digits' noise and tares independent, their shape biases taken as alike)."""
    thumb, index = readings["grip_thumb_gf"], readings["grip_index_gf"]
    errors = {name: np.hypot(reading.noise_error, _tare_error(channels, name)) for name, reading in readings.items()}
    if grip == "mean":
        noise = np.hypot(errors["grip_thumb_gf"], errors["grip_index_gf"]) / 2.0
        bias = (thumb.bias_error + index.bias_error) / 2.0
        return (thumb.value + index.value) / 2.0, (thumb.rate + index.rate) / 2.0, float(np.hypot(noise, bias))
    digit = {"thumb": "grip_thumb_gf", "index": "grip_index_gf"}.get(grip)
    if digit is None:  # min: the digit reading less
        digit = "grip_thumb_gf" if thumb.value <= index.value else "grip_index_gf"
    chosen = readings[digit]
    return chosen.value, chosen.rate, float(np.hypot(errors[digit], chosen.bias_error))


def state_at_liftoff(
    time_s: np.ndarray,
    channels: Channels,
    liftoff: Liftoff,
    grip: str,
    weight_gf: float,
    weight_error_gf: float,
    cof: float,
    period_s: float | None = None,
) -> LiftoffState:
    """The grips (and on a rig with load sensors, the load) read at lift-off from the samples up
    to it, eq. 5's margin with ``weight_gf`` as F_t where no load sensor reads it (with its
    error ``weight_error_gf``, 0 for a nominal weight), and the margin's standard error;
    ``period_s``: the sample period of evenly spaced samples (None otherwise)."""
    names = ["grip_thumb_gf", "grip_index_gf"]
    load = channels.get("load_gf")
    if load is not None and liftoff.source in ("position", "acceleration"):
        names.append("load_gf")
    readings = {
        name: read_at(time_s, channels.values[name], liftoff.time_s, channels.noise[name], period_s) for name in names
    }
    fn, fn_rate, fn_error = _grip(readings, channels, grip)
    two_mu = 2.0 * cof
    timing = liftoff.time_error_s
    parts: tuple[float, ...]  # the margin's independent error parts, gf
    if "load_gf" in readings:  # F_t read at the instant: the timing error moves both
        ft = readings["load_gf"]
        ft_error = np.hypot(ft.error, _tare_error(channels, "load_gf"))
        parts = (fn_error, ft_error / two_mu, (fn_rate - ft.rate / two_mu) * timing)
        ft_gf = ft.value
    elif liftoff.source == "load":  # F_t is the level the load crossed, which also times the lift-off
        level_part = liftoff.level_error / abs(liftoff.slope) if np.isfinite(liftoff.slope) else 0.0
        rest = np.sqrt(max(timing**2 - level_part**2, 0.0))
        per_level = fn_rate / abs(liftoff.slope) - 1.0 / two_mu if np.isfinite(liftoff.slope) else -1.0 / two_mu
        parts = (fn_error, fn_rate * rest, per_level * liftoff.level_error, _tare_error(channels, "load_gf") / two_mu)
        ft_gf = liftoff.weight_measured_gf
    else:  # F_t is the weight
        parts = (fn_error, fn_rate * timing, weight_error_gf / two_mu)
        ft_gf = weight_gf
    margin = fn - ft_gf / two_mu
    start = min(reading.start for reading in readings.values())
    stop = max(reading.stop for reading in readings.values())
    return LiftoffState(
        thumb_gf=readings["grip_thumb_gf"].value,
        index_gf=readings["grip_index_gf"].value,
        grip_gf=fn,
        ft_gf=float(ft_gf),
        margin_gf=float(margin),
        margin_error_gf=float(np.sqrt(sum(float(part) ** 2 for part in parts))),
        start=start,
        stop=stop,
    )
