"""Run PointReach training and SAC updates on 1 device and on 4, and print what the
data-parallel tests compare as one JSON object. Needs 4 devices, e.g. on a CPU:

  XLA_FLAGS=--xla_force_host_platform_device_count=4 python tests/helpers/data_parallel.py
"""

from __future__ import annotations

import json

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import PartitionSpec as P

from stackjax import parallel
from stackjax.agent.sac import SAC
from stackjax.config import AgentConfig, BufferConfig, TrainConfig
from stackjax.curriculum import make_stages
from stackjax.env.reach import PointReach
from stackjax.her import Transition
from stackjax.train import make_train

DEVICES, SLOTS = 4, 2
CONFIG = TrainConfig(
    blocks=SLOTS,
    curriculum="direct",
    num_envs=16,
    batch_size=512,
    updates_per_step=1,
    chunk_steps=25,  # half a 50-step episode: the first chunk collects without learning
    eval_episodes=8,
    progress=False,
    agent=AgentConfig(mp_rounds=1, embed_size=32, head_size=32),
    buffer=BufferConfig(capacity=16 * 50 * 4),
)


def max_diff(a, b) -> float:
    pairs = zip(jax.tree.leaves(a), jax.tree.leaves(b), strict=True)
    return max(float(np.max(np.abs(np.asarray(x, float) - np.asarray(y, float)))) for x, y in pairs)


def random_batch(key, size: int) -> Transition:
    keys = jax.random.split(key, 5)
    obs = lambda k: PointReach(SLOTS).reset(k).obs
    first = jax.vmap(obs)(jax.random.split(keys[0], size))
    second = jax.vmap(obs)(jax.random.split(keys[1], size))
    first = first.replace(robot=first.robot + jax.random.normal(keys[2], first.robot.shape))
    action = jax.random.uniform(keys[3], (size, 4), minval=-1, maxval=1)
    reward = -jax.random.bernoulli(keys[4], 0.7, (size,)).astype(jnp.float32)
    return Transition(obs=first, action=action, reward=reward, next_obs=second)


def compare_updates(mesh) -> dict:
    """Three updates on the same global batches: one device vs the batch split 4 ways."""
    sac, sharded_sac = SAC(CONFIG.agent, SLOTS), SAC(CONFIG.agent, SLOTS, axis_name=parallel.AXIS)
    state = sac.init(jax.random.key(0))
    state = sac.observe(state, random_batch(jax.random.key(1), 256).obs)
    single_update = jax.jit(sac.update)
    sharded_update = jax.jit(
        jax.shard_map(sharded_sac.update, mesh=mesh, in_specs=(P(), P(parallel.AXIS), P()), out_specs=(P(), P()))
    )
    single, sharded = state, jax.device_put(state, parallel.replicated(mesh))
    losses = {"single": [], "sharded": []}
    for i in range(3):
        batch, key = random_batch(jax.random.key(10 + i), CONFIG.batch_size), jax.random.key(20 + i)
        single, metrics = single_update(single, batch, key)
        losses["single"].append(float(metrics["critic_loss"]))
        sharded, metrics = sharded_update(sharded, jax.device_put(batch, parallel.sharded(mesh)), key)
        losses["sharded"].append(float(metrics["critic_loss"]))
    return {"update_losses": losses, "update_params_max_diff": max_diff(single.actor_params, sharded.actor_params)}


def run_training(mesh, chunks: int):
    stage = make_stages(CONFIG)[0]
    trainer = make_train(CONFIG, stage, PointReach(SLOTS), PointReach(SLOTS), mesh)
    agent = SAC(CONFIG.agent, SLOTS).init(jax.random.key(0))
    key = jax.random.key(1)
    if mesh is not None:
        agent, key = jax.device_put((agent, key), parallel.replicated(mesh))
    state = jax.jit(trainer.init)(key, agent, jnp.int32(0))
    chunk = jax.jit(trainer.train_chunk, donate_argnums=0)
    states, metrics = [], []
    for _ in range(chunks):
        state, m = chunk(state)
        metrics.append(jax.device_get(m))
        if len(states) < 1:
            states.append(jax.device_get((state.env.obs, state.agent.normalizer)))
    return state, states, metrics


def main() -> None:
    assert jax.device_count() == DEVICES, f"needs {DEVICES} devices; found {jax.device_count()}"
    mesh = parallel.make_mesh(DEVICES)
    result = compare_updates(mesh)
    chunks = 6
    _, single_first, single_metrics = run_training(None, chunks)
    state, sharded_first, sharded_metrics = run_training(mesh, chunks)
    # The first chunk collects only (no finished episode yet): identical trajectories.
    result["first_chunk_obs_max_diff"] = max_diff(single_first[0][0], sharded_first[0][0])
    result["first_chunk_normalizer_max_diff"] = max_diff(single_first[0][1], sharded_first[0][1])
    result["chunk_critic_loss"] = {
        "single": [float(m["critic_loss"]) for m in single_metrics[2:]],
        "sharded": [float(m["critic_loss"]) for m in sharded_metrics[2:]],
    }
    result["chunk_q"] = {
        "single": [float(m["q"]) for m in single_metrics[2:]],
        "sharded": [float(m["q"]) for m in sharded_metrics[2:]],
    }
    result["episodes"] = [int(single_metrics[-1]["episodes"]), int(sharded_metrics[-1]["episodes"])]
    # Where the state lives: each device holds its share of envs and buffer rows, and a
    # full copy of the agent that is the same on every device.
    env_leaf = jax.tree.leaves(state.env)[0]
    buffer_leaf = state.buffer.blocks
    result["env_shard_rows"] = sorted({s.data.shape[0] for s in env_leaf.addressable_shards})
    result["env_devices"] = len({s.device for s in env_leaf.addressable_shards})
    result["buffer_rows"] = [buffer_leaf.shape[0], buffer_leaf.addressable_shards[0].data.shape[0]]
    replicas = [s.data for s in jax.tree.leaves(state.agent.actor_params)[0].addressable_shards]
    result["agent_replicas"] = len(replicas)
    result["agent_replica_max_diff"] = max(
        float(np.max(np.abs(np.asarray(r) - np.asarray(replicas[0])))) for r in replicas
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
