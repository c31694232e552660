"""Held starts 0-30 cm up, 20 steps of a fixed gripper action, at finger openings of 3.5
and 5 cm: the share of cubes starting 5 cm+ up that stay within 3 cm of their start, and
the mean drop (output: neutral_hold.txt). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/stage1_arms_gpu_2026-12-22/neutral_hold.py
"""

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.config import EnvConfig, PhysicsConfig, StartConfig
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import StackEnv

E = 32
for finger_open in (0.035, 0.05):
    physics = PhysicsConfig(finger_open=finger_open)
    starts = StartConfig(grasp_start_prob=1.0, grasp_start_height=0.3)
    env = StackEnv(EnvConfig("pick_and_place", 1, 1, physics=physics, starts=starts), num_worlds=E)
    reset, step = jax.jit(jax.vmap(env.reset)), jax.jit(jax.vmap(env.step))
    out = []
    for grip in (0.0, -0.2, -0.4, -0.6, -1.0):
        state = reset(jax.random.split(jax.random.key(0), E))
        z0 = np.asarray(state.obs.block_pos[:, 0, 2])
        action = jnp.zeros((E, 4)).at[:, 3].set(grip)
        for _ in range(20):
            state = step(state, action)
        z = np.asarray(state.obs.block_pos[:, 0, 2])
        up = z0 > BLOCK_HALF + 0.05
        out.append(f"a={grip}: kept {np.mean(z[up] > z0[up] - 0.03):.0%} (drop {np.mean(z0[up] - z[up]) * 100:.1f} cm)")
    print(finger_open, "; ".join(out), flush=True)
