"""Hand-made hold cases for the physics tests: one episode with the parameters a test names, the
scenario around it, and its row as the brute-force path reads it."""

from __future__ import annotations

import dataclasses

import numpy as np

from smds_cli.control.episodes import draw_episodes, hold_end_s
from smds_cli.control.hold import HoldPlan, run_hold
from smds_cli.control.scenarios import load_scenario, override

BASE = {  # an episode with nothing happening: no carry, no bump, no friction loss
    "weight_gf": 500.0, "cof": 0.5, "kinetic_ratio": 0.8, "crush_gf": 1e6, "fragile": False,
    "move_distance_m": 0.0, "move_duration_s": 0.5, "bump_gf": 0.0, "bump_time_s": 0.0, "bump_duration_s": 0.1,
    "friction_loss_fraction": 0.0, "friction_loss_time_s": 0.0, "slip_latency_s": 0.06, "weight_noise": 0.0,
}  # fmt: skip


def scenario(**values):
    """The static scenario with ``values`` changed."""
    return override(load_scenario("static"), "test", **values)


def episodes(count: int = 1, **values):
    """``count`` episodes with BASE's parameters, ``values`` changed (a number or an array each)."""
    drawn = draw_episodes(load_scenario("static"), 1, 0, count)
    arrays = {
        k: np.broadcast_to(np.asarray(v, dtype=type(BASE[k])), (count,)).copy() for k, v in {**BASE, **values}.items()
    }
    return dataclasses.replace(drawn, **arrays)


def plan(grip_gf, command_gf=None, gain_per_s=None, sensed_before=False, rate_gfs=3000.0, count: int = 1,
         cof_estimate=None, policy=None) -> HoldPlan:  # fmt: skip
    grip = np.broadcast_to(np.asarray(grip_gf, float), (count,)).copy()
    return HoldPlan.of(grip, command_gf, gain_per_s, sensed_before, rate_gfs, cof_estimate, policy)


def hold(task, chosen, how):
    return run_hold(chosen, task, how)


def row(task, chosen, how: HoldPlan, i: int = 0) -> dict:
    """Episode ``i`` as a row of smds benchmark --episodes-out (the columns judge_hold reads)."""
    values = {name: getattr(chosen, name)[i] for name in BASE if name not in ("fragile", "weight_noise")}
    values |= {
        name: getattr(task, name) for name in ("hold_step_s", "grip_rate_gfs", "slip_speed_mm_s", "drop_slide_mm")
    }
    values |= {"grip_limit_gf": task.grip_limit_gf, "hold_end_s": hold_end_s(chosen, task)[i]}
    values |= {
        "liftoff_grip_gf": how.grip_gf[i],
        "command_gf": how.command_gf[i],
        "sensed_before": how.sensed_before[i],
    }
    values["servo_gain_per_s"], values["grip_rate_gfs"] = how.gain_per_s[i], how.rate_gfs[i]
    values |= {"follows_load": bool(how.policy[i] >= 0), "cof_estimate": how.cof_estimate[i]}
    values |= {"noise_relative": task.noise_relative, "noise_gf": task.noise_gf}
    values |= {"seed": chosen.seed, "episode": int(chosen.number[i])}
    return values
