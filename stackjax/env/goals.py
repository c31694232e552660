"""Goal distributions and initial cube placements (SPEC section 3), as pure JAX samplers.

Every sampler fills K static block slots and takes the number of active blocks as a
traced integer, so one compiled program serves episodes with different block counts.
Block i of every task is built in index order: supports always precede what they carry.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.config import AIR_HEIGHT
from stackjax.env.scene import BLOCK_HALF, GRIPPER_START, SPAWN_RANGE

LEVEL = 2 * BLOCK_HALF  # one cube edge, the height of one tower level
MIN_SEPARATION = 0.075  # between cube centres in the plane: > the 0.0707 diagonal, no overlap
GRIPPER_CLEARANCE = 0.1  # initial cubes keep this far from the gripper's start xy
AIR_PROBABILITY = 0.5  # pick-and-place: chance that block 0's goal is lifted (by up to AIR_HEIGHT)
PYRAMID_SPACING = 0.06  # between neighbouring cubes of one pyramid row
CANDIDATES = 64  # rejection sampling draws per slot
AREA_PER_POINT = 0.012  # table area (m^2) one separated point takes in random packing


def _pyramid_layout(n: int = 9) -> np.ndarray:
    """(offset along the row in cube spacings, level) of pyramid block i.

    Built diagonal by diagonal, so every block's two supports come before it:
    base 0, 1, then 0.5 on top; base 2, then 1.5 and 1 above it; base 3, ...
    """
    layout, width = [(0.0, 0), (1.0, 0), (0.5, 1)], 2
    while len(layout) < n:
        for level in range(width + 1):
            layout.append((width - 0.5 * level, level))
        width += 1
    return np.array(layout[:n], np.float32)  # [n, 2]


PYRAMID_LAYOUT = _pyramid_layout()


def _sample_separated(key, low, high, num_slots, occupied=None, clearance=None):
    """Sequentially draw `num_slots` xy points in the box [low, high], each at least
    MIN_SEPARATION from the others and `clearance[j]` from `occupied[j]` (-inf: ignore
    that point), by rejection over CANDIDATES draws per slot; the most distant
    candidate if none qualifies. Returns [num_slots, 2]."""
    if occupied is None:
        occupied, clearance = jnp.zeros((0, 2)), jnp.zeros(0)
    points = jnp.concatenate([occupied, jnp.zeros((num_slots, 2))])  # [P, 2]
    required = jnp.concatenate([clearance, jnp.full(num_slots, -jnp.inf)])  # [P]

    def place(carry, slot):
        pts, req = carry
        slot_key, index = slot
        candidates = jax.random.uniform(slot_key, (CANDIDATES, 2), minval=low, maxval=high)
        dist = jnp.linalg.norm(candidates[:, None] - pts[None], axis=-1)  # [C, P]
        margin = jnp.min(dist - req[None], axis=1)  # [C]
        ok = margin >= 0
        point = candidates[jnp.where(ok.any(), jnp.argmax(ok), jnp.argmax(margin))]
        new = occupied.shape[0] + index
        return (pts.at[new].set(point), req.at[new].set(MIN_SEPARATION)), point

    slots = (jax.random.split(key, num_slots), jnp.arange(num_slots))
    _, placed = jax.lax.scan(place, (points, required), slots)
    return placed


def centre_box():
    """The square of half-side SPAWN_RANGE around the gripper's start xy."""
    centre = jnp.array(GRIPPER_START[:2])
    return centre - SPAWN_RANGE, centre + SPAWN_RANGE


def tower_goals(key, num_active, num_slots):
    """One tower: a base uniform on the table, block i at level i."""
    low, high = centre_box()
    base = jax.random.uniform(key, (2,), minval=low, maxval=high)
    levels = jnp.arange(num_slots)
    xy = jnp.broadcast_to(base, (num_slots, 2))
    return jnp.concatenate([xy, (BLOCK_HALF + LEVEL * levels)[:, None]], axis=1)


def pick_and_place_goals(key, num_active, num_slots, air_height=AIR_HEIGHT):
    """Block 0 on the table or, with probability 0.5, up to `air_height` in the air; the
    others on the table apart from each other (SPEC: pick-and-place, and with 2 blocks)."""
    key_xy, key_air, key_height = jax.random.split(key, 3)
    low, high = centre_box()
    xy = _sample_separated(key_xy, low, high, num_slots)
    lifted = jax.random.uniform(key_air) < AIR_PROBABILITY
    lift = jnp.where(lifted, jax.random.uniform(key_height, maxval=air_height), 0.0)
    z = jnp.full(num_slots, BLOCK_HALF).at[0].add(lift)
    return jnp.concatenate([xy, z[:, None]], axis=1)


def num_towers(num_active):
    """The original's rule: 1 tower below 3 blocks, 2 for 3-5, 3 from 6 on."""
    return jnp.where(num_active < 3, 1, jnp.where(num_active <= 5, 2, 3))


def multi_tower_goals(key, num_active, num_slots):
    """k tower bases apart from each other; blocks assigned round-robin to the towers."""
    low, high = centre_box()
    bases = _sample_separated(key, low, high, 3)
    k = num_towers(num_active)
    slot = jnp.arange(num_slots)
    xy = bases[slot % k]
    z = BLOCK_HALF + LEVEL * (slot // k)
    return jnp.concatenate([xy, z[:, None]], axis=1)


def pyramid_goals(key, num_active, num_slots):
    """A pyramid along x or y whose corner is uniform where the whole pyramid fits."""
    key_axis, key_corner = jax.random.split(key)
    layout = jnp.asarray(PYRAMID_LAYOUT[:num_slots])  # [K, 2]
    offset = layout[:, 0] * PYRAMID_SPACING
    length = jnp.max(jnp.where(jnp.arange(num_slots) < num_active, offset, 0.0))
    along_y = jax.random.bernoulli(key_axis)
    extent = jnp.where(along_y, jnp.array([0.0, 1.0]), jnp.array([1.0, 0.0])) * length
    low, high = centre_box()
    corner = jax.random.uniform(key_corner, (2,), minval=low, maxval=high - extent)
    direction = extent / jnp.maximum(length, 1e-6)
    xy = corner + offset[:, None] * direction
    z = BLOCK_HALF + LEVEL * layout[:, 1]
    return jnp.concatenate([xy, z[:, None]], axis=1)


GOAL_SAMPLERS = {
    "pick_and_place": pick_and_place_goals,
    "tower": tower_goals,
    "multi_tower": multi_tower_goals,
    "pyramid": pyramid_goals,
}


def sample_goals(task: str, key, num_active, num_slots: int, air_height: float = AIR_HEIGHT):
    """Goals [K, 3] for `task`; slots >= num_active are filled but meaningless.
    `air_height` caps pick-and-place's air goals (a curriculum over the lift)."""
    if task == "pick_and_place":
        return pick_and_place_goals(key, num_active, num_slots, air_height)
    return GOAL_SAMPLERS[task](key, num_active, num_slots)


def has_lifted_goal(goal: jax.Array, mask: jax.Array, min_lift: float = 1e-3) -> jax.Array:
    """Whether an episode's goals [..., K, 3] put some active cube more than `min_lift` m
    above the table (in the air, or on another cube) [...]. In pick-and-place, a goal
    lifted by less than the 5 cm tolerance can still be met by pushing the cube under it;
    `min_lift=DELTA` keeps only the goals that need a grasp."""
    return jnp.any(mask & (goal[..., 2] > BLOCK_HALF + min_lift), axis=-1)


def table_goal_count(task: str, num_blocks: int) -> int:
    """Most goals of `task` that can lie on the table itself."""
    if task == "tower":
        return 1
    if task == "multi_tower":
        return 3
    if task == "pyramid":
        return int((PYRAMID_LAYOUT[:num_blocks, 1] == 0).sum())
    return num_blocks


def spawn_half_range(task: str, num_blocks: int) -> float:
    """Half-side of the square where cubes start: the original's SPAWN_RANGE, widened
    (up to 0.24, inside the table) until the gripper's clear disc, the cubes and the
    goal footprints fit at MIN_SEPARATION (about AREA_PER_POINT each)."""
    points = num_blocks + table_goal_count(task, num_blocks)
    area = np.pi * GRIPPER_CLEARANCE**2 + AREA_PER_POINT * points
    return float(np.clip(np.sqrt(area) / 2, SPAWN_RANGE, 0.24))


def sample_block_positions(key, task: str, goals, num_active, num_blocks: int):
    """Initial cube centres [N, 3] on the table: MIN_SEPARATION apart, GRIPPER_CLEARANCE
    from the gripper's start and MIN_SEPARATION from every active goal on the table
    (so no cube starts on another's target)."""
    slot = jnp.arange(goals.shape[0])
    on_table = (slot < num_active) & (goals[:, 2] < BLOCK_HALF + 1e-3)
    occupied = jnp.concatenate([jnp.array(GRIPPER_START[:2])[None], goals[:, :2]])
    clearance = jnp.concatenate([jnp.array([GRIPPER_CLEARANCE]), jnp.where(on_table, MIN_SEPARATION, -jnp.inf)])
    centre, half = jnp.array(GRIPPER_START[:2]), spawn_half_range(task, num_blocks)
    xy = _sample_separated(key, centre - half, centre + half, num_blocks, occupied, clearance)
    return jnp.concatenate([xy, jnp.full((num_blocks, 1), BLOCK_HALF)], axis=1)
