"""Contact fidelity of a resting cube tower under each MJX implementation and solver
setting: the tower's drift over the run, and how deep a cube sinks into the table or
into the cube below it, worst and at the end. `tests/test_physics.py` bounds the same
quantities (drift < 5 mm over 10 s, sink < 2 mm at any time) at the default setting;
this script finds which settings keep them, e.g. warp on a GPU.

  python benchmarks/resting_tower.py --impls jax warp --iterations 4 8 16 --substeps 8 16 \
      --out benchmarks/results/resting_tower_h100.json

Each setting keeps the 0.04 s control period: timestep = 0.04 s / substeps.
"""

from __future__ import annotations

import dataclasses
import itertools
import pathlib
import sys

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import IMPLS, MAX_BLOCKS, EnvConfig, PhysicsConfig
from stackjax.env import scene
from stackjax.env.stack import StackEnv, require_impl
from stackjax.provenance import device_name, utc_now, versions, write_rows

CONTROL_PERIOD = 0.04  # s, the original's control step
TOWER_XY = (0.08, -0.08)
DRIFT_LIMIT_MM, SINK_LIMIT_MM = 5.0, 2.0  # the bounds of tests/test_physics.py


@dataclasses.dataclass(frozen=True)
class Args:
    """Measure a resting tower's drift and sink per MJX implementation and solver setting."""

    impls: tuple[str, ...] = ("jax",)
    """MJX implementations to measure (jax, warp)."""
    blocks: int = 6
    """Cubes in the tower."""
    iterations: tuple[int, ...] = (4,)
    """Newton solver iterations to try."""
    ls_iterations: tuple[int, ...] = (8,)
    """Line-search iterations to try."""
    substeps: tuple[int, ...] = (8,)
    """Physics steps per 0.04 s control step to try."""
    seconds: float = 10.0
    """Simulated time of each run."""
    worlds: int = 2
    """Towers simulated side by side (identical starts; on a GPU their spread shows
    nondeterminism)."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""


def measure(env: StackEnv, steps: int, worlds: int) -> dict:
    """Drift and sink figures of `worlds` towers left alone for `steps` control steps,
    the gripper parked with open fingers."""
    state = jax.vmap(env.reset)(jax.random.split(jax.random.key(0), worlds))
    state = env.with_tower(state, TOWER_XY)
    hold = jnp.tile(jnp.array([0.0, 0.0, 0.0, 1.0]), (worlds, 1))

    def body(state, _):
        state = jax.vmap(env.step)(state, hold)
        return state, (state.final_obs.block_pos, jnp.isfinite(state.data.qpos).all())

    _, (block_pos, finite) = jax.jit(lambda s: jax.lax.scan(body, s, length=steps))(state)
    block_pos = np.asarray(block_pos)[..., : env.num_blocks, :]  # [T, W, N, 3]
    z = block_pos[..., 2]
    start = np.array([[*TOWER_XY, scene.BLOCK_HALF * (2 * i + 1)] for i in range(env.num_blocks)])
    sink = np.concatenate([scene.BLOCK_HALF - z[..., :1], 2 * scene.BLOCK_HALF - np.diff(z, axis=-1)], -1) * 1e3
    worst = sink.max(axis=(1, 2))  # [T] mm, over worlds and cubes
    drift = np.linalg.norm(block_pos[-1] - start, axis=-1).max() * 1e3
    return {
        "finite": bool(np.asarray(finite).all()),
        "drift_mm": round(float(drift), 3),
        "worst_sink_mm": round(float(worst.max()), 3),
        "worst_sink_at_s": round(float(np.argmax(worst) + 1) * env.dt, 2),
        "final_sink_mm": round(float(worst[-1]), 3),
        "worlds_differ_mm": round(float(np.abs(block_pos - block_pos[:, :1]).max() * 1e3), 3),
        "passes": bool(drift < DRIFT_LIMIT_MM and worst.max() < SINK_LIMIT_MM and np.asarray(finite).all()),
    }


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    common = {"date": utc_now(), "versions": versions(), "command": " ".join(["python", *sys.argv])}
    steps = int(round(args.seconds / CONTROL_PERIOD))
    rows = []
    for impl, iterations, ls_iterations, substeps in itertools.product(
        args.impls, args.iterations, args.ls_iterations, args.substeps
    ):
        physics = PhysicsConfig(
            timestep=CONTROL_PERIOD / substeps,
            substeps=substeps,
            solver_iterations=iterations,
            ls_iterations=ls_iterations,
        )
        env = StackEnv(EnvConfig(task="tower", num_blocks=args.blocks, impl=impl, physics=physics), args.worlds)
        setting = {"impl": impl, "iterations": iterations, "ls_iterations": ls_iterations, "substeps": substeps}
        rows.append({**setting, "blocks": args.blocks, **measure(env, steps, args.worlds), "device": device_name()})
        rows[-1].update(common)
        print(" ".join(f"{k}={v}" for k, v in rows[-1].items() if k not in common), flush=True)
        write_rows(rows, args.out)


def check(args: Args) -> None:
    require_one_of("impls", args.impls, IMPLS)
    for impl in args.impls:
        require_impl(impl)
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "iterations", "ls_iterations", "substeps", "seconds", "worlds")


if __name__ == "__main__":
    main(sys.argv[1:])
