"""SAC: the tanh-Gaussian log-density, exploration, the update's target and temperature
rules. Learning with the HER buffer is tested through the training loop (test_train)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from stackjax.agent import losses
from stackjax.agent.losses import sample_tanh_gaussian
from stackjax.agent.sac import SAC
from stackjax.config import AgentConfig
from stackjax.her import Transition
from tests.test_networks import random_obs

B, K = 64, 3
# One small ReNN keeps compiles short; the networks' own tests use the paper's sizes.
SMALL = dict(mp_rounds=1, embed_size=32, head_size=32, mlp_size=64)


def test_tanh_gaussian_log_prob_is_the_change_of_variables_density():
    mean = jnp.array([[0.3, -1.0, 2.0, 0.0]])
    log_std = jnp.array([[-0.5, 0.2, -1.0, 0.0]])
    action, log_prob = sample_tanh_gaussian(mean, log_std, jax.random.normal(jax.random.key(0), mean.shape))
    u = jnp.arctanh(action)
    std = jnp.exp(log_std)
    gaussian = -0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * jnp.log(2 * jnp.pi)
    expected = jnp.sum(gaussian - jnp.log(1 - action**2), -1)
    np.testing.assert_allclose(log_prob, expected, rtol=1e-4)
    assert np.all(np.abs(action) < 1)


def batch(key) -> Transition:
    key_obs, key_next, key_action, key_reward = jax.random.split(key, 4)
    return Transition(
        obs=random_obs(key_obs, K, 2, B),
        action=jax.random.uniform(key_action, (B, 4), minval=-1, maxval=1),
        reward=-jax.random.randint(key_reward, (B,), 0, 3).astype(jnp.float32),
        next_obs=random_obs(key_next, K, 2, B),
    )


def repeat(data: Transition, n: int) -> Transition:
    """`n` copies of a batch, stacked for `SAC.update_many` [n, B, ...]."""
    return jax.tree.map(lambda x: jnp.broadcast_to(x, (n, *x.shape)), data)


@pytest.mark.parametrize("arch", ["renn", "mlp"])
def test_exploration(arch):
    obs = random_obs(jax.random.key(1), K, 2, 4000)
    greedy = SAC(AgentConfig(arch=arch, random_action_prob=0.0, **SMALL), K)
    state = greedy.init(jax.random.key(0))
    deterministic = greedy.act(state, obs, jax.random.key(2), deterministic=True)
    mean, _ = greedy.networks.actor.apply(state.actor_params, greedy.normalize(state, obs))
    np.testing.assert_allclose(deterministic, jnp.tanh(mean), atol=1e-6)
    # every explored action is in range; with p = 1 they are uniform on [-1, 1]
    uniform = SAC(AgentConfig(arch=arch, random_action_prob=1.0, **SMALL), K).act(state, obs, jax.random.key(3))
    assert np.all(np.abs(uniform) <= 1)
    np.testing.assert_allclose(uniform.mean(), 0.0, atol=0.02)
    np.testing.assert_allclose(uniform.var(), 1 / 3, atol=0.02)
    # with p = 0.1, a tenth of the actions are replaced
    sampled = greedy.act(state, obs, jax.random.key(4))
    mixed = SAC(AgentConfig(arch=arch, random_action_prob=0.1, **SMALL), K).act(state, obs, jax.random.key(4))
    replaced = np.any(np.asarray(mixed) != np.asarray(sampled), axis=-1).mean()
    assert 0.08 < replaced < 0.12


def test_update_moves_targets_by_tau_and_is_finite():
    sac = SAC(AgentConfig(tau=0.05, **SMALL), K)
    state = sac.init(jax.random.key(0))
    new, metrics = jax.jit(sac.update)(state, batch(jax.random.key(1)), jax.random.key(2))
    expected = jax.tree.map(lambda t, o: 0.95 * t + 0.05 * o, state.target_critic_params, new.critic_params)
    jax.tree.map(lambda a, b: np.testing.assert_allclose(a, b, atol=1e-6), new.target_critic_params, expected)
    changed = jax.tree.map(lambda a, b: bool(np.any(a != b)), state.actor_params, new.actor_params)
    assert all(jax.tree.leaves(changed))
    assert set(metrics) >= {"critic_loss", "actor_loss", "alpha", "entropy", "q", "target_q", "alpha_loss"}
    assert all(np.isfinite(v) for v in jax.tree.leaves(metrics))


@pytest.mark.parametrize("eval_actor_tau", [1.0, 0.25])
def test_evaluation_plays_the_polyak_average_of_the_live_actor(eval_actor_tau):
    sac = SAC(AgentConfig(eval_actor_tau=eval_actor_tau, **SMALL), K)
    state = sac.init(jax.random.key(0))
    new, _ = jax.jit(sac.update)(state, batch(jax.random.key(1)), jax.random.key(2))
    tau = eval_actor_tau
    expected = jax.tree.map(lambda old, live: (1 - tau) * old + tau * live, state.eval_actor_params, new.actor_params)
    jax.tree.map(lambda a, b: np.testing.assert_allclose(a, b, atol=1e-6), new.eval_actor_params, expected)
    obs = random_obs(jax.random.key(3), K, 2, 16)
    live = sac.act(new, obs, None, deterministic=True)
    evaluated = sac.act(new, obs, None, deterministic=True, evaluation=True)
    # at rate 1 the averaged actor is the live one, bit for bit
    assert np.array_equal(np.asarray(live), np.asarray(evaluated)) == (tau == 1.0)


def test_update_without_the_actor_trains_only_the_critics():
    sac = SAC(AgentConfig(**SMALL), K)
    state = sac.init(jax.random.key(0))
    new, _ = jax.jit(sac.update)(state, batch(jax.random.key(1)), jax.random.key(2), jnp.array(False))
    same = lambda a, b: all(jax.tree.leaves(jax.tree.map(lambda x, y: bool(np.all(x == y)), a, b)))
    assert same(state.actor_params, new.actor_params) and same(state.actor_opt_state, new.actor_opt_state)
    assert same(state.log_alpha, new.log_alpha) and same(state.alpha_opt_state, new.alpha_opt_state)
    assert not same(state.critic_params, new.critic_params)
    assert not same(state.target_critic_params, new.target_critic_params)


@pytest.mark.parametrize("target_entropy, direction", [(10.0, 1), (-100.0, -1)])
def test_temperature_follows_the_entropy_target(target_entropy, direction):
    sac = SAC(AgentConfig(target_entropy=target_entropy, alpha_learning_rate=1e-2, **SMALL), K)
    state = sac.init(jax.random.key(0))
    new, _ = jax.jit(sac.update)(state, batch(jax.random.key(1)), jax.random.key(2))
    assert np.sign(float(new.log_alpha - state.log_alpha)) == direction


def test_critic_regresses_onto_rewards_without_discount():
    sac = SAC(AgentConfig(discount=0.0, learning_rate=3e-3, **SMALL), K)
    state = sac.init(jax.random.key(0))
    data = batch(jax.random.key(1))
    state, first = sac.update_many(state, repeat(data, 1), jax.random.key(2))
    state, last = jax.jit(lambda s: sac.update_many(s, repeat(data, 150), jax.random.key(3)))(state)
    assert float(last["critic_loss"]) < 0.1 * float(first["critic_loss"])


def test_update_many_applies_its_batches_in_order():
    sac = SAC(AgentConfig(learning_rate=3e-3, **SMALL), K)
    state = sac.init(jax.random.key(0))
    first, second = batch(jax.random.key(1)), batch(jax.random.key(2))
    batches = jax.tree.map(lambda a, b: jnp.stack([a, b]), first, second)  # [2, B, ...]
    key = jax.random.key(3)
    many, metrics = jax.jit(sac.update_many)(state, batches, key)
    update = jax.jit(sac.update)
    key_first, key_second = jax.random.split(key)
    one, metrics_first = update(state, first, key_first)
    two, metrics_second = update(one, second, key_second)
    close = lambda a, b: np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)
    jax.tree.map(close, (many.critic_params, many.actor_params), (two.critic_params, two.actor_params))
    expected_loss = (metrics_first["critic_loss"] + metrics_second["critic_loss"]) / 2
    np.testing.assert_allclose(metrics["critic_loss"], expected_loss, rtol=1e-5)
    assert not np.allclose(metrics_first["critic_loss"], metrics_second["critic_loss"])  # two different batches


def reference_grads(sac: SAC, state, data: Transition, noise_next, noise_now):
    """The textbook form: three separate losses, each differentiated on its own."""
    nets, c = sac.networks, sac.config
    obs, next_obs = sac.normalize(state, data.obs), sac.normalize(state, data.next_obs)
    alpha = jnp.exp(state.log_alpha)

    def critic_loss(critic_params):
        mean, log_std = nets.actor.apply(state.actor_params, next_obs)
        next_action, next_log_prob = sample_tanh_gaussian(mean, log_std, noise_next)
        next_q = jnp.min(nets.critic.apply(state.target_critic_params, next_obs, next_action), axis=0)
        target = data.reward + c.discount * (next_q - alpha * next_log_prob)
        return 0.5 * jnp.mean(jnp.sum((nets.critic.apply(critic_params, obs, data.action) - target) ** 2, axis=0))

    def policy(actor_params):
        return sample_tanh_gaussian(*nets.actor.apply(actor_params, obs), noise_now)

    def actor_loss(actor_params):
        action, log_prob = policy(actor_params)
        return jnp.mean(alpha * log_prob - jnp.min(nets.critic.apply(state.critic_params, obs, action), axis=0))

    log_prob = policy(state.actor_params)[1]
    alpha_loss = lambda log_alpha: -jnp.mean(log_alpha * (log_prob + c.target_entropy))
    return (
        jax.grad(critic_loss)(state.critic_params),
        jax.grad(actor_loss)(state.actor_params),
        jax.grad(alpha_loss)(state.log_alpha),
    )


def test_one_backward_pass_gives_each_loss_its_own_gradient():
    sac = SAC(AgentConfig(**SMALL), K)
    state = sac.init(jax.random.key(0))
    # non-trivial normaliser statistics and targets that differ from the critics
    state = sac.observe(state, random_obs(jax.random.key(5), K, 2, B))
    state = state.replace(target_critic_params=jax.tree.map(lambda p: 0.9 * p, state.critic_params))
    data = batch(jax.random.key(1))
    noise_next, noise_now = jax.random.normal(jax.random.key(3), (2, B, 4))
    trainable = losses.Trainable(state.actor_params, state.critic_params, state.log_alpha)
    # jitted: differentiating the ReNN op by op took 71 s of the CPU suite, compiled 12 s
    combined = lambda trainable: losses.sac_loss(
        trainable,
        state.target_critic_params,
        sac.networks,
        sac.normalize(state, data.obs),
        data.action,
        data.reward,
        sac.normalize(state, data.next_obs),
        sac.config.discount,
        sac.config.target_entropy,
        noise_next,
        noise_now,
    )
    grads, _ = jax.jit(jax.grad(combined, has_aux=True))(trainable)
    critic, actor, alpha = jax.jit(lambda: reference_grads(sac, state, data, noise_next, noise_now))()
    close = lambda a, b: np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6)
    jax.tree.map(close, grads.critic_params, critic)
    jax.tree.map(close, grads.actor_params, actor)
    close(grads.log_alpha, alpha)
    assert float(jnp.abs(alpha)) > 0 and all(float(jnp.abs(g).max()) > 0 for g in jax.tree.leaves(actor))
