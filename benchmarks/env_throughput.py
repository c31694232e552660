"""Environment throughput: MJX (jax / warp implementations) beside C MuJoCo on every
CPU thread of the same host, for the same scene and the same kind of random actions.

An MJX env step is the whole `StackEnv.step` (all substeps, observation, reward,
auto-reset) under `jax.vmap`. A C MuJoCo env step is `substeps` physics steps through
`mujoco.rollout` with the servo targets random-walking as the env's actions make them
(physics only: no observation or reward). Prints a table and writes a JSON list of rows.

  python benchmarks/env_throughput.py --blocks 1 3 6 9 --num-envs 1024 4096 8192 \
      --out benchmarks/results/env_throughput_h100.json
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import sys
import time
from typing import Annotated

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import tyro
from mujoco import rollout

from stackjax.cli import parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import IMPLS, MAX_BLOCKS, EnvConfig, PhysicsConfig
from stackjax.env.stack import ACTION_SIZE, WARP_GRAPH_MODES, StackEnv, require_impl
from stackjax.provenance import device_name, utc_now, versions, write_rows


@dataclasses.dataclass(frozen=True)
class Args:
    """Measure env steps per second for MJX and C MuJoCo."""

    blocks: tuple[int, ...] = (1, 3, 6, 9)
    """Cube counts to measure."""
    num_envs: tuple[int, ...] = (1024, 4096, 8192)
    """Parallel MJX env counts to measure."""
    impls: tuple[str, ...] = ("jax",)
    """MJX implementations to measure (jax, warp)."""
    warp_graph_modes: tuple[str | None, ...] = (None,)
    """Warp only: CUDA graph capture modes of its calls to measure (none, jax, warp,
    warp_staged, warp_staged_ex; None: MJX's choice, warp on a GPU)."""
    steps: int = 200
    """Control steps timed per MJX measurement."""
    cpu: bool = True
    """Also measure C MuJoCo through mujoco.rollout on every CPU thread."""
    cpu_envs: int = 256
    """Envs stepped by C MuJoCo per measurement."""
    cpu_steps: int = 100
    """Control steps per C MuJoCo env."""
    task: str = "tower"
    """Goal distribution of the envs (affects only resets)."""
    seed: int = 0
    """Random seed for resets and actions."""
    physics: Annotated[PhysicsConfig, tyro.conf.OmitArgPrefixes] = PhysicsConfig()
    """The simulated scene (MJX and C MuJoCo alike)."""
    out: pathlib.Path | None = None
    """Write the JSON rows here."""


def measure_mjx(env: StackEnv, num_envs: int, steps: int, seed: int) -> tuple[float, float, list | None]:
    """(env steps per second, compile seconds, warp's peak pool use or None) of `steps`
    vmapped random-action steps, reset included, timed once after ahead-of-time
    compilation (and, for warp, a first run that builds its kernels, counted as compile
    time). The pool use is [contacts in use, the fullest world's constraint rows], each
    a fraction of its pool."""
    warp = env.config.impl == "warp"

    def run(key):
        key_reset, key_act = jax.random.split(key)
        state = jax.vmap(env.reset)(jax.random.split(key_reset, num_envs))

        def body(carry, key):
            state, peak = carry
            action = jax.random.uniform(key, (num_envs, ACTION_SIZE), minval=-1.0, maxval=1.0)
            state = jax.vmap(env.step)(state, action)
            peak = jnp.maximum(peak, env.pool_use(state.data)) if warp else peak
            return (state, peak), state.reward.mean()

        (state, peak), rewards = jax.lax.scan(body, (state, jnp.zeros(2)), jax.random.split(key_act, steps))
        return rewards.sum() + state.obs.robot.sum(), peak

    key = jax.random.key(seed)
    start = time.perf_counter()
    compiled = jax.jit(run).lower(key).compile()
    compile_s = time.perf_counter() - start
    if warp:  # warp builds its CUDA kernels at their first launch, not at compile time
        start = time.perf_counter()
        jax.block_until_ready(compiled(jax.random.fold_in(key, 1)))
        compile_s += time.perf_counter() - start
    start = time.perf_counter()
    _, peak = jax.block_until_ready(compiled(key))
    rate = num_envs * steps / (time.perf_counter() - start)
    return rate, compile_s, [round(float(p), 3) for p in peak] if warp else None


def measure_cpu(env: StackEnv, num_envs: int, steps: int, seed: int, threads: int) -> float:
    """C MuJoCo env steps per second over `threads` threads."""
    model = env.mj_model
    substeps = env.config.physics.substeps
    states = jax.vmap(env.reset)(jax.random.split(jax.random.key(seed), num_envs))
    qpos = np.asarray(states.data.qpos)
    ctrl0 = np.asarray(states.data.ctrl)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    data = mujoco.MjData(model)
    initial = np.empty((num_envs, mujoco.mj_stateSize(model, spec)))
    for i in range(num_envs):
        mujoco.mj_resetData(model, data)
        data.qpos[:] = qpos[i]
        mujoco.mj_getState(model, data, initial[i], spec)
    # The env's action rule in numpy: targets random-walk by up to 0.05 m per step.
    rng = np.random.default_rng(seed)
    low, high = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    ctrl = np.empty((num_envs, steps, model.nu))
    current = ctrl0.copy()
    for t in range(steps):
        action = rng.uniform(-1, 1, (num_envs, ACTION_SIZE))
        current[:, :3] = np.clip(current[:, :3] + 0.05 * action[:, :3], low[:3], high[:3])
        current[:, 3:] = (0.5 * high[3] * (action[:, 3:] + 1.0)).repeat(2, axis=1)
        ctrl[:, t] = current
    control = np.repeat(ctrl, substeps, axis=1)  # [B, steps x substeps, nu]
    datas = [mujoco.MjData(model) for _ in range(threads)]
    rollout.rollout(model, datas, initial[:threads], control[:threads, :substeps])  # warm the pool
    start = time.perf_counter()
    rollout.rollout(model, datas, initial, control)
    return num_envs * steps / (time.perf_counter() - start)


def compiled_physics(model: mujoco.MjModel) -> dict:
    """What the compiled model carries of the physics flags, read back from it."""
    block = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "block0")
    return {
        "timestep": float(model.opt.timestep),
        "solver_iterations": int(model.opt.iterations),
        "block_contact_timeconst": float(model.geom_solref[block, 0]),
        "block_friction": float(model.geom_friction[block, 0]),
    }


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    threads = os.cpu_count() or 1
    common = {"date": utc_now(), "versions": versions(), "task": args.task, "command": " ".join(sys.argv)}
    common["physics"] = dataclasses.asdict(args.physics)
    rows = []
    for blocks in args.blocks:
        # C MuJoCo first: its row survives an MJX setting that fails
        if args.cpu:
            env = StackEnv(EnvConfig(task=args.task, num_blocks=blocks, physics=args.physics))
            rate = measure_cpu(env, args.cpu_envs, args.cpu_steps, args.seed, threads)
            rows.append(
                {
                    "backend": "mujoco-cpu",
                    "device": _cpu_name(),
                    "threads": threads,
                    "blocks": blocks,
                    "num_envs": args.cpu_envs,
                    "env_steps_per_s": round(rate, 1),
                    "compile_s": 0.0,
                    "compiled_physics": compiled_physics(env.mj_model),
                    **common,
                }
            )
            report(rows, args.out)
        for impl, graph_mode in [
            (i, g) for i in args.impls for g in (args.warp_graph_modes if i == "warp" else (None,))
        ]:
            for num_envs in args.num_envs:
                config = EnvConfig(task=args.task, num_blocks=blocks, impl=impl, physics=args.physics)
                env = StackEnv(config, num_worlds=num_envs, warp_graph_mode=graph_mode)
                rate, compile_s, pool_use = measure_mjx(env, num_envs, args.steps, args.seed)
                rows.append(
                    {
                        "backend": f"mjx-{impl}",
                        "warp_graph_mode": graph_mode,
                        "device": device_name(),
                        "threads": None,
                        "blocks": blocks,
                        "num_envs": num_envs,
                        "env_steps_per_s": round(rate, 1),
                        "compile_s": round(compile_s, 2),
                        "pool_use": pool_use,
                        "compiled_physics": compiled_physics(env.mj_model),
                        **common,
                    }
                )
                report(rows, args.out)
    print_table(rows)


def report(rows: list[dict], out: pathlib.Path | None) -> None:
    """Print the newest row and rewrite the JSON, so a run cut short keeps its rows."""
    print(_format(rows[-1]), flush=True)
    write_rows(rows, out)


def check(args: Args) -> None:
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "num_envs", "steps", "cpu_envs", "cpu_steps")
    require_one_of("impls", args.impls, IMPLS)
    if named_modes := tuple(m for m in args.warp_graph_modes if m is not None):
        require_one_of("warp_graph_modes", named_modes, WARP_GRAPH_MODES)
    for impl in args.impls:
        require_impl(impl)
    if args.out is not None and args.out.is_dir():
        raise ValueError(f"--out is a directory: {args.out}")


def _cpu_name() -> str:
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "cpu"


def _format(row: dict) -> str:
    threads = f"{row['threads']} threads" if row["threads"] else ""
    return (
        f"{_backend(row):>10} {row['blocks']} blocks {row['num_envs']:>6} envs "
        f"{row['env_steps_per_s']:>12,.0f} env-steps/s  compile {row['compile_s']:.1f}s {threads}"
    )


def _backend(row: dict) -> str:
    """The row's backend, with warp's graph mode where one was chosen."""
    mode = row.get("warp_graph_mode")
    return f"{row['backend']} ({mode} graphs)" if mode else row["backend"]


def print_table(rows: list[dict]) -> None:
    """Markdown table, with each MJX row's speed-up over C MuJoCo at the same blocks."""
    cpu = {r["blocks"]: r["env_steps_per_s"] for r in rows if r["backend"] == "mujoco-cpu"}
    print("\n| backend | device | blocks | envs | env-steps/s | x C MuJoCo | compile s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = r["env_steps_per_s"] / cpu[r["blocks"]] if r["blocks"] in cpu else float("nan")
        device = r["device"] + (f" ({r['threads']} threads)" if r["threads"] else "")
        print(
            f"| {_backend(r)} | {device} | {r['blocks']} | {r['num_envs']} | "
            f"{r['env_steps_per_s']:,.0f} | {ratio:.2f} | {r['compile_s']:.1f} |"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
