"""Soft actor-critic objectives (Haarnoja et al. 2018, https://arxiv.org/abs/1801.01290;
automatic temperature, https://arxiv.org/abs/1812.05905) for goal-conditioned
transitions. Episodes end by truncation only, so every target bootstraps.

Every loss takes parameters first (what `jax.grad` differentiates) and returns
(loss, metrics).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from stackjax.agent.networks import Networks
from stackjax.env.stack import Observation

LOG_2 = 0.6931471805599453


def sample_tanh_gaussian(mean: jax.Array, log_std: jax.Array, noise: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Reparameterised action tanh(mean + std noise) [..., A], noise ~ N(0, 1) of the
    same shape, and its log-probability [...]."""
    pre_tanh = mean + jnp.exp(log_std) * noise
    gaussian = -0.5 * noise**2 - log_std - 0.5 * jnp.log(2 * jnp.pi)
    # log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|
    squash = 2.0 * (LOG_2 - pre_tanh - jax.nn.softplus(-2.0 * pre_tanh))
    return jnp.tanh(pre_tanh), jnp.sum(gaussian - squash, axis=-1)


def alpha_loss(log_alpha, log_prob: jax.Array, target_entropy: float):
    """Temperature objective: alpha rises while the entropy is below target."""
    loss = -jnp.mean(log_alpha * jax.lax.stop_gradient(log_prob + target_entropy))
    return loss, {"alpha_loss": loss}


def critic_loss(
    critic_params,
    target_critic_params,
    actor_params,
    alpha: jax.Array,
    networks: Networks,
    obs: Observation,  # [B, ...] normalised, goal relabelled
    action: jax.Array,  # [B, 4]
    reward: jax.Array,  # [B]
    next_obs: Observation,  # [B, ...] normalised
    discount: float,
    noise: jax.Array,  # [B, 4] N(0, 1), for the next action
):
    """Mean squared soft Bellman error of both critics against min of the twin targets."""
    mean, log_std = networks.actor.apply(actor_params, next_obs)
    next_action, next_log_prob = sample_tanh_gaussian(mean, log_std, noise)
    next_q = jnp.min(networks.critic.apply(target_critic_params, next_obs, next_action), axis=0)  # [B]
    target = jax.lax.stop_gradient(reward + discount * (next_q - alpha * next_log_prob))
    q = networks.critic.apply(critic_params, obs, action)  # [2, B]
    loss = 0.5 * jnp.mean(jnp.sum((q - target) ** 2, axis=0))
    return loss, {"critic_loss": loss, "q": jnp.mean(q), "target_q": jnp.mean(target)}


def actor_loss(actor_params, critic_params, alpha: jax.Array, networks: Networks, obs: Observation, noise: jax.Array):
    """Maximise min-Q of the policy's action (noise [B, 4] ~ N(0, 1)) plus alpha x
    entropy. The auxiliary output carries the log-probabilities [B] on to the
    temperature loss."""
    mean, log_std = networks.actor.apply(actor_params, obs)
    action, log_prob = sample_tanh_gaussian(mean, log_std, noise)
    q = jnp.min(networks.critic.apply(critic_params, obs, action), axis=0)
    loss = jnp.mean(alpha * log_prob - q)
    return loss, ({"actor_loss": loss, "entropy": -jnp.mean(log_prob)}, log_prob)
