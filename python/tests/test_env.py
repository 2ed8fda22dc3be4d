"""gaitgen.env.GaitEnv follows Gymnasium's API; its action is the CPG's parameters."""

import math

import numpy as np
import pytest

from gaitgen.env import OBSERVATION_NAMES, GaitEnv


def test_reset_and_step_follow_the_gymnasium_api():
    env = GaitEnv("matsuoka", "tripod", episode_seconds=2.0, control_period=0.5)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape == (len(OBSERVATION_NAMES),)
    assert info["seed"] == 3 and set(info["parameters"]) == {"tau1", "tau2"}
    assert env.action_space.shape == (2,)
    total, steps, truncated = 0.0, 0, False
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(env.default_action)
        assert not terminated
        total += reward
        steps += 1
    assert steps == 4
    assert math.isclose(total, info["distance_m"], rel_tol=1e-6, abs_tol=1e-9)
    assert total > 0.05


def test_the_action_is_clipped_to_the_parameter_ranges():
    env = GaitEnv("vdp", "tripod", episode_seconds=0.5, control_period=0.1)
    env.reset()
    assert env.action_parameters == ("zeta",)
    low, high = env.action_space.low, env.action_space.high
    _, _, _, _, info = env.step(np.array([1e9]))
    assert info["clipped"] and info["parameters"]["zeta"] == pytest.approx(high[0])
    assert env.walker.get("zeta") == pytest.approx(high[0])
    _, _, _, _, info = env.step(np.array([-5.0]))
    assert info["parameters"]["zeta"] == pytest.approx(low[0]) and low[0] > 0
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))


def test_a_fall_terminates_the_episode():
    env = GaitEnv("matsuoka", "tripod", episode_seconds=5.0, control_period=0.1)
    env.reset(seed=1)
    env.walker.push([0.0, 0.0, -300.0], 0.5)  # pressed onto the ground
    terminated = False
    for _ in range(30):
        _, _, terminated, truncated, info = env.step(env.default_action)
        if terminated:
            break
    assert terminated and info["fell"]


def test_custom_action_parameters_and_bad_names():
    env = GaitEnv("matsuoka", "wave", action_parameters=("kappa",), episode_seconds=0.2)
    assert env.action_space.shape == (1,) and env.action_space.low[0] > 0
    with pytest.raises(ValueError, match="unknown parameter .zeta. for the matsuoka CPG"):
        GaitEnv("matsuoka", "wave", action_parameters=("zeta",))
    with pytest.raises(ValueError, match="--cpg 'nope'"):
        GaitEnv("nope", "wave")
