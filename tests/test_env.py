import dataclasses

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from stackjax.config import EnvConfig, PhysicsConfig, StartConfig
from stackjax.env import scene
from stackjax.env.reward import compute_reward
from stackjax.env.stack import (
    ACTION_SIZE,
    BLOCK_FEATURES,
    ROBOT_FEATURES,
    StackEnv,
    quat_to_euler,
    resting_block_features,
    to_gymnasium_dict,
)

B = 4
STEPPED = 16  # envs of the start tests that step


def reset_all(config: EnvConfig, keys: jax.Array):
    """Jitted vmapped resets of `config`'s env: one compile, several times faster on the
    CPU than running the reset's ops one by one for each new batch size."""
    return jax.jit(jax.vmap(StackEnv(config).reset))(keys)


@pytest.fixture(scope="module")
def step_for():
    """config -> jitted vmapped step of its scene, compiled once per scene. Starts change
    only `reset`, which `step` runs at an auto-reset (after 50 steps per cube, past the
    steps these tests take), so configs that differ only in their starts share one."""
    steps = {}

    def step_for(config: EnvConfig):
        scene_config = dataclasses.replace(config, starts=StartConfig())
        if scene_config not in steps:
            steps[scene_config] = jax.jit(jax.vmap(StackEnv(scene_config).step))
        return steps[scene_config]

    return step_for


def test_reset_shapes_padding_and_mask(env2_steps):
    reset, _ = env2_steps
    state = reset(jax.random.split(jax.random.key(0), B))
    obs = state.obs
    assert obs.robot.shape == (B, ROBOT_FEATURES)
    assert obs.blocks.shape == (B, 4, BLOCK_FEATURES)
    assert obs.goal.shape == (B, 4, 3)
    np.testing.assert_array_equal(obs.mask, np.array([[True, True, False, False]] * B))
    np.testing.assert_array_equal(obs.blocks[:, 2:], 0.0)  # padded slots are zeros
    np.testing.assert_array_equal(obs.goal[:, 2:], 0.0)
    np.testing.assert_allclose(obs.gripper_pos, np.broadcast_to(scene.GRIPPER_START, (B, 3)))
    np.testing.assert_allclose(obs.block_pos[:, :2, 2], scene.BLOCK_HALF)
    # Relative position feature = block - gripper.
    np.testing.assert_allclose(obs.blocks[:, :2, 3:6], obs.block_pos[:, :2] - obs.gripper_pos[:, None], atol=1e-6)
    assert not state.truncated.any() and (state.step_count == 0).all()
    assert (state.reward == -2).all()


def test_resting_block_features_match_the_observation_of_a_cube_at_rest(env2_steps):
    """A cube the moving gripper does not touch is at rest: its observed features are
    those `resting_block_features` makes up for a hindsight distractor."""
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(3), B))
    state = step(state, jnp.tile(jnp.array([0.0, 0.0, 1.0, 1.0]), (B, 1)))  # the hand rises, fingers open
    obs = state.obs
    assert float(jnp.min(obs.robot[:, 7])) > 1e-3  # the hand moves up: the velocity features matter
    made_up = resting_block_features(obs.block_pos[:, :2], obs.robot[:, None])  # [B, 2, 15]
    np.testing.assert_allclose(obs.blocks[:, :2], made_up, atol=1e-3)  # the cubes settle by 0.2 mm a step


def test_step_moves_gripper_by_action_and_auto_resets(env2, env2_steps):
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(1), B))
    up = jnp.tile(jnp.array([0.0, 0.0, 1.0, 1.0]), (B, 1))
    state = step(state, up)
    np.testing.assert_allclose(state.data.ctrl[:, 2], scene.GRIPPER_START[2] + 0.05, atol=1e-6)
    target = scene.GRIPPER_START[2] + 0.05
    # The servo covers most of a full 5 cm step within one 0.04 s control period ...
    assert np.all(state.obs.gripper_pos[:, 2] - scene.GRIPPER_START[2] > 0.03)
    # ... and settles on the target, to 5 mm, one period later.
    state = step(state, jnp.zeros((B, ACTION_SIZE)))
    assert np.all(np.abs(state.obs.gripper_pos[:, 2] - target) < 0.005)
    first_goal = state.obs.goal
    horizon = env2.config.max_episode_steps
    for t in range(3, horizon + 1):
        state = step(state, jnp.zeros((B, ACTION_SIZE)))
        assert bool(state.truncated.all()) == (t == horizon)
    # At the end of the episode obs is the new episode's first; final_obs the old last.
    assert (state.step_count == 0).all()
    assert not np.allclose(state.obs.goal, first_goal)
    np.testing.assert_allclose(state.final_obs.goal, first_goal)
    np.testing.assert_allclose(state.obs.gripper_pos, np.broadcast_to(scene.GRIPPER_START, (B, 3)))
    expected = compute_reward(
        state.final_obs.block_pos, state.final_obs.gripper_pos, state.final_obs.goal, state.final_obs.mask
    )
    np.testing.assert_array_equal(state.reward, expected)


def test_step_composes_with_scan_without_retracing(env2):
    traces = []

    @jax.jit
    def run(state, actions):
        traces.append(1)
        return jax.lax.scan(lambda s, a: (jax.vmap(env2.step)(s, a), s.reward), state, actions)

    state = jax.jit(jax.vmap(env2.reset))(jax.random.split(jax.random.key(2), B))
    actions = jax.random.uniform(jax.random.key(3), (5, B, ACTION_SIZE), minval=-1, maxval=1)
    state, _ = run(state, actions)
    state, rewards = run(state, -actions)
    assert len(traces) == 1
    assert rewards.shape == (5, B)
    # No host callbacks in the compiled program.
    hlo = run.lower(state, actions).as_text()
    assert "callback" not in hlo.lower()


def test_step_is_pure(env2_steps):
    reset, step = env2_steps
    state = reset(jax.random.split(jax.random.key(4), B))
    action = jax.random.uniform(jax.random.key(5), (B, ACTION_SIZE), minval=-1, maxval=1)
    chex.assert_trees_all_equal(step(state, action), step(state, action))


def test_uniform_curriculum_parks_inactive_cubes():
    env = StackEnv(EnvConfig(task="tower", num_blocks=3, max_blocks=4, min_active_blocks=1))
    reset = jax.jit(jax.vmap(env.reset))
    state = reset(jax.random.split(jax.random.key(6), 64))
    active = np.asarray(state.obs.mask.sum(axis=1))
    assert set(active) == {1, 2, 3}
    qpos = np.asarray(state.data.qpos)[:, scene.ROBOT_QPOS :].reshape(64, 3, 7)
    for e in range(64):
        for i in range(3):
            if i >= active[e]:
                np.testing.assert_allclose(qpos[e, i, :3], scene.parked_position(i), atol=1e-6)
                np.testing.assert_array_equal(state.obs.blocks[e, i], 0.0)
            else:
                assert abs(qpos[e, i, 0]) < 0.3
    # Episode length follows the active count: 50 steps per active block.
    assert env.config.max_episode_steps == 150


def test_gymnasium_dict_view(env2_steps):
    reset, _ = env2_steps
    obs = reset(jax.random.split(jax.random.key(7), B)).obs
    view = to_gymnasium_dict(obs)
    assert view["observation"].shape == (B, ROBOT_FEATURES + 4 * BLOCK_FEATURES)
    assert view["achieved_goal"].shape == (B, 4 * 3 + 3)
    assert view["desired_goal"].shape == (B, 4 * 3 + 3)
    np.testing.assert_allclose(view["achieved_goal"][:, -3:], obs.gripper_pos)
    np.testing.assert_array_equal(view["desired_goal"][:, -3:], 0.0)
    np.testing.assert_allclose(view["desired_goal"][:, :3], obs.goal[:, 0])


@pytest.mark.parametrize("euler", [(0.3, -0.2, 1.0), (0.0, 0.0, 0.0), (-1.2, 0.4, -2.5)])
def test_quat_to_euler_matches_mujoco(euler):
    import mujoco

    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.array(euler), "XYZ")  # extrinsic x, y, z
    np.testing.assert_allclose(quat_to_euler(jnp.asarray(quat)), euler, atol=1e-5)


@pytest.mark.parametrize(
    ("physics", "grip_actions", "finger_targets"),
    [  # linear over [-1, 1]; a near switch; linear, wider open
        (PhysicsConfig(), [-1.0, -0.5, 0.0, 0.5, 1.0], [0.0, 0.00875, 0.0175, 0.02625, 0.035]),
        (PhysicsConfig(finger_ramp=0.05), [-1.0, -0.05, 0.0, 0.025, 0.05, 0.3], [0, 0, 0.0175, 0.02625, 0.035, 0.035]),
        (PhysicsConfig(finger_open=0.05), [-1.0, 0.0, 1.0], [0.0, 0.025, 0.05]),
        # a neutral target under a cube's half-width: linear on each side of action 0
        (
            PhysicsConfig(finger_open=0.05, finger_neutral=0.0175),
            [-1.0, -0.5, 0.0, 0.5, 1.0],
            [0, 0.00875, 0.0175, 0.03375, 0.05],
        ),
        (
            PhysicsConfig(finger_open=0.05, finger_neutral=0.01, finger_ramp=0.5),
            [-0.75, -0.25, 0.25, 0.75],
            [0, 0.005, 0.03, 0.05],
        ),
    ],
)
def test_finger_ramp_and_opening_map_the_gripper_action_to_finger_targets(physics, grip_actions, finger_targets):
    env = StackEnv(EnvConfig(task="pick_and_place", num_blocks=1, physics=physics))
    ctrl = jnp.concatenate([jnp.asarray(scene.GRIPPER_START), jnp.zeros(2)])
    np.testing.assert_allclose(env.mj_model.actuator_ctrlrange[3:], [[0.0, physics.finger_open]] * 2)
    for grip_action, target in zip(grip_actions, finger_targets, strict=True):
        new = env.apply_action(ctrl, jnp.array([0.0, 0.0, 0.0, grip_action]))
        np.testing.assert_allclose(new[3:], target, atol=1e-7)
        np.testing.assert_allclose(new[:3], ctrl[:3], atol=1e-7)  # the gripper target stays


def test_pad_friction_sets_the_pads_alone():
    default, grippy = (
        StackEnv(EnvConfig(num_blocks=2, physics=PhysicsConfig(pad_friction=f))).mj_model for f in (1, 2)
    )
    for pad in ("pad_left", "pad_right"):
        assert default.geom(pad).friction[0] == 1.0 and grippy.geom(pad).friction[0] == 2.0
    for geom in ("block0", "block1", "table"):
        np.testing.assert_array_equal(grippy.geom(geom).friction, default.geom(geom).friction)


@pytest.mark.parametrize("neutral", [0.0, 0.05, 0.06, -0.01])
def test_finger_neutral_outside_the_fingers_range_is_refused(neutral):
    with pytest.raises(ValueError, match=r"^finger_neutral must be in \(0, finger_open = 0.05\)"):
        PhysicsConfig(finger_open=0.05, finger_neutral=neutral)


@pytest.mark.parametrize(("finger_neutral", "kept"), [(None, False), (0.0175, True)])
def test_at_a_5cm_opening_action_0_drops_a_held_cube_unless_the_neutral_target_squeezes(step_for, finger_neutral, kept):
    """Held starts 0-30 cm up, 20 steps of action 0: the halfway target of a 5 cm opening
    is the cube's face, so the cube falls; a neutral target under it holds the cube."""
    physics = PhysicsConfig(finger_open=0.05, finger_neutral=finger_neutral)
    starts = StartConfig(grasp_start_prob=1.0, grasp_start_height=0.3)
    config = EnvConfig(task="pick_and_place", num_blocks=1, physics=physics, starts=starts)
    state = start = reset_all(config, jax.random.split(jax.random.key(4), STEPPED))
    for _ in range(20):
        state = step_for(config)(state, jnp.zeros((STEPPED, 4)))
    fall = np.asarray(start.obs.block_pos - state.obs.block_pos)[:, 0, 2]  # [STEPPED]
    up = np.asarray(start.obs.block_pos)[:, 0, 2] > scene.BLOCK_HALF + 0.05
    assert up.sum() >= 2, up  # starts that can fall
    assert (fall[up] < 0.02).all() if kept else (fall[up] > 0.04).all(), fall


@pytest.mark.parametrize("ramp", [0.0, -0.1, 1.5])
def test_finger_ramp_outside_0_1_is_refused(ramp):
    with pytest.raises(ValueError, match=r"^finger_ramp must be"):
        PhysicsConfig(finger_ramp=ramp)


def test_grasp_start_holds_a_cube_that_lifts_with_the_gripper(step_for):
    config = EnvConfig(task="pick_and_place", num_blocks=2, starts=StartConfig(grasp_start_prob=1.0))
    start = state = reset_all(config, jax.random.split(jax.random.key(7), STEPPED))
    step, rows = step_for(config), np.arange(STEPPED)
    grip, blocks = np.asarray(state.obs.gripper_pos), np.asarray(state.obs.block_pos)
    held = np.argmin(np.linalg.norm(blocks - grip[:, None], axis=-1), axis=1)  # [STEPPED]
    np.testing.assert_allclose(grip, blocks[rows, held], atol=1e-6)  # grip site at a cube's centre
    np.testing.assert_allclose(state.data.qpos[:, 3:5], scene.BLOCK_HALF)  # pads on its faces
    np.testing.assert_array_equal(state.data.ctrl[:, 3:5], 0.0)  # servos squeezing
    # Up with the fingers shut for 10 steps (0.4 s): the held cube rises with the gripper,
    # the other stays on the table.
    up_closed = jnp.tile(jnp.array([0.0, 0.0, 1.0, -1.0]), (STEPPED, 1))
    for _ in range(10):
        state = step(state, up_closed)
    grip, blocks = np.asarray(state.obs.gripper_pos), np.asarray(state.obs.block_pos)
    lifted = blocks[rows, held]
    assert (lifted[:, 2] > 0.15).all(), lifted
    assert (np.linalg.norm(lifted - grip, axis=-1) < 0.02).all()
    assert (blocks[rows, 1 - held][:, 2] < scene.BLOCK_HALF + 0.005).all()
    # With the fingers open from the start, the gripper rises alone: the cube is not stuck to the pads.
    state = start
    for _ in range(10):
        state = step(state, up_closed.at[:, 3].set(1.0))
    assert (np.asarray(state.obs.block_pos)[..., 2] < scene.BLOCK_HALF + 0.005).all()
    assert (np.asarray(state.obs.gripper_pos)[:, 2] > 0.3).all()


def test_grasp_start_prob_sets_the_share_of_held_starts_and_zero_changes_nothing():
    keys = jax.random.split(jax.random.key(8), 256)
    reset = lambda prob: reset_all(
        EnvConfig(task="pick_and_place", num_blocks=2, starts=StartConfig(grasp_start_prob=prob)), keys
    )
    plain, half = reset(0.0), reset(0.5)
    held = np.asarray(half.data.qpos[:, 3] == scene.BLOCK_HALF)  # [256]
    assert 0.4 < held.mean() < 0.6, held.mean()
    np.testing.assert_allclose(half.obs.gripper_pos[~held], np.broadcast_to(scene.GRIPPER_START, ((~held).sum(), 3)))
    # Only the gripper and fingers move: episodes that start free are the plain ones,
    # and held ones have the same cubes and goals.
    chex.assert_trees_all_equal(jax.tree.map(lambda x: x[~held], half.obs), jax.tree.map(lambda x: x[~held], plain.obs))
    np.testing.assert_array_equal(half.obs.block_pos, plain.obs.block_pos)
    # Either cube can be the held one.
    grip, blocks = np.asarray(half.obs.gripper_pos), np.asarray(half.obs.block_pos)
    which = np.argmin(np.linalg.norm(blocks - grip[:, None], axis=-1), axis=1)[held]
    assert set(which.tolist()) == {0, 1}
    np.testing.assert_array_equal(half.obs.goal, plain.obs.goal)


def test_grasp_start_height_lifts_the_held_cube_and_hand_which_then_hold_it_up(step_for):
    keys = jax.random.split(jax.random.key(9), 64)
    config = EnvConfig(task="pick_and_place", num_blocks=2, starts=StartConfig(grasp_start_prob=1.0))
    on_table = reset_all(config, keys)
    lifted = reset_all(
        dataclasses.replace(config, starts=StartConfig(grasp_start_prob=1.0, grasp_start_height=0.3)), keys
    )
    blocks, table_blocks = np.asarray(lifted.obs.block_pos), np.asarray(on_table.obs.block_pos)
    held = np.argmin(np.linalg.norm(table_blocks - np.asarray(on_table.obs.gripper_pos)[:, None], axis=-1), axis=1)
    rows = np.arange(64)
    # The same cube is held; it and the hand rose by U(0, 0.3); the other cube and goals stay.
    rise = blocks[rows, held, 2] - table_blocks[rows, held, 2]
    assert (rise >= 0).all() and (rise <= 0.3).all() and rise.std() > 0.05, rise
    np.testing.assert_allclose(np.asarray(lifted.obs.gripper_pos), blocks[rows, held], atol=1e-6)
    np.testing.assert_array_equal(blocks[rows, 1 - held], table_blocks[rows, 1 - held])
    np.testing.assert_array_equal(blocks[rows, held, :2], table_blocks[rows, held, :2])
    np.testing.assert_array_equal(lifted.obs.goal, on_table.obs.goal)
    # Holding still and shut for 10 steps (0.4 s), the fingers keep the cube up in the hand
    # (the first STEPPED envs).
    state, rows, held = jax.tree.map(lambda x: x[:STEPPED], lifted), rows[:STEPPED], held[:STEPPED]
    for _ in range(10):
        state = step_for(config)(state, jnp.tile(jnp.array([0.0, 0.0, 0.0, -1.0]), (STEPPED, 1)))
    after = np.asarray(state.obs.block_pos)[rows, held]
    assert (np.linalg.norm(after - np.asarray(state.obs.gripper_pos), axis=-1) < 0.02).all()
    assert (np.abs(after[:, 2] - blocks[rows, held, 2]) < 0.015).all()


@pytest.mark.parametrize("finger_open", [0.035, 0.05])
def test_pregrasp_start_opens_the_fingers_around_a_cube_that_closing_then_lifts(finger_open, step_for):
    physics, starts = PhysicsConfig(finger_open=finger_open), StartConfig(pregrasp_start_prob=1.0)
    config = EnvConfig(task="pick_and_place", num_blocks=2, starts=starts, physics=physics)
    start, step = reset_all(config, jax.random.split(jax.random.key(10), STEPPED)), step_for(config)
    grip, blocks = np.asarray(start.obs.gripper_pos), np.asarray(start.obs.block_pos)
    held = np.argmin(np.linalg.norm(blocks - grip[:, None], axis=-1), axis=1)  # [STEPPED]
    rows = np.arange(STEPPED)
    np.testing.assert_allclose(grip, blocks[rows, held], atol=1e-6)  # grip site at a cube's centre
    np.testing.assert_allclose(blocks[..., 2], scene.BLOCK_HALF)  # on the table
    np.testing.assert_allclose(start.data.qpos[:, 3:5], finger_open)  # fingers open
    np.testing.assert_allclose(start.data.ctrl[:, 3:5], finger_open)
    # Closing in place for 3 steps, then up for 10: the cube goes up in the hand.
    close, up_closed = (jnp.tile(jnp.array(a), (STEPPED, 1)) for a in ([0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 1.0, -1.0]))
    state = start
    for action in [close] * 3 + [up_closed] * 10:
        state = step(state, action)
    lifted = np.asarray(state.obs.block_pos)[rows, held]
    assert (lifted[:, 2] > 0.15).all() and (np.linalg.norm(lifted - state.obs.gripper_pos, axis=-1) < 0.02).all()
    # Up without closing, the hand rises alone.
    state = start
    for _ in range(10):
        state = step(state, up_closed.at[:, 3].set(1.0))
    assert (np.asarray(state.obs.block_pos)[..., 2] < scene.BLOCK_HALF + 0.005).all()


def test_spread_pregrasp_starts_lie_on_the_way_to_the_free_start_and_touch_no_cube(step_for):
    keys = jax.random.split(jax.random.key(14), 256)
    config = EnvConfig(task="pick_and_place", num_blocks=2, starts=StartConfig(pregrasp_start_prob=1.0))
    spread = dataclasses.replace(config, starts=StartConfig(pregrasp_start_prob=1.0, pregrasp_start_spread=True))
    at_cube, start = reset_all(config, keys), reset_all(spread, keys)
    np.testing.assert_array_equal(start.obs.block_pos, at_cube.obs.block_pos)  # the same cubes and goals
    np.testing.assert_array_equal(start.obs.goal, at_cube.obs.goal)
    np.testing.assert_allclose(start.data.qpos[:, 3:5], PhysicsConfig().finger_open)  # fingers open
    cube, hand, free = np.asarray(at_cube.obs.gripper_pos), np.asarray(start.obs.gripper_pos), scene.GRIPPER_START
    # Straight up from the cube's centre to the free start's height, or across at that height.
    over = np.isclose(hand[:, :2], cube[:, :2], atol=1e-6).all(-1) & (hand[:, 2] >= cube[:, 2] - 1e-6)
    over &= hand[:, 2] <= free[2] + 1e-6
    way = np.asarray(free[:2]) - cube[:, :2]  # [E, 2]
    share = np.sum((hand[:, :2] - cube[:, :2]) * way, -1) / np.sum(way**2, -1)  # how far across
    on_line = np.isclose(hand[:, :2], cube[:, :2] + share[:, None] * way, atol=1e-5).all(-1)
    across = np.isclose(hand[:, 2], free[2], atol=1e-6) & on_line & (share >= -1e-6) & (share <= 1 + 1e-6)
    assert (over | across).all()
    assert 0.2 < (over & ~across).mean() < 0.8 and hand[:, 2].std() > 0.02, ((over & ~across).mean(), hand[:, 2])
    # Holding still with the fingers open for 10 steps (0.4 s), no cube moves.
    state = jax.tree.map(lambda x: x[:STEPPED], start)
    for _ in range(10):
        state = step_for(spread)(state, jnp.tile(jnp.array([0.0, 0.0, 0.0, 1.0]), (STEPPED, 1)))
    moved = np.linalg.norm(np.asarray(state.obs.block_pos) - np.asarray(start.obs.block_pos)[:STEPPED], axis=-1)
    assert moved.max() < 0.002, moved.max()
    with pytest.raises(
        ValueError, match=r"^pregrasp_start_spread moves the pre-grasp starts: set --pregrasp-start-prob"
    ):
        StartConfig(pregrasp_start_spread=True)


def test_held_and_pregrasp_starts_take_their_shares_and_pregrasp_leaves_the_held_ones_alone():
    keys = jax.random.split(jax.random.key(12), 512)
    reset = lambda **kw: reset_all(EnvConfig(task="pick_and_place", num_blocks=2, starts=StartConfig(**kw)), keys)
    held_only, both = reset(grasp_start_prob=0.3), reset(grasp_start_prob=0.3, pregrasp_start_prob=0.3)
    at_cube = np.isclose(np.asarray(both.obs.gripper_pos)[:, None], np.asarray(both.obs.block_pos)).all(-1).any(-1)
    held = np.asarray(both.data.qpos[:, 3] == scene.BLOCK_HALF)
    pregrasp = at_cube & np.asarray(both.data.qpos[:, 3] == PhysicsConfig().finger_open)
    assert 0.25 < held.mean() < 0.35 and 0.25 < pregrasp.mean() < 0.35, (held.mean(), pregrasp.mean())
    assert not (held & pregrasp).any()
    np.testing.assert_array_equal(held, np.asarray(held_only.data.qpos[:, 3] == scene.BLOCK_HALF))
    free = ~held & ~pregrasp
    np.testing.assert_allclose(both.obs.gripper_pos[free], np.broadcast_to(scene.GRIPPER_START, (free.sum(), 3)))


@pytest.mark.parametrize(("task", "blocks"), [("pick_and_place", 2), ("tower", 4), ("pyramid", 3)])
def test_placed_start_puts_all_but_the_highest_goal_cube_at_their_goals_and_they_stay(task, blocks, step_for):
    config = EnvConfig(task=task, num_blocks=blocks, starts=StartConfig(placed_start_prob=1.0))
    state, step = reset_all(config, jax.random.split(jax.random.key(13), STEPPED)), step_for(config)
    rows = np.arange(STEPPED)
    blocks_at, goals = np.asarray(state.obs.block_pos)[:, :blocks], np.asarray(state.obs.goal)[:, :blocks]
    at_goal = np.linalg.norm(blocks_at - goals, axis=-1) < 1e-6  # [STEPPED, N]
    np.testing.assert_array_equal(at_goal.sum(1), blocks - 1)
    free = np.argmin(at_goal, axis=1)  # the unplaced cube, whose goal is a highest one
    np.testing.assert_allclose(goals[rows, free, 2], goals[..., 2].max(1))
    np.testing.assert_allclose(blocks_at[rows, free, 2], scene.BLOCK_HALF)  # it starts on the table
    top = np.where(at_goal, goals[..., 2], 0.0).max(1)
    assert (np.asarray(state.obs.gripper_pos)[:, 2] >= np.maximum(scene.GRIPPER_START[2], top + 0.1) - 1e-6).all()
    # Holding still for 1 s, every placed cube stays placed.
    for _ in range(25):
        state = step(state, jnp.zeros((STEPPED, ACTION_SIZE)))
    placed = np.linalg.norm(np.asarray(state.obs.block_pos)[:, :blocks] - goals, axis=-1) < 0.01
    np.testing.assert_array_equal(placed, at_goal)


def test_rehearsal_task_draws_half_the_episodes_goals_and_starts_from_it():
    keys = jax.random.split(jax.random.key(16), 256)
    reset = lambda config: reset_all(config, keys)
    plain = reset(EnvConfig(task="tower", num_blocks=2))
    mixed = reset(EnvConfig(task="tower", num_blocks=2, rehearsal_task="pick_and_place"))
    goals = np.asarray(mixed.obs.goal)[:, :2]  # [256, 2, 3]
    # A tower's goal 1 stands on goal 0; pick-and-place's two goals are apart.
    tower = np.linalg.norm(goals[:, 1] - goals[:, 0] - [0, 0, 2 * scene.BLOCK_HALF], axis=-1) < 1e-6  # [256]
    assert np.all(
        np.linalg.norm(np.asarray(plain.obs.goal)[:, 1, :2] - np.asarray(plain.obs.goal)[:, 0, :2], axis=-1) < 1e-6
    )
    assert 0.4 < tower.mean() < 0.6
    assert np.all(np.linalg.norm(goals[~tower, 1, :2] - goals[~tower, 0, :2], axis=-1) > 2 * scene.BLOCK_HALF)
    # Every episode's cubes start on the table, apart from the goals on the table.
    cubes = np.asarray(mixed.obs.block_pos)[:, :2]  # [256, 2, 3]
    np.testing.assert_allclose(cubes[..., 2], scene.BLOCK_HALF, atol=1e-6)
    apart = np.linalg.norm(cubes[:, :, None, :2] - goals[:, None, :, :2], axis=-1) > 2 * scene.BLOCK_HALF  # [256, 2, 2]
    on_table = np.abs(goals[..., 2] - scene.BLOCK_HALF) < 1e-6  # [256, 2]
    assert np.all(apart | ~on_table[:, None, :])


def test_bad_rehearsal_task_is_refused():
    with pytest.raises(ValueError, match="rehearsal_task"):
        EnvConfig(task="tower", num_blocks=2, rehearsal_task="stack")
    with pytest.raises(ValueError, match="task pyramid needs at least"):
        EnvConfig(task="tower", num_blocks=2, rehearsal_task="pyramid")
    # both tasks short of blocks: the one needing more is named, the own task on a tie
    with pytest.raises(ValueError, match="task multi_tower needs at least 3"):
        EnvConfig(task="multi_tower", num_blocks=4, min_active_blocks=2, rehearsal_task="pyramid")


def test_placed_starts_place_only_active_cubes_and_leave_the_parked_ones():
    config = EnvConfig(task="tower", num_blocks=4, min_active_blocks=1, starts=StartConfig(placed_start_prob=1.0))
    state = reset_all(config, jax.random.split(jax.random.key(15), 64))
    mask = np.asarray(state.obs.mask)[:, :4]  # [64, 4]
    blocks_at, goals = np.asarray(state.obs.block_pos)[:, :4], np.asarray(state.obs.goal)[:, :4]
    at_goal = (np.linalg.norm(blocks_at - goals, axis=-1) < 1e-6) & mask  # masked slots read as zeros
    assert set(mask.sum(1).tolist()) == {1, 2, 3, 4}
    np.testing.assert_array_equal(at_goal.sum(1), mask.sum(1) - 1)  # one cube alone: nothing placed
    simulated = np.asarray(state.data.qpos)[:, scene.ROBOT_QPOS :].reshape(64, 4, 7)[..., :3]  # [64, 4, 3] cube centres
    assert (simulated[~mask][:, 0] >= scene.PARK_X).all()  # inactive cubes stay parked
    np.testing.assert_allclose(simulated[at_goal], goals[at_goal], atol=1e-6)


def test_placed_starts_take_their_share_and_hand_the_unplaced_cube_to_held_starts():
    keys = jax.random.split(jax.random.key(14), 256)
    starts = StartConfig(placed_start_prob=0.5, grasp_start_prob=1.0)
    state = reset_all(EnvConfig(task="tower", num_blocks=3, starts=starts), keys)
    blocks_at, goals = np.asarray(state.obs.block_pos)[:, :3], np.asarray(state.obs.goal)[:, :3]
    at_goal = np.linalg.norm(blocks_at - goals, axis=-1) < 1e-6  # [256, 3]
    placed = at_goal.any(1)
    assert 0.4 < placed.mean() < 0.6, placed.mean()
    held = np.argmin(np.linalg.norm(blocks_at - np.asarray(state.obs.gripper_pos)[:, None], axis=-1), axis=1)
    np.testing.assert_array_equal(held[placed], 2)  # the tower's top cube: the one left to place
    assert set(held[~placed].tolist()) == {0, 1, 2}


@pytest.mark.parametrize(("task", "blocks", "fewest"), [("tower", 4, 1), ("pyramid", 3, 3)])
def test_partial_placed_starts_place_the_lowest_goals_and_hand_the_next_cube_to_held_starts(task, blocks, fewest):
    starts = StartConfig(placed_start_prob=1.0, placed_start_partial=True, grasp_start_prob=1.0)
    config = EnvConfig(task=task, num_blocks=blocks, min_active_blocks=fewest, starts=starts)
    state = reset_all(config, jax.random.split(jax.random.key(17), 128))
    mask = np.asarray(state.obs.mask)[:, :blocks]  # [E, N]
    blocks_at, goals = np.asarray(state.obs.block_pos)[:, :blocks], np.asarray(state.obs.goal)[:, :blocks]
    at_goal = (np.linalg.norm(blocks_at - goals, axis=-1) < 1e-6) & mask  # [E, N]
    count, active = at_goal.sum(1), mask.sum(1)
    np.testing.assert_array_equal(count[active == 1], 0)  # a single cube: nothing placed
    many = active > 1
    assert (count[many] >= 1).all() and (count[many] <= active[many] - 1).all()
    assert set(count[active == blocks].tolist()) == set(range(1, blocks))  # every partial tower occurs
    # The placed cubes' goals lie no higher than any other active cube's.
    height = np.where(mask, goals[..., 2], np.inf)
    highest_placed = np.where(at_goal, height, -np.inf).max(1)
    lowest_left = np.where(at_goal | ~mask, np.inf, height).min(1)
    assert (highest_placed[many] <= lowest_left[many] + 1e-6).all()
    # The held cube is one with the lowest goal left; the others wait on the table.
    held = np.argmin(np.linalg.norm(blocks_at - np.asarray(state.obs.gripper_pos)[:, None], axis=-1), axis=1)
    np.testing.assert_allclose(height[np.arange(128), held], lowest_left, atol=1e-6)
    waiting = mask & ~at_goal & (np.arange(blocks) != held[:, None])
    np.testing.assert_allclose(blocks_at[waiting][:, 2], scene.BLOCK_HALF, atol=1e-6)


def test_partial_placed_starts_need_placed_starts():
    with pytest.raises(ValueError, match=r"^placed_start_partial changes the placed starts: set --placed-start-prob"):
        StartConfig(placed_start_partial=True)


@pytest.mark.parametrize(
    ("prob", "height", "pregrasp", "message"),
    [
        (0.5, -0.1, 0.0, r"^grasp_start_height must be in \[0, 0.45\]"),
        (0.5, 0.5, 0.0, r"^grasp_start_height must be in"),
        (0.0, 0.2, 0.0, r"^grasp_start_height lifts the held starts: set --grasp-start-prob above 0"),
        (0.6, 0.0, 0.5, r"^grasp_start_prob \+ --pregrasp-start-prob must be at most 1; got 0.6 \+ 0.5"),
        (0.0, 0.0, 1.5, r"^pregrasp_start_prob must be in \[0, 1\]"),
    ],
)
def test_bad_held_or_pregrasp_starts_are_refused(prob, height, pregrasp, message):
    with pytest.raises(ValueError, match=message):
        StartConfig(grasp_start_prob=prob, grasp_start_height=height, pregrasp_start_prob=pregrasp)


@pytest.mark.parametrize("prob", [-0.1, 1.5])
@pytest.mark.parametrize("field", ["grasp_start_prob", "placed_start_prob"])
def test_start_probabilities_outside_0_1_are_refused(field, prob):
    with pytest.raises(ValueError, match=rf"^{field} must be in \[0, 1\]"):
        StartConfig(**{field: prob})
