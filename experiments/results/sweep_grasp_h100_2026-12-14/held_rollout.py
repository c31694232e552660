"""A checkpoint's own actions from held starts (the cube in the closed fingers): the
cube's height over the episode, deterministic and sampled (the LOG entry of 2026-12-14).
Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/sweep_grasp_h100_2026-12-14/held_rollout.py RUN_DIR
"""

import sys

import jax
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, make_evaluator, trained_physics

sac, agent, trained = load_policy(sys.argv[1], 1)
physics = trained_physics(trained)
E = 64  # episodes
env = StackEnv(
    EnvConfig("pick_and_place", 1, sac.num_slots, physics=physics, starts=StartConfig(grasp_start_prob=1.0)),
    num_worlds=E,
)
for deterministic in (True, False):
    result = jax.device_get(jax.jit(make_evaluator(env, sac, E, deterministic, True))(agent, jax.random.key(5)))
    z, qpos = result["block_pos"][:, :, 0, 2], result["qpos"]  # [T, E], [T, E, nq]
    print("deterministic" if deterministic else "sampled", "success", result["success"].mean())
    for t in (0, 1, 2, 3, 5, 10, 20, 49):
        print(
            f" t{t:2d} cube z mean {z[t].mean():.3f} max {z[t].max():.3f}, above 5 cm {np.mean(z[t] > 0.075):.2f};"
            f" grip z {qpos[t, :, 2].mean():.3f}, finger {qpos[t, :, 3].mean():.4f}"
        )
