"""The XLA:CPU flag that keeps MJX from deadlocking on CPU hosts with few cores.

jaxlib 0.10's batched LAPACK kernels (behind `jax.scipy.linalg.cho_factor`, which
MJX calls for the mass matrix and for the Newton solver's Hessian) split a large
batch into tasks on XLA:CPU's intra-op thread pool and then wait on a pool thread
until the tasks are done. XLA's default, concurrency-optimised scheduler lets two
such kernels run at once; on a pool of two threads (2 cores: CI, laptops, Colab)
each then waits for tasks that no free thread is left to run, and the program sits
idle for ever. Measured on the 2-core CPU (`experiments/results/LOG.md`,
2026-12-16, ninth session): one env step hangs from 32 worlds with six cubes and from
about 124 with two. gdb shows both pool threads in `jax::ParallelBatchMap` under
`lapack_spotrf_ffi`.

XLA's memory-optimising scheduler orders the two factorisations one after the
other; the CPU preset's training then runs about 15-20 % fewer env steps/s, and a GPU
is unaffected. The flag is read when JAX compiles its first program, so it is set on
importing `stackjax` (after `import jax` is early enough); a user who sets it in
XLA_FLAGS keeps their choice. jaxlib 0.10.2's flag list marks the flag deprecated, yet
it still ends the hang there (LOG, 2026-12-25, forty-ninth session: 128 two-cube worlds
finish in 46 s with `=false`, hang past 240 s with `=true`). Drop it once jaxlib runs
batched LAPACK calls inline.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

SCHEDULER_FLAG = "--xla_cpu_enable_concurrency_optimized_scheduler"


def add_scheduler_flag(environ: MutableMapping[str, str] = os.environ) -> None:
    """Append `SCHEDULER_FLAG=false` to XLA_FLAGS unless it names the flag already."""
    flags = environ.get("XLA_FLAGS", "")
    if SCHEDULER_FLAG not in flags:
        environ["XLA_FLAGS"] = f"{flags} {SCHEDULER_FLAG}=false".strip()
