"""How precisely a policy's open gripper comes down over a cube in stage 2's free play:
at the first step its grip site is within 4.7 cm above a cube's centre and 5 cm of it in
the plane (the pads' lower edges about at the cube's top), the offset from the cube's
centre along x and along the finger axis (y); and where each failed episode ends (grip
site, fingers, cubes, goals), as read in the LOG's seventeenth-session entry.

  python experiments/results/stall_cpu_2026-12-18/approaches.py CHECKPOINT --out FILE
"""

import dataclasses
import json
import pathlib

import numpy as np
import tyro

from stackjax.evaluate import load_policy, policy_env, run_episodes
from stackjax.provenance import stamp


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: tyro.conf.Positional[pathlib.Path]
    episodes: int = 64
    seed: int = 1
    out: pathlib.Path | None = None


def main(args: Args) -> None:
    sac, agent, trained = load_policy(args.checkpoint, 2)
    env = policy_env(sac, trained, "pick_and_place", 2, args.episodes)
    finger_open = env.config.physics.finger_open
    run = run_episodes(env, sac, agent, args.episodes, args.seed, record=True)
    robot = np.asarray(run["obs"].robot)  # [T, E, 10]
    cubes = np.asarray(run["obs"].block_pos)  # [T, E, K, 3], before each step
    offsets = []
    for episode in range(args.episodes):
        for cube in range(2):
            rel = cubes[:, episode, cube] - robot[:, episode, :3]  # [T, 3]
            over = (np.abs(rel[:, 0]) < 0.05) & (np.abs(rel[:, 1]) < 0.06) & (-rel[:, 2] < 0.047) & (-rel[:, 2] > 0)
            over &= robot[:, episode, 3] > finger_open - 0.005  # fingers open
            if over.any():
                offsets.append(rel[over.argmax(), :2])
    offsets = np.abs(np.array(offsets))  # [A, 2]
    percentiles = lambda x: dict(
        zip(("p50", "p75", "p90", "max"), np.percentile(x, [50, 75, 90, 100]).tolist(), strict=True)
    )
    failed = np.flatnonzero(~np.asarray(run["success"]))
    ends = [
        {
            "episode": int(e),
            "grip": robot[-1, e, :3].round(3).tolist(),
            "fingers": robot[-1, e, 3:5].round(4).tolist(),
            "cubes": np.asarray(run["block_pos"])[-1, e, :2].round(3).tolist(),
            "goals": np.asarray(run["goals"])[e, :2].round(3).tolist(),
        }
        for e in failed
    ]
    result = {
        "policy": str(args.checkpoint),
        "episodes": args.episodes,
        "approaches": len(offsets),
        "offset_x": percentiles(offsets[:, 0]),
        "offset_finger_axis": percentiles(offsets[:, 1]),
        "finger_axis_over_1cm_share": float(np.mean(offsets[:, 1] > 0.01)),
        "finger_axis_over_2_5cm_share": float(np.mean(offsets[:, 1] > 0.025)),
        "failed_episode_ends": ends,
    }
    print(json.dumps({k: v for k, v in result.items() if k != "failed_episode_ends"}))
    if args.out is not None:
        args.out.write_text(json.dumps({**result, **stamp()}, indent=1) + "\n")


if __name__ == "__main__":
    main(tyro.cli(Args))
