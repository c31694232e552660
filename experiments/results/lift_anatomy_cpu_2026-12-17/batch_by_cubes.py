"""The goals of a stage's sampled batches, split by the episode's active cubes.

A policy collects `--steps` vectorised steps of a curriculum stage's training episodes
(held, placed and rehearsal starts as in training, the stochastic policy with its
epsilon-random actions) into a HER buffer; one large batch is then sampled and its
transitions are split by the number of active cubes of their episode.

JAX_PLATFORMS=cpu python experiments/results/lift_anatomy_cpu_2026-12-17/batch_by_cubes.py \
    CHECKPOINT STAGE [--placed-start-prob P] [--grasp-start-prob P] [--no-rehearse]
"""

import argparse
import json

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.config import BufferConfig, StartConfig, TrainConfig
from stackjax.curriculum import make_stages
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy
from stackjax.her import describe_batch, make_her_buffer

parser = argparse.ArgumentParser()
parser.add_argument("checkpoint")
parser.add_argument("stage", type=int, help="0: pick_and_place-1, 1: pick_and_place-2")
parser.add_argument("--placed-start-prob", type=float, default=1.0)
parser.add_argument("--grasp-start-prob", type=float, default=0.5)
parser.add_argument("--no-rehearse", action="store_true")
parser.add_argument("--envs", type=int, default=64)
parser.add_argument("--steps", type=int, default=400)
args = parser.parse_args()

sac, agent, trained = load_policy(args.checkpoint, 6)
starts = StartConfig(
    grasp_start_prob=args.grasp_start_prob, grasp_start_height=0.45, placed_start_prob=args.placed_start_prob
)
config = TrainConfig(blocks=6, starts=starts, rehearse_previous=not args.no_rehearse)
stage = make_stages(config)[args.stage]
env = StackEnv(stage.env, num_worlds=args.envs)
buffer = make_her_buffer(BufferConfig(capacity=500_000), args.envs, env.max_episode_steps, env.num_slots)


@jax.jit
def collect(key):
    key_reset, key_run = jax.random.split(key)
    state = jax.vmap(env.reset)(jax.random.split(key_reset, args.envs))

    def body(carry, key):
        state, buffer_state = carry
        action = sac.act(agent, state.obs, key)
        next_state = jax.vmap(env.step)(state, action)
        buffer_state = buffer.add(buffer_state, state.obs, action, next_state.final_obs, next_state.truncated)
        return (next_state, buffer_state), None

    (_, buffer_state), _ = jax.lax.scan(body, (state, buffer.init()), jax.random.split(key_run, args.steps))
    return buffer_state


buffer_state = collect(jax.random.key(7))
batch = jax.jit(lambda s, k: buffer.sample(s, k, 50_000))(buffer_state, jax.random.key(8))
cubes = np.asarray(jnp.sum(batch.obs.mask, -1))  # [B]
row = {"checkpoint": args.checkpoint, "stage": stage.name, "args": vars(args), "all": None, "by_cubes": {}}
row["all"] = {k: float(v) for k, v in describe_batch(batch).items()}


def rows(tree, keep):
    return jax.tree.map(lambda x: x[keep], tree)


for n in np.unique(cubes):
    part = rows(batch, cubes == n)
    row["by_cubes"][int(n)] = {"share": float(np.mean(cubes == n))} | {
        k: float(v) for k, v in describe_batch(part).items()
    }
print(json.dumps(row), flush=True)
