"""Stage 2's free play of one policy under its trained physics and with the fingers
opening wider (`--finger-open`), the policy unchanged (it never saw a finger reading past
its trained opening): success and the frozen failures of `two_cube_probe`.

  python experiments/results/stall_cpu_2026-12-18/wider_fingers.py CHECKPOINT --finger-open 0.035 0.05 --out FILE
"""

import dataclasses
import json
import pathlib
import sys

import tyro

sys.path.insert(0, str(pathlib.Path(__file__).parents[2]))  # experiments/, for two_cube_probe
import two_cube_probe  # noqa: E402

from stackjax.env.stack import StackEnv  # noqa: E402
from stackjax.evaluate import load_policy, policy_env, run_episodes, summarize  # noqa: E402
from stackjax.provenance import stamp  # noqa: E402


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: tyro.conf.Positional[pathlib.Path]
    finger_open: tuple[float, ...] = (0.035, 0.05)
    episodes: int = 256
    seed: int = 1
    out: pathlib.Path | None = None


def main(args: Args) -> None:
    sac, agent, trained = load_policy(args.checkpoint, 2)
    rows = []
    for finger_open in args.finger_open:
        env = policy_env(sac, trained, "pick_and_place", 2, args.episodes)
        physics = dataclasses.replace(env.config.physics, finger_open=finger_open)
        env = StackEnv(dataclasses.replace(env.config, physics=physics), args.episodes)
        free = run_episodes(env, sac, agent, args.episodes, args.seed, record=True)
        actions = two_cube_probe.policy_actions(sac, agent, free)
        frozen = two_cube_probe.frozen_failures(free, actions, env.mj_model.actuator_ctrlrange)
        rows.append({"finger_open": finger_open, **summarize(free), "frozen": frozen})
        print(json.dumps(rows[-1]), flush=True)
    if args.out is not None:
        args.out.write_text(json.dumps({"policy": str(args.checkpoint), "rows": rows, **stamp()}, indent=1) + "\n")


if __name__ == "__main__":
    main(tyro.cli(Args))
