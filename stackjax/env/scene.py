"""The MuJoCo scene: the gripper and table of `xmls/gripper_table.xml` plus N cubes.

Layout of the state vectors (N cubes):
  qpos = [gripper xyz (3), finger left, finger right, N x (cube xyz, cube quat wxyz)]
  qvel = [gripper xyz (3), finger left, finger right, N x (cube lin vel world, ang vel local)]
  ctrl = [gripper xyz target (3), finger left target, finger right target]
"""

from __future__ import annotations

import pathlib

import mujoco
import numpy as np

from stackjax.config import BLOCK_HALF, PhysicsConfig

XML_PATH = pathlib.Path(__file__).parent / "xmls" / "gripper_table.xml"

TABLE_HALF = (0.25, 0.35)  # drawn table top half-size (m), centred on the origin
GRIPPER_START = (0.0, 0.0, 0.15)  # grip site at reset, 15 cm over the table
SPAWN_RANGE = 0.15  # cubes and goals lie within +-SPAWN_RANGE of the gripper's start xy
PARK_X = 1.0  # inactive cubes rest in a row at x >= PARK_X, out of the gripper's reach
PARK_SPACING = 0.1

ROBOT_QPOS = 5  # gripper xyz + two fingers
BLOCK_QPOS, BLOCK_QVEL = 7, 6
BLOCK_COLORS = (  # the paper's colours for blocks 1-6, then three more
    (0.1, 0.7, 0.2),  # green
    (0.95, 0.85, 0.1),  # yellow
    (0.15, 0.35, 0.9),  # blue
    (0.95, 0.5, 0.7),  # pink
    (0.85, 0.1, 0.1),  # red
    (0.1, 0.1, 0.1),  # black
    (0.6, 0.3, 0.9),  # purple
    (0.95, 0.55, 0.1),  # orange
    (0.2, 0.8, 0.8),  # cyan
)


def off_table(pos, mask):
    """[...] whether any active cube of positions [..., K, >=2] (mask [..., K]) lies
    outside the table top's footprint in the plane, out of the gripper's reach: numpy or
    JAX arrays alike (`abs`, comparisons and `.any` only)."""
    outside = (abs(pos[..., 0]) > TABLE_HALF[0]) | (abs(pos[..., 1]) > TABLE_HALF[1])  # [..., K]
    return (outside & mask).any(axis=-1)


def build_mj_model(num_blocks: int, physics: PhysicsConfig) -> mujoco.MjModel:
    """Compile the scene with `num_blocks` free cubes and the given physics settings."""
    spec = mujoco.MjSpec.from_file(str(XML_PATH))
    spec.option.timestep = physics.timestep
    spec.option.iterations = physics.solver_iterations
    spec.option.ls_iterations = physics.ls_iterations
    spec.option.impratio = physics.impratio
    if not physics.native_ccd:
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_NATIVECCD
    for i in range(num_blocks):
        body = spec.worldbody.add_body(name=f"block{i}", pos=parked_position(i))
        body.add_freejoint(name=f"block{i}")
        body.add_geom(
            name=f"block{i}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[BLOCK_HALF] * 3,
            mass=physics.block_mass,
            friction=[physics.block_friction, 0.005, 0.0001],
            solref=[physics.contact_timeconst, 1.0],  # critically damped
            condim=3,
            contype=2,
            conaffinity=7,
            rgba=[*BLOCK_COLORS[i], 1.0],
        )
        goal_site = spec.worldbody.add_site(name=f"goal{i}", pos=parked_position(i))
        goal_site.type = mujoco.mjtGeom.mjGEOM_BOX
        goal_site.size = [BLOCK_HALF] * 3
        goal_site.rgba = [*BLOCK_COLORS[i], 0.3]
    for pad in ("pad_left", "pad_right"):
        spec.geom(pad).friction[0] = physics.pad_friction
    for finger in ("finger_left", "finger_right"):
        spec.actuator(finger).ctrlrange = [0.0, physics.finger_open]
    model = spec.compile()
    for name in ("grip_x", "grip_y", "grip_z"):
        _set_position_gain(model, name, physics.gripper_kp)
    for name in ("finger_left", "finger_right"):
        _set_position_gain(model, name, physics.finger_kp)
    return model


def parked_position(i: int) -> tuple[float, float, float]:
    """Where inactive cube i rests: on the table plane, far outside the workspace."""
    return (PARK_X + PARK_SPACING * i, 0.0, BLOCK_HALF)


def tower_positions(num_blocks: int, xy: tuple[float, float]) -> np.ndarray:
    """Centres [N, 3] of N upright cubes stacked at `xy`, each resting on the one below."""
    return np.array([[*xy, BLOCK_HALF * (2 * i + 1)] for i in range(num_blocks)], np.float32)


def parked_positions(num_blocks: int) -> np.ndarray:
    return np.array([parked_position(i) for i in range(num_blocks)], np.float32)  # [N, 3]


def _set_position_gain(model: mujoco.MjModel, actuator: str, kp: float) -> None:
    """A position servo is force = kp * (ctrl - q): gain kp, bias -kp on q."""
    i = model.actuator(actuator).id
    model.actuator_gainprm[i, 0] = kp
    model.actuator_biasprm[i, 1] = -kp


def max_contacts(num_blocks: int) -> int:
    """Contacts one world may hold at once, for sizing the warp implementation's pool:
    4 per cube on the table, 4 per touching cube pair (about one per cube in a tower
    or pyramid, with margin), 8 per finger pad and 4 per pad on the table."""
    return 8 * num_blocks + 24


def max_constraint_rows(num_blocks: int) -> int:
    """Constraint rows of one world: a pyramidal-cone contact of condim 3 takes 4 rows,
    a pad contact (condim 4) 6, plus the finger joint limits."""
    return 4 * max_contacts(num_blocks) + 2 * 16 + 4
