"""PointReach: a pure-JAX goal-reaching task with StackEnv's interface and observation
layout, for testing the agent and the training loop in seconds on a CPU.

A cube is held at the grip site; the action moves the gripper by 0.05 m x action[:3]
each step, and the cube must end within DELTA of a goal drawn uniformly over a box
above the table. Reward and success come from `stackjax.env.reward`, as in StackEnv:
r = -1 until the cube is placed, then 0 (the gripper is never 2 DELTA away from a cube
it holds). A random policy succeeds about 3 % of the time.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from stackjax.config import STEPS_PER_BLOCK
from stackjax.env.reward import compute_reward, is_success
from stackjax.env.stack import ACTION_SCALE, BLOCK_FEATURES, Observation, select

GOAL_LOW = jnp.array([-0.15, -0.15, 0.025])
GOAL_HIGH = jnp.array([0.15, 0.15, 0.2])
START = jnp.array([0.0, 0.0, 0.15])
WORKSPACE_LOW, WORKSPACE_HIGH = GOAL_LOW - 0.1, GOAL_HIGH + 0.1


@struct.dataclass
class ReachState:
    """The fields of `stackjax.env.stack.State` that learning reads, with the same meaning."""

    position: jax.Array  # [3] gripper (and cube) position
    obs: Observation
    final_obs: Observation
    reward: jax.Array  # []
    success: jax.Array  # [] bool
    truncated: jax.Array  # [] bool
    blown_up: jax.Array  # [] bool, a non-finite position (never, for actions in [-1, 1])
    step_count: jax.Array  # [] int32
    key: jax.Array


class PointReach:
    """One active cube in slot 0 of `num_slots` padded slots."""

    def __init__(self, num_slots: int = 1, dt: float = 0.04):
        self.num_slots = num_slots
        self.num_blocks = 1
        self.dt = dt
        self.max_episode_steps = STEPS_PER_BLOCK

    def reset(self, key: jax.Array) -> ReachState:
        key, key_goal = jax.random.split(key)
        goal = jax.random.uniform(key_goal, (3,), minval=GOAL_LOW, maxval=GOAL_HIGH)
        mask = jnp.arange(self.num_slots) == 0
        padded_goal = jnp.zeros((self.num_slots, 3)).at[0].set(goal)
        obs = self._observe(START, jnp.zeros(3), padded_goal, mask)
        return ReachState(
            position=START,
            obs=obs,
            final_obs=obs,
            reward=compute_reward(obs.block_pos, obs.gripper_pos, obs.goal, obs.mask),
            success=is_success(obs.block_pos, obs.goal, obs.mask),
            truncated=jnp.array(False),
            blown_up=jnp.zeros((), bool),
            step_count=jnp.array(0, jnp.int32),
            key=key,
        )

    def step(self, state: ReachState, action: jax.Array) -> ReachState:
        move = ACTION_SCALE * jnp.clip(action[:3], -1.0, 1.0)
        position = jnp.clip(state.position + move, WORKSPACE_LOW, WORKSPACE_HIGH)
        obs = self._observe(position, (position - state.position) / self.dt, state.obs.goal, state.obs.mask)
        step_count = state.step_count + 1
        truncated = step_count >= self.max_episode_steps
        key, key_reset = jax.random.split(state.key)
        fresh = self.reset(key_reset)
        return ReachState(
            position=select(truncated, fresh.position, position),
            obs=select(truncated, fresh.obs, obs),
            final_obs=obs,
            reward=compute_reward(obs.block_pos, obs.gripper_pos, obs.goal, obs.mask),
            success=is_success(obs.block_pos, obs.goal, obs.mask),
            truncated=truncated,
            blown_up=~jnp.all(jnp.isfinite(position)),
            step_count=jnp.where(truncated, 0, step_count),
            key=key,
        )

    def _observe(self, position, velocity, goal, mask) -> Observation:
        robot = jnp.concatenate([position, jnp.zeros(2), velocity * self.dt, jnp.zeros(2)])
        block = jnp.zeros(BLOCK_FEATURES).at[:3].set(position)  # at the grip site, at rest relative to it
        blocks = jnp.where(mask[:, None], block, 0.0)
        return Observation(robot=robot, blocks=blocks, goal=goal, mask=mask)
