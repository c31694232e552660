"""End to end through the command lines, on MJX: a smoke training run, then evaluation
of its checkpoint (zero-shot on more blocks) with an offscreen video."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import pathlib
import subprocess
import sys

import imageio.v2 as imageio
import numpy as np
import pytest

from stackjax.agent.sac import SAC
from stackjax.config import AgentConfig, PhysicsConfig
from stackjax.evaluate import choose_episode, policy_env, summarize
from stackjax.failures import MODES
from stackjax.logger import read_metrics
from stackjax.plot import run_labels, stage_switches

ROOT = pathlib.Path(__file__).resolve().parents[1]
ENV = {**os.environ, "JAX_PLATFORMS": "cpu", "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}


def run(module, *args):
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True, cwd=ROOT, env=ENV)


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    """`--preset smoke` for the pick-and-place stage: 8 envs, 400 env steps."""
    run_dir = tmp_path_factory.mktemp("smoke") / "run"
    done = run(
        "stackjax.train", "--preset", "smoke", "--blocks", "1", "--total-steps", "400", "--run-dir", str(run_dir)
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return run_dir, done


def test_smoke_training_run_writes_summary_metrics_and_checkpoint(smoke_run):
    run_dir, done = smoke_run
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    assert summary["env_steps"] == 400 and summary["stage"] == "pick_and_place-1"
    records = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    assert {r["kind"] for r in records} == {"stage", "train", "eval"}
    assert records[0]["compile_s"] > 0 and 0.0 <= records[-1]["eval/success_rate"] <= 1.0
    assert list((run_dir / "tensorboard").iterdir())
    assert (run_dir / "checkpoints" / "400").is_dir()
    assert "pick_and_place-1" in done.stderr  # the progress bar


def test_evaluate_zero_shot_with_video(smoke_run, tmp_path):
    run_dir, _ = smoke_run
    video = tmp_path / "tower2.mp4"
    done = run(
        "stackjax.evaluate", "--run-dir", str(run_dir), "--task", "tower", "--blocks", "2",
        "--episodes", "3", "--json", "--video", str(video), "--video-of", "failed",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout)
    assert {"task", "blocks", "episodes", "success_rate", "mean_blocks_placed"} <= set(result)
    assert result["blocks"] == 2 and result["trained_blocks"] == 1 and result["episodes"] == 3
    assert 0.0 <= result["success_rate"] <= 1.0 and 0.0 <= result["mean_blocks_placed"] <= 2.0
    assert result["success_rate"] < 1 and result["video_outcome"] in MODES  # the first failed episode
    assert result["video_episode"] in range(3)
    frames = np.stack([frame for frame in imageio.get_reader(video)])  # list() would ask its len: inf
    assert len(frames) == result["video_frames"] == 100  # one 2-block episode
    assert frames.std() > 10 and frames.mean() > 5  # not blank
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 0.5  # the gripper moved


def test_choose_episode_picks_the_first_that_fits():
    modes = ["success", "other", "off_table_during_stacking", "other"]
    assert choose_episode(modes, "first") == 0
    assert choose_episode(modes, "failed") == 1
    assert choose_episode(modes, "off_table_during_stacking") == 2
    assert choose_episode(modes, "no_time_after_topple") is None
    assert choose_episode(["success"], "failed") is None


def test_plot_draws_the_learning_curve(smoke_run, tmp_path):
    run_dir, _ = smoke_run
    out = tmp_path / "curves.png"
    done = run("stackjax.plot", str(run_dir), "--out", str(out))
    assert done.returncode == 0, done.stderr[-2000:]
    image = imageio.imread(out)
    assert image.shape[0] > 200 and image.shape[1] > 400 and image.std() > 5
    # the CSV beside it holds every evaluation of the run, in order
    evals = [r for r in read_metrics(run_dir) if r["kind"] == "eval"]
    with out.with_suffix(".csv").open() as file:
        rows = list(csv.DictReader(file))
    assert [int(r["env_steps"]) for r in rows] == [r["env_steps"] for r in evals]
    assert [float(r["success_rate"]) for r in rows] == [r["eval/success_rate"] for r in evals]


def test_plot_marks_stage_switches_and_not_resumes():
    records = [
        {"kind": "stage", "stage": 0, "env_steps": 0},
        {"kind": "eval", "stage": 0, "env_steps": 100},
        {"kind": "stage", "stage": 1, "env_steps": 200},  # the curriculum advances
        {"kind": "stage", "stage": 1, "env_steps": 300},  # a resume in the same stage
        {"kind": "stage", "stage": 2, "env_steps": 400},
    ]
    assert [r["env_steps"] for r in stage_switches(records)] == [200, 400]
    # a cut-down metrics file starting mid-stage: its first resume is no switch either
    assert [r["env_steps"] for r in stage_switches(records[3:])] == [400]
    assert stage_switches([]) == []


def test_plot_labels_runs_named_alike_by_their_parents(tmp_path):
    dirs = tuple(tmp_path / p for p in ("x/now/run", "x/old/run", "y/run"))
    assert run_labels(dirs) == ["now/run", "old/run", "y/run"]
    assert run_labels((tmp_path / "a", tmp_path / "b")) == ["a", "b"]
    assert run_labels(()) == []


def test_summary_splits_success_by_whether_a_goal_is_lifted():
    result = {
        "success": np.array([True, True, False, True, False]),
        "blocks_placed": np.array([1, 1, 0, 1, 0]),
        "lifted_goal": np.array([False, False, True, True, True]),
        "high_goal": np.array([False, False, True, False, True]),  # episode 3's goal is pushable
    }
    summary = summarize(result)
    assert summary["success_rate"] == 0.6 and summary["mean_blocks_placed"] == 0.6
    assert summary["success_table_goals"] == 1.0 and summary["success_lifted_goals"] == 1 / 3
    assert summary["success_high_goals"] == 0.0
    only_lifted = summarize({k: v[2:] for k, v in result.items()})
    assert "success_table_goals" not in only_lifted and only_lifted["success_lifted_goals"] == 1 / 3
    assert "success_high_goals" not in summarize({k: v[:2] for k, v in result.items()})


def test_policy_env_plays_in_the_physics_the_policy_was_trained_with():
    sac = SAC(AgentConfig(), 2)
    trained = {"physics": {**dataclasses.asdict(PhysicsConfig()), "finger_ramp": 0.05, "block_mass": 0.3}}
    env = policy_env(sac, trained, "tower", 2, episodes=3)
    assert env.config.physics == PhysicsConfig(finger_ramp=0.05, block_mass=0.3)
    assert env.config.max_blocks == 2 and env.config.task == "tower"
    assert policy_env(sac, {}, "tower", 2, episodes=3).config.physics == PhysicsConfig()  # runs before it was recorded
    with pytest.raises(ValueError, match=r"^checkpoint: its physics does not build here"):
        policy_env(sac, {"physics": {"gravity": 1.0}}, "tower", 2, episodes=3)
