"""Curricula over the number of blocks (Li et al., ICRA 2020,
https://arxiv.org/abs/1912.11032, section IV and SPEC section 6).

A curriculum is a tuple of stages; each stage compiles its own physics with just the
cubes it needs, while every observation keeps `blocks` padded slots, so the network,
its normaliser, alpha and the optimiser states carry from stage to stage.
"""

from __future__ import annotations

import dataclasses

from stackjax.config import EnvConfig, TrainConfig


@dataclasses.dataclass(frozen=True)
class Stage:
    name: str  # e.g. "tower-3"
    env: EnvConfig  # what training collects in
    eval_env: EnvConfig  # what decides when the stage is done


def make_stages(config: TrainConfig) -> tuple[Stage, ...]:
    """sequential: pick-and-place 1 block (after a stage per `air_heights`, whose air
    goals rise at most that high), 2 blocks, then towers of 2..N (with
    `rehearse_previous`, a stage that adds a cube trains on episodes of the previous
    stage's count or its own, and tower 2 on goals of pick-and-place 2 or its own, half
    and half);
    uniform: towers whose episodes draw 1..N active cubes, evaluated on tower N;
    direct: tower N from scratch."""
    n = config.blocks
    env = lambda task, blocks, **kw: EnvConfig(
        task=task, num_blocks=blocks, max_blocks=n, impl=config.impl, physics=config.physics, **kw
    )

    def stage(name, base, **train_only):
        """Evaluation in `base`; training in `base` with `train_only` and the held, pre-grasp
        and placed starts (pick-and-place: at its own share of placed starts)."""
        starts = config.starts
        if base.task == "pick_and_place":
            prob = config.pick_and_place_placed_start_prob
            partial = starts.placed_start_partial and prob > 0
            starts = dataclasses.replace(starts, placed_start_prob=prob, placed_start_partial=partial)
        train_env = dataclasses.replace(base, starts=starts, **train_only)
        return Stage(name, train_env, base)

    if config.curriculum == "direct":
        return (stage(f"tower-{n}", env("tower", n)),)
    if config.curriculum == "uniform":
        return (stage(f"uniform-1..{n}", env("tower", n), min_active_blocks=1),)
    lower = [stage(f"pick_and_place-1-air{h:g}", env("pick_and_place", 1, air_height=h)) for h in config.air_heights]
    stages = [*lower, stage("pick_and_place-1", env("pick_and_place", 1))]

    def add(name, base):
        previous = stages[-1].eval_env
        rehearsal = {}
        if config.rehearse_previous and previous.num_blocks < base.num_blocks:
            rehearsal = {"min_active_blocks": previous.num_blocks}
        elif config.rehearse_previous and previous.task != base.task:
            rehearsal = {"rehearsal_task": previous.task}
        stages.append(stage(name, base, **rehearsal))

    if n >= 2:
        add("pick_and_place-2", env("pick_and_place", 2))
        for k in range(2, n + 1):
            add(f"tower-{k}", env("tower", k))
    return tuple(stages)
