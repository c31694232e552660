"""Train PointReach through `stackjax.train.train`, resuming when the run dir holds a
checkpoint: the process the crash tests kill. Checkpoints every chunk.

  python tests/helpers/reach_train.py RUN_DIR TOTAL_STEPS
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import sys

from stackjax.checkpoint import saved_steps
from stackjax.config import AgentConfig, BufferConfig, TrainConfig
from stackjax.env.reach import PointReach
from stackjax.train import train

NUM_ENVS, CHUNK_STEPS = 8, 10


def tiny_config(run_dir: pathlib.Path, total_steps: int, resume: bool = False, **overrides) -> TrainConfig:
    """PointReach-sized training that evaluates and checkpoints after every chunk; the
    reliability tests share it, so the persistent compilation cache compiles it once."""
    config = TrainConfig(
        blocks=2,
        curriculum="direct",
        num_envs=NUM_ENVS,
        batch_size=32,
        updates_per_step=1,
        chunk_steps=CHUNK_STEPS,
        total_steps=total_steps,
        eval_every=NUM_ENVS * CHUNK_STEPS,
        eval_episodes=4,
        advance_threshold=1.0,
        stop_at_threshold=False,
        progress=False,
        run_dir=run_dir,
        resume=resume,
        agent=AgentConfig(mp_rounds=1),
        buffer=BufferConfig(capacity=NUM_ENVS * 50 * 4),
    )
    return dataclasses.replace(config, **overrides)


def reach_envs(stage):
    return PointReach(2), PointReach(2)


def main(run_dir: pathlib.Path, total_steps: int) -> None:
    resume = bool(saved_steps(run_dir / "checkpoints"))
    summary = train(tiny_config(run_dir, total_steps, resume), make_env=reach_envs)
    print(json.dumps(summary), flush=True)


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]), int(sys.argv[2]))
