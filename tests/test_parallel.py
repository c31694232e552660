"""Data parallelism on 4 CPU devices (`XLA_FLAGS=--xla_force_host_platform_device_count=4`,
in a subprocess, since the device count is fixed when JAX starts): the same global
batch and seed give the same update on 1 device and on 4, the same trajectories until
learning starts, and the same losses within sampling noise after; each device holds
only its share of envs and buffer rows, and the same agent."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
HELPER = ROOT / "tests" / "helpers" / "data_parallel.py"


@pytest.fixture(scope="module")
def compared():
    env = {**os.environ, "JAX_PLATFORMS": "cpu", "XLA_FLAGS": "--xla_force_host_platform_device_count=4"}
    done = subprocess.run([sys.executable, str(HELPER)], capture_output=True, text=True, env=env, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_an_update_is_the_same_on_one_device_and_on_four(compared):
    losses = compared["update_losses"]
    np.testing.assert_allclose(losses["sharded"], losses["single"], rtol=1e-5)
    assert compared["update_params_max_diff"] < 1e-4  # float sums in another order


def test_collection_is_the_same_on_one_device_and_on_four(compared):
    # The first chunk only collects: per-env resets, actions and the normaliser's
    # statistics gathered over devices match the single-device run.
    assert compared["first_chunk_obs_max_diff"] < 1e-5
    assert compared["first_chunk_normalizer_max_diff"] < 1e-5
    assert compared["episodes"] == [16, 16]


def test_training_losses_agree_within_sampling_noise(compared):
    # Each device samples its quarter of the batch from its own envs' episodes, so
    # batches differ: losses agree to 10 % (seen: 1.2 %), not bit for bit.
    for name in ("chunk_critic_loss", "chunk_q"):
        np.testing.assert_allclose(compared[name]["sharded"], compared[name]["single"], rtol=0.1)


def test_each_device_holds_its_share_of_envs_and_buffer_and_the_same_agent(compared):
    assert compared["env_devices"] == 4 and compared["env_shard_rows"] == [16 // 4]
    total_rows, rows_per_device = compared["buffer_rows"]
    assert rows_per_device * 4 == total_rows
    assert compared["agent_replicas"] == 4 and compared["agent_replica_max_diff"] == 0.0
