"""The failure-mode classifier on hand-built trajectories, one per mode."""

from __future__ import annotations

import numpy as np
import pytest

from stackjax.failures import MODES, classify, failure_modes

T, K = 60, 3
MASK = np.array([True, True, False])  # two active blocks, one padded slot


def trajectory(placed_by_step, fall_at=None):
    """Blocks resting on the table (x in the middle) [T, K, 3] and the placed count [T];
    with `fall_at`, block 1 is pushed off the table's far edge from that step on."""
    block_pos = np.zeros((T, K, 3))
    block_pos[:, 2, 0] = 1.0  # the padded slot lies off the table: never counts
    if fall_at is not None:
        block_pos[fall_at:, 1, 0] = 0.4
    return block_pos, np.asarray(placed_by_step)


def steps(*segments):
    """Placed counts from (value, length) segments, padded with the last value to T."""
    out = [v for v, n in segments for _ in range(n)]
    return out + [out[-1]] * (T - len(out))


@pytest.mark.parametrize(
    ("placed", "fall_at", "mode"),
    [
        (steps((0, 10), (1, 10), (2, 10), (1, 30)), 40, "off_table_after_stacking"),
        (steps((0, 10), (1, 50)), 30, "off_table_during_stacking"),
        (steps((0, 10), (1, 10), (2, 12), (0, 10), (1, 18)), None, "no_time_after_topple"),
        (steps((0, 30), (1, 5), (0, 5), (1, 5), (0, 5), (1, 10)), None, "oscillation_without_progress"),
        # the first block placed late in the episode, and still there at the end
        (steps((0, 40), (1, 20)), None, "still_stacking_at_end"),
        (steps((0, 5), (1, 55)), None, "stalled"),
        (steps((0, 60)), None, "stalled"),
        # toppled, then rebuilt to its best before the end: not short of time
        (steps((0, 10), (2, 10), (0, 3), (1, 10), (2, 27)), None, "other"),
        # the top block lost late, no topple: the best came early, the count moved once
        (steps((0, 10), (1, 10), (2, 35), (1, 5)), None, "other"),
    ],
)
def test_each_mode_is_recognised(placed, fall_at, mode):
    block_pos, placed = trajectory(placed, fall_at)
    assert classify(block_pos, placed, MASK) == mode


def test_counts_cover_every_episode_and_successes():
    episodes = [trajectory(steps((0, 60))), trajectory(steps((0, 10), (1, 50)), 30), trajectory(steps((2, 60)))]
    result = {
        "block_pos": np.stack([b for b, _ in episodes], axis=1),  # [T, E, K, 3]
        "placed": np.stack([p for _, p in episodes], axis=1),  # [T, E]
        "masks": np.stack([MASK] * 3),
        "success": np.array([False, False, True]),
    }
    counts = failure_modes(result)
    assert set(counts) == {"success", *MODES}
    assert counts == {**dict.fromkeys(counts, 0), "stalled": 1, "off_table_during_stacking": 1, "success": 1}
