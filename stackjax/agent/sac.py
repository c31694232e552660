"""Goal-conditioned soft actor-critic: the agent's state, acting and one update step
(SAC: Haarnoja et al. 2018, https://arxiv.org/abs/1812.05905; as used by Li et al.,
ICRA 2020, https://arxiv.org/abs/1912.11032).

Twin critics with Polyak-averaged targets, a tanh-Gaussian policy, automatic entropy
tuning and epsilon-uniform exploration. Evaluation may play a Polyak average of the
actor (`eval_actor_tau`; the averaged iterate, as in Polyak & Juditsky 1992), which
smooths the swings of the live actor's greedy policy between updates. Everything is a pure function of `SACState`;
the normaliser's statistics live in it too, so they travel with the weights.

With `axis_name` set, the methods run inside `shard_map` on each device's share of the
envs and the batch: gradients are averaged and normaliser statistics gathered across
devices, so every device keeps the same agent (`stackjax.parallel`).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import optax
from flax import struct
from jax.flatten_util import ravel_pytree

from stackjax import parallel
from stackjax.agent import losses
from stackjax.agent.networks import Networks, graph_outputs, make_networks
from stackjax.agent.normalizer import NormalizerState, init_normalizer, normalize, update_normalizer
from stackjax.config import AgentConfig
from stackjax.env.stack import ACTION_SIZE, Observation, select
from stackjax.her import Transition


@struct.dataclass
class SACState:
    actor_params: dict
    eval_actor_params: dict  # Polyak average of actor_params at eval_actor_tau: what evaluation plays
    critic_params: dict  # both critics, leading axis 2
    target_critic_params: dict
    log_alpha: jax.Array  # [] log of the entropy temperature
    actor_opt_state: optax.OptState
    critic_opt_state: optax.OptState
    alpha_opt_state: optax.OptState
    normalizer: NormalizerState


@dataclasses.dataclass(frozen=True)
class SAC:
    """The agent for observations with `num_slots` block slots. Its methods are pure
    and jit-compatible; `config`, `num_slots` and `axis_name` are static."""

    config: AgentConfig
    num_slots: int
    axis_name: str | None = None  # the mesh axis of data parallelism, inside shard_map

    @property
    def networks(self) -> Networks:
        return make_networks(self.config)

    @property
    def _optimizer(self) -> optax.GradientTransformation:
        return optax.adam(self.config.learning_rate)

    @property
    def _alpha_optimizer(self) -> optax.GradientTransformation:
        return optax.adam(self.config.alpha_learning_rate)

    def init(self, key: jax.Array) -> SACState:
        """Fresh parameters, targets, optimiser states, alpha and normaliser (one
        compiled program rather than hundreds of eager ops)."""
        return jax.jit(self._init)(key)

    def _init(self, key: jax.Array) -> SACState:
        key_actor, key_critic = jax.random.split(key)
        k = self.num_slots
        obs = Observation(
            robot=jnp.zeros((1, 10)),
            blocks=jnp.zeros((1, k, 15)),
            goal=jnp.zeros((1, k, 3)),
            mask=jnp.ones((1, k), bool),
        )
        actor_params = self.networks.actor.init(key_actor, obs)
        critic_params = self.networks.critic.init(key_critic, obs, jnp.zeros((1, ACTION_SIZE)))
        log_alpha = jnp.log(jnp.asarray(self.config.init_alpha, jnp.float32))
        return SACState(
            actor_params=actor_params,
            eval_actor_params=jax.tree.map(jnp.copy, actor_params),  # own buffers: donation-safe
            critic_params=critic_params,
            target_critic_params=jax.tree.map(jnp.copy, critic_params),
            log_alpha=log_alpha,
            actor_opt_state=self._optimizer.init(actor_params),
            critic_opt_state=self._optimizer.init(critic_params),
            alpha_opt_state=self._alpha_optimizer.init(log_alpha),
            normalizer=init_normalizer(),
        )

    def normalize(self, state: SACState, obs: Observation) -> Observation:
        return normalize(state.normalizer, obs, self.config.obs_clip)

    def observe(self, state: SACState, obs: Observation) -> SACState:
        """Add collected observations (every device's) to the normaliser's statistics."""
        return state.replace(normalizer=update_normalizer(state.normalizer, obs, self.axis_name))

    def attention(self, state: SACState, obs: Observation) -> jax.Array:
        """The evaluated ReNN policy's attention of every round [R, ..., K, K] on raw
        observations."""
        return graph_outputs(self.networks.actor, state.eval_actor_params, self.normalize(state, obs))[0]

    def _rows(self, draw, key: jax.Array, shape: tuple[int, ...]) -> jax.Array:
        return parallel.device_rows(draw, key, shape, self.axis_name)

    def act(
        self,
        state: SACState,
        obs: Observation,
        key: jax.Array | None,
        deterministic: bool = False,
        evaluation: bool = False,
    ) -> jax.Array:
        """Actions [..., 4] for raw observations: the policy's mean if deterministic,
        else a policy sample replaced by a uniform random action with probability
        `random_action_prob`. The live actor acts, or with `evaluation` the averaged one."""
        params = state.eval_actor_params if evaluation else state.actor_params
        mean, log_std = self.networks.actor.apply(params, self.normalize(state, obs))
        if deterministic:
            return jnp.tanh(mean)
        key_policy, key_uniform, key_coin = jax.random.split(key, 3)
        action, _ = losses.sample_tanh_gaussian(mean, log_std, self._rows(jax.random.normal, key_policy, mean.shape))
        uniform = self._rows(lambda k, s: jax.random.uniform(k, s, minval=-1.0, maxval=1.0), key_uniform, mean.shape)
        coin = lambda k, s: jax.random.bernoulli(k, self.config.random_action_prob, s)
        explore = self._rows(coin, key_coin, mean.shape[:-1])
        return jnp.where(explore[..., None], uniform, action)

    def update(
        self, state: SACState, batch: Transition, key: jax.Array, train_actor: jax.Array | bool = True
    ) -> tuple[SACState, dict]:
        """One gradient step of both critics, the actor and the temperature, then the
        Polyak updates of the target critics and the evaluated actor. All gradients come
        from the same parameters, through one backward pass of `losses.sac_loss`. With
        `train_actor` false [] the actor and the temperature keep their weights and
        optimiser states."""
        c = self.config
        obs, next_obs = self.normalize(state, batch.obs), self.normalize(state, batch.next_obs)
        key_next, key_now = jax.random.split(key)
        shape = batch.action.shape  # [B, 4]
        noise_next = self._rows(jax.random.normal, key_next, shape)
        noise_now = self._rows(jax.random.normal, key_now, shape)
        trainable = losses.Trainable(state.actor_params, state.critic_params, state.log_alpha)
        grad_fn = jax.grad(losses.sac_loss, has_aux=True)
        grads, metrics = grad_fn(
            trainable,
            state.target_critic_params,
            self.networks,
            obs,
            batch.action,
            batch.reward,
            next_obs,
            c.discount,
            c.target_entropy,
            noise_next,
            noise_now,
        )
        # Synchronous data parallelism: every device applies the mean gradient.
        grads, metrics = parallel.mean((grads, metrics), self.axis_name)
        critic_grads, actor_grads, alpha_grad = grads.critic_params, grads.actor_params, grads.log_alpha

        critic_updates, critic_opt_state = self._optimizer.update(critic_grads, state.critic_opt_state)
        critic_params = optax.apply_updates(state.critic_params, critic_updates)
        actor_updates, actor_opt_state = self._optimizer.update(actor_grads, state.actor_opt_state)
        alpha_updates, alpha_opt_state = self._alpha_optimizer.update(alpha_grad, state.alpha_opt_state)
        policy = (state.actor_params, state.actor_opt_state, state.log_alpha, state.alpha_opt_state)
        new_policy = (
            optax.apply_updates(state.actor_params, actor_updates),
            actor_opt_state,
            optax.apply_updates(state.log_alpha, alpha_updates),
            alpha_opt_state,
        )
        actor_params, actor_opt_state, log_alpha, alpha_opt_state = select(train_actor, new_policy, policy)
        new_state = state.replace(
            actor_params=actor_params,
            eval_actor_params=optax.incremental_update(actor_params, state.eval_actor_params, c.eval_actor_tau),
            critic_params=critic_params,
            target_critic_params=optax.incremental_update(critic_params, state.target_critic_params, c.tau),
            log_alpha=log_alpha,
            actor_opt_state=actor_opt_state,
            critic_opt_state=critic_opt_state,
            alpha_opt_state=alpha_opt_state,
        )
        # A non-finite loss, gradient or new parameter skips the whole update rather
        # than poison the agent; the skip is counted.
        finite = _all_finite((grads, metrics)) & params_finite(new_state)
        new_state = select(finite, new_state, state)
        metrics |= {"alpha": jnp.exp(state.log_alpha), "skipped_updates": (~finite).astype(jnp.float32)}
        return new_state, metrics

    def update_many(
        self,
        state: SACState,
        batches: Transition,
        key: jax.Array,
        train_actor: jax.Array | bool = True,
    ) -> tuple[SACState, dict]:
        """One scanned update per batch of `batches` [U, B, ...]; metrics are the mean
        over the updates, `skipped_updates` their count."""
        num_updates = jax.tree.leaves(batches)[0].shape[0]

        def body(state, batch_and_key):
            return self.update(state, *batch_and_key, train_actor)

        state, metrics = jax.lax.scan(body, state, (batches, jax.random.split(key, num_updates)))
        skipped = jnp.sum(metrics.pop("skipped_updates"))
        return state, jax.tree.map(jnp.mean, metrics) | {"skipped_updates": skipped}


def _all_finite(tree) -> jax.Array:
    # One check over the leaves flattened into a vector: a reduction per leaf (183 of
    # them in an update) tripled XLA:CPU's compile time (38 s against 12 s for a small
    # ReNN; experiments/results/LOG.md, twenty-fourth session).
    return jnp.all(jnp.isfinite(ravel_pytree(tree)[0]))


def params_finite(state: SACState) -> jax.Array:
    """Whether every network parameter and alpha is finite []."""
    networks = (state.actor_params, state.eval_actor_params, state.critic_params, state.target_critic_params)
    return _all_finite((*networks, state.log_alpha))
