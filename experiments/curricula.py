"""Curricula x architectures (the paper's Fig. 2): blocks stacked per episode against
env steps for ReNN and MLP under the direct, uniform and sequential curricula, the
mean over seeds with the seeds' range shaded. One training run is one cell of the grid:

  python -m stackjax.train --blocks 6 --curriculum uniform --arch mlp --seed 0 \
      --run-dir runs/curricula/uniform-mlp-seed0
  python experiments/curricula.py runs/curricula/* --out-dir experiments/results/curricula

"Blocks stacked" is `train/mean_blocks_placed`: blocks within reach of their goals at
the end of the training episodes of each chunk, on the stage being trained (the
sequential curriculum's stages grow from 1 block to N). Writes `curricula.png`,
`curricula.csv` (every run's series) and `curricula.json` under --out-dir.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import pathlib
import sys

import matplotlib
import numpy as np
import tyro

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

from stackjax.cli import parse_or_exit, require_not_file  # noqa: E402
from stackjax.logger import read_metrics, require_run_dirs  # noqa: E402
from stackjax.plot import save_figure  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402

GRID_POINTS = 200  # env-step grid the seeds of a cell are averaged on


@dataclasses.dataclass(frozen=True)
class Args:
    """Draw blocks stacked vs env steps for each curriculum and architecture."""

    run_dirs: tyro.conf.Positional[tuple[pathlib.Path, ...]]
    """Training run directories (each with metrics.jsonl and config.json)."""
    out_dir: pathlib.Path = pathlib.Path("experiments/results/curricula")
    """Where the PNG, CSV and JSON go."""


def series(run_dir: pathlib.Path) -> tuple[str, np.ndarray, np.ndarray]:
    """(cell name "curriculum / arch", env steps [C], blocks stacked [C]) of one run's chunks."""
    config = json.loads((run_dir / "config.json").read_text())
    chunks = [r for r in read_metrics(run_dir) if r["kind"] == "train" and r["train/mean_blocks_placed"] is not None]
    steps = np.array([r["env_steps"] for r in chunks], float)
    stacked = np.array([r["train/mean_blocks_placed"] for r in chunks], float)
    return f"{config['curriculum']} / {config['agent']['arch']}", steps, stacked


def cell_curves(runs: list[tuple[str, np.ndarray, np.ndarray]]) -> dict[str, dict]:
    """Per cell: a common env-step grid up to its shortest run, and the seeds' mean,
    min and max of blocks stacked on it (linear interpolation)."""
    cells = {}
    for name in sorted({name for name, _, _ in runs}):
        members = [(s, b) for n, s, b in runs if n == name and len(s)]
        if not members:
            continue
        grid = np.linspace(max(s[0] for s, _ in members), min(s[-1] for s, _ in members), GRID_POINTS)
        values = np.stack([np.interp(grid, s, b) for s, b in members])  # [seeds, G]
        cells[name] = {"steps": grid, "mean": values.mean(0), "min": values.min(0), "max": values.max(0),
                       "seeds": len(members)}  # fmt: skip
    return cells


def draw(cells: dict[str, dict], path: pathlib.Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, c in cells.items():
        (line,) = ax.plot(c["steps"], c["mean"], label=f"{name} ({c['seeds']} seed{'s' * (c['seeds'] > 1)})")
        ax.fill_between(c["steps"], c["min"], c["max"], color=line.get_color(), alpha=0.2)
    ax.set(xlabel="env steps", ylabel="blocks stacked per episode", title="curricula x architectures")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    runs = [series(run_dir) for run_dir in args.run_dirs]
    cells = cell_curves(runs)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    draw(cells, args.out_dir / "curricula.png")
    with (args.out_dir / "curricula.csv").open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["run", "cell", "env_steps", "blocks_stacked"])
        for run_dir, (name, steps, stacked) in zip(args.run_dirs, runs, strict=True):
            writer.writerows([run_dir.name, name, int(s), b] for s, b in zip(steps, stacked, strict=True))
    summary = {name: {"seeds": c["seeds"], "final_mean": float(c["mean"][-1])} for name, c in cells.items()}
    (args.out_dir / "curricula.json").write_text(json.dumps({"cells": summary, **stamp()}, indent=1) + "\n")
    print(json.dumps(summary))


def check(args: Args) -> None:
    require_run_dirs(args.run_dirs, "config.json")
    require_not_file("out_dir", args.out_dir)


if __name__ == "__main__":
    main(sys.argv[1:])
