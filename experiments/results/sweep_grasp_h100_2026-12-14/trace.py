"""Trace a pick-and-place checkpoint's air-goal episodes: every third step's gripper
position, finger joints, cube position and deterministic action (the LOG entry of
2026-12-14). Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/sweep_grasp_h100_2026-12-14/trace.py RUN_DIR
"""

import sys

import jax
import numpy as np

from stackjax.evaluate import load_policy, make_evaluator, policy_env

run = sys.argv[1]
E = 32  # episodes
sac, agent, trained = load_policy(run, 1)
env = policy_env(sac, trained, "pick_and_place", 1, E)
res = jax.device_get(jax.jit(make_evaluator(env, sac, E, True, True))(agent, jax.random.key(3)))
obs = res["obs"]
# actions along the trajectory
acts = jax.device_get(jax.vmap(lambda o: sac.act(agent, o, jax.random.key(0), deterministic=True))(obs))  # [T,E,4]
goals = res["goals"][:, 0]
lifted = res["lifted_goal"]
succ = res["success"]
qpos = res["qpos"]
bp = res["block_pos"][:, :, 0]
print("success", succ.mean(), "air", succ[lifted].mean(), "table", succ[~lifted].mean())
for e in np.where(lifted)[0][:6]:
    print(f"--- ep {e} goal {np.round(goals[e], 3)} success {succ[e]}")
    for t in range(0, 50, 3):
        grip, fingers = np.round(qpos[t, e, :3], 3), np.round(qpos[t, e, 3:5], 4)
        print(f"t{t:2d} grip {grip} fingers {fingers} cube {np.round(bp[t, e], 3)} a {np.round(acts[t, e], 2)}")
