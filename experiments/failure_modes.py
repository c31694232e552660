"""Failure modes of a trained policy (the paper's appendix): evaluate it on towers of 6
and 7 (or any TASK:BLOCKS cases), sort every failed episode into a mode
(`stackjax.failures`) and draw the fraction of each as a bar chart.

  python experiments/failure_modes.py --checkpoint checkpoints/tower6 --cases tower:6 tower:7 \
      --episodes 100 --out-dir experiments/results/failure_modes

Writes `failure_modes.json` (counts per case and every episode's mode, final and
highest placed count, with card, versions, date and command),
`failure_modes.csv` and `failure_modes.png` under --out-dir.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import pathlib
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

from stackjax.cli import exit_with_error, parse_or_exit, require_not_file, require_positive  # noqa: E402
from stackjax.config import Impl, parse_case, parse_cases  # noqa: E402
from stackjax.evaluate import load_policy, policy_env, run_episodes  # noqa: E402
from stackjax.failures import MODES, count_modes, episode_modes  # noqa: E402
from stackjax.plot import save_figure  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402


@dataclasses.dataclass(frozen=True)
class Args:
    """Sort a policy's failed evaluation episodes into the paper's failure modes."""

    checkpoint: pathlib.Path
    """A run dir, its checkpoints/ or one step of it."""
    cases: tuple[str, ...] = ("tower:6", "tower:7")
    """TASK:BLOCKS cases to evaluate."""
    episodes: int = 100
    """Episodes per case, run in parallel."""
    seed: int = 0
    """Random seed of the episodes."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp."""
    out_dir: pathlib.Path = pathlib.Path("experiments/results/failure_modes")
    """Where the JSON, CSV and PNG go."""


def run_case(checkpoint: pathlib.Path, case: str, episodes: int, seed: int, impl: str) -> dict:
    task, blocks = parse_case(case)
    sac, agent, trained = load_policy(checkpoint, blocks)
    env = policy_env(sac, trained, task, blocks, episodes, impl)
    result = run_episodes(env, sac, agent, episodes, seed, record=True)
    placed = np.asarray(result["placed"])  # [T, E] after each step
    modes = episode_modes(result)
    outcomes = [
        {"mode": mode, "placed_at_end": int(placed[-1, e]), "most_placed": int(placed[:, e].max())}
        for e, mode in enumerate(modes)
    ]
    return {"case": case, "episodes": episodes, "counts": count_modes(modes), "outcomes": outcomes}


def draw(rows: list[dict], checkpoint: pathlib.Path, path: pathlib.Path) -> None:
    """Grouped bars: the fraction of episodes in each failure mode, one colour per case."""
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.8 / len(rows)
    for i, row in enumerate(rows):
        fractions = [row["counts"][m] / row["episodes"] for m in MODES]
        ax.bar([x + i * width for x in range(len(MODES))], fractions, width, label=row["case"])
    ax.set_xticks([x + width * (len(rows) - 1) / 2 for x in range(len(MODES))])
    ax.set_xticklabels([m.replace("_", " ") for m in MODES], rotation=15, fontsize=8)
    ax.set(ylabel="fraction of episodes", title=f"failure modes of {checkpoint}")
    ax.legend(fontsize=8)
    save_figure(fig, path)


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    try:
        rows = [run_case(args.checkpoint, case, args.episodes, args.seed, args.impl) for case in args.cases]
    except ValueError as error:  # no checkpoint, or one that cannot read these blocks
        exit_with_error(str(error), {"checkpoint", "cases"})
    args.out_dir.mkdir(parents=True, exist_ok=True)
    record = {"checkpoint": str(args.checkpoint), "rows": rows, **stamp()}
    (args.out_dir / "failure_modes.json").write_text(json.dumps(record, indent=1) + "\n")
    with (args.out_dir / "failure_modes.csv").open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(["case", "episodes", "success", *MODES])
        for row in rows:
            writer.writerow([row["case"], row["episodes"], *(row["counts"][m] for m in ("success", *MODES))])
    draw(rows, args.checkpoint, args.out_dir / "failure_modes.png")
    for row in rows:
        print(json.dumps({k: v for k, v in row.items() if k != "outcomes"}))


def check(args: Args) -> None:
    parse_cases(args.cases)
    require_positive(args, "episodes")
    require_not_file("out_dir", args.out_dir)


if __name__ == "__main__":
    main(sys.argv[1:])
