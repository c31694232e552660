"""Critic values (the smaller of the twin Q) of a pick-and-place checkpoint for air goals
more than 15 cm up: at the free start, with the cube held (closed fingers at its centre)
and with the open fingers around it, for the policy's and some fixed actions (the LOG
entry of 2026-12-14). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/sweep_grasp_h100_2026-12-14/qprobe.py RUN_DIR
"""

import sys

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.goals import has_lifted_goal
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, trained_physics

run = sys.argv[1]
E = 256
sac, agent, trained = load_policy(run, 1)
physics = trained_physics(trained)


def make_env(grasp_start_prob):
    config = EnvConfig(
        "pick_and_place", 1, sac.num_slots, physics=physics, starts=StartConfig(grasp_start_prob=grasp_start_prob)
    )
    return StackEnv(config, num_worlds=E)


free_env, held_env = make_env(0.0), make_env(1.0)
keys = jax.random.split(jax.random.key(11), E)
free = jax.vmap(free_env.reset)(keys)
held = jax.vmap(held_env.reset)(keys)
air = np.asarray(has_lifted_goal(free.obs.goal, free.obs.mask)) & (np.asarray(free.obs.goal[:, 0, 2]) > 0.15)
# open fingers around the cube: the held state with fingers opened (qpos and obs)
opened = held.replace(data=held.data.replace(qpos=held.data.qpos.at[:, 3:5].set(held_env.config.physics.finger_open)))
step = jax.jit(jax.vmap(held_env.step))
opened = step(opened, jnp.tile(jnp.array([0.0, 0.0, 0.0, 1.0]), (E, 1)))  # one still step: obs consistent


def q(state_obs, action):
    nobs = sac.normalize(agent, state_obs)
    return np.asarray(sac.networks.critic.apply(agent.critic_params, nobs, action)).min(0)


def policy_action(obs):
    return sac.act(agent, obs, None, deterministic=True)


def A(a):
    return jnp.tile(jnp.asarray(a, jnp.float32), (E, 1))


# The same held states with the goal 10 cm straight above the cube: where carrying it goes.
above = held.obs.replace(goal=held.obs.goal.at[:, 0].set(held.obs.block_pos[:, 0] + jnp.array([0.0, 0.0, 0.1])))
rows = {
    "free start, policy action": q(free.obs, policy_action(free.obs)),
    "free start, straight up, open": q(free.obs, A([0, 0, 1, 1])),
    "held, policy action": q(held.obs, policy_action(held.obs)),
    "held, up closed": q(held.obs, A([0, 0, 1, -1])),
    "held, up open": q(held.obs, A([0, 0, 1, 1])),
    "held, goal 10 cm above, up closed": q(above, A([0, 0, 1, -1])),
    "held, goal 10 cm above, up open": q(above, A([0, 0, 1, 1])),
    "open around cube, policy action": q(opened.obs, policy_action(opened.obs)),
    "open around cube, close in place": q(opened.obs, A([0, 0, 0, -1])),
    "open around cube, up open": q(opened.obs, A([0, 0, 1, 1])),
}
print(f"{air.sum()} air goals above 0.15 m of {E}")
table = ~np.asarray(has_lifted_goal(free.obs.goal, free.obs.mask))
for name, values in rows.items():
    print(f"{name:36s} Q mean {values[air].mean():7.2f}  (table goals {values[table].mean():6.2f})")
pa = np.asarray(policy_action(held.obs))[air]
print("held, policy's gripper action: mean", pa[:, 3].mean().round(2), "dz mean", pa[:, 2].mean().round(2))
pa = np.asarray(policy_action(opened.obs))[air]
print("open around cube, policy's gripper action: mean", pa[:, 3].mean().round(2), "dz mean", pa[:, 2].mean().round(2))
