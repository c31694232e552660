"""Physics fidelity of the scene, measured the same way by `tests/test_physics.py`
(at the default setting, with the bounds below) and `benchmarks/resting_tower.py`
(over implementations and solver settings): a resting cube tower's drift, and how deep
a cube sinks into the table or into the cube below it (SPEC section 8)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.env import scene
from stackjax.env.stack import StackEnv

TOWER_XY = (0.08, -0.08)  # where the tower stands (m)
DRIFT_LIMIT_MM = 5.0  # over 10 s
SINK_LIMIT_MM = 2.0  # at any time


def resting_tower(env: StackEnv, steps: int, worlds: int) -> dict:
    """Figures of `worlds` identical towers of every cube left alone for `steps`
    control steps, the gripper still with open fingers: final drift, worst sink (and
    when), final sink, how far the worlds end apart (a GPU's nondeterminism), whether
    the physics stayed sound, and whether the bounds above hold."""
    if steps > env.max_episode_steps:  # an auto-reset would scatter the tower
        raise ValueError(f"steps must be at most the episode's {env.max_episode_steps}; got {steps}")
    hold = jnp.tile(jnp.array([0.0, 0.0, 0.0, 1.0]), (worlds, 1))

    def body(state, _):
        state = jax.vmap(env.step)(state, hold)
        return state, (state.final_obs.block_pos, state.blown_up)

    def rollout(keys):  # one program, the reset too: no op-by-op dispatch before the scan
        state = env.with_tower(jax.vmap(env.reset)(keys), TOWER_XY)
        return jax.lax.scan(body, state, length=steps)[1]

    block_pos, blown_up = jax.jit(rollout)(jax.random.split(jax.random.key(0), worlds))
    block_pos = np.asarray(block_pos)[..., : env.num_blocks, :]  # [T, W, N, 3]
    z = block_pos[..., 2]
    sink = np.concatenate([scene.BLOCK_HALF - z[..., :1], 2 * scene.BLOCK_HALF - np.diff(z, axis=-1)], -1)
    worst = sink.max(axis=(1, 2)) * 1e3  # [T] mm, over worlds and cubes
    drift = np.linalg.norm(block_pos[-1] - scene.tower_positions(env.num_blocks, TOWER_XY), axis=-1).max() * 1e3
    stable = not bool(np.asarray(blown_up).any())
    return {
        "stable": stable,
        "drift_mm": round(float(drift), 3),
        "worst_sink_mm": round(float(worst.max()), 3),
        "worst_sink_at_s": round(float(np.argmax(worst) + 1) * env.dt, 2),
        "final_sink_mm": round(float(worst[-1]), 3),
        "worlds_differ_mm": round(float(np.abs(block_pos - block_pos[:, :1]).max() * 1e3), 3),
        "passes": bool(stable and drift < DRIFT_LIMIT_MM and worst.max() < SINK_LIMIT_MM),
    }
