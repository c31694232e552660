"""Cube 1 hidden, goals more than DELTA up: what happens to a lifted cube 0? Whether it
rose, was put back, or stayed up off its goal, and the finger command while it was up.

JAX_PLATFORMS=cpu python experiments/results/lift_anatomy_cpu_2026-12-17/hidden_lift.py CHECKPOINT...
(64 episodes, seed 5, as two_cube_probe)
"""

import json
import pathlib
import sys

import jax
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parents[2]))  # experiments/
import two_cube_probe  # noqa: E402

from stackjax.env.reward import DELTA  # noqa: E402
from stackjax.env.scene import BLOCK_HALF  # noqa: E402
from stackjax.evaluate import load_policy, policy_env, run_episodes  # noqa: E402

for checkpoint in sys.argv[1:]:
    sac, agent, trained = load_policy(checkpoint, 2)
    env = policy_env(sac, trained, "pick_and_place", 2, 64, "jax")
    policy = two_cube_probe.HidingPolicy(sac, 1)
    result = run_episodes(env, policy, agent, 64, 5, record=True)
    obs = jax.tree.map(np.asarray, result["obs"])  # [T, E, ...]
    action = np.asarray(jax.jit(policy.act)(agent, result["obs"], None))  # [T, E, 4]
    z = np.asarray(result["block_pos"])[:, :, 0, 2]  # [T, E] cube 0 after each step
    goal = np.asarray(result["goals"])[:, 0]  # [E, 3]
    high = np.asarray(result["high_goal"])
    placed = np.asarray(result["placed"])  # [T, E]
    up = z > BLOCK_HALF + DELTA  # [T, E]
    rose = up.any(0)
    end_up = up[-1]
    end = np.asarray(result["block_pos"])[-1, :, 0]  # [E, 3] cube 0's last position
    dist_end = np.linalg.norm(end - goal, axis=-1)
    finger_up = action[..., 3][up & high[None]]  # finger command while cube 0 is up, high-goal episodes
    up_steps = up[:, high].sum(0)
    row = {
        "policy": checkpoint,
        "high_goal_episodes": int(high.sum()),
        "rose": float(rose[high].mean()),
        "placed_at_end": float((dist_end <= DELTA)[high].mean()),
        "rose_and_back_on_table_at_end": float((rose & ~end_up)[high].mean()),
        "up_at_end_but_off_goal": float((end_up & (dist_end > DELTA))[high].mean()),
        "steps_up_mean": float(up_steps.mean()),
        "finger_cmd_while_up_mean": float(finger_up.mean()) if finger_up.size else None,
        "finger_cmd_while_up_share_below_-0.5": float((finger_up < -0.5).mean()) if finger_up.size else None,
        "dist_end_high_median_m": float(np.median(dist_end[high])),
        "dz_end_high_median_m": float(np.median((end[:, 2] - goal[:, 2])[high])),
        "dxy_end_high_median_m": float(np.median(np.linalg.norm(end[high, :2] - goal[high, :2], axis=-1))),
        "goal_z_high": np.round(goal[high, 2], 3).tolist(),
        "z_end_high": np.round(end[high, 2], 3).tolist(),
    }
    print(json.dumps(row), flush=True)
