"""Checkpoints of the learner with orbax-checkpoint's `CheckpointManager`.

A checkpoint holds what training needs to go on: the agent (`SACState`: parameters,
the averaged actor evaluation plays, target critics, optimiser states, alpha,
normaliser statistics), the training PRNG
key and host-side progress as JSON (stage, env-step counters, wall-clock, config).
The replay buffer and the envs' states are not saved: a resumed stage starts new
episodes and refills its buffer (at 6 blocks a full buffer is gigabytes, and the
curriculum starts every stage with a fresh one anyway).

Crash safety comes from orbax: a checkpoint is written to a temporary directory and
renamed when complete, so a process killed mid-save leaves no half-written step
(leftovers are cleaned up on the next start). A step that still fails to restore
(truncated or corrupted files, non-finite parameters) is skipped for the one before.

Besides the newest few, every step the trainer marks (where a curriculum stage ended:
the policy that passed it) is kept for good.
"""

from __future__ import annotations

import dataclasses
import pathlib
from collections.abc import Iterable

import jax
import jax.numpy as jnp
import orbax.checkpoint as ocp

from stackjax.agent.sac import SACState, params_finite

LEGACY_FIELD = "eval_actor_params"  # the agent field that checkpoints before 2026-12-19 lack


@dataclasses.dataclass
class _KeepSteps(ocp.checkpoint_managers.PreservationPolicy):
    """Preserves the checkpoints whose step is in `steps` (a set the owner updates)."""

    steps: set[int]

    def should_preserve(self, checkpoints, *, context) -> list[bool]:
        return [checkpoint.step in self.steps for checkpoint in checkpoints]


def saved_steps(directory: pathlib.Path) -> list[int]:
    """The complete checkpoint steps under `directory` (a run's checkpoints/), oldest
    first, from the folder names alone: orbax renames a step to its number once the
    save is complete, so this never opens a save in flight. [] if there is none."""
    directory = pathlib.Path(directory)
    return sorted(int(p.name) for p in directory.iterdir() if p.name.isdigit()) if directory.is_dir() else []


def newest_step(directory: pathlib.Path) -> int | None:
    """The newest complete checkpoint step under `directory` (as `saved_steps`), None if none."""
    return max(saved_steps(directory), default=None)


class Checkpointer:
    """Saves under `directory`, step = env steps so far; keeps the newest `max_to_keep`
    and every step passed to `save` in `keep`.
    `writer`: this process trains (and may clean up after a crashed save)."""

    def __init__(self, directory: pathlib.Path, max_to_keep: int = 3, writer: bool = False):
        self.directory = pathlib.Path(directory).absolute()
        self._kept: set[int] = set()
        keep = ocp.checkpoint_managers.AnyPreservationPolicy(
            [ocp.checkpoint_managers.LatestN(max_to_keep), _KeepSteps(self._kept)]
        )
        # Only the training process cleans up a crashed save's leftovers: a reader
        # (evaluate, a test) must not delete the temporary directory of a save in flight.
        options = ocp.CheckpointManagerOptions(preservation_policy=keep, create=True, cleanup_tmp_directories=writer)
        handlers = {"state": ocp.StandardCheckpointHandler(), "meta": ocp.JsonCheckpointHandler()}
        self._manager = ocp.CheckpointManager(self.directory, options=options, item_handlers=handlers)

    def latest_step(self) -> int | None:
        return self._manager.latest_step()

    def save(self, step: int, agent: SACState, key: jax.Array, meta: dict, keep: Iterable[int] = ()) -> None:
        """Save `step`. The steps in `keep` outlive the rotation from now on; pass the
        run's whole list each time, since a resumed run's Checkpointer knows none."""
        self._kept.update(keep)
        state = {"agent": agent, "key": jax.random.key_data(key)}
        args = ocp.args.Composite(state=ocp.args.StandardSave(state), meta=ocp.args.JsonSave(meta))
        self._manager.save(step, args=args, force=True)
        self._manager.wait_until_finished()

    def restore(self, template: SACState, step: int | None = None) -> tuple[SACState, jax.Array, dict]:
        """(agent, key, meta) of checkpoint `step` (default: the newest), shaped like
        `template`."""
        step = self.latest_step() if step is None else step
        if step is None:
            raise FileNotFoundError(f"no checkpoint in {self.directory}")
        # A checkpoint from before the evaluated actor existed starts it as the live actor.
        fields = {field.name: getattr(template, field.name) for field in dataclasses.fields(template)}
        legacy = LEGACY_FIELD not in self._manager.item_metadata(step)["state"]["agent"]
        if legacy:
            del fields[LEGACY_FIELD]
        abstract = jax.tree.map(
            ocp.utils.to_shape_dtype_struct, {"agent": fields, "key": jax.random.key_data(jax.random.key(0))}
        )
        args = ocp.args.Composite(state=ocp.args.StandardRestore(abstract), meta=ocp.args.JsonRestore())
        restored = self._manager.restore(step, args=args)
        state = restored["state"]
        agent = state["agent"]
        if legacy:
            agent[LEGACY_FIELD] = jax.tree.map(jnp.copy, agent["actor_params"])
        return SACState(**agent), jax.random.wrap_key_data(state["key"]), restored["meta"]

    def restore_newest_readable(self, template: SACState) -> tuple[SACState, jax.Array, dict, list[str]]:
        """(agent, key, meta, problems) of the newest checkpoint that restores with
        finite parameters; `problems` names each newer step skipped and why. Raises
        ValueError naming the directory if none does."""
        problems = []
        for step in sorted(self._manager.all_steps(), reverse=True):
            try:
                agent, key, meta = self.restore(template, step)
            except Exception as error:  # whatever makes a step unreadable, fall back to the previous one
                problems.append(f"step {step} unreadable ({type(error).__name__})")
                continue
            if not bool(params_finite(agent)):
                problems.append(f"step {step} has non-finite parameters")
                continue
            return agent, key, meta, problems
        found = "; ".join(problems) if problems else "no checkpoint"
        raise ValueError(f"resume: no readable checkpoint in {self.directory} ({found})")

    def newest_readable_meta(self) -> dict:
        """The progress record of the newest step whose metadata reads; ValueError if none."""
        for step in sorted(self._manager.all_steps(), reverse=True):
            try:
                return self.restore_meta(step)
            except Exception:  # an unreadable step: try the previous one
                continue
        raise ValueError(f"resume: no readable checkpoint in {self.directory}")

    def restore_meta(self, step: int | None = None) -> dict:
        """The JSON progress record of checkpoint `step` (default: the newest)."""
        step = self.latest_step() if step is None else step
        if step is None:
            raise FileNotFoundError(f"no checkpoint in {self.directory}")
        return self._manager.restore(step, args=ocp.args.Composite(meta=ocp.args.JsonRestore()))["meta"]

    def close(self) -> None:
        self._manager.wait_until_finished()
        self._manager.close()
