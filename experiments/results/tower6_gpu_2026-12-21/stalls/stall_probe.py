"""One-off probe (twenty-ninth session): what the policy is doing at the end of the
tower episodes that stall with 0 or 1 cubes placed. The same episodes as
`experiments/failure_modes.py --seed 1 --episodes 100` (seed 1, deterministic).

  python experiments/results/tower6_gpu_2026-12-21/stalls/stall_probe.py CHECKPOINT BLOCKS

Prints, per such episode at its last step: which cube sits on the base goal (its own,
another, none), whether a cube is held off the table near the fingers, the gripper
height and distance to the base goal, the finger joints' sum, and the cube nearest the
gripper: its distance (and in the plane), its place in the tower (0: the base), whether
it is placed, and how far in the plane its nearest other cube stands. And what the
critic (min of the twin Qs) makes of that last observation: the averaged actor's action
(what evaluation plays), "lift and open" (up at full speed, fingers open) and the best
and median of 4,096 uniform random actions, with the share of those the actor beats.
"""

import json
import sys

import jax
import jax.numpy as jnp
import numpy as np

from stackjax.env.reward import DELTA
from stackjax.evaluate import load_policy, policy_env, run_episodes
from stackjax.failures import episode_modes

checkpoint, blocks = sys.argv[1], int(sys.argv[2])
sac, agent, trained = load_policy(checkpoint, blocks)
env = policy_env(sac, trained, "tower", blocks, 100, "jax")
result = run_episodes(env, sac, agent, 100, 1, record=True)
modes = episode_modes(result)
placed = np.asarray(result["placed"])  # [T, E]
block_pos = np.asarray(result["block_pos"])  # [T, E, K, 3] after each step
robot = np.asarray(result["obs"].robot)  # [T, E, 10] before each step
goals, masks = np.asarray(result["goals"]), np.asarray(result["masks"])  # [E, K, 3], [E, K]
RANDOM = 4096
random_actions = jax.random.uniform(jax.random.key(0), (RANDOM, 4), minval=-1.0, maxval=1.0)
lift_open = jnp.array([0.0, 0.0, 1.0, 1.0])


@jax.jit
def critic_view(obs):
    """Min-Q [R + 2] of one observation under the random actions, lift-and-open and
    the averaged actor's deterministic action."""
    played = sac.act(agent, obs, None, deterministic=True, evaluation=True)
    actions = jnp.concatenate([random_actions, lift_open[None], played[None]])  # [R + 2, 4]
    batch = jax.tree.map(lambda x: jnp.broadcast_to(x, (len(actions), *x.shape)), sac.normalize(agent, obs))
    return jnp.min(sac.networks.critic.apply(agent.critic_params, batch, actions), axis=0)


rows = []
for e, mode in enumerate(modes):
    if mode != "stalled" or placed[-1, e] > 1:
        continue
    active = np.flatnonzero(masks[e])
    base = active[np.argmin(goals[e, active, 2])]  # the cube whose goal is lowest
    pos = block_pos[-2, e]  # the last step before the auto-reset
    near = [k for k in active if np.linalg.norm(pos[k] - goals[e, base]) <= DELTA]
    grip = robot[-1, e, :3]
    rest_z = goals[e, base, 2]
    held = [k for k in active if pos[k, 2] > rest_z + 0.01 and np.linalg.norm(pos[k] - grip) < 0.04]
    order = list(active[np.argsort(goals[e, active, 2])])  # cubes from the base up
    nearest = min(active, key=lambda k: np.linalg.norm(pos[k] - grip))
    q = np.asarray(critic_view(jax.tree.map(lambda x, e=e: x[-1, e], result["obs"])))
    q_random, q_lift, q_actor = q[:RANDOM], q[RANDOM], q[RANDOM + 1]
    rows.append(
        {
            "episode": e,
            "placed_at_end": int(placed[-1, e]),
            "on_base_goal": "own" if base in near else ("other" if near else "none"),
            "held_in_air": bool(held),
            "gripper_above_base_goal_cm": round(float(grip[2] - rest_z) * 100, 1),
            "gripper_to_base_goal_xy_cm": round(float(np.linalg.norm(grip[:2] - goals[e, base, :2])) * 100, 1),
            "finger_joints_cm": round(float(robot[-1, e, 3] + robot[-1, e, 4]) * 100, 1),
            "nearest_cube_cm": round(float(np.linalg.norm(pos[nearest] - grip)) * 100, 1),
            "nearest_cube_xy_cm": round(float(np.linalg.norm(pos[nearest, :2] - grip[:2])) * 100, 1),
            "nearest_cube_level": order.index(nearest),
            "neighbour_xy_cm": round(
                float(min(np.linalg.norm(pos[k, :2] - pos[nearest, :2]) for k in active if k != nearest)) * 100, 1
            ),
            "nearest_cube_placed": bool(np.linalg.norm(pos[nearest] - goals[e, nearest]) <= DELTA),
            "q_actor": round(float(q_actor), 2),
            "q_lift_open": round(float(q_lift), 2),
            "q_random_best": round(float(q_random.max()), 2),
            "q_random_median": round(float(np.median(q_random)), 2),
            "actor_beats_random": round(float(np.mean(q_actor > q_random)), 3),
        }
    )
for row in rows:
    print(json.dumps(row))
