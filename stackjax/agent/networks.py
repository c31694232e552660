"""Actor and critic networks: the ReNN attention graph network and the MLP baseline.

ReNN (Li et al., ICRA 2020, https://arxiv.org/abs/1912.11032, appendix): every block
is a node [robot (10), block (15), goal (3) (, action (4) for Q)]. Nodes are embedded
by Linear(64) + LayerNorm, then R rounds of message passing, each with its own
weights: per node a query, key and message; additive attention
w_ij = softmax_j(V^T tanh(q_i + k_j)) over the active blocks;
x <- LayerNorm(leaky_relu(x + sum_j w_ij m_j)). Attentive pooling with one learned
query reads the graph out into an MLP head of 3 hidden layers. The policy and each Q
have their own graph module. Every round's attention [..., K, K] and the final node
features [..., K, D] are sown into the `intermediates` collection (`graph_outputs`
retrieves them). No weight depends on K, so a network trained on N blocks reads any
number of slots.

The MLP baseline: 4 fully connected layers on the flattened padded input.

All modules take a normalised `Observation` (see `normalizer.normalize`), in which
padded slots are zero; the mask keeps them out of attention and pooling.
"""

from __future__ import annotations

import dataclasses

import flax.linen as nn
import jax
import jax.numpy as jnp

from stackjax.config import AgentConfig
from stackjax.env.stack import ACTION_SIZE, Observation

NEG_INF = -1e9  # attention logit of a padded slot: exp() underflows to exactly 0


def node_features(obs: Observation, action: jax.Array | None = None) -> jax.Array:
    """Per-block nodes [..., K, F]: the robot (and action) copied into every node."""
    k = obs.blocks.shape[-2]
    tile = lambda x: jnp.broadcast_to(x[..., None, :], (*x.shape[:-1], k, x.shape[-1]))
    parts = [tile(obs.robot), obs.blocks, obs.goal]
    if action is not None:
        parts.append(tile(action))
    return jnp.concatenate(parts, axis=-1)


def flat_features(obs: Observation, action: jax.Array | None = None) -> jax.Array:
    """The MLP's flattened input [..., 10 + 19 K (+ 4)]."""
    batch = obs.robot.shape[:-1]
    parts = [obs.robot, obs.blocks.reshape(*batch, -1), obs.goal.reshape(*batch, -1), obs.mask.astype(jnp.float32)]
    if action is not None:
        parts.append(action)
    return jnp.concatenate(parts, axis=-1)


def _masked_softmax(logits: jax.Array, mask: jax.Array) -> jax.Array:
    return jax.nn.softmax(jnp.where(mask, logits, NEG_INF), axis=-1)


class AttentionRound(nn.Module):
    """One round of additive-attention message passing over the active nodes."""

    size: int

    @nn.compact
    def __call__(self, x: jax.Array, mask: jax.Array) -> jax.Array:  # x [..., K, D], mask [..., K]
        # query, key and message as one matmul [..., K, 3 D]
        query, key, message = jnp.split(nn.Dense(3 * self.size, name="query_key_message")(x), 3, axis=-1)
        scores = jnp.tanh(query[..., :, None, :] + key[..., None, :, :])  # [..., K, K, D]
        logits = nn.Dense(1, use_bias=False, name="score")(scores)[..., 0]  # [..., K, K]
        weights = _masked_softmax(logits, mask[..., None, :])  # row i: attention of node i over j
        self.sow("intermediates", "attention", weights)
        return nn.LayerNorm()(nn.leaky_relu(x + weights @ message))


class AttentivePooling(nn.Module):
    """Weighted sum of the active nodes, weights from one learned query."""

    size: int

    @nn.compact
    def __call__(self, x: jax.Array, mask: jax.Array) -> jax.Array:  # [..., K, D] -> [..., D]
        query = self.param("query", nn.initializers.normal(1.0), (self.size,))
        key = nn.Dense(self.size, name="key")(x)
        logits = nn.Dense(1, use_bias=False, name="score")(jnp.tanh(query + key))[..., 0]  # [..., K]
        weights = _masked_softmax(logits, mask)
        return jnp.einsum("...k,...kd->...d", weights, x)


class GraphModule(nn.Module):
    """Embedding, R attention rounds and attentive pooling: nodes [..., K, F] -> [..., D]."""

    size: int
    rounds: int

    @nn.compact
    def __call__(self, nodes: jax.Array, mask: jax.Array) -> jax.Array:
        x = nn.LayerNorm()(nn.Dense(self.size, name="embed")(nodes))
        for r in range(self.rounds):
            x = AttentionRound(self.size, name=f"round_{r}")(x, mask)
        self.sow("intermediates", "nodes", x)
        return AttentivePooling(self.size, name="pool")(x, mask)


class MLP(nn.Module):
    """Hidden layers of `sizes` with ReLU, then a linear layer of `out`."""

    sizes: tuple[int, ...]
    out: int

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        for size in self.sizes:
            x = nn.relu(nn.Dense(size)(x))
        return nn.Dense(self.out)(x)


class Trunk(nn.Module):
    """Observation (and action) -> head output, by ReNN or by MLP."""

    config: AgentConfig
    out: int

    @nn.compact
    def __call__(self, obs: Observation, action: jax.Array | None = None) -> jax.Array:
        c = self.config
        if c.arch == "mlp":
            return MLP((c.mlp_size,) * 4, self.out)(flat_features(obs, action))
        pooled = GraphModule(c.embed_size, c.mp_rounds)(node_features(obs, action), obs.mask)
        return MLP((c.head_size,) * 3, self.out, name="head")(pooled)


class Actor(nn.Module):
    """Tanh-Gaussian policy: mean [..., 4] and clamped log-std [..., 4]."""

    config: AgentConfig

    @nn.compact
    def __call__(self, obs: Observation) -> tuple[jax.Array, jax.Array]:
        out = Trunk(self.config, 2 * ACTION_SIZE)(obs)
        mean, log_std = jnp.split(out, 2, axis=-1)
        return mean, jnp.clip(log_std, self.config.log_std_min, self.config.log_std_max)


class Critic(nn.Module):
    """Q(obs, action) [...] with its own graph module."""

    config: AgentConfig

    @nn.compact
    def __call__(self, obs: Observation, action: jax.Array) -> jax.Array:
        return Trunk(self.config, 1)(obs, action)[..., 0]


class TwinCritic(nn.Module):
    """Two critics with separate weights, evaluated as one batched network: Q [2, ...]."""

    config: AgentConfig

    @nn.compact
    def __call__(self, obs: Observation, action: jax.Array) -> jax.Array:
        twin = nn.vmap(
            Critic,
            variable_axes={"params": 0, "intermediates": 0},
            split_rngs={"params": True},
            in_axes=None,
            out_axes=0,
            axis_size=2,
        )
        return twin(self.config, name="q")(obs, action)


@dataclasses.dataclass(frozen=True)
class Networks:
    actor: Actor
    critic: TwinCritic


def make_networks(config: AgentConfig) -> Networks:
    return Networks(actor=Actor(config), critic=TwinCritic(config))


def graph_outputs(actor: Actor, params, obs: Observation) -> tuple[jax.Array, jax.Array]:
    """The ReNN policy's attention of every message-passing round [R, ..., K, K] (row i:
    node i's weights over the active blocks, summing to 1) and its final node features
    [..., K, D], for a normalised observation."""
    if actor.config.arch != "renn":
        raise ValueError(f"graph outputs need arch 'renn'; got {actor.config.arch!r}")
    _, variables = actor.apply(params, obs, mutable=["intermediates"])
    graph = variables["intermediates"]["Trunk_0"]["GraphModule_0"]
    attention = jnp.stack([graph[f"round_{r}"]["attention"][0] for r in range(actor.config.mp_rounds)])
    return attention, graph["nodes"][0]
