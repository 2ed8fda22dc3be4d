"""gaitgen.Walker: the hexapod world, its observation, its measures (walk --json) and its events."""

import numpy as np
import pytest

import gaitgen
from conftest import cli_message

_WALL = {"wall_time_s", "learn_wall_time_s"}


def _strip_wall(doc):
    if isinstance(doc, dict):
        return {k: _strip_wall(v) for k, v in doc.items() if k not in _WALL}
    if isinstance(doc, list):
        return [_strip_wall(v) for v in doc]
    return doc


def test_measures_equal_the_cli_walk_json(cli_json):
    w = gaitgen.Walker("matsuoka", "tripod", seed=2, duration=3.0)
    w.step(300)
    want = cli_json("walk", "--cpg", "matsuoka", "--gait", "tripod", "--seed", "2", "--duration", "3")
    got = w.measures()
    assert _strip_wall(got) == _strip_wall(want)
    assert got["distance_m"] > 0.1


def test_observe_gives_pose_joints_and_contacts_as_numpy():
    w = gaitgen.Walker("vdp", "wave", seed=1, duration=2.0)
    o = w.observe()
    assert o["position"].shape == (3,) and o["rpy"].shape == (3,)
    assert o["joints"].shape == (6, 3) and o["contacts"].shape == (6,) and o["contacts"].dtype == np.bool_
    assert o["time"] == 0.0
    assert 0.05 < o["position"][2] < 0.12
    t = w.step(100)
    assert t == pytest.approx(1.0)
    o = w.observe()
    assert o["time"] == pytest.approx(1.0) and o["contacts"].sum() >= 3


def test_a_sideways_push_moves_the_body_sideways():
    calm = gaitgen.Walker("matsuoka", "tripod", seed=1, duration=3.0)
    pushed = gaitgen.Walker("matsuoka", "tripod", seed=1, duration=3.0)
    calm.step(100)
    pushed.step(100)
    pushed.push([0.0, 30.0, 0.0], 0.3)
    calm.step(100)
    pushed.step(100)
    dy = pushed.observe()["position"][1] - calm.observe()["position"][1]
    assert dy > 0.02


def test_a_disabled_leg_and_low_friction_change_the_walk():
    base = gaitgen.Walker("matsuoka", "tripod", seed=1, duration=4.0)
    limp = gaitgen.Walker("matsuoka", "tripod", seed=1, duration=4.0)
    slick = gaitgen.Walker("matsuoka", "tripod", seed=1, duration=4.0)
    limp.disable_leg(4)
    slick.set_friction(0.05)
    for w in (base, limp, slick):
        w.step(400)
    d = {name: w.measures()["distance_m"] for name, w in (("base", base), ("limp", limp), ("slick", slick))}
    assert d["limp"] < d["base"] - 0.05, d
    # The friction event reaches the world (the walk changes); that it changes it little, even at
    # mu = 0.05, is the world's behaviour, reported in the README.
    assert abs(d["slick"] - d["base"]) > 1e-3, d
    limp.enable_leg(4)
    limp.step(10)


@pytest.mark.parametrize("call,pattern", [
    (lambda w: w.disable_leg(6), "disable_leg: leg 6"),
    (lambda w: w.enable_leg(-1), "enable_leg: leg -1"),
    (lambda w: w.set_friction(0), "friction 0"),
    (lambda w: w.push([1, 2], 0.1), "push: force has 2 values"),
    (lambda w: w.push([1, 2, 3], 0), "push: duration"),
    (lambda w: w.set("trigger_threshold", 9), "--set trigger_threshold=9"),
])
def test_bad_events_raise_value_error(call, pattern):
    w = gaitgen.Walker("matsuoka", "tripod", duration=1.0, learn_iterations=100)
    with pytest.raises(ValueError, match=pattern):
        call(w)


def test_bad_configuration_has_the_cli_message(cli):
    with pytest.raises(ValueError) as e:
        gaitgen.Walker("matsuoka", "tripod", mode="sideways")
    assert str(e.value) in cli_message(cli("walk", "--mode", "sideways"))
    with pytest.raises(ValueError) as e:
        gaitgen.Walker("matsuoka", "tripod", urdf="/nonexistent/robot.urdf", learn_iterations=10)
    assert "/nonexistent/robot.urdf" in str(e.value)
