"""Does a pick-and-place checkpoint lift? Free starts of pick-and-place at the original's
air heights: success by how far the goal is lifted (below 5 cm a pushed cube counts), and
the share of episodes whose cube ever rises 5 cm off the table; then held starts: the
share still held up at steps 5 and 20 (the LOG entry of 2026-12-14, sixth session).
Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/sweep_lift_h200_2026-12-14/lift_probe.py RUN_DIR...
"""

import sys

import jax
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, make_evaluator, trained_physics

E = 256  # episodes per probe
BUCKETS = ((0.0, 0.05), (0.05, 0.15), (0.15, 0.45))  # goal lift above the table (m)

for run in sys.argv[1:]:
    sac, agent, trained = load_policy(run, 1)
    physics = trained_physics(trained)
    line = [run.rstrip("/").split("/")[-1]]
    for held in (0.0, 1.0):
        config = EnvConfig(
            "pick_and_place", 1, sac.num_slots, physics=physics, starts=StartConfig(grasp_start_prob=held)
        )
        env = StackEnv(config, num_worlds=E)
        result = jax.device_get(jax.jit(make_evaluator(env, sac, E, True, True))(agent, jax.random.key(21)))
        lift = result["goals"][:, 0, 2] - BLOCK_HALF  # [E]
        up = result["block_pos"][:, :, 0, 2] > BLOCK_HALF + 0.05  # [T, E]: cube 5 cm off the table
        success = np.asarray(result["success"])
        if held == 0.0:
            for low, high in BUCKETS:
                rows = (lift >= low) & (lift < high) if low > 0 else lift < high
                line.append(f"lift {low:.2f}-{high:.2f}: {success[rows].mean():.0%} of {rows.sum()}")
            line.append(f"cube ever 5 cm up: {up.any(0).mean():.0%}")
        else:
            air = lift >= 0.05
            shares = f"step 5 {up[5, air].mean():.0%}, step 20 {up[20, air].mean():.0%}"
            line.append(f"held starts, goals 5 cm+ up: cube up at {shares}")
    print("; ".join(line), flush=True)
