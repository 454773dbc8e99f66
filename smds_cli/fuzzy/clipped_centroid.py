"""MATLAB's centroid of a min-max Mamdani output without building the aggregated set per case.

With min implication and max aggregation the aggregated set is max_g min(w_g, t_g(x)), and a
maximum is an alternating sum of minima (inclusion-exclusion):

    max_g a_g = sum over non-empty S of (-1)^(|S|+1) min_(g in S) a_g,

so sum_x mu(x) = sum_S +-C_S(w_S) with w_S = min_(g in S) w_g and C_S(w) = sum_x min(w, M_S(x)),
M_S = min_(g in S) t_g; likewise for sum_x x mu(x). C_S is piecewise linear in w: with M_S's
sample values sorted once, it is a prefix sum plus w times what lies above, found by binary
search. Only subsets whose sets overlap at some sample contribute (for a Ruspini partition:
single sets and neighbouring pairs), and only subsets of the sets active for a case.

The sums are MATLAB's discrete ones, regrouped: results agree with the sampled evaluation to
rounding (about 1e-13 gf on the paper's SMDS).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MAX_SUBSETS = 4096
MAX_VALUES = 1 << 22  # sample values held over all subsets (32 MB a table); past it, the sampled path


@dataclass(kw_only=True, frozen=True)
class ClipTables:
    """Per overlapping subset of implied sets: its sorted sample values and prefix sums."""

    members: tuple[tuple[int, ...], ...]
    masks: tuple[int, ...]  # bit g set when set g is a member
    signs: tuple[float, ...]
    values: tuple[np.ndarray, ...]  # sorted positive values of M_S
    area_below: tuple[np.ndarray, ...]  # sum of the values below each rank
    moment_below: tuple[np.ndarray, ...]  # sum of x times the values below each rank
    x_from: tuple[np.ndarray, ...]  # sum of x of the samples from each rank up


def build_clip_tables(table: np.ndarray, sample_x: np.ndarray) -> ClipTables | None:
    """The tables for a (sets, samples) membership table; None past MAX_SUBSETS subsets or
    MAX_VALUES sample values kept (the evaluator then aggregates the sampled sets instead)."""
    found: list[tuple[tuple[int, ...], np.ndarray]] = []
    stack: list[tuple[tuple[int, ...], np.ndarray]] = []
    stack += [((g,), table[g]) for g in range(table.shape[0] - 1, -1, -1) if (table[g] > 0).any()]
    held = table.size  # sample values of the subsets' shapes found or waiting (all kept to the end)
    while stack:
        members, shape = stack.pop()
        found.append((members, shape))
        if len(found) > MAX_SUBSETS:
            return None
        for g in range(table.shape[0] - 1, members[-1], -1):
            joint = np.minimum(shape, table[g])
            if (joint > 0).any():
                stack.append(((*members, g), joint))
                held += joint.size
                if held > MAX_VALUES:
                    return None
    fields: dict[str, list] = {k: [] for k in ("members", "masks", "signs", "values", "area", "moment", "x_from")}
    for members, shape in sorted(found, key=lambda item: item[0]):
        keep = shape > 0
        order = np.argsort(shape[keep], kind="stable")
        values, x = shape[keep][order], sample_x[keep][order]
        fields["members"].append(members)
        fields["masks"].append(sum(1 << g for g in members))
        fields["signs"].append(1.0 if len(members) % 2 else -1.0)
        fields["values"].append(values)
        fields["area"].append(np.r_[0.0, np.cumsum(values)])
        fields["moment"].append(np.r_[0.0, np.cumsum(x * values)])
        fields["x_from"].append(np.r_[np.cumsum(x[::-1])[::-1], 0.0])
    return ClipTables(
        members=tuple(fields["members"]),
        masks=tuple(fields["masks"]),
        signs=tuple(fields["signs"]),
        values=tuple(fields["values"]),
        area_below=tuple(fields["area"]),
        moment_below=tuple(fields["moment"]),
        x_from=tuple(fields["x_from"]),
    )


def clipped_centroid(
    tables: ClipTables, strengths: np.ndarray, order: np.ndarray, bounds: list[tuple[int, int, int]]
) -> np.ndarray:
    """Centroids (n,) for set strengths (sets, n); NaN where the aggregated set is empty.

    ``order`` sorts the cases by the code of their active sets and ``bounds`` gives
    (start, stop, code) of each run of equal codes in that order.
    """
    ranked = strengths[:, order]
    area = np.zeros(order.size)
    moment = np.zeros(order.size)
    for start, stop, code in bounds:
        for q, mask in enumerate(tables.masks):
            if mask & ~code:
                continue
            members = tables.members[q]
            w = ranked[members[0], start:stop]
            for g in members[1:]:
                w = np.minimum(w, ranked[g, start:stop])
            below = np.searchsorted(tables.values[q], w)
            sign = tables.signs[q]
            area[start:stop] += sign * (tables.area_below[q][below] + w * (tables.values[q].size - below))
            moment[start:stop] += sign * (tables.moment_below[q][below] + w * tables.x_from[q][below])
    result = np.full(order.size, np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        result[order] = np.where(area > 0, moment / area, np.nan)
    return result
