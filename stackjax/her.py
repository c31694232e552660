"""A device-resident hindsight experience replay buffer (HER, Andrychowicz et al. 2017,
https://arxiv.org/abs/1707.01495), written as flashbax-style pure functions.

Storage is by episode: every env owns a ring of episode rows in fixed [R, T + 1, ...]
arrays, written in place by scatters (jit `add` with `donate_argnums=0`). A row becomes
sampleable once its episode is truncated, and stops being sampleable the moment its env
starts overwriting it. `sample` draws transitions uniformly over all stored transitions
and relabels a `her_ratio` fraction of goals with the "future" strategy: the achieved
block positions at a uniformly drawn later step of the same episode (optionally only
where some block moves by then, or only where every cube is still over the table).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import jax
import jax.numpy as jnp
from flax import struct

from stackjax.cli import require_in_range
from stackjax.config import AIR_HEIGHT, BufferConfig
from stackjax.env.goals import centre_box, has_lifted_goal
from stackjax.env.reward import DELTA, compute_reward, is_success
from stackjax.env.scene import BLOCK_HALF, off_table
from stackjax.env.stack import (
    ACTION_SIZE,
    BLOCK_FEATURES,
    GOAL_FEATURES,
    ROBOT_FEATURES,
    Observation,
    resting_block_features,
)

_FLOAT_BYTES, _BOOL_BYTES, _INT_BYTES = 4, 1, 4
MOVED = 0.01  # m a block must move for `relabel_moved_only` to relabel with its position
DISTRACTOR_CLEARANCE = 0.1  # m in the plane: two cube widths, out of the fingers' reach
DISTRACTOR_CANDIDATES = 8  # table positions drawn per transition; the first clear one is used


@struct.dataclass
class BufferState:
    """Episode rows; row r = env * rows_per_env + j belongs to env `r // rows_per_env`."""

    robot: jax.Array  # [R, T+1, 10] observation t of the row's episode (t = T: after the last action)
    blocks: jax.Array  # [R, T+1, K, 15]
    action: jax.Array  # [R, T, 4] action taken in observation t
    goal: jax.Array  # [R, K, 3] desired goal of the episode
    mask: jax.Array  # [R, K] bool, active blocks of the episode
    length: jax.Array  # [R] int32 transitions of the completed episode; 0 while empty or being written
    row: jax.Array  # [E] int32 row each env is writing
    step: jax.Array  # [E] int32 next transition index of each env within its row


@struct.dataclass
class Transition:
    """A sampled batch."""

    obs: Observation  # [B, ...] goal possibly relabelled
    action: jax.Array  # [B, 4]
    reward: jax.Array  # [B] float32, compute_reward on next_obs with the (relabelled) goal
    next_obs: Observation  # [B, ...] same goal and mask as obs


@dataclasses.dataclass(frozen=True)
class HERBuffer:
    """The buffer's pure functions and its static sizes.

    `add(state, obs, action, next_obs, truncated, valid=None)` takes a step of all E
    envs: obs [E] (what each action was taken in), action [E, 4], next_obs [E] (the
    observation after the action, before any auto-reset), truncated [E] bool and
    optionally valid [E] bool: an invalid env's transition is dropped together with the
    unfinished episode it belongs to. `sample(state, key,
    batch_size)` needs `batch_size` static under jit and at least one complete episode
    (`can_sample`).
    """

    init: Callable[[], BufferState]
    add: Callable[..., BufferState]
    sample: Callable[[BufferState, jax.Array, int], Transition]
    can_sample: Callable[[BufferState], jax.Array]
    num_transitions: Callable[[BufferState], jax.Array]
    capacity: int  # transitions of storage: num_envs * rows_per_env * max_episode_steps
    rows_per_env: int
    num_envs: int
    max_episode_steps: int
    num_slots: int
    her_ratio: float


def bytes_per_transition(num_slots: int, max_episode_steps: int) -> float:
    """Storage bytes per transition of capacity, amortised over an episode row (the
    T + 1 observations, T actions, goal, mask and length). The [E] write cursors
    (8 bytes per env) are left out."""
    k, t = num_slots, max_episode_steps
    obs_bytes = (ROBOT_FEATURES + k * BLOCK_FEATURES) * _FLOAT_BYTES
    row_bytes = (
        (t + 1) * obs_bytes
        + t * ACTION_SIZE * _FLOAT_BYTES
        + k * GOAL_FEATURES * _FLOAT_BYTES
        + k * _BOOL_BYTES
        + _INT_BYTES
    )
    return row_bytes / t


def make_her_buffer(
    config: BufferConfig, num_envs: int, max_episode_steps: int, num_slots: int, num_cubes: int | None = None
) -> HERBuffer:
    """A HER buffer for `num_envs` lockstep envs, episodes of up to `max_episode_steps`
    transitions and `num_slots` (K) block slots. Capacity rounds down to whole episode
    rows per env; each env needs at least 2 rows (one complete while one is written).
    `num_cubes` (the scene's cubes, default K) bounds the active cubes a hindsight
    distractor (`config.distractor_prob`) may make."""
    require_in_range("num_envs", num_envs, 1, math.inf)
    require_in_range("max_episode_steps", max_episode_steps, 1, math.inf)
    require_in_range("num_slots", num_slots, 1, math.inf)
    e, t_max, k = num_envs, max_episode_steps, num_slots
    rows_per_env = config.capacity // (e * t_max)
    if rows_per_env < 2:
        raise ValueError(
            f"capacity {config.capacity} gives {rows_per_env} episode rows per env; need at least 2, "
            f"so capacity >= {2 * e * t_max} (2 x num_envs {e} x max_episode_steps {t_max})"
        )
    num_rows = e * rows_per_env
    her_ratio = float(config.her_ratio)
    num_cubes = k if num_cubes is None else num_cubes
    require_in_range("num_cubes", num_cubes, 1, k)

    def init() -> BufferState:
        return BufferState(
            robot=jnp.zeros((num_rows, t_max + 1, ROBOT_FEATURES), jnp.float32),
            blocks=jnp.zeros((num_rows, t_max + 1, k, BLOCK_FEATURES), jnp.float32),
            action=jnp.zeros((num_rows, t_max, ACTION_SIZE), jnp.float32),
            goal=jnp.zeros((num_rows, k, GOAL_FEATURES), jnp.float32),
            mask=jnp.zeros((num_rows, k), bool),
            length=jnp.zeros(num_rows, jnp.int32),
            row=jnp.arange(e, dtype=jnp.int32) * rows_per_env,  # each env starts at its ring's first row
            step=jnp.zeros(e, jnp.int32),
        )

    def add(
        state: BufferState,
        obs: Observation,
        action: jax.Array,
        next_obs: Observation,
        truncated: jax.Array,
        valid: jax.Array | None = None,
    ) -> BufferState:
        row, step = state.row, state.step  # [E], [E]
        valid = jnp.ones_like(row, bool) if valid is None else jnp.asarray(valid, bool)  # [E]
        # An episode longer than T would write out of bounds: end its row at T instead.
        done = valid & (jnp.asarray(truncated, bool) | (step + 1 >= t_max))  # [E]
        # Invalid transitions (a physics blow-up) write nothing: their row index points
        # past the buffer and mode="drop" discards the scatter.
        write_row = jnp.where(valid, row, num_rows)  # [E]
        put = lambda array, index, value: array.at[index].set(value, mode="drop")
        # Every env writes a distinct row, so these scatters never collide. next_obs goes
        # to t+1 on every step: the next add overwrites it with the same observation
        # unless the episode ended, and this avoids a select over the whole buffer.
        robot = put(put(state.robot, (write_row, step), obs.robot), (write_row, step + 1), next_obs.robot)
        blocks = put(put(state.blocks, (write_row, step), obs.blocks), (write_row, step + 1), next_obs.blocks)
        new_action = put(state.action, (write_row, step), action)
        goal = put(state.goal, write_row, obs.goal)  # constant within an episode
        mask = put(state.mask, write_row, obs.mask)
        ring_start = (row // rows_per_env) * rows_per_env  # [E]
        next_row = jnp.where(done, ring_start + (row - ring_start + 1) % rows_per_env, row)  # [E]
        # Completed rows get their length; the row an env moves on to is being
        # overwritten from now on, so it leaves the sampleable set (rows_per_env >= 2
        # makes next_row != row for finished envs, and unfinished rows are already 0).
        length = state.length.at[row].set(jnp.where(done, step + 1, 0)).at[next_row].set(0)
        # An invalid env drops the episode it was writing: it starts over in the same row
        # (whose length is still 0, so nothing of it was ever sampleable).
        return BufferState(
            robot=robot,
            blocks=blocks,
            action=new_action,
            goal=goal,
            mask=mask,
            length=length,
            row=next_row,
            step=jnp.where(done | ~valid, 0, step + 1),
        )

    def sample(state: BufferState, key: jax.Array, batch_size: int) -> Transition:
        key_index, key_her, key_future, key_distractor = jax.random.split(key, 4)
        length = state.length  # [R]
        ends = jnp.cumsum(length)  # [R] transitions up to and including each row
        total = jnp.maximum(ends[-1], 1)  # an empty buffer samples garbage rather than failing
        # One uniform draw over all stored transitions; empty rows have zero width in `ends`.
        u = jax.random.randint(key_index, (batch_size,), 0, total, jnp.int32)  # [B]
        row = jnp.searchsorted(ends, u, side="right").astype(jnp.int32)  # [B]
        row = jnp.minimum(row, num_rows - 1)  # only reachable when the buffer is empty
        ep_len = length[row]  # [B]
        t = u - (ends[row] - ep_len)  # [B] in [0, ep_len)
        # "future" strategy: a uniform step f in [t, ep_len - 1]; its achieved goal is the
        # block positions after transition f, observation f + 1.
        uniform = jax.random.uniform(key_future, (batch_size,))  # [B]
        future = t + jnp.floor(uniform * (ep_len - t)).astype(jnp.int32)  # [B]
        future = jnp.minimum(future, ep_len - 1)  # float rounding can reach ep_len
        mask = state.mask[row]  # [B, K]
        achieved = state.blocks[row, future + 1, :, :GOAL_FEATURES]  # [B, K, 3]
        achieved = jnp.where(mask[..., None], achieved, 0.0)  # padded slots keep a zero goal
        relabel = jax.random.bernoulli(key_her, her_ratio, (batch_size,))  # [B]
        if config.relabel_moved_only:
            now = state.blocks[row, t, :, :GOAL_FEATURES]  # [B, K, 3]
            moved = jnp.linalg.norm(achieved - now, axis=-1) >= MOVED  # [B, K]
            relabel &= jnp.any(mask & moved, axis=-1)
        if config.relabel_on_table_only:
            relabel &= ~off_table(achieved, mask)
        goal = jnp.where(relabel[:, None, None], achieved, state.goal[row])  # [B, K, 3]
        obs = Observation(robot=state.robot[row, t], blocks=state.blocks[row, t], goal=goal, mask=mask)
        next_obs = Observation(robot=state.robot[row, t + 1], blocks=state.blocks[row, t + 1], goal=goal, mask=mask)
        if config.distractor_prob > 0:  # static
            obs, next_obs = add_distractor(
                key_distractor, obs, next_obs, config.distractor_prob, num_cubes, config.distractor_air_prob
            )
        reward = compute_reward(next_obs.block_pos, next_obs.gripper_pos, goal, mask)  # [B]
        return Transition(obs=obs, action=state.action[row, t], reward=reward, next_obs=next_obs)

    def can_sample(state: BufferState) -> jax.Array:
        return jnp.any(state.length > 0)  # [] bool

    def num_transitions(state: BufferState) -> jax.Array:
        return jnp.sum(state.length).astype(jnp.int32)  # []

    return HERBuffer(
        init=init,
        add=add,
        sample=sample,
        can_sample=can_sample,
        num_transitions=num_transitions,
        capacity=num_rows * t_max,
        rows_per_env=rows_per_env,
        num_envs=e,
        max_episode_steps=t_max,
        num_slots=k,
        her_ratio=her_ratio,
    )


def add_distractor(
    key: jax.Array, obs: Observation, next_obs: Observation, prob: float, num_cubes: int, air_prob: float = 0.0
) -> tuple[Observation, Observation]:
    """With probability `prob`, a transition [B] whose episode has fewer than `num_cubes`
    active cubes gets one more in its first empty slot, at rest on the table at least
    DISTRACTOR_CLEARANCE in the plane from every active cube (before and after), every
    goal and the gripper (before and after). Its goal is where it rests (placed), or,
    with probability `air_prob` where every active goal rests on the table and some
    active cube is not yet at its goal, above another such clear point by
    U(DELTA, AIR_HEIGHT) (unmet: pick-and-place with 2 cubes, seen while the other cube
    is placed first; never after, where the real episode would go on to lift it). Where
    fewer than the clear points needed are among DISTRACTOR_CANDIDATES draws, the
    transition stays as it was."""
    key_use, key_xy = jax.random.split(key)
    batch, k = obs.mask.shape
    rows = jnp.arange(batch)
    slot = jnp.argmax(~obs.mask, axis=-1)  # [B] the first empty slot
    room = jnp.sum(obs.mask, axis=-1) < num_cubes  # [B] (num_cubes <= K: an empty slot exists)
    low, high = centre_box()
    xy = jax.random.uniform(key_xy, (batch, DISTRACTOR_CANDIDATES, 2), minval=low, maxval=high)  # [B, C, 2]
    # What the distractor must keep clear of: cubes and goals (inactive slots far away), gripper.
    far = jnp.where(obs.mask[..., None], 0.0, jnp.inf)  # [B, K, 1]
    others = [obs.block_pos[..., :2] + far, next_obs.block_pos[..., :2] + far, obs.goal[..., :2] + far]
    others += [obs.gripper_pos[:, None, :2], next_obs.gripper_pos[:, None, :2]]
    others = jnp.concatenate(others, axis=1)  # [B, 3K + 2, 2]
    gap = jnp.min(jnp.linalg.norm(xy[:, :, None] - others[:, None], axis=-1), axis=-1)  # [B, C]
    clear = gap >= DISTRACTOR_CLEARANCE
    first = jnp.argmax(clear, axis=-1)  # [B] the cube's point
    pos = jnp.concatenate([xy[rows, first], jnp.full((batch, 1), BLOCK_HALF)], axis=-1)  # [B, 3]
    goal = pos  # [B, 3] placed
    if air_prob > 0:  # static: without air goals, the keys and the work stay as they were
        key_use, key_air, key_lift = jax.random.split(key_use, 3)
        # An air goal stands over the last clear point, which is another one where two are clear.
        last = DISTRACTOR_CANDIDATES - 1 - jnp.argmax(clear[:, ::-1], axis=-1)  # [B]
        air = jax.random.bernoulli(key_air, air_prob, (batch,)) & ~has_lifted_goal(obs.goal, obs.mask)
        air &= ~is_success(obs.block_pos, obs.goal, obs.mask) & (last != first)
        lift = jax.random.uniform(key_lift, (batch,), minval=DELTA, maxval=AIR_HEIGHT)  # [B]
        air_goal = jnp.concatenate([xy[rows, last], (BLOCK_HALF + lift)[:, None]], axis=-1)  # [B, 3]
        goal = jnp.where(air[:, None], air_goal, pos)
    use = jax.random.bernoulli(key_use, prob, (batch,)) & room & jnp.any(clear, axis=-1)
    into = use[:, None] & (jnp.arange(k) == slot[:, None])  # [B, K]

    def with_cube(o: Observation) -> Observation:
        features = resting_block_features(pos, o.robot)  # [B, 15]
        return o.replace(
            blocks=jnp.where(into[..., None], features[:, None], o.blocks),
            goal=jnp.where(into[..., None], goal[:, None], o.goal),
            mask=o.mask | into,
        )

    return with_cube(obs), with_cube(next_obs)


def describe_batch(batch: Transition) -> dict[str, jax.Array]:
    """What the (relabelled) goals of a sampled batch ask for, as shares of it []:
    `batch_lifted_goals` raise some cube more than half a cube above the table (into
    the air or onto another cube: a grasp), `batch_placed` are met at the next
    observation (reward >= 0), `batch_lifted_placed` both, the positive examples of a
    lift. A policy that stops lifting stops producing the last. `batch_off_table_goals`
    put some active cube outside the table top (hindsight goals of a knocked-off cube)."""
    lifted = has_lifted_goal(batch.obs.goal, batch.obs.mask, min_lift=BLOCK_HALF)  # [B]
    goal_off_table = off_table(batch.obs.goal, batch.obs.mask)  # [B]
    placed = batch.reward >= 0  # [B]
    share = lambda x: jnp.mean(x.astype(jnp.float32))
    return {
        "batch_lifted_goals": share(lifted),
        "batch_placed": share(placed),
        "batch_lifted_placed": share(lifted & placed),
        "batch_off_table_goals": share(goal_off_table),
    }
