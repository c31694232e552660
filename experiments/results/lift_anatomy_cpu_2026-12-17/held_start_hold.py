"""Does a policy keep a cube it starts holding? Held starts only (the cube in the closed
fingers, lifted by U(0, 0.45) m), with 1 cube, or with 2 where the other starts at its
goal; the deterministic policy, 64 episodes, seed 5.

JAX_PLATFORMS=cpu python experiments/results/lift_anatomy_cpu_2026-12-17/held_start_hold.py CHECKPOINT...
"""

import json
import sys

import jax
import numpy as np

from stackjax.config import EnvConfig, StartConfig
from stackjax.env.reward import DELTA
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import StackEnv
from stackjax.evaluate import load_policy, run_episodes, trained_physics

EPISODES, SEED = 64, 5

for checkpoint in sys.argv[1:]:
    sac, agent, trained = load_policy(checkpoint, 2)
    row = {"policy": checkpoint}
    for cubes in (1, 2):
        starts = StartConfig(grasp_start_prob=1.0, grasp_start_height=0.45, placed_start_prob=1.0)
        physics = trained_physics(trained)
        config = EnvConfig("pick_and_place", cubes, max_blocks=sac.num_slots, physics=physics, starts=starts)
        env = StackEnv(config, num_worlds=EPISODES)
        result = run_episodes(env, sac, agent, EPISODES, SEED, record=True)
        z0 = np.asarray(result["obs"].blocks)[0, :, :cubes, 2]  # [E, N] heights at the start
        held = z0.argmax(-1)  # the held cube is the one lifted at the start
        z = np.asarray(result["block_pos"])[:, np.arange(EPISODES), held, 2]  # [T, E]
        started_up = z0.max(-1) > BLOCK_HALF + DELTA  # held more than DELTA up at the start
        up = z > BLOCK_HALF + DELTA
        action = np.asarray(jax.jit(sac.act, static_argnames="deterministic")(agent, result["obs"], None, True))
        row[f"{cubes}_cubes"] = {
            "episodes_started_up": int(started_up.sum()),
            "still_up_after_5_steps": float(up[4, started_up].mean()),
            "still_up_after_20_steps": float(up[19, started_up].mean()),
            "still_up_at_end": float(up[-1, started_up].mean()),
            "finger_cmd_first_5_steps_mean": float(action[:5, started_up, 3].mean()),
            "success": float(np.mean(result["success"])),
        }
    print(json.dumps(row), flush=True)
