"""Does a pick-and-place checkpoint lift, hold, or neither? The sixth session's probe
(`sweep_lift_h200_2026-12-14/lift_probe.py`) plus held starts lifted as in training:
free starts at the original's air heights (success by the goal's lift; below 5 cm a
pushed cube counts), the share whose cube ever rises 5 cm; held starts on the table with
a goal 5 cm+ up (cube up at steps 5 and 20); held starts lifted by U(0, 0.45) m (cube
still 5 cm+ up at step 20, and success); pre-grasp starts, the open fingers around the
cube, with a goal 5 cm+ up (cube up at step 10 and ever, and success; added in the
thirty-sixth session). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/stage1_arms_gpu_2026-12-22/lift_probe.py RUN_DIR...

With FINGER_NEUTRAL=0.0175 in the environment, the policies play with that finger
neutral target instead of their own (nothing retrained).
"""

import dataclasses
import os
import sys

import jax
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, make_evaluator, trained_physics

E = 256  # episodes per probe
BUCKETS = ((0.0, 0.05), (0.05, 0.15), (0.15, 0.45))  # goal lift above the table (m)
STARTS = {"free": StartConfig(), "held": StartConfig(grasp_start_prob=1.0),
          "held_up": StartConfig(grasp_start_prob=1.0, grasp_start_height=0.45),
          "pregrasp": StartConfig(pregrasp_start_prob=1.0)}  # fmt: skip

for run in sys.argv[1:]:
    sac, agent, trained = load_policy(run, 1)
    physics = trained_physics(trained)
    if "FINGER_NEUTRAL" in os.environ:
        physics = dataclasses.replace(physics, finger_neutral=float(os.environ["FINGER_NEUTRAL"]))
    line = [f"{run} (finger_open {physics.finger_open}, finger_neutral {physics.finger_neutral})"]
    for name, starts in STARTS.items():
        env = StackEnv(EnvConfig("pick_and_place", 1, sac.num_slots, physics=physics, starts=starts), num_worlds=E)
        result = jax.device_get(jax.jit(make_evaluator(env, sac, E, True, True))(agent, jax.random.key(21)))
        lift = result["goals"][:, 0, 2] - BLOCK_HALF  # [E]
        up = result["block_pos"][:, :, 0, 2] > BLOCK_HALF + 0.05  # [T, E]: cube 5 cm off the table
        success = np.asarray(result["success"])
        air = lift >= 0.05
        if name == "free":
            for low, high in BUCKETS:
                rows = (lift >= low) & (lift < high) if low > 0 else lift < high
                line.append(f"free, lift {low:.2f}-{high:.2f}: {success[rows].mean():.0%} of {rows.sum()}")
            line.append(f"free, cube ever 5 cm up: {up.any(0).mean():.0%}")
        elif name == "held":
            line.append(f"held on the table, goal 5 cm+ up: cube up at step 5 {up[5, air].mean():.0%}, "
                        f"step 20 {up[20, air].mean():.0%}")  # fmt: skip
        elif name == "pregrasp":
            line.append(f"pre-grasp (open fingers around the cube), goal 5 cm+ up: cube up at step 10 "
                        f"{up[10, air].mean():.0%}, ever {up[:, air].any(0).mean():.0%}, "
                        f"success {success[air].mean():.0%}")  # fmt: skip
        else:
            start_up = up[0]
            line.append(f"held lifted 5 cm+ ({start_up.mean():.0%} of starts): still up at step 20 "
                        f"{up[20, start_up].mean():.0%}, success {success[start_up & air].mean():.0%} of "
                        f"{(start_up & air).sum()} with the goal up")  # fmt: skip
    print("\n  ".join(line), flush=True)
