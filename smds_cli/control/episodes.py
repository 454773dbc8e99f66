"""The benchmark's episodes: one object and its disturbances each, drawn so that every controller
meets the same ones (common random numbers) and no number depends on how the work is split.

Episode i belongs to block i // BLOCK_EPISODES; a block's objects and disturbances come from the
stream ``SeedSequence(seed, spawn_key=(block, 0))``, its lift's sensor noise from ``(block, 1)``
and the hold's load readings from ``(block, 2)``, always drawn for the whole block. So episode
i's object and its noise at control step k are the same in a run of any length, in any worker
process, for every controller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from smds_cli.control.scenarios import SENSOR_STEP_S, Scenario
from smds_cli.control.transport import peak_acceleration_g
from smds_cli.trials.margins import slip_grip_force_gf

BLOCK_EPISODES = 100
OBJECT_STREAM, NOISE_STREAM, HOLD_NOISE_STREAM = 0, 1, 2


def _generator(seed: int, block: int, stream: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(block, stream))))


@dataclass(frozen=True)
class Episodes:
    """Objects and disturbances, one entry per episode (the Scenario's parameters, drawn).

    ``number`` is each episode's 0-based number in the run; ``cof`` the static CoF mu_s and
    ``kinetic_ratio`` mu_k / mu_s; ``bump_gf`` is 0 in an episode without a bump and
    ``friction_loss_fraction`` 0 in one without a friction loss; ``weight_noise`` is the standard
    normal draw of the weight measurement at lift-off; ``seed`` names the noise streams.
    """

    seed: int
    number: np.ndarray
    weight_gf: np.ndarray
    cof: np.ndarray
    kinetic_ratio: np.ndarray
    crush_gf: np.ndarray
    fragile: np.ndarray
    move_distance_m: np.ndarray
    move_duration_s: np.ndarray
    bump_gf: np.ndarray
    bump_time_s: np.ndarray
    bump_duration_s: np.ndarray
    friction_loss_fraction: np.ndarray
    friction_loss_time_s: np.ndarray
    slip_latency_s: np.ndarray
    weight_noise: np.ndarray

    @property
    def size(self) -> int:
        return int(self.number.size)

    def take(self, index: np.ndarray | slice) -> Episodes:
        """The episodes at ``index`` (their numbers, and so their noise, unchanged)."""
        arrays = {f.name: getattr(self, f.name)[index] for f in fields(self) if f.name != "seed"}
        return Episodes(seed=self.seed, **arrays)

    @property
    def slip_grip_gf(self) -> np.ndarray:
        """The grip at which the object just slips at rest, W / (2 mu_s) (eq. 3)."""
        return slip_grip_force_gf(self.weight_gf, self.cof)

    @property
    def peak_acceleration_g(self) -> np.ndarray:
        """The carry's largest upward acceleration, in g (transport.py)."""
        return peak_acceleration_g(self.move_distance_m, self.move_duration_s)


DRAWN: tuple[str, ...] = (
    "weight_gf",
    "cof",
    "kinetic_ratio",
    "move_distance_m",
    "move_duration_s",
    "bump_gf",
    "bump_time_s",
)
DRAWN += ("bump_duration_s", "friction_loss_fraction", "friction_loss_time_s", "slip_latency_s")


def draw_block(scenario: Scenario, seed: int, block: int) -> Episodes:
    """The BLOCK_EPISODES episodes of one block, every parameter drawn in a fixed order (and every
    one, used or not, so that changing one parameter moves no other's draws)."""
    rng = _generator(seed, block, OBJECT_STREAM)
    size = BLOCK_EPISODES
    drawn = {name: getattr(scenario, name).sample(rng, size) for name in DRAWN}
    sturdy, delicate = scenario.crush_gf.sample(rng, size), scenario.fragile_crush_gf.sample(rng, size)
    fragile = rng.random(size) < scenario.fragile_fraction
    bumped = rng.random(size) < scenario.bump_probability
    slippery = rng.random(size) < scenario.friction_loss_probability
    drawn["bump_gf"] = np.where(bumped, drawn["bump_gf"], 0.0)
    drawn["friction_loss_fraction"] = np.where(slippery, drawn["friction_loss_fraction"], 0.0)
    number = np.arange(block * size, (block + 1) * size)
    return Episodes(
        seed=seed,
        number=number,
        crush_gf=np.where(fragile, delicate, sturdy),
        fragile=fragile,
        weight_noise=rng.standard_normal(size),
        **drawn,
    )


def draw_episodes(scenario: Scenario, seed: int, start: int, stop: int) -> Episodes:
    """Episodes ``start`` to ``stop - 1`` of the run with this ``seed``."""
    first, last = start // BLOCK_EPISODES, (stop - 1) // BLOCK_EPISODES
    blocks = [draw_block(scenario, seed, block) for block in range(first, last + 1)]
    joined = {
        f.name: np.concatenate([getattr(b, f.name) for b in blocks]) for f in fields(Episodes) if f.name != "seed"
    }
    episodes = Episodes(seed=seed, **joined)
    return episodes.take(slice(start - first * BLOCK_EPISODES, stop - first * BLOCK_EPISODES))


def hold_end_ms(episodes: Episodes, scenario: Scenario) -> np.ndarray:
    """When the hold ends, in whole ms of the slip sensor after lift-off: the move, then
    ``hold_s`` still, rounded up."""
    end = (episodes.move_duration_s + scenario.hold_s) / SENSOR_STEP_S
    return np.ceil(np.round(end, 6)).astype(np.int64)


def hold_end_s(episodes: Episodes, scenario: Scenario) -> np.ndarray:
    return hold_end_ms(episodes, scenario) * SENSOR_STEP_S


def latency_ms(episodes: Episodes) -> np.ndarray:
    """The slip sensor's latency in whole ms (its readings come every ms)."""
    return np.rint(episodes.slip_latency_s / SENSOR_STEP_S).astype(np.int64)


def hold_steps_ms(scenario: Scenario) -> int:
    """The hold's control step in ms of the slip sensor."""
    return int(round(scenario.hold_step_s / SENSOR_STEP_S))


class StepNoise:
    """Standard normal sensor-noise draws, two per episode and lift control step (Ft, Fn).

    Step k of an episode is row (its place in the block) of the k-th (BLOCK_EPISODES, 2) draw of
    its block's noise stream; a block is drawn whole while any of its episodes is still active.
    """

    def __init__(self, episodes: Episodes):
        blocks = episodes.number // BLOCK_EPISODES
        self.block_ids, self.position = np.unique(blocks, return_inverse=True)
        self.row = episodes.number % BLOCK_EPISODES
        self.generators = [_generator(episodes.seed, int(b), NOISE_STREAM) for b in self.block_ids]

    def draw(self, active: np.ndarray) -> np.ndarray:
        """The next step's (len(active), 2) draws for the active episodes (indices into the run).

        Active episodes only ever leave, so a block not drawn once is never needed again.
        """
        live = np.unique(self.position[active])
        slot = np.zeros(self.block_ids.size, dtype=int)
        slot[live] = np.arange(live.size)
        draws = np.stack([self.generators[block].standard_normal((BLOCK_EPISODES, 2)) for block in live])
        return draws[slot[self.position[active]], self.row[active]]


def measured(force_gf: np.ndarray, draws: np.ndarray, scenario: Scenario) -> np.ndarray:
    """A force as the hand's sensor reads it: the true force plus a normal error of standard
    deviation ``noise_relative`` x force + ``noise_gf`` (a sensor's "2 % + 2 gf")."""
    return force_gf * (1.0 + scenario.noise_relative * draws) + scenario.noise_gf * draws


def lift_steps(scenario: Scenario) -> int:
    """The lift's control steps before ``max_time_s``."""
    return int(math.floor(scenario.max_time_s / scenario.step_s + 1e-9))


def hold_reading_draws(episodes: Episodes, steps: int) -> np.ndarray:
    """Standard normal draws of the load readings in the hold, (episodes, steps): entry (i, k) is
    episode i's reading at the hold's control step k. A block's draws are the first ``steps`` rows
    of ``standard_normal((steps, BLOCK_EPISODES))`` from its stream ``(block, 2)``, column = the
    episode's place in the block; so any ``steps`` gives the same first columns (numpy fills an
    array draw by draw), in any unit, for every controller."""
    out = np.empty((episodes.size, steps))
    blocks = episodes.number // BLOCK_EPISODES
    for block in np.unique(blocks):
        mine = np.flatnonzero(blocks == block)
        draws = _generator(episodes.seed, int(block), HOLD_NOISE_STREAM).standard_normal((steps, BLOCK_EPISODES))
        out[mine] = draws[:, episodes.number[mine] % BLOCK_EPISODES].T
    return out
