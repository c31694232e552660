"""The persistent compilation cache of stackjax's commands (`stackjax.compile_cache`): on
by default under the user's cache home, and JAX's own variables win."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

from stackjax.compile_cache import cache_dir

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Enables the cache as the commands do, then compiles one program (the threshold of 0 s
# makes JAX keep even this quick one).
COMPILE_ONE = """
import jax, jax.numpy as jnp
from stackjax import compile_cache
directory = compile_cache.enable()
jax.jit(lambda x: jnp.sin(x) @ x.T).lower(jnp.ones((8, 8))).compile()
print(directory)
"""


def test_the_directory_is_the_users_cache_home_unless_jax_names_one_or_is_off():
    assert cache_dir(True, None, {"XDG_CACHE_HOME": "/x", "HOME": "/h"}) == pathlib.Path("/x/stackjax/jax")
    assert cache_dir(True, None, {"HOME": "/h"}) == pathlib.Path("/h/.cache/stackjax/jax")
    assert cache_dir(True, "/mine", {"XDG_CACHE_HOME": "/x"}) == pathlib.Path("/mine")
    assert cache_dir(False, "/mine", {"XDG_CACHE_HOME": "/x"}) is None


def _compile_one(tmp_path: pathlib.Path, **variables: str) -> str:
    env = {k: v for k, v in os.environ.items() if k != "JAX_COMPILATION_CACHE_DIR"}
    env |= {"JAX_PLATFORMS": "cpu", "XDG_CACHE_HOME": str(tmp_path), "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS": "0"}
    done = subprocess.run(
        [sys.executable, "-c", COMPILE_ONE], capture_output=True, text=True, cwd=ROOT, env=env | variables, timeout=120
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout.strip()


def test_a_command_writes_its_compiled_programs_under_the_cache_home(tmp_path):
    assert _compile_one(tmp_path) == str(tmp_path / "stackjax" / "jax")
    assert any((tmp_path / "stackjax" / "jax").iterdir())


def test_jax_s_own_variables_name_another_directory_or_turn_it_off(tmp_path):
    mine = tmp_path / "mine"
    assert _compile_one(tmp_path, JAX_COMPILATION_CACHE_DIR=str(mine)) == str(mine)
    assert any(mine.iterdir())
    assert _compile_one(tmp_path, JAX_ENABLE_COMPILATION_CACHE="false") == "None"
    assert not (tmp_path / "stackjax").exists()
