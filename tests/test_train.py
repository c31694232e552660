"""The training loop: one compiled chunk without host callbacks or retracing, learning
PointReach from sparse rewards through SAC + HER, curriculum stages carrying the
agent, checkpoints, resume and SIGTERM, and the train CLI's bad-input exits."""

from __future__ import annotations

import dataclasses
import json
import os
import re
import signal
import threading
import time

import chex
import jax
import numpy as np
import pytest

from stackjax import train as train_lib
from stackjax.checkpoint import Checkpointer
from stackjax.config import AgentConfig, BufferConfig, TrainConfig
from stackjax.curriculum import make_stages
from stackjax.env.reach import PointReach
from stackjax.logger import read_metrics

SLOTS = 2


def reach_config(tmp_path, **overrides) -> TrainConfig:
    base = TrainConfig(
        blocks=SLOTS,
        curriculum="direct",
        num_envs=32,
        batch_size=256,
        updates_per_step=2,
        chunk_steps=50,
        total_steps=32 * 50 * 60,
        eval_every=32 * 50 * 5,
        eval_episodes=64,
        advance_threshold=0.8,
        progress=False,
        run_dir=tmp_path / "run",
        agent=AgentConfig(tau=0.01),
        buffer=BufferConfig(capacity=32 * 50 * 20),
    )
    return dataclasses.replace(base, **overrides)


def reach_envs(stage):
    return PointReach(SLOTS), PointReach(SLOTS)


def test_chunk_is_one_program_without_host_callbacks_or_retracing(tmp_path):
    config = reach_config(tmp_path, num_envs=4, batch_size=16, chunk_steps=60, buffer=BufferConfig(capacity=2000))
    stage = make_stages(config)[0]
    trainer = train_lib.make_train(config, stage, *reach_envs(stage))
    agent = train_lib.SAC(config.agent, SLOTS).init(jax.random.key(0))
    state = trainer.init(jax.random.key(1), agent)
    lowered = jax.jit(trainer.train_chunk, donate_argnums=0).lower(state)
    program = lowered.as_text()
    assert "stablehlo.while" in program  # the chunk is a scan, not unrolled Python
    # no host round-trips: no custom call into Python (jax.debug / pure_callback / io_callback)
    targets = re.findall(r"custom_call @(\w+)", program)
    targets += re.findall(r'custom_call_target="([^"]+)"', lowered.compile().as_text())
    assert not [t for t in targets if "callback" in t.lower() or "python" in t.lower()], targets

    chunk = jax.jit(chex.assert_max_traces(trainer.train_chunk, n=1), donate_argnums=0)
    for _ in range(3):  # raises if the chunk is traced a second time
        previous = state
        state, metrics = chunk(state)
        assert previous.buffer.blocks.is_deleted()  # donated: updated in place
    # 4 envs x 50 steps finish an episode inside the first 60-step chunk: updates ran
    assert int(metrics["updates"]) == 60 * config.updates_per_step
    assert int(metrics["episodes"]) == 4 and np.isfinite(float(metrics["critic_loss"]))


def test_training_learns_point_reach(tmp_path):
    """Sparse -1 / 0 rewards; a random policy reaches ~3 % of goals. SAC + HER through
    the training loop must pass 80 % evaluation success within 60 episodes per env,
    and then stop."""
    summary = train_lib.train(reach_config(tmp_path), make_env=reach_envs)
    assert summary["done"] and summary["last_success"] >= 0.8, summary
    assert summary["env_steps"] < 32 * 50 * 60
    records = read_metrics(tmp_path / "run")
    evals = [r for r in records if r["kind"] == "eval"]
    assert evals[0]["eval/success_rate"] < 0.5  # it had to learn
    assert [r["env_steps"] for r in records if r["kind"] == "train"] == sorted(
        {r["env_steps"] for r in records if r["kind"] == "train"}
    )
    train = [r for r in records if r["kind"] == "train"]
    assert {"train/critic_loss", "train/alpha", "train/q", "env_steps_per_s", "updates_per_s"} <= set(train[-1])
    assert list((tmp_path / "run" / "tensorboard").iterdir())  # TensorBoard events


def test_sequential_stages_carry_the_agent(tmp_path):
    config = reach_config(
        tmp_path, curriculum="sequential", advance_threshold=0.0, total_steps=10**6, eval_every=32 * 50 * 2
    )
    summary = train_lib.train(config, make_env=reach_envs)
    names = [s.name for s in make_stages(config)]
    assert names == ["pick_and_place-1", "pick_and_place-2", "tower-2"]
    assert [s["name"] for s in summary["stages"]] == names and summary["done"]
    train = [r for r in read_metrics(tmp_path / "run") if r["kind"] == "train"]
    by_stage = [[r for r in train if r["stage"] == i] for i in range(3)]
    # the temperature moves away from 1 in stage 1 and continues from there, not from 1
    end_of_first, start_of_second = by_stage[0][-1]["train/alpha"], by_stage[1][0]["train/alpha"]
    assert abs(end_of_first - 1.0) > 0.01
    assert abs(start_of_second - end_of_first) < abs(start_of_second - 1.0)


def test_resume_continues_from_the_checkpoint(tmp_path):
    first = train_lib.train(reach_config(tmp_path, total_steps=32 * 50 * 3, advance_threshold=1.0), make_env=reach_envs)
    assert not first["done"] and first["env_steps"] == 32 * 50 * 3
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    assert checkpointer.latest_step() == first["env_steps"]
    saved, _, meta = checkpointer.restore(train_lib.SAC(AgentConfig(tau=0.01), SLOTS).init(jax.random.key(5)))
    checkpointer.close()
    assert meta["progress"]["env_steps"] == first["env_steps"]

    resumed = reach_config(tmp_path, total_steps=32 * 50 * 5, advance_threshold=1.0, resume=True)
    second = train_lib.train(resumed, make_env=reach_envs)
    assert second["env_steps"] == 32 * 50 * 5
    records = read_metrics(tmp_path / "run")
    steps = [r["env_steps"] for r in records if r["kind"] == "train"]
    assert steps == sorted(steps) and len(set(steps)) == len(steps) == 5  # never backwards, nothing repeated
    alphas = [r["train/alpha"] for r in records if r["kind"] == "train"]
    # the resumed run starts from the saved temperature, not from its initial value
    np.testing.assert_allclose(alphas[3], float(np.exp(saved.log_alpha)), rtol=0.05)


def test_sigterm_saves_and_returns(tmp_path):
    config = reach_config(tmp_path, total_steps=10**7, advance_threshold=1.0, eval_every=10**6)
    metrics = tmp_path / "run" / "metrics.jsonl"

    def kill_after_first_chunk():
        deadline = time.time() + 300
        while time.time() < deadline:
            if metrics.exists() and '"kind": "train"' in metrics.read_text():
                os.kill(os.getpid(), signal.SIGTERM)
                return
            time.sleep(0.2)

    threading.Thread(target=kill_after_first_chunk, daemon=True).start()
    summary = train_lib.train(config, make_env=reach_envs)
    assert summary["stopped"] and not summary["done"]
    assert summary["env_steps"] < 10**7
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    assert checkpointer.latest_step() == summary["env_steps"]
    checkpointer.close()
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # handler restored


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--blocks", "0"], "--blocks"),
        (["--blocks", "10"], "--blocks"),
        (["--num-envs", "0"], "--num-envs"),
        (["--batch-size", "-5"], "--batch-size"),
        (["--updates-per-step", "0"], "--updates-per-step"),
        (["--total-steps", "0"], "--total-steps"),
        (["--eval-episodes", "0"], "--eval-episodes"),
        (["--arch", "cnn"], "--arch"),
        (["--curriculum", "random"], "--curriculum"),
        (["--mp-rounds", "0"], "--mp-rounds"),
        (["--advance-threshold", "1.5"], "--advance-threshold"),
        (["--preset", "tpu"], "--preset"),
        (["--capacity", "100"], "--capacity"),
        (["--num-envs", "many"], "--num-envs"),
        (["--resume"], "--resume"),
    ],
)
def test_train_cli_refuses_bad_input(args, needle, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit:
        train_lib.main([*args, "--run-dir", str(tmp_path / "run")])
    assert exit.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and needle in err and len(err.splitlines()) == 1, err
    assert not (tmp_path / "run").exists()  # nothing written


def test_train_cli_refuses_a_run_dir_that_is_a_file(tmp_path, capsys):
    path = tmp_path / "file"
    path.write_text("keep me")
    with pytest.raises(SystemExit) as exit:
        train_lib.main(["--run-dir", str(path)])
    assert exit.value.code == 2 and "--run-dir" in capsys.readouterr().err
    assert path.read_text() == "keep me"


def test_resume_refuses_a_checkpoint_of_another_architecture(tmp_path, capsys):
    train_lib.train(reach_config(tmp_path, total_steps=32 * 50, advance_threshold=1.0), make_env=reach_envs)
    args = ["--preset", "cpu", "--blocks", str(SLOTS), "--curriculum", "direct", "--arch", "mlp"]
    with pytest.raises(SystemExit) as exit:
        train_lib.main([*args, "--resume", "--run-dir", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert exit.value.code == 2 and "--resume" in err and "arch" in err


def test_help_documents_every_flag(capsys):
    with pytest.raises(SystemExit) as exit:
        train_lib.main(["--help"])
    assert exit.value.code == 0
    text = capsys.readouterr().out
    for flag in ["--curriculum", "--arch", "--mp-rounds", "--num-envs", "--batch-size", "--updates-per-step",
                 "--total-steps", "--seed", "--run-dir", "--resume", "--eval-every", "--eval-episodes",
                 "--advance-threshold", "--preset"]:  # fmt: skip
        assert flag in text, flag
    assert "Parallel environments" in text  # field docstrings are the help


def test_smoke_preset_is_small_and_visits_every_stage():
    smoke = train_lib.PRESETS["smoke"]
    assert smoke.num_envs <= 8 and smoke.total_steps <= 5000 and smoke.advance_threshold == 0.0
    assert json.loads(json.dumps(train_lib.config_to_dict(smoke)))["blocks"] == 2
