import jax
import numpy as np
import pytest

from stackjax.config import EnvConfig
from stackjax.env import goals
from stackjax.env.scene import BLOCK_HALF, GRIPPER_START, SPAWN_RANGE, TABLE_HALF

EPISODES = 500


def sample(task, num_active, num_blocks, seed=0):
    def one(key):
        key_goal, key_blocks = jax.random.split(key)
        goal = goals.sample_goals(task, key_goal, num_active, num_blocks)
        return goal, goals.sample_block_positions(key_blocks, task, goal, num_active, num_blocks)

    keys = jax.random.split(jax.random.key(seed), EPISODES)
    goal, blocks = jax.jit(jax.vmap(one))(keys)
    return np.asarray(goal)[:, :num_active], np.asarray(blocks)[:, :num_active]


def pairwise_xy(points):  # [E, N, 3] -> [E, N, N] with +inf on the diagonal
    d = np.linalg.norm(points[:, :, None, :2] - points[:, None, :, :2], axis=-1)
    return d + np.where(np.eye(points.shape[1], dtype=bool), np.inf, 0.0)


CASES = [("pick_and_place", 1), ("pick_and_place", 2), ("tower", 2), ("tower", 6), ("tower", 9)]
CASES += [("multi_tower", 3), ("multi_tower", 6), ("multi_tower", 9), ("pyramid", 3), ("pyramid", 6), ("pyramid", 9)]


@pytest.mark.parametrize(("task", "n"), CASES)
def test_goals_and_starts_lie_on_the_table_apart(task, n):
    goal, blocks = sample(task, n, n)
    centre = np.array(GRIPPER_START[:2])
    # Goals within the original's +-0.15 around the gripper; starts inside the table.
    assert np.all(np.abs(goal[..., :2] - centre) <= SPAWN_RANGE + 1e-6)
    assert np.all(np.abs(blocks[..., :2]) <= np.array(TABLE_HALF) - BLOCK_HALF)
    np.testing.assert_allclose(blocks[..., 2], BLOCK_HALF)
    # Goals sit at whole levels; no two goals overlap.
    levels = (goal[..., 2] - BLOCK_HALF) / (2 * BLOCK_HALF)
    if task != "pick_and_place":
        np.testing.assert_allclose(levels, np.round(levels), atol=1e-5)
    if n > 1:
        goal_gap = np.linalg.norm(goal[:, :, None] - goal[:, None], axis=-1) + np.eye(n)[None] * 9
        assert goal_gap.min() >= 2 * BLOCK_HALF - 1e-5
        # Starting cubes never overlap (0.075 > the 0.0707 diagonal) ...
        assert pairwise_xy(blocks).min() >= goals.MIN_SEPARATION - 1e-5
    # ... leave the gripper's start clear, and keep off every goal footprint on the table.
    assert np.linalg.norm(blocks[..., :2] - centre, axis=-1).min() >= goals.GRIPPER_CLEARANCE - 1e-5
    on_table = goal[:, None, :, 2] < BLOCK_HALF + 1e-3
    to_goal = np.linalg.norm(blocks[:, :, None, :2] - goal[:, None, :, :2], axis=-1)
    assert np.where(on_table, to_goal, np.inf).min() >= goals.MIN_SEPARATION - 1e-4


def test_air_height_caps_the_lift_of_pick_and_place_goals():
    assert EnvConfig().air_height == goals.AIR_HEIGHT  # the default is the original's
    keys = jax.random.split(jax.random.key(5), EPISODES)
    low = jax.vmap(lambda k: goals.sample_goals("pick_and_place", k, 1, 1, air_height=0.1))(keys)
    full = jax.vmap(lambda k: goals.sample_goals("pick_and_place", k, 1, 1))(keys)
    lift_low, lift_full = np.asarray(low[:, 0, 2]) - BLOCK_HALF, np.asarray(full[:, 0, 2]) - BLOCK_HALF
    assert lift_low.max() <= 0.1 and lift_low.max() > 0.08
    np.testing.assert_allclose(lift_low, lift_full * (0.1 / goals.AIR_HEIGHT), atol=1e-6)  # same draws, scaled
    np.testing.assert_array_equal(low[..., :2], full[..., :2])
    tower = jax.vmap(lambda k: goals.sample_goals("tower", k, 3, 3, air_height=0.1))(keys)
    np.testing.assert_array_equal(tower, jax.vmap(lambda k: goals.sample_goals("tower", k, 3, 3))(keys))
    with pytest.raises(ValueError, match=r"^air_height must be in \(0, 0.45\]"):
        EnvConfig(air_height=0.5)


def test_tower_stacks_every_block_on_one_base():
    goal, _ = sample("tower", 5, 5)
    np.testing.assert_allclose(goal[..., :2], np.broadcast_to(goal[:, :1, :2], goal[..., :2].shape))
    np.testing.assert_allclose(goal[..., 2], BLOCK_HALF + 0.05 * np.arange(5)[None].repeat(EPISODES, 0), atol=1e-6)


def test_pick_and_place_lifts_block_zero_half_the_time():
    goal, _ = sample("pick_and_place", 2, 2)
    lifted = goal[:, 0, 2] > BLOCK_HALF + 1e-3
    assert 0.4 < lifted.mean() < 0.6
    assert goal[:, 0, 2].max() <= BLOCK_HALF + goals.AIR_HEIGHT
    np.testing.assert_allclose(goal[:, 1, 2], BLOCK_HALF)  # the second goal is on the table
    mask = np.ones(goal.shape[:2], bool)
    np.testing.assert_array_equal(goals.has_lifted_goal(goal, mask), lifted)
    # a lifted goal in a masked slot does not count; every tower of 2 has one above the table
    assert not goals.has_lifted_goal(goal, mask & np.array([False, True])).any()
    assert goals.has_lifted_goal(sample("tower", 2, 2)[0], mask).all()
    # goals more than 5 cm up need a grasp: a share of the lifted ones, none on the table
    high = np.asarray(goals.has_lifted_goal(goal, mask, min_lift=0.05))
    np.testing.assert_array_equal(high, goal[:, 0, 2] > BLOCK_HALF + 0.05)
    assert high.any() and (lifted[high]).all() and high.sum() < lifted.sum()


@pytest.mark.parametrize(("n", "towers"), [(3, 2), (5, 2), (6, 3), (9, 3)])
def test_multi_tower_assigns_blocks_round_robin(n, towers):
    goal, _ = sample("multi_tower", n, n)
    bases = goal[:, :towers]
    np.testing.assert_allclose(bases[..., 2], BLOCK_HALF)
    for i in range(n):
        np.testing.assert_allclose(goal[:, i, :2], bases[:, i % towers, :2])
        np.testing.assert_allclose(goal[:, i, 2], BLOCK_HALF + 0.05 * (i // towers), atol=1e-6)
    assert pairwise_xy(bases).min() >= goals.MIN_SEPARATION - 1e-5


def test_pyramid_blocks_rest_on_two_supports_built_earlier():
    goal, _ = sample("pyramid", 9, 9)
    for i in range(9):
        above_table = goal[:, i, 2] > BLOCK_HALF + 1e-3
        if not above_table.any():
            continue
        assert above_table.all()
        below = goal[:, :i]  # only blocks built before block i can support it
        dz = goal[:, i : i + 1, 2] - below[..., 2]
        dxy = np.linalg.norm(goal[:, i : i + 1, :2] - below[..., :2], axis=-1)
        supports = (np.abs(dz - 0.05) < 1e-4) & (np.abs(dxy - goals.PYRAMID_SPACING / 2) < 1e-4)
        np.testing.assert_array_equal(supports.sum(axis=1), 2)


def test_inactive_slots_do_not_change_active_goals():
    """A sampler fills every slot, but the active ones do not depend on the slot count."""
    key = jax.random.key(3)
    small = goals.sample_goals("tower", key, 3, 3)
    large = goals.sample_goals("tower", key, 3, 6)
    np.testing.assert_allclose(small, large[:3])
