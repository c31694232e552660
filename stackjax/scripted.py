"""A scripted pick-and-place expert that builds any goal configuration block by block.

It reads only the observation (no simulator state), is a pure function of
(ExpertState, Observation), and so jits and vmaps with the environment. It proves the
physics can grasp, carry, place and stack, and gives the success figures a learned
policy should approach.

CLI: python -m stackjax.scripted --task tower --blocks 4 --episodes 100 --num-envs 100 --json
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from typing import Annotated

import jax
import jax.numpy as jnp
import tyro
from flax import struct

from stackjax.config import EnvConfig, Impl, PhysicsConfig, Task
from stackjax.env.reward import DELTA
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import ACTION_SCALE, Observation, StackEnv, count_placed, require_impl
from stackjax.provenance import device_name, versions

# Phases of the state machine, in the order one block goes through them.
RISE, ABOVE_BLOCK, DESCEND, GRASP, LIFT, CARRY, LOWER, RELEASE, RETREAT, DONE = range(10)

PLACED_TOL = 0.02  # a block this close to its goal needs no more work (m)
CLEARANCE = 0.08  # travel height over the highest other block or goal (m)
MAX_TRAVEL_Z = 0.55
HELD_TOL = 0.03  # a block this close to the grip site is in the hand
XY_TOL = 0.004  # alignment before descending (m)
REACH_TOL = 0.008
GRASP_STEPS = 4  # control steps to close the fingers
RELEASE_STEPS = 4
LOWER_STEPS = 15  # longest time pressing a block down before letting go
OPEN, CLOSE = 1.0, -1.0


@struct.dataclass
class ExpertState:
    phase: jax.Array  # [] int32
    block: jax.Array  # [] int32, the block being moved
    timer: jax.Array  # [] int32, steps spent in the current phase


def init_expert() -> ExpertState:
    zero = jnp.array(0, jnp.int32)
    return ExpertState(phase=jnp.array(RISE, jnp.int32), block=zero, timer=zero)


def _build_order_key(obs: Observation) -> jax.Array:
    """Blocks are built lowest goal first (supports before what they carry; lifted
    pick-and-place goals last), ties by index; inactive blocks never."""
    level = jnp.round((obs.goal[:, 2] - BLOCK_HALF) / (2 * BLOCK_HALF))
    k = obs.mask.shape[0]
    return jnp.where(obs.mask, level * k + jnp.arange(k), jnp.inf)


def _supported(obs: Observation, i: jax.Array) -> jax.Array:
    """Whether goal i rests on the table or on another goal one level below it (so
    letting go there leaves the block standing)."""
    goal = obs.goal[i]
    below = obs.goal[:, 2] - (goal[2] - 2 * BLOCK_HALF)
    near = jnp.linalg.norm(obs.goal[:, :2] - goal[:2], axis=-1) < 2 * BLOCK_HALF * 0.9
    on_block = jnp.any(obs.mask & (jnp.abs(below) < 0.01) & near)
    return (goal[2] < BLOCK_HALF + 0.01) | on_block


def expert_step(state: ExpertState, obs: Observation) -> tuple[ExpertState, jax.Array]:
    """One decision: the next ExpertState and an action [4]."""
    grip = obs.gripper_pos
    dist_to_goal = jnp.linalg.norm(obs.block_pos - obs.goal, axis=-1)  # [K]
    unplaced = obs.mask & (dist_to_goal > PLACED_TOL)
    order = jnp.where(unplaced, _build_order_key(obs), jnp.inf)
    next_block = jnp.argmin(order).astype(jnp.int32)
    all_placed = ~jnp.any(unplaced)

    i = jnp.where(state.phase == RISE, next_block, state.block)
    block, goal = obs.block_pos[i], obs.goal[i]
    others = obs.mask & (jnp.arange(obs.mask.shape[0]) != i)
    top = jnp.max(jnp.where(others, obs.block_pos[:, 2], 0.0))
    supported = _supported(obs, i)
    # Empty-handed, clear the other blocks; carrying, also clear the goal's support
    # (or reach a goal in the air, where the block is held rather than set down).
    travel_z = jnp.minimum(top + CLEARANCE, MAX_TRAVEL_Z)
    carry_z = jnp.where(supported, goal[2] + CLEARANCE, goal[2])
    carry_z = jnp.minimum(jnp.maximum(travel_z, carry_z), MAX_TRAVEL_Z)
    held = jnp.linalg.norm(block - grip) < HELD_TOL
    offset = grip - block  # keep the grasp offset when aiming the block at its goal
    place_target = goal + offset

    phase, timer = state.phase, state.timer
    reached = lambda target, tol=REACH_TOL: jnp.linalg.norm(grip - target) < tol
    above_block = jnp.array([block[0], block[1], travel_z])
    above_goal = jnp.array([place_target[0], place_target[1], carry_z])
    up_here = jnp.array([grip[0], grip[1], travel_z])
    lifted = jnp.array([grip[0], grip[1], carry_z])
    away = jnp.array([grip[0], grip[1], MAX_TRAVEL_Z])

    # (target position, finger command, condition to advance, next phase) per phase.
    targets = jnp.stack([up_here, above_block, block, block, lifted, above_goal, place_target, grip, up_here, away])
    fingers = jnp.array([OPEN, OPEN, OPEN, CLOSE, CLOSE, CLOSE, CLOSE, OPEN, OPEN, OPEN])
    block_on_goal = jnp.linalg.norm(block - goal) < REACH_TOL
    advance = jnp.array(
        [
            reached(up_here, 0.01),
            jnp.linalg.norm((grip - above_block)[:2]) < XY_TOL,
            reached(block),
            timer >= GRASP_STEPS,
            reached(lifted, 0.01),
            jnp.linalg.norm((block - goal)[:2]) < XY_TOL,
            (block_on_goal | (timer >= LOWER_STEPS)) & supported,
            timer >= RELEASE_STEPS,
            reached(up_here, 0.01),
            False,
        ]
    )
    following = jnp.array([ABOVE_BLOCK, DESCEND, GRASP, LIFT, CARRY, LOWER, RELEASE, RETREAT, RISE, DONE])
    new_phase = jnp.where(advance[phase], following[phase], phase)
    # Start over from RISE when the block slips out of the hand, when a finished
    # configuration falls apart, and when there is nothing left to move.
    dropped = ((phase == LIFT) | (phase == CARRY) | (phase == LOWER)) & ~held
    new_phase = jnp.where(dropped | ((phase == DONE) & ~all_placed), RISE, new_phase)
    new_phase = jnp.where((phase == RISE) & all_placed, DONE, new_phase)
    timer = jnp.where(new_phase == phase, timer + 1, 0)

    action_xyz = jnp.clip((targets[phase] - grip) / ACTION_SCALE, -1.0, 1.0)
    action = jnp.concatenate([action_xyz, fingers[phase][None]])
    return ExpertState(phase=new_phase.astype(jnp.int32), block=i, timer=timer.astype(jnp.int32)), action


def make_rollout(env: StackEnv, num_envs: int):
    """A jitted function key -> (success [E], blocks placed [E]) for one episode in
    each of `num_envs` parallel envs under the expert."""
    steps = env.config.max_episode_steps

    def one_step(carry, _):
        env_state, expert = carry
        expert, action = jax.vmap(expert_step)(expert, env_state.obs)
        env_state = jax.vmap(env.step)(env_state, action)
        # A new episode restarts the state machine.
        expert = jax.tree.map(
            lambda fresh, old: jnp.where(env_state.truncated, fresh, old),
            jax.vmap(lambda _: init_expert())(jnp.arange(num_envs)),
            expert,
        )
        return (env_state, expert), (env_state.truncated, env_state.success, count_placed(env_state.final_obs))

    @jax.jit
    def rollout(key):
        env_state = jax.vmap(env.reset)(jax.random.split(key, num_envs))
        expert = jax.vmap(lambda _: init_expert())(jnp.arange(num_envs))
        _, (truncated, success, placed) = jax.lax.scan(one_step, (env_state, expert), length=steps)
        # Episodes all last `steps`: the last step is the final one.
        return success[-1] & truncated[-1], placed[-1]

    return rollout


@dataclasses.dataclass(frozen=True)
class ScriptedArgs:
    """Run the scripted expert and report its success rate."""

    task: Task = "tower"
    """Goal configuration to build."""
    blocks: int = 2
    """Number of cubes (1-9)."""
    episodes: int = 100
    """Episodes to run (rounded up to a multiple of --num-envs)."""
    num_envs: int = 100
    """Episodes run in parallel."""
    seed: int = 0
    """Random seed for goals and initial cubes."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp (GPU, needs the warp extra)."""
    physics: Annotated[PhysicsConfig, tyro.conf.OmitArgPrefixes] = PhysicsConfig()
    """The simulated scene."""
    json: bool = False
    """Print one JSON object instead of a sentence."""


def run(args: ScriptedArgs) -> dict:
    config = EnvConfig(task=args.task, num_blocks=args.blocks, impl=args.impl, physics=args.physics)
    env = StackEnv(config, num_worlds=args.num_envs)
    rollout = make_rollout(env, args.num_envs)
    rounds = -(-args.episodes // args.num_envs)
    keys = jax.random.split(jax.random.key(args.seed), rounds)
    start = time.perf_counter()
    jax.block_until_ready(rollout(keys[0]))
    compile_s = time.perf_counter() - start
    start = time.perf_counter()
    results = [rollout(k) for k in keys]
    success = jnp.concatenate([r[0] for r in results])
    placed = jnp.concatenate([r[1] for r in results])
    jax.block_until_ready(success)
    wall_s = time.perf_counter() - start
    episodes = rounds * args.num_envs
    return {
        "task": args.task,
        "blocks": args.blocks,
        "episodes": episodes,
        "success_rate": float(success.mean()),
        "mean_blocks_placed": float(placed.mean()),
        "num_envs": args.num_envs,
        "seed": args.seed,
        "impl": args.impl,
        "physics": dataclasses.asdict(args.physics),
        "device": device_name(),
        "versions": versions(),
        "compile_s": round(compile_s, 2),
        "env_steps_per_s": round(episodes * env.config.max_episode_steps / wall_s, 1),
        "delta": DELTA,
    }


def main(argv: list[str] | None = None) -> None:
    from stackjax.cli import parse_or_exit

    args = parse_or_exit(ScriptedArgs, argv, check=_check)
    result = run(args)
    if args.json:
        print(json.dumps(result))
    else:
        print(
            f"{result['task']} with {result['blocks']} blocks: success {result['success_rate']:.0%} over "
            f"{result['episodes']} episodes, {result['mean_blocks_placed']:.2f} blocks placed on average"
        )


def _check(args: ScriptedArgs) -> None:
    """Raise ValueError (named after the flag) for values the parser cannot catch."""
    if args.episodes < 1:
        raise ValueError(f"--episodes must be at least 1; got {args.episodes}")
    if args.num_envs < 1:
        raise ValueError(f"--num-envs must be at least 1; got {args.num_envs}")
    try:
        EnvConfig(task=args.task, num_blocks=args.blocks, impl=args.impl)
    except ValueError as error:
        raise ValueError(str(error).replace("num_blocks", "--blocks")) from None
    require_impl(args.impl)


if __name__ == "__main__":
    main(sys.argv[1:])
