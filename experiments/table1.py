"""Table I and the message-passing ablation: success and env steps at towers 4, 5
and 6, over seeds, for 3 rounds vs 1, beside the paper's numbers, from the metrics of
sequential-curriculum training runs.

  python -m stackjax.train --blocks 6 --seed S --run-dir runs/table1/renn3-seed$S                 # S = 0, 1, 2
  python -m stackjax.train --blocks 6 --seed S --mp-rounds 1 --run-dir runs/table1/renn1-seed$S
  python experiments/table1.py runs/table1/* --out-dir experiments/results/table1

For each run and tower, the figure is the run's last evaluation in that stage (the
one that ended it, once it passed the threshold) and the env steps it had taken then.
Writes `table1.md`, `table1.csv` and `table1.json` under --out-dir and prints the table.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import pathlib
import sys

import numpy as np
import tyro

from stackjax.cli import parse_or_exit, require_not_file
from stackjax.logger import read_metrics, require_run_dirs
from stackjax.provenance import stamp

# SPEC section 7: success (mean, std over seeds) and env steps, per message-passing rounds.
PAPER = {
    3: {4: (0.93, 0.04, 23e6), 5: (0.84, 0.06, 27e6), 6: (0.75, 0.04, 30e6)},
    1: {4: (0.90, None, 23e6), 5: (0.77, None, 26e6), 6: (0.40, None, 55e6)},
}


@dataclasses.dataclass(frozen=True)
class Args:
    """Tabulate tower success and env steps over seeds, by message-passing rounds."""

    run_dirs: tyro.conf.Positional[tuple[pathlib.Path, ...]]
    """Training run directories (each with metrics.jsonl and config.json)."""
    towers: tuple[int, ...] = (4, 5, 6)
    """Tower stages to report."""
    out_dir: pathlib.Path = pathlib.Path("experiments/results/table1")
    """Where the markdown, CSV and JSON go."""


def stage_results(run_dir: pathlib.Path, towers: tuple[int, ...]) -> list[dict]:
    """One row per tower the run reached: its last evaluation in that stage."""
    config = json.loads((run_dir / "config.json").read_text())
    evals = [r for r in read_metrics(run_dir) if r["kind"] == "eval"]
    rows = []
    for n in towers:
        in_stage = [r for r in evals if r["stage_name"] == f"tower-{n}"]
        if in_stage:
            last = in_stage[-1]
            rows.append({"run": run_dir.name, "mp_rounds": config["agent"]["mp_rounds"], "seed": config["seed"],
                         "tower": n, "success": last["eval/success_rate"], "env_steps": last["env_steps"]})  # fmt: skip
    return rows


def summarise(rows: list[dict], towers: tuple[int, ...]) -> list[dict]:
    """Mean and std over seeds of each (rounds, tower) cell."""
    cells = []
    for rounds in sorted({r["mp_rounds"] for r in rows}, reverse=True):
        for n in towers:
            runs = [r for r in rows if r["mp_rounds"] == rounds and r["tower"] == n]
            if runs:
                success = np.array([r["success"] for r in runs])
                steps = np.array([r["env_steps"] for r in runs])
                cells.append({"mp_rounds": rounds, "tower": n, "seeds": len(runs),
                              "success_mean": float(success.mean()), "success_std": float(success.std()),
                              "env_steps_mean": float(steps.mean())})  # fmt: skip
    return cells


def markdown(cells: list[dict], towers: tuple[int, ...]) -> str:
    lines = ["| | " + " | ".join(f"tower {n}" for n in towers) + " |", "|---|" + "---|" * len(towers)]
    for rounds, paper in PAPER.items():
        entries = [_cell(*paper[n]) if n in paper else "—" for n in towers]
        lines.append(f"| paper, {_rounds(rounds)} | " + " | ".join(entries) + " |")
    for rounds in sorted({c["mp_rounds"] for c in cells}, reverse=True):
        found = {c["tower"]: c for c in cells if c["mp_rounds"] == rounds}
        seeds = max(c["seeds"] for c in found.values())
        entries = [_measured(found[n]) if n in found else "not reached" for n in towers]
        label = f"stackjax, {_rounds(rounds)} ({seeds} seed{'s' * (seeds > 1)})"
        lines.append(f"| {label} | " + " | ".join(entries) + " |")
    return "\n".join(lines) + "\n"


def _rounds(rounds: int) -> str:
    return f"{rounds} round{'s' * (rounds > 1)}"


def _measured(cell: dict) -> str:
    std = cell["success_std"] if cell["seeds"] > 1 else None
    return _cell(cell["success_mean"], std, cell["env_steps_mean"])


def _cell(mean: float, std: float | None, steps: float) -> str:
    spread = f" ± {100 * std:.0f}" if std is not None else ""
    return f"{100 * mean:.0f} %{spread} ({steps / 1e6:.1f}M)"


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    rows = [row for run_dir in args.run_dirs for row in stage_results(run_dir, args.towers)]
    cells = summarise(rows, args.towers)
    table = markdown(cells, args.towers)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "table1.md").write_text(table)
    with (args.out_dir / "table1.csv").open("w", newline="") as file:
        writer = csv.DictWriter(file, ("run", "mp_rounds", "seed", "tower", "success", "env_steps"))
        writer.writeheader()
        writer.writerows(rows)
    record = {"runs": rows, "cells": cells, **stamp()}
    (args.out_dir / "table1.json").write_text(json.dumps(record, indent=1) + "\n")
    print(table, end="")


def check(args: Args) -> None:
    require_run_dirs(args.run_dirs, "config.json")
    require_not_file("out_dir", args.out_dir)


if __name__ == "__main__":
    main(sys.argv[1:])
