"""Which link of the free-start grasp does a pick-and-place checkpoint miss? Free starts
with a goal 5 cm+ up (pick-and-place, one cube, the policy's own physics), the actor
played deterministically; per episode, whether the gripper ever
  - comes over the cube: grip site within 1.5 cm of the cube's centre in the plane;
  - comes down around it: that, and the grip site within 1.5 cm of the cube's centre in
    height, with both fingers open past the cube's faces (qpos > 2.75 cm);
  - closes on it: that, and both fingers then at 2.75 cm or less;
  - raises it 2 cm or 5 cm.
Also the median over episodes of the closest the grip site came to the cube in the plane,
the fingers' mean opening over the episode and, at the last step, the grip site's
distance to the goal and to the cube, and the share of episodes whose grip site
ends within 1 cm of a bound of its reach (the actuators' control range). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/explore_arms_gpu_2026-12-22/free_grasp_trace.py RUN_DIR...
"""

import sys

import jax
import numpy as np

from stackjax.env.scene import BLOCK_HALF
from stackjax.evaluate import load_policy, make_evaluator, policy_env

E = 256  # episodes; about half have a goal 5 cm+ up
NEAR = 0.015  # m: grip site to cube centre, in the plane and in height
OPEN = BLOCK_HALF + 0.0025  # m: a finger's qpos past the cube's face

for run in sys.argv[1:]:
    sac, agent, trained = load_policy(run, 1)
    env = policy_env(sac, trained, "pick_and_place", 1, E)
    result = jax.device_get(jax.jit(make_evaluator(env, sac, E, True, True))(agent, jax.random.key(21)))
    air = result["goals"][:, 0, 2] - BLOCK_HALF >= 0.05  # [E]
    robot, cube = result["obs"].robot[:, air], result["obs"].blocks[:, air, 0, :3]  # [T, A, 10], [T, A, 3]
    grip, fingers = robot[..., :3], robot[..., 3:5]  # [T, A, 3], [T, A, 2]
    apart = np.linalg.norm(grip[..., :2] - cube[..., :2], axis=-1)  # [T, A]: in the plane
    over = apart < NEAR
    around = over & (np.abs(grip[..., 2] - cube[..., 2]) < NEAR)  # [T, A]
    opened = (fingers > OPEN).all(-1)  # [T, A]
    closed = (fingers <= OPEN).all(-1)  # [T, A]
    down_open = around & opened
    # closes on it: open around the cube at some step, closed around it at a later one
    first_open = np.where(down_open.any(0), down_open.argmax(0), len(down_open))  # [A]
    later = np.arange(len(down_open))[:, None] > first_open[None]  # [T, A]
    closes = (around & closed & later).any(0)
    rise = result["block_pos"][:, air, 0, 2] - BLOCK_HALF  # [T, A]
    goal = result["goals"][air, 0]  # [A, 3]
    lines = [f"{run}: {air.sum()} free starts with the goal 5 cm+ up"]
    lines.append(
        f"gripper over the cube: {over.any(0).mean():.0%}; closest, median {np.median(apart.min(0)) * 100:.1f} cm"
    )
    lines.append(f"down around it, fingers open: {down_open.any(0).mean():.0%}")
    lines.append(f"then closed on it: {closes.mean():.0%}")
    lines.append(f"cube raised 2 cm: {(rise > 0.02).any(0).mean():.0%}, 5 cm: {(rise > 0.05).any(0).mean():.0%}")
    lines.append(f"success: {result['success'][air].mean():.0%}")
    lines.append(f"finger qpos mean {fingers.mean() * 100:.2f} cm (open {env.config.physics.finger_open * 100:g} cm)")
    lines.append(
        f"last step: grip site to goal {np.linalg.norm(grip[-1] - goal, axis=-1).mean() * 100:.1f} cm, "
        f"to cube {np.linalg.norm(grip[-1] - cube[-1], axis=-1).mean() * 100:.1f} cm, "
        f"grip site height {grip[-1, :, 2].mean() - BLOCK_HALF:+.3f} m over a cube's centre on the table, "
        f"goal {goal[:, 2].mean() - BLOCK_HALF:+.3f} m"
    )
    low, high = env.mj_model.actuator_ctrlrange[:3].T  # [3] each: the gripper servos' reach
    at_bound = ((grip[-1] - low < 0.01) | (high - grip[-1] < 0.01)).any(-1)  # [A]
    lines.append(f"gripper at a bound of its reach at the last step: {at_bound.mean():.0%}")
    print("\n  ".join(lines), flush=True)
