"""One trial's log to its lift-off, grip force and safety margin (eq. 5, eq. 7), its status, and
the standard grip-lift events (:mod:`smds_cli.trials.events`).

A trial's status says whether its margin can be used: ``ok``; ``saturated`` (either grip cell,
despiked, at its limit before lift-off or among the samples F_nm is read from: the margin is
unknown, the point becomes OL); ``implausible`` (a margin below zero beyond its measurement
error, which no real lift-off can have: the object would slip); or a rejection (``no_baseline``,
``no_liftoff``, ``gap``, ``bad_time`` for a rate past 100 kHz, and the log reader's statuses).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from smds_cli.errors import TrialRejected, TrialSetError, check_settings
from smds_cli.trials.baseline import MIN_BASELINE_SAMPLES, baseline_samples, is_quiet, median, noise_sd_gf
from smds_cli.trials.despiking import despiked
from smds_cli.trials.events import TIMING_COLUMNS, Forces, timing_events
from smds_cli.trials.liftoff import Liftoff, detect_liftoff
from smds_cli.trials.local_fit import read_window, value_at
from smds_cli.trials.logs import TrialLog, usable_log
from smds_cli.trials.margins import safety_margin_gf, safety_margin_pct, slip_grip_force_gf
from smds_cli.trials.optimum import OptimumOptions
from smds_cli.trials.sampling import Gap, gaps, on_uniform_grid, overlapping, rate_problem, time_base

GripChoice = Literal["thumb", "index", "mean", "min"]
WeightSource = Literal["nominal", "measured"]

GRIP_HALF_WIDTH_S = 0.025  # the grip's local fit at lift-off spans at most this either side
NEAR_LIMIT_SHARE = 0.97  # a grip reading this close to the limit before lift-off is warned of
WEIGHT_WARNING_SHARE = 0.02  # a measured weight this far from the nominal one is warned of
SHORT_SD = 3.0  # a drop this many standard errors above the tolerance's bound still counts as short
IMPLAUSIBLE_SD = 4.0  # a margin below -(this many errors + the resolution) is implausible
HOLD_END_GAP_S = 0.1  # the static hold ends this long before the object is put down

RESULT_COLUMNS = [
    "status",
    "reason",
    "warnings",
    "liftoff_s",
    "liftoff_error_s",
    "weight_measured_gf",
    "fn_thumb_gf",
    "fn_index_gf",
    "fn_liftoff_gf",
    "sm_gf",
    "sm_error_gf",
    "sm_pct",
    *TIMING_COLUMNS,
    "grip_load_ratio",
    "hold_grip_gf",
    "hold_sm_gf",
]


@dataclass(frozen=True)
class AnalysisOptions(OptimumOptions):
    """The analysis's choices, per trial and (inherited) per point; the defaults are the paper's.

    ``weight_tolerance``: a base that falls this share or more short of the nominal weight
    never lifted the object (``no_liftoff``). ``keep_implausible``: let ``implausible`` trials
    into their point's optimum.
    """

    baseline_s: float = 0.2
    hold_s: float = 0.2
    grip: GripChoice = "mean"
    weight_source: WeightSource = "nominal"
    limit_gf: float = 3100.0
    weight_tolerance: float = 0.10
    keep_implausible: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()  # the per-point settings (estimator, bootstrap), checked up front
        positive = ("baseline_s", "hold_s", "limit_gf", "weight_tolerance")
        check_settings(self, TrialSetError, positive)
        if not self.weight_tolerance < 1:
            raise TrialSetError(f"weight_tolerance must be below 1, but got {self.weight_tolerance}")


@dataclass(frozen=True)
class TrialMeasures:
    """One analysed trial: its trials.csv values (RESULT_COLUMNS), and for figures the lift-off,
    the tared grips and load, the slip grip force W / (2 mu) (eq. 3) and the hold (start, end s)."""

    values: dict
    liftoff: Liftoff
    forces: Forces
    slip_gf: float
    hold_window_s: tuple[float, float] = (float("nan"), float("nan"))


def _channel_noise(channels: np.ndarray, baseline: int, baseline_s: float) -> dict[str, float]:
    """Each channel's noise over the baseline (its first ``baseline`` samples), which must be
    quiet on every channel (thumb, index, base: the rows of ``channels``)."""
    resting = channels[:, :baseline]
    noise = noise_sd_gf(resting)
    if baseline >= MIN_BASELINE_SAMPLES:
        for name, quiet in zip(("grip_thumb", "grip_index", "base"), is_quiet(resting, noise)):
            if not quiet:
                raise TrialRejected(
                    "no_baseline",
                    f"{name} is not at rest during the first {baseline_s:g} s "
                    "(the log must start with the object resting and the fingers off it)",
                )
    return dict(zip(("thumb", "index", "base"), noise.tolist()))


def _level_error_gf(noise_gf: float, baseline: int, held: float) -> float:
    """The standard error of the measured weight: the difference of two medians (the rest level
    over ``baseline`` samples, the in-air level over ``held``), each sqrt(pi / 2) sigma / sqrt(n)."""
    return float(noise_gf * np.sqrt(np.pi / 2.0) * np.sqrt(1.0 / max(baseline, 1) + 1.0 / max(held, 1.0)))


def _weight_check(measured: float, error_gf: float, weight_gf: float, tolerance: float, warnings: list[str]) -> None:
    """A base that fell short of the weight by the tolerance or more never lifted it; a drop
    within ``SHORT_SD`` standard errors (``error_gf``) of that bound counts as short too, so a
    drop of exactly 90 % is no lift whatever the noise. A smaller mismatch is warned of."""
    if measured < (1.0 - tolerance) * weight_gf + SHORT_SD * error_gf:
        raise TrialRejected(
            "no_liftoff",
            f"the base fell by {measured:.1f} gf, {tolerance:.0%} or more short of the nominal weight "
            f"{weight_gf:g} gf: the object was not lifted (a partial lift or a slip)",
        )
    if abs(measured - weight_gf) > WEIGHT_WARNING_SHARE * weight_gf:
        warnings.append(
            f"weight: the base measured {measured:.1f} gf, {abs(measured / weight_gf - 1):.1%} "
            f"{'over' if measured > weight_gf else 'under'} the nominal {weight_gf:g} gf"
        )


def _saturation(time_s: np.ndarray, grips: np.ndarray, tares: np.ndarray, read: int, limit_gf: float, warnings) -> str:
    """Why the margin is unknown: a grip cell (thumb, index: the rows of ``grips``, tared and
    despiked, so a one-sample glitch is no saturation) reading at or above its limit up to lift-off
    or among the samples F_nm is read from (the first ``read``), '' if none; within 3 % of it is
    warned of. A cell's reading is its tared value plus its tare."""
    for name, channel, tare in zip(("thumb", "index"), grips, tares):
        highest = float(channel[:read].max()) + tare if read else -np.inf
        if highest >= limit_gf:
            over = int(np.argmax(channel[:read] + tare >= limit_gf))
            return (
                f"the {name} cell read {channel[over] + tare:.0f} gf at {time_s[over]:.3f} s, at or above its "
                f"limit of {limit_gf:g} gf by lift-off (among the samples F_nm is read from): the margin is unknown"
            )
        if highest >= NEAR_LIMIT_SHARE * limit_gf:
            warnings.append(
                f"near saturation: the {name} cell read {highest:.0f} gf before lift-off (limit {limit_gf:g})"
            )
    return ""


def _clean_channels(channels: np.ndarray, baseline: int, noise: dict, warnings: list[str]) -> tuple:
    """Thumb, index and base despiked (:func:`~smds_cli.trials.despiking.despiked`, one pass, each
    replacement warned of), then the grips tared by their baseline medians (in place: the rows
    are the caller's copy); and the two tares (gf)."""
    clean, spikes = despiked(channels, [noise["thumb"], noise["index"], noise["base"]])
    for name, count in zip(("thumb cell", "index cell", "base"), spikes):
        if count:
            warnings.append(f"spikes: {count} sample(s) of the {name} replaced by their neighbours' median")
    tares = median(clean[:2, :baseline]) if baseline else np.zeros(2)  # none: detect_liftoff rejects the trial
    clean[:2] -= tares[:, None]
    return clean, tares


def _tared_forces(
    log: TrialLog, clean: np.ndarray, baseline: int, liftoff: Liftoff, grip: GripChoice, noise_gf: dict
) -> Forces:
    """The tared grips, their combination ``grip``, and the load the fingers carry (rest level
    minus base), with each channel's baseline noise: what the events are read from."""
    thumb, index = clean[0], clean[1]
    combined = {"thumb": thumb, "index": index, "mean": (thumb + index) / 2.0}
    grip_gf = combined[grip] if grip in combined else np.minimum(thumb, index)
    load = liftoff.rest_level_gf - clean[2]
    noise = (noise_gf["thumb"], noise_gf["index"], noise_gf["base"])
    return Forces(log.time_s, thumb, index, grip_gf, load, baseline, liftoff.time_s, liftoff.plateau_stop, grip, noise)


def _hold_grip(forces: Forces, tares: np.ndarray, hold_s: float, limit_gf: float, warnings) -> tuple[float, tuple]:
    """Mean grip over the static hold: the last ``hold_s`` of the in-air plateau, ending
    ``HOLD_END_GAP_S`` before a put-down (NaN, warned of, if a grip cell saturates in it: its
    despiked reading, the tared grip plus its tare), and the hold's start and end (s)."""
    time_s, stop = forces.time_s, forces.plateau_stop
    end = float(time_s[stop - 1]) - (HOLD_END_GAP_S if stop < time_s.size else 0.0)
    start = max(forces.liftoff_s, end - hold_s)
    window = slice(int(np.searchsorted(time_s, start, side="left")), int(np.searchsorted(time_s, end, side="right")))
    if window.start >= window.stop:
        return float("nan"), (float("nan"), float("nan"))
    highest = max(float(forces.thumb_gf[window].max()) + tares[0], float(forces.index_gf[window].max()) + tares[1])
    if highest >= limit_gf:
        warnings.append("hold: a grip cell reached its limit during the hold, so the hold figures are unknown")
        return float("nan"), (start, end)
    return float(np.mean(forces.grip_gf[window])), (start, end)


def _grip_at_liftoff(forces: Forces, liftoff: Liftoff, noise: dict, grip: GripChoice) -> dict:
    """Each digit's grip at lift-off (a local quadratic, :func:`value_at`), the chosen F_nm, and
    F_nm's error: its fit's noise plus the timing error times its rate."""
    half_width = min(max(liftoff.fit_duration_s, 0.0), GRIP_HALF_WIDTH_S)
    digits = [forces.thumb_gf, forces.index_gf]
    (thumb, index), rates, unit_error = value_at(forces.time_s, digits, liftoff.time_s, half_width)
    thumb_error, index_error = (
        float(np.hypot(unit_error * noise[name], rate * liftoff.time_error_s))
        for name, rate in zip(("thumb", "index"), rates)
    )
    chosen = {
        "thumb": (thumb, thumb_error),
        "index": (index, index_error),
        "mean": ((thumb + index) / 2.0, np.hypot(thumb_error, index_error) / 2.0),
        "min": (thumb, thumb_error) if thumb <= index else (index, index_error),
    }[grip]
    return {
        "fn_thumb_gf": float(thumb),
        "fn_index_gf": float(index),
        "fn_liftoff_gf": float(chosen[0]),
        "fn_error_gf": float(chosen[1]),
        "window": read_window(forces.time_s, liftoff.time_s, half_width),
    }


def _gap_rejection(found: list[Gap], time_s: np.ndarray, liftoff: Liftoff, read: tuple[int, int]) -> list[Gap]:
    """A gap from the lift-off's fit (or the first sample the grips are read from) to the end of
    the in-air hold after it (where the in-air level, and the lift itself, are shown), the dwell
    in between, rejects the trial (``gap``): what the cells did in it is unknown. Returns the
    gaps elsewhere, to be warned of."""
    start = float(time_s[min(liftoff.fit_start, read[0])])
    reading_end = float(time_s[max(liftoff.fit_stop, read[1]) - 1])
    end = max(reading_end, float(time_s[liftoff.hold_stop - 1]))
    across = overlapping(found, start, end)
    if across:
        where = (
            "the lift-off (its fit and the grips' reading)" if across[0].start_s < reading_end else "the in-air hold"
        )
        raise TrialRejected(
            "gap",
            f"time_s has a gap across {where}, within {start:.4g}-{end:.4g} s: {across[0].describe()}; what "
            "the cells did in it is unknown, so the margin cannot be read",
        )
    return found


def _gap_warning(elsewhere: list[Gap]) -> str:
    """The warning for gaps away from the lift-off and its hold ('' if none)."""
    if not elsewhere:
        return ""
    return (
        f"gap: {len(elsewhere)} gap(s) in time_s away from the lift-off and its hold, the first "
        f"{elsewhere[0].describe()} (events near a gap are read across it)"
    )


def _liftoff(log: TrialLog, clean: np.ndarray, options: AnalysisOptions, noise: dict, timing, found) -> Liftoff:
    """:func:`detect_liftoff` on the despiked base; a rejection names the log's gaps, if any."""
    try:
        return detect_liftoff(log.time_s, clean[2], options.baseline_s, options.hold_s, True, noise["base"], timing)
    except TrialRejected as rejected:
        if not found:
            raise
        raise TrialRejected(
            rejected.status, f"{rejected.reason} (time_s has {len(found)} gap(s), the first {found[0].describe()})"
        ) from None


def plausibility(margin: float, error: float, grip: float, slip: float, resolution: float) -> tuple[str, str]:
    """``implausible`` (and why) for a margin below zero by more than ``IMPLAUSIBLE_SD`` times its
    ``error`` plus the ``resolution``, else ``ok``: at a real lift-off the grip is at least the slip
    force (eq. 3), or the object slips out of the fingers."""
    if margin >= -(IMPLAUSIBLE_SD * error + resolution):
        return "ok", ""
    return "implausible", (
        f"Sm = {margin:.4g} gf: the grip at lift-off ({grip:.1f} gf) is below the slip force W / (2 mu) = "
        f"{slip:.4g} gf by more than its measurement error ({error:.2g} gf); at a real lift-off it is at "
        "least that, so the trial's weight_gf or cof, or its grip cells, are wrong"
    )


def measure_trial(
    log: TrialLog, weight_gf: float, cof: float, options: AnalysisOptions = AnalysisOptions()
) -> TrialMeasures:
    """One trial's lift-off, grip force, margin and events; raises TrialRejected.

    1. The log's checks (:func:`~smds_cli.trials.logs.usable_log`) and its time base; the
       baseline must be quiet on every channel; the lift-off comes from the base cell
       (:mod:`smds_cli.trials.liftoff`); a base that fell well short of the weight is no lift.
    2. Despike and tare the cells; read each grip at lift-off (F_nm from ``grip``); a gap from
       the lift-off's fit to the end of its hold rejects the trial (``gap``), one elsewhere is
       warned of.
    3. A despiked grip reading at the limit before lift-off or among the samples F_nm is read
       from makes the trial ``saturated``.
    4. Sm = F_nm - W / (2 mu) (eq. 5) with the nominal or measured W, Sm% (eq. 7), and its
       error; a margin below zero beyond that error is ``implausible``.
    5. The events (contacts, load start, phases, peak rates), F_nm / W and the static hold.
    """
    log = usable_log(log)
    timing = time_base(log.time_s)
    if rate_problem(timing):
        raise TrialRejected("bad_time", rate_problem(timing))
    baseline = baseline_samples(log.time_s, options.baseline_s)
    channels = np.vstack([log.grip_thumb_gf, log.grip_index_gf, log.base_gf])
    noise = _channel_noise(channels, baseline, options.baseline_s)
    warnings = [f"dropped rows: {log.dropped_rows} unreadable row(s) dropped"] if log.dropped_rows else []
    found = gaps(log.time_s, timing)
    clean, tares = _clean_channels(channels, baseline, noise, warnings)
    liftoff = _liftoff(log, clean, options, noise, timing, found)
    measured = liftoff.weight_measured_gf
    error_gf = _level_error_gf(liftoff.noise_gf, baseline, liftoff.hold_stop - liftoff.hold_start)
    _weight_check(measured, error_gf, weight_gf, options.weight_tolerance, warnings)
    forces = _tared_forces(log, clean, baseline, liftoff, options.grip, noise)
    grip = _grip_at_liftoff(forces, liftoff, noise, options.grip)
    warnings.append(_gap_warning(_gap_rejection(found, log.time_s, liftoff, grip["window"])))
    weight = weight_gf if options.weight_source == "nominal" else measured
    slip = float(slip_grip_force_gf(weight, cof))
    values = {"liftoff_s": liftoff.time_s, "liftoff_error_s": liftoff.time_error_s, "weight_measured_gf": measured}
    values.update({k: grip[k] for k in ("fn_thumb_gf", "fn_index_gf")})
    saturation = _saturation(log.time_s, clean[:2], tares, grip["window"][1], options.limit_gf, warnings)
    if saturation:
        status, reason = "saturated", saturation
        values.update(fn_liftoff_gf=np.nan, sm_gf=np.nan, sm_error_gf=np.nan, sm_pct=np.nan)
    else:
        margin = float(safety_margin_gf(grip["fn_liftoff_gf"], weight, cof))
        status, reason = plausibility(margin, grip["fn_error_gf"], grip["fn_liftoff_gf"], slip, options.resolution_gf)
        values.update(fn_liftoff_gf=grip["fn_liftoff_gf"], sm_gf=margin, sm_error_gf=grip["fn_error_gf"])
        values["sm_pct"] = float(safety_margin_pct(margin, weight, cof))
    values.update(timing_events(on_uniform_grid(forces) if timing.uneven else forces))
    hold, hold_window_s = _hold_grip(forces, tares, options.hold_s, options.limit_gf, warnings)
    values.update(grip_load_ratio=values["fn_liftoff_gf"] / measured, hold_grip_gf=hold, hold_sm_gf=hold - slip)
    values.update(status=status, reason=reason, warnings="; ".join(w for w in warnings if w))
    return TrialMeasures(values, liftoff, forces, slip, hold_window_s)


def analyse_log(log: TrialLog, weight_gf: float, cof: float, options: AnalysisOptions = AnalysisOptions()) -> dict:
    """The trials.csv values (RESULT_COLUMNS) of one trial; raises TrialRejected."""
    return measure_trial(log, weight_gf, cof, options).values
