"""Data-parallel scaling: env steps and SGD updates per second of the training
iteration on 1, 2, 4, 8 … devices, each device with the same share of envs and of the
batch (weak scaling, as data parallelism is used: more devices, more envs and a larger
global batch). Efficiency = throughput on N devices / (N x throughput on 1). Prints a
table and writes a JSON list of rows.

  python benchmarks/scaling.py --blocks 6 --envs-per-device 1024 --batch-per-device 4096 \
      --out benchmarks/results/scaling_h100x8.json
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys

import jax
from train_throughput import measure_training, training_config  # same directory

from stackjax import parallel
from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import ARCHS, IMPLS, MAX_BLOCKS, STEPS_PER_BLOCK, AgentConfig
from stackjax.provenance import stamp, write_rows


@dataclasses.dataclass(frozen=True)
class Args:
    """Measure training throughput against the number of devices."""

    blocks: int = 6
    """Tower size (direct curriculum: one stage)."""
    devices: tuple[int, ...] = (1, 2, 4, 8)
    """Device counts to measure (those above the visible count are skipped)."""
    envs_per_device: int = 1024
    """Parallel envs on each device."""
    batch_per_device: int = 4096
    """Each device's share of the SGD batch."""
    updates_per_step: int = 16
    """SGD updates per vectorised env step."""
    arch: str = "renn"
    """Agent architecture (renn, mlp)."""
    impl: str = "jax"
    """MJX implementation (jax, warp)."""
    chunk_steps: int = 50
    """Vectorised env steps per compiled chunk."""
    timed_chunks: int = 2
    """Chunks timed after the buffer holds a finished episode."""
    capacity_per_device: int = 2_000_000
    """Replay capacity of each device's buffer, in transitions."""
    seed: int = 0
    """Random seed."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    visible = jax.device_count()
    common = stamp()
    rows = []
    for devices in sorted(d for d in set(args.devices) if d <= visible):
        config = training_config(
            args.blocks,
            args.envs_per_device * devices,
            args.batch_per_device * devices,
            args.updates_per_step,
            args.capacity_per_device * devices,
            chunk_steps=args.chunk_steps, seed=args.seed, impl=args.impl, devices=devices,
            agent=AgentConfig(arch=args.arch),
        )  # fmt: skip
        mesh = parallel.make_mesh(devices) if devices > 1 else None
        measured = measure_training(config, args.timed_chunks, mesh)
        base = rows[0] if rows else None
        env_rate = measured["env_steps_per_s"]
        rows.append(
            {
                "devices": devices,
                "blocks": args.blocks,
                "num_envs": config.num_envs,
                "batch_size": config.batch_size,
                "updates_per_step": args.updates_per_step,
                "arch": args.arch,
                "impl": args.impl,
                "env_steps_per_s": round(env_rate, 1),
                "updates_per_s": round(measured["updates_per_s"], 1),
                "efficiency": round(env_rate / (devices * base["env_steps_per_s"]), 3) if base else 1.0,
                "compile_s": round(measured["compile_s"], 2),
                **common,
            }
        )
        r = rows[-1]
        print(
            f"{devices} devices: {r['env_steps_per_s']:>12,.0f} env-steps/s {r['updates_per_s']:>8,.0f} updates/s "
            f"efficiency {r['efficiency']:.2f} compile {r['compile_s']:.1f}s",
            flush=True,
        )
        write_rows(rows, args.out)
    print_table(rows)


def check(args: Args) -> None:
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "devices", "envs_per_device", "batch_per_device", "updates_per_step", "chunk_steps")
    require_positive(args, "timed_chunks")
    require_one_of("arch", args.arch, ARCHS)
    require_one_of("impl", args.impl, IMPLS)
    need = 2 * args.envs_per_device * STEPS_PER_BLOCK * args.blocks
    if args.capacity_per_device < need:
        raise ValueError(f"--capacity-per-device must hold two episodes per env: >= {need}")
    if args.out is not None and args.out.is_dir():
        raise ValueError(f"--out is a directory: {args.out}")


def print_table(rows: list[dict]) -> None:
    print("\n| devices | envs | batch | env-steps/s | updates/s | efficiency | compile s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['devices']} | {r['num_envs']} | {r['batch_size']} | {r['env_steps_per_s']:,.0f} | "
            f"{r['updates_per_s']:,.0f} | {r['efficiency']:.2f} | {r['compile_s']:.1f} |"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
