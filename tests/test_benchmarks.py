import dataclasses
import importlib.util
import json
import pathlib
import subprocess
import sys

import pytest

from stackjax.config import TrainConfig
from stackjax.train import describe

ROOT = pathlib.Path(__file__).resolve().parents[1]

KEYS = {"backend", "device", "threads", "blocks", "num_envs", "env_steps_per_s", "compile_s", "date", "versions"}


def run_benchmark(*args):
    script = ROOT / "benchmarks" / "env_throughput.py"
    return subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True, cwd=ROOT)


def test_env_throughput_writes_mjx_and_c_mujoco_rows(tmp_path):
    out = tmp_path / "rows.json"
    done = run_benchmark(
        "--blocks",
        "1",
        "--num-envs",
        "4",
        "--steps",
        "3",
        "--cpu-envs",
        "4",
        "--cpu-steps",
        "3",
        "--contact-timeconst",
        "0.01",
        "--out",
        str(out),
    )
    assert done.returncode == 0, done.stderr
    rows = json.loads(out.read_text())
    assert [r["backend"] for r in rows] == ["mujoco-cpu", "mjx-jax"]  # C MuJoCo first
    for row in rows:
        assert KEYS <= set(row)
        assert row["blocks"] == 1 and row["num_envs"] == 4 and row["env_steps_per_s"] > 0
        assert row["physics"]["contact_timeconst"] == 0.01  # recorded ...
        assert row["compiled_physics"]["block_contact_timeconst"] == pytest.approx(0.01)  # ... and applied
    assert rows[0]["threads"] >= 1 and rows[1]["threads"] is None
    assert "| mjx-jax |" in done.stdout  # the table


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci in (ROOT / "README.md").read_text()


def test_update_throughput_writes_update_and_buffer_rows(tmp_path):
    out = tmp_path / "rows.json"
    script = ROOT / "benchmarks" / "update_throughput.py"
    args = ["--blocks", "2", "--batch-sizes", "8", "--updates", "2", "--num-envs", "4", "--capacity", "2000"]
    profile = tmp_path / "profile"
    done = subprocess.run(
        [sys.executable, str(script), *args, "--out", str(out), "--profile", str(profile)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    rows = json.loads(out.read_text())
    kinds = [(r["kind"], r["arch"]) for r in rows]
    assert kinds == [("buffer_add", None), ("buffer_sample", None), ("sac_update", "renn"), ("sac_update", "mlp")]
    for row in rows:
        assert row["ms_per_call"] > 0 and row["transitions_per_s"] > 0 and row["blocks"] == 2
        assert {"device", "date", "versions", "command", "compile_s"} <= set(row)
    assert rows[0]["bytes_per_transition"] > 0
    assert "| sac_update | renn |" in done.stdout
    for arch in ("renn", "mlp"):  # one profiler trace per update measurement
        assert list((profile / f"{arch}-8").rglob("*.xplane.pb")), arch


def load_script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_train_throughput_measures_the_training_defaults_at_each_size(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))  # it imports env_throughput beside it
    bench = load_script("train_throughput")
    defaults = TrainConfig()
    config = bench.training_config(3, 64, 512, 8, 100_000, seed=2)
    sizes = (config.blocks, config.num_envs, config.batch_size, config.updates_per_step, config.seed)
    assert sizes == (3, 64, 512, 8, 2) and config.curriculum == "direct"
    # the recipe's relabelling and distractors stay; only the capacity changes
    assert config.buffer == dataclasses.replace(defaults.buffer, capacity=100_000)
    assert config.starts == defaults.starts and config.physics == defaults.physics
    args = bench.Args()
    grid = (args.num_envs, args.batch_sizes, args.updates_per_step, args.capacity)
    assert grid == (
        (defaults.num_envs,),
        (defaults.batch_size,),
        (defaults.updates_per_step,),
        defaults.buffer.capacity,
    )


@pytest.mark.parametrize(
    ("stdout", "expected"),
    [
        ('Module kernel_1 load on device took 1.0 ms\n{"success_rate": 0.5}\n', {"success_rate": 0.5}),
        ("", None),
        ("Traceback: boom\n", None),
        ("done\n42\n", None),
    ],
)
def test_scripted_success_reads_the_last_stdout_line(monkeypatch, stdout, expected):
    """Warp prints its kernel log to stdout before the case's JSON line."""
    scripted_success = load_script("scripted_success")
    done = subprocess.CompletedProcess([], 0 if expected else 1, stdout=stdout, stderr="")
    monkeypatch.setattr(scripted_success.subprocess, "run", lambda *a, **k: done)
    args = scripted_success.Args(episodes=4, impl="warp", physics=scripted_success.PhysicsConfig(finger_kp=500.0))
    row = scripted_success.run_case("tower:2", args)
    if expected is None:
        assert row["case"] == "tower:2" and "error" in row and "success_rate" not in row
    else:
        assert row["success_rate"] == expected["success_rate"] and "--impl warp" in row["command"]
        assert "--finger-kp 500.0" in row["command"]  # the scene travels as flags


def test_resting_tower_reports_drift_and_sink_per_setting(tmp_path):
    resting_tower = load_script("resting_tower")
    out = tmp_path / "rows.json"
    resting_tower.main(["--blocks", "2", "--seconds", "0.4", "--contact-timeconsts", "0.02", "0.01", "--out", str(out)])
    rows = json.loads(out.read_text())
    assert [(r["impl"], r["contact_timeconst"]) for r in rows] == [("jax", 0.02), ("jax", 0.01)]
    assert rows[1]["worst_sink_mm"] < 0.6 * rows[0]["worst_sink_mm"]  # stiffer contacts sink less
    for row in rows:
        assert row["stable"] and row["passes"] and row["blocks"] == 2 and row["native_ccd"] is False
        assert 0 <= row["drift_mm"] < 5 and 0 < row["final_sink_mm"] <= row["worst_sink_mm"] < 2
        assert 0 < row["worst_sink_at_s"] <= 0.4 and row["worlds_differ_mm"] == 0.0  # the CPU is deterministic
        assert {"date", "versions", "command", "device"} <= set(row)


@pytest.mark.parametrize(
    ("script", "args", "needle"),
    [
        ("env_throughput", ["--blocks", "0"], "--blocks"),
        ("env_throughput", ["--num-envs", "0"], "--num-envs"),
        ("env_throughput", ["--impls", "cuda"], "--impls"),
        ("env_throughput", ["--warp-graph-modes", "fast"], "--warp-graph-modes"),
        ("update_throughput", ["--blocks", "10"], "--blocks"),
        ("update_throughput", ["--batch-sizes", "0"], "--batch-sizes"),
        ("update_throughput", ["--archs", "cnn"], "--archs"),
        ("scaling", ["--devices", "0"], "--devices"),
        ("scaling", ["--envs-per-device", "0"], "--envs-per-device"),
        ("scaling", ["--arch", "cnn"], "--arch"),
        ("train_throughput", ["--batch-sizes", "0"], "--batch-sizes must be positive"),
        ("resting_tower", ["--substeps", "0"], "--substeps"),
        ("resting_tower", ["--blocks", "2", "--seconds", "10"], "--seconds"),
        (
            "resting_tower",
            ["--contact-timeconsts", "0.005"],
            "--contact-timeconsts: 0.005 s is under 2 timesteps (0.01 s) at --substeps 8",
        ),
    ],
)
def test_benchmarks_refuse_bad_input_with_one_line_and_exit_2(script, args, needle, monkeypatch, capsys):
    """Each script's `main` as its command line calls it, in this process: a process per
    case spent about 8 s importing JAX and MuJoCo (the compile-cache script's case below
    runs as a process, through `__main__`)."""
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))  # scaling and train_throughput import their neighbours
    with pytest.raises(SystemExit) as exit:
        load_script(script).main(args)
    err = capsys.readouterr().err.strip()
    assert exit.value.code == 2
    assert err.startswith("error:") and needle in err and len(err.splitlines()) == 1, err


def test_compile_cache_sets_cold_beside_warm(monkeypatch, tmp_path):
    """Two fake training processes, each writing its run's stage records and the head of
    its log as the trainer does; the second compiles in a quarter of the time."""
    bench = load_script("compile_cache")
    commands = []

    def run(command, **kw):
        commands.append((command, kw["env"]))
        run_dir = pathlib.Path(command[command.index("--run-dir") + 1])
        run_dir.mkdir()
        cold = 40.0 if len(commands) == 1 else 10.0
        stages = [("pick_and_place-1", cold), ("tower-2", cold / 2)]
        records = [{"kind": "stage", "stage_name": name, "compile_s": s} for name, s in stages]
        records.insert(1, {"kind": "train", "stage_name": "pick_and_place-1"})
        (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
        head = f"stackjax: {describe(TrainConfig())}; versions {{}}; compile cache off\n"
        return subprocess.CompletedProcess(command, 0, stdout="", stderr=head)

    monkeypatch.setattr(bench.subprocess, "run", run)
    out = tmp_path / "row.json"
    bench.main(["--train-args=--preset smoke --blocks 2", "--out", str(out)])
    (row,) = json.loads(out.read_text())
    assert row["device"] == describe(TrainConfig()).rsplit(" on ", 1)[1]  # e.g. 1 x cpu (cpu)
    assert [(s["stage"], s["cold_compile_s"], s["warm_compile_s"], s["warm_over_cold"]) for s in row["stages"]] == [
        ("pick_and_place-1", 40.0, 10.0, 0.25),
        ("tower-2", 20.0, 5.0, 0.25),
    ]
    (cold, cold_env), (warm, warm_env) = commands
    assert cold[3:7] == ["--preset", "smoke", "--blocks", "2"] and cold[-2] != warm[-2]  # fresh run dirs
    assert cold_env["XDG_CACHE_HOME"] == warm_env["XDG_CACHE_HOME"] and "JAX_COMPILATION_CACHE_DIR" not in cold_env


def test_compile_cache_refuses_a_run_dir_of_its_own():
    script = ROOT / "benchmarks" / "compile_cache.py"
    done = subprocess.run(
        [sys.executable, str(script), "--train-args=--run-dir x"], capture_output=True, text=True, cwd=ROOT
    )
    assert done.returncode == 2
    assert "--train-args must not set --run-dir" in done.stderr and "Traceback" not in done.stderr
