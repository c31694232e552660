"""Contact fidelity of a resting cube tower under each MJX implementation and solver
setting: the tower's drift over the run, and how deep a cube sinks into the table or
into the cube below it, worst and at the end. `tests/test_physics.py` bounds the same
quantities (drift < 5 mm over 10 s, sink < 2 mm at any time) at the default setting;
this script finds which settings keep them, e.g. warp on a GPU.

  python benchmarks/resting_tower.py --impls jax warp --iterations 4 8 16 --substeps 8 16 \
      --contact-timeconsts 0.02 0.01 --native-ccd True False --out benchmarks/results/resting_tower_h100.json

Each setting keeps the 0.04 s control period: timestep = 0.04 s / substeps. The
measure itself is `stackjax.env.fidelity.resting_tower`.
"""

from __future__ import annotations

import dataclasses
import itertools
import pathlib
import sys

from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import IMPLS, MAX_BLOCKS, STEPS_PER_BLOCK, EnvConfig, PhysicsConfig
from stackjax.env.fidelity import resting_tower
from stackjax.env.stack import StackEnv, require_impl
from stackjax.provenance import device_name, utc_now, versions, write_rows

CONTROL_PERIOD = PhysicsConfig().control_dt  # s, kept by every setting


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
    """Physics steps per control step to try."""
    contact_timeconsts: tuple[float, ...] = (PhysicsConfig().contact_timeconst,)
    """Time constants of the cubes' contacts to try (s; smaller is stiffer)."""
    native_ccd: tuple[bool, ...] = (PhysicsConfig().native_ccd,)
    """Native convex collision on or off to try (under warp, off sends box-box pairs to
    the box-box collider; see PhysicsConfig.native_ccd)."""
    seconds: float = 10.0
    """Simulated time of each run (at most the episode's 2 s per cube)."""
    worlds: int = 2
    """Towers simulated side by side (identical starts; on a GPU their spread shows
    nondeterminism)."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    common = {"date": utc_now(), "versions": versions(), "command": " ".join(["python", *sys.argv])}
    steps = int(round(args.seconds / CONTROL_PERIOD))
    rows = []
    for impl, iterations, ls_iterations, substeps, timeconst, native_ccd in itertools.product(
        args.impls, args.iterations, args.ls_iterations, args.substeps, args.contact_timeconsts, args.native_ccd
    ):
        physics = PhysicsConfig(
            timestep=CONTROL_PERIOD / substeps,
            substeps=substeps,
            solver_iterations=iterations,
            ls_iterations=ls_iterations,
            contact_timeconst=timeconst,
            native_ccd=native_ccd,
        )
        env = StackEnv(EnvConfig(task="tower", num_blocks=args.blocks, impl=impl, physics=physics), args.worlds)
        setting = {"impl": impl, "iterations": iterations, "ls_iterations": ls_iterations, "substeps": substeps}
        setting |= {"contact_timeconst": timeconst, "native_ccd": native_ccd}
        figures = resting_tower(env, steps, args.worlds)
        rows.append({**setting, "blocks": args.blocks, **figures, "device": device_name()})
        rows[-1].update(common)
        print(" ".join(f"{k}={v}" for k, v in rows[-1].items() if k not in common), flush=True)
        write_rows(rows, args.out)


def check(args: Args) -> None:
    require_one_of("impls", args.impls, IMPLS)
    for impl in args.impls:
        require_impl(impl)
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "iterations", "ls_iterations", "substeps", "contact_timeconsts", "seconds", "worlds")
    for substeps, timeconst in itertools.product(args.substeps, args.contact_timeconsts):
        timestep = CONTROL_PERIOD / substeps
        if not timeconst >= 2 * timestep:
            least = f"2 timesteps ({2 * timestep:g} s) at --substeps {substeps}"
            raise ValueError(f"contact_timeconsts: {timeconst:g} s is under {least}")
    longest = STEPS_PER_BLOCK * args.blocks * CONTROL_PERIOD  # an episode's length: its end resets the tower
    if args.seconds > longest + 1e-9:
        raise ValueError(f"seconds must be at most {longest:g} for {args.blocks} blocks; got {args.seconds}")


if __name__ == "__main__":
    main(sys.argv[1:])
