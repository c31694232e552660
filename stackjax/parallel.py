"""Data parallelism over a one-axis device mesh (`jax.sharding` and `jax.shard_map`):
the envs and their replay-buffer rows are split across devices, the agent is
replicated, and gradients and normaliser statistics are combined across devices
inside the same compiled iteration (the all-reduce of synchronous data-parallel SGD,
as the paper's 35 workers averaged their gradients: Li et al., ICRA 2020,
https://arxiv.org/abs/1912.11032).

Every per-env or per-sample random draw is made for the whole batch and each device
keeps its own rows, so acting, env resets and the update's noise do not depend on how
many devices share the batch. Only replay sampling differs: each device samples its
share of the batch from its own envs' episodes.

Inside a sharded function the helpers below take the mesh axis name; with
`axis_name=None` (one device, no `shard_map`) they are the identity.
"""

from __future__ import annotations

import os
from collections.abc import Callable

import jax
from jax.sharding import Mesh, NamedSharding, PartitionSpec

AXIS = "data"  # the mesh axis that envs, buffer rows and batches are split over


def make_mesh(devices: int | None = None) -> Mesh:
    """A mesh over the first `devices` visible devices (None: all of them). Raises
    ValueError for more devices than JAX sees."""
    visible = jax.devices()
    count = len(visible) if devices is None else devices
    if not (isinstance(count, int) and 1 <= count <= len(visible)):
        raise ValueError(f"devices must be in 1..{len(visible)} (the devices JAX sees); got {devices!r}")
    return jax.make_mesh((count,), (AXIS,), devices=visible[:count])


def split_evenly(total: int, parts: int, name: str) -> int:
    """`total // parts`, or ValueError naming the flag if it does not divide."""
    if total % parts:
        raise ValueError(f"{name} must be a multiple of the {parts} devices; got {total}")
    return total // parts


def sharded(mesh: Mesh) -> NamedSharding:
    """Split along the leading axis (envs, buffer rows) over the mesh."""
    return NamedSharding(mesh, PartitionSpec(AXIS))


def replicated(mesh: Mesh) -> NamedSharding:
    return NamedSharding(mesh, PartitionSpec())


def device_rows(draw: Callable, key: jax.Array, shape: tuple[int, ...], axis_name: str | None) -> jax.Array:
    """`draw(key, shape)` for this device's rows [shape[0], ...] of the whole batch
    [devices x shape[0], ...]: the same numbers whatever the number of devices."""
    if axis_name is None:
        return draw(key, shape)
    rows = shape[0]
    whole = draw(key, (rows * jax.lax.axis_size(axis_name), *shape[1:]))
    return jax.lax.dynamic_slice_in_dim(whole, jax.lax.axis_index(axis_name) * rows, rows)


def device_key(key: jax.Array, axis_name: str | None) -> jax.Array:
    """A key of this device's own (for draws that should differ between devices)."""
    return key if axis_name is None else jax.random.fold_in(key, jax.lax.axis_index(axis_name))


def mean(tree, axis_name: str | None):
    return tree if axis_name is None else jax.lax.pmean(tree, axis_name)


def total(tree, axis_name: str | None):
    return tree if axis_name is None else jax.lax.psum(tree, axis_name)


def all_true(flag: jax.Array, axis_name: str | None) -> jax.Array:
    """Whether `flag` holds on every device (the same answer on each)."""
    return flag if axis_name is None else jax.lax.pmin(flag.astype(jax.numpy.int32), axis_name) > 0


def initialize_distributed() -> bool:
    """Join a multi-host run if `JAX_COORDINATOR_ADDRESS` (host:port of process 0) is
    set; `JAX_NUM_PROCESSES` and `JAX_PROCESS_ID` give the rest, or JAX detects them
    from the cluster (SLURM, Open MPI, Kubernetes). A single host needs none of it.
    Returns whether a multi-host run was joined."""
    address = os.environ.get("JAX_COORDINATOR_ADDRESS")
    if not address:
        return False
    number = lambda name: int(os.environ[name]) if os.environ.get(name) else None
    jax.distributed.initialize(address, number("JAX_NUM_PROCESSES"), number("JAX_PROCESS_ID"))
    return True
