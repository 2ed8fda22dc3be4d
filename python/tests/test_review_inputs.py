"""The Python API's input checks (the hostile review, finding 11): the same bounds and messages
as the command line, and no silent coercion."""

import math

import pytest

import gaitgen
from gaitgen.env import GaitEnv


def test_kick_refuses_nan_and_values_past_the_blow_up_bound():
    c = gaitgen.Controller()
    for bad in (float("nan"), 1e300):
        with pytest.raises(ValueError, match=r"kick: delta\[0\]"):
            c.kick([bad] * 4)
    c.kick([0.1] * 4)
    outputs, _ = c.step(1)
    assert all(math.isfinite(v) for v in outputs[0])


def test_counts_refuse_bools_and_huge_integers_with_the_flag_named():
    with pytest.raises(ValueError, match="--iterations"):
        gaitgen.learn(iterations=2**70)
    with pytest.raises(ValueError, match="--iterations True"):
        gaitgen.learn(iterations=True)


def test_walker_bounds_are_the_commands():
    with pytest.raises(ValueError, match=r"friction 11: expected a coefficient in \(0, 10\]"):
        gaitgen.Walker(friction=11)
    with pytest.raises(ValueError, match=r"cpg_time_per_second 1e\+300"):
        gaitgen.Walker(cpg_time_per_second=1e300)


def test_walker_ends_at_its_duration():
    w = gaitgen.Walker(duration=0.05, learn_iterations=100)
    assert w.step(100) == pytest.approx(0.05)


def test_learn_takes_the_commands_gait_pattern_flags():
    four = gaitgen.learn(legs=4, iterations=500)
    assert four["config"]["legs"] == 4
    duty = gaitgen.learn(duty=0.75, iterations=500)
    assert duty["config"]["duty_factor"] == pytest.approx(0.75)
    lost = gaitgen.learn(legs_lost=[4], iterations=500)
    assert lost["config"]["legs_lost"] == [4]
    with pytest.raises(ValueError, match="--legs 5"):
        gaitgen.learn(legs=5, iterations=10)


def test_env_names_its_own_arguments():
    with pytest.raises(ValueError, match="episode_seconds inf"):
        GaitEnv(episode_seconds=math.inf)
    env = GaitEnv(episode_seconds=1, control_period=0.333, learn_iterations=100)
    with pytest.raises(ValueError, match="control_period 0.333: expected a multiple of the physics step"):
        env.reset()


def test_env_episode_ends_at_episode_seconds():
    env = GaitEnv(episode_seconds=0.3, control_period=0.07, learn_iterations=100)
    env.reset()
    truncated, info = False, None
    while not truncated:
        _, _, terminated, truncated, info = env.step(env.default_action)
        assert not terminated
    assert info["time"] == pytest.approx(0.3)


# Review 2, F11: legs_lost and random_cpg_state refuse what the CLI cannot be given, with its
# form of message (ValueError naming the flag), in Controller and learn alike.
@pytest.mark.parametrize("bad", [3, True, b"1", 1.5, [True], ["1"], "1\x002"])
def test_legs_lost_refuses_what_is_not_leg_indices(bad):
    for make in (lambda: gaitgen.Controller(legs_lost=bad), lambda: gaitgen.learn(legs_lost=bad, iterations=10)):
        with pytest.raises(ValueError, match="--legs-lost"):
            make()


def test_random_cpg_state_has_the_command_lines_bound_and_refuses_a_bool():
    for bad, message in ((True, "not a bool"), (1e308, r"expected a number in \[0, 1e\+06\]"), (-1, r"\[0, 1e\+06\]")):
        with pytest.raises(ValueError, match=message):
            gaitgen.Controller(random_cpg_state=bad)
        with pytest.raises(ValueError, match=message):
            gaitgen.learn(random_cpg_state=bad, iterations=10)
    gaitgen.Controller(random_cpg_state=None)  # the default, the fixed start
    gaitgen.Controller(random_cpg_state=1e6)


def test_a_gait_for_other_legs_gets_the_command_lines_message():
    with pytest.raises(ValueError, match=r"--gait 'trot': expected one of tripod, transition, wave for 6 legs \(or --duty"):
        gaitgen.Controller(gait="trot")
