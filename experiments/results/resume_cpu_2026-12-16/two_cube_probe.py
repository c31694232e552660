"""Can a checkpoint place cubes with two on the table? pick_and_place with 2 cubes,
64 episodes: the share of each cube placed at the end, first with both cubes visible to
the policy, then with cube 1 masked out of its observation (still on the table). A
policy that places cube 0 only when cube 1 is hidden has an attention that cannot yet
tell the cubes apart (LOG, 2026-12-16). Last, from placed starts (`--placed-start-prob
1`: the cube whose goal is not the highest starts at it): the share of episodes that end with both
placed, the free one put beside the one to leave alone. Run on a CPU as:

  JAX_PLATFORMS=cpu python experiments/results/resume_cpu_2026-12-16/two_cube_probe.py CHECKPOINT...
"""

import dataclasses
import sys

import jax
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.reward import blocks_placed
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, trained_physics

E = 64  # episodes


def placed_at_end(sac, agent, env, hide_cube1: bool) -> np.ndarray:
    """Whether each episode ends with cube 0 / cube 1 at its goal [E, 2]."""

    def run(key):
        state = jax.vmap(env.reset)(jax.random.split(key, E))

        def body(state, key):
            obs = state.obs.replace(mask=state.obs.mask.at[:, 1].set(False)) if hide_cube1 else state.obs
            state = jax.vmap(env.step)(state, sac.act(agent, obs, key, deterministic=True))
            final = state.final_obs
            return state, blocks_placed(final.block_pos, final.goal, final.mask)

        _, placed = jax.lax.scan(body, state, jax.random.split(key, env.max_episode_steps))
        return placed[-1, :, :2]  # [E, 2]

    return np.asarray(jax.jit(run)(jax.random.key(5)))


for checkpoint in sys.argv[1:]:
    sac, agent, trained = load_policy(checkpoint, 2)
    config = EnvConfig("pick_and_place", 2, sac.num_slots, physics=trained_physics(trained))
    env = StackEnv(config, num_worlds=E)
    both, hidden = (placed_at_end(sac, agent, env, hide).mean(0) for hide in (False, True))
    placed_env = StackEnv(dataclasses.replace(config, starts=StartConfig(placed_start_prob=1.0)), num_worlds=E)
    from_placed = placed_at_end(sac, agent, placed_env, False).all(1).mean()
    print(
        f"{checkpoint}: cubes 0 / 1 placed {both[0]:.0%} / {both[1]:.0%}; "
        f"with cube 1 hidden {hidden[0]:.0%} / {hidden[1]:.0%}; "
        f"from placed starts both placed {from_placed:.0%}",
        flush=True,
    )
