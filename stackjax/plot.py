"""Learning curves of training runs: evaluation success vs env steps and vs
wall-clock, one line per run, stage switches marked, drawn to a PNG; the points go to
a CSV of the same name beside it.

  python -m stackjax.plot runs/sequential-renn-blocks6-seed0 --out curves.png
"""

from __future__ import annotations

import csv
import dataclasses
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import tyro  # noqa: E402

from stackjax.cli import parse_or_exit  # noqa: E402
from stackjax.logger import read_metrics, require_run_dirs  # noqa: E402


@dataclasses.dataclass(frozen=True)
class PlotArgs:
    """Draw evaluation success of training runs vs env steps and vs wall-clock."""

    run_dirs: tyro.conf.Positional[tuple[pathlib.Path, ...]]
    """Training run directories (each with a metrics.jsonl)."""
    out: pathlib.Path = pathlib.Path("curves.png")
    """PNG file to write."""


CSV_FIELDS = ("run", "stage", "stage_name", "env_steps", "wall_s", "success_rate", "mean_blocks_placed")


def save_figure(fig, path: pathlib.Path, dpi: int = 120) -> None:
    """Lay out, write (making its folder) and close a matplotlib figure."""
    fig.tight_layout()
    pathlib.Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def stage_switches(records: list[dict]) -> list[dict]:
    """The stage records where the stage changes: a resume writes one for the stage it
    goes on with, which is no switch."""
    stage = records[0]["stage"] if records else 0
    switches = []
    for r in records:
        if r["kind"] == "stage" and r["stage"] != stage:
            switches.append(r)
            stage = r["stage"]
    return switches


def run_labels(run_dirs: tuple[pathlib.Path, ...]) -> list[str]:
    """The fewest trailing path parts that tell the runs apart: runs named alike
    (`a/run`, `b/run`) take their parents' names too."""
    parts = [pathlib.Path(d).resolve().parts for d in run_dirs]
    for n in range(1, max(map(len, parts), default=0) + 1):
        labels = ["/".join(p[-n:]) for p in parts]
        if len(set(labels)) == len(labels):
            break
    return labels if parts else []


def plot_runs(run_dirs: tuple[pathlib.Path, ...], out: pathlib.Path) -> None:
    fig, (by_steps, by_time) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    rows = []
    for run_dir, label in zip(run_dirs, run_labels(run_dirs), strict=True):
        records = read_metrics(run_dir)
        evals = [r for r in records if r["kind"] == "eval"]
        rows += [
            {"run": label, "success_rate": r["eval/success_rate"],
             "mean_blocks_placed": r["eval/mean_blocks_placed"], **{k: r[k] for k in CSV_FIELDS[1:5]}}
            for r in evals
        ]  # fmt: skip
        steps = [r["env_steps"] for r in evals]
        minutes = [r["wall_s"] / 60 for r in evals]
        success = [r["eval/success_rate"] for r in evals]
        (line,) = by_steps.plot(steps, success, marker=".", label=label)
        by_time.plot(minutes, success, marker=".", color=line.get_color())
        for r in stage_switches(records):
            by_steps.axvline(r["env_steps"], color=line.get_color(), alpha=0.25, lw=1)
            by_time.axvline(r["wall_s"] / 60, color=line.get_color(), alpha=0.25, lw=1)
            by_steps.annotate(r["stage_name"], (r["env_steps"], 1.01), fontsize=7, rotation=90, va="bottom")
    by_steps.set(xlabel="env steps", ylabel="evaluation success", ylim=(0, 1.05))
    by_time.set(xlabel="wall-clock (minutes)")
    for ax in (by_steps, by_time):
        ax.grid(alpha=0.3)
    by_steps.legend(fontsize=8, loc="lower right")
    save_figure(fig, out)
    with out.with_suffix(".csv").open("w", newline="") as file:
        writer = csv.DictWriter(file, CSV_FIELDS)
        writer.writeheader()
        writer.writerows(rows)


def _check(args: PlotArgs) -> None:
    require_run_dirs(args.run_dirs)
    if args.out.suffix != ".png":
        raise ValueError(f"out must be a .png file; got {args.out}")


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(PlotArgs, argv, check=_check)
    plot_runs(args.run_dirs, args.out)
    print(args.out)


if __name__ == "__main__":
    main(sys.argv[1:])
