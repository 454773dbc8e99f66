"""Column names in words and units for people: what a tidy column ``sm_gf`` is called in a
terminal, Markdown or LaTeX table ("Sm (gf)"). Machine formats (CSV, JSON) keep the tidy names."""

from __future__ import annotations

LABELS: dict[str, str] = {
    # points and trials
    "weight_gf": "Weight (gf)",
    "cof": "CoF",
    "status": "Status",
    "reason": "Reason",
    "warnings": "Warnings",
    "note": "Note",
    "n_trials": "Trials",
    "n_used": "Trials used",
    "n_saturated": "Saturated",
    "n_rejected": "Rejected",
    "trial_id": "Trial",
    "subject": "Subject",
    "trials": "Trials",
    "first": "First trial",
    "n": "n",
    # margins (eqs. 5 and 7)
    "sm_gf": "Sm (gf)",
    "sm_pct": "Sm (%)",
    "fn_gf": "Fn_s (gf)",
    "ft_gf": "Ft_s (gf)",
    "mean_sm_gf": "Mean Sm (gf)",
    "sd_sm_gf": "SD of Sm (gf)",
    "min_sm_gf": "Lowest Sm (gf)",
    "max_sm_gf": "Highest Sm (gf)",
    "min_sm_pct": "Lowest Sm (%)",
    # the closed loop
    "step": "Step",
    "time_s": "Time (s)",
    "steps": "Steps",
    "duration_s": "Duration (s)",
    "final_ft_gf": "Final Ft_s (gf)",
    "final_fn_gf": "Final Fn_s (gf)",
    "stopped_by": "Stopped by",
    # human against SMDS (Table 9) and the error figures
    "quantity": "Quantity",
    "source": "Source",
    "human_sm_gf": "Human Sm (gf)",
    "smds_sm_gf": "SMDS Sm (gf)",
    "human_sm_pct": "Human Sm (%)",
    "smds_sm_pct": "SMDS Sm (%)",
    "error_gf": "Error (gf)",
    "error_pct": "Error (Sm% points)",
    "error_pct_points": "Error (Sm% points)",
    "figure": "Figure",
    "value": "Value",
    "n_points": "Points compared",
    "mean_abs_error_gf": "Mean absolute error (gf)",
    "max_abs_error_gf": "Largest absolute error (gf)",
    "rmse_gf": "RMS error (gf)",
    "mean_abs_error_pct_points": "Mean absolute error (Sm% points)",
    "max_abs_error_pct_points": "Largest absolute error (Sm% points)",
    "rmse_pct_points": "RMS error (Sm% points)",
    "human_sm_pct_min": "Lowest human Sm (%)",
    "human_sm_pct_max": "Highest human Sm (%)",
    "smds_sm_pct_min": "Lowest SMDS Sm (%)",
    "smds_sm_pct_max": "Highest SMDS Sm (%)",
    "human_ci_gf": "Human bootstrap interval (gf)",
    "ci_low_gf": "95 % CI from (gf)",
    "ci_high_gf": "95 % CI to (gf)",
    # the design (smds build-fis)
    "set": "Set",
    "sets": "Sets",
    "grid": "Grid",
    "values": "Values",
    "smoothing": "Smoothing",
    "in_sample_mae_gf": "MAE in-sample (gf)",
    "loo_mae_gf": "MAE leave-one-out (gf)",
    "loo_standard_error_gf": "Its standard error (gf)",
    "chosen": "Chosen",
    "system": "System",
    "falls": "Falls",
    "largest_fall_gf": "Largest fall (gf)",
    "where": "Where",
    "monotone": "Monotone",
    "low_sm_gf": "Low Sm (gf)",
    "high_sm_gf": "High Sm (gf)",
    # a fuzzy system (smds fis show)
    "variable": "Variable",
    "role": "Role",
    "unit": "Unit",
    "range": "Range",
    "term": "Term",
    "label": "Label",
    "shape": "Shape",
    "params": "Parameters",
    "rule": "Rule",
    "text": "Text",
}

# the benchmark's columns (smds_cli.control.tallies, scenarios.scenario_parameters)
BENCHMARK_LABELS: dict[str, str] = {
    "controller": "Controller",
    "episodes": "Episodes",
    "feasible": "Feasible",
    "success_rate": "Success rate",
    "drop_rate": "Drop rate",
    "crush_rate": "Crush rate",
    "mean_margin_pct": "Mean held grip over the slip grip (%)",
    "mean_excess_pct": "Mean excess over the oracle (%)",
    "mean_peak_grip_gf": "Mean peak grip (gf)",
    "mean_grip_impulse_gfs": "Mean grip impulse (gf s)",
    "mean_liftoff_s": "Mean lift-off (s)",
    "mean_steps": "Mean steps",
    "cof_band": "CoF band",
    "parameter": "Parameter",
}
LABELS |= BENCHMARK_LABELS


def label(name: object) -> str:
    """The words for a tidy column name; any other name (already words, "300 gf") as it is."""
    return LABELS.get(str(name), str(name))
