import jax.numpy as jnp
import numpy as np
import pytest

from stackjax.env.reward import DELTA, compute_reward, is_success

GOAL = jnp.array([[0.0, 0.0, 0.025], [0.0, 0.0, 0.075], [0.1, 0.1, 0.025]])
FAR_GRIPPER = jnp.array([0.0, 0.0, 0.4])
NEAR_GRIPPER = jnp.array([0.0, 0.0, 0.12])  # 4.5 cm over the top goal


def blocks_with_offsets(offsets):
    return GOAL + jnp.array([[0.0, 0.0, d] for d in offsets])


@pytest.mark.parametrize(
    ("offsets", "gripper", "expected"),
    [
        ((0.2, 0.2, 0.2), FAR_GRIPPER, -3.0),  # nothing placed
        ((0.0, 0.2, 0.2), FAR_GRIPPER, -2.0),
        ((0.0, DELTA * 0.99, 0.3), FAR_GRIPPER, -1.0),  # just inside the threshold counts
        ((0.0, DELTA * 1.01, 0.0), FAR_GRIPPER, -1.0),  # just outside does not
        ((0.0, 0.0, 0.0), NEAR_GRIPPER, 0.0),  # all placed, hand still at the tower
        ((0.0, 0.0, 0.0), FAR_GRIPPER, 1.0),  # all placed, hand away
    ],
)
def test_incremental_reward(offsets, gripper, expected):
    mask = jnp.ones(3, bool)
    assert compute_reward(blocks_with_offsets(offsets), gripper, GOAL, mask) == expected


def test_padded_slots_never_count():
    block_pos = blocks_with_offsets((0.0, 0.0, 0.5))  # slot 2 far off its goal ...
    mask = jnp.array([True, True, False])  # ... but inactive
    assert compute_reward(block_pos, FAR_GRIPPER, GOAL, mask) == 1.0
    # The hand near an inactive slot's goal does not block the grip-away bonus.
    assert compute_reward(block_pos, GOAL[2] + 0.01, GOAL, mask) == 1.0
    assert bool(is_success(block_pos, GOAL, mask))
    assert not bool(is_success(block_pos, GOAL, jnp.ones(3, bool)))


def test_reward_broadcasts_over_batches():
    rng = np.random.default_rng(0)
    block_pos = jnp.asarray(rng.uniform(-0.1, 0.1, (5, 7, 3, 3)))
    goal = jnp.broadcast_to(GOAL, (5, 7, 3, 3))
    gripper = jnp.zeros((5, 7, 3))
    mask = jnp.ones((5, 7, 3), bool)
    reward = compute_reward(block_pos, gripper, goal, mask)
    assert reward.shape == (5, 7)
    for i, j in [(0, 0), (4, 6), (2, 3)]:
        assert reward[i, j] == compute_reward(block_pos[i, j], gripper[i, j], goal[i, j], mask[i, j])
    assert set(np.unique(reward)) <= {-3.0, -2.0, -1.0, 0.0, 1.0}
