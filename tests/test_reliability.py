"""Reliability: crash-safe checkpoints under SIGKILL, SIGINT saving, corrupted
checkpoints, physics blow-ups quarantined, diverged training stopped, bad input refused
by every CLI, and runs reproducible from their seed."""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
import orbax.checkpoint as ocp
import pytest

from stackjax import evaluate as evaluate_lib
from stackjax import plot as plot_lib
from stackjax import scripted as scripted_lib
from stackjax import train as train_lib
from stackjax.agent.sac import SAC, params_finite
from stackjax.checkpoint import Checkpointer, newest_step, saved_steps
from stackjax.config import AgentConfig, BufferConfig
from stackjax.her import make_her_buffer
from stackjax.logger import read_metrics
from tests.helpers.reach_train import CHUNK_STEPS, NUM_ENVS, reach_envs, tiny_config

ROOT = pathlib.Path(__file__).resolve().parents[1]
HELPER = ROOT / "tests" / "helpers" / "reach_train.py"
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
CHUNK = NUM_ENVS * CHUNK_STEPS  # env steps per chunk of the helper
SLOTS = 2
KILLS = 3  # random moments to kill the training process at (each costs a restart: ~19 s of CPU)


def launch(run_dir, total_steps):
    return subprocess.Popen(
        [sys.executable, str(HELPER), str(run_dir), str(total_steps)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
    )


def train_records(run_dir):
    path = run_dir / "metrics.jsonl"
    return [r for r in read_metrics(run_dir) if r["kind"] == "train"] if path.exists() else []


def test_saved_steps_are_the_complete_steps_oldest_first_and_newest_step_the_last(tmp_path):
    for name in ("160", "80", "240.orbax-checkpoint-tmp-7", "notes"):  # a save in flight, a stray folder
        (tmp_path / name).mkdir()
    assert saved_steps(tmp_path) == [80, 160]
    assert newest_step(tmp_path) == 160  # not the save in flight at 240
    assert saved_steps(tmp_path / "missing") == [] and newest_step(tmp_path / "missing") is None


def test_sigkill_at_random_moments_never_loses_a_complete_checkpoint(tmp_path):
    run_dir, total = tmp_path / "run", 30 * CHUNK
    rng = random.Random(0)
    kills, latest = 0, None
    while kills < KILLS:
        previous = newest_step(run_dir / "checkpoints") or 0
        process = launch(run_dir, total)
        deadline = time.time() + 240
        # until this process has trained and saved once (past imports and compiles) ...
        while (
            (newest_step(run_dir / "checkpoints") or 0) <= previous
            and process.poll() is None
            and time.time() < deadline
        ):
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 1.0))  # ... then at a random moment: in a chunk, an eval or a save
        if process.poll() is not None:
            break  # it finished first
        process.send_signal(signal.SIGKILL)
        process.wait()
        kills += 1
        now = newest_step(run_dir / "checkpoints")
        assert now is not None or latest is None
        assert latest is None or now >= latest  # checkpoints never go backwards
        latest = now
    assert kills == KILLS
    # every checkpoint left behind is complete and readable
    template = SAC(AgentConfig(mp_rounds=1), SLOTS).init(jax.random.key(0))
    checkpointer = Checkpointer(run_dir / "checkpoints")
    for step in checkpointer._manager.all_steps():
        agent, _, meta = checkpointer.restore(template, step)
        assert meta["progress"]["env_steps"] == step and bool(params_finite(agent))
    checkpointer.close()
    # the last resume starts at the newest complete checkpoint and finishes the run
    done = subprocess.run(
        [sys.executable, str(HELPER), str(run_dir), str(total)], capture_output=True, text=True, env=ENV
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"resumed from step {latest:,}" in done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1])["env_steps"] == total
    steps = [r["env_steps"] for r in train_records(run_dir)]
    assert steps == list(range(CHUNK, total + 1, CHUNK))  # no step lost, repeated or going back


def test_ctrl_c_saves_a_checkpoint_and_exits_0(tmp_path):
    """SIGINT from another process (SIGTERM is tested in-process in test_train)."""
    run_dir = tmp_path / "run"
    process = launch(run_dir, 10**6)
    deadline = time.time() + 240
    while not train_records(run_dir) and time.time() < deadline:
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    start = time.time()
    out, err = process.communicate(timeout=60)
    assert process.returncode == 0, err[-2000:]
    assert time.time() - start < 30  # bounded: after the running chunk
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["stopped"] and newest_step(run_dir / "checkpoints") == summary["env_steps"]


def corrupt(step_dir: pathlib.Path) -> None:
    """Overwrite every array file of a checkpoint step with garbage of half its size."""
    for path in (step_dir / "state").rglob("*"):
        if path.is_file() and path.stat().st_size > 0:
            path.write_bytes(os.urandom(max(1, path.stat().st_size // 2)))


def test_corrupted_checkpoint_falls_back_to_the_previous_one(tmp_path, capsys):
    config = tiny_config(tmp_path / "run", 3 * CHUNK)
    train_lib.train(config, make_env=reach_envs)
    assert saved_steps(tmp_path / "run" / "checkpoints") == [80, 160, 240]
    corrupt(tmp_path / "run" / "checkpoints" / "240")
    capsys.readouterr()
    resumed = train_lib.train(dataclasses.replace(config, resume=True, total_steps=4 * CHUNK), make_env=reach_envs)
    err = capsys.readouterr().err
    assert "step 240 unreadable" in err and "resumed from step 160" in err
    assert resumed["env_steps"] == 320
    assert [r["env_steps"] for r in train_records(tmp_path / "run")] == [80, 160, 240, 320]

    for step in saved_steps(tmp_path / "run" / "checkpoints"):
        corrupt(tmp_path / "run" / "checkpoints" / str(step))
    with pytest.raises(ValueError, match="no readable checkpoint in .*checkpoints"):
        train_lib.train(dataclasses.replace(config, resume=True, total_steps=5 * CHUNK), make_env=reach_envs)


def test_checkpoints_keep_the_evaluated_actor_and_older_ones_start_it_as_the_live_actor(tmp_path):
    sac = SAC(AgentConfig(mp_rounds=1, embed_size=16, head_size=16), SLOTS)
    agent = sac.init(jax.random.key(0))
    averaged = agent.replace(eval_actor_params=jax.tree.map(lambda x: x + 1.0, agent.actor_params))
    key = jax.random.key(1)
    new = Checkpointer(tmp_path / "new", writer=True)
    new.save(10, averaged, key, {"config": {}})
    restored, _, _ = new.restore(agent)
    jax.tree.map(np.testing.assert_array_equal, restored.eval_actor_params, averaged.eval_actor_params)
    # a checkpoint written before the field existed: the same layout without it
    legacy_agent = {f.name: getattr(agent, f.name) for f in dataclasses.fields(agent) if f.name != "eval_actor_params"}
    legacy = Checkpointer(tmp_path / "legacy", writer=True)
    legacy._manager.save(10, args=ocp.args.Composite(
        state=ocp.args.StandardSave({"agent": legacy_agent, "key": jax.random.key_data(key)}),
        meta=ocp.args.JsonSave({"config": {}}),
    ))  # fmt: skip
    legacy._manager.wait_until_finished()
    restored, _, _ = legacy.restore(averaged)
    jax.tree.map(np.testing.assert_array_equal, restored.eval_actor_params, agent.actor_params)
    jax.tree.map(np.testing.assert_array_equal, restored.actor_params, agent.actor_params)


def test_blown_up_envs_are_reset_and_kept_out_of_the_buffer(env2, env2_steps):
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(0), 4))
    action = jnp.zeros((4, 4))
    clean = step(state, action)
    qvel = state.data.qvel.at[0, 0].set(jnp.nan)  # env 0: non-finite
    qvel = qvel.at[2, 8].set(1e5)  # env 2: block 0 flung at 100 km/s, out of the workspace in one step
    hurt = step(state.replace(data=state.data.replace(qvel=qvel)), action)
    np.testing.assert_array_equal(hurt.blown_up, [True, False, True, False])
    assert not np.any(clean.blown_up)
    for leaf in jax.tree.leaves((hurt.obs, hurt.final_obs, hurt.reward, hurt.data.qpos, hurt.data.qvel)):
        assert np.all(np.isfinite(leaf))
    np.testing.assert_array_equal(hurt.step_count, [0, 1, 0, 1])  # reset in the step
    for ok in (1, 3):  # the rest of the batch is untouched
        np.testing.assert_allclose(hurt.data.qpos[ok], clean.data.qpos[ok])

    buffer = make_her_buffer(BufferConfig(capacity=4 * 100 * 2), 4, env2.max_episode_steps, env2.num_slots)
    buffer_state = buffer.init()
    for _ in range(3):
        buffer_state = buffer.add(buffer_state, state.obs, action, clean.final_obs, clean.truncated)
    buffer_state = buffer.add(buffer_state, state.obs, action, hurt.final_obs, hurt.truncated, ~hurt.blown_up)
    np.testing.assert_array_equal(buffer_state.step, [0, 4, 0, 4])  # blown-up envs dropped their episode
    for leaf in jax.tree.leaves(buffer_state):
        assert np.all(np.isfinite(leaf))


def test_non_finite_updates_are_skipped_and_counted():
    sac = SAC(AgentConfig(), SLOTS)
    agent = sac.init(jax.random.key(0))
    from tests.test_sac import batch, repeat

    data = batch(jax.random.key(1))
    data = data.replace(obs=data.obs.replace(blocks=data.obs.blocks.at[0, 0, 0].set(jnp.nan)))
    new, metrics = sac.update_many(agent, repeat(data, 3), jax.random.key(2))
    assert float(metrics["skipped_updates"]) == 3
    jax.tree.map(np.testing.assert_array_equal, new.actor_params, agent.actor_params)
    assert bool(params_finite(new))


def test_diverged_training_stops_and_keeps_the_last_good_checkpoint(tmp_path):
    config = tiny_config(tmp_path / "run", 8 * CHUNK)  # an episode ends at chunk 5: updates from then
    train_lib.train(config, make_env=reach_envs)
    good = newest_step(tmp_path / "run" / "checkpoints")
    # An infinite learning rate makes every update non-finite: each is skipped, and the
    # first chunk with updates (once an episode has ended) stops the run.
    exploding = dataclasses.replace(
        config, resume=True, total_steps=20 * CHUNK, agent=AgentConfig(mp_rounds=1, learning_rate=float("inf"))
    )
    with pytest.raises(train_lib.TrainingDiverged, match="all 1 updates of the chunk") as error:
        train_lib.train(exploding, make_env=reach_envs)
    last = newest_step(tmp_path / "run" / "checkpoints")
    assert last == good + 4 * CHUNK  # the four chunks before any update were saved; the bad one not
    assert f"last good checkpoint is step {last}" in str(error.value)
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    agent, _, _ = checkpointer.restore(SAC(AgentConfig(mp_rounds=1), SLOTS).init(jax.random.key(0)))
    checkpointer.close()
    assert bool(params_finite(agent))


def test_runs_are_reproducible_from_their_seed(tmp_path):
    def metrics(seed, name):
        config = tiny_config(tmp_path / name, 8 * CHUNK, seed=seed)
        train_lib.train(config, make_env=reach_envs)
        noisy = {"wall_s", "env_steps_per_s", "updates_per_s", "compile_s"}
        return [{k: v for k, v in r.items() if k not in noisy} for r in read_metrics(tmp_path / name)]

    first, again, other = metrics(0, "a"), metrics(0, "b"), metrics(1, "c")
    assert first == again
    assert first != other


# -- bad input, every CLI ----------------------------------------------------------------


@pytest.fixture(scope="module")
def mlp_checkpoint(tmp_path_factory):
    """A checkpoint of an MLP agent trained on 2 blocks (PointReach, one chunk)."""
    tmp_path = tmp_path_factory.mktemp("mlp")
    train_lib.train(tiny_config(tmp_path / "run", CHUNK, agent=AgentConfig(arch="mlp")), make_env=reach_envs)
    return tmp_path / "run"


BAD_INPUT = [  # every CLI but the benchmarks, whose own are in test_benchmarks
    (train_lib, ["--blocks", "0"], "--blocks"),
    (train_lib, ["--blocks", "10"], "--blocks"),
    (train_lib, ["--num-envs", "0"], "--num-envs"),
    (train_lib, ["--num-envs", "many"], "--num-envs"),
    (train_lib, ["--batch-size", "-5"], "--batch-size"),
    (train_lib, ["--updates-per-step", "0"], "--updates-per-step"),
    (train_lib, ["--total-steps", "0"], "--total-steps"),
    (train_lib, ["--eval-episodes", "0"], "--eval-episodes"),
    (train_lib, ["--arch", "cnn"], "--arch"),
    (train_lib, ["--curriculum", "random"], "--curriculum"),
    (train_lib, ["--mp-rounds", "0"], "--mp-rounds"),
    (train_lib, ["--advance-threshold", "1.5"], "--advance-threshold"),
    (train_lib, ["--preset", "tpu"], "--preset"),
    (train_lib, ["--capacity", "100"], "--capacity"),
    (train_lib, ["--opening.num-envs", "0"], "--opening.num-envs"),
    (train_lib, ["--opening.steps", "1000", "--opening.capacity", "100"], "--opening.capacity"),
    (train_lib, ["--discount", "1.0"], "--discount"),
    (train_lib, ["--resume"], "--resume"),
    (train_lib, ["--devices", "0"], "--devices"),
    (train_lib, ["--devices", "64"], "--devices"),  # more than JAX sees
    (train_lib, ["--max-minutes", "0"], "--max-minutes"),
    (train_lib, ["--run-dir", "{file}"], "--run-dir"),
    (train_lib, ["--distractor-prob", "0", "--distractor-air-prob", "0.5"], "--distractor-air-prob"),
    (train_lib, ["--resume-new-physics"], "--resume-new-physics"),  # without --resume
    (train_lib, ["--finger-open", "0.02"], "--finger-open"),  # narrower than a cube
    (
        train_lib,
        ["--resume", "--run-dir", "{mlp}", "--arch", "mlp", "--blocks", "2", "--curriculum", "direct"]
        + ["--finger-open", "0.035"],  # trained at training's 0.05
        "--resume-new-physics",
    ),
    (
        train_lib,
        ["--resume", "--run-dir", "{mlp}", "--arch", "renn", "--blocks", "2", "--curriculum", "direct"],
        "arch",
    ),
    (
        train_lib,
        ["--resume", "--run-dir", "{mlp}", "--arch", "mlp", "--blocks", "3", "--curriculum", "direct"],
        "blocks",
    ),
    (evaluate_lib, ["--task", "tower"], "--checkpoint"),
    (evaluate_lib, ["--checkpoint", "/nonexistent"], "--checkpoint"),
    (evaluate_lib, ["--checkpoint", "{file}"], "--checkpoint"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--blocks", "0"], "--blocks"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--episodes", "0"], "--episodes"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--task", "castle"], "--task"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--video", "out.gif"], "--video"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--video", "out.mp4", "--video-of", "topple"], "--video-of"),
    (evaluate_lib, ["--checkpoint", "/tmp", "--video-of", "failed"], "--video-of"),  # no --video
    (evaluate_lib, ["--run-dir", "{mlp}", "--blocks", "4"], "--blocks"),  # an MLP reads at most 2 slots
    (scripted_lib, ["--blocks", "0"], "--blocks"),
    (scripted_lib, ["--episodes", "0"], "--episodes"),
    (scripted_lib, ["--num-envs", "-3"], "--num-envs"),
    (scripted_lib, ["--task", "pyramid", "--blocks", "2"], "pyramid"),
    (scripted_lib, ["--task", "castle"], "--task"),
    (scripted_lib, ["--impl", "cuda"], "--impl"),
    (plot_lib, ["/nonexistent"], "--run-dirs"),
    (plot_lib, ["{mlp}", "--out", "curves.jpg"], "--out"),
]


@pytest.mark.parametrize(("module", "args", "needle"), BAD_INPUT, ids=lambda x: getattr(x, "__name__", None))
def test_every_cli_refuses_bad_input_with_one_line_and_exit_2(module, args, needle, mlp_checkpoint, tmp_path, capsys):
    file = tmp_path / "a_file"
    file.write_text("keep me")
    args = [a.format(file=file, mlp=mlp_checkpoint) for a in args]
    if module is train_lib and "--run-dir" not in args:
        args += ["--run-dir", str(tmp_path / "run")]
    before = sorted(p.name for p in mlp_checkpoint.rglob("*"))
    with pytest.raises(SystemExit) as exit:
        module.main(args)
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2
    assert err.startswith("error:") and needle in err and len(err.splitlines()) == 1, err
    assert file.read_text() == "keep me" and not (tmp_path / "run").exists()  # nothing written or lost
    assert sorted(p.name for p in mlp_checkpoint.rglob("*")) == before


def test_video_without_an_offscreen_renderer_stops_before_evaluating(mlp_checkpoint, tmp_path, capsys, monkeypatch):
    import mujoco

    def no_display(*args, **kwargs):
        raise RuntimeError("no OpenGL context")

    monkeypatch.setattr(mujoco, "Renderer", no_display)
    video = tmp_path / "episode.mp4"
    with pytest.raises(SystemExit) as exit:
        evaluate_lib.main(["--run-dir", str(mlp_checkpoint), "--blocks", "2", "--video", str(video)])
    err = capsys.readouterr()
    assert exit.value.code == 2 and not err.out  # no evaluation result was printed
    line = err.err.strip()
    assert line.startswith("error: --video") and "MUJOCO_GL" in line and len(line.splitlines()) == 1, line
    assert not video.exists()
