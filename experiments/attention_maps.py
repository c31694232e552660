"""Attention analysis (the paper's Fig. 4): for one successful episode of a tower (or
the episode that placed most blocks, if none succeeded), key frames rendered beside
the policy's N x N attention of the last message-passing round at each frame. Row i
is block i's attention over the blocks; blocks are numbered and coloured as in the
paper (1 green, 2 yellow, 3 blue, 4 pink, 5 red, 6 black).

  python experiments/attention_maps.py --checkpoint checkpoints/tower6 --blocks 6 \
      --out-dir experiments/results/attention

Writes `attention.png` and `attention.json` (frame steps, matrices, the episode's
outcome, card, versions, date and command) under --out-dir. Rendering needs
MUJOCO_GL (egl on a GPU host, osmesa on a CPU).
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import sys

import jax
import matplotlib
import numpy as np

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

from stackjax.cli import exit_with_error, parse_or_exit, require_in_range, require_not_file, require_positive  # noqa: E402
from stackjax.config import MAX_BLOCKS, Impl  # noqa: E402
from stackjax.env import scene  # noqa: E402
from stackjax.evaluate import check_renderer, load_policy, policy_env, render_frames, run_episodes  # noqa: E402
from stackjax.plot import save_figure  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402


@dataclasses.dataclass(frozen=True)
class Args:
    """Draw a ReNN policy's last-round attention at the key frames of one episode."""

    checkpoint: pathlib.Path
    """A run dir, its checkpoints/ or one step of it (a ReNN policy)."""
    blocks: int = 6
    """Tower size of the episode."""
    episodes: int = 16
    """Episodes run in parallel to find a successful one."""
    frames: int = 6
    """Key frames at most: the start, each step that places a block, the end."""
    seed: int = 0
    """Random seed of the episodes."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp."""
    out_dir: pathlib.Path = pathlib.Path("experiments/results/attention")
    """Where the PNG and JSON go."""


def key_frames(placed: np.ndarray, count: int) -> list[int]:
    """Steps [<= count] of one episode worth drawing: the first, each step after which
    another block is placed (placed [T] rises), and the last; evenly thinned."""
    rises = [t + 1 for t in range(len(placed) - 1) if placed[t + 1] > placed[t]]
    steps = sorted({0, *rises, len(placed) - 1})
    if len(steps) > count:
        keep = np.linspace(0, len(steps) - 1, count).round().astype(int)
        steps = [steps[i] for i in keep]
    return steps


def main(argv: list[str] | None = None) -> None:
    args = parse_or_exit(Args, argv, check=check)
    try:
        sac, agent, trained = load_policy(args.checkpoint, args.blocks)
        if sac.config.arch != "renn":
            raise ValueError(f"checkpoint: attention maps need a renn policy; got {sac.config.arch}")
    except ValueError as error:
        exit_with_error(str(error), {"checkpoint", "blocks"})
    env = policy_env(sac, trained, "tower", args.blocks, args.episodes, args.impl)
    try:
        check_renderer(env)
    except ValueError as error:
        exit_with_error(str(error).replace("video:", "MUJOCO_GL:", 1))
    result = run_episodes(env, sac, agent, args.episodes, args.seed, record=True)
    succeeded = np.flatnonzero(result["success"])
    episode = int(succeeded[0]) if succeeded.size else int(np.argmax(result["blocks_placed"]))
    placed = np.asarray(result["placed"][:, episode])  # [T] after each step
    # The observation before step t + 1 is the one after step t: frames show the scene
    # the policy is about to act on, and its attention on it.
    steps = key_frames(np.concatenate([[0], placed[:-1]]), args.frames)
    obs = jax.tree.map(lambda x: x[np.asarray(steps), episode], result["obs"])  # [F, ...]
    attention = np.asarray(sac.attention(agent, obs))[-1, :, : args.blocks, : args.blocks]  # [F, N, N]
    images = render_frames(env, result, episode, steps)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    draw(images, attention, steps, placed, args.out_dir / "attention.png")
    record = {
        "checkpoint": str(args.checkpoint),
        "blocks": args.blocks,
        "episode": episode,
        "success": bool(result["success"][episode]),
        "blocks_placed": int(result["blocks_placed"][episode]),
        "frame_steps": steps,
        "attention_last_round": attention.round(4).tolist(),
        **stamp(),
    }
    (args.out_dir / "attention.json").write_text(json.dumps(record) + "\n")
    print(json.dumps({k: record[k] for k in ("episode", "success", "blocks_placed", "frame_steps")}))


def draw(images, attention: np.ndarray, steps: list[int], placed: np.ndarray, path: pathlib.Path) -> None:
    """Key frames on top, each frame's attention matrix below it."""
    count, n = len(images), attention.shape[-1]
    fig, axes = plt.subplots(2, count, figsize=(2.4 * count, 5), squeeze=False)
    labels = [str(i + 1) for i in range(n)]
    for f in range(count):
        axes[0, f].imshow(images[f])
        axes[0, f].set_title(f"step {steps[f]}", fontsize=8)
        axes[0, f].axis("off")
        ax = axes[1, f]
        ax.imshow(attention[f], vmin=0.0, vmax=1.0, cmap="viridis")
        ax.set_xticks(range(n), labels, fontsize=7)
        ax.set_yticks(range(n), labels, fontsize=7)
        for tick, color in zip(ax.get_xticklabels() + ax.get_yticklabels(), scene.BLOCK_COLORS[:n] * 2, strict=True):
            tick.set_color(color)
    fig.suptitle(f"last-round attention (row: block attending), {int(placed[-1])} of {n} placed at the end", fontsize=9)
    save_figure(fig, path, dpi=110)


def check(args: Args) -> None:
    require_in_range("blocks", args.blocks, 1, MAX_BLOCKS)
    require_positive(args, "episodes", "frames")
    require_not_file("out_dir", args.out_dir)


if __name__ == "__main__":
    main(sys.argv[1:])
