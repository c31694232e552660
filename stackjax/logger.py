"""Host-side run logging, called once per training chunk: metrics as JSON lines and
TensorBoard scalars under the run dir, and a progress bar."""

from __future__ import annotations

import json
import math
import pathlib

import tqdm
from tensorboardX import SummaryWriter

METRICS_FILE = "metrics.jsonl"


class RunLogger:
    def __init__(self, run_dir: pathlib.Path, total_steps: int, initial_steps: int = 0, progress: bool = True):
        self.path = run_dir / METRICS_FILE
        self._file = self.path.open("a")
        self._writer = SummaryWriter(str(run_dir / "tensorboard"))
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
        self._bar.write(text)

    def close(self) -> None:
        self._bar.close()
        self._writer.close()
        self._file.close()


def read_metrics(run_dir: pathlib.Path) -> list[dict]:
    """The records of a run's metrics.jsonl, oldest first."""
    path = pathlib.Path(run_dir) / METRICS_FILE
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
