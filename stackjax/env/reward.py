"""The step-wise sparse reward and success test (SPEC section 4).

The one reward function of the project: the environment calls it on every step and
hindsight relabelling calls it on relabelled goals. It follows the authors' code
("incremental"): r = -(number of active blocks farther than DELTA from their goal);
once every block is placed, r = +1 if the gripper is farther than 2 DELTA from every
goal, else 0. So r lies in {-N, ..., 0, 1}.
"""

from __future__ import annotations

import jax.numpy as jnp

DELTA = 0.05  # placement threshold: one block edge (m)


def blocks_placed(block_pos, goal, mask):
    """Per-block placement [..., K] bool: active and within DELTA of its goal."""
    return mask & (jnp.linalg.norm(block_pos - goal, axis=-1) <= DELTA)


def compute_reward(block_pos, gripper_pos, goal, mask):
    """Reward [...] from block positions [..., K, 3], gripper [..., 3], goals [..., K, 3]
    and the active-block mask [..., K]; padded slots never count."""
    misplaced = jnp.sum(mask & ~blocks_placed(block_pos, goal, mask), axis=-1)
    gripper_to_goal = jnp.linalg.norm(gripper_pos[..., None, :] - goal, axis=-1)  # [..., K]
    gripper_away = jnp.all(~mask | (gripper_to_goal > 2 * DELTA), axis=-1)
    return jnp.where(misplaced > 0, -misplaced, gripper_away).astype(jnp.float32)


def is_success(block_pos, goal, mask):
    """Every active block within DELTA of its goal (the gripper is ignored)."""
    return jnp.all(~mask | blocks_placed(block_pos, goal, mask), axis=-1)
