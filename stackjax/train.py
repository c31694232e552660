"""Training: a whole iteration as one XLA program (PureJaxRL-style), wrapped in a
host loop that only logs, evaluates, checkpoints and switches curriculum stages.

`make_train(config, stage)` returns pure functions: `init(key, agent, warmup) ->
TrainState` and `train_chunk(TrainState) -> (TrainState, metrics)`, a `lax.scan` over
iterations of (vmapped env step of all envs -> HER buffer insert -> K scanned SAC
updates). The host loop compiles one chunk per stage ahead of time, with the state
donated.

  python -m stackjax.train --blocks 6                 # the paper's sequential curriculum
  python -m stackjax.train --preset smoke --blocks 2  # a CPU run of a few minutes

SAC: https://arxiv.org/abs/1812.05905; HER: https://arxiv.org/abs/1707.01495; ReNN and
the curriculum: Li et al., ICRA 2020, https://arxiv.org/abs/1912.11032.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import signal
import sys
import time
from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct
from jax.sharding import Mesh
from jax.sharding import PartitionSpec as P

from stackjax import compile_cache, parallel
from stackjax.agent.sac import SAC, SACState, params_finite
from stackjax.checkpoint import Checkpointer
from stackjax.cli import exit_with_error, parse_or_exit
from stackjax.config import PhysicsConfig, TrainConfig
from stackjax.curriculum import Stage, make_stages
from stackjax.env.stack import StackEnv, count_placed, warp_installed
from stackjax.evaluate import make_evaluator, summarize
from stackjax.her import BufferState, describe_batch, make_her_buffer
from stackjax.logger import RunLogger, truncate_metrics
from stackjax.provenance import device_name, utc_now, versions

# gpu: TrainConfig's defaults, the recipe that passed tower 4 on one H200 at 5.3k env-steps/s
# (experiments/results/LOG.md, twenty-third session). cpu: the same replay ratio (16 sampled
# transitions per env step) at 16 envs, as checkpoints/ up to tower 3 were trained.
PRESETS: dict[str, TrainConfig] = {
    "gpu": TrainConfig(preset="gpu"),
    "cpu": dataclasses.replace(
        TrainConfig(),
        preset="cpu",
        num_envs=16,
        updates_per_step=1,
        chunk_steps=25,
        eval_every=100_000,
        eval_episodes=64,
    ),
    "smoke": dataclasses.replace(
        TrainConfig(),
        preset="smoke",
        blocks=2,
        num_envs=8,
        batch_size=64,
        updates_per_step=1,
        total_steps=2_400,
        chunk_steps=25,
        eval_every=400,
        eval_episodes=8,
        advance_threshold=0.0,  # every evaluation advances: the run visits every stage
        buffer=dataclasses.replace(TrainConfig().buffer, capacity=20_000),
    ),
}
PLATEAU_GAIN = 0.05  # success gain that counts as progress for --advance-patience (about 1 s.e. at 100 episodes)
# Fields a resume must match: they fix the shapes of what a checkpoint holds, which stage
# its stage index means, or the scene its policy was trained in.
RESUME_MATCH_FIELDS = ("blocks", "curriculum", "air_heights", "physics")
AGENT_SHAPE_FIELDS = ("arch", "mp_rounds", "embed_size", "head_size", "mlp_size")


@struct.dataclass
class TrainState:
    agent: SACState
    env: Any  # the env's State, batched [E]
    buffer: BufferState
    key: jax.Array
    warmup_left: jax.Array  # [] int32: vectorised env steps left in which only the critics learn


@dataclasses.dataclass(frozen=True)
class Trainer:
    """The pure functions of one curriculum stage and their static sizes."""

    init: Callable[[jax.Array, SACState, jax.Array], TrainState]
    train_chunk: Callable[[TrainState], tuple[TrainState, dict]]
    evaluate: Callable[[SACState, jax.Array], dict]
    env_steps_per_chunk: int
    updates_per_chunk: int


def make_train(config: TrainConfig, stage: Stage, env=None, eval_env=None, mesh: Mesh | None = None) -> Trainer:
    """Training functions for `stage`; `env` / `eval_env` override the StackEnvs the
    stage's configs describe (tests pass a PointReach). With a `mesh` of several
    devices, each device steps `num_envs / devices` envs into its own buffer rows and
    draws `batch_size / devices` of each batch (`stackjax.parallel`); the agent is
    replicated and every device applies the mean gradient."""
    devices = 1 if mesh is None else mesh.size
    axis = parallel.AXIS if devices > 1 else None
    # Per-device sizes; the functions below see only their device's share.
    num_envs = parallel.split_evenly(config.num_envs, devices, "num_envs")
    batch_size = parallel.split_evenly(config.batch_size, devices, "batch_size")
    num_updates = config.updates_per_step
    if env is None:
        shared = eval_env is None and stage.eval_env == stage.env  # one env trains and evaluates
        env = StackEnv(stage.env, num_worlds=max(num_envs, config.eval_episodes) if shared else num_envs)
        eval_env = env if shared else eval_env
    if eval_env is None:
        eval_env = StackEnv(stage.eval_env, num_worlds=config.eval_episodes)
    sac = SAC(config.agent, config.blocks, axis_name=axis)
    local_buffer = dataclasses.replace(config.buffer, capacity=config.buffer.capacity // devices)
    buffer = make_her_buffer(local_buffer, num_envs, env.max_episode_steps, env.num_slots, env.num_blocks)

    def init(key: jax.Array, agent: SACState, warmup: jax.Array) -> TrainState:
        """`warmup` []: the first vectorised env steps in which only the critics learn
        (`TrainConfig.critic_warmup_steps`)."""
        key_env, key_train = jax.random.split(key)
        reset_keys = parallel.device_rows(lambda k, shape: jax.random.split(k, shape[0]), key_env, (num_envs,), axis)
        env_state = jax.vmap(env.reset)(reset_keys)
        # reset returns final_obs = obs; a donated state needs every leaf in its own buffer
        env_state = env_state.replace(final_obs=jax.tree.map(jnp.copy, env_state.final_obs))
        warmup_left = jnp.asarray(warmup, jnp.int32)
        return TrainState(agent=agent, env=env_state, buffer=buffer.init(), key=key_train, warmup_left=warmup_left)

    def learn(agent: SACState, buffer_state: BufferState, key: jax.Array, train_actor: jax.Array):
        key_sample, key_update = jax.random.split(key)
        # Every update's batch in one draw: the buffer does not change between the
        # updates, and on a GPU one sample of U x B costs about what one of B does.
        batch = buffer.sample(buffer_state, parallel.device_key(key_sample, axis), num_updates * batch_size)
        batches = jax.tree.map(lambda x: x.reshape(num_updates, batch_size, *x.shape[1:]), batch)  # [U, B, ...]
        agent, metrics = sac.update_many(agent, batches, key_update, train_actor)
        return agent, metrics | parallel.mean(describe_batch(batch), axis)

    def iteration(state: TrainState, _):
        key, key_act, key_learn = jax.random.split(state.key, 3)
        obs = state.env.obs
        action = sac.act(state.agent, obs, key_act)  # [E, 4]
        env_state = jax.vmap(env.step)(state.env, action)
        # Transitions of envs whose physics blew up never enter the buffer.
        valid = ~env_state.blown_up  # [E]
        buffer_state = buffer.add(state.buffer, obs, action, env_state.final_obs, env_state.truncated, valid)
        agent = sac.observe(state.agent, obs)
        # No update until the buffer (every device's) holds a finished episode.
        can_learn = parallel.all_true(buffer.can_sample(buffer_state), axis)
        train_actor = state.warmup_left <= 0
        learn_args = (agent, buffer_state, key_learn, train_actor)
        skip_metrics = jax.tree.map(jnp.zeros_like, jax.eval_shape(learn, *learn_args)[1])
        agent, learn_metrics = jax.lax.cond(can_learn, learn, lambda a, *_: (a, skip_metrics), *learn_args)
        ended = env_state.truncated & valid  # [E]
        counts = {
            "blown_up": jnp.sum(env_state.blown_up),
            "episodes": jnp.sum(ended),
            "successes": jnp.sum(ended & env_state.success),
            "blocks_placed": jnp.sum(jnp.where(ended, count_placed(env_state.final_obs), 0)),
        }
        episodes = parallel.total(counts, axis) | {"reward": parallel.mean(jnp.mean(env_state.reward), axis)}
        warmup_left = jnp.maximum(state.warmup_left - 1, 0)
        new_state = TrainState(agent=agent, env=env_state, buffer=buffer_state, key=key, warmup_left=warmup_left)
        return new_state, (learn_metrics, can_learn, episodes)

    def train_chunk(state: TrainState) -> tuple[TrainState, dict]:
        state, (learn_metrics, learned, episodes) = jax.lax.scan(iteration, state, None, config.chunk_steps)
        weight = learned.astype(jnp.float32)  # [chunk]
        skipped = learn_metrics.pop("skipped_updates")  # [chunk] non-finite updates skipped
        metrics = {name: jnp.sum(v * weight) / jnp.maximum(jnp.sum(weight), 1.0) for name, v in learn_metrics.items()}
        metrics["skipped_updates"] = jnp.sum(skipped * weight)
        metrics["params_finite"] = params_finite(state.agent)
        metrics |= {name: jnp.sum(v) for name, v in episodes.items() if name != "reward"}
        metrics |= {
            "reward": jnp.mean(episodes["reward"]),
            "updates": jnp.sum(learned) * num_updates,
            "buffer_transitions": parallel.total(buffer.num_transitions(state.buffer), axis),
        }
        return state, metrics

    if axis is not None:
        # Envs and buffer rows split along their leading axis; agent and key replicated.
        # MJX's solver mixes device-varying and replicated values in one lax.cond,
        # which shard_map's replication check rejects: the check is off, and
        # tests/test_parallel.py checks that the agent stays the same on every device.
        spec = TrainState(agent=P(), env=P(axis), buffer=P(axis), key=P(), warmup_left=P())
        shard = lambda f, in_specs, out_specs: jax.shard_map(
            f, mesh=mesh, in_specs=in_specs, out_specs=out_specs, check_vma=False
        )
        init = shard(init, (P(), P(), P()), spec)
        train_chunk = shard(train_chunk, (spec,), (spec, P()))
    return Trainer(
        init=init,
        train_chunk=train_chunk,
        # evaluation runs the whole agent on the whole set of episodes, unsharded
        evaluate=make_evaluator(eval_env, SAC(config.agent, config.blocks), config.eval_episodes),
        env_steps_per_chunk=config.chunk_steps * config.num_envs,
        updates_per_chunk=config.chunk_steps * num_updates,
    )


# -- the host loop -----------------------------------------------------------------------


@dataclasses.dataclass
class Progress:
    """Host-side counters, saved with every checkpoint (Python ints: no overflow)."""

    stage: int = 0
    env_steps: int = 0
    stage_env_steps: int = 0
    evals: int = 0
    wall_s: float = 0.0
    done: bool = False
    last_success: float | None = None
    stage_best: float = 0.0  # the current stage's last evaluation success that beat the one before by PLATEAU_GAIN
    evals_since_best: int = 0  # evaluations of the current stage since then
    stage_evals: int = 0  # evaluations of the current stage: the progress bar shows no other stage's success
    stages: list = dataclasses.field(default_factory=list)  # finished: name, env_steps, wall_s, success


def end_of_stage(progress: Progress, success: float, config: TrainConfig, last: bool) -> str | None:
    """Count an evaluation's `success` into the stage's best and its evaluations since;
    return why the stage ends now ("threshold" or "plateau") or None. The last stage
    ends only at the threshold, and only with stop_at_threshold."""
    if success >= progress.stage_best + PLATEAU_GAIN - 1e-9:  # 5 more episodes in 100 count, rounding aside
        progress.stage_best, progress.evals_since_best = success, 0
    else:
        progress.evals_since_best += 1
    if last:
        return "threshold" if config.stop_at_threshold and success >= config.advance_threshold else None
    if success >= config.advance_threshold:
        return "threshold"
    patience = config.advance_patience
    # A plateau needs some success first: a stage still at 0 % has not begun to converge.
    if patience is not None and progress.stage_best > 0 and progress.evals_since_best >= patience:
        return "plateau"
    return None


def warmup_iterations(config: TrainConfig, progress: Progress) -> int:
    """Vectorised env steps of the current stage's critic warm-up still to run (none in
    the first stage; a resumed stage runs only what is left of it)."""
    left = config.critic_warmup_steps - progress.stage_env_steps if progress.stage > 0 else 0
    return max(0, -(-left // config.num_envs))


def default_run_dir(config: TrainConfig) -> pathlib.Path:
    return pathlib.Path("runs") / f"{config.curriculum}-{config.agent.arch}-blocks{config.blocks}-seed{config.seed}"


def config_to_dict(config: TrainConfig) -> dict:
    return json.loads(json.dumps(dataclasses.asdict(config), default=str))


def check_resumable(config: TrainConfig, trained: dict) -> list[str]:
    """Raise ValueError if a checkpoint trained with `trained` cannot continue as
    `config`; returns the physics fields that change (as "name a -> b"), which only
    --resume-new-physics allows."""
    # A field newer than the checkpoint had its class's default then: the scene's, not training's.
    now, default = config_to_dict(config), config_to_dict(TrainConfig(physics=PhysicsConfig()))
    changed = []
    for name in RESUME_MATCH_FIELDS:
        before = trained.get(name, default[name])
        if not isinstance(before, dict):
            if before != now[name]:
                raise ValueError(f"resume: the checkpoint has {name}={before!r}; got {now[name]!r}")
            continue
        before = {**default[name], **before}  # the same for the fields of a nested config
        differ = [
            f"{field} {before[field]!r} -> {value!r}" for field, value in now[name].items() if before[field] != value
        ]
        if name == "physics" and config.resume_new_physics:
            changed = differ
        elif differ:
            hint = " (--resume-new-physics lets the physics change)" if name == "physics" else ""
            raise ValueError(f"resume: the checkpoint's {name} differs: {', '.join(differ)}{hint}")
    for name in AGENT_SHAPE_FIELDS:
        if trained["agent"][name] != now["agent"][name]:
            raise ValueError(
                f"resume: the checkpoint has {name}={trained['agent'][name]!r}; got {now['agent'][name]!r}"
            )
    return changed


class TrainingDiverged(RuntimeError):
    """Losses or parameters went non-finite; the run stopped without saving."""


class StopRequest:
    """SIGINT / SIGTERM set a flag; the loop saves a checkpoint after the running chunk
    (and its evaluation, if one is due) and returns."""

    def __init__(self):
        self.requested = False
        self._previous = {}

    def __enter__(self):
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, frame):
        self.requested = True

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def train(config: TrainConfig, make_env: Callable[[Stage], tuple[Any, Any]] | None = None) -> dict:
    """Run (or resume) training as `config` says; returns a summary. `make_env(stage)`
    may supply (env, eval_env) instead of the stage's StackEnvs."""
    run = _Run(config, make_env)
    try:
        with StopRequest() as stop:
            while not run.finished:
                run.train_stage(stop)
    finally:
        run.close()
    return run.summary()


class _Run:
    """The host side of one training run: progress, checkpoints and logs."""

    def __init__(self, config: TrainConfig, make_env):
        self.config, self.make_env = config, make_env
        self.run_dir = config.run_dir or default_run_dir(config)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.stages = make_stages(config)
        self.checkpointer = Checkpointer(self.run_dir / "checkpoints", writer=True)
        mesh = parallel.make_mesh(config.devices)
        self.mesh = mesh if mesh.size > 1 else None
        key_agent, self.key = jax.random.split(jax.random.key(config.seed))
        self.agent = SAC(config.agent, config.blocks).init(key_agent)
        self.progress = Progress()
        problems = []
        if config.resume:
            self.agent, self.key, meta, problems = self.checkpointer.restore_newest_readable(self.agent)
            physics_changes = check_resumable(config, meta["config"])
            self.progress = Progress(**meta["progress"])
            # What was logged after the checkpoint is redone: drop it so steps never go back.
            truncate_metrics(self.run_dir, self.progress.env_steps)
        (self.run_dir / "config.json").write_text(json.dumps(config_to_dict(config), indent=1) + "\n")
        self.logger = RunLogger(
            self.run_dir, config.total_steps, self.progress.env_steps, config.progress, resumed=config.resume
        )
        for problem in problems:
            self.logger.message(f"checkpoint {problem}: skipped")
        if config.resume:
            self.logger.message(f"resumed from step {self.progress.env_steps:,} in {self.checkpointer.directory}")
            if physics_changes:
                self.logger.message(
                    f"physics changed at step {self.progress.env_steps:,}: {', '.join(physics_changes)}"
                )
        self.process_started = time.perf_counter()
        self.started = self.process_started - self.progress.wall_s
        self.stopped = self.diverged = False

    @property
    def finished(self) -> bool:
        return self.stopped or self.progress.done or self.progress.env_steps >= self.config.total_steps

    def wall(self) -> float:
        return time.perf_counter() - self.started

    def out_of_time(self) -> bool:
        limit = self.config.max_minutes
        return limit is not None and time.perf_counter() - self.process_started >= 60 * limit

    def train_stage(self, stop: StopRequest) -> None:
        """Train the current stage until it advances, the budget ends or a stop is
        requested; the stage's agent carries on to the next."""
        progress = self.progress
        config = self.config.regime_at(progress.env_steps)  # the opening's sizes, until it ends
        in_opening = config is not self.config
        stage = self.stages[progress.stage]
        env, eval_env = self.make_env(stage) if self.make_env else (None, None)
        trainer = make_train(config, stage, env, eval_env, self.mesh)
        self.key, key_init, key_eval = jax.random.split(self.key, 3)
        if self.mesh is not None:  # a fresh or restored agent starts on one device
            self.agent, self.key = jax.device_put((self.agent, self.key), parallel.replicated(self.mesh))
            key_init, key_eval = jax.device_put((key_init, key_eval), parallel.replicated(self.mesh))
        warmup = warmup_iterations(config, progress)
        if warmup:
            self.logger.message(f"{stage.name}: the critics learn alone for {warmup * config.num_envs:,} env steps")
        state = jax.jit(trainer.init)(key_init, self.agent, jnp.int32(warmup))
        start = time.perf_counter()
        chunk = jax.jit(trainer.train_chunk, donate_argnums=0).lower(state).compile()
        evaluate = jax.jit(trainer.evaluate)
        compile_s = time.perf_counter() - start
        sizes = f"{config.num_envs} envs x {config.updates_per_step} updates of {config.batch_size}"
        if in_opening:
            sizes += f", the opening to {self.config.opening.steps:,} env steps"
        self.logger.message(
            f"stage {progress.stage + 1}/{len(self.stages)} {stage.name} at {sizes}: compiled in {compile_s:.1f} s"
        )
        self._log("stage", stage, compile_s=compile_s, num_envs=config.num_envs, batch_size=config.batch_size,
                  updates_per_step=config.updates_per_step)  # fmt: skip
        # Evaluations fall on whole chunks, every `period` env steps of the stage, so a
        # resumed stage keeps its uncut schedule.
        per_chunk = trainer.env_steps_per_chunk
        period = per_chunk * -(-config.eval_every // per_chunk)
        since_eval = progress.stage_env_steps % period
        while True:
            start = time.perf_counter()
            state, metrics = chunk(state)
            metrics = jax.device_get(metrics)
            seconds = time.perf_counter() - start
            self._check_health(metrics)
            progress.env_steps += trainer.env_steps_per_chunk
            progress.stage_env_steps += trainer.env_steps_per_chunk
            since_eval += trainer.env_steps_per_chunk
            self.agent, self.key = state.agent, state.key
            record = _train_record(metrics, seconds, trainer)
            self._log("train", stage, **record)
            success = progress.last_success if progress.stage_evals else None
            self.logger.progress(progress.env_steps, stage.name, record["env_steps_per_s"], success)
            budget_spent = progress.env_steps >= config.total_steps
            opening_over = in_opening and progress.env_steps >= self.config.opening.steps
            evaluated = advanced = False
            if since_eval >= period or budget_spent:  # before a stop, so that a segment's end loses no evaluation
                since_eval, evaluated = 0, True
                advanced = self._evaluate(stage, evaluate, jax.random.fold_in(key_eval, progress.evals))
                self.save()
            if (stop.requested or self.out_of_time()) and not progress.done:
                self.stopped = True  # also when the evaluation just advanced: the next stage waits for --resume
                if not evaluated:
                    self.save()
                self.logger.message(f"stopped: checkpoint at {progress.env_steps:,} env steps in {self.run_dir}")
                return
            if opening_over:
                self.logger.message(f"opening over at {progress.env_steps:,} env steps")
            if advanced or progress.done or budget_spent or opening_over:
                return  # the next stage, or the run's own sizes, compile anew

    def _check_health(self, metrics: dict) -> None:
        """Stop on non-finite parameters, or when every update of a chunk was skipped
        for a non-finite loss; the last checkpoint stays the last good one."""
        updates, skipped = int(metrics["updates"]), int(metrics["skipped_updates"])
        problem = None
        if not metrics["params_finite"]:
            problem = "non-finite parameters"
        elif updates and skipped == updates:
            problem = f"all {updates} updates of the chunk had non-finite losses, gradients or parameters"
        if problem:
            self.diverged = True
            latest = self.checkpointer.latest_step()
            kept = (
                f"the last good checkpoint is step {latest} in {self.checkpointer.directory}"
                if latest
                else "no checkpoint was written"
            )
            raise TrainingDiverged(f"training diverged after {self.progress.env_steps:,} env steps: {problem}; {kept}")

    def _evaluate(self, stage: Stage, evaluate, key) -> bool:
        """Evaluate, and finish the stage (or, in the last, the run) when `end_of_stage`
        says so. Returns whether the next stage starts."""
        progress = self.progress
        result = summarize(jax.device_get(evaluate(self.agent, key)))
        progress.evals += 1
        progress.stage_evals += 1
        progress.last_success = result["success_rate"]
        self._log("eval", stage, **{f"eval/{k}": v for k, v in result.items()})
        last = progress.stage == len(self.stages) - 1
        ended_by = end_of_stage(progress, result["success_rate"], self.config, last)
        if ended_by is None:
            return False
        progress.stages.append(
            {"name": stage.name, "env_steps": progress.env_steps, "wall_s": round(self.wall(), 1),
             "success": progress.last_success, "ended_by": ended_by}
        )  # fmt: skip
        patience = self.config.advance_patience
        why = f" (plateau: no gain of {PLATEAU_GAIN:.0%} in {patience} evaluations)" if ended_by == "plateau" else ""
        self.logger.message(
            f"{stage.name}: success {progress.last_success:.0%} after {progress.stage_env_steps:,} env steps{why}"
        )
        if last:
            progress.done = True
            return False
        progress.stage += 1
        progress.stage_env_steps = 0
        progress.stage_best, progress.evals_since_best, progress.stage_evals = 0.0, 0, 0
        return True

    def save(self) -> None:
        """Checkpoint the agent and progress at the current env step (once per step)."""
        if self.checkpointer.latest_step() == self.progress.env_steps:
            return
        self.progress.wall_s = self.wall()
        meta = {"progress": dataclasses.asdict(self.progress), "config": config_to_dict(self.config), "date": utc_now()}
        stage_ends = [stage["env_steps"] for stage in self.progress.stages]  # each stage's passing policy
        self.checkpointer.save(self.progress.env_steps, self.agent, self.key, meta, keep=stage_ends)

    def _log(self, kind: str, stage: Stage, **fields) -> None:
        p = self.progress
        self.logger.log({"kind": kind, "env_steps": p.env_steps, "stage": self.stages.index(stage),
                         "stage_name": stage.name, "wall_s": self.wall(), **fields})  # fmt: skip

    def close(self) -> None:
        if not self.diverged:
            self.save()
        self.checkpointer.close()
        self.logger.close()

    def summary(self) -> dict:
        p = self.progress
        return {
            "run_dir": str(self.run_dir),
            "env_steps": p.env_steps,
            "stage": self.stages[p.stage].name,
            "done": p.done,
            "stopped": self.stopped,
            "last_success": p.last_success,
            "stages": p.stages,
            "wall_s": round(self.wall(), 1),
        }


def _train_record(metrics: dict, seconds: float, trainer: Trainer) -> dict:
    """Chunk metrics as logged: rates, per-episode means and the update metrics."""
    metrics = dict(metrics)
    metrics["params_finite"] = float(metrics["params_finite"])
    episodes = int(metrics.pop("episodes"))
    successes, placed = int(metrics.pop("successes")), int(metrics.pop("blocks_placed"))
    updates = int(metrics.pop("updates"))
    counts = {"blown_up", "skipped_updates", "params_finite", "reward", "buffer_transitions"}
    return {
        "env_steps_per_s": trainer.env_steps_per_chunk / seconds,
        "updates_per_s": updates / seconds,
        "train/updates": updates,
        "train/episodes": episodes,
        "train/success_rate": successes / episodes if episodes else None,
        "train/mean_blocks_placed": placed / episodes if episodes else None,
        # a chunk without updates (the buffer still filling) has no update metrics
        **{f"train/{k}": float(v) if updates or k in counts else None for k, v in metrics.items()},
    }


# -- CLI ---------------------------------------------------------------------------------


def parse_args(argv: list[str]) -> TrainConfig:
    """The config from the command line, over the defaults of --preset (or of the
    device found: gpu if JAX sees one, else cpu)."""
    preset = _preset_in(argv) or ("gpu" if jax.default_backend() == "gpu" else "cpu")
    if preset not in PRESETS:
        exit_with_error(f"preset must be one of {', '.join(PRESETS)}; got {preset!r}", {"preset"})
    return parse_or_exit(TrainConfig, argv, check=_check, default=preset_defaults(preset))


def preset_defaults(preset: str) -> TrainConfig:
    """PRESETS[preset], on the warp implementation for gpu where warp-lang is installed:
    it keeps every fidelity test and the scripted expert's success on an H100, and steps
    a 6-cube scene over 10x faster than the jax implementation (README, Performance)."""
    defaults = PRESETS[preset]
    if preset == "gpu" and warp_installed():
        defaults = dataclasses.replace(defaults, impl="warp")
    return defaults


def _preset_in(argv: list[str]) -> str | None:
    for i, arg in enumerate(argv):
        if arg == "--preset" and i + 1 < len(argv):
            return argv[i + 1]
        if arg.startswith("--preset="):
            return arg.split("=", 1)[1]
    return None


def _check(config: TrainConfig) -> None:
    devices = parallel.make_mesh(config.devices).size
    for name in ("num_envs", "batch_size"):
        parallel.split_evenly(getattr(config, name), devices, name)
        if config.opening.steps:
            parallel.split_evenly(getattr(config.opening, name), devices, f"opening.{name}")
    if config.resume:
        directory = (config.run_dir or default_run_dir(config)) / "checkpoints"
        checkpointer = Checkpointer(directory) if directory.is_dir() else None
        if checkpointer is None or checkpointer.latest_step() is None:
            raise ValueError(f"resume: no checkpoint in {directory}")
        check_resumable(config, checkpointer.newest_readable_meta()["config"])


def describe(config: TrainConfig) -> str:
    """The run in one line, for the head of its log: what it trains, at what sizes, where."""
    envs = f"{config.num_envs} envs"
    if config.opening.steps:
        envs += f" ({config.opening.num_envs} in the opening to {config.opening.steps:,} env steps)"
    where = f"{config.devices or jax.device_count()} x {device_name()} ({jax.default_backend()})"
    return f"{config.curriculum} curriculum to {config.blocks} blocks, {config.agent.arch}, {envs} on {where}"


def main(argv: list[str] | None = None, make_env: Callable[[Stage], tuple[Any, Any]] | None = None) -> None:
    """The command line; `make_env` as in `train` (tests train a toy env through it)."""
    parallel.initialize_distributed()  # multi-host runs only: JAX_COORDINATOR_ADDRESS
    cache = compile_cache.enable()
    config = parse_args(sys.argv[1:] if argv is None else argv)
    print(f"stackjax: {describe(config)}; versions {versions()}; compile cache {cache or 'off'}", file=sys.stderr)
    try:
        summary = train(config, make_env)
    except TrainingDiverged as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(1) from None
    except ValueError as error:  # e.g. every checkpoint of the run dir unreadable
        exit_with_error(str(error), {"resume"})
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
