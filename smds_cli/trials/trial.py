"""One trial's log to its lift-off, grip force and safety margin (eq. 5, eq. 7), its status, and
the standard grip-lift events (:mod:`smds_cli.trials.events`).

A trial's status says whether its margin can be used: ``ok``; ``saturated`` (either grip cell,
despiked, at its limit up to lift-off: the margin is unknown, the point becomes OL);
``implausible`` (a margin below zero beyond its measurement error, which no real lift-off can
have: the object would slip); or a rejection (``no_baseline``, ``no_liftoff``, ``gap``,
``bad_time`` for a rate past 100 kHz, and the log reader's statuses).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smds_cli.errors import TrialRejected, TrialSetError, check_settings
from smds_cli.trials import defaults
from smds_cli.trials.baseline import baseline_samples
from smds_cli.trials.channels import Channels, prepare_channels
from smds_cli.trials.defaults import GripChoice, WeightSource
from smds_cli.trials.events import TIMING_COLUMNS, Forces, timing_events
from smds_cli.trials.liftoff import Liftoff, level_error
from smds_cli.trials.liftoff_state import LiftoffState, find_liftoff, liftoff_source, state_at_liftoff
from smds_cli.trials.logs import TrialLog, usable_log
from smds_cli.trials.margins import safety_margin_pct, slip_grip_force_gf
from smds_cli.trials.optimum import OptimumOptions
from smds_cli.trials.sampling import Gap, gaps, on_uniform_grid, overlapping, rate_problem, time_base

NEAR_LIMIT_SHARE = 0.97  # a grip reading this close to the limit before lift-off is warned of
WEIGHT_WARNING_SHARE = 0.02  # a measured weight this far from the nominal one is warned of
SHORT_SD = 3.0  # a drop this many standard errors above the tolerance's bound still counts as short
IMPLAUSIBLE_SD = 4.0  # a margin below -(this many errors + the resolution) is implausible
HOLD_END_GAP_S = 0.1  # the static hold ends this long before the object is put down

RESULT_COLUMNS = [
    "status",
    "reason",
    "warnings",
    "liftoff_source",
    "liftoff_s",
    "liftoff_error_s",
    "weight_measured_gf",
    "fn_thumb_gf",
    "fn_index_gf",
    "fn_liftoff_gf",
    "ft_liftoff_gf",
    "sm_gf",
    "sm_error_gf",
    "sm_pct",
    "relative_sm_pct",
    *TIMING_COLUMNS,
    "grip_load_ratio",
    "hold_grip_gf",
    "hold_sm_gf",
]


@dataclass(frozen=True, kw_only=True)
class AnalysisOptions(OptimumOptions):
    """The analysis's choices, per trial and (inherited) per point; the defaults are the paper's.

    ``weight_tolerance``: a lift that measures this share or more short of the nominal weight
    never lifted the object (``no_liftoff``). ``weight_source``: eq. 5's F_t where no load
    sensor reads it, the nominal weight or the one the base cell measured. ``keep_implausible``:
    let ``implausible`` trials into their point's optimum.
    """

    baseline_s: float = defaults.BASELINE_S
    hold_s: float = defaults.HOLD_S
    grip: GripChoice = defaults.GRIP
    weight_source: WeightSource = defaults.WEIGHT_SOURCE
    limit_gf: float = defaults.LIMIT_GF
    weight_tolerance: float = defaults.WEIGHT_TOLERANCE
    keep_implausible: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()  # the per-point settings (estimator, bootstrap), checked up front
        positive = ("baseline_s", "hold_s", "limit_gf", "weight_tolerance")
        check_settings(self, TrialSetError, positive)
        if not self.weight_tolerance < 1:
            raise TrialSetError(f"weight_tolerance must be below 1, but got {self.weight_tolerance}")


@dataclass(frozen=True, kw_only=True)
class TrialMeasures:
    """One analysed trial: its trials.csv values (RESULT_COLUMNS), and for figures the lift-off,
    the tared grips and load, F_t / (2 mu) (eq. 3's slip grip at lift-off) and the static hold
    (start, end s)."""

    values: dict
    liftoff: Liftoff
    forces: Forces
    slip_gf: float
    hold_window_s: tuple[float, float] = (float("nan"), float("nan"))


MEASURED_BY = {"base": ("the base fell by", "the base measured")}  # else the load sensors' hold


def _weight_check(
    measured: float, error_gf: float, weight_gf: float, tolerance: float, source: str, warnings: list[str]
) -> None:
    """A lift that measured the weight short by the tolerance or more never lifted it; a
    weight within ``SHORT_SD`` standard errors (``error_gf``) of that bound counts as short
    too, so a drop of exactly 90 % is no lift whatever the noise. A smaller mismatch is warned
    of. Nothing to check where nothing measures the weight (NaN)."""
    if not np.isfinite(measured):
        return
    fell, saw = MEASURED_BY.get(source, ("the load sensors held", "the load sensors held"))
    if measured < (1.0 - tolerance) * weight_gf + SHORT_SD * error_gf:
        raise TrialRejected(
            "no_liftoff",
            f"{fell} {measured:.1f} gf, {tolerance:.0%} or more short of the nominal weight "
            f"{weight_gf:g} gf: the object was not lifted (a partial lift or a slip)",
        )
    if abs(measured - weight_gf) > WEIGHT_WARNING_SHARE * weight_gf:
        warnings.append(
            f"weight: {saw} {measured:.1f} gf, {abs(measured / weight_gf - 1):.1%} "
            f"{'over' if measured > weight_gf else 'under'} the nominal {weight_gf:g} gf"
        )


def _saturation(time_s: np.ndarray, channels: Channels, read: int, limit_gf: float, warnings) -> str:
    """Why the margin is unknown: a grip cell (tared and despiked, so a one-sample glitch is no
    saturation) reading at or above its limit up to lift-off (the samples up to ``read``), ''
    if none; within 3 % of it is warned of. A cell's reading is its tared value plus its tare."""
    for name in ("thumb", "index"):
        channel, tare = channels.values[f"grip_{name}_gf"], channels.tares[f"grip_{name}_gf"]
        highest = float(channel[:read].max()) + tare if read else -np.inf
        if highest >= limit_gf:
            over = int(np.argmax(channel[:read] + tare >= limit_gf))
            return (
                f"the {name} cell read {channel[over] + tare:.0f} gf at {time_s[over]:.3f} s, at or above its "
                f"limit of {limit_gf:g} gf by lift-off: the margin is unknown"
            )
        if highest >= NEAR_LIMIT_SHARE * limit_gf:
            warnings.append(
                f"near saturation: the {name} cell read {highest:.0f} gf before lift-off (limit {limit_gf:g})"
            )
    return ""


def _forces(time_s, channels: Channels, liftoff: Liftoff, grip: GripChoice) -> Forces:
    """The tared grips, their combination ``grip``, and the load the fingers carry (the load
    sensors' total, or rest level minus base), with each channel's baseline noise."""
    thumb, index = channels.values["grip_thumb_gf"], channels.values["grip_index_gf"]
    combined = {"thumb": thumb, "index": index, "mean": (thumb + index) / 2.0}
    grip_gf = combined[grip] if grip in combined else np.minimum(thumb, index)
    load, load_noise = channels.get("load_gf"), channels.noise.get("load_gf", np.nan)
    if load is None and channels.get("base_gf") is not None:
        load, load_noise = liftoff.rest_level_gf - channels.values["base_gf"], channels.noise["base_gf"]
    noise = (channels.noise["grip_thumb_gf"], channels.noise["grip_index_gf"], load_noise)
    return Forces(time_s=time_s, thumb_gf=thumb, index_gf=index, grip_gf=grip_gf, load_gf=load,
                  baseline=channels.baseline, liftoff_s=liftoff.time_s, plateau_stop=liftoff.plateau_stop, grip=grip,
                  noise_gf=noise)  # fmt: skip


def _hold_window(time_s: np.ndarray, liftoff: Liftoff, hold_s: float) -> slice:
    """The static hold: the last ``hold_s`` of the in-air plateau, ending ``HOLD_END_GAP_S``
    before a put-down (the plateau ends before the log does)."""
    stop = liftoff.plateau_stop
    end = float(time_s[stop - 1]) - (HOLD_END_GAP_S if stop < time_s.size else 0.0)
    start = max(liftoff.time_s, end - hold_s)
    return slice(int(np.searchsorted(time_s, start, side="left")), int(np.searchsorted(time_s, end, side="right")))


def _hold_grip(forces: Forces, channels: Channels, window: slice, limit_gf: float, warnings) -> float:
    """Mean grip over the static hold (NaN, warned of, if a grip cell saturates in it: its
    despiked reading, the tared grip plus its tare)."""
    if window.start >= window.stop:
        return float("nan")
    highest = max(
        float(forces.thumb_gf[window].max()) + channels.tares["grip_thumb_gf"],
        float(forces.index_gf[window].max()) + channels.tares["grip_index_gf"],
    )
    if highest >= limit_gf:
        warnings.append("hold: a grip cell reached its limit during the hold, so the hold figures are unknown")
        return float("nan")
    return float(np.mean(forces.grip_gf[window]))


def _measured_weight(channels: Channels, liftoff: Liftoff, window: slice) -> tuple[float, float]:
    """The weight as the rig measured it and its standard error: the lift-off's (base cell, load
    level), or the load sensors' median over the static hold when the object's motion gave the
    lift-off; NaN where nothing measures it."""
    load = channels.get("load_gf")
    if np.isfinite(liftoff.weight_measured_gf) or load is None or window.start >= window.stop:
        return liftoff.weight_measured_gf, liftoff.weight_error_gf
    held = load[window]
    noise = channels.noise["load_gf"]
    error = float(np.hypot(level_error(noise, channels.baseline), level_error(noise, held.size)))
    return float(np.median(held)), error


def _gap_rejection(found: list[Gap], time_s: np.ndarray, liftoff: Liftoff, read: tuple[int, int]) -> list[Gap]:
    """A gap from the lift-off's fit (or the first sample the grips are read from) to the end of
    the in-air hold after it (where the in-air level, and the lift itself, are shown), the dwell
    in between, rejects the trial (``gap``): what the cells did in it is unknown. Returns the
    gaps elsewhere, to be warned of."""
    start = float(time_s[min(liftoff.fit_start, read[0])])
    reading_end = float(time_s[max(liftoff.fit_stop, read[1]) - 1])
    end = max(reading_end, float(time_s[max(liftoff.hold_stop, 1) - 1]))
    across = overlapping(found, start, end)
    if across:
        where = (
            "the lift-off (its fit and the grips' reading)" if across[0].start_s <= reading_end else "the in-air hold"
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


def _liftoff(source: str, log: TrialLog, channels: Channels, options: AnalysisOptions, timing, found) -> Liftoff:
    """The lift-off from its source; a rejection names the log's gaps, if any."""
    try:
        return find_liftoff(source, log.time_s, channels, options.baseline_s, options.hold_s, timing)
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
        f"Sm = {margin:.4g} gf: the grip at lift-off ({grip:.1f} gf) is below the slip force F_t / (2 mu) = "
        f"{slip:.4g} gf by more than its measurement error ({error:.2g} gf); at a real lift-off it is at "
        "least that, so the trial's weight_gf or cof, or its grip cells, are wrong"
    )


def _margin_values(state: LiftoffState, cof: float, status: str, values: dict) -> None:
    """trials.csv's margin columns (NaN for a saturated trial: the margin is unknown)."""
    values.update(fn_thumb_gf=state.thumb_gf, fn_index_gf=state.index_gf, ft_liftoff_gf=state.ft_gf)
    if status == "saturated":
        values.update(fn_liftoff_gf=np.nan, sm_gf=np.nan, sm_error_gf=np.nan, sm_pct=np.nan, relative_sm_pct=np.nan)
        return
    values.update(fn_liftoff_gf=state.grip_gf, sm_gf=state.margin_gf, sm_error_gf=state.margin_error_gf)
    values["sm_pct"] = float(safety_margin_pct(state.margin_gf, state.ft_gf, cof))
    values["relative_sm_pct"] = 100.0 * state.margin_gf / state.grip_gf if state.grip_gf > 0 else np.nan


def measure_trial(
    log: TrialLog,
    weight_gf: float,
    cof: float,
    options: AnalysisOptions = AnalysisOptions(),
    source: str | None = None,
) -> TrialMeasures:
    """One trial's lift-off, grip force, margin and events; raises TrialRejected.

    1. The log's checks (:func:`~smds_cli.trials.logs.usable_log`) and its time base; every
       channel's baseline must be quiet; spikes replaced, the digits' forces tared.
    2. The lift-off from ``source`` (base, position, acceleration or load; default the first the
       log has); a lift whose measured weight falls well short of the nominal is no lift.
    3. Each grip (and a load sensor) read at lift-off from the samples up to it; a gap from the
       lift-off's fit to the end of its hold rejects the trial (``gap``), one elsewhere is
       warned of; a despiked grip reading at the limit up to lift-off makes it ``saturated``.
    4. Sm = F_n - F_t / (2 mu) (eq. 5), Sm% (eq. 7), Sm / F_n, and its standard error; a margin
       below zero beyond that error is ``implausible``.
    5. The events (contacts, load start, phases, loading-phase rates), F_n / F_t and the hold.
    """
    log = usable_log(log)
    timing = time_base(log.time_s)
    if rate_problem(timing):
        raise TrialRejected("bad_time", rate_problem(timing))
    warnings = [f"dropped rows: {log.dropped_rows} unreadable row(s) dropped"] if log.dropped_rows else []
    channels = prepare_channels(log, baseline_samples(log.time_s, options.baseline_s), options.baseline_s, warnings)
    found = gaps(log.time_s, timing)
    liftoff = _liftoff(liftoff_source(log, source), log, channels, options, timing, found)
    hold = _hold_window(log.time_s, liftoff, options.hold_s)
    measured, measured_error = _measured_weight(channels, liftoff, hold)
    _weight_check(measured, measured_error, weight_gf, options.weight_tolerance, liftoff.source, warnings)
    use_measured = options.weight_source == "measured" and np.isfinite(measured)
    weight, weight_error = (measured, measured_error) if use_measured else (weight_gf, 0.0)
    steady = timing.period_s if timing.steady else None
    state = state_at_liftoff(log.time_s, channels, liftoff, options.grip, weight, weight_error, cof, steady)
    warnings.append(_gap_warning(_gap_rejection(found, log.time_s, liftoff, (state.start, state.stop))))
    forces = _forces(log.time_s, channels, liftoff, options.grip)
    slip = float(slip_grip_force_gf(state.ft_gf, cof))
    values: dict = {
        "liftoff_source": liftoff.source,
        "liftoff_s": liftoff.time_s,
        "liftoff_error_s": liftoff.time_error_s,
    }
    values["weight_measured_gf"] = measured
    saturation = _saturation(log.time_s, channels, state.stop, options.limit_gf, warnings)
    if saturation:
        status, reason = "saturated", saturation
    else:
        status, reason = plausibility(
            state.margin_gf, state.margin_error_gf, state.grip_gf, slip, options.resolution_gf
        )
    _margin_values(state, cof, status, values)
    values.update(timing_events(on_uniform_grid(forces) if timing.uneven else forces))
    hold_grip = _hold_grip(forces, channels, hold, options.limit_gf, warnings)
    values.update(grip_load_ratio=float(values["fn_liftoff_gf"]) / state.ft_gf, hold_grip_gf=hold_grip)
    values.update(hold_sm_gf=hold_grip - slip, status=status, reason=reason)
    values["warnings"] = "; ".join(w for w in warnings if w)
    hold_s = (float(log.time_s[hold.start]), float(log.time_s[hold.stop - 1])) if hold.stop > hold.start else None
    return TrialMeasures(values=values, liftoff=liftoff, forces=forces, slip_gf=slip,
                         hold_window_s=hold_s or (float("nan"), float("nan")))  # fmt: skip


def analyse_log(
    log: TrialLog,
    weight_gf: float,
    cof: float,
    options: AnalysisOptions = AnalysisOptions(),
    source: str | None = None,
) -> dict:
    """The trials.csv values (RESULT_COLUMNS) of one trial; raises TrialRejected."""
    return measure_trial(log, weight_gf, cof, options, source).values
