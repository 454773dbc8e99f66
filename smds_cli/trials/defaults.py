"""The analysis's defaults, defined once: every signature, option and command that repeats one
imports it from here (the paper's choices where the paper makes them)."""

from __future__ import annotations

from typing import Final, Literal

BASELINE_S = 0.2  # the start of each log with the object at rest and the fingers off it
HOLD_S = 0.2  # how long the object must stay up: its in-air level and the static hold
WEIGHT_TOLERANCE = 0.10  # a lift that falls this share or more short of the nominal weight is none
LIMIT_GF = 3100.0  # the grip cells' limit (the paper's load cells)
RESOLUTION_GF = 1.0  # margins are rounded to this before the lowest-N average (Table 2)
LOWEST = 14  # the lowest-14 weighted average (Tables 1-2)
QUANTILE = 0.2  # the robust estimator's quantile
CONFIDENCE = 0.95  # the bootstrap intervals' coverage
GRIP: Final = "mean"  # F_nm from the mean of the two digits
WEIGHT_SOURCE: Final = "nominal"  # eq. 5's F_tmax on the base-cell rig: the nominal weight
OL_POLICY = "any"  # a point with a saturated trial is over the limit
ESTIMATOR = "lowest14"  # the paper's estimator

# The analysis's named choices (the command line shows them without loading numpy).
GripChoice = Literal["thumb", "index", "mean", "min"]
WeightSource = Literal["nominal", "measured"]
OlPolicy = Literal["any", "exclude"]
Estimator = Literal["lowest14", "quantile"]
TraceShape = Literal["bell", "ramp"]
ForceUnit = Literal["gf", "N"]
