"""The Colab notebooks run top to bottom on the CPU with tiny settings (nbclient,
with a cell of overrides after the one tagged "parameters", as papermill does)."""

from __future__ import annotations

import os
import pathlib

import nbclient
import nbformat
import pytest

from stackjax import train as train_lib
from tests.helpers.reach_train import CHUNK_STEPS, NUM_ENVS, reach_envs, tiny_config

NOTEBOOKS = pathlib.Path(__file__).resolve().parents[1] / "notebooks"


def execute(name: str, overrides: str, cwd: pathlib.Path) -> nbformat.NotebookNode:
    book = nbformat.read(NOTEBOOKS / name, as_version=4)
    at = next(i for i, c in enumerate(book.cells) if "parameters" in c.metadata.get("tags", []))
    book.cells.insert(at + 1, nbformat.v4.new_code_cell(overrides))
    os.environ.setdefault("MUJOCO_GL", "egl")  # the kernel inherits the environment
    nbclient.NotebookClient(
        book, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(cwd)}}
    ).execute()
    return book


def outputs(book) -> str:
    return "\n".join(o.get("text", "") + str(o.get("data", {}).get("text/plain", "")) for c in book.cells
                     if c.cell_type == "code" for o in c.get("outputs", []))  # fmt: skip


def test_quickstart_trains_plots_evaluates_and_shows_a_video(tmp_path):
    book = execute("quickstart.ipynb", 'PRESET = "smoke"\nTOTAL_STEPS = 400\nEPISODES = 4\nRUN_DIR = "run"', tmp_path)
    text = outputs(book)
    assert "'env_steps': 400" in text and "success_rate" in text
    assert (tmp_path / "run" / "curves.png").is_file() and (tmp_path / "run" / "episode.mp4").stat().st_size > 1000
    assert any("text/html" in o.get("data", {}) for o in book.cells[-1].outputs)  # the inline video


def test_analysis_runs_zero_shot_attention_and_failure_modes(tmp_path):
    train_lib.train(tiny_config(tmp_path / "policy", NUM_ENVS * CHUNK_STEPS), make_env=reach_envs)
    # the evaluations of test_experiments' zero-shot and failure-mode tests, which the compile cache serves
    overrides = 'CHECKPOINT = "policy"\nBLOCKS = 2\nCASES = ["tower:2", "pyramid:3"]\nEPISODES = 4'
    book = execute("analysis.ipynb", overrides, tmp_path)
    text = outputs(book)
    assert "| tower | 2 |" in text and "| pyramid | 3 |" in text
    assert "'success'" in text and "'oscillation_without_progress'" in text  # the failure-mode counts
    images = [o for c in book.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) == 2  # the attention figure and the failure-mode bars


@pytest.mark.parametrize("name", ["quickstart.ipynb", "analysis.ipynb"])
def test_notebooks_open_in_colab_with_a_parameters_cell(name):
    book = nbformat.read(NOTEBOOKS / name, as_version=4)
    nbformat.validate(book)
    assert book.metadata["kernelspec"]["name"] == "python3" and "colab" in book.metadata
    assert sum("parameters" in c.metadata.get("tags", []) for c in book.cells) == 1
    assert not any(c.get("outputs") for c in book.cells if c.cell_type == "code")  # committed clean
