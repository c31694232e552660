"""The persistent compilation cache (`stackjax.compile_cache`): one training command run
twice, each in a fresh process and run dir, the first with an empty cache and the second
reading what the first wrote. Prints and writes each stage's compile seconds and the
process's wall-clock, cold beside warm, with their ratios.

  python benchmarks/compile_cache.py --train-args="--preset smoke" \
      --out benchmarks/results/compile_cache_cpu.json
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys
import tempfile
import time

from stackjax.cli import parse_or_exit
from stackjax.provenance import utc_now, versions, write_rows

# The device, from the head line of the train log.
HEAD = re.compile(r"^stackjax: .* on (?P<device>[^;]+); versions ", re.M)


@dataclasses.dataclass(frozen=True)
class Args:
    """Time a training command's compilation with an empty cache, then a warm one."""

    train_args: str = "--preset smoke"
    """Flags of `python -m stackjax.train`, as one string; each process gets its own
    --run-dir and --no-progress."""
    out: pathlib.Path | None = None
    """JSON file for the row (None: print only)."""


def check(args: Args) -> None:
    for own in ("--run-dir", "--resume"):
        if own in shlex.split(args.train_args):
            raise ValueError(f"train_args must not set {own}: each process gets a fresh run dir")


def stage_compiles(run_dir: pathlib.Path) -> list[tuple[str, float]]:
    """(stage, compile seconds) of each compiled stage, from the run's `stage` records."""
    records = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    return [(r["stage_name"], r["compile_s"]) for r in records if r["kind"] == "stage"]


def stage_row(cold: tuple[str, float], warm: tuple[str, float]) -> dict:
    (stage, cold_s), (_, warm_s) = cold, warm
    return {"stage": stage, "cold_compile_s": round(cold_s, 1), "warm_compile_s": round(warm_s, 1),
            "warm_over_cold": round(warm_s / cold_s, 3)}  # fmt: skip


def run_once(train_args: str, cache_home: pathlib.Path, run_dir: pathlib.Path) -> tuple[str, list, float]:
    """One training process with its cache under `cache_home`: (device, its stages'
    compile seconds, its wall-clock seconds)."""
    env = dict(os.environ, XDG_CACHE_HOME=str(cache_home))
    env.pop("JAX_COMPILATION_CACHE_DIR", None)  # the user's (or the tests') would win
    command = [
        sys.executable,
        "-m",
        "stackjax.train",
        *shlex.split(train_args),
        "--run-dir",
        str(run_dir),
        "--no-progress",
    ]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    wall_s = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"error: {shlex.join(command)} exited {done.returncode}: {done.stderr[-2000:]}")
    head = HEAD.search(done.stderr)
    return (head["device"] if head else "unknown"), stage_compiles(run_dir), wall_s


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    with tempfile.TemporaryDirectory() as scratch:
        scratch = pathlib.Path(scratch)
        device, cold, cold_wall = run_once(args.train_args, scratch / "cache", scratch / "cold")
        _, warm, warm_wall = run_once(args.train_args, scratch / "cache", scratch / "warm")
    row = {
        "train_args": args.train_args,
        "device": device,
        "stages": [stage_row(c, w) for c, w in zip(cold, warm, strict=True)],
        "cold_wall_s": round(cold_wall, 1),
        "warm_wall_s": round(warm_wall, 1),
        "warm_over_cold_wall": round(warm_wall / cold_wall, 3),
        "date": utc_now(),
        "versions": versions(),
    }
    write_rows([row], args.out)
    print(f"{device}: python -m stackjax.train {args.train_args}")
    print("| stage | compile cold (s) | warm (s) | warm / cold |\n|---|---|---|---|")
    for s in row["stages"]:
        print(f"| {s['stage']} | {s['cold_compile_s']:.1f} | {s['warm_compile_s']} | {s['warm_over_cold']} |")
    print(f"| whole process (wall) | {cold_wall:.1f} | {warm_wall:.1f} | {row['warm_over_cold_wall']} |")


if __name__ == "__main__":
    main()
