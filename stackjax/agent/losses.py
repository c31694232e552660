"""Soft actor-critic objectives (Haarnoja et al. 2018, https://arxiv.org/abs/1801.01290;
automatic temperature, https://arxiv.org/abs/1812.05905) for goal-conditioned
transitions. Episodes end by truncation only, so every target bootstraps.

`sac_loss` is the critics', actor's and temperature's objectives as one sum. What
one group's loss reads of another group's parameters goes through `stop_gradient`, so
one `jax.grad` of the sum gives every group its own loss's gradient. (Evaluating both
online critic passes, on the buffer's action and on the policy's, as one batched
network was 18 % faster at batch 256 but 10 % slower at 4,096 on an H100, where the
frozen pass's weight gradients are wasted work: benchmarks/results/NOTES.md.)
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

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


@struct.dataclass
class Trainable:
    """What one update differentiates."""

    actor_params: dict
    critic_params: dict  # both critics, leading axis 2
    log_alpha: jax.Array  # []


def sac_loss(
    trainable: Trainable,
    target_critic_params,
    networks: Networks,
    obs: Observation,  # [B, ...] normalised, goal relabelled
    action: jax.Array,  # [B, 4] from the buffer
    reward: jax.Array,  # [B]
    next_obs: Observation,  # [B, ...] normalised
    discount: float,
    target_entropy: float,
    noise_next: jax.Array,  # [B, 4] N(0, 1), for the next action
    noise_now: jax.Array,  # [B, 4] N(0, 1), for the policy's action now
):
    """critic + actor + temperature loss, and metrics.

    - critics: mean squared soft Bellman error of both against min of the twin targets;
    - actor: alpha x log-probability minus min-Q of the policy's action;
    - temperature: alpha rises while the entropy is below `target_entropy`.
    """
    alpha = jnp.exp(jax.lax.stop_gradient(trainable.log_alpha))
    mean, log_std = networks.actor.apply(trainable.actor_params, next_obs)
    next_action, next_log_prob = sample_tanh_gaussian(mean, log_std, noise_next)
    next_q = jnp.min(networks.critic.apply(target_critic_params, next_obs, next_action), axis=0)  # [B]
    target = jax.lax.stop_gradient(reward + discount * (next_q - alpha * next_log_prob))

    mean, log_std = networks.actor.apply(trainable.actor_params, obs)
    policy_action, log_prob = sample_tanh_gaussian(mean, log_std, noise_now)
    q_buffer = networks.critic.apply(trainable.critic_params, obs, action)  # [2, B]
    # The policy's action is scored by frozen critics: the actor's loss moves only the actor.
    q_policy = networks.critic.apply(jax.lax.stop_gradient(trainable.critic_params), obs, policy_action)
    critic_loss = 0.5 * jnp.mean(jnp.sum((q_buffer - target) ** 2, axis=0))
    actor_loss = jnp.mean(alpha * log_prob - jnp.min(q_policy, axis=0))
    alpha_loss = -jnp.mean(trainable.log_alpha * jax.lax.stop_gradient(log_prob + target_entropy))
    metrics = {
        "critic_loss": critic_loss,
        "q": jnp.mean(q_buffer),
        "target_q": jnp.mean(target),
        "actor_loss": actor_loss,
        "entropy": -jnp.mean(log_prob),
        "alpha_loss": alpha_loss,
    }
    return critic_loss + actor_loss + alpha_loss, metrics
