"""Zero-shot generalisation (the paper's Fig. 3): policies trained on towers of N
blocks, evaluated without further training on taller towers, several towers (2 towers
from 3 to 5 blocks, 3 from 6 on) and pyramids, up to 9 blocks. A ReNN reads any number
of blocks; an MLP only as many as it was trained on (those cells stay empty).

  python experiments/zero_shot.py checkpoints/tower4 checkpoints/tower5 checkpoints/tower6 \
      --episodes 100 --out-dir experiments/results/zero_shot

Writes `zero_shot.csv` (one row per policy and case), `zero_shot.json` (the same, with
card, versions, date and command) and `zero_shot.png` (a heatmap of success) under
--out-dir, after every cell. The same command run again goes on where a run cut short
stopped: cells already in --out-dir's JSON (same policy, case, episodes, seed) are kept.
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

from stackjax.cli import exit_with_error, parse_or_exit, require_not_file, require_positive  # noqa: E402
from stackjax.config import TASKS, Impl, parse_cases  # noqa: E402
from stackjax.evaluate import checkpoint_progress, load_policy, policy_env, run_episodes, summarize  # noqa: E402
from stackjax.plot import save_figure  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402

DEFAULT_CASES = (
    *(f"tower:{n}" for n in range(2, 10)),
    *(f"multi_tower:{n}" for n in (4, 6, 9)),
    *(f"pyramid:{n}" for n in (3, 6, 9)),
)


@dataclasses.dataclass(frozen=True)
class Args:
    """Evaluate trained policies zero-shot on other tasks and block counts."""

    checkpoints: tyro.conf.Positional[tuple[pathlib.Path, ...]]
    """Run dirs or checkpoints of the policies (e.g. one per curriculum stage)."""
    cases: tuple[str, ...] = DEFAULT_CASES
    """TASK:BLOCKS cases to evaluate every policy on."""
    episodes: int = 100
    """Episodes per policy and case, run in parallel."""
    seed: int = 0
    """Random seed of the episodes."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp."""
    out_dir: pathlib.Path = pathlib.Path("experiments/results/zero_shot")
    """Where the CSV, JSON and PNG go."""


def evaluate_grid(args: Args, rows: list[dict]) -> list[dict]:
    """Every policy on every case, in order; a cell already in `rows` (same policy,
    case, episodes and seed) is kept, not played again. The outputs are rewritten after
    each new cell, so a run cut short keeps what it measured."""
    done = {cell_key(r) for r in rows}
    for checkpoint in args.checkpoints:
        for task, blocks in parse_cases(args.cases):
            cell = {
                "policy": str(checkpoint),
                "task": task,
                "blocks": blocks,
                "episodes": args.episodes,
                "seed": args.seed,
            }
            if cell_key(cell) in done:
                continue
            try:
                sac, agent, trained = load_policy(checkpoint, blocks)
            except ValueError as error:
                if "reads at most" not in str(error):
                    raise  # a missing or unreadable checkpoint: stop
                continue  # an MLP asked for more blocks than it has slots: no cell
            env = policy_env(sac, trained, task, blocks, args.episodes, args.impl)
            result = summarize(run_episodes(env, sac, agent, args.episodes, args.seed))
            progress = checkpoint_progress(checkpoint)
            trained_on = {
                "trained": stage_name(trained),
                "last_stage_passed": progress["last_stage_passed"],
                "checkpoint_env_steps": progress["env_steps"],
            }
            rows.append({**cell, **trained_on, **result})
            print(json.dumps(rows[-1]), flush=True)
            write_outputs(rows, args)
    return rows


def cell_key(row: dict) -> tuple:
    return row["policy"], row["task"], row["blocks"], row["episodes"], row.get("seed")


def earlier_rows(out_dir: pathlib.Path) -> list[dict]:
    """The rows of an earlier run into the same --out-dir (none if it has no JSON)."""
    path = out_dir / "zero_shot.json"
    return json.loads(path.read_text())["rows"] if path.exists() else []


def write_outputs(rows: list[dict], args: Args) -> None:
    """The CSV and the JSON (with card, versions, date and command) of every row so far,
    in the order played, and their heatmap: cases by task and block count (whatever
    order the invocations asked for them in), policies in the order of the rows."""
    args.out_dir.mkdir(parents=True, exist_ok=True)
    # both goal-split columns always, blank where a case has no such episodes
    split = ("success_table_goals", "success_lifted_goals")
    fields = list(dict.fromkeys([*(key for row in rows for key in row if key not in split), *split]))
    with (args.out_dir / "zero_shot.csv").open("w", newline="") as file:
        writer = csv.DictWriter(file, fields, restval="")
        writer.writeheader()
        writer.writerows(rows)
    record = {"rows": rows, **stamp()}
    (args.out_dir / "zero_shot.json").write_text(json.dumps(record, indent=1) + "\n")
    cases = heatmap_columns(rows, args.cases)
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    draw(rows, cases, policies, args.out_dir / "zero_shot.png")


def heatmap_columns(rows: list[dict], cases: tuple[str, ...]) -> list[str]:
    """The TASK:BLOCKS cases of `rows` and `cases`, by task (as in TASKS), then block count."""
    played = {(r["task"], r["blocks"]) for r in rows} | set(parse_cases(cases))
    return [f"{task}:{blocks}" for task, blocks in sorted(played, key=lambda c: (TASKS.index(c[0]), c[1]))]


def stage_name(trained: dict) -> str:
    """The run a checkpoint comes from: its curriculum, architecture and final block
    count (how far it got is `checkpoint_progress`)."""
    return f"{trained['curriculum']}-{trained['agent']['arch']}-{trained['blocks']}"


def draw(rows: list[dict], cases: list[str], policies: list[str], path: pathlib.Path) -> None:
    """Success heatmap: a row per policy, a column per case; blank where not evaluated."""
    grid = np.full((len(policies), len(cases)), np.nan)
    for r in rows:
        grid[policies.index(r["policy"]), cases.index(f"{r['task']}:{r['blocks']}")] = r["success_rate"]
    fig, ax = plt.subplots(figsize=(1 + 0.7 * len(cases), 1.5 + 0.5 * len(policies)))
    image = ax.imshow(grid, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    for (i, j), value in np.ndenumerate(grid):
        if not np.isnan(value):
            ax.text(j, i, f"{value:.0%}", ha="center", va="center", fontsize=7, color="w" if value < 0.6 else "k")
    ax.set_xticks(range(len(cases)), [c.replace("multi_tower", "towers").replace(":", " ") for c in cases])
    ax.set_yticks(range(len(policies)), [pathlib.Path(p).name for p in policies])
    ax.tick_params(axis="x", labelrotation=45, labelsize=7)
    ax.tick_params(axis="y", labelsize=7)
    fig.colorbar(image, ax=ax, label="success")
    ax.set_title("zero-shot success", fontsize=9)
    save_figure(fig, path)


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    try:
        evaluate_grid(args, earlier_rows(args.out_dir))
    except ValueError as error:
        exit_with_error(str(error), {"checkpoints", "cases"})


def check(args: Args) -> None:
    if not args.checkpoints:
        raise ValueError("checkpoints: give at least one run dir or checkpoint")
    parse_cases(args.cases)
    require_positive(args, "episodes")
    require_not_file("out_dir", args.out_dir)


if __name__ == "__main__":
    main(sys.argv[1:])
