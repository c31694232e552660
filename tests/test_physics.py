"""Physics fidelity of the scene under both MJX implementations, jax and warp (SPEC
section 8, the foundation and environment-speed issues). Warp runs on the CPU too."""

import dataclasses

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from conftest import make_rollout

from stackjax.config import IMPLS, EnvConfig
from stackjax.env import scene
from stackjax.env.fidelity import DRIFT_LIMIT_MM, SINK_LIMIT_MM, resting_tower
from stackjax.env.reward import DELTA
from stackjax.env.stack import ACTION_SIZE, StackEnv
from stackjax.scripted import DONE, expert_step, init_expert

BATCH = 8  # the most envs any test here steps at once


@pytest.fixture(scope="module", params=IMPLS)
def impl(request):
    return request.param


@pytest.fixture(scope="module")
def env2(impl):
    return StackEnv(EnvConfig(task="tower", num_blocks=2, max_blocks=4, impl=impl), num_worlds=BATCH)


@pytest.fixture(scope="module")
def env2_steps(env2):
    return jax.jit(jax.vmap(env2.reset)), jax.jit(jax.vmap(env2.step))


@pytest.fixture(scope="module")
def env6(impl):
    return StackEnv(EnvConfig(task="tower", num_blocks=6, impl=impl), num_worlds=BATCH)


@pytest.fixture(scope="module")
def env6_rollout(env6):
    return make_rollout(env6)


def test_resting_six_tower_drifts_under_5mm_and_sinks_under_2mm_in_10s(env6):
    figures = resting_tower(env6, steps=int(round(10.0 / env6.dt)), worlds=2)  # 250 control steps
    assert figures["stable"], figures
    assert figures["drift_mm"] < DRIFT_LIMIT_MM, f"tower drifted {figures['drift_mm']} mm"
    # No cube sinks into the table, nor into the cube below it, by 2 mm at any time.
    assert figures["worst_sink_mm"] < SINK_LIMIT_MM, figures
    assert figures["passes"]


# Six-cube episodes are 300 steps, so 400 cross an auto-reset. Warp's kernels run on a
# CPU several times slower than the jax implementation: 1000 steps took 245 s of the
# 2-core suite (jax: 33 s, and about 50 s in 2026-12-25's suite).
RANDOM_ACTION_STEPS = {"jax": 400, "warp": 200}


def test_random_actions_at_six_blocks_stay_finite(impl, env6, env6_rollout):
    batch, steps = 2, RANDOM_ACTION_STEPS[impl]
    # jitted: unjitted, the reset's ~170 ops compile one by one
    state = jax.jit(jax.vmap(env6.reset))(jax.random.split(jax.random.key(1), batch))
    actions = jax.random.uniform(jax.random.key(2), (steps, batch, ACTION_SIZE), minval=-1, maxval=1)
    _, (block_pos, gripper_pos, finite) = env6_rollout(state, actions)
    assert bool(finite.all())
    assert np.isfinite(np.asarray(block_pos)).all()
    # Cubes never sink through the table (the gripper can push them, not bury them).
    assert float(block_pos[..., 2].min()) > scene.BLOCK_HALF - 0.003
    assert float(gripper_pos[..., 2].min()) > 0.0


def test_grasped_cube_is_lifted_and_held_for_2s(env2, env2_steps):
    """The expert grasps and lifts; then the hand holds still, closed, for 2 s."""
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(3), BATCH))
    expert = jax.vmap(lambda _: init_expert())(jnp.arange(BATCH))
    expert_fn = jax.jit(jax.vmap(expert_step))
    for _ in range(60):  # up to LIFT's end: phase CARRY (5) or later
        expert, action = expert_fn(expert, state.obs)
        state = step(state, action)
        if bool((expert.phase >= 5).all()):
            break
    assert bool((expert.phase >= 5).all())
    rows, held = np.arange(BATCH), np.asarray(expert.block)
    offset_before = np.asarray(state.obs.block_pos)[rows, held] - np.asarray(state.obs.gripper_pos)
    hold = jnp.tile(jnp.array([0.0, 0.0, 0.0, -1.0]), (BATCH, 1))  # stay, fingers closed
    for _ in range(int(round(2.0 / env2.dt))):
        state = step(state, hold)
    block_z = np.asarray(state.obs.block_pos)[rows, held, 2]
    offset_after = np.asarray(state.obs.block_pos)[rows, held] - np.asarray(state.obs.gripper_pos)
    assert (block_z > 0.07).all(), "the cube is still up, 4.5 cm or more clear of the table"
    # The cube has not slipped out: it is still between the pads (held within 1.5 cm of
    # the grip site). Soft contacts let it creep down about 5 mm/s, as in C MuJoCo.
    creep = offset_after - offset_before
    assert (np.abs(creep[:, :2]) < 0.005).all()
    assert (creep[:, 2] > -0.015).all() and (creep[:, 2] < 0.002).all()
    assert (np.linalg.norm(offset_after, axis=-1) < 0.015).all()


def test_mjx_agrees_with_c_mujoco_on_the_same_actions(env2, env2_steps):
    """Replay an expert pick-and-place in C MuJoCo (mj_step) and compare trajectories."""
    # BATCH envs, as in the test above, so both share one compiled step; env 0 is compared.
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(4), BATCH))
    expert = jax.vmap(lambda _: init_expert())(jnp.arange(BATCH))
    expert_fn = jax.jit(jax.vmap(expert_step))
    model = env2.mj_model
    data = mujoco.MjData(model)
    data.qpos[:] = np.asarray(state.data.qpos[0])
    data.ctrl[:] = np.asarray(state.data.ctrl[0])
    mujoco.mj_forward(model, data)
    steps = env2.config.max_episode_steps - 1  # the whole episode, short of the auto-reset
    gripper_err, block_err = [], []
    for _ in range(steps):
        expert, action = expert_fn(expert, state.obs)
        state = step(state, action)
        data.ctrl[:] = np.asarray(state.data.ctrl[0])
        mujoco.mj_step(model, data, nstep=env2.config.physics.substeps)
        qpos = np.asarray(state.data.qpos[0])
        gripper_err.append(np.abs(data.qpos[:3] - qpos[:3]).max())
        blocks = slice(scene.ROBOT_QPOS, None)
        block_err.append(np.abs((data.qpos[blocks] - qpos[blocks]).reshape(2, 7)[:, :3]).max())
    assert int(expert.phase[0]) == DONE, "the expert built the 2-tower in MJX"
    # Both simulators built it: every cube within DELTA of its goal in C MuJoCo too.
    c_blocks = data.qpos[scene.ROBOT_QPOS :].reshape(2, 7)[:, :3]
    assert np.all(np.linalg.norm(c_blocks - np.asarray(state.obs.goal[0, :2]), axis=-1) < DELTA)
    # Over the whole 4 s episode of grasps and placements: 1 mm for the gripper, 2 mm
    # for the cubes (seen: 0.3 mm).
    assert max(gripper_err) < 0.001, max(gripper_err)
    assert max(block_err) < 0.002, max(block_err)


def test_a_cube_sent_sliding_stops_near_its_friction_distance():
    """C MuJoCo, the env's model: a cube on the table given 1.3 m/s in the plane (the
    median fastest step of a cube pushed off the table, experiments/results/LOG.md,
    sixteenth session) slides about v^2 / 2 mu g = 8.6 cm (mu = 1) and is still within
    0.4 s: a cube that runs farther is being pushed."""
    model = scene.build_mj_model(1, EnvConfig().physics)
    data = mujoco.MjData(model)
    cube = slice(scene.ROBOT_QPOS, scene.ROBOT_QPOS + 3)
    data.qpos[:3] = data.ctrl[:3] = [-0.2, -0.2, 0.15]  # the gripper far away
    data.qpos[cube] = [0.0, 0.0, scene.BLOCK_HALF]
    data.qvel[scene.ROBOT_QPOS] = 1.3
    mujoco.mj_forward(model, data)
    mujoco.mj_step(model, data, nstep=round(0.4 / model.opt.timestep))
    slid = np.linalg.norm(data.qpos[cube][:2])
    assert 0.05 < slid < 0.15, slid
    assert np.linalg.norm(data.qvel[scene.ROBOT_QPOS : scene.ROBOT_QPOS + 3]) < 0.05


def test_native_ccd_off_leaves_c_mujoco_unchanged():
    """C MuJoCo, a 3-tower of twisted, offset cubes with one finger pad pushed down
    onto its top: turning native convex collision off (the default, for warp's box-box
    collider) sets the model's flag and changes no step of C MuJoCo, whose box-box pairs
    never use it."""
    qpos = []
    for native_ccd in (True, False):
        model = scene.build_mj_model(3, dataclasses.replace(EnvConfig().physics, native_ccd=native_ccd))
        assert bool(model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_NATIVECCD) is not native_ccd
        data = mujoco.MjData(model)
        for i, centre in enumerate(scene.tower_positions(3, (0.0, 0.0))):
            block = scene.ROBOT_QPOS + scene.BLOCK_QPOS * i
            data.qpos[block : block + 3] = centre + [0.003 * i, 0.0, 0.001]
            data.qpos[block + 3 : block + 7] = [np.cos(0.1 * i), 0.0, 0.0, np.sin(0.1 * i)]
        data.qpos[:5] = [0.0, 0.03, 0.2, 0.035, 0.035]  # open, 3 cm off the tower along the fingers
        data.ctrl[:] = [0.0, 0.03, 0.14, 0.035, 0.035]  # down to 1 cm under the tower's top
        mujoco.mj_step(model, data, nstep=500)
        pairs = {tuple(model.geom(g).name for g in data.contact.geom[j]) for j in range(data.ncon)}
        assert {("block0", "block1"), ("block1", "block2"), ("pad_right", "block2")} <= pairs
        qpos.append(data.qpos.copy())
    np.testing.assert_array_equal(qpos[0], qpos[1])


@pytest.mark.parametrize("impl, mode", [("jax", "warp"), ("warp", "fast")])
def test_a_warp_graph_mode_is_refused_outside_warp_or_unknown(impl, mode):
    with pytest.raises(ValueError, match="warp_graph_mode must be None or, under impl warp, one of"):
        StackEnv(EnvConfig(task="tower", num_blocks=1, impl=impl), warp_graph_mode=mode)


def test_warp_keeps_its_pool_overflow_warnings_but_not_the_iteration_limits():
    """PhysicsConfig caps the solver's iterations on purpose; warp would print a warning
    at every step they run out (on a GPU, 211 MB of training log in 8 minutes)."""
    from mujoco.mjx.third_party.mujoco_warp import OverflowType

    warn = OverflowType(
        StackEnv(EnvConfig(task="pick_and_place", num_blocks=1, impl="warp")).mjx_model.opt._impl.warn_overflow
    )
    assert warn == OverflowType.ALL & ~(OverflowType.ITERATIONS | OverflowType.LS_ITERATIONS)


@pytest.mark.parametrize(("finger_open", "straddles"), [(0.035, False), (0.05, True)])
def test_an_open_gripper_3cm_off_a_cube_along_the_finger_axis_stops_on_it_unless_wide_open(finger_open, straddles):
    """C MuJoCo, the env's model: the open gripper, 3 cm off a cube's centre along the
    finger axis (y), is sent down to the cube's centre for 1 s. At a 3.5 cm opening one
    pad lies wholly over the cube's top face and stops on it, as in the frozen failures
    of experiments/results/LOG.md (seventeenth session; up to 2.5 cm off, a pad only
    catches the cube's edge and shoves it aside); at 5 cm, about the original's opening,
    the pads pass either side, and closing then lifts the cube."""
    physics = dataclasses.replace(EnvConfig().physics, finger_open=finger_open)
    model = scene.build_mj_model(1, physics)
    data = mujoco.MjData(model)
    cube = slice(scene.ROBOT_QPOS, scene.ROBOT_QPOS + 3)
    data.qpos[cube] = [0.0, 0.0, scene.BLOCK_HALF]
    data.qpos[:3] = data.ctrl[:3] = [0.0, 0.03, 0.15]
    data.qpos[3:5] = data.ctrl[3:5] = finger_open
    data.ctrl[2] = scene.BLOCK_HALF
    mujoco.mj_forward(model, data)
    mujoco.mj_step(model, data, nstep=round(1.0 / model.opt.timestep))
    if not straddles:  # the pads reach 2 cm below the grip site: it stays that far over the top
        assert data.qpos[2] > 2 * scene.BLOCK_HALF + 0.015, data.qpos[2]
        return
    assert data.qpos[2] < scene.BLOCK_HALF + 0.005, data.qpos[2]  # down at the cube's centre
    data.ctrl[3:5] = 0.0  # close
    mujoco.mj_step(model, data, nstep=round(0.5 / model.opt.timestep))
    data.ctrl[2] = 0.15  # lift
    mujoco.mj_step(model, data, nstep=round(1.0 / model.opt.timestep))
    assert data.qpos[cube][2] > 0.1, data.qpos[cube]
