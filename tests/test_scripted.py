"""The scripted expert on the CPU at small episode counts (the GPU figures at 100+
episodes are in benchmarks/results/scripted_*.json)."""

import json
import subprocess
import sys

import jax
import pytest

from stackjax.config import EnvConfig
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


def cli(*args):
    return subprocess.run([sys.executable, "-m", "stackjax.scripted", *args], capture_output=True, text=True)


def test_cli_prints_one_json_object():
    done = cli(
        "--task", "pick_and_place", "--blocks", "1", "--episodes", "4", "--num-envs", "4", "--seed", "2", "--json",
        "--finger-kp", "400",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    for key in ("task", "blocks", "episodes", "success_rate", "mean_blocks_placed"):
        assert key in result
    assert result["task"] == "pick_and_place" and result["blocks"] == 1 and result["episodes"] == 4
    assert 0.0 <= result["success_rate"] <= 1.0
    assert result["physics"]["finger_kp"] == 400.0 and result["physics"]["pad_friction"] == 1.0
