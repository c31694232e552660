"""StackEnv: the pure-functional MJX block-stacking environment (Li et al., ICRA 2020,
https://arxiv.org/abs/1912.11032; observations after OpenAI's Fetch tasks,
https://arxiv.org/abs/1802.09464).

MuJoCo Playground's shape: `reset(key) -> State` and `step(State, action) -> State`,
both pure, so `jax.jit`, `jax.vmap` and `jax.lax.scan` compose over them. Episodes end
by truncation only, after 50 steps per active block; `step` then resets the env in
place and keeps the transition's last observation in `State.final_obs` for
bootstrapping.
"""

from __future__ import annotations

import contextlib
import importlib.util
import sys

import jax
import jax.numpy as jnp
from flax import struct

with contextlib.redirect_stdout(sys.stderr):  # MJX prints "Failed to import warp" on stdout
    from mujoco import mjx

from stackjax.config import STEPS_PER_BLOCK, EnvConfig
from stackjax.env import goals as goal_lib
from stackjax.env import scene
from stackjax.env.reward import blocks_placed, compute_reward, is_success

ROBOT_FEATURES = 10  # grip xyz, 2 finger positions, grip velocity x dt, 2 finger velocities x dt
BLOCK_FEATURES = 15  # xyz, xyz - grip, euler xyz, (velocity - grip velocity) x dt, angular velocity x dt
GOAL_FEATURES = 3
ACTION_SIZE = 4  # dx, dy, dz of the gripper target (x 0.05 m), finger opening
ACTION_SCALE = 0.05
# An active cube beyond these bounds has been thrown out of the workspace (m); parked
# inactive cubes sit at x >= 1 m and are not checked.
WORKSPACE_XY_LIMIT = 1.0
WORKSPACE_Z_LIMITS = (-0.5, 2.0)
IDENTITY_QUAT = (1.0, 0.0, 0.0, 0.0)  # wxyz
CLEAR_OF_PLACED = 0.1  # m from the top placed cube's centre up to the grip site of a placed start


@struct.dataclass
class Observation:
    """The entity-structured observation, padded to K block slots."""

    robot: jax.Array  # [..., 10]
    blocks: jax.Array  # [..., K, 15], zero in inactive slots
    goal: jax.Array  # [..., K, 3] desired goal, zero in inactive slots
    mask: jax.Array  # [..., K] bool, True for active blocks

    @property
    def gripper_pos(self) -> jax.Array:  # [..., 3]
        return self.robot[..., :3]

    @property
    def block_pos(self) -> jax.Array:  # [..., K, 3], the achieved goal
        return self.blocks[..., :3]


def resting_block_features(pos: jax.Array, robot: jax.Array) -> jax.Array:
    """The features [..., 15] of an upright cube at rest at `pos` [..., 3], seen from
    the robot features [..., 10], laid out as `StackEnv._observe` lays them out."""
    grip_pos, grip_vel_dt = robot[..., :3], robot[..., 5:8]
    zeros = jnp.zeros_like(pos)
    return jnp.concatenate([pos, pos - grip_pos, zeros, -jnp.broadcast_to(grip_vel_dt, pos.shape), zeros], axis=-1)


@struct.dataclass
class State:
    """One environment's state. `obs` is what the agent acts on next (after an
    auto-reset: the new episode's first observation); `final_obs`, `reward`,
    `success` and `truncated` describe the transition that `step` just made. A step
    whose physics went non-finite or threw a cube out of the workspace sets `blown_up`:
    the env is reset at once and the transition must not be learned from (its
    `final_obs` is the observation before the step, so every field stays finite)."""

    data: mjx.Data
    obs: Observation
    final_obs: Observation
    reward: jax.Array  # [] float32, compute_reward(final_obs)
    success: jax.Array  # [] bool, every active block placed in final_obs
    truncated: jax.Array  # [] bool, the transition ended its episode by time
    blown_up: jax.Array  # [] bool, the transition's physics failed; the env was reset
    step_count: jax.Array  # [] int32, steps taken in the current episode
    key: jax.Array  # typed PRNG key for goals and resets


class StackEnv:
    """N cubes, a Fetch-style two-finger gripper and a goal per cube.

    The compiled physics holds `config.num_blocks` cubes; observations have
    `config.padded_blocks` slots. Inactive cubes rest far off the table, masked.
    """

    def __init__(self, config: EnvConfig, num_worlds: int = 1, warp_graph_mode: str | None = None):
        """`num_worlds`: the most envs stepped together under `jax.vmap`. The warp
        implementation pools the contacts and constraints of all of them in arrays
        sized here; the jax implementation ignores it. `warp_graph_mode`: how warp's
        calls capture CUDA graphs, one of WARP_GRAPH_MODES (None: MJX's choice, `warp`
        on a GPU); warp only."""
        require_impl(config.impl)
        if warp_graph_mode is not None and (config.impl != "warp" or warp_graph_mode not in WARP_GRAPH_MODES):
            raise ValueError(
                f"warp_graph_mode must be None or, under impl warp, one of {WARP_GRAPH_MODES}; got {warp_graph_mode!r}"
            )
        if not (isinstance(num_worlds, int) and num_worlds >= 1):
            raise ValueError(f"num_worlds must be a positive integer; got {num_worlds!r}")
        self.config = config
        self.num_blocks = config.num_blocks
        self.num_slots = config.padded_blocks
        self.num_worlds = num_worlds
        self.mj_model = scene.build_mj_model(config.num_blocks, config.physics)
        self.mjx_model = mjx.put_model(self.mj_model, impl=config.impl, graph_mode=_graph_mode(warp_graph_mode))
        sizes = {}
        if config.impl == "warp":
            self.mjx_model = _quiet_warp(self.mjx_model)
            contacts = scene.max_contacts(config.num_blocks)
            sizes = {"naconmax": num_worlds * contacts, "njmax": scene.max_constraint_rows(config.num_blocks)}
        self._data_template = mjx.make_data(self.mj_model, impl=config.impl, **sizes)
        self._ctrl_low = jnp.asarray(self.mj_model.actuator_ctrlrange[:, 0], jnp.float32)
        self._ctrl_high = jnp.asarray(self.mj_model.actuator_ctrlrange[:, 1], jnp.float32)
        self._parked = jnp.asarray(scene.parked_positions(config.num_blocks))  # [N, 3]

    def pool_use(self, data: mjx.Data) -> jax.Array:
        """Warp only: [contacts in use / pool size, largest constraint rows of a world /
        rows per world] of a batched `data`; a value of 1 means the pool overflowed and
        `num_worlds` or `scene.max_contacts` must grow."""
        pool = data._impl  # the warp arrays; MJX 3.17 names `data._impl.<field>` as the way to them
        return jnp.stack([pool.nacon[0] / pool.naconmax, jnp.max(pool.nefc) / pool.njmax]).astype(jnp.float32)

    @property
    def dt(self) -> float:
        return self.config.physics.control_dt

    @property
    def max_episode_steps(self) -> int:
        """Steps of the longest episode (every cube active)."""
        return self.config.max_episode_steps

    # -- episode start ---------------------------------------------------------------

    def reset(self, key: jax.Array) -> State:
        """A new episode: goals from the task's distribution (or, half the time, from
        `config.rehearsal_task`'s), cubes on the table; with
        probability `config.starts.grasp_start_prob`, one active cube starts in the closed
        fingers, lifted by U(0, `grasp_start_height`); with `pregrasp_start_prob`, between
        the open fingers on the table (with `pregrasp_start_spread`, the open hand anywhere
        on the way from there to the free start); with `placed_start_prob`, all active
        cubes but the one with the highest goal at their goals (that one is then the held
        or pre-grasp cube), or with `placed_start_partial` those with the 1..active-1
        lowest goals."""
        key, key_count, key_goal, key_blocks = jax.random.split(key, 4)
        num_active = self._sample_num_active(key_count)
        n, k = self.num_blocks, self.num_slots
        goal, start = self._sample_task(self.config.task, key_goal, key_blocks, num_active)  # [N, 3] each
        if self.config.rehearsal_task is not None:  # static, as below
            key, key_rehearse, key_old_goal, key_old_blocks = jax.random.split(key, 4)
            task = self.config.rehearsal_task
            old_goal, old_start = self._sample_task(task, key_old_goal, key_old_blocks, num_active)
            rehearse = jax.random.uniform(key_rehearse) < 0.5
            goal, start = jnp.where(rehearse, old_goal, goal), jnp.where(rehearse, old_start, start)
        active = jnp.arange(n) < num_active
        block_pos = jnp.where(active[:, None], start, self._parked)  # [N, 3]
        gripper = jnp.asarray(scene.GRIPPER_START, jnp.float32)
        fingers = finger_targets = jnp.full(2, self.config.physics.finger_open)
        starts = self.config.starts
        held_prob, pregrasp_prob = starts.grasp_start_prob, starts.pregrasp_start_prob
        if starts.placed_start_prob > 0:  # static, as below
            key, key_placed, key_rank = jax.random.split(key, 3)
            placed = jax.random.uniform(key_placed) < starts.placed_start_prob
            rank = _goal_rank(key_rank, goal, active)  # [N]: the lowest goals are supported without the rest
            count = num_active - 1
            if starts.placed_start_partial:  # static, as below
                key, key_count = jax.random.split(key)
                # 1..active-1; a single cube: none placed (randint gives its minval when maxval <= minval)
                count = jnp.minimum(jax.random.randint(key_count, (), 1, num_active), num_active - 1)
            at_goal = placed & (rank < count)  # [N]; parked cubes rank last
            free = jnp.argmax(rank == count)  # the next cube to place
            block_pos = jnp.where(at_goal[:, None], goal, block_pos)
            # A standing tower may reach the gripper's start: the hand starts above it.
            top = jnp.max(jnp.where(at_goal, goal[:, 2], 0.0))
            gripper = gripper.at[2].set(jnp.maximum(gripper[2], top + CLEAR_OF_PLACED))
        if held_prob > 0 or pregrasp_prob > 0:  # static: without them, the keys stay as they were
            key, key_grasp, key_which = jax.random.split(key, 3)
            draw = jax.random.uniform(key_grasp)  # held below held_prob, pre-grasp in the next pregrasp_prob
            held = draw < held_prob
            pregrasp = ~held & (draw < held_prob + pregrasp_prob)
            which = jax.random.randint(key_which, (), 0, num_active)
            if starts.placed_start_prob > 0:
                which = jnp.where(placed, free, which)
            if starts.grasp_start_height > 0:  # static, as above
                key, key_lift = jax.random.split(key)
                lift = jax.random.uniform(key_lift, (), maxval=starts.grasp_start_height)
                block_pos = block_pos.at[which, 2].add(jnp.where(held, lift, 0.0))
            # Grip site at the cube's centre; held: pads touching its faces, servos squeezing
            # shut; pre-grasp: fingers open around it, or with pregrasp_start_spread on the
            # way from there to the free start (straight up, then across: clear of the cube).
            open_hand = block_pos[which]  # [3]
            if starts.pregrasp_start_spread:  # static, as above
                key, key_way = jax.random.split(key)
                up = gripper[2] - open_hand[2]  # m, the way's first leg
                across = jnp.linalg.norm(gripper[:2] - open_hand[:2])  # m, its second
                along = jax.random.uniform(key_way) * (up + across)
                share_across = jnp.clip((along - up) / jnp.maximum(across, 1e-6), 0.0, 1.0)
                xy = open_hand[:2] + share_across * (gripper[:2] - open_hand[:2])
                open_hand = jnp.concatenate([xy, open_hand[2:] + jnp.minimum(along, up)])
            gripper = jnp.where(held, block_pos[which], jnp.where(pregrasp, open_hand, gripper))
            fingers = jnp.where(held, scene.BLOCK_HALF, fingers)
            finger_targets = jnp.where(held, 0.0, finger_targets)
        quat = jnp.broadcast_to(jnp.asarray(IDENTITY_QUAT), (n, 4))
        qpos = jnp.concatenate([gripper, fingers, jnp.concatenate([block_pos, quat], 1).ravel()])
        data = self._data_template.replace(
            qpos=qpos,
            qvel=jnp.zeros_like(self._data_template.qvel),
            ctrl=jnp.concatenate([gripper, finger_targets]),
        )
        padded_goal = jnp.zeros((k, 3)).at[:n].set(jnp.where(active[:, None], goal, 0.0))
        mask = jnp.arange(k) < num_active
        obs = self._observe(data, padded_goal, mask)
        return State(
            data=data,
            obs=obs,
            final_obs=obs,
            reward=compute_reward(obs.block_pos, obs.gripper_pos, obs.goal, obs.mask),
            success=is_success(obs.block_pos, obs.goal, obs.mask),
            truncated=jnp.array(False),
            blown_up=jnp.array(False),
            step_count=jnp.array(0, jnp.int32),
            key=key,
        )

    def _sample_task(self, task: str, key_goal: jax.Array, key_blocks: jax.Array, num_active: jax.Array):
        """Goals and the cubes' starts [N, 3] of an episode of `task`."""
        n = self.num_blocks
        goal = goal_lib.sample_goals(task, key_goal, num_active, n, self.config.air_height)
        return goal, goal_lib.sample_block_positions(key_blocks, task, goal, num_active, n)

    def with_tower(self, state: State, xy: tuple[float, float]) -> State:
        """`state` (batched or not) with every cube moved into one upright tower at `xy`,
        each touching the one below (the start of `stackjax.env.fidelity`'s checks).
        Only the cubes' qpos changes: their velocities stay as they were (zero after a
        reset), and `obs` catches up at the next `step`."""
        centres = jnp.asarray(scene.tower_positions(self.num_blocks, xy))  # [N, 3]
        cubes = jnp.concatenate([centres, jnp.tile(jnp.asarray(IDENTITY_QUAT), (self.num_blocks, 1))], axis=1)  # [N, 7]
        qpos = state.data.qpos.at[..., scene.ROBOT_QPOS :].set(cubes.ravel())
        return state.replace(data=state.data.replace(qpos=qpos))

    def _sample_num_active(self, key):
        low, high = self.config.fewest_active, self.num_blocks
        if low == high:
            return jnp.array(high, jnp.int32)
        return jax.random.randint(key, (), low, high + 1, jnp.int32)

    # -- one control step ------------------------------------------------------------

    def step(self, state: State, action: jax.Array) -> State:
        """Apply `action` [4] in [-1, 1] for one control period, then auto-reset if the
        episode's time is up."""
        data = state.data.replace(ctrl=self.apply_action(state.data.ctrl, action))
        data = jax.lax.fori_loop(0, self.config.physics.substeps, lambda _, d: mjx.step(self.mjx_model, d), data)
        obs = self._observe(data, state.obs.goal, state.obs.mask)
        blown_up = _physics_failed(data, obs)
        obs = select(blown_up, state.obs, obs)
        step_count = state.step_count + 1
        truncated = step_count >= STEPS_PER_BLOCK * jnp.sum(state.obs.mask)
        ended = truncated | blown_up
        key, key_reset = jax.random.split(state.key)
        fresh = self.reset(key_reset)
        return State(
            data=_restart_where(ended, fresh.data, data),
            obs=select(ended, fresh.obs, obs),
            final_obs=obs,
            reward=compute_reward(obs.block_pos, obs.gripper_pos, obs.goal, obs.mask),
            success=is_success(obs.block_pos, obs.goal, obs.mask),
            truncated=truncated,
            blown_up=blown_up,
            step_count=jnp.where(ended, 0, step_count),
            key=key,
        )

    def apply_action(self, ctrl: jax.Array, action: jax.Array) -> jax.Array:
        """New servo targets [5]: the gripper target moves by 0.05 m x action[:3] within
        the workspace; action[3] sets both fingers from closed (-finger_ramp) through
        finger_neutral (0) to open (finger_ramp), linearly on each side."""
        physics = self.config.physics
        action = jnp.clip(action, -1.0, 1.0)
        target = ctrl[:3] + ACTION_SCALE * action[:3]
        neutral = physics.finger_open / 2 if physics.finger_neutral is None else physics.finger_neutral
        grip = jnp.clip(action[3] / physics.finger_ramp, -1.0, 1.0)
        fingers = jnp.full(2, neutral + grip * jnp.where(grip < 0, neutral, physics.finger_open - neutral))
        return jnp.clip(jnp.concatenate([target, fingers]), self._ctrl_low, self._ctrl_high)

    # -- observation ---------------------------------------------------------------

    def _observe(self, data, goal, mask) -> Observation:
        """Features from qpos / qvel only (no internal MJX arrays), so every MJX
        implementation gives the same observation."""
        n, k, dt = self.num_blocks, self.num_slots, self.dt
        qpos, qvel = data.qpos, data.qvel
        grip_pos, grip_vel = qpos[:3], qvel[:3]
        robot = jnp.concatenate([grip_pos, qpos[3:5], grip_vel * dt, qvel[3:5] * dt])
        block_q = qpos[scene.ROBOT_QPOS :].reshape(n, scene.BLOCK_QPOS)
        block_v = qvel[scene.ROBOT_QPOS :].reshape(n, scene.BLOCK_QVEL)
        pos, quat = block_q[:, :3], block_q[:, 3:]
        ang_vel_world = jax.vmap(_rotate)(quat, block_v[:, 3:])  # free joint: local frame
        blocks = jnp.concatenate(
            [
                pos,
                pos - grip_pos,
                jax.vmap(quat_to_euler)(quat),
                (block_v[:, :3] - grip_vel) * dt,
                ang_vel_world * dt,
            ],
            axis=1,
        )  # [N, 15]
        blocks = jnp.zeros((k, BLOCK_FEATURES)).at[:n].set(blocks)
        blocks = jnp.where(mask[:, None], blocks, 0.0)
        return Observation(robot=robot, blocks=blocks, goal=goal, mask=mask)


def _physics_failed(data, obs: Observation) -> jax.Array:
    """Non-finite state, or an active cube out of the workspace []."""
    finite = jnp.all(jnp.isfinite(data.qpos)) & jnp.all(jnp.isfinite(data.qvel))
    pos = obs.block_pos  # [K, 3]
    outside = (jnp.abs(pos[:, 0]) > WORKSPACE_XY_LIMIT) | (jnp.abs(pos[:, 1]) > WORKSPACE_XY_LIMIT)
    outside |= (pos[:, 2] < WORKSPACE_Z_LIMITS[0]) | (pos[:, 2] > WORKSPACE_Z_LIMITS[1])
    return ~finite | jnp.any(obs.mask & outside)


def select(condition: jax.Array, if_true, if_false):
    """The pytree `if_true` where `condition` [] holds, else `if_false` (auto-resets,
    blow-up rollbacks)."""
    return jax.tree.map(lambda a, b: jnp.where(condition, a, b), if_true, if_false)


# The fields of mjx.Data that define the physics state: `mjx.step` recomputes every
# other one from these. A reset selects only them, which also keeps the warp
# implementation's contact pool (one array for all worlds, not per env) out of the
# per-env select.
PHYSICS_STATE_FIELDS = ("time", "qpos", "qvel", "act", "qacc_warmstart", "ctrl")


def _restart_where(ended: jax.Array, fresh: mjx.Data, data: mjx.Data) -> mjx.Data:
    """`data` with the physics state of `fresh` where `ended`."""
    return data.replace(**{f: jnp.where(ended, getattr(fresh, f), getattr(data, f)) for f in PHYSICS_STATE_FIELDS})


def _quiet_warp(mjx_model: mjx.Model) -> mjx.Model:
    """A warp model that keeps warp's pool-overflow warnings but not those of the solver
    and line-search iteration limits: PhysicsConfig caps both on purpose, as C MuJoCo
    and the jax implementation do silently, and on a GPU warp prints the warning at
    every step (211 MB of training log in 8 minutes). Warp's info messages (a line per
    kernel module loaded) go too; its warnings stay."""
    import warp

    warp.config.log_level = max(warp.config.log_level, warp.LOG_WARNING)
    from mujoco.mjx.third_party.mujoco_warp import OverflowType

    warn = mjx_model.opt._impl.warn_overflow & ~(OverflowType.ITERATIONS | OverflowType.LS_ITERATIONS)
    return mjx_model.tree_replace({"opt._impl.warn_overflow": int(warn)})


WARP_GRAPH_MODES = ("none", "jax", "warp", "warp_staged", "warp_staged_ex")


def _graph_mode(name: str | None):
    """MJX's GraphMode named `name` (None stays None: MJX chooses)."""
    if name is None:
        return None
    from mujoco.mjx.warp import types as warp_types

    return getattr(warp_types.GraphMode, name.upper())


def warp_installed() -> bool:
    """Whether the warp implementation can run here (the `stackjax[warp]` extra)."""
    return importlib.util.find_spec("warp") is not None


def require_impl(impl: str) -> None:
    """Raise ValueError if MJX implementation `impl` cannot run here."""
    if impl == "warp" and not warp_installed():
        raise ValueError("impl 'warp' needs warp-lang: pip install 'stackjax[warp]'")


def _goal_rank(key: jax.Array, goal: jax.Array, active: jax.Array) -> jax.Array:
    """Rank [N] of each cube's goal [N, 3] by height, lowest 0, ties broken at random;
    inactive cubes rank after every active one."""
    tie_break = jax.random.uniform(key, active.shape, maxval=1e-4)  # well under a level (LEVEL)
    height = jnp.where(active, goal[:, 2] + tie_break, jnp.inf)
    return jnp.argsort(jnp.argsort(height)).astype(jnp.int32)


def count_placed(obs: Observation) -> jax.Array:
    """Active blocks within DELTA of their goals [...]."""
    return jnp.sum(blocks_placed(obs.block_pos, obs.goal, obs.mask), axis=-1)


def to_gymnasium_dict(obs: Observation) -> dict[str, jax.Array]:
    """The Gymnasium-Robotics view of the original env: flat `observation`
    [10 + 15 K], `achieved_goal` [3 K + 3] (blocks, then the gripper) and
    `desired_goal` [3 K + 3] (goals, then zeros in the gripper's place)."""
    batch = obs.robot.shape[:-1]
    flat = lambda x: x.reshape(*batch, -1)
    return {
        "observation": jnp.concatenate([obs.robot, flat(obs.blocks)], axis=-1),
        "achieved_goal": jnp.concatenate([flat(obs.block_pos), obs.gripper_pos], axis=-1),
        "desired_goal": jnp.concatenate([flat(obs.goal), jnp.zeros_like(obs.gripper_pos)], axis=-1),
    }


def quat_to_euler(quat: jax.Array) -> jax.Array:
    """Unit quaternion (w, x, y, z) to Euler angles (roll, pitch, yaw) [3]: extrinsic
    x-y-z, the convention of gym's `rotations.mat2euler`."""
    w, x, y, z = quat
    roll = jnp.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = jnp.arcsin(jnp.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = jnp.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return jnp.stack([roll, pitch, yaw])


def _rotate(quat: jax.Array, vec: jax.Array) -> jax.Array:
    """Rotate `vec` [3] from the body frame to the world by unit quaternion `quat`."""
    w, xyz = quat[0], quat[1:]
    t = 2 * jnp.cross(xyz, vec)
    return vec + w * t + jnp.cross(xyz, t)
