"""The paper-experiment scripts end to end on MJX, with a barely trained policy
(PointReach, one chunk): failure modes and attention maps."""

from __future__ import annotations

import csv
import json
import pathlib
import sys

import numpy as np
import pytest

from stackjax import train as train_lib
from stackjax.failures import MODES
from tests.helpers.reach_train import CHUNK_STEPS, NUM_ENVS, reach_envs, tiny_config

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "experiments"))
import attention_maps  # noqa: E402
import failure_modes  # noqa: E402
import zero_shot  # noqa: E402


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    run = tmp_path_factory.mktemp("policy") / "run"
    train_lib.train(tiny_config(run, NUM_ENVS * CHUNK_STEPS), make_env=reach_envs)
    return run


def test_failure_modes_script_writes_counts_csv_and_chart(checkpoint, tmp_path):
    out = tmp_path / "out"
    failure_modes.main(
        ["--checkpoint", str(checkpoint), "--cases", "tower:2", "--episodes", "4", "--out-dir", str(out)]
    )
    record = json.loads((out / "failure_modes.json").read_text())
    counts = record["rows"][0]["counts"]
    assert sum(counts.values()) == 4 and set(counts) == {"success", *MODES}
    assert {"device", "date", "versions", "command"} <= set(record)
    with (out / "failure_modes.csv").open() as file:
        assert [r["case"] for r in csv.DictReader(file)] == ["tower:2"]
    assert (out / "failure_modes.png").stat().st_size > 10_000


def test_attention_maps_script_draws_frames_and_row_stochastic_matrices(checkpoint, tmp_path):
    assert attention_maps.key_frames(np.array([0, 0, 1, 1, 2, 2]), 6) == [0, 2, 4, 5]
    assert len(attention_maps.key_frames(np.arange(20), 6)) == 6
    out = tmp_path / "out"
    attention_maps.main(["--checkpoint", str(checkpoint), "--blocks", "2", "--episodes", "2", "--out-dir", str(out)])
    record = json.loads((out / "attention.json").read_text())
    attention = np.array(record["attention_last_round"])  # [F, 2, 2]
    assert attention.shape == (len(record["frame_steps"]), 2, 2)
    np.testing.assert_allclose(attention.sum(-1), 1.0, atol=1e-3)  # each block's weights over the blocks
    assert record["frame_steps"][0] == 0 and record["frame_steps"][-1] == 99  # a 2-block episode: 100 steps
    assert (out / "attention.png").stat().st_size > 20_000


def test_zero_shot_script_evaluates_every_policy_on_every_case(checkpoint, tmp_path):
    out = tmp_path / "out"
    cases = ["tower:2", "tower:3", "pyramid:3"]  # the policy has 2 block slots: 3 is zero-shot
    zero_shot.main([str(checkpoint), "--cases", *cases, "--episodes", "2", "--out-dir", str(out)])
    with (out / "zero_shot.csv").open() as file:
        rows = list(csv.DictReader(file))
    assert [f"{r['task']}:{r['blocks']}" for r in rows] == cases
    assert all(0.0 <= float(r["success_rate"]) <= 1.0 and r["trained"] == "direct-renn-2" for r in rows)
    assert {"device", "date", "versions", "command"} <= set(json.loads((out / "zero_shot.json").read_text()))
    assert (out / "zero_shot.png").stat().st_size > 10_000


@pytest.mark.parametrize("script", ["failure_modes", "zero_shot"])
def test_experiment_scripts_refuse_a_bad_case_with_one_line(script, checkpoint, tmp_path, capsys):
    module = {"failure_modes": failure_modes, "zero_shot": zero_shot}[script]
    target = ["--checkpoint", str(checkpoint)] if script == "failure_modes" else [str(checkpoint)]
    with pytest.raises(SystemExit) as exit:
        module.main([*target, "--cases", "castle:3", "--out-dir", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2 and err.startswith("error: --cases") and len(err.splitlines()) == 1, err
    assert not (tmp_path / "out").exists()
