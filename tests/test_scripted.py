"""The scripted expert on the CPU at small episode counts (the GPU figures at 100+
episodes are in benchmarks/results/scripted_*.json)."""

import dataclasses
import json

import jax
import pytest

from stackjax import scripted
from stackjax.config import EnvConfig, PhysicsConfig
from stackjax.env.stack import StackEnv
from stackjax.scripted import ScriptedArgs, run


@pytest.mark.parametrize(
    ("task", "blocks", "episodes", "threshold"),
    [("pick_and_place", 1, 20, 0.95), ("tower", 2, 20, 0.9), ("pyramid", 3, 8, 0.75)],
)
def test_expert_success_on_cpu(task, blocks, episodes, threshold):
    result = run(ScriptedArgs(task=task, blocks=blocks, episodes=episodes, num_envs=episodes, seed=1))
    assert result["episodes"] == episodes
    assert result["success_rate"] >= threshold, result
    assert result["mean_blocks_placed"] >= threshold * blocks
    assert (result["task"], result["blocks"]) == (task, blocks)
    assert result["physics"] == dataclasses.asdict(PhysicsConfig())  # the scene it ran in


def test_random_policy_does_not_succeed_where_the_expert_does():
    """The success measure is not trivially satisfied: a random policy fails tower 2,
    which the expert builds (test_expert_success_on_cpu[tower-2...])."""
    env = StackEnv(EnvConfig(task="tower", num_blocks=2))
    num_envs = 16
    reset = jax.vmap(env.reset)

    @jax.jit
    def random_rollout(key):
        state = reset(jax.random.split(key, num_envs))
        keys = jax.random.split(key, env.config.max_episode_steps)

        def body(state, k):
            action = jax.random.uniform(k, (num_envs, 4), minval=-1, maxval=1)
            state = jax.vmap(env.step)(state, action)
            return state, state.success & state.truncated

        _, success = jax.lax.scan(body, state, keys)
        return success[-1]

    assert float(random_rollout(jax.random.key(0)).mean()) <= 0.1


def test_cli_prints_one_json_object(monkeypatch, capsys):
    """The command line parses into `run`'s arguments, physics flags included, and prints
    its result as one JSON line (`run` itself is the expert tests' above)."""
    seen = []

    def fake_run(args):
        seen.append(args)
        return {"task": args.task, "blocks": args.blocks, "episodes": args.episodes, "success_rate": 0.5}

    monkeypatch.setattr(scripted, "run", fake_run)
    argv = ["--task", "pick_and_place", "--blocks", "1", "--episodes", "4", "--num-envs", "4", "--seed", "2"]
    scripted.main([*argv, "--json", "--finger-kp", "400"])
    (args,) = seen
    assert (args.num_envs, args.seed, args.physics.finger_kp, args.physics.pad_friction) == (4, 2, 400.0, 1.0)
    (line,) = capsys.readouterr().out.strip().splitlines()
    assert json.loads(line) == {"task": "pick_and_place", "blocks": 1, "episodes": 4, "success_rate": 0.5}
