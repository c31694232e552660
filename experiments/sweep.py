"""Several training settings side by side on one GPU, for the same wall-clock: each
run is a `python -m stackjax.train` process with its share of the card's memory and
`--max-minutes`, and the sweep ends with one table and one figure of all of them.
This is how the learning experiments of `experiments/results/LOG.md` are run: a lease
of a GPU is short, and several small runs learn more from it than one.

  python experiments/sweep.py --minutes 8 --out-dir runs/sweep-ratio \
      --common="--blocks 1 --advance-threshold 0.95" \
      --runs "envs1024-ups16: --num-envs 1024 --updates-per-step 16" \
             "envs2048-ups8: --num-envs 2048 --updates-per-step 8"

Each run's files are in `--out-dir/NAME/` (its log in `train.log`). With
`--resume-from RUN_DIR` every run's directory starts as a copy of that run (its
checkpoints and metrics) and the run goes on from its newest checkpoint with `--resume`:
several ways to continue one policy, side by side. The sweep writes
`sweep.json` (each run's flags, env steps, best and last evaluation, with card,
versions, date and command), `sweep.md` (the same as a table) and `curves.png` /
`curves.csv` (`stackjax.plot`). Runs sharing a card each get less than a whole GPU:
their wall-clock figures are upper bounds for a run alone.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import shlex
import shutil
import statistics
import subprocess
import sys

from stackjax.checkpoint import newest_step
from stackjax.cli import parse_or_exit, require_not_file, require_positive
from stackjax.logger import read_metrics
from stackjax.plot import plot_runs
from stackjax.provenance import stamp

MEMORY_SHARE = 0.9  # of the card's memory, split evenly between the runs
RESUME_FILES = ("metrics.jsonl", "config.json")  # copied with the checkpoints by --resume-from
TRAIN_COMMAND = (sys.executable, "-m", "stackjax.train")  # each run's process, its flags after


@dataclasses.dataclass(frozen=True)
class Args:
    """Run several training settings at once on one device and tabulate them."""

    runs: tuple[str, ...]
    """Runs as "NAME: FLAGS", FLAGS being `stackjax.train` flags."""
    common: str = ""
    """Flags every run gets, before its own (write --common="--blocks 1 ...")."""
    minutes: float = 8.0
    """Wall-clock of every run (its --max-minutes)."""
    out_dir: pathlib.Path = pathlib.Path("runs/sweep")
    """Parent of the runs' directories, and where the summary goes."""
    resume_from: pathlib.Path | None = None
    """A run directory every run continues: each run's directory starts with a copy of
    its checkpoints, metrics and config, and the run gets --resume (flags that change the
    agent's shapes are refused; the PRNG key comes from the checkpoint, so --seed does not
    change a resumed run). The table then counts only evaluations after that checkpoint."""


def parse_run(run: str) -> tuple[str, list[str]]:
    name, sep, flags = run.partition(":")
    name = name.strip()
    if not sep or not name or not name.replace("-", "").replace("_", "").isalnum():
        raise ValueError(f'runs takes "NAME: FLAGS" with a NAME of letters, digits, - and _; got {run!r}')
    return name, shlex.split(flags)


def launch(name: str, flags: list[str], args: Args, count: int) -> subprocess.Popen:
    run_dir = args.out_dir / name
    command = [*TRAIN_COMMAND, *shlex.split(args.common), *flags]
    run_dir.mkdir(parents=True, exist_ok=True)
    if args.resume_from is not None:
        shutil.copytree(args.resume_from / "checkpoints", run_dir / "checkpoints")
        for file in RESUME_FILES:
            shutil.copy2(args.resume_from / file, run_dir / file)
        command.append("--resume")
    command += ["--max-minutes", str(args.minutes), "--run-dir", str(run_dir), "--no-progress"]
    env = {**os.environ, "XLA_PYTHON_CLIENT_MEM_FRACTION": f"{MEMORY_SHARE / count:.3f}"}
    log = (run_dir / "train.log").open("w")
    return subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)


def summarise(name: str, flags: list[str], run_dir: pathlib.Path, returncode: int, after: int = 0) -> dict:
    """One table row; only evaluations and speeds after env step `after` (where a resume
    began) count."""
    records = read_metrics(run_dir) if (run_dir / "metrics.jsonl").exists() else []
    evals = [r for r in records if r["kind"] == "eval" and r["env_steps"] > after]
    best = max(evals, key=lambda r: r["eval/success_rate"], default=None)
    trains = [r for r in records if r["kind"] == "train"]
    speeds = [r["env_steps_per_s"] for r in trains if r["env_steps"] > after]
    return {
        "name": name,
        "flags": " ".join(flags),
        "returncode": returncode,
        "env_steps": trains[-1]["env_steps"] if trains else 0,
        "stage": trains[-1]["stage_name"] if trains else None,
        "median_env_steps_per_s": round(statistics.median(speeds)) if speeds else None,
        "best_success": best["eval/success_rate"] if best else None,
        "best_at_env_steps": best["env_steps"] if best else None,
        "best_at_minutes": round(best["wall_s"] / 60, 2) if best else None,
        "last_success": evals[-1]["eval/success_rate"] if evals else None,
    }


def markdown(rows: list[dict]) -> str:
    lines = [
        "| run | flags | env steps | env-steps/s (median) | best success (env steps, min) | last success | exit |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        best = "—" if r["best_success"] is None else (
            f"{r['best_success']:.0%} ({r['best_at_env_steps'] / 1e6:.1f}M, {r['best_at_minutes']:.1f})"
        )  # fmt: skip
        last = "—" if r["last_success"] is None else f"{r['last_success']:.0%}"
        speed = "—" if r["median_env_steps_per_s"] is None else f"{r['median_env_steps_per_s']:,}"
        lines.append(
            f"| {r['name']} | `{r['flags']}` | {r['env_steps']:,} | {speed} | {best} | {last} | {r['returncode']} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    runs = [parse_run(run) for run in args.runs]
    processes = [launch(name, flags, args, len(runs)) for name, flags in runs]
    codes = [process.wait() for process in processes]
    after = newest_step(args.resume_from / "checkpoints") if args.resume_from is not None else 0
    rows = [
        summarise(name, flags, args.out_dir / name, code, after)
        for (name, flags), code in zip(runs, codes, strict=True)
    ]
    table = markdown(rows)
    (args.out_dir / "sweep.md").write_text(table)
    record = {"common": args.common, "minutes": args.minutes, "runs": rows, **stamp()}
    if args.resume_from is not None:
        record |= {"resume_from": str(args.resume_from), "resumed_at_env_steps": after}
    (args.out_dir / "sweep.json").write_text(json.dumps(record, indent=1) + "\n")
    with_metrics = tuple(args.out_dir / r["name"] for r in rows if r["env_steps"])
    if with_metrics:
        plot_runs(with_metrics, args.out_dir / "curves.png")
    print(table, end="")
    if any(codes):
        print(f"error: {sum(c != 0 for c in codes)} of {len(codes)} runs failed; see their train.log", file=sys.stderr)
        raise SystemExit(1)


def check(args: Args) -> None:
    if not args.runs:
        raise ValueError("runs: give at least one NAME: FLAGS run")
    names = [parse_run(run)[0] for run in args.runs]
    if len(set(names)) != len(names):
        raise ValueError(f"runs: names must differ; got {names}")
    require_positive(args, "minutes")
    require_not_file("out_dir", args.out_dir)
    if args.resume_from is not None:
        if newest_step(args.resume_from / "checkpoints") is None or not all(
            (args.resume_from / f).is_file() for f in RESUME_FILES
        ):
            raise ValueError(f"resume_from: no checkpoints, {' or '.join(RESUME_FILES)} in {args.resume_from}")
        if args.out_dir.resolve().is_relative_to(args.resume_from.resolve()):
            raise ValueError(f"out_dir must lie outside resume_from ({args.resume_from})")
        taken = [name for name in names if (args.out_dir / name).exists()]
        if taken:
            raise ValueError(f"resume_from copies into new run directories; {args.out_dir / taken[0]} exists")


if __name__ == "__main__":
    main(sys.argv[1:])
