"""The hindsight replay buffer on synthetic episodes (no MJX).

Every observation encodes where it came from: block slot k of env e in episode n at
step t sits at (100 e + 10 k, n, t), the robot features carry (e, n, t) and so does the
action. A sampled goal therefore tells which episode and step it was achieved at.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from stackjax import her
from stackjax.config import AIR_HEIGHT, BufferConfig
from stackjax.env.goals import centre_box
from stackjax.env.reward import DELTA, compute_reward
from stackjax.env.scene import BLOCK_HALF
from stackjax.env.stack import Observation, resting_block_features
from stackjax.her import (
    DISTRACTOR_CLEARANCE,
    BufferState,
    Transition,
    add_distractor,
    bytes_per_transition,
    describe_batch,
    make_her_buffer,
)

K = 3  # block slots, two of them active
MASKS = np.array([[True, True, False], [True, False, True]])  # env e uses MASKS[e % 2]


# -- synthetic episodes ----------------------------------------------------------------


def encode_obs(e, n, t):
    """Observation arrays of env(s) e, episode(s) n, step(s) t (numpy, broadcast)."""
    e, n, t = (np.asarray(x, np.float32) for x in (e, n, t))
    ks = np.arange(K, dtype=np.float32)
    blocks = np.zeros(e.shape + (K, 15), np.float32)
    blocks[..., 0] = 100 * e[..., None] + 10 * ks
    blocks[..., 1] = n[..., None]
    blocks[..., 2] = t[..., None]
    blocks[..., 3:] = t[..., None, None] + 0.5  # every feature is checked, not only xyz
    # Inactive slots are deliberately not zero, so a goal read from them would show.
    robot = np.zeros(e.shape + (10,), np.float32)
    robot[..., 0] = 100 * e + 50 * (t % 2)  # on top of block 0 at even t, far at odd t
    robot[..., 1] = n
    robot[..., 2] = t
    robot[..., 3], robot[..., 4], robot[..., 5] = e, n, t
    mask = MASKS[e.astype(int) % 2]
    goal = np.where(mask[..., None], blocks[..., :3] + np.array([5.0, 0.0, 0.0], np.float32), 0.0)
    goal[..., 2] = np.where(mask, -1.0, 0.0)  # desired goals have z = -1, achieved ones z >= 1
    action = np.stack([e, n, t, np.full_like(e, 0.5)], -1)
    return robot, blocks, goal.astype(np.float32), mask, action


def as_obs(robot, blocks, goal, mask):
    return Observation(
        robot=jnp.asarray(robot), blocks=jnp.asarray(blocks), goal=jnp.asarray(goal), mask=jnp.asarray(mask)
    )


def make_stream(lengths, num_steps):
    """Lockstep steps of len(lengths) envs; env e plays episodes of lengths[e][n % len]
    back to back. Returns the stacked add() arguments [S, E, ...] and, per env, the
    lengths of its episodes completed after each step."""
    num_envs = len(lengths)
    ep, t = [0] * num_envs, [0] * num_envs
    steps, completed = [], [[] for _ in range(num_envs)]
    history = []
    for _ in range(num_steps):
        e_idx, n_idx, t_idx = np.arange(num_envs), np.array(ep), np.array(t)
        truncated = np.array([t[e] + 1 == lengths[e][ep[e] % len(lengths[e])] for e in range(num_envs)])
        robot, blocks, goal, mask, action = encode_obs(e_idx, n_idx, t_idx)
        next_robot, next_blocks, _, _, _ = encode_obs(e_idx, n_idx, t_idx + 1)  # the final obs at truncation
        steps.append((robot, blocks, goal, mask, action, next_robot, next_blocks, truncated))
        for e in range(num_envs):
            if truncated[e]:
                completed[e].append(t[e] + 1)
                ep[e], t[e] = ep[e] + 1, 0
            else:
                t[e] += 1
        history.append([list(c) for c in completed])
    stacked = [np.stack(x) for x in zip(*steps, strict=True)]
    return stacked, history


def step_args(stacked, s=slice(None)):
    robot, blocks, goal, mask, action, next_robot, next_blocks, truncated = (x[s] for x in stacked)
    obs = as_obs(robot, blocks, goal, mask)
    next_obs = as_obs(next_robot, next_blocks, goal, mask)
    return obs, jnp.asarray(action), next_obs, jnp.asarray(truncated)


def fill(buffer, lengths, num_steps):
    """The buffer after num_steps lockstep steps (one jitted scan of add)."""
    stacked, history = make_stream(lengths, num_steps)

    @jax.jit
    def run(state, xs):
        return jax.lax.scan(lambda s, x: (buffer.add(s, *x), None), state, xs)[0]

    return run(buffer.init(), step_args(stacked)), history


def sampleable(history_at, rows_per_env):
    """{(env, episode): length} a buffer may sample: the newest rows_per_env - 1 complete
    episodes of each env (its last row is the one being written)."""
    out = {}
    for e, done in enumerate(history_at):
        for n in range(max(0, len(done) - (rows_per_env - 1)), len(done)):
            out[(e, n)] = done[n]
    return out


def draw(buffer, state, batch_size, seed=0):
    sample = jax.jit(buffer.sample, static_argnums=2)
    return jax.device_get(sample(state, jax.random.key(seed), batch_size))


def decode(batch):
    """(env, episode, t) of every sample [B] x 3, checking that obs, action and next_obs
    are the stored arrays of consecutive steps of one episode."""
    robot = np.asarray(batch.obs.robot)
    e, n, t = (robot[:, i].astype(int) for i in (3, 4, 5))
    robot_t, blocks_t, desired, mask, action = encode_obs(e, n, t)
    robot_next, blocks_next, _, _, _ = encode_obs(e, n, t + 1)
    np.testing.assert_array_equal(batch.obs.robot, robot_t)
    np.testing.assert_array_equal(batch.obs.blocks, blocks_t)
    np.testing.assert_array_equal(batch.action, action)
    np.testing.assert_array_equal(batch.next_obs.robot, robot_next)
    np.testing.assert_array_equal(batch.next_obs.blocks, blocks_next)
    np.testing.assert_array_equal(batch.obs.mask, mask)
    np.testing.assert_array_equal(batch.next_obs.mask, mask)
    np.testing.assert_array_equal(batch.obs.goal, batch.next_obs.goal)
    return e, n, t, desired


def goal_origin(batch, e, n, t, desired, lengths_of):
    """Relabelled flags [B] and the achieved step f + 1 [B] (-1 if not relabelled);
    asserts every goal is the episode's desired goal or an achieved goal of its future."""
    goal, mask = np.asarray(batch.obs.goal), np.asarray(batch.obs.mask)
    assert np.all(goal[~mask] == 0.0), "padded slots must have a zero goal"
    relabelled = goal[:, 0, 2] >= 1.0  # slot 0 is always active
    np.testing.assert_array_equal(goal[~relabelled], desired[~relabelled])
    achieved_at = np.where(relabelled, goal[:, 0, 2].astype(int), -1)
    r = relabelled
    lengths = np.array([lengths_of[(a, b)] for a, b in zip(e, n, strict=True)])
    _, blocks_f, _, mask_f, _ = encode_obs(e[r], n[r], achieved_at[r])
    expect = np.where(mask_f[..., None], blocks_f[..., :3], 0.0)
    np.testing.assert_array_equal(goal[r], expect)  # same env and episode, all slots at one step
    assert np.all(achieved_at[r] >= t[r] + 1) and np.all(achieved_at[r] <= lengths[r])
    return relabelled, achieved_at, lengths


LENGTHS = [[6, 4, 5], [3, 6], [5], [6, 2]]  # four envs, T = 6, ragged episodes


def buffer_and_batch(her_ratio, batch_size=20_000, num_steps=40):
    buffer = make_her_buffer(BufferConfig(capacity=4 * 6 * 3, her_ratio=her_ratio), 4, 6, K)
    state, history = fill(buffer, LENGTHS, num_steps)
    lengths_of = sampleable(history[-1], buffer.rows_per_env)
    batch = draw(buffer, state, batch_size)
    e, n, t, desired = decode(batch)
    assert set(zip(e, n, strict=True)) <= set(lengths_of)
    return batch, (e, n, t, desired), lengths_of


# -- 1. relabelling ------------------------------------------------------------------


def test_her_ratio_one_relabels_every_goal_from_the_future():
    batch, (e, n, t, desired), lengths_of = buffer_and_batch(1.0)
    relabelled, achieved_at, lengths = goal_origin(batch, e, n, t, desired, lengths_of)
    assert relabelled.all()
    # The whole future is reachable: the next step and the episode's final observation.
    assert np.any(achieved_at == t + 1) and np.any(achieved_at == lengths)


def test_her_ratio_zero_keeps_the_desired_goal():
    batch, (e, n, t, desired), lengths_of = buffer_and_batch(0.0)
    relabelled, _, _ = goal_origin(batch, e, n, t, desired, lengths_of)
    assert not relabelled.any()
    np.testing.assert_array_equal(batch.obs.goal, desired)


def test_her_ratio_fraction_and_uniform_future():
    batch_size = 20_000
    batch, (e, n, t, desired), lengths_of = buffer_and_batch(0.8, batch_size)
    relabelled, achieved_at, lengths = goal_origin(batch, e, n, t, desired, lengths_of)
    sigma = np.sqrt(0.8 * 0.2 / batch_size)
    assert abs(relabelled.mean() - 0.8) < 5 * sigma
    # f is uniform on [t, L - 1], so P(f = t) = 1 / (L - t).
    r = relabelled
    p = 1.0 / (lengths[r] - t[r])
    observed = np.sum(achieved_at[r] == t[r] + 1)
    assert abs(observed - p.sum()) < 5 * np.sqrt(np.sum(p * (1 - p)))


def relabel_one_episode_each(config, blocks_at, steps=4):
    """Both envs (MASKS) play one episode of `steps` steps whose blocks at step t are
    `blocks_at(t)` [2, K, 15], their desired goals at the table's centre with z = -1 (the
    blocks' own z is 0). Returns 8,000 sampled transitions with the env and step each
    came from and whether its goal was relabelled."""
    buffer = make_her_buffer(config, 2, steps, K)

    def obs_at(t):
        robot = np.zeros((2, 10), np.float32)
        robot[:, 3], robot[:, 5] = np.arange(2), t  # env and step, for decoding
        goal = np.zeros((2, K, 3), np.float32)
        goal[..., 2] = np.where(MASKS, -1.0, 0.0)
        return as_obs(robot, blocks_at(t), goal, MASKS)

    state = buffer.init()
    for t in range(steps):
        state = buffer.add(state, obs_at(t), jnp.zeros((2, 4)), obs_at(t + 1), jnp.full(2, t == steps - 1))
    batch = draw(buffer, state, 8_000)
    env, t = np.asarray(batch.obs.robot[:, 3]).astype(int), np.asarray(batch.obs.robot[:, 5]).astype(int)
    return batch, env, t, np.asarray(batch.obs.goal[:, 0, 2]) == 0.0


@pytest.mark.parametrize("moved_only", [False, True])
def test_relabel_moved_only_keeps_the_goals_of_a_still_scene(moved_only):
    """Env 0's blocks never move; env 1's block 0 moves 2 cm on its episode's last step."""
    steps = 4

    def blocks_at(t):
        blocks = np.zeros((2, K, 15), np.float32)
        blocks[..., 0] = 0.1 * np.arange(K)
        blocks[1, 0, 0] += 0.02 * (t >= steps)
        return blocks

    config = BufferConfig(capacity=2 * steps * 2, her_ratio=1.0, relabel_moved_only=moved_only)
    batch, env, t, relabelled = relabel_one_episode_each(config, blocks_at, steps)
    if not moved_only:
        assert relabelled.all()
        return
    assert not relabelled[env == 0].any()  # a still scene keeps its desired goal
    # Env 1 relabels only with its final positions: f = T - 1, chosen with probability 1 / (T - t).
    later = env == 1
    np.testing.assert_allclose(np.asarray(batch.obs.goal)[later & relabelled, 0, 0], 0.02, atol=1e-7)
    for step in range(steps):
        share = relabelled[later & (t == step)].mean()
        assert abs(share - 1 / (steps - step)) < 0.06, (step, share)


@pytest.mark.parametrize("on_table_only", [False, True])
def test_relabel_on_table_only_never_makes_a_goal_of_a_cube_off_the_table(on_table_only):
    """Env 1's block 0 leaves the table (x 0.2 -> 0.3) on its episode's last step; a
    padded slot parked off the table counts for nothing."""
    steps = 4

    def blocks_at(t):
        blocks = np.zeros((2, K, 15), np.float32)
        blocks[:, :, 0] = [0.2, 0.0, 0.1]  # slot 2: active in env 1 only, and parked off the table in env 0
        blocks[0, 2, 0] = 1.0
        blocks[1, 0, 0] += 0.1 * (t >= steps)
        return blocks

    config = BufferConfig(capacity=2 * steps * 2, her_ratio=1.0, relabel_on_table_only=on_table_only)
    batch, env, t, relabelled = relabel_one_episode_each(config, blocks_at, steps)
    off_table = float(describe_batch(batch)["batch_off_table_goals"])
    assert relabelled[env == 0].all()  # env 0's parked padded slot does not stop it
    if not on_table_only:
        assert relabelled.all()
        # Env 1 relabels with the final positions, off the table, with probability 1 / (T - t).
        assert off_table == pytest.approx(np.mean((env == 1) / (steps - t)), abs=0.02)
        return
    assert off_table == 0.0
    later = env == 1
    np.testing.assert_allclose(np.asarray(batch.obs.goal)[later & relabelled, 0, 0], 0.2, atol=1e-7)  # not 0.3
    for step in range(steps):
        share = relabelled[later & (t == step)].mean()
        assert abs(share - (1 - 1 / (steps - step))) < 0.06, (step, share)


# -- 2. rewards ----------------------------------------------------------------------


@pytest.mark.parametrize("her_ratio", [0.0, 0.8, 1.0])
def test_reward_is_compute_reward_of_next_obs_and_goal(her_ratio):
    batch, (e, n, t, desired), lengths_of = buffer_and_batch(her_ratio, 5_000)
    relabelled, achieved_at, _ = goal_origin(batch, e, n, t, desired, lengths_of)
    nxt = batch.next_obs
    np.testing.assert_array_equal(batch.reward, compute_reward(nxt.block_pos, nxt.gripper_pos, nxt.goal, nxt.mask))
    assert batch.reward.dtype == np.float32
    # Independently: only a goal achieved at t + 1 is met; the gripper then sits on
    # block 0 at even t + 1 (reward 0) and away at odd t + 1 (reward 1). Otherwise both
    # active blocks are off. A counted padded slot would give -1 or -3.
    met = relabelled & (achieved_at == t + 1)
    expected = np.where(met, ((t + 1) % 2).astype(np.float32), -2.0)
    np.testing.assert_array_equal(batch.reward, expected)
    if her_ratio > 0:
        assert set(np.unique(batch.reward)) == {-2.0, 0.0, 1.0}


# -- 3. next_obs -----------------------------------------------------------------------


def test_next_obs_of_the_last_transition_is_the_final_obs():
    batch, (e, n, t, _), lengths_of = buffer_and_batch(0.8)  # decode checks next_obs = step t + 1
    lengths = np.array([lengths_of[(a, b)] for a, b in zip(e, n, strict=True)])
    assert np.all(t < lengths)
    last = t == lengths - 1
    assert last.any()
    # The final obs (t = L) of the episode, not the first obs of the next episode.
    np.testing.assert_array_equal(np.asarray(batch.next_obs.robot)[last, 5], lengths[last])
    np.testing.assert_array_equal(np.asarray(batch.next_obs.robot)[last, 4], n[last])


# -- 4. ring wrapping --------------------------------------------------------------------


def test_wrapping_keeps_only_the_newest_episodes():
    lengths = [[4], [3, 2]]  # env 1 runs more episodes than env 0
    buffer = make_her_buffer(BufferConfig(capacity=2 * 4 * 3 + 5), 2, 4, K)  # rounds down to 3 rows per env
    assert buffer.rows_per_env == 3 and buffer.capacity == 24
    stacked, history = make_stream(lengths, 30)
    add = jax.jit(buffer.add, donate_argnums=0)
    num_transitions, can_sample = jax.jit(buffer.num_transitions), jax.jit(buffer.can_sample)
    state = buffer.init()
    assert not can_sample(state) and num_transitions(state) == 0
    seen_stages = 0
    for s in range(30):
        state = add(state, *step_args(stacked, s))
        expected = sampleable(history[s], buffer.rows_per_env)
        assert int(num_transitions(state)) == sum(expected.values())
        assert bool(can_sample(state)) == bool(expected)
        if s in (3, 9, 17, 29):  # first episode just ended; wrapped once; wrapped several times
            e, n, t, _ = decode(draw(buffer, state, 4_000, seed=s))
            got = set(zip(e, n, strict=True))
            assert got == set(expected), f"step {s}: sampled {sorted(got)}, stored {sorted(expected)}"
            assert np.all(t < np.array([expected[(a, b)] for a, b in zip(e, n, strict=True)]))
            seen_stages += 1
    assert seen_stages == 4
    # Step 29: env 0 is inside episode 7 (started at step 28), env 1 inside episode 12;
    # neither the row being written nor the older episodes it held are sampled.
    assert history[29][0] == [4] * 7 and len(history[29][1]) == 12


def test_nothing_is_sampleable_before_the_first_episode_ends():
    buffer = make_her_buffer(BufferConfig(capacity=2 * 5 * 2), 2, 5, K)
    state, _ = fill(buffer, [[5], [5]], 4)
    assert not bool(buffer.can_sample(state)) and int(buffer.num_transitions(state)) == 0
    state, _ = fill(buffer, [[5], [5]], 5)
    assert bool(buffer.can_sample(state)) and int(buffer.num_transitions(state)) == 10


# -- 5. variable lengths -------------------------------------------------------------------


def test_samples_are_uniform_over_transitions_of_ragged_episodes():
    lengths = [[3, 2, 3], [9, 6]]
    buffer = make_her_buffer(BufferConfig(capacity=2 * 9 * 4), 2, 9, K)
    state, history = fill(buffer, lengths, 40)
    stored = sampleable(history[-1], buffer.rows_per_env)
    batch_size = 200_000
    e, n, t, _ = decode(draw(buffer, state, batch_size))
    ep_len = np.array([stored[(a, b)] for a, b in zip(e, n, strict=True)])
    assert np.all((t >= 0) & (t < ep_len))
    total = sum(stored.values())
    counts = {}
    for key in zip(e, n, t, strict=True):
        counts[key] = counts.get(key, 0) + 1
    cells = {(a, b, s) for (a, b), length in stored.items() for s in range(length)}
    assert set(counts) == cells  # every stored transition, and nothing else
    p = 1.0 / total
    tol = 5 * np.sqrt(batch_size * p * (1 - p))
    assert all(abs(c - batch_size * p) < tol for c in counts.values())
    # Per episode: samples proportional to length (a 9-step episode gets 3x a 3-step one).
    per_episode = {key: sum(c for (a, b, _), c in counts.items() if (a, b) == key) for key in stored}
    for key, length in stored.items():
        share = length / total
        assert abs(per_episode[key] / batch_size - share) < 5 * np.sqrt(share * (1 - share) / batch_size)
    long_ep = [key for key, length in stored.items() if length == 9]
    short_ep = [key for key, length in stored.items() if length == 3]
    assert long_ep and short_ep
    ratio = per_episode[long_ep[0]] / per_episode[short_ep[0]]
    assert 2.8 < ratio < 3.2


# -- 6. jit, scan, donation, memory ------------------------------------------------------


def test_donated_add_in_scan_keeps_shapes_and_matches_step_by_step():
    buffer = make_her_buffer(BufferConfig(capacity=4 * 6 * 3), 4, 6, K)
    stacked, _ = make_stream(LENGTHS, 25)
    add = jax.jit(buffer.add, donate_argnums=0)

    @jax.jit
    def run(state, xs):
        return jax.lax.scan(lambda s, x: (add(s, *x), None), state, xs)[0]

    run = jax.jit(run, donate_argnums=0)
    init = buffer.init()
    spec = jax.tree.map(lambda x: (x.shape, x.dtype), init)
    scanned = run(buffer.init(), step_args(stacked))
    assert jax.tree.map(lambda x: (x.shape, x.dtype), scanned) == spec
    assert isinstance(scanned, BufferState)
    state = init
    for s in range(25):
        state = add(state, *step_args(stacked, s))
    assert init.robot.is_deleted()  # donated: the buffer was reused, not copied
    jax.tree.map(np.testing.assert_array_equal, jax.device_get(scanned), jax.device_get(state))


def test_add_updates_the_buffer_in_place():
    """Compiled with donation, add aliases its output to the input buffer and copies no
    whole [R, T+1, K, 15] array."""
    buffer = make_her_buffer(BufferConfig(capacity=2 * 50 * 8), 2, 50, K)
    stacked, _ = make_stream([[50], [50]], 1)
    obs, action, next_obs, truncated = step_args(stacked, 0)
    compiled = jax.jit(buffer.add, donate_argnums=0).lower(buffer.init(), obs, action, next_obs, truncated).compile()
    text = compiled.as_text()
    assert "input_output_alias" in text
    big = f"f32[{2 * 8},51,{K},15]"
    copies = [line for line in text.splitlines() if " copy(" in line and line.split("=")[1].strip().startswith(big)]
    assert not copies, copies


def test_bytes_per_transition_matches_the_state():
    buffer = make_her_buffer(BufferConfig(capacity=4 * 6 * 3), 4, 6, K)
    nbytes = sum(x.nbytes for x in jax.tree.leaves(buffer.init()))
    assert nbytes / buffer.capacity == pytest.approx(bytes_per_transition(K, 6), rel=0.01)
    # Six cubes, 300-step episodes: 10M transitions fit well within one 80 GB GPU.
    assert bytes_per_transition(6, 300) * 10e6 < 40e9


def test_capacity_rounds_down_to_whole_rows():
    buffer = make_her_buffer(BufferConfig(capacity=1_000_000), 64, 300, 6)
    assert buffer.rows_per_env == 1_000_000 // (64 * 300)
    assert buffer.capacity == 64 * 300 * buffer.rows_per_env <= 1_000_000


# -- 7. bad construction -------------------------------------------------------------


def test_too_small_a_capacity_names_the_smallest_that_works():
    with pytest.raises(ValueError, match=r"capacity 1199 .* capacity >= 1200"):
        make_her_buffer(BufferConfig(capacity=1199), 4, 150, K)
    make_her_buffer(BufferConfig(capacity=1200), 4, 150, K)


@pytest.mark.parametrize(
    ("num_envs", "max_episode_steps", "num_slots", "name"),
    [(0, 10, 3, "num_envs"), (2, 0, 3, "max_episode_steps"), (2, 10, -1, "num_slots"), (2.5, 10, 3, "num_envs")],
)
def test_bad_sizes_raise(num_envs, max_episode_steps, num_slots, name):
    bad = {"num_envs": num_envs, "max_episode_steps": max_episode_steps, "num_slots": num_slots}[name]
    with pytest.raises(ValueError, match=rf"^{name} must be an integer >= 1; got {bad!r}$"):
        make_her_buffer(BufferConfig(capacity=10_000), num_envs, max_episode_steps, num_slots)


def test_describe_batch_counts_lifted_goals_and_the_met_ones():
    """Four transitions of two slots (slot 1 padded in the last): goals on the table
    met, in the air met, in the air missed and off the table, and a padded slot's air
    goal off the table (neither counted)."""
    half = 0.025
    table, air, off = [0.0, 0.0, half], [0.0, 0.0, half + 0.1], [0.3, 0.0, half]
    goal = jnp.array([[table, table], [air, table], [air, off], [table, [0.0, 0.4, half + 0.1]]])  # [4, 2, 3]
    mask = jnp.array([[True, True], [True, True], [True, True], [True, False]])
    reward = jnp.array([1.0, 0.0, -1.0, 1.0])
    obs = as_obs(jnp.zeros((4, 10)), jnp.zeros((4, 2, 15)), goal, mask)
    batch = Transition(obs=obs, action=jnp.zeros((4, 4)), reward=reward, next_obs=obs)
    metrics = describe_batch(batch)
    assert float(metrics["batch_lifted_goals"]) == pytest.approx(0.5)
    assert float(metrics["batch_placed"]) == pytest.approx(0.75)
    assert float(metrics["batch_lifted_placed"]) == pytest.approx(0.25)
    assert float(metrics["batch_off_table_goals"]) == pytest.approx(0.25)


# -- hindsight distractors -------------------------------------------------------------


def one_cube_transitions(batch=256, slots=3, seed=0, goal_z=0.1):
    """Transitions of one active cube (slot 0) held by the gripper 0.1 m up somewhere
    over the table, its goal over the table too (at `goal_z`), so the distractor has to
    keep clear of them."""
    key_cube, key_goal, key_move = jax.random.split(jax.random.key(seed), 3)
    low, high = centre_box()
    xy = jax.random.uniform(key_cube, (batch, 2), minval=low, maxval=high)
    cube = jnp.concatenate([xy, jnp.full((batch, 1), 0.1)], -1)
    goal_xy = jax.random.uniform(key_goal, (batch, 2), minval=low, maxval=high)
    goal = jnp.concatenate([goal_xy, jnp.full((batch, 1), goal_z)], -1)
    moved = cube + jax.random.uniform(key_move, (batch, 3), minval=-0.02, maxval=0.02)
    mask = jnp.broadcast_to(jnp.arange(slots) == 0, (batch, slots))

    def obs_at(cube_pos):
        robot = jnp.zeros((batch, 10)).at[:, :3].set(cube_pos).at[:, 5:8].set(0.01)  # holding it, moving
        blocks = jnp.zeros((batch, slots, 15)).at[:, 0].set(resting_block_features(cube_pos, robot) + 0.3)
        goals = jnp.zeros((batch, slots, 3)).at[:, 0].set(goal)
        return Observation(robot=robot, blocks=blocks, goal=goals, mask=mask)

    return obs_at(cube), obs_at(moved)


def test_distractor_rests_at_its_goal_clear_of_the_scene_in_both_observations():
    obs, next_obs = one_cube_transitions()
    new, new_next = add_distractor(jax.random.key(1), obs, next_obs, 1.0, num_cubes=2)
    np.testing.assert_array_equal(new.mask, np.tile([True, True, False], (256, 1)))
    np.testing.assert_array_equal(new_next.mask, new.mask)
    pos = new.goal[:, 1]  # [B, 3] its goal is where it rests, on the table
    np.testing.assert_allclose(new.blocks[:, 1, :3], pos)
    np.testing.assert_allclose(new_next.blocks[:, 1, :3], pos)
    np.testing.assert_allclose(pos[:, 2], BLOCK_HALF)
    low, high = centre_box()
    assert np.all((pos[:, :2] >= low) & (pos[:, :2] <= high))
    np.testing.assert_allclose(new.blocks[:, 1], resting_block_features(pos, obs.robot), atol=1e-6)
    np.testing.assert_allclose(new_next.blocks[:, 1], resting_block_features(pos, next_obs.robot), atol=1e-6)
    for o in (obs, next_obs):  # clear of the cube (before and after), its goal and the gripper
        for point in (o.block_pos[:, 0, :2], o.goal[:, 0, :2], o.gripper_pos[:, :2]):
            assert np.all(np.linalg.norm(pos[:, :2] - point, axis=-1) >= DISTRACTOR_CLEARANCE)
    # Slot 0 and the empty slot 2 are untouched.
    np.testing.assert_array_equal(new.blocks[:, 0], obs.blocks[:, 0])
    np.testing.assert_array_equal(new.goal[:, 0], obs.goal[:, 0])
    assert np.all(new.blocks[:, 2] == 0) and np.all(new.goal[:, 2] == 0)
    # Placed, so the reward of the augmented scene counts it as met: only cube 0 can be off.
    before = compute_reward(next_obs.block_pos, next_obs.gripper_pos, next_obs.goal, next_obs.mask)
    after = compute_reward(new_next.block_pos, new_next.gripper_pos, new_next.goal, new_next.mask)
    np.testing.assert_array_equal(after, before)


def test_distractor_only_where_the_scene_has_room_and_at_its_rate(monkeypatch):
    obs, next_obs = one_cube_transitions(batch=4000)
    full, _ = add_distractor(jax.random.key(2), obs, next_obs, 1.0, num_cubes=1)  # 1 cube already fills the scene
    np.testing.assert_array_equal(full.mask, obs.mask)
    monkeypatch.setattr(her, "DISTRACTOR_CLEARANCE", 0.0)  # every draw is clear: the rate alone decides
    half, _ = her.add_distractor(jax.random.key(3), obs, next_obs, 0.5, num_cubes=2)
    assert abs(float(np.mean(half.mask[:, 1])) - 0.5) < 0.04  # 5 standard errors at 4000
    monkeypatch.setattr(her, "DISTRACTOR_CLEARANCE", 10.0)  # nowhere on the table is that clear
    crowded, crowded_next = her.add_distractor(jax.random.key(4), obs, next_obs, 1.0, num_cubes=2)
    np.testing.assert_array_equal(crowded.blocks, obs.blocks)
    np.testing.assert_array_equal(crowded_next.mask, next_obs.mask)


def test_air_distractor_rests_on_the_table_under_an_unmet_goal_beside_table_goals():
    obs, next_obs = one_cube_transitions(goal_z=BLOCK_HALF)  # cube 0's goal on the table
    new, new_next = add_distractor(jax.random.key(5), obs, next_obs, 1.0, num_cubes=2, air_prob=1.0)
    added = np.asarray(new.mask[:, 1])
    pos, goal = np.asarray(new.blocks[:, 1, :3]), np.asarray(new.goal[:, 1])  # [B, 3]
    np.testing.assert_allclose(pos[added, 2], BLOCK_HALF)
    air = added & (goal[:, 2] > BLOCK_HALF)
    assert air.mean() > 0.8  # 8 draws seldom leave fewer than the two clear points it needs
    np.testing.assert_allclose(goal[added & ~air], pos[added & ~air])  # otherwise placed
    lift = goal[air, 2] - BLOCK_HALF
    assert np.all((lift >= DELTA) & (lift <= AIR_HEIGHT)) and lift.max() - lift.min() > 0.2
    assert np.all(np.linalg.norm(goal[air, :2] - pos[air, :2], axis=-1) > 0)  # over another point
    for o in (obs, next_obs):  # the goal, too, stands clear of the cube, its goal and the gripper
        for point in (o.block_pos[air, 0, :2], o.goal[air, 0, :2], o.gripper_pos[air, :2]):
            assert np.all(np.linalg.norm(goal[air, :2] - point, axis=-1) >= DISTRACTOR_CLEARANCE)
    np.testing.assert_array_equal(new_next.goal, new.goal)
    # An air goal is unmet, so the augmented reward counts one more cube off its goal.
    before = compute_reward(next_obs.block_pos, next_obs.gripper_pos, next_obs.goal, next_obs.mask)
    after = compute_reward(new_next.block_pos, new_next.gripper_pos, new_next.goal, new_next.mask)
    np.testing.assert_array_equal(np.asarray(after)[air], np.minimum(np.asarray(before)[air], 0) - 1)


def test_air_distractor_only_beside_unmet_table_goals_and_at_its_rate(monkeypatch):
    lifted, lifted_next = one_cube_transitions()  # cube 0's goal 0.1 m up: the distractor's stays placed
    new, _ = add_distractor(jax.random.key(6), lifted, lifted_next, 1.0, num_cubes=2, air_prob=1.0)
    np.testing.assert_allclose(new.goal[:, 1], new.blocks[:, 1, :3])
    # Cube 0 already at its table goal: the real episode would go on to lift the next
    # cube, so the distractor's goal stays where it rests.
    obs, next_obs = one_cube_transitions(goal_z=BLOCK_HALF)
    placed = obs.replace(blocks=obs.blocks.at[:, 0, :3].set(obs.goal[:, 0]))
    assert float(compute_reward(placed.block_pos, placed.gripper_pos, placed.goal, placed.mask).min()) >= 0
    new, _ = add_distractor(jax.random.key(6), placed, next_obs, 1.0, num_cubes=2, air_prob=1.0)
    assert np.asarray(new.mask[:, 1]).mean() > 0.8
    np.testing.assert_allclose(new.goal[:, 1], new.blocks[:, 1, :3])
    monkeypatch.setattr(her, "DISTRACTOR_CLEARANCE", 0.0)  # every draw is clear: the rates alone decide
    obs, next_obs = one_cube_transitions(batch=4000, goal_z=BLOCK_HALF)
    new, _ = her.add_distractor(jax.random.key(7), obs, next_obs, 1.0, num_cubes=2, air_prob=0.5)
    assert abs(float(np.mean(new.goal[:, 1, 2] > BLOCK_HALF + DELTA)) - 0.5) < 0.04  # 5 standard errors


def test_buffer_samples_with_distractors_reward_the_augmented_scene():
    buffer = make_her_buffer(BufferConfig(capacity=4 * 6 * 3, her_ratio=0.8, distractor_prob=1.0), 4, 6, K, num_cubes=K)
    state, _ = fill(buffer, LENGTHS, 40)
    batch = draw(buffer, state, 2000)
    assert np.all(batch.obs.mask.sum(-1) == 3)  # every synthetic episode has 2 of 3 slots active: now 3
    np.testing.assert_array_equal(batch.obs.mask, batch.next_obs.mask)
    nxt = batch.next_obs
    np.testing.assert_array_equal(batch.reward, compute_reward(nxt.block_pos, nxt.gripper_pos, nxt.goal, nxt.mask))
