"""Learner throughput: SAC gradient updates per second (both critics, actor,
temperature and target update) for the ReNN and MLP agents, and the HER buffer's add
and sample rates, at a given block count. Prints a table and writes a JSON list of rows.

An update is timed on batches already sampled, so `ms_per_update` is the network cost
alone; add `buffer_sample` at the same batch size for the cost of one training update.

  python benchmarks/update_throughput.py --blocks 6 --batch-sizes 256 1024 4096 16384 \
      --out benchmarks/results/update_throughput_h100.json
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys
import time

import jax
import jax.numpy as jnp

from stackjax.agent.sac import SAC
from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import ARCHS, MAX_BLOCKS, STEPS_PER_BLOCK, AgentConfig, BufferConfig
from stackjax.env.stack import ACTION_SIZE, Observation
from stackjax.her import BufferState, bytes_per_transition, make_her_buffer
from stackjax.provenance import device_name, utc_now, versions, write_rows


@dataclasses.dataclass(frozen=True)
class Args:
    """Measure SAC updates per second and HER buffer throughput."""

    blocks: int = 6
    """Block slots of the observation (episodes of 50 steps per block)."""
    archs: tuple[str, ...] = ("renn", "mlp")
    """Agent architectures to measure (renn, mlp)."""
    mp_rounds: int = 3
    """ReNN message-passing rounds."""
    batch_sizes: tuple[int, ...] = (256, 1024, 4096, 16384)
    """Batch sizes of the updates and of buffer sampling."""
    updates: int = 50
    """Updates (or samples) per timed scan."""
    num_envs: int = 4096
    """Envs feeding the buffer: one add writes this many transitions."""
    capacity: int = 10_000_000
    """Buffer capacity in transitions."""
    seed: int = 0
    """Random seed."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""
    profile: pathlib.Path | None = None
    """Trace each SAC-update measurement here (one subfolder per arch and batch size),
    for TensorBoard's profile plugin or ui.perfetto.dev: where an update's time goes."""


def timed(fn, *args, profile: pathlib.Path | None = None) -> tuple[float, float]:
    """(seconds of one call after compiling, compile seconds); with `profile`, one more
    call is traced there (TensorBoard's profile plugin, and a Perfetto trace)."""
    start = time.perf_counter()
    compiled = jax.jit(fn).lower(*args).compile()
    compile_s = time.perf_counter() - start
    jax.block_until_ready(compiled(*args))  # warm
    start = time.perf_counter()
    jax.block_until_ready(compiled(*args))
    seconds = time.perf_counter() - start
    if profile is not None:
        with jax.profiler.trace(str(profile), create_perfetto_trace=True):
            jax.block_until_ready(compiled(*args))
    return seconds, compile_s


def filled(buffer, key) -> BufferState:
    """A buffer whose every row holds a complete episode of random observations."""
    state = buffer.init()
    key_robot, key_blocks, key_action = jax.random.split(key, 3)
    return state.replace(
        robot=jax.random.normal(key_robot, state.robot.shape),
        blocks=jax.random.normal(key_blocks, state.blocks.shape),
        action=jax.random.uniform(key_action, state.action.shape, minval=-1, maxval=1),
        mask=jnp.ones_like(state.mask),
        length=jnp.full_like(state.length, buffer.max_episode_steps),
    )


def sample_batches(buffer, state, batch_size: int, count: int, key):
    """`count` batches [count, batch_size, ...] sampled ahead of the timed updates."""
    return jax.vmap(lambda k: buffer.sample(state, k, batch_size))(jax.random.split(key, count))


def measure_updates(sac: SAC, batches, updates: int, key, profile: pathlib.Path | None = None) -> tuple[float, float]:
    """Seconds per update, over `updates` scanned updates on pre-sampled batches."""

    def run(state, batches, key):
        def body(state, inputs):
            batch, key = inputs
            state, metrics = sac.update(state, batch, key)
            return state, metrics["critic_loss"]

        return jax.lax.scan(body, state, (batches, jax.random.split(key, updates)))

    seconds, compile_s = timed(run, sac.init(key), batches, key, profile=profile)
    return seconds / updates, compile_s


def measure_sample(buffer, state, batch_size: int, updates: int, key):
    def run(state, key):
        def body(total, key):
            batch = buffer.sample(state, key, batch_size)
            return total + batch.reward.sum() + batch.obs.blocks[:, 0, 0].sum(), None

        return jax.lax.scan(body, jnp.zeros(()), jax.random.split(key, updates))[0]

    seconds, compile_s = timed(run, state, key)
    return seconds / updates, compile_s


def measure_add(buffer, state, updates: int, key):
    e, k = buffer.num_envs, buffer.num_slots
    obs = Observation(
        robot=jnp.zeros((e, 10)), blocks=jnp.zeros((e, k, 15)), goal=jnp.zeros((e, k, 3)), mask=jnp.ones((e, k), bool)
    )
    action = jnp.zeros((e, ACTION_SIZE))

    def run(state, key):
        def body(state, key):
            truncated = jax.random.bernoulli(key, 1 / buffer.max_episode_steps, (e,))
            return buffer.add(state, obs, action, obs, truncated), None

        return jax.lax.scan(body, state, jax.random.split(key, updates))[0]

    start = time.perf_counter()
    compiled = jax.jit(run, donate_argnums=0).lower(state, key).compile()
    compile_s = time.perf_counter() - start
    state = jax.block_until_ready(compiled(state, key))
    start = time.perf_counter()
    state = jax.block_until_ready(compiled(state, key))
    return (time.perf_counter() - start) / updates, compile_s, state


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    key = jax.random.key(args.seed)
    common = {
        "device": device_name(),
        "blocks": args.blocks,
        "date": utc_now(),
        "versions": versions(),
        "command": " ".join(sys.argv),
    }
    steps = STEPS_PER_BLOCK * args.blocks
    buffer = make_her_buffer(BufferConfig(capacity=args.capacity), args.num_envs, steps, args.blocks)
    state = filled(buffer, key)
    buffer_info = {"capacity": buffer.capacity, "bytes_per_transition": bytes_per_transition(args.blocks, steps)}
    rows = []

    seconds, compile_s, state = measure_add(buffer, state, args.updates, key)
    rows.append(_row("buffer_add", None, args.num_envs, seconds, compile_s, common, buffer_info))
    report(rows, args.out)
    state = state.replace(length=jnp.full_like(state.length, steps))
    for batch_size in args.batch_sizes:
        seconds, compile_s = measure_sample(buffer, state, batch_size, args.updates, key)
        rows.append(_row("buffer_sample", None, batch_size, seconds, compile_s, common, buffer_info))
        report(rows, args.out)
    for arch in args.archs:
        sac = SAC(AgentConfig(arch=arch, mp_rounds=args.mp_rounds), args.blocks)
        for batch_size in args.batch_sizes:
            batches = sample_batches(buffer, state, batch_size, args.updates, key)
            profile = args.profile / f"{arch}-{batch_size}" if args.profile else None
            seconds, compile_s = measure_updates(sac, batches, args.updates, key, profile)
            rows.append(_row("sac_update", arch, batch_size, seconds, compile_s, common, {"mp_rounds": args.mp_rounds}))
            report(rows, args.out)
            del batches
    print_table(rows)


def _row(kind, arch, size, seconds, compile_s, common, extra) -> dict:
    return {
        "kind": kind,
        "arch": arch,
        "batch_size": size,
        "ms_per_call": round(1e3 * seconds, 4),
        "calls_per_s": round(1 / seconds, 1),
        "transitions_per_s": round(size / seconds, 1),
        "compile_s": round(compile_s, 2),
        **extra,
        **common,
    }


def report(rows: list[dict], out: pathlib.Path | None) -> None:
    """Print the newest row and rewrite the JSON, so a run cut short keeps its rows."""
    r = rows[-1]
    print(
        f"{r['kind']:>13} {r['arch'] or '':>4} {r['batch_size']:>6} {r['ms_per_call']:>9.3f} ms "
        f"{r['transitions_per_s']:>14,.0f} transitions/s  compile {r['compile_s']:.1f}s",
        flush=True,
    )
    write_rows(rows, out)


def check(args: Args) -> None:
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "batch_sizes", "updates", "num_envs", "capacity", "mp_rounds")
    require_one_of("archs", args.archs, ARCHS)
    if args.capacity < 2 * args.num_envs * STEPS_PER_BLOCK * args.blocks:
        raise ValueError(
            f"--capacity must hold 2 episodes per env: >= {2 * args.num_envs * STEPS_PER_BLOCK * args.blocks}"
        )
    if args.out is not None and args.out.is_dir():
        raise ValueError(f"--out is a directory: {args.out}")


def print_table(rows: list[dict]) -> None:
    print("\n| kind | arch | batch / envs | ms per call | calls/s | transitions/s | compile s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['kind']} | {r['arch'] or '-'} | {r['batch_size']} | {r['ms_per_call']:.3f} | "
            f"{r['calls_per_s']:,.0f} | {r['transitions_per_s']:,.0f} | {r['compile_s']:.1f} |"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
