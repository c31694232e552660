"""The XLA:CPU scheduler flag (`stackjax.xla_cpu`): importing stackjax sets it, a
user's own setting wins, and with it 128 two-cube worlds step, which on 2 cores
deadlocked jaxlib 0.10 in most runs without it (`pytest-timeout` fails a hang)."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

from stackjax import xla_cpu

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Imports jax first, as a notebook would, then stackjax: the flag must still apply.
# Three executions, each a chance for the two factorisations to meet.
ROLLOUTS_OF_128_WORLDS = """
import os, jax, jax.numpy as jnp
from stackjax.config import EnvConfig
from stackjax.env.stack import StackEnv
env = StackEnv(EnvConfig(task="pick_and_place", num_blocks=2, max_blocks=6), num_worlds=128)
def rollout(key):
    state = jax.vmap(env.reset)(jax.random.split(key, 128))
    step = lambda state, _: (jax.vmap(env.step)(state, jnp.zeros((128, 4))), None)
    return jax.lax.scan(step, state, length=2)[0].step_count.sum()
rollout = jax.jit(rollout)
steps = sum(int(rollout(key)) for key in jax.random.split(jax.random.key(0), 3))
print(os.environ["XLA_FLAGS"], steps)
"""


def test_flag_is_appended_once_and_a_users_setting_is_kept():
    environ = {"XLA_FLAGS": "--xla_force_host_platform_device_count=4"}
    xla_cpu.add_scheduler_flag(environ)
    xla_cpu.add_scheduler_flag(environ)
    assert environ["XLA_FLAGS"] == f"--xla_force_host_platform_device_count=4 {xla_cpu.SCHEDULER_FLAG}=false"
    mine = {"XLA_FLAGS": f"{xla_cpu.SCHEDULER_FLAG}=true"}
    xla_cpu.add_scheduler_flag(mine)
    assert mine == {"XLA_FLAGS": f"{xla_cpu.SCHEDULER_FLAG}=true"}
    empty = {}
    xla_cpu.add_scheduler_flag(empty)
    assert empty == {"XLA_FLAGS": f"{xla_cpu.SCHEDULER_FLAG}=false"}


def test_rollouts_of_128_worlds_finish():
    env = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"} | {"JAX_PLATFORMS": "cpu"}
    done = subprocess.run(
        [sys.executable, "-c", ROLLOUTS_OF_128_WORLDS], capture_output=True, text=True, cwd=ROOT, env=env, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]
    flags, steps = done.stdout.split()
    assert flags == f"{xla_cpu.SCHEDULER_FLAG}=false"
    assert int(steps) == 3 * 128 * 2  # two steps in each world, three times
