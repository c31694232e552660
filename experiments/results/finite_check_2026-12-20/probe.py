"""SAC's finite check, one reduction per leaf (before 2026-12-20) against one over the
leaves flattened into a vector (stackjax.agent.sac._all_finite since): compile time and
time per update of a scan of 16 updates, ReNN at the paper's size, 6 block slots.

  python experiments/results/finite_check_2026-12-20/probe.py OUT.json
"""

import json
import sys
import time

import jax
import jax.numpy as jnp

import stackjax.agent.sac as sac_lib
from stackjax.agent.sac import SAC
from stackjax.config import AgentConfig
from stackjax.her import Transition
from stackjax.provenance import stamp
from tests.test_networks import random_obs

BLOCKS, BATCH, UPDATES = 6, 256, 16
flattened = sac_lib._all_finite
per_leaf = lambda tree: jnp.all(jnp.stack([jnp.all(jnp.isfinite(x)) for x in jax.tree.leaves(tree)]))
keys = jax.random.split(jax.random.key(1), 4)
batch = Transition(
    obs=random_obs(keys[0], BLOCKS, 2, BATCH),
    action=jax.random.uniform(keys[1], (BATCH, 4), minval=-1, maxval=1),
    reward=-jax.random.randint(keys[2], (BATCH,), 0, 3).astype(jnp.float32),
    next_obs=random_obs(keys[3], BLOCKS, 2, BATCH),
)


def measure(name: str, check) -> dict:
    sac_lib._all_finite = check
    sac = SAC(AgentConfig(), BLOCKS)
    state = sac.init(jax.random.key(0))

    def step(state, key):
        return jax.lax.scan(lambda s, k: sac.update(s, batch, k), state, jax.random.split(key, UPDATES))

    start = time.perf_counter()
    compiled = jax.jit(step).lower(state, jax.random.key(2)).compile()
    compile_s = time.perf_counter() - start
    state, _ = compiled(state, jax.random.key(3))
    jax.block_until_ready(state)
    start = time.perf_counter()
    for i in range(20):
        state, _ = compiled(state, jax.random.key(4 + i))
    jax.block_until_ready(state)
    ms = (time.perf_counter() - start) / (20 * UPDATES) * 1e3
    row = {"check": name, "compile_s": round(compile_s, 2), "ms_per_update": round(ms, 3), **stamp()}
    print(name, row["compile_s"], row["ms_per_update"], flush=True)
    return row


rows = [measure(name, check) for name, check in [("per_leaf", per_leaf), ("flattened", flattened)] * 2]
json.dump(rows, open(sys.argv[1], "w"), indent=1)
