"""Training throughput: env steps and SGD updates per second of the whole training
iteration (env step of all envs -> HER insert -> K updates, one compiled chunk),
beside the raw environment's env steps per second at the same blocks and num_envs,
and the compile time of a stage. Every other setting is `python -m stackjax.train`'s
default (starts, distractors, relabelling). Prints a table and writes a JSON list of
rows, one per combination of the flags' values.

  python benchmarks/train_throughput.py --blocks 6 --num-envs 256 1024 --batch-sizes 256 1024 \
      --updates-per-step 16 --out benchmarks/results/train_throughput_h100.json
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import pathlib
import sys
import time

import jax
import jax.numpy as jnp
from env_throughput import measure_mjx  # same directory: the raw env figure, measured the same way
from jax.sharding import Mesh

from stackjax import parallel
from stackjax.agent.sac import SAC
from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import ARCHS, IMPLS, MAX_BLOCKS, STEPS_PER_BLOCK, AgentConfig, EnvConfig, TrainConfig
from stackjax.curriculum import make_stages
from stackjax.env.stack import StackEnv, require_impl
from stackjax.provenance import stamp, write_rows
from stackjax.train import make_train

DEFAULTS = TrainConfig()


def training_config(blocks: int, num_envs: int, batch_size: int, updates_per_step: int, capacity: int, **kw):
    """`python -m stackjax.train`'s defaults at one size, direct curriculum (one stage);
    `kw` sets other TrainConfig fields (chunk_steps, seed, impl, devices)."""
    return dataclasses.replace(
        DEFAULTS,
        blocks=blocks,
        curriculum="direct",
        num_envs=num_envs,
        batch_size=batch_size,
        updates_per_step=updates_per_step,
        progress=False,
        buffer=dataclasses.replace(DEFAULTS.buffer, capacity=capacity),
        **kw,
    )


@dataclasses.dataclass(frozen=True)
class Args:
    """Measure the training iteration's throughput beside the raw environment's."""

    blocks: tuple[int, ...] = (1, 3, 6)
    """Tower sizes to measure (direct curriculum: one stage each)."""
    num_envs: tuple[int, ...] = (DEFAULTS.num_envs,)
    """Parallel env counts."""
    batch_sizes: tuple[int, ...] = (DEFAULTS.batch_size,)
    """SGD batch sizes."""
    updates_per_step: tuple[int, ...] = (DEFAULTS.updates_per_step,)
    """SGD updates per vectorised env step."""
    arch: str = "renn"
    """Agent architecture (renn, mlp)."""
    impl: str = "jax"
    """MJX implementation (jax, warp)."""
    chunk_steps: int = DEFAULTS.chunk_steps
    """Vectorised env steps per compiled chunk."""
    timed_chunks: int = 3
    """Chunks timed after the buffer holds a finished episode."""
    capacity: int = DEFAULTS.buffer.capacity
    """Replay capacity in transitions (at least two episodes per env)."""
    raw_steps: int = 200
    """Control steps of the raw-environment measurement."""
    seed: int = 0
    """Random seed."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""


def measure_training(config: TrainConfig, timed_chunks: int, mesh: Mesh | None = None) -> dict:
    """Env steps and updates per second of the first stage's chunk (on `mesh`, data
    parallel, if given), timed after the buffer holds a finished episode."""
    stage = make_stages(config)[0]
    trainer = make_train(config, stage, mesh=mesh)
    agent = SAC(config.agent, config.blocks).init(jax.random.key(config.seed))
    key = jax.random.key(config.seed + 1)
    if mesh is not None:
        agent, key = jax.device_put((agent, key), parallel.replicated(mesh))
    state = jax.jit(trainer.init)(key, agent, jnp.int32(0))
    start = time.perf_counter()
    chunk = jax.jit(trainer.train_chunk, donate_argnums=0).lower(state).compile()
    compile_s = time.perf_counter() - start
    # Updates start once every env has finished an episode: warm up past that.
    warmup = math.ceil(STEPS_PER_BLOCK * config.blocks / config.chunk_steps) + 1
    for _ in range(warmup):
        state, metrics = chunk(state)
    jax.block_until_ready(metrics)
    start = time.perf_counter()
    updates = 0
    for _ in range(timed_chunks):
        state, metrics = chunk(state)
        updates += int(metrics["updates"])  # waits for the chunk
    seconds = time.perf_counter() - start
    return {
        "env_steps_per_s": trainer.env_steps_per_chunk * timed_chunks / seconds,
        "updates_per_s": updates / seconds,
        "compile_s": compile_s,
    }


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    common = stamp()
    rows = []
    for blocks, num_envs in itertools.product(args.blocks, args.num_envs):
        raw_env = StackEnv(EnvConfig("tower", blocks, impl=args.impl), num_worlds=num_envs)
        raw, raw_compile_s, _ = measure_mjx(raw_env, num_envs, args.raw_steps, args.seed)
        for batch_size, updates in itertools.product(args.batch_sizes, args.updates_per_step):
            config = training_config(
                blocks, num_envs, batch_size, updates, args.capacity,
                chunk_steps=args.chunk_steps, seed=args.seed, impl=args.impl, agent=AgentConfig(arch=args.arch),
            )  # fmt: skip
            trained = measure_training(config, args.timed_chunks)
            rows.append(
                {
                    "blocks": blocks,
                    "num_envs": num_envs,
                    "arch": args.arch,
                    "impl": args.impl,
                    "batch_size": batch_size,
                    "updates_per_step": updates,
                    "train_env_steps_per_s": round(trained["env_steps_per_s"], 1),
                    "updates_per_s": round(trained["updates_per_s"], 1),
                    "raw_env_steps_per_s": round(raw, 1),
                    "train_over_raw": round(trained["env_steps_per_s"] / raw, 3),
                    "compile_s": round(trained["compile_s"], 2),
                    "raw_compile_s": round(raw_compile_s, 2),
                    **common,
                }
            )
            report(rows, args.out)
    print_table(rows)


def report(rows: list[dict], out: pathlib.Path | None) -> None:
    """Print the newest row and rewrite the JSON, so a run cut short keeps its rows."""
    r = rows[-1]
    print(
        f"{r['blocks']} blocks {r['num_envs']:>6} envs {r['updates_per_step']:>3} x {r['batch_size']:<6}: "
        f"train {r['train_env_steps_per_s']:>10,.0f} env-steps/s "
        f"{r['updates_per_s']:>8,.0f} updates/s | raw {r['raw_env_steps_per_s']:>10,.0f} | "
        f"x{r['train_over_raw']:.2f} | compile {r['compile_s']:.1f}s",
        flush=True,
    )
    write_rows(rows, out)


def check(args: Args) -> None:
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "num_envs", "batch_sizes", "updates_per_step", "chunk_steps", "timed_chunks", "raw_steps")
    require_one_of("impl", args.impl, IMPLS)
    require_impl(args.impl)
    require_one_of("arch", args.arch, ARCHS)
    need = 2 * max(args.num_envs) * STEPS_PER_BLOCK * max(args.blocks)
    if args.capacity < need:
        raise ValueError(f"--capacity must hold two episodes per env: >= {need}; got {args.capacity}")
    if args.out is not None and args.out.is_dir():
        raise ValueError(f"--out is a directory: {args.out}")


def print_table(rows: list[dict]) -> None:
    columns = ("blocks", "envs", "updates x batch", "train env-steps/s", "updates/s", "raw env-steps/s", "train / raw")
    print("\n| " + " | ".join((*columns, "compile s")) + " |")
    print("|---" * (len(columns) + 1) + "|")
    for r in rows:
        print(
            f"| {r['blocks']} | {r['num_envs']} | {r['updates_per_step']} x {r['batch_size']} | "
            f"{r['train_env_steps_per_s']:,.0f} | {r['updates_per_s']:,.0f} | "
            f"{r['raw_env_steps_per_s']:,.0f} | {r['train_over_raw']:.2f} | {r['compile_s']:.1f} |"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
