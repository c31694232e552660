"""Evaluation of a trained policy: success over parallel episodes, on the task it was
trained on or zero-shot on others (more blocks, multiple towers, pyramids), and an
offscreen video of one episode.

  python -m stackjax.evaluate --checkpoint checkpoints/tower6 --task tower --blocks 6 --episodes 100 --json
  python -m stackjax.evaluate --run-dir runs/x --task pyramid --blocks 6 --video pyramid.mp4
  python -m stackjax.evaluate --run-dir runs/x --video off.mp4 --video-of off_table_during_stacking

The ReNN's weights do not depend on the number of block slots, so a policy trained on
N blocks reads any other number; an MLP reads at most the slots it was trained with.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import os
import pathlib
import sys
import time
import warnings
from collections.abc import Callable
from typing import Literal

import jax
import numpy as np

from stackjax import compile_cache
from stackjax.agent.sac import SAC, SACState
from stackjax.checkpoint import Checkpointer, saved_steps
from stackjax.cli import exit_with_error, parse_or_exit, require_in_range, require_one_of, require_positive
from stackjax.config import MAX_BLOCKS, TASKS, AgentConfig, EnvConfig, Impl, PhysicsConfig, Task
from stackjax.env.goals import has_lifted_goal
from stackjax.env.reward import DELTA
from stackjax.env.stack import StackEnv, count_placed
from stackjax.failures import MODES, episode_modes
from stackjax.provenance import device_name, utc_now, versions

VIDEO_FPS = 25  # one frame per 0.04 s control step: real time
VIDEO_OF = ("first", "failed", *MODES)  # which episode --video shows
VideoOf = Literal[VIDEO_OF]  # tyro lists and checks the choices


def make_evaluator(
    env,
    sac: SAC,
    num_episodes: int,
    deterministic: bool = True,
    record: bool = False,
) -> Callable[[SACState, jax.Array], dict]:
    """A pure function (agent, key) -> {"success" [E] bool, "blocks_placed" [E],
    "lifted_goal" [E] bool (`has_lifted_goal`), "high_goal" [E] bool (a goal more than
    DELTA up, out of a pushed cube's reach)} over one episode in each of
    `num_episodes` parallel envs. With `record`, also every
    episode's trajectory, for videos, failure modes and attention maps: the
    observation before each step "obs" [T, E, ...] and its joint positions "qpos"
    [T, E, nq] (the start, then after steps 1 .. T - 1: step T auto-resets), the block
    positions after each step "block_pos" [T, E, K, 3], blocks placed "placed" [T, E],
    "goals" [E, K, 3] and "masks" [E, K]. The agent's evaluated actor
    (`eval_actor_params`) plays; stochastic evaluation samples it without the
    epsilon-random actions of training."""
    policy = sac if deterministic else dataclasses.replace(sac, config=_no_epsilon(sac.config))

    def evaluate(agent: SACState, key: jax.Array) -> dict:
        key_reset, key_act = jax.random.split(key)
        state = jax.vmap(env.reset)(jax.random.split(key_reset, num_episodes))

        def body(state, key):
            action = policy.act(agent, state.obs, key, deterministic=deterministic, evaluation=True)
            next_state = jax.vmap(env.step)(state, action)
            trajectory = (state.obs, state.data.qpos, next_state.final_obs.block_pos) if record else None
            return next_state, (next_state.success, count_placed(next_state.final_obs), trajectory)

        # Every env has all its cubes active, so every episode ends on the last step.
        steps = jax.random.split(key_act, env.max_episode_steps)
        _, (success, placed, trajectory) = jax.lax.scan(body, state, steps)
        result = {"success": success[-1], "blocks_placed": placed[-1]}  # [E], [E]
        result["lifted_goal"] = has_lifted_goal(state.obs.goal, state.obs.mask)  # [E]
        result["high_goal"] = has_lifted_goal(state.obs.goal, state.obs.mask, min_lift=DELTA)  # [E]
        if record:
            obs, qpos, block_pos = trajectory
            result |= {"obs": obs, "qpos": qpos, "block_pos": block_pos, "placed": placed}
            result |= {"goals": state.obs.goal, "masks": state.obs.mask}
        return result

    return evaluate


def policy_env(sac: SAC, trained: dict, task: str, blocks: int, episodes: int, impl: str = "jax") -> StackEnv:
    """The scene a loaded policy (`load_policy`, which also gives its training config
    `trained`) plays `episodes` parallel episodes of `task` with `blocks` cubes in: the
    physics it was trained with, its observations padded to the policy's slots."""
    config = EnvConfig(
        task=task, num_blocks=blocks, max_blocks=sac.num_slots, impl=impl, physics=trained_physics(trained)
    )
    return StackEnv(config, num_worlds=episodes)


def trained_physics(trained: dict) -> PhysicsConfig:
    """The physics a run was trained with, from its config (`load_policy`); runs older
    than the record had the defaults. ValueError if this version cannot build it."""
    try:
        return PhysicsConfig(**trained.get("physics", {}))
    except (TypeError, ValueError) as error:
        raise ValueError(f"checkpoint: its physics does not build here ({error})") from None


def run_episodes(
    env: StackEnv, sac: SAC, agent: SACState, episodes: int, seed: int, deterministic: bool = True, record: bool = False
) -> dict:
    """One compiled evaluation (`make_evaluator`) of `episodes` parallel episodes, on the host."""
    evaluate = jax.jit(make_evaluator(env, sac, episodes, deterministic, record))
    return jax.device_get(evaluate(agent, jax.random.key(seed)))


def summarize(result: dict) -> dict:
    """Host-side success rate and mean blocks placed of an evaluator's output, and the
    success rates of its episodes whose goals all rest on the table, of those with a
    goal above it, and of those with a goal more than DELTA up (each only where there
    are such episodes): a pick-and-place policy that pushes but cannot yet lift scores
    about 1, 0.1 and 0 (air goals lifted by less than the 5 cm tolerance can be pushed to)."""
    success, lifted, high = (np.asarray(result[k]) for k in ("success", "lifted_goal", "high_goal"))
    summary = {"success_rate": float(np.mean(success)), "mean_blocks_placed": float(np.mean(result["blocks_placed"]))}
    for name, episodes in (("table_goals", ~lifted), ("lifted_goals", lifted), ("high_goals", high)):
        if episodes.any():
            summary[f"success_{name}"] = float(np.mean(success[episodes]))
    return summary


def _no_epsilon(config: AgentConfig) -> AgentConfig:
    return dataclasses.replace(config, random_action_prob=0.0)


# -- video -----------------------------------------------------------------------------


def check_renderer(env: StackEnv) -> None:
    """Raise ValueError unless MuJoCo can render offscreen here (MUJOCO_GL picks the
    backend before mujoco is imported: egl with an NVIDIA driver, osmesa on a CPU)."""
    import mujoco

    try:
        mujoco.Renderer(env.mj_model, 16, 16).close()
    except Exception as error:  # GLFW, EGL and OSMesa each fail in their own way
        backend = os.environ.get("MUJOCO_GL", "unset")
        raise ValueError(
            f"video: MuJoCo cannot render offscreen with MUJOCO_GL={backend} ({type(error).__name__}: {error}); "
            "set MUJOCO_GL=egl (GPU) or MUJOCO_GL=osmesa (CPU)"
        ) from None


def render_frames(
    env: StackEnv, result: dict, episode: int, steps=None, height: int = 240, width: int = 320
) -> list[np.ndarray]:
    """Frames [H, W, 3] of one episode of a recorded evaluation (`make_evaluator(...,
    record=True)`), at `steps` (None: every step), rendered offscreen from the front
    camera with each goal drawn as a translucent cube in its block's colour."""
    import mujoco

    model = copy.deepcopy(env.mj_model)
    goal, mask = result["goals"][episode], result["masks"][episode]
    for i in range(env.num_blocks):
        if mask[i]:
            model.site_pos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"goal{i}")] = goal[i]
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, height, width)
    qpos = result["qpos"][:, episode]  # [T, nq]
    frames = []
    for q in qpos if steps is None else qpos[np.asarray(steps)]:
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, camera="front")
        frames.append(renderer.render().copy())
    renderer.close()
    return frames


def choose_episode(modes: list[str], which: str) -> int | None:
    """The first episode whose outcome (`episode_modes`) fits `which` of VIDEO_OF:
    "first" any, "failed" any but "success", else that failure mode; None if none does."""
    for episode, mode in enumerate(modes):
        if which == "first" or mode == which or (which == "failed" and mode != "success"):
            return episode
    return None


def render_video(env: StackEnv, result: dict, path: pathlib.Path, episode: int = 0) -> int:
    """Write one episode of a recorded evaluation to an mp4 at real time; returns the
    number of frames."""
    import imageio.v2 as imageio

    frames = render_frames(env, result, episode)
    path.parent.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():  # imageio-ffmpeg forks ffmpeg; harmless here
        warnings.filterwarnings("ignore", message="os.fork")
        imageio.mimwrite(path, frames, fps=VIDEO_FPS, macro_block_size=16)
    return len(frames)


# -- checkpoints -----------------------------------------------------------------------


def load_policy(checkpoint: pathlib.Path, num_blocks: int) -> tuple[SAC, SACState, dict]:
    """(agent, its state, the training config as a dict) from a checkpoint directory:
    a run's `checkpoints/` (newest step), one step of it, or a run dir. Raises
    ValueError if there is none or it cannot read `num_blocks`."""
    directory, step = _checkpoint_location(checkpoint)
    checkpointer = Checkpointer(directory)
    try:
        meta = checkpointer.restore_meta(step)
        trained = meta["config"]
        agent_config = AgentConfig(**trained["agent"])
        slots = trained["blocks"]
        if num_blocks > slots:
            if agent_config.arch != "renn":
                raise ValueError(
                    f"blocks: an {agent_config.arch} policy trained on {slots} slots reads at most {slots}"
                )
            slots = num_blocks
        sac = SAC(agent_config, slots)
        agent, _, _ = checkpointer.restore(sac.init(jax.random.key(0)), step)
    finally:
        checkpointer.close()
    return sac, agent, trained


def checkpoint_progress(checkpoint: pathlib.Path) -> dict:
    """Where training stood at a checkpoint (as `load_policy` finds it): its env steps
    and the last curriculum stage it passed (None before the first)."""
    directory, step = _checkpoint_location(checkpoint)
    checkpointer = Checkpointer(directory)
    try:
        progress = checkpointer.restore_meta(step)["progress"]
    finally:
        checkpointer.close()
    passed = progress["stages"]
    return {"env_steps": progress["env_steps"], "last_stage_passed": passed[-1]["name"] if passed else None}


def _checkpoint_location(path: pathlib.Path) -> tuple[pathlib.Path, int | None]:
    path = pathlib.Path(path)
    if (path / "checkpoints").is_dir():
        path = path / "checkpoints"
    if path.name.isdigit() and path.is_dir():
        return path.parent, int(path.name)
    if not saved_steps(path):
        raise ValueError(f"checkpoint: no checkpoint in {path}")
    return path, None


# -- CLI -------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class EvalArgs:
    """Evaluate a trained policy; prints success (and writes a video)."""

    checkpoint: pathlib.Path | None = None
    """A run's checkpoint directory (newest step) or one step of it."""
    run_dir: pathlib.Path | None = None
    """A training run dir: its newest checkpoint (instead of --checkpoint)."""
    task: Task = "tower"
    """Goal distribution: pick_and_place, tower, multi_tower or pyramid."""
    blocks: int = 6
    """Cubes per episode (1-9), also more than the policy was trained on (ReNN)."""
    episodes: int = 100
    """Episodes, run in parallel."""
    seed: int = 0
    """Random seed of the episodes."""
    stochastic: bool = False
    """Sample the policy instead of taking its mean action."""
    live_actor: bool = False
    """Play the live actor instead of the averaged one the run evaluated (they differ
    only for runs trained with --eval-actor-tau below 1)."""
    json: bool = False
    """Print one JSON object instead of a sentence."""
    video: pathlib.Path | None = None
    """Also render one episode offscreen to this mp4 file."""
    video_of: VideoOf = "first"
    """Which episode --video shows: the first, the first failed one or the first of a
    failure mode of stackjax.failures."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp."""


def _check(args: EvalArgs) -> None:
    if (args.checkpoint is None) == (args.run_dir is None):
        raise ValueError("checkpoint: give exactly one of --checkpoint or --run-dir")
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_one_of("task", args.task, TASKS)
    require_positive(args, "episodes")
    if args.video is not None and args.video.suffix != ".mp4":
        raise ValueError(f"video must be an .mp4 file; got {args.video}")
    if args.video_of != "first" and args.video is None:
        raise ValueError("video_of: needs --video")


def main(argv: list[str] | None = None) -> None:
    compile_cache.enable()
    args = parse_or_exit(EvalArgs, argv, check=_check)
    fields = {f.name for f in dataclasses.fields(EvalArgs)}
    try:
        sac, agent, trained = load_policy(args.checkpoint or args.run_dir, args.blocks)
        env = policy_env(sac, trained, args.task, args.blocks, args.episodes, args.impl)
        if args.video is not None:
            check_renderer(env)
    except ValueError as error:
        exit_with_error(str(error), fields)
    if args.live_actor:
        agent = agent.replace(eval_actor_params=agent.actor_params)
    start = time.perf_counter()
    video = args.video is not None
    output = run_episodes(env, sac, agent, args.episodes, args.seed, not args.stochastic, record=video)
    result = summarize(output)
    record = {
        "task": args.task,
        "blocks": args.blocks,
        "episodes": args.episodes,
        **result,
        "trained_blocks": trained["blocks"],
        "arch": sac.config.arch,
        "stochastic": args.stochastic,
        "actor": "live" if args.live_actor or sac.config.eval_actor_tau == 1.0 else "averaged",
        "seed": args.seed,
        "wall_s": round(time.perf_counter() - start, 2),
        "device": device_name(),
        "date": utc_now(),
        "versions": versions(),
    }
    if video:
        modes = episode_modes(output)
        episode = choose_episode(modes, args.video_of)
        if episode is None:
            print(f"video: no episode of {args.episodes} is {args.video_of}; none written", file=sys.stderr)
            record["video"] = None
        else:
            record |= {"video": str(args.video), "video_episode": episode, "video_outcome": modes[episode]}
            record["video_frames"] = render_video(env, output, args.video, episode)
    if args.json:
        print(json.dumps(record))
    else:
        print(
            f"{args.task} {args.blocks} blocks: success {record['success_rate']:.1%} over {args.episodes} episodes, "
            f"{record['mean_blocks_placed']:.2f} blocks placed on average"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
