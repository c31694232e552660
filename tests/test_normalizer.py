"""The shared running normaliser: exact running statistics, padded slots ignored,
clipping, and zero padded slots after normalisation."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.agent.normalizer import init_normalizer, normalize, update_normalizer
from stackjax.env.stack import Observation


def obs_batch(key, batch, mask):
    key_robot, key_blocks, key_goal = jax.random.split(key, 3)
    k = mask.shape[-1]
    return Observation(
        robot=3.0 + 2.0 * jax.random.normal(key_robot, (batch, 10)),
        blocks=jnp.where(mask[..., None], 1.0 + 0.5 * jax.random.normal(key_blocks, (batch, k, 15)), 1e6),
        goal=jnp.where(mask[..., None], jax.random.normal(key_goal, (batch, k, 3)), -1e6),
        mask=mask,
    )


def test_running_statistics_match_numpy_and_ignore_padded_slots():
    k = 4
    batches = []
    state = init_normalizer()
    for i, active in enumerate([1, 3, 2]):
        mask = jnp.broadcast_to(jnp.arange(k) < active, (50, k))
        obs = obs_batch(jax.random.key(i), 50, mask)
        batches.append(obs)
        state = update_normalizer(state, obs)
    robot = np.concatenate([b.robot for b in batches])
    blocks = np.concatenate([np.asarray(b.blocks)[np.asarray(b.mask)] for b in batches])  # active only
    goals = np.concatenate([np.asarray(b.goal)[np.asarray(b.mask)] for b in batches])
    np.testing.assert_allclose(state.robot.mean, robot.mean(0), rtol=1e-4)
    np.testing.assert_allclose(state.robot.std, robot.std(0), rtol=1e-3)
    np.testing.assert_allclose(state.block.mean, blocks.mean(0), rtol=1e-4)
    np.testing.assert_allclose(state.block.std, blocks.std(0), rtol=1e-3)
    np.testing.assert_allclose(state.goal.std, goals.std(0), rtol=1e-3)
    assert float(state.block.count) == len(blocks) == 50 * 6


def test_normalize_standardises_clips_and_zeroes_padded_slots():
    mask = jnp.broadcast_to(jnp.arange(3) < 2, (400, 3))
    obs = obs_batch(jax.random.key(0), 400, mask)
    state = update_normalizer(init_normalizer(), obs)
    out = normalize(state, obs, clip=5.0)
    active = np.asarray(out.blocks)[np.asarray(mask)]
    np.testing.assert_allclose(active.mean(0), 0.0, atol=1e-4)
    np.testing.assert_allclose(active.std(0), 1.0, atol=1e-3)
    assert np.all(out.blocks[:, 2] == 0.0) and np.all(out.goal[:, 2] == 0.0)
    far = obs.replace(robot=obs.robot + 1e3)
    assert np.all(normalize(state, far, clip=5.0).robot == 5.0)


def test_constant_features_stay_finite():
    mask = jnp.ones((10, 1), bool)
    obs = Observation(robot=jnp.ones((10, 10)), blocks=jnp.zeros((10, 1, 15)), goal=jnp.zeros((10, 1, 3)), mask=mask)
    out = normalize(update_normalizer(init_normalizer(), obs), obs, clip=5.0)
    assert np.all(np.isfinite(out.robot)) and np.all(out.robot == 0.0)
