"""Scripted-expert success over many tasks: one `python -m stackjax.scripted` process
per case, several at once (compilation is CPU-bound, the rollouts are light), results
gathered into one JSON file with the device, versions, date and command.

  python benchmarks/scripted_success.py --episodes 200 --workers 6 \
      --out benchmarks/results/scripted_success_h100.json
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import os
import pathlib
import subprocess
import sys
from typing import Annotated

import tyro

from stackjax.cli import parse_or_exit, require_one_of, require_positive
from stackjax.config import IMPLS, PhysicsConfig, parse_cases
from stackjax.provenance import utc_now, write_rows

DEFAULT_CASES = (
    "pick_and_place:1",
    "pick_and_place:2",
    "tower:2",
    "tower:3",
    "tower:4",
    "tower:5",
    "tower:6",
    "tower:7",
    "tower:9",
    "multi_tower:6",
    "multi_tower:9",
    "pyramid:3",
    "pyramid:6",
    "pyramid:9",
)


@dataclasses.dataclass(frozen=True)
class Args:
    """Run the scripted expert on many tasks and gather its success rates."""

    cases: tuple[str, ...] = DEFAULT_CASES
    """TASK:BLOCKS pairs to run."""
    episodes: int = 200
    """Episodes per case (all in parallel envs)."""
    seed: int = 0
    """Random seed of every case."""
    workers: int = 4
    """Cases run at the same time."""
    impl: str = "jax"
    """MJX implementation: jax or warp."""
    physics: Annotated[PhysicsConfig, tyro.conf.OmitArgPrefixes] = PhysicsConfig()
    """The simulated scene of every case."""
    out: pathlib.Path | None = None
    """Write the gathered JSON here."""


def run_case(case: str, args: Args) -> dict:
    task, blocks = case.split(":")
    command = [sys.executable, "-m", "stackjax.scripted", "--task", task, "--blocks", blocks, "--impl", args.impl]
    command += ["--episodes", str(args.episodes), "--num-envs", str(args.episodes), "--seed", str(args.seed)]
    command += [*args.physics.as_flags(), "--json"]
    env = {**os.environ, "XLA_PYTHON_CLIENT_PREALLOCATE": "false"}  # share the GPU
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    try:  # the JSON is the last line: warp prints its kernel-loading log to stdout before it
        result = json.loads(done.stdout.strip().splitlines()[-1])
        if not isinstance(result, dict):
            raise ValueError("not a JSON object")
    except (IndexError, ValueError):  # JSONDecodeError is a ValueError
        return {"case": case, "error": (done.stderr or done.stdout).strip().splitlines()[-1:]}
    return {**result, "command": " ".join(["python", *command[1:]])}


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    with concurrent.futures.ThreadPoolExecutor(args.workers) as pool:
        rows = list(pool.map(lambda case: run_case(case, args), args.cases))
    stamp = utc_now()
    print("| task | blocks | episodes | success | blocks placed | device |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        row["date"] = stamp
        if "error" in row:
            print(f"| {row['case']} | error: {row['error']} |")
            continue
        print(
            f"| {row['task']} | {row['blocks']} | {row['episodes']} | {row['success_rate']:.1%} | "
            f"{row['mean_blocks_placed']:.2f} | {row['device']} |"
        )
    write_rows(rows, args.out)


def check(args: Args) -> None:
    parse_cases(args.cases)
    require_one_of("impl", args.impl, IMPLS)
    require_positive(args, "episodes", "workers")


if __name__ == "__main__":
    main(sys.argv[1:])
