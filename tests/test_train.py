"""The training loop: one compiled chunk without host callbacks or retracing, learning
PointReach from sparse rewards through SAC + HER, curriculum stages carrying the
agent, checkpoints, resume and SIGTERM, and the train CLI's help. Bad input to every
CLI is tested in test_reliability."""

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
import jax.numpy as jnp
import numpy as np
import pytest

from stackjax import train as train_lib
from stackjax.checkpoint import Checkpointer, saved_steps
from stackjax.cli import parse_or_exit
from stackjax.config import AgentConfig, BufferConfig, OpeningConfig, PhysicsConfig, StartConfig, TrainConfig
from stackjax.curriculum import make_stages
from stackjax.env.reach import PointReach
from stackjax.logger import RunLogger, read_metrics
from tests.helpers.reach_train import CHUNK_STEPS, NUM_ENVS, tiny_config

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
    config = tiny_config(tmp_path / "run", 10**6, chunk_steps=60)
    stage = make_stages(config)[0]
    trainer = train_lib.make_train(config, stage, *reach_envs(stage))
    agent = train_lib.SAC(config.agent, SLOTS).init(jax.random.key(0))
    state = trainer.init(jax.random.key(1), agent, jnp.int32(0))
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
    # every env finishes a 50-step episode inside each 60-step chunk, and updates ran
    assert int(metrics["updates"]) == 60 * config.updates_per_step
    assert int(metrics["episodes"]) == NUM_ENVS and np.isfinite(float(metrics["critic_loss"]))


def test_critic_warmup_freezes_the_actor_for_its_env_steps_only(tmp_path):
    config = tiny_config(tmp_path / "run", 10**6, chunk_steps=60)  # 50-step episodes: updates from step 50
    stage = make_stages(config)[0]
    trainer = train_lib.make_train(config, stage, *reach_envs(stage))
    agent = train_lib.SAC(config.agent, SLOTS).init(jax.random.key(0))
    chunk = jax.jit(trainer.train_chunk)
    same = lambda a, b: all(jax.tree.leaves(jax.tree.map(lambda x, y: bool(np.all(x == y)), a, b)))

    state, metrics = chunk(trainer.init(jax.random.key(1), agent, jnp.int32(70)))
    assert int(metrics["updates"]) > 0 and int(state.warmup_left) == 10
    assert same(agent.actor_params, state.agent.actor_params) and same(agent.log_alpha, state.agent.log_alpha)
    assert not same(agent.critic_params, state.agent.critic_params)
    frozen = state.agent.actor_params
    state, _ = chunk(state)  # the warm-up ends after 10 of these 60 steps
    assert int(state.warmup_left) == 0 and not same(frozen, state.agent.actor_params)
    # without a warm-up the first chunk's updates train the actor too
    state, _ = chunk(trainer.init(jax.random.key(1), agent, jnp.int32(0)))
    assert not same(agent.actor_params, state.agent.actor_params)


@pytest.mark.parametrize(
    ("stage", "stage_env_steps", "expected"),
    [(0, 0, 0), (1, 0, 13), (1, 96, 1), (1, 100, 0), (2, 500, 0)],  # 100 env steps at 8 envs: 13 steps of all envs
)
def test_critic_warmup_runs_in_every_stage_after_the_first_and_resumes_what_is_left(stage, stage_env_steps, expected):
    config = TrainConfig(num_envs=8, critic_warmup_steps=100)
    progress = train_lib.Progress(stage=stage, stage_env_steps=stage_env_steps)
    assert train_lib.warmup_iterations(config, progress) == expected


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


def test_sequential_stages_carry_the_agent(tmp_path, monkeypatch):
    stage_steps = 8 * NUM_ENVS * CHUNK_STEPS  # updates start in chunk 5, once an episode has ended
    config = tiny_config(
        tmp_path / "run", 10**6, curriculum="sequential", advance_threshold=0.0, eval_every=stage_steps,
        stop_at_threshold=True,
    )  # fmt: skip
    bar = []  # (stage, success) of every progress-bar update
    monkeypatch.setattr(RunLogger, "progress", lambda self, steps, stage, rate, success: bar.append((stage, success)))
    summary = train_lib.train(config, make_env=reach_envs)
    # Each stage ends at its first evaluation, after its last bar update: no bar shows a
    # success, though the stage before had one.
    assert [stage for stage, _ in bar] == [s["name"] for s in summary["stages"] for _ in range(8)]
    assert all(success is None for _, success in bar) and summary["last_success"] is not None
    names = [s.name for s in make_stages(config)]
    assert names == ["pick_and_place-1", "pick_and_place-2", "tower-2"]
    assert [s["name"] for s in summary["stages"]] == names and summary["done"]
    train = [r for r in read_metrics(tmp_path / "run") if r["kind"] == "train"]
    assert [r["env_steps"] for r in train][-1] == 3 * stage_steps
    alphas = [[r["train/alpha"] for r in train if r["stage"] == i and r["train/alpha"] is not None] for i in range(3)]
    # chunks without updates report none; the temperature moves in stage 1 and stage 2
    # continues from there, not from its initial 1
    assert all(len(a) == 4 for a in alphas)
    assert abs(alphas[0][-1] - 1.0) > 0.01
    assert abs(alphas[1][0] - alphas[0][-1]) < abs(alphas[1][0] - 1.0)


@pytest.mark.parametrize("curriculum", ["sequential", "uniform", "direct"])
def test_held_starts_are_for_training_only(curriculum):
    starts = StartConfig(grasp_start_prob=0.5, grasp_start_height=0.2, pregrasp_start_prob=0.25)
    config = TrainConfig(
        blocks=3, curriculum=curriculum, starts=starts, rehearse_previous=False, pick_and_place_placed_start_prob=0.0
    )
    for stage in make_stages(config):
        assert stage.env.starts == starts and stage.eval_env.starts == StartConfig()
        assert dataclasses.replace(stage.env, starts=StartConfig(), min_active_blocks=None) == stage.eval_env
        assert stage.env.fewest_active == (1 if curriculum == "uniform" else stage.env.num_blocks)
    plain = make_stages(dataclasses.replace(config, starts=StartConfig()))
    assert all(s.env.starts == StartConfig() for s in plain)
    if curriculum != "uniform":  # without held starts one env trains and evaluates
        assert all(s.env == s.eval_env for s in plain)


def test_pick_and_place_stages_train_at_their_own_share_of_placed_starts():
    starts = StartConfig(placed_start_prob=0.5, placed_start_partial=True, grasp_start_prob=0.5)
    stages = make_stages(TrainConfig(blocks=3, starts=starts))  # the default: all placed in pick-and-place
    assert [(s.name, s.env.starts.placed_start_prob) for s in stages] == [
        ("pick_and_place-1", 1.0), ("pick_and_place-2", 1.0), ("tower-2", 0.5), ("tower-3", 0.5),
    ]  # fmt: skip
    assert all(s.env.starts.placed_start_partial and s.env.starts.grasp_start_prob == 0.5 for s in stages)
    assert all(s.eval_env.starts == StartConfig() for s in stages)  # evaluation starts free
    # none in pick-and-place: partial placed starts go with them there, and stay in the towers
    none = make_stages(TrainConfig(blocks=3, starts=starts, pick_and_place_placed_start_prob=0.0))
    assert [(s.env.starts.placed_start_prob, s.env.starts.placed_start_partial) for s in none] == [
        (0.0, False), (0.0, False), (0.5, True), (0.5, True),
    ]  # fmt: skip
    # the one-stage curricula are towers: they keep --placed-start-prob
    for curriculum in ("direct", "uniform"):
        (only,) = make_stages(TrainConfig(blocks=3, curriculum=curriculum, starts=starts))
        assert only.env.starts == starts


def test_physics_flags_reach_every_stage_and_its_evaluation():
    physics = dataclasses.replace(TrainConfig().physics, finger_ramp=0.05, block_mass=0.3)
    stages = make_stages(TrainConfig(blocks=3, physics=physics))
    assert len(stages) == 4 and all(s.env.physics == s.eval_env.physics == physics for s in stages)
    config = parse_or_exit(TrainConfig, ["--finger-ramp", "0.05", "--block-mass", "0.3"])
    assert config.physics == physics


# The held-starts run's evaluations (LOG 2026-12-14): 0.05 of gain is progress.
PICK_AND_PLACE_CURVE = [0.0, 0.0, 0.0, 0.14, 0.35, 0.46, 0.57, 0.64, 0.50, 0.52, 0.62]


@pytest.mark.parametrize(
    ("patience", "threshold", "last", "ends_at", "ended_by"),
    [
        (None, 0.8, False, None, None),  # only the threshold ends a stage
        (3, 0.8, False, 10, "plateau"),  # 0.64 at index 7, then three evaluations without 0.69
        (4, 0.8, False, None, None),
        (1, 0.8, False, 8, "plateau"),  # the zeros at the start are no plateau
        (3, 0.6, False, 7, "threshold"),
        (1, 0.8, True, None, None),  # the last stage waits for the threshold
        (1, 0.6, True, 7, "threshold"),
    ],
)
def test_stage_ends_at_the_threshold_or_on_a_plateau(patience, threshold, last, ends_at, ended_by):
    config = TrainConfig(advance_patience=patience, advance_threshold=threshold)
    progress = train_lib.Progress()
    verdicts = [train_lib.end_of_stage(progress, success, config, last) for success in PICK_AND_PLACE_CURVE]
    ended = [i for i, verdict in enumerate(verdicts) if verdict is not None]
    assert (ended[0] if ended else None) == ends_at
    assert (verdicts[ends_at] if ended else None) == ended_by
    assert progress.stage_best == 0.64


def test_a_gain_of_five_episodes_in_100_counts_despite_rounding():
    config = TrainConfig(advance_patience=1)
    progress = train_lib.Progress()
    assert [train_lib.end_of_stage(progress, s, config, last=False) for s in (0.12, 0.17)] == [None, None]
    assert progress.stage_best == 0.17 and progress.evals_since_best == 0


def test_progress_of_a_checkpoint_older_than_the_plateau_counters_loads():
    old = dataclasses.asdict(train_lib.Progress(stage=2, evals=7))
    del old["stage_best"], old["evals_since_best"], old["stage_evals"]
    progress = train_lib.Progress(**old)
    assert progress.stage == 2 and progress.stage_best == 0.0 and progress.evals_since_best == progress.stage_evals == 0


def test_a_run_moves_on_at_each_plateau_and_counts_anew_in_every_stage(tmp_path, monkeypatch):
    """Evaluations scripted at 30 %: with patience 2, each stage but the last ends at its
    third evaluation, and the last goes on until the budget ends. Every chunk saves a
    checkpoint; the rotation keeps the newest three and, across a resume, each stage's end."""
    chunk = NUM_ENVS * CHUNK_STEPS
    monkeypatch.setattr(train_lib, "summarize", lambda result: {"success_rate": 0.3})
    config = tiny_config(
        tmp_path / "run", 8 * chunk, curriculum="sequential", advance_patience=2, advance_threshold=0.9,
        stop_at_threshold=True,
    )  # fmt: skip
    summary = train_lib.train(config, make_env=reach_envs)
    assert [(s["name"], s["ended_by"], s["env_steps"]) for s in summary["stages"]] == [
        ("pick_and_place-1", "plateau", 3 * chunk), ("pick_and_place-2", "plateau", 6 * chunk),
    ]  # fmt: skip
    assert summary["stage"] == "tower-2" and not summary["done"] and summary["env_steps"] == 8 * chunk

    checkpoints = tmp_path / "run" / "checkpoints"
    assert saved_steps(checkpoints) == [3 * chunk, 6 * chunk, 7 * chunk, 8 * chunk]
    train_lib.train(dataclasses.replace(config, resume=True, total_steps=11 * chunk), make_env=reach_envs)
    assert saved_steps(checkpoints) == [3 * chunk, 6 * chunk, 9 * chunk, 10 * chunk, 11 * chunk]


def test_stop_at_threshold_off_keeps_the_last_stage_going():
    config = TrainConfig(advance_threshold=0.5, stop_at_threshold=False)
    assert train_lib.end_of_stage(train_lib.Progress(), 0.9, config, last=True) is None
    assert train_lib.end_of_stage(train_lib.Progress(), 0.9, config, last=False) == "threshold"


def test_air_heights_add_lower_pick_and_place_stages_first():
    stages = make_stages(TrainConfig(blocks=2, air_heights=(0.1, 0.25)))
    assert [s.name for s in stages] == [
        "pick_and_place-1-air0.1", "pick_and_place-1-air0.25", "pick_and_place-1", "pick_and_place-2", "tower-2",
    ]  # fmt: skip
    assert [s.eval_env.air_height for s in stages[:3]] == [0.1, 0.25, 0.45]
    assert all(s.env.air_height == s.eval_env.air_height for s in stages)


def test_rehearse_previous_trains_each_stage_beside_the_previous_one():
    free = StartConfig()  # free starts: a stage without rehearsal trains in its evaluation env
    free_config = TrainConfig(blocks=4, air_heights=(0.1,), starts=free, pick_and_place_placed_start_prob=0.0)
    stages = make_stages(dataclasses.replace(free_config, rehearse_previous=True))
    assert [s.name for s in stages] == [
        "pick_and_place-1-air0.1", "pick_and_place-1", "pick_and_place-2", "tower-2", "tower-3", "tower-4",
    ]  # fmt: skip
    # training draws [fewest, num_blocks] active cubes; evaluation always the stage's own count
    assert [(s.env.fewest_active, s.env.num_blocks) for s in stages] == [(1, 1), (1, 1), (1, 2), (2, 2), (2, 3), (3, 4)]
    assert all(s.eval_env.fewest_active == s.eval_env.num_blocks for s in stages)
    # tower 2 has as many cubes as pick-and-place 2: half its goals are pick-and-place's
    assert [s.env.rehearsal_task for s in stages] == [None, None, None, "pick_and_place", None, None]
    assert all(s.eval_env.rehearsal_task is None for s in stages)
    single = [s for s in stages if s.env.fewest_active == s.env.num_blocks and s.env.rehearsal_task is None]
    assert all(s.env == s.eval_env for s in single)  # one compiled env
    plain = make_stages(dataclasses.replace(free_config, rehearse_previous=False))
    assert all(s.env == s.eval_env for s in plain)
    # the one-stage curricula have nothing to rehearse
    for curriculum in ("direct", "uniform"):
        (only,) = make_stages(TrainConfig(blocks=4, curriculum=curriculum, rehearse_previous=True))
        assert only.env.rehearsal_task is None and only.env.fewest_active == (1 if curriculum == "uniform" else 4)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"air_heights": (0.25, 0.1)}, "air_heights must increase within"),
        ({"air_heights": (0.1, 0.45)}, "air_heights must increase within"),
        ({"air_heights": (0.1,), "curriculum": "direct"}, "air_heights: only the sequential curriculum"),
        ({"advance_patience": 0}, "advance_patience must be positive"),
        ({"advance_patience": 2, "curriculum": "direct"}, "advance_patience: this curriculum has one stage"),
        ({"advance_patience": 2, "blocks": 1}, "advance_patience: this curriculum has one stage"),
        ({"critic_warmup_steps": 100, "curriculum": "direct"}, "critic_warmup_steps: only the sequential"),
        ({"critic_warmup_steps": 100, "blocks": 1}, "critic_warmup_steps: only the sequential"),
        ({"critic_warmup_steps": -1}, "critic_warmup_steps must be an integer >= 0"),
        ({"pick_and_place_placed_start_prob": 1.5}, "pick_and_place_placed_start_prob must be"),
    ],
)
def test_invalid_curriculum_flags_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TrainConfig(**kwargs)


def test_resume_refuses_other_stages_and_reads_checkpoints_older_than_a_field():
    trained = train_lib.config_to_dict(TrainConfig())
    with pytest.raises(ValueError, match=r"resume: the checkpoint has air_heights=\[\]; got \[0.1\]"):
        train_lib.check_resumable(TrainConfig(air_heights=(0.1,)), trained)
    del trained["air_heights"]  # written before the field existed: it had the default
    train_lib.check_resumable(TrainConfig(), trained)
    with pytest.raises(ValueError, match="air_heights"):
        train_lib.check_resumable(TrainConfig(air_heights=(0.1,)), trained)
    # The physics too: a recorded field keeps its value, a newer one its default.
    switch = TrainConfig(physics=PhysicsConfig(finger_ramp=0.05))
    trained = train_lib.config_to_dict(switch)
    del trained["physics"]["contact_timeconst"]
    train_lib.check_resumable(switch, trained)
    with pytest.raises(
        ValueError,
        match=r"^resume: the checkpoint's physics differs: finger_ramp 0.05 -> 1.0, finger_open 0.035 -> 0.05 \(",
    ):
        train_lib.check_resumable(TrainConfig(), trained)
    # --resume-new-physics lets it change, and names what changed.
    wider = TrainConfig(physics=PhysicsConfig(finger_ramp=0.05, finger_open=0.05), resume=True, resume_new_physics=True)
    assert train_lib.check_resumable(wider, trained) == ["finger_open 0.035 -> 0.05"]
    assert train_lib.check_resumable(dataclasses.replace(wider, physics=switch.physics), trained) == []
    with pytest.raises(ValueError, match="resume: the checkpoint has air_heights"):  # the rest must still match
        train_lib.check_resumable(dataclasses.replace(wider, air_heights=(0.1,)), trained)
    with pytest.raises(ValueError, match="resume_new_physics: only a resumed run"):
        TrainConfig(resume_new_physics=True)
    # A checkpoint older than finger_open was trained at the scene's 0.035, not at training's 0.05.
    before_finger_open = train_lib.config_to_dict(TrainConfig(physics=PhysicsConfig()))
    del before_finger_open["physics"]["finger_open"]
    with pytest.raises(ValueError, match=r"^resume: the checkpoint's physics differs: finger_open 0.035 -> 0.05 \("):
        train_lib.check_resumable(TrainConfig(), before_finger_open)
    train_lib.check_resumable(TrainConfig(physics=PhysicsConfig()), before_finger_open)


def test_resume_continues_from_the_checkpoint(tmp_path, capsys):
    chunk = NUM_ENVS * CHUNK_STEPS
    first = train_lib.train(tiny_config(tmp_path / "run", 8 * chunk), make_env=reach_envs)
    assert not first["done"] and first["env_steps"] == 8 * chunk
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    assert checkpointer.latest_step() == first["env_steps"]
    saved, _, meta = checkpointer.restore(train_lib.SAC(AgentConfig(mp_rounds=1), SLOTS).init(jax.random.key(5)))
    checkpointer.close()
    assert meta["progress"]["env_steps"] == first["env_steps"]

    second = train_lib.train(tiny_config(tmp_path / "run", 14 * chunk, resume=True), make_env=reach_envs)
    assert second["env_steps"] == 14 * chunk
    train = [r for r in read_metrics(tmp_path / "run") if r["kind"] == "train"]
    assert [r["env_steps"] for r in train] == list(range(chunk, 14 * chunk + 1, chunk))  # never back, no repeats
    # the resumed run's first update starts from the saved temperature, not from 1
    resumed_alpha = next(r["train/alpha"] for r in train[8:] if r["train/alpha"] is not None)
    np.testing.assert_allclose(resumed_alpha, float(np.exp(saved.log_alpha)), rtol=0.01)
    assert abs(float(np.exp(saved.log_alpha)) - 1.0) > 0.01
    # A third segment in a changed scene: the log says so and the run records it.
    narrower = tiny_config(tmp_path / "run", 15 * chunk, resume=True, resume_new_physics=True)
    narrower = dataclasses.replace(narrower, physics=PhysicsConfig(finger_open=0.035))
    assert train_lib.train(narrower, make_env=reach_envs)["env_steps"] == 15 * chunk
    assert f"physics changed at step {14 * chunk:,}: finger_open 0.05 -> 0.035" in capsys.readouterr().err
    assert json.loads((tmp_path / "run" / "config.json").read_text())["physics"]["finger_open"] == 0.035


def test_an_opening_runs_at_its_sizes_to_its_env_steps_across_a_resume(tmp_path, capsys):
    chunk = NUM_ENVS * CHUNK_STEPS
    opening = OpeningConfig(steps=5 * chunk, num_envs=2 * NUM_ENVS, batch_size=64, updates_per_step=2, capacity=3200)
    config = tiny_config(tmp_path / "run", 8 * chunk, opening=opening, max_minutes=1e-6)  # one chunk, then stop
    assert train_lib.train(config, make_env=reach_envs)["env_steps"] == 2 * chunk
    config = dataclasses.replace(config, resume=True, max_minutes=None)
    assert train_lib.train(config, make_env=reach_envs)["env_steps"] == 8 * chunk
    records = read_metrics(tmp_path / "run")
    # The opening ends on the first of its chunks (of 2 x 80 env steps) to reach 400.
    assert [r["env_steps"] for r in records if r["kind"] == "train"] == [160, 320, 480, 560, 640]
    stages = [(r["env_steps"], r["num_envs"], r["batch_size"], r["updates_per_step"]) for r in records
              if r["kind"] == "stage"]  # fmt: skip
    assert stages == [(0, 16, 64, 2), (160, 16, 64, 2), (480, 8, 32, 1)]
    assert "opening over at 480 env steps" in capsys.readouterr().err
    assert json.loads((tmp_path / "run" / "config.json").read_text())["opening"]["steps"] == 5 * chunk


def test_an_openings_config_trains_at_its_sizes_until_its_env_steps():
    opening = OpeningConfig(steps=1000, num_envs=1024, batch_size=4096, updates_per_step=8, capacity=2_000_000)
    config = TrainConfig(opening=opening)
    early = config.regime_at(999)
    assert (early.num_envs, early.batch_size, early.updates_per_step) == (1024, 4096, 8)
    assert early.buffer == dataclasses.replace(config.buffer, capacity=2_000_000) and early.opening.steps == 0
    assert early.agent == config.agent and early.starts == config.starts and early.physics == config.physics
    assert config.regime_at(1000) is config and TrainConfig().regime_at(0) == TrainConfig()


def test_the_logs_head_names_the_openings_envs_beside_the_runs():
    opening = OpeningConfig(steps=5_000_000, num_envs=1024)
    head = train_lib.describe(TrainConfig(blocks=6, num_envs=256, opening=opening))
    assert "to 6 blocks" in head and "256 envs (1024 in the opening to 5,000,000 env steps) on " in head
    assert "opening" not in train_lib.describe(TrainConfig(num_envs=256))


def test_sigterm_saves_and_returns(tmp_path):
    config = tiny_config(tmp_path / "run", 10**7, eval_every=10**6)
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


def test_max_minutes_ends_the_segment_after_one_chunk_with_a_checkpoint(tmp_path):
    chunk = NUM_ENVS * CHUNK_STEPS
    config = tiny_config(tmp_path / "run", 100 * chunk, eval_every=10**6, max_minutes=1e-6)
    summary = train_lib.train(config, make_env=reach_envs)
    assert summary["stopped"] and not summary["done"] and summary["env_steps"] == chunk
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    assert checkpointer.latest_step() == chunk
    checkpointer.close()


def test_a_run_cut_into_one_chunk_segments_evaluates_where_an_uncut_run_does(tmp_path):
    """Evaluations every 2 chunks + 1 env step fall on every third chunk; a segment that
    ends on one evaluates before it stops, and the resumed ones keep the schedule."""
    chunk = NUM_ENVS * CHUNK_STEPS
    for segment in range(6):
        config = tiny_config(
            tmp_path / "run", 6 * chunk, resume=segment > 0, eval_every=2 * chunk + 1, max_minutes=1e-6
        )
        summary = train_lib.train(config, make_env=reach_envs)
        assert summary["env_steps"] == (segment + 1) * chunk
    evals = [r["env_steps"] for r in read_metrics(tmp_path / "run") if r["kind"] == "eval"]
    assert evals == [3 * chunk, 6 * chunk]


def test_a_stop_after_an_evaluation_that_advances_waits_for_resume_in_the_next_stage(tmp_path):
    chunk = NUM_ENVS * CHUNK_STEPS
    config = tiny_config(
        tmp_path / "run", 100 * chunk, curriculum="sequential", advance_threshold=0.0, max_minutes=1e-6
    )
    summary = train_lib.train(config, make_env=reach_envs)
    assert summary["stopped"] and not summary["done"] and summary["env_steps"] == chunk
    checkpointer = Checkpointer(tmp_path / "run" / "checkpoints")
    _, _, meta = checkpointer.restore(train_lib.SAC(AgentConfig(mp_rounds=1), SLOTS).init(jax.random.key(5)))
    checkpointer.close()
    assert meta["progress"]["stage"] == 1 and meta["progress"]["env_steps"] == chunk


def test_help_documents_every_flag(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "1000")  # wide enough that rich wraps no help line
    with pytest.raises(SystemExit) as exit:
        train_lib.main(["--help"])
    assert exit.value.code == 0
    text = capsys.readouterr().out
    for flag in ["--curriculum", "--arch", "--mp-rounds", "--num-envs", "--batch-size", "--updates-per-step",
                 "--total-steps", "--seed", "--run-dir", "--resume", "--eval-every", "--eval-episodes",
                 "--advance-threshold", "--preset", "--max-minutes", "--devices", "--grasp-start-prob",
                 "--grasp-start-height", "--pregrasp-start-prob", "--pregrasp-start-spread", "--placed-start-prob",
                 "--pad-friction", "--finger-kp", "--opening.steps", "--opening.num-envs"]:  # fmt: skip
        assert flag in text, flag
    assert "Parallel environments" in text  # field docstrings are the help
    # A docstring's indented continuation lines join into one paragraph (stackjax.cli).
    assert "saving a checkpoint after the running chunk" in text


def test_smoke_preset_is_small_and_visits_every_stage():
    smoke = train_lib.PRESETS["smoke"]
    assert smoke.num_envs <= 8 and smoke.total_steps <= 5000 and smoke.advance_threshold == 0.0
    assert json.loads(json.dumps(train_lib.config_to_dict(smoke)))["blocks"] == 2


@pytest.mark.parametrize("installed", [True, False])
def test_gpu_preset_takes_warp_where_it_is_installed_and_the_cpu_preset_never(monkeypatch, installed):
    monkeypatch.setattr(train_lib, "warp_installed", lambda: installed)
    assert train_lib.parse_args(["--preset", "gpu"]).impl == ("warp" if installed else "jax")
    assert train_lib.parse_args(["--preset", "gpu", "--impl", "jax"]).impl == "jax"
    assert train_lib.parse_args(["--preset", "cpu"]).impl == "jax"
