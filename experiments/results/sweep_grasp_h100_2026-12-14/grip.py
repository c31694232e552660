"""How hard the fingers must close for a held cube to stay in the hand: held starts, then
8 steps of a fixed action (up at full or half speed, one finger command), for each finger
servo gain; prints the share of 32 cubes still within 2 cm of the grip site (the LOG
entry of 2026-12-14). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/sweep_grasp_h100_2026-12-14/grip.py 300,500,700,1000
"""

import sys

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.config import EnvConfig, PhysicsConfig, StartConfig
from stackjax.env.stack import StackEnv

E = 32  # cubes
for kp in [float(x) for x in sys.argv[1].split(",")]:
    config = EnvConfig(
        "pick_and_place", 1, 6, physics=PhysicsConfig(finger_kp=kp), starts=StartConfig(grasp_start_prob=1.0)
    )
    env = StackEnv(config, num_worlds=E)
    reset, step = jax.jit(jax.vmap(env.reset)), jax.jit(jax.vmap(env.step))
    keys = jax.random.split(jax.random.key(0), E)
    out = []
    for dz in (1.0, 0.5):
        for grip in (-1.0, -0.6, -0.3, 0.0):
            state = reset(keys)
            action = jnp.tile(jnp.array([0.0, 0.0, dz, grip]), (E, 1))
            for _ in range(8):
                state = step(state, action)
            gap = np.linalg.norm(np.asarray(state.obs.block_pos[:, 0] - state.obs.gripper_pos), axis=-1)
            out.append(f"dz {dz:+.1f} grip {grip:+.1f}: {np.mean(gap < 0.02):.2f}")
    print(f"finger_kp {kp:5.0f}: " + "  ".join(out), flush=True)
