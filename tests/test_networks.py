"""ReNN and MLP networks: shapes, block-permutation symmetry, padding masks, the
retrievable attention, and block-count independence of the ReNN weights."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from stackjax.agent.networks import graph_outputs, make_networks
from stackjax.config import AgentConfig
from stackjax.env.stack import Observation

B, K = 5, 4


def random_obs(key, num_slots=K, active=3, batch=B) -> Observation:
    key_robot, key_blocks, key_goal = jax.random.split(key, 3)
    mask = jnp.broadcast_to(jnp.arange(num_slots) < active, (batch, num_slots))
    return Observation(
        robot=jax.random.normal(key_robot, (batch, 10)),
        blocks=jnp.where(mask[..., None], jax.random.normal(key_blocks, (batch, num_slots, 15)), 0.0),
        goal=jnp.where(mask[..., None], jax.random.normal(key_goal, (batch, num_slots, 3)), 0.0),
        mask=mask,
    )


def permute(obs: Observation, perm) -> Observation:
    return obs.replace(blocks=obs.blocks[:, perm], goal=obs.goal[:, perm], mask=obs.mask[:, perm])


@pytest.fixture(scope="module")
def renn():
    config = AgentConfig(arch="renn")
    nets = make_networks(config)
    obs = random_obs(jax.random.key(0))
    action = jax.random.uniform(jax.random.key(1), (B, 4), minval=-1, maxval=1)
    actor_params = nets.actor.init(jax.random.key(2), obs)
    critic_params = nets.critic.init(jax.random.key(3), obs, action)
    return nets, actor_params, critic_params, obs, action


@pytest.mark.parametrize("arch", ["renn", "mlp"])
def test_output_shapes(arch):
    nets = make_networks(AgentConfig(arch=arch, log_std_min=-3.0, log_std_max=0.5))
    obs = random_obs(jax.random.key(0))
    action = jnp.zeros((B, 4))
    actor_params = nets.actor.init(jax.random.key(1), obs)
    critic_params = nets.critic.init(jax.random.key(2), obs, action)
    mean, log_std = nets.actor.apply(actor_params, obs)
    q = nets.critic.apply(critic_params, obs, action)
    assert mean.shape == log_std.shape == (B, 4) and q.shape == (2, B)
    assert np.all((log_std >= -3.0) & (log_std <= 0.5))
    # the two critics have separate weights, so they disagree
    assert not np.allclose(q[0], q[1])


def test_permuting_blocks_permutes_nodes_and_keeps_pooled_outputs(renn):
    nets, actor_params, critic_params, obs, action = renn
    perm = jnp.array([2, 3, 0, 1])  # moves the padded slot 3 to position 1
    pobs = permute(obs, perm)
    mean, log_std = nets.actor.apply(actor_params, obs)
    pmean, plog_std = nets.actor.apply(actor_params, pobs)
    np.testing.assert_allclose(pmean, mean, atol=1e-5)
    np.testing.assert_allclose(plog_std, log_std, atol=1e-5)
    np.testing.assert_allclose(
        nets.critic.apply(critic_params, pobs, action), nets.critic.apply(critic_params, obs, action), atol=1e-5
    )
    attention, nodes = graph_outputs(nets.actor, actor_params, obs)
    pattention, pnodes = graph_outputs(nets.actor, actor_params, pobs)
    np.testing.assert_allclose(pnodes, nodes[:, perm], atol=1e-5)
    # node i's weight on node j moves with both: A'[i, j] = A[perm i, perm j]
    np.testing.assert_allclose(pattention, attention[:, :, perm][:, :, :, perm], atol=1e-6)


def test_padded_slots_change_nothing(renn):
    nets, actor_params, critic_params, obs, action = renn
    garbage = jax.random.normal(jax.random.key(9), obs.blocks.shape) * 100
    noisy = obs.replace(
        blocks=jnp.where(obs.mask[..., None], obs.blocks, garbage),
        goal=jnp.where(obs.mask[..., None], obs.goal, garbage[..., :3]),
    )
    np.testing.assert_allclose(
        nets.actor.apply(actor_params, noisy)[0], nets.actor.apply(actor_params, obs)[0], atol=1e-5
    )
    np.testing.assert_allclose(
        nets.critic.apply(critic_params, noisy, action), nets.critic.apply(critic_params, obs, action), atol=1e-5
    )
    # ... while changing an active block does change the output
    moved = obs.replace(blocks=obs.blocks.at[:, 0, :3].add(1.0))
    assert not np.allclose(nets.actor.apply(actor_params, moved)[0], nets.actor.apply(actor_params, obs)[0], atol=1e-3)


def test_attention_is_retrievable_and_masked(renn):
    nets, actor_params, _, obs, _ = renn
    attention, nodes = graph_outputs(nets.actor, actor_params, obs)
    assert attention.shape == (3, B, K, K) and nodes.shape == (B, K, 64)
    np.testing.assert_allclose(attention.sum(-1), 1.0, atol=1e-5)
    assert np.all(attention[..., 3] == 0.0)  # no weight on the padded slot
    assert np.all(attention[..., :3] > 0.0)


def test_mp_rounds_sets_the_number_of_separately_weighted_rounds():
    config = AgentConfig(mp_rounds=1)
    nets = make_networks(config)
    obs = random_obs(jax.random.key(0))
    params = nets.actor.init(jax.random.key(1), obs)
    graph = params["params"]["Trunk_0"]["GraphModule_0"]
    assert sorted(name for name in graph if name.startswith("round_")) == ["round_0"]
    assert graph_outputs(nets.actor, params, obs)[0].shape == (1, B, K, K)
    three = make_networks(AgentConfig()).actor.init(jax.random.key(1), obs)["params"]["Trunk_0"]["GraphModule_0"]
    assert not np.allclose(
        three["round_0"]["query_key_message"]["kernel"], three["round_1"]["query_key_message"]["kernel"]
    )


def test_renn_weights_read_any_number_of_blocks(renn):
    """Zero-shot generalisation needs it: weights made for 4 slots read 7 slots, and
    two extra padded slots change nothing."""
    nets, actor_params, _, obs, _ = renn
    wide = random_obs(jax.random.key(4), num_slots=7, active=6)
    mean, _ = nets.actor.apply(actor_params, wide)
    assert mean.shape == (B, 4) and np.all(np.isfinite(mean))
    padded = Observation(
        robot=obs.robot,
        blocks=jnp.pad(obs.blocks, ((0, 0), (0, 2), (0, 0))),
        goal=jnp.pad(obs.goal, ((0, 0), (0, 2), (0, 0))),
        mask=jnp.pad(obs.mask, ((0, 0), (0, 2))),
    )
    np.testing.assert_allclose(
        nets.actor.apply(actor_params, padded)[0], nets.actor.apply(actor_params, obs)[0], atol=1e-5
    )


def test_mlp_is_the_4x256_baseline():
    nets = make_networks(AgentConfig(arch="mlp"))
    obs = random_obs(jax.random.key(0))
    params = nets.actor.init(jax.random.key(1), obs)["params"]["Trunk_0"]["MLP_0"]
    kernels = [params[f"Dense_{i}"]["kernel"].shape for i in range(5)]
    assert kernels == [(10 + 19 * K, 256), (256, 256), (256, 256), (256, 256), (256, 8)]
    with pytest.raises(ValueError, match="renn"):
        graph_outputs(nets.actor, {"params": params}, obs)
