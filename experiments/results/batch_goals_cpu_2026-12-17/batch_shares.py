"""Mean batch shares over the later half of each run's training records.

python experiments/results/batch_goals_cpu_2026-12-17/batch_shares.py RUN_DIR...
"""

import json
import pathlib
import sys

KEYS = ["train/batch_lifted_goals", "train/batch_placed", "train/batch_lifted_placed"]

for run in map(pathlib.Path, sys.argv[1:]):
    lines = (json.loads(line) for line in open(run / "metrics.jsonl"))
    records = [r for r in lines if r["kind"] == "train" and r.get(KEYS[0]) is not None]
    late = records[len(records) // 2 :]
    shares = " | ".join(f"{100 * sum(r[k] for r in late) / len(late):.1f} %" for k in KEYS)
    print(f"| {run.name} | {late[0]['env_steps']:,}–{late[-1]['env_steps']:,} | {shares} |")
