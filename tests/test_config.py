import pytest

from stackjax.config import EnvConfig, PhysicsConfig


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"num_blocks": 0}, "num_blocks must be an integer in 1..9"),
        ({"num_blocks": 10}, "num_blocks must be an integer in 1..9"),
        ({"task": "castle"}, "task must be one of pick_and_place, tower, multi_tower, pyramid"),
        ({"impl": "cuda"}, "impl must be one of jax, warp"),
        ({"num_blocks": 3, "max_blocks": 2}, "max_blocks must be an integer in 3..9"),
        ({"num_blocks": 3, "max_blocks": 12}, "max_blocks must be an integer in 3..9"),
        ({"num_blocks": 3, "min_active_blocks": 0}, "min_active_blocks must be an integer in 1..3"),
        ({"num_blocks": 3, "min_active_blocks": 4}, "min_active_blocks must be an integer in 1..3"),
        ({"task": "pyramid", "num_blocks": 2}, "task pyramid needs at least 3 blocks"),
        ({"task": "multi_tower", "num_blocks": 6, "min_active_blocks": 2}, "task multi_tower needs at least 3"),
    ],
)
def test_invalid_env_config_names_allowed_values(kwargs, message):
    with pytest.raises(ValueError, match=message):
        EnvConfig(**kwargs)


@pytest.mark.parametrize("field", ["timestep", "substeps", "solver_iterations", "block_mass", "finger_kp"])
def test_physics_values_must_be_positive(field):
    with pytest.raises(ValueError, match=f"{field} must be positive"):
        PhysicsConfig(**{field: 0})


def test_config_is_frozen_hashable_and_derives_sizes():
    config = EnvConfig(task="tower", num_blocks=3, max_blocks=6)
    assert hash(config) == hash(EnvConfig(task="tower", num_blocks=3, max_blocks=6))
    with pytest.raises(AttributeError):
        config.num_blocks = 4
    assert config.padded_blocks == 6
    assert config.max_episode_steps == 150
    assert config.physics.control_dt == pytest.approx(0.04)


def test_contact_timeconst_sets_the_cubes_solref_and_needs_two_timesteps():
    from stackjax.env.scene import build_mj_model

    model = build_mj_model(2, PhysicsConfig(contact_timeconst=0.01))
    for i in range(2):
        assert list(model.geom(f"block{i}").solref) == [0.01, 1.0]
    for too_soft in (0.008, float("nan")):
        with pytest.raises(ValueError, match=r"^contact_timeconst must be at least 2 x timestep = 0.01 s"):
            PhysicsConfig(contact_timeconst=too_soft)


def test_physics_flags_rebuild_the_scene_through_the_cli():
    from stackjax.cli import parse_or_exit
    from stackjax.scripted import ScriptedArgs

    assert PhysicsConfig().as_flags() == []
    physics = PhysicsConfig(substeps=4, contact_timeconst=0.01)
    assert physics.as_flags() == ["--substeps", "4", "--contact-timeconst", "0.01"]
    assert parse_or_exit(ScriptedArgs, physics.as_flags()).physics == physics
