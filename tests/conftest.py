"""Small CPU configurations shared by the tests. Compiling MJX on the CPU takes tens of
seconds, so compiled functions live in session-scoped fixtures and are reused."""

from __future__ import annotations

import os
import tempfile

os.environ.setdefault("JAX_PLATFORMS", "cpu")
os.environ.setdefault("MUJOCO_GL", "egl")
# Many tests compile the same programs (stages of one shape, resumed runs, CLI
# subprocesses); a persistent cache shared by the test processes compiles each once.
os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", os.path.join(tempfile.gettempdir(), "stackjax-test-jax-cache"))
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "1")

import jax
import pytest

from stackjax.config import EnvConfig
from stackjax.env.stack import StackEnv


@pytest.fixture(scope="session")
def env2():
    """Two cubes, padded to four slots, tower goals."""
    return StackEnv(EnvConfig(task="tower", num_blocks=2, max_blocks=4))


@pytest.fixture(scope="session")
def env2_steps(env2):
    """Jitted vmapped reset and step of `env2`."""
    return jax.jit(jax.vmap(env2.reset)), jax.jit(jax.vmap(env2.step))


@pytest.fixture(scope="session")
def env6():
    return StackEnv(EnvConfig(task="tower", num_blocks=6))


@pytest.fixture(scope="session")
def env6_rollout(env6):
    """Jitted (state [B], actions [T, B, 4]) -> (final state, block positions [T, B, 6, 3],
    finite flags [T, B]) for the six-cube scene."""
    return make_rollout(env6)


def make_rollout(env):
    import jax.numpy as jnp

    def rollout(state, actions):
        def body(state, action):
            state = jax.vmap(env.step)(state, action)
            finite = jnp.all(jnp.isfinite(state.data.qpos), axis=-1) & jnp.all(jnp.isfinite(state.data.qvel), axis=-1)
            return state, (state.final_obs.block_pos, state.final_obs.gripper_pos, finite)

        return jax.lax.scan(body, state, actions)

    return jax.jit(rollout)
