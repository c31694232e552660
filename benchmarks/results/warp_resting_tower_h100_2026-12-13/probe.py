"""Resting 6-cube tower under warp (and jax) on a GPU at several solver settings: the
final drift and the worst sink of a cube into the table or into the cube below it.

Run as committed here (from the repository root, code of commit 6b186db), on one H100:
  JAX_PLATFORMS=cuda python benchmarks/results/warp_resting_tower_h100_2026-12-13/probe.py OUT.json
It uses the state and actions of tests/test_physics.py's resting-tower test as they were
then, so it runs at commits up to b02a1f8; benchmarks/resting_tower.py supersedes it.
"""

import json
import sys

import jax
import numpy as np

sys.path.insert(0, "tests")
from conftest import make_rollout  # noqa: E402
from test_physics import TOWER_XY, hold_actions, tower_state  # noqa: E402

from stackjax.config import EnvConfig, PhysicsConfig  # noqa: E402
from stackjax.env import scene  # noqa: E402
from stackjax.env.stack import StackEnv  # noqa: E402

rows = []
for iterations, ls_iterations in [(4, 8), (8, 8), (16, 8), (4, 16)]:
    for impl in ("warp", "jax"):
        if impl == "jax" and (iterations, ls_iterations) != (4, 8):
            continue
        physics = PhysicsConfig(solver_iterations=iterations, ls_iterations=ls_iterations)
        env = StackEnv(EnvConfig(task="tower", num_blocks=6, impl=impl, physics=physics), num_worlds=8)
        state = tower_state(env, jax.vmap(env.reset)(jax.random.split(jax.random.key(0), 2)))
        _, (block_pos, _, finite) = make_rollout(env)(state, hold_actions(250, 2))
        block_pos = np.asarray(block_pos)  # [T, B, 6, 3]
        z = block_pos[..., 2]
        expected = np.array([[*TOWER_XY, scene.BLOCK_HALF * (2 * i + 1)] for i in range(6)])
        row = {
            "impl": impl,
            "iterations": iterations,
            "ls_iterations": ls_iterations,
            "finite": bool(np.asarray(finite).all()),
            "drift_mm": float(np.linalg.norm(block_pos[-1] - expected, axis=-1).max() * 1e3),
            "table_sink_mm": float((scene.BLOCK_HALF - z[..., 0]).max() * 1e3),
            "cube_sink_mm": float((2 * scene.BLOCK_HALF - np.diff(z, axis=-1)).max() * 1e3),
        }
        print(row, flush=True)
        rows.append(row)
json.dump(rows, open(sys.argv[1], "w"), indent=1)
