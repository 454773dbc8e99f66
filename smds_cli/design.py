"""Designing an SMDS from human margins: membership ranges, rules and optional tuning.

The paper drew its sets and 35 rules by hand from 15 human optima (Tables 3-5). Here the step
is an algorithm. Every variable gets a Ruspini partition from n characteristic points
k_1 < ... < k_n: set 1 is the shoulder [lo, lo, k_1, k_2], set i the triangle
[k_(i-1), k_i, k_(i+1)], set n the shoulder [k_(n-1), k_n, inf, inf]. The paper's Ft_s sets are
exactly this with k = 100, 300, 500, 700, 900 gf, its Fn_s sets with k = 100, 400, 750, 1000,
1600, 2500, 2800 gf and its Sm_s sets with k = 22, 60, 90, 117, 147, 187, 243 gf.

1. Ft_s: k_2..k_n are the tested weights, k_1 mirrors k_2 about k_3 (300 - 200 = 100).
2. Fn_s: k_n is the grip limit; k_1..k_(n-1) are the centres of an optimal one-dimensional
   clustering of the slip-point forces W / (2 mu) (eq. 6 with Ft_s = W).
3. Sm_s: k_1..k_n are the centres of an optimal clustering of the human margins; the range
   runs 20 % of the margins' spread past the smallest and the largest.
4. Rules, Wang-Mendel: each point proposes "IF Ft_s is A AND Fn_s is B THEN Sm_s is C" with its
   strongest sets; a cell claimed twice goes to the higher degree mu_A mu_B mu_C.
   Then coordinate descent over the cells the points reach lowers the error further, keeping
   those cells monotone.
5. Completion: a smooth monotone surface through the data (see :func:`surface_prior`) gives
   every cell a set, clipped between the monotone envelopes of the cells the data fixed. The
   table is then monotone in both inputs and every cell is defined.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import lsq_linear, minimize

from smds_cli.comparison import error_figures
from smds_cli.errors import DesignError, check_settings
from smds_cli.human_table import usable_points
from smds_cli.margins import safety_margin_pct, slip_grip_force_gf
from smds_cli.partitions import characteristic_points, optimal_clusters, partition, strictly_increasing
from smds_cli.system import FuzzySystem, Rule, Variable

# A cell some training point fires more strongly than this is fitted to the data; cells only
# grazed are left to the smooth surface (leave-one-point-out error 12.4 gf here against 15.2
# gf when every grazed cell is fitted, on the paper's table).
REACHED = 0.2
HEADROOM = 0.2  # the output range reaches this share of the margins' spread past either end
MIN_SPACING = 0.02  # tuning keeps neighbouring characteristic points this share of the range apart


@dataclass(frozen=True)
class DesignSettings:
    """How many sets each variable gets, the grip limit, and tuning."""

    ft_sets: int = 5
    fn_sets: int = 7
    sm_sets: int = 7
    grip_limit_gf: float = 2800.0
    tune: bool = False
    seed: int = 0
    max_evaluations: int = 600

    def __post_init__(self) -> None:
        check_settings(self, DesignError, ("grip_limit_gf",), {"ft_sets": 3, "fn_sets": 3, "sm_sets": 3})


@dataclass(frozen=True)
class Design:
    """A designed SMDS with where its rules came from and how well it fits.

    ``rule_sources`` has Table 5's layout with 'data', 'completed' or 'adjusted' per cell;
    ``fit``, ``cross_validation`` and ``paper_fit`` are error figures (SMDS - human) in-sample,
    by leave-one-point-out, and of the paper's SMDS on the same points.
    """

    system: FuzzySystem
    rule_sources: pd.DataFrame
    fit: dict[str, float]
    cross_validation: dict[str, float]
    paper_fit: dict[str, float] | None


def _ft_points(weights: np.ndarray, count: int) -> np.ndarray:
    tested = np.unique(weights)
    inner = tested if tested.size == count - 1 else np.linspace(tested.min(), tested.max(), count - 1)
    first = max(0.0, inner[0] - (inner[1] - inner[0]))
    return strictly_increasing(np.r_[first, inner], 0.0)


def _training_points(human: pd.DataFrame, settings: DesignSettings) -> pd.DataFrame:
    points = usable_points(human)
    if points.empty:
        raise DesignError("human table: no point has a margin (all are OL, insufficient or missing)")
    needed = max(settings.fn_sets - 1, settings.sm_sets)
    if len(points) < needed:
        raise DesignError(
            f"human table: {len(points)} point(s) with a margin, but {needed} sets need at least "
            f"{needed} points (fewer points than sets)"
        )
    if np.unique(points["sm_gf"]).size < settings.sm_sets:
        raise DesignError(
            f"human table: only {np.unique(points['sm_gf']).size} distinct margins for {settings.sm_sets} output sets"
        )
    if np.unique(points["weight_gf"]).size < 2:
        raise DesignError("human table: at least two tested weights are needed")
    points = points.sort_values(["weight_gf", "cof"], ascending=[True, False], kind="stable").reset_index(drop=True)
    return points.assign(fn_gf=slip_grip_force_gf(points["weight_gf"], points["cof"]))


def membership_design(points: pd.DataFrame, settings: DesignSettings) -> tuple[Variable, Variable, Variable]:
    """Steps 1-3: the Ft_s, Fn_s and Sm_s partitions from the training points."""
    ft_points = _ft_points(points["weight_gf"].to_numpy(), settings.ft_sets)
    ft = partition("Ft_s", ft_points, (0.0, float(ft_points[-1])))
    slip = np.minimum(points["fn_gf"].to_numpy(), settings.grip_limit_gf)
    fn_inner = optimal_clusters(slip, settings.fn_sets - 1)
    fn_points = strictly_increasing(
        np.r_[np.minimum(fn_inner, settings.grip_limit_gf * 0.999), settings.grip_limit_gf], 0.0
    )
    fn = partition("Fn_s", fn_points, (0.0, settings.grip_limit_gf))
    margins = points["sm_gf"].to_numpy()
    headroom = HEADROOM * float(np.ptp(margins))
    low, high = float(margins.min()) - headroom, float(margins.max()) + headroom
    sm_points = strictly_increasing(optimal_clusters(margins, settings.sm_sets), low)
    return ft, fn, partition("Sm_s", sm_points, (low, high))


def _strongest(variable: Variable, value: float) -> tuple[int, float]:
    degrees = [float(t.membership(np.array([value]))[0]) for t in variable.terms]
    index = int(np.argmax(degrees))
    return index, degrees[index]


def _envelopes(cells: dict[tuple[int, int], int], shape: tuple[int, int], top: int) -> tuple[np.ndarray, np.ndarray]:
    """Monotone lower (max of data below-left) and upper (min of data above-right) envelopes."""
    lower = np.zeros(shape, dtype=int)
    upper = np.full(shape, top, dtype=int)
    for (i, j), value in cells.items():
        lower[i:, j:] = np.maximum(lower[i:, j:], value)
        upper[: i + 1, : j + 1] = np.minimum(upper[: i + 1, : j + 1], value)
    return lower, upper


def _surface_features(weight_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
    root_w, root_fn = np.sqrt(np.maximum(weight_gf, 0.0)), np.sqrt(np.maximum(fn_gf, 0.0))
    return np.column_stack([np.ones_like(root_w), root_w, root_fn, root_w * root_fn])


def surface_prior(
    points: pd.DataFrame, ft_points: np.ndarray, fn_points: np.ndarray, sm_points: np.ndarray
) -> np.ndarray:
    """Step 5a: the output set each cell would get from a smooth surface through the data.

    Sm ~ a + b sqrt(Ft) + c sqrt(Fn) + d sqrt(Ft Fn) with b, c, d >= 0 (so it rises with both
    inputs), fitted by least squares, read at each cell's characteristic point and given the set
    whose characteristic point is nearest. The human margins grow about as sqrt(Fn) along a
    weight, faster for heavier objects; the intercept keeps the design unchanged but for its
    output sets when a constant is added to every margin.
    """
    features = _surface_features(points["weight_gf"].to_numpy(float), points["fn_gf"].to_numpy(float))
    bounds = ([-np.inf, 0.0, 0.0, 0.0], [np.inf] * 4)
    coefficients = lsq_linear(features, points["sm_gf"].to_numpy(float), bounds=bounds).x
    grid_w, grid_fn = np.meshgrid(ft_points, fn_points, indexing="ij")
    values = (_surface_features(grid_w.ravel(), grid_fn.ravel()) @ coefficients).reshape(grid_w.shape)
    return np.abs(values[..., None] - np.asarray(sm_points)[None, None, :]).argmin(axis=-1)


def complete_table(cells: dict[tuple[int, int], int], prior: np.ndarray, top: int) -> np.ndarray:
    """Step 5b: every cell, monotone in both inputs: the prior clipped between the monotone
    envelopes of the known cells (those keep their values when they are monotone already)."""
    lower, upper = _envelopes(cells, prior.shape, top)
    return np.maximum(lower, np.minimum(prior, upper))


def wang_mendel(points: pd.DataFrame, ft: Variable, fn: Variable, sm: Variable) -> dict[tuple[int, int], int]:
    """Step 4: each point's rule from its strongest sets; a cell claimed twice goes to the higher degree."""
    claims: dict[tuple[int, int], tuple[float, int]] = {}
    for row in points.itertuples(index=False):
        i, mu_i = _strongest(ft, row.weight_gf)
        j, mu_j = _strongest(fn, row.fn_gf)
        o, mu_o = _strongest(sm, row.sm_gf)
        degree = mu_i * mu_j * mu_o
        if (i, j) not in claims or degree > claims[(i, j)][0] + 1e-12:
            claims[(i, j)] = (degree, o)
    return {cell: o for cell, (_, o) in claims.items()}


class _Objective:
    """The mean absolute error over the training points, computed as the engine does (min-max
    Mamdani, MATLAB's discrete centroid) without building a system for every trial design."""

    def __init__(self, points: pd.DataFrame, ft: Variable, fn_range, sm_range, n_samples: int = 101):
        self.weight = points["weight_gf"].to_numpy(float)
        self.fn = points["fn_gf"].to_numpy(float)
        self.margin = points["sm_gf"].to_numpy(float)
        self.ft_degrees = np.array([t.membership(self.weight) for t in ft.terms]).T
        self.fn_range, self.sm_range = fn_range, sm_range
        self.x = sm_range[0] + (sm_range[1] - sm_range[0]) / (n_samples - 1) * np.arange(n_samples)

    def strengths(self, fn_points: np.ndarray) -> np.ndarray:
        """(points, cells) firing strengths, cells in Table 5's order (Ft_s major)."""
        fn_degrees = np.array([t.membership(self.fn) for t in partition("Fn_s", fn_points, self.fn_range).terms]).T
        return np.minimum(self.ft_degrees[:, :, None], fn_degrees[:, None, :]).reshape(len(self.fn), -1)

    def sets(self, sm_points: np.ndarray) -> np.ndarray:
        return np.array([t.membership(self.x) for t in partition("Sm_s", sm_points, self.sm_range).terms])

    def predict(self, strengths: np.ndarray, sets: np.ndarray, rules: np.ndarray) -> np.ndarray:
        weights = np.zeros((strengths.shape[0], sets.shape[0]))
        for o in np.unique(rules):
            weights[:, o] = strengths[:, rules == o].max(axis=1)
        aggregated = np.minimum(weights[:, :, None], sets[None, :, :]).max(axis=1)
        total = aggregated.sum(axis=1)
        return np.where(total > 0, aggregated @ self.x / np.where(total > 0, total, 1.0), np.mean(self.sm_range))

    def error(self, strengths: np.ndarray, sets: np.ndarray, rules: np.ndarray) -> float:
        return float(np.mean(np.abs(self.predict(strengths, sets, rules) - self.margin)))


def _monotone(values: dict[tuple[int, int], int]) -> bool:
    items = list(values.items())
    return all(not (a >= i and b >= j and w < v) for (i, j), v in items for (a, b), w in items)


def refine_rules(
    objective: _Objective, strengths: np.ndarray, sets: np.ndarray, table: np.ndarray, prior: np.ndarray
) -> np.ndarray:
    """Step 4b: coordinate descent on the cells the points reach: try every output set in each,
    keep a change only if it lowers the error and the reached cells stay monotone."""
    shape, top = table.shape, sets.shape[0] - 1
    reached = [tuple(c) for c in np.argwhere((strengths > REACHED).any(axis=0).reshape(shape))]
    values = {c: int(table[c]) for c in reached}
    best = objective.error(strengths, sets, table.ravel())
    for _ in range(20):
        improved = False
        for cell in reached:
            for candidate in range(top + 1):
                if candidate == values[cell]:
                    continue
                trial = {**values, cell: candidate}
                if not _monotone(trial):
                    continue
                rules = table.copy()
                rules[cell] = candidate
                error = objective.error(strengths, sets, rules.ravel())
                if error < best - 1e-9:
                    best, values, table, improved = error, trial, rules, True
        if not improved:
            break
    return complete_table(values, prior, top)


def _tune_points(
    objective: _Objective,
    fn_points: np.ndarray,
    sm_points: np.ndarray,
    table: np.ndarray,
    settings: DesignSettings,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """Move the Fn_s points (the grip limit kept) and the Sm_s points, order kept, to lower the
    error with the rules fixed: scipy's Powell search on log-increments."""
    fn_end, sm_low = fn_points[-1], objective.sm_range[0]
    n_fn = fn_points.size - 1
    min_fn_step = MIN_SPACING * (objective.fn_range[1] - objective.fn_range[0])
    min_sm_step = MIN_SPACING * (objective.sm_range[1] - objective.sm_range[0])

    def unpack(theta):
        steps = np.exp(theta)
        return np.r_[np.cumsum(steps[:n_fn]), fn_end], sm_low + np.cumsum(steps[n_fn:])

    def error(theta):
        with np.errstate(all="ignore"):
            fn_trial, sm_trial = unpack(theta)
        if not (np.isfinite(fn_trial).all() and np.isfinite(sm_trial).all()):
            return 1e9
        if fn_trial[-2] >= fn_end - min_fn_step or sm_trial[-1] >= objective.sm_range[1]:
            return 1e9
        if np.diff(np.r_[0.0, fn_trial]).min() < min_fn_step or np.diff(sm_trial).min() < min_sm_step:
            return 1e9  # sets may not collapse onto each other
        return objective.error(objective.strengths(fn_trial), objective.sets(sm_trial), table.ravel())

    increments = np.r_[np.diff(np.r_[0.0, fn_points[:-1]]), np.diff(np.r_[sm_low, sm_points])]
    start = np.log(np.maximum(increments, 1e-6))
    best_theta, best = start, error(start)
    for attempt in range(2):
        origin = best_theta if attempt == 0 else best_theta + rng.normal(0.0, 0.1, start.size)
        result = minimize(
            error, origin, method="Powell", options={"maxfev": settings.max_evaluations, "xtol": 1e-3, "ftol": 1e-7}
        )
        if result.fun < best - 1e-9:
            best_theta, best = result.x, float(result.fun)
    return unpack(best_theta)


def design_from_points(points: pd.DataFrame, settings: DesignSettings) -> tuple[FuzzySystem, np.ndarray]:
    """Steps 1-5, then tuning if asked; returns the system and each cell's source."""
    ft, fn, sm = membership_design(points, settings)
    shape, top = (len(ft.terms), len(fn.terms)), len(sm.terms) - 1
    proposed = wang_mendel(points, ft, fn, sm)
    objective = _Objective(points, ft, fn.range, sm.range)
    ft_points, fn_points, sm_points = characteristic_points(ft), characteristic_points(fn), characteristic_points(sm)

    def refined(table: np.ndarray) -> np.ndarray:
        prior = surface_prior(points, ft_points, fn_points, sm_points)
        return refine_rules(objective, objective.strengths(fn_points), objective.sets(sm_points), table, prior)

    table = refined(complete_table(proposed, surface_prior(points, ft_points, fn_points, sm_points), top))
    if settings.tune:
        rng = np.random.default_rng(settings.seed)
        for _ in range(3):
            fn_points, sm_points = _tune_points(objective, fn_points, sm_points, table, settings, rng)
            table = refined(table)
        fn = partition("Fn_s", fn_points, fn.range)
        sm = partition("Sm_s", sm_points, sm.range)
    reached = (objective.strengths(fn_points) > REACHED).any(axis=0).reshape(shape)
    sources = np.where(reached, "fitted", "completed").astype(object)
    for cell, o in proposed.items():
        if reached[cell] and table[cell] == o:
            sources[cell] = "data"
    return assemble(ft, fn, sm, table), sources


def assemble(ft: Variable, fn: Variable, sm: Variable, table: np.ndarray, name: str = "smds-designed") -> FuzzySystem:
    """A min-max Mamdani system with centroid (the paper's methods) from sets and a rule table."""
    rules = tuple(
        Rule((i + 1, j + 1), (int(table[i, j]) + 1,)) for i in range(table.shape[0]) for j in range(table.shape[1])
    )
    description = "Designed by smds build-fis from human optimum margins (Ruspini partitions, Wang-Mendel rules)."
    return FuzzySystem(name, "mamdani", (ft, fn), (sm,), rules, description=description)


def _predict(system: FuzzySystem, points: pd.DataFrame) -> np.ndarray:
    inputs = np.column_stack([points["weight_gf"], points["fn_gf"]])
    return system.evaluate(inputs)[:, 0]


def fit_figures(system: FuzzySystem, points: pd.DataFrame) -> dict[str, float]:
    """Error figures of a system against the human points (SMDS - human)."""
    predicted = _predict(system, points)
    human_pct = safety_margin_pct(points["sm_gf"], points["weight_gf"], points["cof"])
    return error_figures(
        points["sm_gf"], predicted, human_pct, safety_margin_pct(predicted, points["weight_gf"], points["cof"])
    )


def cross_validate(points: pd.DataFrame, settings: DesignSettings) -> dict[str, float]:
    """Leave-one-point-out: design without each point, predict it, and report the errors."""
    predicted = []
    for left_out in range(len(points)):
        training = points.drop(index=left_out).reset_index(drop=True)
        system, _ = design_from_points(training, settings)
        predicted.append(float(_predict(system, points.iloc[[left_out]])[0]))
    predicted = np.array(predicted)
    human_pct = safety_margin_pct(points["sm_gf"], points["weight_gf"], points["cof"])
    return error_figures(
        points["sm_gf"], predicted, human_pct, safety_margin_pct(predicted, points["weight_gf"], points["cof"])
    )


def build_fis(
    human: pd.DataFrame,
    settings: DesignSettings = DesignSettings(),
    reference: FuzzySystem | None = None,
    cross_validation: bool = True,
) -> Design:
    """Design an SMDS from a human optimum table and report how it fits, in-sample and (unless
    ``cross_validation`` is off) by leave-one-point-out, beside ``reference`` on the same points."""
    points = _training_points(human, settings)
    system, sources = design_from_points(points, settings)
    ft, fn = system.inputs
    grid = pd.DataFrame(sources, columns=[t.name for t in fn.terms])
    grid.insert(0, f"{ft.name} \\ {fn.name}", [t.name for t in ft.terms])
    paper_fit = fit_figures(reference, points) if reference is not None else None
    loo = cross_validate(points, settings) if cross_validation else {}
    return Design(system, grid, fit_figures(system, points), loo, paper_fit)


def design_layouts(design: Design) -> list[tuple[str, pd.DataFrame]]:
    """The sets as the paper lists them, the rule table (Table 5 layout), each cell's source,
    and the fit figures beside the paper's SMDS on the same points."""
    from smds_cli.describe import rule_grid, term_ranges
    from smds_cli.tables import display

    layouts = []
    for variable in design.system.inputs + design.system.outputs:
        low, high = (display(v, 1) for v in variable.range)
        layouts.append(
            (
                f"{variable.name} sets, range [{low}, {high}] {variable.unit}",
                pd.DataFrame({"set": term_ranges(variable)}),
            )
        )
    layouts.append(("Rule table (Table 5 layout)", rule_grid(design.system)))
    layouts.append(("Where each rule came from", design.rule_sources))
    names = [
        "mean_abs_error_gf",
        "max_abs_error_gf",
        "rmse_gf",
        "mean_abs_error_pct_points",
        "smds_sm_pct_min",
        "smds_sm_pct_max",
    ]
    columns = {"built, in-sample": design.fit, "built, leave-one-point-out": design.cross_validation}
    if design.paper_fit is not None:
        columns["paper's SMDS"] = design.paper_fit
    figures = pd.DataFrame(
        {
            "figure": names,
            **{label: [display(f[n], 2) if n in f else "—" for n in names] for label, f in columns.items()},
        }
    )
    layouts.append(("Fit against the human points (SMDS - human)", figures))
    return layouts
