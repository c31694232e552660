"""Running mean / standard deviation of the observation, one set of statistics per
entity type (robot, block, goal) shared by every block slot, so a network trained on
N blocks reads N + k blocks with the same scale (Li et al., ICRA 2020,
https://arxiv.org/abs/1912.11032, appendix). Padded slots never enter the statistics.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from stackjax import parallel
from stackjax.env.stack import BLOCK_FEATURES, GOAL_FEATURES, ROBOT_FEATURES, Observation

STD_EPS = 1e-2  # floor on the std: constant features (e.g. a parked finger) stay finite


@struct.dataclass
class RunningStats:
    count: jax.Array  # [] float32 samples seen
    mean: jax.Array  # [F]
    sum_sq: jax.Array  # [F] sum of squared deviations from the mean (Welford)

    @classmethod
    def zeros(cls, size: int) -> RunningStats:
        return cls(count=jnp.zeros(()), mean=jnp.zeros(size), sum_sq=jnp.zeros(size))

    def update(self, x: jax.Array, weight: jax.Array, axis_name: str | None = None) -> RunningStats:
        """Merge samples x [S, F] with 0/1 weights [S] (Chan et al.'s parallel update),
        those of every device along `axis_name` too."""
        n = parallel.total(jnp.sum(weight), axis_name)
        batch_mean = parallel.total(jnp.sum(x * weight[:, None], 0), axis_name) / jnp.maximum(n, 1.0)
        batch_sum_sq = parallel.total(jnp.sum(weight[:, None] * (x - batch_mean) ** 2, 0), axis_name)
        total = self.count + n
        delta = batch_mean - self.mean
        frac = n / jnp.maximum(total, 1.0)
        return RunningStats(
            count=total,
            mean=self.mean + delta * frac,
            sum_sq=self.sum_sq + batch_sum_sq + delta**2 * self.count * frac,
        )

    @property
    def std(self) -> jax.Array:
        var = self.sum_sq / jnp.maximum(self.count, 1.0)
        return jnp.maximum(jnp.sqrt(var), STD_EPS)


@struct.dataclass
class NormalizerState:
    robot: RunningStats  # [10]
    block: RunningStats  # [15], shared by all block slots
    goal: RunningStats  # [3], shared by all block slots


def init_normalizer() -> NormalizerState:
    return NormalizerState(
        robot=RunningStats.zeros(ROBOT_FEATURES),
        block=RunningStats.zeros(BLOCK_FEATURES),
        goal=RunningStats.zeros(GOAL_FEATURES),
    )


def update_normalizer(state: NormalizerState, obs: Observation, axis_name: str | None = None) -> NormalizerState:
    """Add a batch of observations (any leading shape; with `axis_name`, every
    device's) to the statistics; only active block slots count."""
    robot = obs.robot.reshape(-1, ROBOT_FEATURES)
    mask = obs.mask.reshape(-1).astype(jnp.float32)
    return NormalizerState(
        robot=state.robot.update(robot, jnp.ones(robot.shape[0]), axis_name),
        block=state.block.update(obs.blocks.reshape(-1, BLOCK_FEATURES), mask, axis_name),
        goal=state.goal.update(obs.goal.reshape(-1, GOAL_FEATURES), mask, axis_name),
    )


def normalize(state: NormalizerState, obs: Observation, clip: float) -> Observation:
    """Standardised observation clipped to +-clip; padded slots are exactly zero."""
    scale = lambda stats, x: jnp.clip((x - stats.mean) / stats.std, -clip, clip)
    active = obs.mask[..., None]
    return obs.replace(
        robot=scale(state.robot, obs.robot),
        blocks=jnp.where(active, scale(state.block, obs.blocks), 0.0),
        goal=jnp.where(active, scale(state.goal, obs.goal), 0.0),
    )
