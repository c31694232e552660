"""JAX's persistent compilation cache for stackjax's commands, on by default.

A training chunk takes 40-70 s to compile (a 2-core CPU; an H200 with warp, one stage),
and every resumed segment, evaluation or rerun of the same config compiled it anew. With
the cache, `python -m stackjax.train` and `python -m stackjax.evaluate` load the
compiled programs of an earlier process from disk and compile only what changed: on the
2-core CPU the smoke preset's three stages compile in 8-10 s instead of 37-46 s
(`benchmarks/results/compile_cache_cpu_2026-12-24.json`, NOTES.md). What is left is tracing and
lowering, which the cache does not skip.

The directory is `$XDG_CACHE_HOME/stackjax/jax` (`~/.cache/stackjax/jax`). JAX's own
variables win: `JAX_COMPILATION_CACHE_DIR` names another, and
`JAX_ENABLE_COMPILATION_CACHE=false` turns the cache off. Library code (benchmarks, which
time compilation, and tests) does not call `enable`, so it keeps JAX's default, off.
https://docs.jax.dev/en/latest/persistent_compilation_cache.html
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Mapping

import jax


def cache_dir(enabled: bool, configured: str | None, environ: Mapping[str, str]) -> pathlib.Path | None:
    """The cache directory to use: None when the cache is off, else the configured one
    (`JAX_COMPILATION_CACHE_DIR`), else stackjax's under the user's cache home."""
    if not enabled:
        return None
    if configured:
        return pathlib.Path(configured)
    home = environ.get("XDG_CACHE_HOME") or pathlib.Path(environ.get("HOME") or pathlib.Path.home()) / ".cache"
    return pathlib.Path(home) / "stackjax" / "jax"


def enable(environ: Mapping[str, str] = os.environ) -> pathlib.Path | None:
    """Point JAX's persistent cache at `cache_dir(...)`, before the first compilation;
    returns the directory in use (None: off)."""
    directory = cache_dir(jax.config.jax_enable_compilation_cache, jax.config.jax_compilation_cache_dir, environ)
    if directory is not None and jax.config.jax_compilation_cache_dir is None:
        jax.config.update("jax_compilation_cache_dir", str(directory))
    return directory
