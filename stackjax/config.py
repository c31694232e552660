"""Frozen configuration dataclasses.

Every config is immutable and hashable, so it can be closed over or passed as a
static argument under `jax.jit`. Field docstrings become the `--help` text of the
command-line tools (tyro reads them).
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
from typing import Annotated, Literal

import tyro

from stackjax.cli import flag, require_in_range, require_not_file, require_one_of, require_positive, require_probability

Task = Literal["pick_and_place", "tower", "multi_tower", "pyramid"]
Impl = Literal["jax", "warp"]

TASKS: tuple[str, ...] = ("pick_and_place", "tower", "multi_tower", "pyramid")
IMPLS: tuple[str, ...] = ("jax", "warp")
MIN_BLOCKS, MAX_BLOCKS = 1, 9
STEPS_PER_BLOCK = 50  # episode length per active block (SPEC section 1)
BLOCK_HALF = 0.025  # m: half a cube's edge
AIR_HEIGHT = 0.45  # m: pick-and-place's highest air goal above the table (SPEC section 3)
# Fewest blocks each task needs to be what its name says.
TASK_MIN_BLOCKS = {"pick_and_place": 1, "tower": 1, "multi_tower": 3, "pyramid": 3}


@dataclasses.dataclass(frozen=True)
class StartConfig:
    """How training episodes may start closer to a grasp than the free start (HER's
    pick-and-place exploration aid); evaluation always starts free."""

    grasp_start_prob: float = 0.0
    """Share of training episodes that start with a random active cube held in the
    closed fingers (where it lies, unless grasp_start_height lifts it)."""
    grasp_start_height: float = 0.0
    """Held starts lift the cube and hand straight up by U(0, this) m (at most 0.45), so
    that their hindsight goals lie in the air."""
    pregrasp_start_prob: float = 0.0
    """Share of training episodes that start instead with the open fingers around an
    active cube on the table, the grip site at its centre: one close away from held."""
    pregrasp_start_spread: bool = False
    """Pre-grasp starts put the open hand anywhere on the way from that pose to the free
    start, uniformly over its length: straight up from the cube to the free start's
    height, then across to the free start, where the pads hang clear of every cube. The
    hand must then come over the cube and down around it before it closes: the approach
    that free starts with a goal in the air never make (experiments/results/LOG.md,
    thirty-sixth session)."""
    placed_start_prob: float = 0.0
    """Share of training episodes in which every active cube but the one with the highest
    goal starts already at its goal (a tower then stands but for its top cube): one
    placement is asked for, among placed cubes to leave alone. A single cube gives the
    attention nothing to choose from, so this trains it before there are two cubes to
    place. Drawn on its own; a held or pre-grasp start then takes the unplaced cube."""
    placed_start_partial: bool = False
    """Placed starts put a uniform 1..(active cubes - 1) of the cubes with the lowest goals
    at their goals, instead of all but the highest: a tower of 3 then also starts from its
    base alone, so the middle placements are asked for, not only the last. A held or
    pre-grasp start then takes the cube with the lowest goal left."""

    def __post_init__(self):
        prob, pregrasp_prob, height = self.grasp_start_prob, self.pregrasp_start_prob, self.grasp_start_height
        require_probability("grasp_start_prob", prob)
        require_probability("pregrasp_start_prob", pregrasp_prob)
        require_probability("placed_start_prob", self.placed_start_prob)
        if self.placed_start_partial and self.placed_start_prob == 0:
            raise ValueError("placed_start_partial changes the placed starts: set --placed-start-prob above 0 too")
        if prob + pregrasp_prob > 1.0:
            raise ValueError(
                f"grasp_start_prob + --pregrasp-start-prob must be at most 1; got {prob} + {pregrasp_prob}"
            )
        if not 0.0 <= height <= AIR_HEIGHT:
            raise ValueError(f"grasp_start_height must be in [0, {AIR_HEIGHT:g}]; got {height!r}")
        if height > 0 and prob == 0:
            raise ValueError("grasp_start_height lifts the held starts: set --grasp-start-prob above 0 too")
        if self.pregrasp_start_spread and pregrasp_prob == 0:
            raise ValueError("pregrasp_start_spread moves the pre-grasp starts: set --pregrasp-start-prob above 0 too")


@dataclasses.dataclass(frozen=True)
class PhysicsConfig:
    """The simulated scene: one control step is `substeps` physics steps of `timestep`."""

    timestep: float = 0.005
    """Physics timestep in seconds."""
    substeps: int = 8
    """Physics steps per control step (0.005 s x 8 = the original 0.04 s control period)."""
    solver_iterations: int = 4
    """Newton solver iterations per physics step."""
    ls_iterations: int = 8
    """Line-search iterations per solver iteration."""
    impratio: float = 1.0
    """Friction-to-normal impedance ratio. Higher values hold a grasped cube tighter in
    C MuJoCo (creep 4.8 mm/s at 1, 0.65 at 10), but MJX's jax implementation blows up a
    resting tower at 10; see README."""
    block_mass: float = 0.2
    """Mass of one cube in kg (the original's 2 kg needs a far stiffer grip; see README)."""
    block_friction: float = 1.0
    """Sliding friction of the cubes (torsional 0.005, rolling 0.0001)."""
    pad_friction: float = 1.0
    """Sliding friction of the finger pads (torsional 0.05, rolling 0.01); a contact takes
    the larger of its two geoms'. At 1 a lifted cube slips out unless the fingers close
    harder than a gripper command of -0.6. At 2 any closing command holds it, but the pads
    drag the cubes they brush: the scripted expert's 3-pyramid falls from 100 % to 56 %."""
    finger_kp: float = 300.0
    """Position gain of each finger servo in N/m; closing squeezes a cube by up to 2.5 cm."""
    gripper_kp: float = 3000.0
    """Position gain of the Cartesian gripper servos in N/m."""
    contact_timeconst: float = 0.02
    """Time constant in s of the cubes' contacts (their solref[0]; MuJoCo's default is
    0.02): smaller is stiffer, so a cube sinks less into the cube below. A contact with
    the table or a finger pad averages it with their 0.02. At least 2 timesteps."""
    native_ccd: bool = False
    """MuJoCo's native convex collision. Only warp reads it: on, warp sends box-box
    pairs (cube-cube, pad-cube) through its general convex (GJK/EPA) collider; off, through
    a dedicated box-box collider, as C MuJoCo and the jax implementation always do. Off
    halves a resting 6-tower's worst sink under warp on the CPU (0.67 against 1.44 mm;
    benchmarks/results/NOTES.md)."""
    finger_ramp: float = 1.0
    """Half-width of the gripper-action interval, centred on 0, over which both finger
    targets go from closed to open: 1 spreads it over all of [-1, 1]; a small value makes
    the gripper a near open/close switch, as the original's is (ctrl = q + a at kp 30000)."""
    finger_open: float = 0.035
    """How far each finger pad's inner face opens from the centre line (m): the finger
    servos' range is [0, finger_open]. At 0.035 an open gripper clears a 5 cm cube by
    1 cm on each side; coming down 1.5-2.5 cm off the cube's centre along the finger
    axis, a pad shoves the cube aside, and 3 cm off it stops on the cube's top. The
    original's Fetch fingers open to about 0.05 (2.6 cm clear), but there the scripted
    expert, releasing by opening fully, knocks a pyramid's neighbouring cubes (45 % on the
    3-pyramid). Over 0.025, a cube's half-width."""

    finger_neutral: float | None = None
    """Finger target (m from the centre line) at gripper action 0: the action maps the
    closing half of the ramp linearly onto the targets from 0 to this, and the opening
    half onto those from this to finger_open (None: finger_open / 2, one straight line).
    Below 0.025, a cube's half-width, action 0 squeezes a held cube. At finger_open 0.05
    the halfway target is the cube's face, so a policy near 0 drops every held start:
    over 20 steps it kept none of 32 held cubes, against all of them at 0.035, whose
    halfway target 0.0175 squeezes (experiments/results/LOG.md, thirty-third session).
    Closed and open stay."""

    def __post_init__(self):
        require_positive(self, "timestep", "substeps", "solver_iterations", "ls_iterations", "impratio")
        require_positive(self, "block_mass", "block_friction", "pad_friction", "finger_kp", "gripper_kp", "finger_ramp")
        if not self.contact_timeconst >= 2 * self.timestep:  # MuJoCo would quietly raise it to that
            least = f"2 x timestep = {2 * self.timestep:g} s"
            raise ValueError(f"contact_timeconst must be at least {least}; got {self.contact_timeconst!r}")
        if not self.finger_ramp <= 1.0:
            raise ValueError(f"finger_ramp must be in (0, 1]; got {self.finger_ramp!r}")
        if not self.finger_open > BLOCK_HALF:
            raise ValueError(
                f"finger_open must be over a cube's half-width, {BLOCK_HALF:g} m; got {self.finger_open!r}"
            )
        if self.finger_neutral is not None and not 0.0 < self.finger_neutral < self.finger_open:
            raise ValueError(
                f"finger_neutral must be in (0, finger_open = {self.finger_open:g}); got {self.finger_neutral!r}"
            )

    @property
    def control_dt(self) -> float:
        return self.timestep * self.substeps

    def as_flags(self) -> list[str]:
        """The command-line flags that rebuild this scene: one per non-default field."""
        default = PhysicsConfig()
        changed = [f.name for f in dataclasses.fields(self) if getattr(self, f.name) != getattr(default, f.name)]
        return [arg for name in changed for arg in (flag(name), str(getattr(self, name)))]


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """The block-stacking task and the scene it runs in."""

    task: Task = "tower"
    """Goal distribution: pick_and_place, tower, multi_tower or pyramid."""
    num_blocks: int = 2
    """Cubes in the compiled scene (1-9); episodes use up to this many."""
    max_blocks: int | None = None
    """Block slots in the padded observation (None: num_blocks); lets one network and
    one replay buffer serve every curriculum stage."""
    min_active_blocks: int | None = None
    """If set, each episode draws its number of active cubes uniformly from
    [min_active_blocks, num_blocks] and parks the rest off the table (uniform curriculum)."""
    rehearsal_task: Task | None = None
    """If set, half the episodes draw their goals and cubes' starts from this task instead
    (a curriculum stage rehearsing the previous stage's task with as many cubes)."""
    impl: Impl = "jax"
    """MJX implementation: jax (CPU and GPU) or warp (GPU, needs the mujoco-mjx[warp] extra)."""
    starts: StartConfig = StartConfig()
    """Held, pre-grasp and placed starts (none: every episode starts free)."""
    air_height: float = AIR_HEIGHT
    """Pick-and-place: the highest an air goal is lifted above the table, in m (the
    original's 0.45; lower values make a curriculum over the lift)."""
    physics: PhysicsConfig = PhysicsConfig()
    """Physics parameters of the scene."""

    def __post_init__(self):
        require_one_of("task", self.task, TASKS)
        if not 0.0 < self.air_height <= AIR_HEIGHT:
            raise ValueError(f"air_height must be in (0, {AIR_HEIGHT:g}]; got {self.air_height!r}")
        require_one_of("impl", self.impl, IMPLS)
        require_in_range("num_blocks", self.num_blocks, MIN_BLOCKS, MAX_BLOCKS)
        require_in_range("max_blocks", self.padded_blocks, self.num_blocks, MAX_BLOCKS)
        require_in_range("min_active_blocks", self.fewest_active, 1, self.num_blocks)
        if self.rehearsal_task is not None:
            require_one_of("rehearsal_task", self.rehearsal_task, TASKS)
        # of task and rehearsal_task, the one that needs more blocks (task on a tie)
        task = max((t for t in (self.task, self.rehearsal_task) if t is not None), key=TASK_MIN_BLOCKS.get)
        need = TASK_MIN_BLOCKS[task]
        if self.fewest_active < need:
            raise ValueError(
                f"task {task} needs at least {need} blocks per episode; "
                f"got {self.fewest_active} (allowed: {need}-{MAX_BLOCKS})"
            )

    @property
    def padded_blocks(self) -> int:
        """K, the static number of block slots in every observation."""
        return self.num_blocks if self.max_blocks is None else self.max_blocks

    @property
    def fewest_active(self) -> int:
        return self.num_blocks if self.min_active_blocks is None else self.min_active_blocks

    @property
    def max_episode_steps(self) -> int:
        """Control steps of an episode with every cube active."""
        return STEPS_PER_BLOCK * self.num_blocks


def parse_case(case: str) -> tuple[str, int]:
    """(task, blocks) of a TASK:BLOCKS pair such as tower:6, checked as an EnvConfig;
    ValueError naming the `cases` flag otherwise."""
    task, _, blocks = case.partition(":")
    try:
        if not blocks.isdigit():
            raise ValueError("BLOCKS must be a number")
        EnvConfig(task=task, num_blocks=int(blocks))
    except ValueError as error:
        raise ValueError(f"cases takes TASK:BLOCKS pairs such as tower:6; {case!r}: {error}") from None
    return task, int(blocks)


def parse_cases(cases: tuple[str, ...]) -> list[tuple[str, int]]:
    """(task, blocks) of each TASK:BLOCKS pair, checked by `parse_case`."""
    return [parse_case(case) for case in cases]


Arch = Literal["renn", "mlp"]
ARCHS: tuple[str, ...] = ("renn", "mlp")


@dataclasses.dataclass(frozen=True)
class AgentConfig:
    """Goal-conditioned SAC with a ReNN (attention GNN) or MLP actor and twin critics."""

    arch: Arch = "renn"
    """Network architecture: renn (attention graph network) or mlp (the paper's baseline)."""
    mp_rounds: int = 3
    """ReNN message-passing rounds, each with its own weights (the paper's ablation: 1)."""
    embed_size: int = 64
    """ReNN node embedding width."""
    head_size: int = 64
    """Width of the 3 hidden layers of the ReNN readout head."""
    mlp_size: int = 256
    """Width of the 4 hidden layers of the MLP baseline."""
    learning_rate: float = 3e-4
    """Adam learning rate of actor and critics. Tower 6 passed at 1e-4 (resumed at 21.24M)
    where 3e-4 kept its evaluations swinging between 0 and 40 % (experiments/results/LOG.md,
    thirtieth session); the earlier stages trained at 3e-4."""
    alpha_learning_rate: float = 1e-3
    """Adam learning rate of the entropy temperature."""
    init_alpha: float = 1.0
    """Initial entropy temperature."""
    target_entropy: float = -4.0
    """Target policy entropy of the automatic temperature tuning (-|A| = -4)."""
    discount: float = 0.98
    """Discount factor."""
    tau: float = 0.001
    """Polyak averaging rate of the target critics (the authors' code: 0.001)."""
    eval_actor_tau: float = 1.0
    """Polyak rate, per update, of the averaged actor that evaluation plays (1: the live
    actor; 0.001 averages over about 1,000 updates). Collection always samples the live
    actor; the rate may change on --resume."""
    random_action_prob: float = 0.1
    """Probability of a uniform random action while collecting (epsilon exploration)."""
    log_std_min: float = -20.0
    """Lower clamp of the policy's log standard deviation."""
    log_std_max: float = 2.0
    """Upper clamp of the policy's log standard deviation."""
    obs_clip: float = 5.0
    """Normalised inputs are clipped to +-obs_clip."""

    def __post_init__(self):
        require_one_of("arch", self.arch, ARCHS)
        require_positive(self, "mp_rounds", "embed_size", "head_size", "mlp_size", "learning_rate")
        require_positive(self, "alpha_learning_rate", "init_alpha", "tau", "eval_actor_tau", "obs_clip")
        if not 0.0 <= self.discount < 1.0:
            raise ValueError(f"discount must be in [0, 1); got {self.discount!r}")
        require_probability("random_action_prob", self.random_action_prob)
        for name in ("tau", "eval_actor_tau"):
            if not getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in (0, 1]; got {getattr(self, name)!r}")


@dataclasses.dataclass(frozen=True)
class BufferConfig:
    """The device-resident hindsight replay buffer."""

    capacity: int = 1_000_000
    """Transitions the buffer holds (rounded down to whole episodes per env)."""
    her_ratio: float = 0.8
    """Fraction of sampled transitions whose goal is relabelled ("future" strategy)."""
    relabel_moved_only: bool = False
    """Relabel a transition only if some block moves (1 cm or more) between its step and
    the future step whose positions become the goal: goals from a still scene are met
    from the start and reward only keeping the gripper away (SPEC section 9's pitfall)."""
    relabel_on_table_only: bool = False
    """Relabel a transition only if every active cube of its future step lies over the
    table top: a cube knocked off the table (out of the gripper's reach) never becomes a
    goal that the knock meets, and its episode keeps the desired goal the knock lost.
    Knocked-off cubes are the largest failure of stage 2 (experiments/results/LOG.md,
    2026-12-17, fifteenth session)."""
    distractor_prob: float = 0.0
    """Fraction of sampled transitions, of episodes with fewer active cubes than the
    stage's scene, that get a hindsight distractor: one more cube at rest at its own
    goal on the table, clear of every cube, goal and the gripper, in their observations
    (the episode would have gone the same beside it). It shows a policy that a placed
    cube changes nothing: without it, the stage-1 policy drops a held cube as soon as a
    second cube appears (experiments/results/LOG.md, 2026-12-17)."""
    distractor_air_prob: float = 0.0
    """Of the hindsight distractors beside goals that all rest on the table, while some
    cube is not yet at its goal, the share whose goal is up in the air (by
    U(0.05, 0.45) m, over another clear table point), unmet, instead of where the cube
    rests. It shows the order that pick-and-place with 2 cubes needs: place the cube with
    the table goal first, then lift the other. Without it, free starts with a goal more
    than 5 cm up never place the table cube first (experiments/results/LOG.md,
    2026-12-17, twelfth session); added after the placement too, it lost the lift
    (thirteenth session)."""

    def __post_init__(self):
        require_positive(self, "capacity")
        require_probability("her_ratio", self.her_ratio)
        require_probability("distractor_prob", self.distractor_prob)
        require_probability("distractor_air_prob", self.distractor_air_prob)
        if self.distractor_air_prob > 0 and self.distractor_prob == 0:
            raise ValueError("distractor_air_prob: needs --distractor-prob above 0, which adds the distractors")


@dataclasses.dataclass(frozen=True)
class OpeningConfig:
    """Other sizes for a run's first env steps, before it goes on at its own: many envs and
    large batches while the policy learns the table goals and finds the cube. These sizes
    have lifted the cube of stage 1 in one seed of four; the goals in the air of stage 2
    came only once the run went on at 256 envs x 16 updates of 256
    (experiments/results/LOG.md, forty-third and forty-fifth sessions)."""

    steps: int = 0
    """Env steps, counted over the whole run, trained at these sizes (0: no opening); the
    run then goes on at --num-envs, --batch-size, --updates-per-step and --capacity, with
    a new buffer."""
    num_envs: int = 1024
    """Parallel environments of the opening."""
    batch_size: int = 4096
    """SGD batch size of the opening."""
    updates_per_step: int = 16
    """SGD updates per vectorised env step of the opening."""
    capacity: int = 2_000_000
    """Transitions the opening's replay buffer holds."""

    def __post_init__(self):
        require_in_range("opening.steps", self.steps, 0, math.inf)
        for name in ("num_envs", "batch_size", "updates_per_step", "capacity"):
            require_in_range(f"opening.{name}", getattr(self, name), 1, math.inf)


Curriculum = Literal["sequential", "uniform", "direct"]
CURRICULA: tuple[str, ...] = ("sequential", "uniform", "direct")
Preset = Literal["gpu", "cpu", "smoke"]


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """Train a ReNN (or MLP) SAC agent with hindsight relabelling to stack blocks.

    The defaults shown are those of the device found (`stackjax.train.PRESETS`);
    --preset picks another set, and explicit flags override either."""

    blocks: int = 6
    """Blocks of the final tower (1-9); also the padded block slots of every stage."""
    curriculum: Curriculum = "sequential"
    """sequential: pick-and-place 1, 2 blocks, then towers of 2..blocks, advancing on
    evaluation success; uniform: each episode draws 1..blocks active cubes; direct:
    tower of `blocks` from scratch."""
    num_envs: int = 256
    """Parallel environments."""
    batch_size: int = 256
    """SGD batch size."""
    updates_per_step: int = 16
    """SGD updates per vectorised env step."""
    total_steps: int = 100_000_000
    """Budget in env steps over all stages (one vectorised step of E envs counts E)."""
    chunk_steps: int = 50
    """Vectorised env steps per compiled training chunk; the host logs between chunks."""
    seed: int = 0
    """Random seed."""
    devices: int | None = None
    """Devices to split the envs and each batch over, data-parallel (None: every
    visible device); num_envs and batch_size must be multiples of it."""
    run_dir: pathlib.Path | None = None
    """Where checkpoints, metrics.jsonl and TensorBoard logs go
    (None: runs/<curriculum>-<arch>-blocks<N>-seed<S>)."""
    resume: bool = False
    """Continue from the latest checkpoint in --run-dir."""
    resume_new_physics: bool = False
    """With --resume, let the physics flags differ from the checkpoint's: the policy goes
    on training in the changed scene (e.g. --finger-open), which the run's config and
    checkpoints then record; the log names what changed."""
    max_minutes: float | None = None
    """Stop this process after this many minutes of wall-clock, saving a checkpoint after
    the running chunk and its evaluation if one is due (a time-boxed or preemptible
    segment); continue with --resume."""
    eval_every: int = 200_000
    """Env steps between evaluations (and checkpoints) within a stage, rounded up to whole
    chunks."""
    eval_episodes: int = 256
    """Episodes per evaluation, run in parallel with the deterministic policy (64 passed
    tower 4 on a high draw: experiments/results/LOG.md, twenty-third session)."""
    advance_threshold: float = 0.8
    """Evaluation success that moves the sequential curriculum to its next stage (and
    ends training in the final stage, with --stop-at-threshold)."""
    air_heights: tuple[float, ...] = ()
    """Sequential curriculum: extra pick-and-place stages before the first, one per value,
    whose air goals rise at most that high (m, increasing, below 0.45), e.g. 0.1 0.25."""
    advance_patience: int | None = None
    """Also end a stage that is not the last once this many evaluations in a row have
    not beaten its best success by 0.05: the paper switched stages by hand "when the
    policy begins to converge" (None: only --advance-threshold ends a stage)."""
    rehearse_previous: bool = True
    """Sequential curriculum: every stage also trains on episodes of the previous stage,
    so the old skill is rehearsed while the new one is learnt: a stage that adds a cube
    draws each episode's count uniformly from the two, and tower 2 (as many cubes as
    pick-and-place 2) draws half its episodes' goals from pick-and-place. Evaluation
    keeps the stage's own task and count. The direct and uniform curricula have one
    stage and ignore it."""
    critic_warmup_steps: int = 0
    """Env steps at the start of every stage after the first in which only the critics
    learn: the actor and the entropy temperature keep the previous stage's weights while
    the critics learn the new stage's scenes (0: off). Against a new stage's untrained
    critic rewriting the previous stage's policy."""
    stop_at_threshold: bool = True
    """Stop when the final stage's evaluation success reaches --advance-threshold."""
    impl: Impl = "jax"
    """MJX implementation: jax or warp. The gpu preset takes warp where the warp extra is
    installed (`pip install 'stackjax[warp]'`), several times faster at equal fidelity."""
    progress: bool = True
    """Show a progress bar."""
    preset: Preset | None = None
    """Defaults to start from: gpu, cpu or smoke (a CPU run of a few minutes); None: the
    device's own."""
    # The recipe that trained checkpoints/tower4 (experiments/results/LOG.md, README
    # "Training"): its starts, hindsight distractors, table-only relabelling, 5 cm fingers and
    # averaged actor differ from the defaults of the env, buffer and agent on their own.
    agent: Annotated[AgentConfig, tyro.conf.OmitArgPrefixes] = AgentConfig(eval_actor_tau=0.001)
    """The agent."""
    starts: Annotated[StartConfig, tyro.conf.OmitArgPrefixes] = StartConfig(
        grasp_start_prob=0.5, grasp_start_height=0.45, placed_start_prob=0.5
    )
    """Held, pre-grasp and placed starts of every stage's training episodes."""
    pick_and_place_placed_start_prob: float = 1.0
    """--placed-start-prob of the pick-and-place stages instead (the towers keep theirs):
    pick-and-place 2 learnt at 1.0 where 0.5 did not, and tower 3 at 0.5 where 1.0, which
    never starts an episode from the table, did not (experiments/results/LOG.md, the eighth
    and forty-sixth sessions). One cube has nothing to place, so pick-and-place 1 is
    the same at any value."""
    physics: Annotated[PhysicsConfig, tyro.conf.OmitArgPrefixes] = PhysicsConfig(finger_open=0.05)
    """The simulated scene of every stage (evaluation of the checkpoints uses it too)."""
    buffer: Annotated[BufferConfig, tyro.conf.OmitArgPrefixes] = BufferConfig(
        capacity=500_000, relabel_on_table_only=True, distractor_prob=0.5, distractor_air_prob=0.2
    )
    """The replay buffer."""
    opening: OpeningConfig = OpeningConfig()
    """The sizes of the run's first env steps (--opening.steps)."""

    @property
    def has_one_stage(self) -> bool:
        """Direct and uniform curricula, and the sequential one to 1 block without
        air_heights, train a single stage: nothing switches stages."""
        return self.curriculum != "sequential" or (self.blocks == 1 and not self.air_heights)

    def regime_at(self, env_steps: int) -> TrainConfig:
        """The config that trains at `env_steps` of the run: before --opening.steps, this
        one at the opening's sizes (and without an opening); after, this one."""
        opening = self.opening
        if env_steps >= opening.steps:
            return self
        return dataclasses.replace(
            self,
            num_envs=opening.num_envs,
            batch_size=opening.batch_size,
            updates_per_step=opening.updates_per_step,
            buffer=dataclasses.replace(self.buffer, capacity=opening.capacity),
            opening=OpeningConfig(),
        )

    def __post_init__(self):
        require_in_range("blocks", self.blocks, MIN_BLOCKS, MAX_BLOCKS)
        require_one_of("curriculum", self.curriculum, CURRICULA)
        require_one_of("impl", self.impl, IMPLS)
        require_positive(self, "num_envs", "batch_size", "updates_per_step", "total_steps", "chunk_steps")
        require_positive(self, "eval_every", "eval_episodes")
        if self.max_minutes is not None:
            require_positive(self, "max_minutes")
        if self.resume_new_physics and not self.resume:
            raise ValueError("resume_new_physics: only a resumed run (--resume) has a checkpoint's physics to change")
        if self.devices is not None:
            require_positive(self, "devices")
        if self.advance_patience is not None:
            require_positive(self, "advance_patience")
            if self.has_one_stage:
                raise ValueError("advance_patience: this curriculum has one stage, which only --advance-threshold ends")
        heights = self.air_heights
        if heights and self.curriculum != "sequential":
            raise ValueError(
                f"air_heights: only the sequential curriculum has pick-and-place stages; got {self.curriculum}"
            )
        if self.critic_warmup_steps and self.has_one_stage:
            raise ValueError(
                "critic_warmup_steps: only the sequential curriculum switches stages (to more than 1 block, or"
                f" with air_heights); got {self.curriculum} to {self.blocks}"
            )
        if any(not 0.0 < h < AIR_HEIGHT for h in heights) or list(heights) != sorted(set(heights)):
            raise ValueError(f"air_heights must increase within (0, {AIR_HEIGHT:g}); got {' '.join(map(str, heights))}")
        require_probability("advance_threshold", self.advance_threshold)
        require_probability("pick_and_place_placed_start_prob", self.pick_and_place_placed_start_prob)
        require_in_range("critic_warmup_steps", self.critic_warmup_steps, 0, math.inf)
        require_not_file("run_dir", self.run_dir)
        sizes = [("capacity", self.num_envs, self.buffer.capacity)]
        if self.opening.steps:
            sizes.append(("opening.capacity", self.opening.num_envs, self.opening.capacity))
        for name, num_envs, capacity in sizes:
            longest = 2 * num_envs * STEPS_PER_BLOCK * self.blocks
            if capacity < longest:
                raise ValueError(
                    f"{name} must hold two {self.blocks}-block episodes per env: >= {longest}; got {capacity}"
                )
