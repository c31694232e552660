"""Host-side run logging, called once per training chunk: metrics as JSON lines and
TensorBoard scalars under the run dir, and a progress bar."""

from __future__ import annotations

import json
import math
import pathlib
import sys

import tqdm
from tensorboardX import SummaryWriter

METRICS_FILE = "metrics.jsonl"


class RunLogger:
    def __init__(
        self,
        run_dir: pathlib.Path,
        total_steps: int,
        initial_steps: int = 0,
        progress: bool = True,
        resumed: bool = False,
    ):
        self.path = run_dir / METRICS_FILE
        self._file = self.path.open("a")
        # A resumed run hides TensorBoard events logged after its checkpoint.
        purge = initial_steps + 1 if resumed else None
        self._writer = SummaryWriter(str(run_dir / "tensorboard"), purge_step=purge)
        self._bar = tqdm.tqdm(
            total=total_steps,
            initial=initial_steps,
            unit="step",
            unit_scale=True,
            dynamic_ncols=True,
            disable=not progress,
        )

    def log(self, record: dict) -> None:
        """Append `record` (needs `env_steps`) to metrics.jsonl; numbers also go to
        TensorBoard, keyed by their name, against env steps."""
        self._file.write(json.dumps(record) + "\n")
        self._file.flush()
        for name, value in record.items():
            if isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value):
                self._writer.add_scalar(name, value, record["env_steps"])

    def progress(self, env_steps: int, stage: str, env_steps_per_s: float, success: float | None) -> None:
        self._bar.update(env_steps - self._bar.n)
        latest = "-" if success is None else f"{success:.0%}"
        self._bar.set_postfix_str(f"{stage} | {env_steps_per_s:,.0f} steps/s | success {latest}")

    def message(self, text: str) -> None:
        """A line on stderr above the progress bar (stdout stays for results)."""
        self._bar.write(text, file=sys.stderr)

    def close(self) -> None:
        self._bar.close()
        self._writer.close()
        self._file.close()


def require_run_dirs(run_dirs, *files: str) -> None:
    """ValueError naming the `run_dirs` argument unless every run dir holds metrics.jsonl
    (and `files`)."""
    if not run_dirs:
        raise ValueError("run_dirs: give at least one training run directory")
    for run_dir in run_dirs:
        for name in (METRICS_FILE, *files):
            if not (pathlib.Path(run_dir) / name).is_file():
                raise ValueError(f"run_dirs: no {name} in {run_dir}")


def read_metrics(run_dir: pathlib.Path) -> list[dict]:
    """The records of a run's metrics.jsonl, oldest first."""
    path = pathlib.Path(run_dir) / METRICS_FILE
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def truncate_metrics(run_dir: pathlib.Path, env_steps: int) -> None:
    """Drop the records logged after `env_steps` (work lost to a crash, redone after
    resuming from the checkpoint at that step)."""
    path = pathlib.Path(run_dir) / METRICS_FILE
    if not path.exists():
        return
    kept = [line for line in path.read_text().splitlines() if line.strip() and _step_of(line) <= env_steps]
    tmp = path.with_suffix(".tmp")
    tmp.write_text("".join(line + "\n" for line in kept))
    tmp.replace(path)  # atomic: a crash here leaves the old or the new file


def _step_of(line: str) -> int:
    try:
        return json.loads(line)["env_steps"]
    except (json.JSONDecodeError, KeyError):
        return 1 << 62  # a line cut short by a crash: drop it
