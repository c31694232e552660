"""Where does a policy fail with two cubes? Three plays of pick-and-place with 2 cubes
per checkpoint, the ReNN's attention in mind (Li et al., ICRA 2020,
https://arxiv.org/abs/1912.11032; `experiments/results/LOG.md`, 2026-12-16):

- free starts: success (split by table and lifted goals) and the share of episodes
  ending with cube 0 / cube 1 at its goal; and of the failures with both goals on the
  table, which cube was left, where it ended and whether a placed cube was knocked off;
  the failure modes (`stackjax.failures`) split by table and lifted goals; and of the
  cubes that leave the table, how fast and how far from the gripper they cross its edge;
- free starts with cube 1 masked out of the observation, still on the table: cube 0
  placed, split by its goal, and for goals more than DELTA up whether it rose and by
  how much it missed. A policy that places cube 0 only with cube 1 hidden has an
  attention that cannot yet tell the cubes apart;
- of the free failures, the share whose gripper is frozen at the end, and where: resting
  on a cube's top face with its fingers open, holding a cube, or at its servo range's
  bound;
- placed starts (the cube whose goal is not the highest starts at it): success, split by
  table and lifted goals. These are the second placement of a free episode on its own.

Free starts with a goal more than DELTA up are also split by what came first: the cube
with the table goal placed, or the other risen more than DELTA. Only the first order
can succeed without putting the risen cube down again.

  python experiments/two_cube_probe.py checkpoints/pick_and_place1 RUN_DIR... \
      --out experiments/results/RUN/probes.json

Prints one JSON row per checkpoint, and rewrites --out (the rows with card, versions,
date and command) after each.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import sys

import jax
import numpy as np
import tyro

from stackjax.agent.sac import SAC, SACState
from stackjax.cli import exit_with_error, parse_or_exit, require_positive
from stackjax.config import Impl, StartConfig
from stackjax.env.reward import DELTA, blocks_placed
from stackjax.env.scene import BLOCK_HALF, off_table
from stackjax.env.stack import Observation, StackEnv
from stackjax.evaluate import load_policy, policy_env, run_episodes, summarize
from stackjax.failures import failure_modes
from stackjax.provenance import stamp

LAUNCH_SPEED = 0.3  # m/s in the plane: a cube faster than this over a step is on its way
FROZEN_STEPS = 30  # control steps (1.2 s) at an episode's end over which a gripper may be frozen
FROZEN_SPAN = 0.01  # m: a frozen gripper stays this close to its mean position over them
GRIP_SLACK = 0.005  # m: fingers this close to a cube's half-width are closed on it


@dataclasses.dataclass(frozen=True)
class Args:
    """Probe policies on pick-and-place with 2 cubes: free, one cube hidden, placed starts."""

    checkpoints: tyro.conf.Positional[tuple[pathlib.Path, ...]]
    """Run dirs or checkpoints of the policies."""
    episodes: int = 64
    """Episodes per play, run in parallel."""
    seed: int = 5
    """Random seed of the episodes (the same for every play and checkpoint)."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp."""
    out: pathlib.Path | None = None
    """JSON file for the rows, with card, versions, date and command."""


def hide_block(obs: Observation, slot: int) -> Observation:
    """`obs` with block `slot` masked out; the physics keeps it. A ReNN then leaves it
    out of attention and pooling, as if absent; an MLP still reads its features."""
    return obs.replace(mask=obs.mask.at[..., slot].set(False))


@dataclasses.dataclass(frozen=True)
class HidingPolicy:
    """A deterministic policy that plays `sac` blind to block `slot`."""

    sac: SAC
    slot: int

    def act(
        self, agent: SACState, obs: Observation, key: jax.Array, deterministic: bool = True, evaluation: bool = True
    ) -> jax.Array:
        return self.sac.act(agent, hide_block(obs, self.slot), key, deterministic, evaluation)


def placed_at_end(result: dict) -> np.ndarray:
    """Whether each episode of a recorded evaluation ends with each cube at its goal [E, K]."""
    return np.asarray(blocks_placed(result["block_pos"][-1], result["goals"], result["masks"]))


def cube0_placed_summary(result: dict) -> dict:
    """The share of episodes ending with cube 0 placed, overall and split by its goal
    (on the table, lifted, more than DELTA up), as `summarize` splits success; and of
    the episodes with a goal more than DELTA up, the share in which cube 0 rose more
    than DELTA above the table at some step (rose but not placed: dropped or missed)
    and the median of its last position's miss in the plane and in height (m, below
    the goal negative)."""
    summary = summarize({**result, "success": placed_at_end(result)[:, 0]})
    placed = {key.replace("success", "cube0_placed"): v for key, v in summary.items() if key.startswith("success")}
    high = np.asarray(result["high_goal"])  # [E]
    if high.any():
        cube0 = np.asarray(result["block_pos"])[:, high, 0]  # [T, H, 3]
        miss = cube0[-1] - np.asarray(result["goals"])[high, 0]  # [H, 3]
        placed["cube0_rose_high_goals"] = float(np.mean(cube0[..., 2].max(0) > BLOCK_HALF + DELTA))
        placed["cube0_miss_xy_high_goals"] = float(np.median(np.linalg.norm(miss[:, :2], axis=-1)))
        placed["cube0_miss_z_high_goals"] = float(np.median(miss[:, 2]))
    return placed


def first_step(event: np.ndarray) -> np.ndarray:
    """The first step at which `event` [T, E] holds in each episode, T where it never does [E]."""
    return np.where(event.any(0), event.argmax(0), len(event))


def high_goal_order(result: dict) -> dict:
    """Of the episodes with a goal more than DELTA up, the shares in which the cube with
    the table goal was placed before the other rose more than DELTA above the table, in
    which it rose first, and in which neither happened (summing to 1); with each order's
    success rate."""
    high = np.asarray(result["high_goal"])  # [E]
    if not high.any():
        return {}
    goals = np.asarray(result["goals"])[high]  # [H, K, 3]
    cubes = np.asarray(result["block_pos"])[:, high]  # [T, H, K, 3]
    masks = np.asarray(result["masks"])[high]  # [H, K]
    success = np.asarray(result["success"])[high]  # [H]
    episode = np.arange(len(goals))
    air = goals[..., 2].argmax(-1)  # [H] the cube lifted into the air
    table = 1 - air  # pick-and-place with 2 cubes: the other goal rests on the table
    placed = np.asarray(blocks_placed(cubes, goals, masks))[:, episode, table]  # [T, H]
    rose = cubes[:, episode, air, 2] > BLOCK_HALF + DELTA  # [T, H]
    placed_at, rose_at = first_step(placed), first_step(rose)
    orders = {
        "table_placed_first": placed_at < rose_at,
        "air_rose_first": (rose_at <= placed_at) & (rose_at < len(rose)),  # a tie counts here
        "neither": (placed_at == len(placed)) & (rose_at == len(rose)),
    }
    summary = {}
    for name, episodes in orders.items():
        summary[f"{name}_share"] = float(episodes.mean())
        if episodes.any():
            summary[f"{name}_success"] = float(success[episodes].mean())
    return summary


def table_goal_failures(result: dict) -> dict:
    """Of the failed episodes whose two goals both rest on the table: the share ending
    with one cube at its goal (else none), the share in which a cube at its goal at some
    step ended away from it (knocked or carried off), and the median step at which the
    first cube reached its goal where one did. Of the cubes left away from their goals:
    the share never moved more than DELTA from their start, the share ending more than
    DELTA above the table (held, or on the other cube), and the median miss in the plane
    (m). Of the failures with one cube placed, the share in which the cube left started
    the farther from the gripper, and the share in which it started the farther from its
    goal. Empty where no such episode failed."""
    failed = ~np.asarray(result["lifted_goal"]) & ~np.asarray(result["success"])  # [E]
    if not failed.any():
        return {}
    goals = np.asarray(result["goals"])[failed, :2]  # [F, 2, 3]
    cubes = np.asarray(result["block_pos"])[:, failed, :2]  # [T, F, 2, 3]
    start = np.asarray(result["obs"].block_pos[0])[failed, :2]  # [F, 2, 3], before the first step
    gripper = np.asarray(result["obs"].gripper_pos[0])[failed]  # [F, 3]
    placed = np.asarray(
        blocks_placed(cubes, goals, np.asarray(result["masks"])[failed, :2])
    )  # [T, F, 2], the env's rule
    at_end = placed[-1]  # [F, 2]
    one_placed = at_end.sum(-1) == 1  # [F]
    left = ~at_end  # [F, 2]
    moved = np.linalg.norm(cubes - start, axis=-1).max(0) > DELTA  # [F, 2]
    summary = {
        "failures": int(failed.sum()),
        "one_placed_share": float(one_placed.mean()),
        "knocked_off_share": float((placed.any(0) & ~at_end).any(-1).mean()),
        "left_never_moved_share": float(np.mean(~moved[left])),
        "left_high_share": float(np.mean(cubes[-1][left][:, 2] > BLOCK_HALF + DELTA)),
        "left_miss_xy": float(np.median(np.linalg.norm((cubes[-1] - goals)[left][:, :2], axis=-1))),
    }
    if placed.any((0, 2)).any():
        summary["first_placed_step"] = float(np.median(first_step(placed.any(-1))[placed.any((0, 2))]))
    if one_placed.any():
        farther_from_gripper = np.linalg.norm(start - gripper[:, None], axis=-1).argmax(-1)  # [F]
        farther_from_goal = np.linalg.norm(start - goals, axis=-1).argmax(-1)  # [F]
        left_cube = at_end.argmin(-1)  # [F], meaningful where one is placed
        summary["left_farther_from_gripper_share"] = float(np.mean((left_cube == farther_from_gripper)[one_placed]))
        summary["left_farther_from_goal_share"] = float(np.mean((left_cube == farther_from_goal)[one_placed]))
    return summary


def failure_modes_by_goal(result: dict) -> dict:
    """The failure-mode counts (`stackjax.failures`, with "success") of a recorded
    evaluation's episodes whose goals all rest on the table, and of those with a goal
    above it. A cube off the table lies past the gripper's reach (the servos stop at
    the drawn table's edge): that episode cannot succeed any more."""
    lifted = np.asarray(result["lifted_goal"])  # [E]
    split = {}
    for name, episodes in (("table_goals", ~lifted), ("lifted_goals", lifted)):
        if episodes.any():
            subset = {key: np.asarray(result[key])[:, episodes] for key in ("block_pos", "placed")}
            subset |= {key: np.asarray(result[key])[episodes] for key in ("masks", "success")}
            split[name] = failure_modes(subset)
    return split


def off_table_crossings(result: dict, dt: float) -> dict:
    """Of the episodes of a recorded evaluation in which a cube leaves the table
    (`stackjax.env.scene.off_table`, out of the gripper's reach): their share and success
    rate, and over the step at whose end the first such cube is past the edge, the
    medians of its speed in the plane (m/s) and of its distance from the gripper at the
    step's start (m), and the share of those cubes still more than 1 cm up. A cube
    carried out starts that step in the gripper; one batted away is fast and far from
    it. Its launch is the first of the steps up to the crossing over all of which it
    moves faster than LAUNCH_SPEED: the medians of their number, of the gripper's height
    and planar speed at the launch's start, of the cube's fastest step, and the share
    of cubes whose way from the launch to the crossing points within 45 degrees of their
    goal. Empty where no cube leaves the table; `dt` is the control step (s)."""
    before = np.asarray(result["obs"].block_pos)  # [T, E, K, 3], before each step
    after = np.asarray(result["block_pos"])  # [T, E, K, 3], after each step
    gripper = np.asarray(result["obs"].gripper_pos)  # [T, E, 3], before each step
    masks = np.asarray(result["masks"])  # [E, K]
    crossings = []  # (episode, step, cube)
    for episode, mask in enumerate(masks):
        off = off_table(after[:, episode, :, None], mask[:, None])  # [T, K]: each cube its own set of one
        if off.any():
            step = int(off.any(-1).argmax())
            crossings.append((episode, step, int(off[step].argmax())))
    if not crossings:
        return {}
    episode, step, cube = (np.array(column) for column in zip(*crossings, strict=True))
    start, end = before[step, episode, cube], after[step, episode, cube]  # [C, 3]
    moved = after[:, episode, cube, :2] - before[:, episode, cube, :2]  # [T, C, 2]
    fast = np.linalg.norm(moved, axis=-1) / dt > LAUNCH_SPEED  # [T, C]
    launch = step.copy()  # [C] walk back over the fast steps before each crossing
    for c in range(len(step)):
        while launch[c] > 0 and fast[launch[c] - 1, c]:
            launch[c] -= 1
    steps = np.arange(len(fast))[:, None]
    on_the_way = (steps >= launch) & (steps <= step)  # [T, C]
    peak = np.max(np.where(on_the_way, np.linalg.norm(moved, axis=-1), 0.0), axis=0) / dt  # [C]
    way = end[:, :2] - before[launch, episode, cube, :2]  # [C, 2]
    to_goal = np.asarray(result["goals"])[episode, cube, :2] - before[launch, episode, cube, :2]  # [C, 2]
    cosine = np.sum(way * to_goal, -1) / (np.linalg.norm(way, axis=-1) * np.linalg.norm(to_goal, axis=-1) + 1e-9)
    launch_robot = np.asarray(result["obs"].robot)[launch, episode]  # [C, 10]
    return {
        "off_table_share": len(crossings) / len(masks),
        "off_table_success": float(np.mean(np.asarray(result["success"])[episode])),
        "crossing_speed": float(np.median(np.linalg.norm(end[:, :2] - start[:, :2], axis=-1) / dt)),
        "crossing_gripper_distance": float(np.median(np.linalg.norm(start - gripper[step, episode], axis=-1))),
        "crossing_in_air_share": float(np.mean(end[:, 2] > BLOCK_HALF + 0.01)),
        "launch_steps": float(np.median(step - launch + 1)),
        "launch_gripper_height": float(np.median(launch_robot[:, 2])),
        "launch_gripper_speed": float(np.median(np.linalg.norm(launch_robot[:, 5:7], axis=-1) / dt)),
        "launch_peak_speed": float(np.median(peak)),
        "launch_toward_goal_share": float(np.mean(cosine > np.cos(np.pi / 4))),
    }


def is_frozen(grip: np.ndarray) -> np.ndarray:
    """Whether the grip site [S, ...] of each episode's last FROZEN_STEPS steps stays within
    FROZEN_SPAN of its mean position [...]."""
    tail = grip[-FROZEN_STEPS:]
    return np.linalg.norm(tail - tail.mean(0), axis=-1).max(0) < FROZEN_SPAN


def near_bounds(grip: np.ndarray, ctrl_range: np.ndarray) -> np.ndarray:
    """Whether the grip site [..., 3] lies within FROZEN_SPAN of each servo's low and high
    bound (`ctrl_range` [5, 2], the grip site's x, y and z first) [..., 3, 2]."""
    return np.abs(grip[..., None] - ctrl_range[:3]) < FROZEN_SPAN


def holds_cube(fingers: np.ndarray, distance: np.ndarray) -> np.ndarray:
    """Whether fingers at openings `fingers` (m, the less open one) are closed on a cube
    whose centre lies `distance` (m) from the grip site: within GRIP_SLACK of its
    half-width, the cube within 2 BLOCK_HALF."""
    return (np.abs(fingers - BLOCK_HALF) < GRIP_SLACK) & (distance < 2 * BLOCK_HALF)


def frozen_failures(result: dict, actions: np.ndarray, ctrl_range: np.ndarray) -> dict:
    """Of the failed episodes of a recorded evaluation, the share whose gripper is frozen:
    it stays within FROZEN_SPAN of its mean position over the last FROZEN_STEPS steps.
    Of those, the share resting on a cube (fingers open wider than a cube, the nearest
    active cube within the fingers' opening of the grip site in the plane and more than
    BLOCK_HALF below it: a pad on the cube's top face) with the median of the vertical
    action they command meanwhile (-1 pushes down: the policy would descend and the
    pad stops it), the share holding a cube (fingers within GRIP_SLACK of a cube's
    half-width, a cube within 2 BLOCK_HALF of the grip site), the share at a bound of
    the gripper's servo range (within FROZEN_SPAN of it on some axis: driven into the
    workspace's wall or ceiling), and the median height of the frozen grip sites (m).
    `actions` [T, E, 4] are the policy's at each step, `ctrl_range` [5, 2] the servos'
    ranges (m: the grip site's x, y and z, then the fingers'). Empty where no episode
    failed."""
    failed = ~np.asarray(result["success"])  # [E]
    if not failed.any():
        return {}
    robot = np.asarray(result["obs"].robot)[-FROZEN_STEPS:, failed]  # [S, F, 10]
    grip = robot[..., :3]  # [S, F, 3]
    frozen = is_frozen(grip)  # [F]
    summary = {"failures": int(failed.sum()), "frozen_share": float(frozen.mean())}
    if not frozen.any():
        return summary
    cubes = np.asarray(result["block_pos"])[-1, failed]  # [F, K, 3]
    inactive = np.where(np.asarray(result["masks"])[failed], 0.0, np.inf)  # [F, K]
    offset = cubes - grip[-1][:, None]  # [F, K, 3] from the grip site at the end
    nearest = np.argmin(np.linalg.norm(offset, axis=-1) + inactive, axis=-1)  # [F]
    offset = offset[np.arange(len(offset)), nearest]  # [F, 3]
    fingers = robot[-1, :, 3:5].min(-1)  # [F] the less open finger
    finger_open = ctrl_range[3, 1]
    on_cube = (fingers > BLOCK_HALF + GRIP_SLACK) & (np.linalg.norm(offset[:, :2], axis=-1) < finger_open)
    on_cube &= -offset[:, 2] > BLOCK_HALF
    holding = holds_cube(fingers, np.linalg.norm(offset, axis=-1))
    at_bound = near_bounds(grip[-1], ctrl_range).any(axis=(-2, -1))  # [F]
    summary |= {
        "frozen_on_cube_share": float(on_cube[frozen].mean()),
        "frozen_holding_share": float(holding[frozen].mean()),
        "frozen_at_bound_share": float(at_bound[frozen].mean()),
        "frozen_gripper_height": float(np.median(grip[-1, frozen, 2])),
    }
    if (on_cube & frozen).any():
        action_z = np.asarray(actions)[-FROZEN_STEPS:, failed, 2]  # [S, F]
        summary["frozen_on_cube_action_z"] = float(np.median(action_z[:, on_cube & frozen]))
    return summary


def policy_actions(sac: SAC, agent: SACState, result: dict) -> np.ndarray:
    """The evaluated deterministic policy's actions [T, E, 4] at every recorded observation."""
    act = lambda obs: sac.act(agent, obs, None, deterministic=True, evaluation=True)
    return np.asarray(jax.jit(jax.vmap(act))(result["obs"]))


def probe(checkpoint: pathlib.Path, args: Args) -> dict:
    sac, agent, trained = load_policy(checkpoint, 2)
    env = policy_env(sac, trained, "pick_and_place", 2, args.episodes, args.impl)
    placed_env = StackEnv(dataclasses.replace(env.config, starts=StartConfig(placed_start_prob=1.0)), args.episodes)

    def play(env, policy) -> dict:
        return run_episodes(env, policy, agent, args.episodes, args.seed, record=True)

    free, hidden, from_placed = play(env, sac), play(env, HidingPolicy(sac, 1)), play(placed_env, sac)
    cube0, cube1 = placed_at_end(free)[:, :2].mean(0)
    return {
        "policy": str(checkpoint),
        "episodes": args.episodes,
        "free": {**summarize(free), "cube0_placed": float(cube0), "cube1_placed": float(cube1)},
        "free_high_goal_order": high_goal_order(free),
        "free_table_goal_failures": table_goal_failures(free),
        "free_failure_modes": failure_modes_by_goal(free),
        "free_off_table": off_table_crossings(free, env.dt),
        "free_frozen": frozen_failures(free, policy_actions(sac, agent, free), env.mj_model.actuator_ctrlrange),
        "cube1_hidden": cube0_placed_summary(hidden),
        # cubes at their goals after the first step: 1 if the placed start took
        "placed_starts": {**summarize(from_placed), "placed_after_first_step": float(from_placed["placed"][0].mean())},
    }


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    rows = []
    for checkpoint in args.checkpoints:
        try:
            rows.append(probe(checkpoint, args))
        except ValueError as error:
            exit_with_error(str(error), {"checkpoints"})
        print(json.dumps(rows[-1]), flush=True)
        if args.out is not None:
            args.out.parent.mkdir(parents=True, exist_ok=True)
            args.out.write_text(json.dumps({"rows": rows, **stamp()}, indent=1) + "\n")


def check(args: Args) -> None:
    if not args.checkpoints:
        raise ValueError("checkpoints: give at least one run dir or checkpoint")
    require_positive(args, "episodes")
    if args.out is not None and args.out.is_dir():
        raise ValueError(f"out: {args.out} is a directory; give a file name")


if __name__ == "__main__":
    main(sys.argv[1:])
