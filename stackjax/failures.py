"""Why a stacking episode failed: the failure modes of Li et al., ICRA 2020
(https://arxiv.org/abs/1912.11032, appendix), told apart from the blocks' positions
after every step of an evaluation episode (`make_evaluator(..., record=True)`).

Each failed episode gets the first mode that fits, in this order:
- `off_table_after_stacking`: every block was placed at some step, and later a block
  left the table;
- `off_table_during_stacking`: a block left the table before the tower was ever complete;
- `no_time_after_topple`: the number of placed blocks fell by `TOPPLE_DROP` or more within
  `TOPPLE_STEPS` steps (the tower came down), and the episode ended below its best;
- `oscillation_without_progress`: no fall and no topple; the placed count rose and fell
  `OSCILLATION_CHANGES` times or more in the episode's second half without completing;

and two modes of ours, which the appendix does not name but which hold most of the
remaining failures of a policy one or two blocks above its training (the tower-4 policy
on tower 6, `experiments/results/LOG.md`, twenty-seventh session):
- `still_stacking_at_end`: the episode reached its best count first in its second half
  and ended there: it was still building when time ran out;
- `stalled`: the placed count did not change in the second half: the policy stopped
  short of the goal (e.g. the gripper parked at a bound of its reach);
- `other`: none of these (e.g. a block knocked off the top late, without a topple).
"""

from __future__ import annotations

import numpy as np

from stackjax.env import scene

MODES = (
    "off_table_after_stacking",
    "off_table_during_stacking",
    "no_time_after_topple",
    "oscillation_without_progress",
    "still_stacking_at_end",
    "stalled",
    "other",
)
TOPPLE_DROP = 2  # placed blocks lost at once
TOPPLE_STEPS = 5  # ... within this many steps
OSCILLATION_CHANGES = 4  # ups and downs of the placed count in the second half


def classify(block_pos: np.ndarray, placed: np.ndarray, mask: np.ndarray) -> str:
    """The failure mode (one of MODES) of one failed episode, from its block positions
    after each step [T, K, 3], blocks placed after each step [T] and active slots [K]."""
    n = int(mask.sum())
    fell = np.asarray(scene.off_table(block_pos, mask))  # [T]
    complete = placed >= n  # [T]
    if fell.any():
        first_fall = int(np.argmax(fell))
        return "off_table_after_stacking" if complete[:first_fall].any() else "off_table_during_stacking"
    best_before = np.maximum.accumulate(placed)  # [T]
    window_best = np.array([placed[max(0, t - TOPPLE_STEPS) : t + 1].max() for t in range(len(placed))])
    if np.any(window_best - placed >= TOPPLE_DROP) and placed[-1] < best_before[-1]:
        return "no_time_after_topple"
    half = len(placed) // 2
    changes = np.count_nonzero(np.diff(placed[half:]))  # ups and downs in the second half
    if changes >= OSCILLATION_CHANGES:
        return "oscillation_without_progress"
    best_first_reached = int(np.argmax(placed == placed.max()))
    if best_first_reached >= half and placed[-1] == placed.max():
        return "still_stacking_at_end"
    if changes == 0:
        return "stalled"
    return "other"


def episode_modes(result: dict) -> list[str]:
    """The outcome of every episode [E] of an evaluator's output recorded with
    `record=True`: "success" or its failure mode."""
    block_pos = np.asarray(result["block_pos"])  # [T, E, K, 3]
    placed = np.asarray(result["placed"])  # [T, E]
    masks, success = np.asarray(result["masks"]), np.asarray(result["success"])
    return [
        "success" if success[e] else classify(block_pos[:, e], placed[:, e], masks[e]) for e in range(success.shape[0])
    ]


def count_modes(modes: list[str]) -> dict[str, int]:
    """Counts of every mode (and "success") in episode outcomes (`episode_modes`)."""
    counts = dict.fromkeys(("success", *MODES), 0)
    for mode in modes:
        counts[mode] += 1
    return counts


def failure_modes(result: dict) -> dict[str, int]:
    """Counts of every mode (and "success") over the episodes of an evaluator's output
    recorded with `record=True`."""
    return count_modes(episode_modes(result))
