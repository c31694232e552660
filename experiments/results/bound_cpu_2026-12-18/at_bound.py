"""When and from what does a policy drive its gripper to a bound of its reach and stay
there? Free play of a task (pick-and-place with 2 cubes, as `two_cube_probe`), and for every
failed episode whose gripper ends frozen at a bound of its servo range
(`two_cube_probe.frozen_failures`): which bound, the step at which the final stay there
began, and the state at that step: cubes placed, a cube held, a cube off the table, the
cubes' heights and goals, and what the gripper did over the steps before.

  python experiments/results/bound_cpu_2026-12-18/at_bound.py CHECKPOINT [--task tower] --out FILE
"""

import collections
import dataclasses
import json
import pathlib
import sys

import numpy as np
import tyro

sys.path.insert(0, str(pathlib.Path(__file__).parents[2]))  # experiments/, for two_cube_probe
from two_cube_probe import holds_cube, is_frozen, near_bounds  # noqa: E402

from stackjax.env.scene import off_table  # noqa: E402
from stackjax.evaluate import load_policy, policy_env, run_episodes, summarize  # noqa: E402
from stackjax.failures import episode_modes  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402

AXES = "xyz"
BEFORE = 10  # control steps before the stay whose gripper motion is reported


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: tyro.conf.Positional[pathlib.Path]
    task: str = "pick_and_place"
    blocks: int = 2
    episodes: int = 256
    seed: int = 1
    out: pathlib.Path | None = None


def stay_start(at_bound: np.ndarray) -> int:
    """The first step of the final run of True in `at_bound` [T]."""
    outside = np.flatnonzero(~at_bound)
    return int(outside[-1] + 1) if len(outside) else 0


def bound_episodes(result: dict, ctrl_range: np.ndarray) -> list[dict]:
    """One row per failed episode frozen at a bound of the reach."""
    success = np.asarray(result["success"])
    robot = np.asarray(result["obs"].robot)  # [T, E, 10]
    grip, fingers = robot[..., :3], robot[..., 3:5].min(-1)  # [T, E, 3], [T, E]
    block_pos = np.asarray(result["block_pos"])  # [T, E, K, 3]
    goals, masks, placed = (np.asarray(result[k]) for k in ("goals", "masks", "placed"))
    modes = episode_modes(result)
    near = near_bounds(grip, ctrl_range)  # [T, E, 3, 2]: at the low / high bound of each axis
    frozen = is_frozen(grip)  # [E]
    rows = []
    for e in np.flatnonzero(~success):
        if not frozen[e] or not near[-1, e].any():
            continue
        axis, side = np.argwhere(near[-1, e])[0]
        start = stay_start(near[:, e, axis, side])
        k = int(masks[e].sum())
        cubes = block_pos[start, e, :k]  # [K, 3] at the stay's start
        nearest = int(np.argmin(np.linalg.norm(cubes - grip[start, e], axis=-1)))
        held = holds_cube(fingers[start, e], np.linalg.norm(cubes[nearest] - grip[start, e]))
        before = grip[max(0, start - BEFORE) : start + 1, e]  # [B, 3]
        fell = np.asarray(off_table(block_pos[-1, e, :k, None], masks[e, :k, None]))  # [K]
        fallen_xy = np.linalg.norm(block_pos[-1, e, :k, :2] - grip[-1, e, :2], axis=-1)[fell]
        rows.append(
            {
                "episode": int(e),
                "mode": modes[e],
                "bound": f"{AXES[axis]}{'-+'[side]}",
                "bound_value": float(ctrl_range[axis, side]),
                "stay_start": start,
                "placed_at_start": int(placed[start, e]),
                "placed_at_end": int(placed[-1, e]),
                "best_placed": int(placed[: start + 1, e].max()),
                "held_at_start": bool(held),
                "fingers_at_start": float(fingers[start, e]),
                "off_table_at_start": bool(off_table(block_pos[start, e], masks[e])),
                "off_table_at_end": bool(off_table(block_pos[-1, e], masks[e])),
                "cube_heights_at_start": cubes[:, 2].round(3).tolist(),
                "goal_heights": goals[e, :k, 2].round(3).tolist(),
                "nearest_cube_distance_at_start": float(np.linalg.norm(cubes[nearest] - grip[start, e])),
                "gripper_at_start": grip[start, e].round(3).tolist(),
                "gripper_at_end": grip[-1, e].round(3).tolist(),
                "gripper_motion_before": (before[-1] - before[0]).round(3).tolist(),
                "max_cube_height_before": float(block_pos[: start + 1, e, :k, 2].max()),
                "fallen_cube_xy_distance_at_end": fallen_xy.round(3).tolist(),
            }
        )
    return rows


def tally(rows: list[dict]) -> dict:
    """Counts over the rows of what they share."""
    starts = np.array([r["stay_start"] for r in rows])
    return {
        "episodes": len(rows),
        "bound": dict(collections.Counter(r["bound"] for r in rows)),
        "mode": dict(collections.Counter(r["mode"] for r in rows)),
        "placed_at_start": dict(collections.Counter(r["placed_at_start"] for r in rows)),
        "held_at_start": sum(r["held_at_start"] for r in rows),
        "off_table_at_start": sum(r["off_table_at_start"] for r in rows),
        "off_table_at_end": sum(r["off_table_at_end"] for r in rows),
        "stay_start_quartiles": np.percentile(starts, [0, 25, 50, 75, 100]).tolist() if len(rows) else [],
    }


def main(args: Args) -> None:
    sac, agent, trained = load_policy(args.checkpoint, args.blocks)
    env = policy_env(sac, trained, args.task, args.blocks, args.episodes)
    free = run_episodes(env, sac, agent, args.episodes, args.seed, record=True)
    ctrl_range = env.mj_model.actuator_ctrlrange
    rows = bound_episodes(free, ctrl_range)
    success = np.asarray(free["success"])
    ends_at_bound = near_bounds(np.asarray(free["obs"].robot)[-1, :, :3], ctrl_range).any(axis=(-2, -1))  # [E]
    report = {
        "policy": str(args.checkpoint),
        "task": f"{args.task}-{args.blocks}",
        "episodes": args.episodes,
        "seed": args.seed,
        "horizon": int(np.asarray(free["placed"]).shape[0]),
        "reach": ctrl_range[:3].tolist(),
        **summarize(free),
        # where a finished episode leaves the gripper: the +1 for a gripper away from every goal
        "successes_ending_at_bound_share": float(ends_at_bound[success].mean()) if success.any() else None,
        "at_bound": tally(rows),
        "rows": rows,
    }
    print(json.dumps({k: v for k, v in report.items() if k != "rows"}, indent=1), flush=True)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({**report, **stamp()}, indent=1) + "\n")


if __name__ == "__main__":
    main(tyro.cli(Args))
