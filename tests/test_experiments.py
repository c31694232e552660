"""The paper-experiment scripts end to end on MJX, with a barely trained policy
(PointReach, one chunk): failure modes and attention maps."""

from __future__ import annotations

import csv
import json
import pathlib
import statistics
import sys

import jax.numpy as jnp
import numpy as np
import pytest

from stackjax import train as train_lib
from stackjax.env.stack import Observation
from stackjax.failures import MODES
from stackjax.logger import read_metrics
from tests.helpers.reach_train import CHUNK_STEPS, NUM_ENVS, reach_envs, tiny_config

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))
import attention_maps  # noqa: E402
import curricula  # noqa: E402
import failure_modes  # noqa: E402
import sweep  # noqa: E402
import table1  # noqa: E402
import two_cube_probe  # noqa: E402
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
    counts, outcomes = record["rows"][0]["counts"], record["rows"][0]["outcomes"]
    assert sum(counts.values()) == 4 and set(counts) == {"success", *MODES}
    # one outcome per episode, agreeing with the counts; at most 2 cubes placed of 2
    assert sorted(o["mode"] for o in outcomes) == sorted(m for m, n in counts.items() for _ in range(n))
    assert all(0 <= o["placed_at_end"] <= o["most_placed"] <= 2 for o in outcomes)
    assert {"device", "date", "versions", "command"} <= set(record)
    with (out / "failure_modes.csv").open() as file:
        assert [r["case"] for r in csv.DictReader(file)] == ["tower:2"]
    assert (out / "failure_modes.png").stat().st_size > 10_000


def test_attention_maps_script_draws_frames_and_row_stochastic_matrices(checkpoint, tmp_path):
    assert attention_maps.key_frames(np.array([0, 0, 1, 1, 2, 2]), 6) == [0, 2, 4, 5]
    assert len(attention_maps.key_frames(np.arange(20), 6)) == 6
    out = tmp_path / "out"
    # 4 episodes, as in the failure-mode test: the same recorded evaluation, which the compile cache serves
    attention_maps.main(["--checkpoint", str(checkpoint), "--blocks", "2", "--episodes", "4", "--out-dir", str(out)])
    record = json.loads((out / "attention.json").read_text())
    attention = np.array(record["attention_last_round"])  # [F, 2, 2]
    assert attention.shape == (len(record["frame_steps"]), 2, 2)
    np.testing.assert_allclose(attention.sum(-1), 1.0, atol=1e-3)  # each block's weights over the blocks
    assert record["frame_steps"][0] == 0 and record["frame_steps"][-1] == 99  # a 2-block episode: 100 steps
    assert (out / "attention.png").stat().st_size > 20_000


def test_zero_shot_script_evaluates_every_policy_on_every_case(checkpoint, tmp_path, capsys):
    out = tmp_path / "out"
    cases = ["tower:2", "pyramid:3"]  # the policy has 2 block slots: 3 is zero-shot
    zero_shot.main([str(checkpoint), "--cases", cases[0], "--episodes", "4", "--out-dir", str(out)])
    assert [json.loads(line)["task"] for line in capsys.readouterr().out.splitlines()] == ["tower"]
    # run again with both cases (as in the notebook): it goes on from the first cell
    zero_shot.main([str(checkpoint), "--cases", *cases, "--episodes", "4", "--out-dir", str(out)])
    assert [json.loads(line)["task"] for line in capsys.readouterr().out.splitlines()] == ["pyramid"]
    with (out / "zero_shot.csv").open() as file:
        rows = list(csv.DictReader(file))
    assert [f"{r['task']}:{r['blocks']}" for r in rows] == cases
    assert all(0.0 <= float(r["success_rate"]) <= 1.0 and r["trained"] == "direct-renn-2" for r in rows)
    # how far the run got: one chunk of env steps, no stage passed (blank in the CSV)
    assert all(r["checkpoint_env_steps"] == str(NUM_ENVS * CHUNK_STEPS) and r["last_stage_passed"] == "" for r in rows)
    # towers and pyramids always stack a goal above the table
    assert all(r["success_table_goals"] == "" and r["success_lifted_goals"] == r["success_rate"] for r in rows)
    assert {"device", "date", "versions", "command"} <= set(json.loads((out / "zero_shot.json").read_text()))
    assert (out / "zero_shot.png").stat().st_size > 10_000


def test_zero_shot_heatmap_orders_cases_by_task_then_blocks_whatever_the_invocations_asked():
    rows = [{"task": "pyramid", "blocks": 6}, {"task": "tower", "blocks": 7}, {"task": "multi_tower", "blocks": 4}]
    columns = zero_shot.heatmap_columns(rows, ("tower:9", "pyramid:3", "tower:7"))
    assert columns == ["tower:7", "tower:9", "multi_tower:4", "pyramid:3", "pyramid:6"]


@pytest.mark.parametrize("script", ["failure_modes", "zero_shot"])
def test_experiment_scripts_refuse_a_bad_case_with_one_line(script, checkpoint, tmp_path, capsys):
    module = {"failure_modes": failure_modes, "zero_shot": zero_shot}[script]
    target = ["--checkpoint", str(checkpoint)] if script == "failure_modes" else [str(checkpoint)]
    with pytest.raises(SystemExit) as exit:
        module.main([*target, "--cases", "castle:3", "--out-dir", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2 and err.startswith("error: --cases") and len(err.splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_two_cube_probe_plays_free_hidden_and_placed_starts(checkpoint, tmp_path):
    out = tmp_path / "probes.json"
    two_cube_probe.main([str(checkpoint), "--episodes", "4", "--out", str(out)])
    record = json.loads(out.read_text())
    assert {"device", "date", "versions", "command"} <= set(record)
    (row,) = record["rows"]
    free = row["free"]
    # success needs both cubes placed at the end
    assert free["success_rate"] <= min(free["cube0_placed"], free["cube1_placed"]) <= 1.0
    hidden = row["cube1_hidden"]
    assert 0.0 <= hidden["cube0_placed_rate"] <= 1.0 and "cube0_placed_table_goals" in hidden
    assert row["placed_starts"]["placed_after_first_step"] >= 1.0  # one of the two cubes starts at its goal


def test_hide_block_masks_one_slot_and_keeps_the_rest():
    obs = Observation(robot=jnp.ones((5, 10)), blocks=jnp.ones((5, 3, 15)), goal=jnp.ones((5, 3, 3)),
                      mask=jnp.array([[True, True, False]] * 5))  # fmt: skip
    hidden = two_cube_probe.hide_block(obs, 1)
    np.testing.assert_array_equal(hidden.mask, [[True, False, False]] * 5)
    np.testing.assert_array_equal(hidden.blocks, obs.blocks)  # the policy's ReNN masks by `mask` alone


def fake_run(root, name, mp_rounds, seed, evals):
    """A run dir with config.json and the eval records `evals` [(stage, env_steps, success)]."""
    run = root / name
    run.mkdir(parents=True)
    (run / "config.json").write_text(json.dumps({"seed": seed, "agent": {"mp_rounds": mp_rounds}}))
    records = [{"kind": "eval", "stage_name": s, "env_steps": e, "eval/success_rate": p} for s, e, p in evals]
    (run / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    return run


def test_table1_averages_each_towers_last_evaluation_over_seeds(tmp_path, capsys):
    runs = [
        fake_run(tmp_path, "renn3-seed0", 3, 0, [("tower-3", 10e6, 0.9), ("tower-4", 18e6, 0.5), ("tower-4", 20e6, 0.9),
                                                 ("tower-5", 30e6, 0.6)]),
        fake_run(tmp_path, "renn3-seed1", 3, 1, [("tower-4", 24e6, 0.8)]),
        fake_run(tmp_path, "renn1-seed0", 1, 0, [("tower-4", 40e6, 0.7)]),
    ]  # fmt: skip
    out = tmp_path / "out"
    table1.main([*map(str, runs), "--out-dir", str(out)])
    table = (out / "table1.md").read_text()
    assert capsys.readouterr().out == table
    lines = {line.split(" |")[0].strip("| "): line for line in table.splitlines()}
    assert lines["paper, 3 rounds"].endswith("| 93 % ± 4 (23.0M) | 84 % ± 6 (27.0M) | 75 % ± 4 (30.0M) |")
    # tower 4 over two seeds: the stage's last evaluations 0.9 and 0.8, at 20M and 24M
    assert lines["stackjax, 3 rounds (2 seeds)"].endswith("| 85 % ± 5 (22.0M) | 60 % (30.0M) | not reached |")
    assert lines["stackjax, 1 round (1 seed)"].endswith("| 70 % (40.0M) | not reached | not reached |")
    with (out / "table1.csv").open() as file:
        assert len(list(csv.DictReader(file))) == 4


def test_curricula_figure_averages_seeds_of_each_cell(tmp_path):
    def run(name, curriculum, arch, seed, stacked):
        path = tmp_path / name
        path.mkdir()
        (path / "config.json").write_text(json.dumps({"curriculum": curriculum, "seed": seed, "agent": {"arch": arch}}))
        rows = [
            {"kind": "train", "env_steps": 1000 * (i + 1), "train/mean_blocks_placed": b} for i, b in enumerate(stacked)
        ]
        (path / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
        return str(path)

    runs = [
        run("seq-renn-0", "sequential", "renn", 0, [0, 1, 2]),
        run("seq-renn-1", "sequential", "renn", 1, [0, 1, 4]),
        run("direct-mlp-0", "direct", "mlp", 0, [0, 0, 0]),
    ]
    out = tmp_path / "out"
    curricula.main([*runs, "--out-dir", str(out)])
    cells = json.loads((out / "curricula.json").read_text())["cells"]
    assert cells == {
        "direct / mlp": {"seeds": 1, "final_mean": 0.0},
        "sequential / renn": {"seeds": 2, "final_mean": 3.0},
    }
    with (out / "curricula.csv").open() as file:
        assert len(list(csv.DictReader(file))) == 9
    assert (out / "curricula.png").stat().st_size > 10_000


def test_sweep_runs_settings_side_by_side_and_tabulates_them(tmp_path, monkeypatch):
    # Each run is stackjax.train's command line over PointReach (tiny_config's shapes, so
    # the persistent compile cache is the other PointReach tests'): one chunk each; the seed alone differs.
    monkeypatch.setattr(sweep, "TRAIN_COMMAND", (sys.executable, str(ROOT / "tests" / "helpers" / "reach_cli.py")))
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    common = (
        "--preset smoke --blocks 2 --curriculum direct --num-envs 8 --batch-size 32 --chunk-steps 10 "
        "--eval-every 80 --eval-episodes 4 --mp-rounds 1 --capacity 1600 --advance-threshold 1 "
        "--no-stop-at-threshold --total-steps 80"
    )
    out = tmp_path / "sweep"
    sweep.main([f"--common={common}", "--minutes", "10", "--out-dir", str(out), "--runs", "a: --seed 0", "b: --seed 1"])
    record = json.loads((out / "sweep.json").read_text())
    assert [r["name"] for r in record["runs"]] == ["a", "b"]
    for row in record["runs"]:
        assert row["returncode"] == 0 and row["env_steps"] == 80 and 0.0 <= row["last_success"] <= 1.0
        assert row["median_env_steps_per_s"] > 0
    assert [json.loads((out / n / "config.json").read_text())["seed"] for n in "ab"] == [0, 1]  # each its own flags
    assert "| b | `--seed 1` | 80 |" in (out / "sweep.md").read_text()
    assert (out / "curves.png").is_file() and (out / "curves.csv").is_file()
    # A second sweep continues run a from its 80-step checkpoint.
    more = tmp_path / "more"
    sweep.main([f"--common={common}", "--minutes", "10", "--out-dir", str(more), "--resume-from", str(out / "a"),
                "--runs", "c: --total-steps 160"])  # fmt: skip
    record = json.loads((more / "sweep.json").read_text())
    (row,) = record["runs"]
    assert record["resumed_at_env_steps"] == 80 and row["returncode"] == 0 and row["env_steps"] == 160
    assert row["best_at_env_steps"] in (None, 160)  # run a's evaluations before the resume do not count
    resumed_speeds = [
        r["env_steps_per_s"] for r in read_metrics(more / "c") if r["kind"] == "train" and r["env_steps"] > 80
    ]
    assert row["median_env_steps_per_s"] == round(statistics.median(resumed_speeds))  # nor its speeds
    assert "resumed from step 80" in (more / "c" / "train.log").read_text()
    assert sorted(int(p.name) for p in (out / "a" / "checkpoints").iterdir()) == [80]  # the source is untouched


@pytest.mark.parametrize(
    ("runs", "needle"), [(["nameless"], "NAME: FLAGS"), (["a: --seed 0", "a: --seed 1"], "differ")]
)
def test_sweep_refuses_bad_runs_before_starting_any(runs, needle, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit:
        sweep.main(["--out-dir", str(tmp_path / "sweep"), "--runs", *runs])
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2 and needle in err and len(err.splitlines()) == 1
    assert not (tmp_path / "sweep").exists()


def test_sweep_refuses_to_resume_from_a_dir_without_checkpoints(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit:
        sweep.main(["--out-dir", str(tmp_path / "sweep"), "--resume-from", str(tmp_path), "--runs", "a: --seed 0"])
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2 and "--resume-from" in err and "no checkpoints" in err and len(err.splitlines()) == 1


def test_cube0_summary_splits_placed_and_risen_cubes_by_goal():
    """Three episodes with cube 0's goal 10 cm up: placed there; lifted to 10 cm and
    dropped; never lifted. One more with a table goal, placed."""
    half, up = 0.025, 0.125
    goals = np.array([[[0, 0, up], [0.2, 0, half]]] * 3 + [[[0, 0, half], [0.2, 0, half]]])  # [E=4, K=2, 3]
    start = np.tile(np.array([[0.1, 0, half], [0.2, 0, half]]), (4, 1, 1))  # every cube on the table
    end = start.copy()
    end[0, 0], end[3, 0] = [0, 0, up], [0, 0, half]  # episodes 0 and 3 end with cube 0 at its goal
    middle = end.copy()
    middle[1, 0] = [0.05, 0, up]  # episode 1 lifts cube 0 and then drops it
    result = {
        "block_pos": np.stack([start, middle, end]),  # [T=3, E, K, 3]
        "goals": goals,
        "masks": np.ones((4, 2), bool),
        "success": np.zeros(4, bool),  # replaced by cube 0's placement
        "blocks_placed": np.zeros(4),
        "lifted_goal": np.array([True, True, True, False]),
        "high_goal": np.array([True, True, True, False]),
    }
    summary = two_cube_probe.cube0_placed_summary(result)
    assert summary["cube0_placed_rate"] == pytest.approx(0.5)
    assert summary["cube0_placed_high_goals"] == pytest.approx(1 / 3)
    assert summary["cube0_placed_table_goals"] == pytest.approx(1.0)
    assert summary["cube0_rose_high_goals"] == pytest.approx(2 / 3)
    # last positions' misses: 0 (placed), and 0.1 m in the plane and 0.1 m low twice
    assert summary["cube0_miss_xy_high_goals"] == pytest.approx(0.1)
    assert summary["cube0_miss_z_high_goals"] == pytest.approx(-0.1)


def test_high_goal_order_tells_which_cube_moved_first():
    """Four episodes, each with one goal 10 cm up (cube 0's in two, cube 1's in two):
    table cube placed then air cube lifted (a success); air cube lifted first; table cube
    placed and nothing lifted; nothing done. A fifth, with both goals on the table, is
    left out."""
    half, up = 0.025, 0.125
    goal_pairs = [[[0, 0, up], [0.2, 0, half]], [[0, 0, half], [0.2, 0, up]]]
    goals = np.array([goal_pairs[0], goal_pairs[1], goal_pairs[0], goal_pairs[1], [[0, 0, half], [0.2, 0, half]]])
    start = np.tile(np.array([[0.1, 0.1, half], [0.3, 0.1, half]]), (5, 1, 1))  # [E=5, K=2, 3]
    cubes = np.stack([start] * 3)  # [T=3, E, K, 3]
    cubes[1:, 0, 1] = [0.2, 0, half]  # episode 0: cube 1 placed at step 1, cube 0 up at step 2
    cubes[2, 0, 0] = [0, 0, up]
    cubes[1:, 1, 1] = [0.3, 0.1, up]  # episode 1: cube 1 (the air goal) up first
    cubes[2, 1, 0] = [0, 0, half]
    cubes[2, 2, 1] = [0.2, 0, half]  # episode 2: cube 1 placed, cube 0 never up
    result = {
        "block_pos": cubes,
        "goals": goals,
        "masks": np.ones((5, 2), bool),
        "success": np.array([True, False, False, False, True]),
        "high_goal": np.array([True, True, True, True, False]),
    }
    order = two_cube_probe.high_goal_order(result)
    assert order["table_placed_first_share"] == pytest.approx(0.5)
    assert order["table_placed_first_success"] == pytest.approx(0.5)
    assert order["air_rose_first_share"] == pytest.approx(0.25)
    assert order["air_rose_first_success"] == pytest.approx(0.0)
    assert order["neither_share"] == pytest.approx(0.25)
    assert two_cube_probe.high_goal_order({**result, "high_goal": np.zeros(5, bool)}) == {}


def test_table_goal_failures_tell_which_cube_was_left_and_what_became_of_it():
    """Five episodes with both goals on the table: a success (left out); cube 0 placed
    at step 1, cube 1 never touched; cube 1 placed at step 1, then carried off into the
    air; nothing moved. A sixth, with a lifted goal, failed and is left out. The gripper
    starts at the origin, nearer cube 0; cube 1 starts the nearer its goal."""
    half, up = 0.025, 0.125
    goals = np.tile(np.array([[0, -0.2, half], [0.3, 0.28, half]]), (5, 1, 1))  # [E=5, K=2, 3]
    start = np.tile(np.array([[0.1, 0.1, half], [0.3, 0.2, half]]), (5, 1, 1))
    cubes = np.stack([start] * 3)  # [T=3, E, K, 3]
    cubes[1:, 0] = goals[0]  # episode 0: both placed
    cubes[1:, 1, 0] = goals[1, 0]  # episode 1: cube 0 placed, cube 1 left
    cubes[1, 2, 1] = goals[2, 1]  # episode 2: cube 1 placed, then carried off
    cubes[2, 2, 1] = [0.5, 0.2, up]
    blocks = np.concatenate([np.stack([start] * 3), np.zeros((3, 5, 2, 12))], -1)  # [T, E, K, 15], positions first
    obs = Observation(
        robot=np.zeros((3, 5, 10)), blocks=blocks, goal=np.stack([goals] * 3), mask=np.ones((3, 5, 2), bool)
    )
    result = {
        "block_pos": cubes,
        "goals": goals,
        "obs": obs,
        "masks": np.ones((5, 2), bool),
        "success": np.array([True, False, False, False, False]),
        "lifted_goal": np.array([False, False, False, False, True]),
    }
    failures = two_cube_probe.table_goal_failures(result)
    assert failures["failures"] == 3
    assert failures["one_placed_share"] == pytest.approx(1 / 3)
    assert failures["knocked_off_share"] == pytest.approx(1 / 3)
    # five cubes left: one per failure of episode 1, two each of episodes 2 and 3; the carried one moved
    assert failures["left_never_moved_share"] == pytest.approx(4 / 5)
    assert failures["left_high_share"] == pytest.approx(1 / 5)
    assert failures["left_miss_xy"] == pytest.approx(
        np.hypot(0.2, 0.08)
    )  # the median of 0.08, 0.08, 0.215, 0.316, 0.316
    assert failures["first_placed_step"] == pytest.approx(1.0)
    assert failures["left_farther_from_gripper_share"] == pytest.approx(1.0)
    assert failures["left_farther_from_goal_share"] == pytest.approx(0.0)
    assert two_cube_probe.table_goal_failures({**result, "success": np.ones(5, bool)}) == {}


def test_failure_modes_by_goal_split_table_and_lifted_goals():
    """Two episodes with table goals: a success, and one whose cube 1 is pushed past
    the table's edge (x > 0.25 m). A third, with a lifted goal, where nothing moves."""
    half = 0.025
    start = np.tile(np.array([[0.0, 0.0, half], [0.1, 0.0, half]]), (3, 1, 1))  # [E=3, K=2, 3]
    cubes = np.stack([start] * 4)  # [T=4, E, K, 3]
    cubes[2:, 1, 1] = [0.3, 0.0, half]  # episode 1: cube 1 off the table from step 2
    result = {
        "block_pos": cubes,
        "placed": np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0], [2, 1, 0]]),  # [T, E]
        "masks": np.ones((3, 2), bool),
        "success": np.array([True, False, False]),
        "lifted_goal": np.array([False, False, True]),
    }
    split = two_cube_probe.failure_modes_by_goal(result)
    assert split["table_goals"]["success"] == 1 and split["table_goals"]["off_table_during_stacking"] == 1
    assert sum(split["table_goals"].values()) == 2
    assert split["lifted_goals"]["stalled"] == 1 and sum(split["lifted_goals"].values()) == 1
    assert set(two_cube_probe.failure_modes_by_goal({**result, "lifted_goal": np.zeros(3, bool)})) == {"table_goals"}


def test_off_table_crossings_tell_a_batted_cube_from_a_carried_one():
    """Four episodes: cube 1 batted off (from 20 cm in front of the gripper, 0.1 m, to
    0.15 m and 0.3 m in two 0.04 s steps, on the table, towards its goal); cube 0 carried off in the gripper,
    3 cm up (0.2 m to 0.26 m, away from its goal, after a fast step and a still one);
    nothing leaves the table, twice (one of them a success)."""
    half = 0.025
    start = np.tile(np.array([[0.0, 0.0, half], [0.1, 0.0, half]]), (4, 1, 1))  # [E=4, K=2, 3]
    before = np.stack([start] * 3)  # [T=3, E, K, 3]
    before[1:, 1, 0] = [0.2, 0.0, half + 0.03]  # episode 1: cube 0 up in the gripper by step 1
    after = before.copy()
    after[0, 1, 0] = [0.2, 0.0, half + 0.03]
    after[0, 0, 1] = before[1, 0, 1] = [0.15, 0.0, half]  # episode 0: launched in step 0 ...
    after[1, 0, 1] = [0.3, 0.0, half]  # ... and past the 0.25 m edge after step 1
    after[2, 1, 0] = [0.26, 0.0, half + 0.03]  # episode 1: carried past it in step 2
    gripper = np.zeros((3, 4, 3))
    gripper[:, 0] = [-0.1, 0.0, half]  # 20 cm from cube 1
    gripper[2, 1] = before[2, 1, 0]
    blocks = np.concatenate([before, np.zeros((3, 4, 2, 12))], -1)
    robot = np.concatenate([gripper, np.zeros((3, 4, 7))], -1)
    robot[0, 0, 5:8] = [0.02, 0.0, 0.0]  # grip velocity x dt: 0.5 m/s at episode 0's launch
    robot[2, 1, 5:8] = [0.03, 0.04, 0.0]  # 1.25 m/s at episode 1's
    goals = np.zeros((4, 2, 3))
    goals[0, 1] = [0.4, 0.0, half]  # ahead of the batted cube; the carried one's is behind it
    result = {
        "obs": Observation(robot=robot, blocks=blocks, goal=np.zeros((3, 4, 2, 3)), mask=np.ones((3, 4, 2), bool)),
        "block_pos": after,
        "goals": goals,
        "masks": np.ones((4, 2), bool),
        "success": np.array([False, False, False, True]),
    }
    crossings = two_cube_probe.off_table_crossings(result, dt=0.04)
    assert crossings["off_table_share"] == pytest.approx(0.5) and crossings["off_table_success"] == 0.0
    assert crossings["crossing_speed"] == pytest.approx((0.15 / 0.04 + 0.06 / 0.04) / 2)  # 3.75 and 1.5 m/s
    assert crossings["crossing_gripper_distance"] == pytest.approx(0.125)  # 0.25 and 0
    assert crossings["crossing_in_air_share"] == pytest.approx(0.5)
    assert crossings["launch_steps"] == 1.5  # 2 and 1: episode 1's fast step 0 is not in its launch
    assert crossings["launch_gripper_height"] == pytest.approx((half + half + 0.03) / 2)
    assert crossings["launch_gripper_speed"] == pytest.approx((0.5 + 1.25) / 2)
    assert crossings["launch_peak_speed"] == pytest.approx((3.75 + 1.5) / 2)
    assert crossings["launch_toward_goal_share"] == pytest.approx(0.5)
    masks_nothing_off = {**result, "block_pos": before}
    assert two_cube_probe.off_table_crossings(masks_nothing_off, dt=0.04) == {}


def test_frozen_failures_tell_a_gripper_resting_on_a_cube_from_one_holding_it():
    """Five episodes, each with one cube and the gripper still over the last steps but in
    episode 2: resting with open fingers 4 cm above a cube it is 3 cm beside, pushing
    down; holding a cube at 20 cm; moving 1 cm a step; at 60 cm (the ceiling) with closed
    fingers; and still in a success, which does not count."""
    steps, half = two_cube_probe.FROZEN_STEPS + 2, 0.025
    grip = np.array([[0.0, 0.0, 0.066], [0.1, 0.0, 0.2], [0.0, 0.0, 0.1], [0.0, 0.0, 0.6], [0.0, 0.0, 0.1]])
    gripper = np.tile(grip, (steps, 1, 1))  # [T, E=5, 3]
    gripper[:, 2, 0] = 0.01 * np.arange(steps)
    robot = np.concatenate([gripper, np.zeros((steps, 5, 7))], -1)
    robot[..., 3:5] = np.array([0.035, 0.025, 0.035, 0.01, 0.035])[:, None]  # finger openings
    cubes = np.array([[0.0, 0.03, half], [0.1, 0.0, 0.2], [0.3, 0.0, half], [0.2, 0.2, half], [0.0, 0.0, half]])
    block_pos = np.tile(cubes[:, None], (steps, 1, 1, 1))  # [T, E, K=1, 3]
    actions = np.zeros((steps, 5, 4))
    actions[..., 2] = -0.9
    result = {
        "obs": Observation(robot=robot, blocks=None, goal=None, mask=None),
        "block_pos": block_pos,
        "masks": np.ones((5, 1), bool),
        "success": np.array([False, False, False, False, True]),
    }
    ctrl_range = np.array([[-0.25, 0.25], [-0.35, 0.35], [0.02, 0.6], [0.0, 0.035], [0.0, 0.035]])
    frozen = two_cube_probe.frozen_failures(result, actions, ctrl_range)
    assert frozen["failures"] == 4 and frozen["frozen_share"] == pytest.approx(0.75)
    assert frozen["frozen_on_cube_share"] == pytest.approx(1 / 3)
    assert frozen["frozen_holding_share"] == pytest.approx(1 / 3)
    assert frozen["frozen_at_bound_share"] == pytest.approx(1 / 3)  # the one at 60 cm, the ceiling
    assert frozen["frozen_gripper_height"] == pytest.approx(0.2)
    assert frozen["frozen_on_cube_action_z"] == pytest.approx(-0.9)
    assert two_cube_probe.frozen_failures({**result, "success": np.ones(5, bool)}, actions, ctrl_range) == {}


def test_gpu_trim_takes_checkpoints_and_results_out_of_the_index_and_puts_them_back(tmp_path):
    import shutil
    import subprocess

    def git(*args):
        command = ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args]
        return subprocess.run(command, cwd=tmp_path, check=True, capture_output=True, text=True).stdout

    for path in ("checkpoints/tower6/meta.json", "experiments/results/LOG.md", "stackjax/env.py"):
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / path).write_text(path)
    shutil.copy(ROOT / "experiments" / "gpu_trim.sh", tmp_path / "experiments")
    git("init", "-q")
    git("add", ".")
    git("commit", "-qm", "all")
    everything = git("ls-files").split()

    def trim(mode):
        return subprocess.run(["bash", "experiments/gpu_trim.sh", mode], cwd=tmp_path, capture_output=True, text=True)

    assert trim("on").returncode == 0
    assert git("ls-files").split() == ["experiments/gpu_trim.sh", "stackjax/env.py"]  # what travels
    assert "??" not in git("status", "--porcelain", "--untracked-files=all")  # ignored, not untracked
    assert (tmp_path / "checkpoints/tower6/meta.json").read_text() == "checkpoints/tower6/meta.json"  # files stay
    assert trim("off").returncode == 0
    assert git("ls-files").split() == everything
    assert git("status", "--porcelain") == ""
    assert "/checkpoints/" not in (tmp_path / ".git/info/exclude").read_text()
    bad = trim("sideways")
    assert bad.returncode == 2 and "usage" in bad.stderr
