"""gaitgen.Controller: steps in C++, NumPy outputs, the learned state, parameters by name."""

import numpy as np
import pytest

import gaitgen
from conftest import cli_message


def test_step_returns_outputs_and_triggers_of_shape_n_by_legs():
    c = gaitgen.Controller("matsuoka", "tripod", seed=1)
    outputs, triggers = c.step(500)
    assert outputs.shape == (500, 6) and outputs.dtype == np.float64
    assert triggers.shape == (500, 6) and triggers.dtype == np.bool_
    assert np.all((outputs > 0) & (outputs <= 1))
    assert c.steps == 500
    one_out, one_trig = c.step()
    assert one_out.shape == (1, 6) and one_trig.shape == (1, 6)


def test_stepping_in_pieces_equals_one_call_and_the_learning_run(cli_json):
    a = gaitgen.Controller("vdp", "wave", seed=5)
    b = gaitgen.Controller("vdp", "wave", seed=5)
    out_a, trig_a = a.step(4000)
    pieces = [b.step(n) for n in (1, 999, 3000)]
    assert np.array_equal(out_a, np.concatenate([p[0] for p in pieces]))
    assert np.array_equal(trig_a, np.concatenate([p[1] for p in pieces]))
    doc = cli_json("learn", "--cpg", "vdp", "--gait", "wave", "--iterations", "4000", "--seed", "5")
    assert a.a == doc["learned"]["a"]
    assert a.epsilon == doc["learned"]["epsilon"]
    assert a.phases.tolist() == doc["learned"]["phases"]
    assert a.centers.tolist() == doc["learned"]["centers"]
    assert a.pivot.tolist() == doc["learned"]["pivot"]


def test_learned_state_shapes_and_a_learned_gait_triggers_each_leg_once_per_period():
    c = gaitgen.Controller("matsuoka", "wave", seed=2)
    c.step(20000)
    assert c.centers.shape == (6, 4) and c.pivot.shape == (4,) and c.phases.shape == (6,)
    assert c.epsilon > 0
    assert c.dim == 4 and c.kind == "matsuoka"
    periods = 10
    n = int(round(periods / c.a / c.dt))
    _, triggers = c.step(n)
    per_leg = triggers.sum(axis=0)
    assert np.all(np.abs(per_leg - periods) <= 1), per_leg


def test_record_gives_the_learning_variables():
    c = gaitgen.Controller("vdp", "tripod", seed=1)
    r = c.record(1000, every=10)
    assert r["a"].shape == (100,) and r["phases"].shape == (100, 6)
    assert r["y"].shape == (100, 2) and r["pivot"].shape == (100, 2) and r["centers"].shape == (100, 6, 2)
    assert r["step"][0] == 1 and r["step"][-1] == 991
    assert c.steps == 1000


def test_set_and_get_use_the_cli_names_and_ranges(cli):
    c = gaitgen.Controller("matsuoka", "tripod")
    c.set("kappa", 0.03)
    assert c.get("kappa") == 0.03
    assert "tau1" in c.parameter_names and "zeta" not in c.parameter_names
    before = c.get("pulse_threshold")
    with pytest.raises(ValueError) as e:
        c.set("pulse_threshold", 5)
    assert str(e.value) in cli_message(cli("learn", "--iterations", "1", "--set", "pulse_threshold=5"))
    assert c.get("pulse_threshold") == before
    with pytest.raises(ValueError) as e:
        c.set("zeta", 1.0)
    assert str(e.value) in cli_message(cli("learn", "--iterations", "1", "--set", "zeta=1.0"))
    with pytest.raises(ValueError, match="unknown parameter 'nosuch'"):
        c.get("nosuch")


def test_an_out_of_range_value_has_the_registrys_message_in_python_as_on_the_cli(cli):
    c = gaitgen.Controller("vdp", "tripod")
    with pytest.raises(ValueError) as e:
        c.set("zeta", 0)
    assert str(e.value) == "--set zeta=0: 0 is out of range (expected zeta in (0, inf))"
    assert str(e.value) in cli_message(cli("learn", "--cpg", "vdp", "--iterations", "1", "--set", "zeta=0"))
    assert c.get("zeta") == 3.0


def test_the_parameter_table_is_the_registry():
    table = {r["name"]: r for r in gaitgen.parameter_ranges()}
    assert set(gaitgen.Controller("coupled-matsuoka", "tripod").parameter_names) == {
        n for n, r in table.items() if "coupled-matsuoka" in r["cpgs"]}
    kappa = table["kappa"]
    assert kappa["paper"] == 0.02 and kappa["unit"] == "1/time" and kappa["text"] == "(0, inf) 1/time"
    assert kappa["presets"]["matsuoka"] == {"plain": 0.05, "paper": 0.02, "robust": 0.05}
    assert table["psi"]["paper"] is None and table["psi"]["presets"]["vdp"]["plain"] == 1.0
    # Each preset's values are the values a controller made with that preset has.
    for preset in ("robust", "plain", "paper"):
        c = gaitgen.Controller("vdp", "tripod", preset=preset)
        for name in c.parameter_names:
            assert c.get(name) == table[name]["presets"]["vdp"][preset], (preset, name)


def test_learn_records_the_parameters_it_was_given():
    doc = gaitgen.learn("matsuoka", "tripod", iterations=10, kappa=0.03, tau1=0.6)
    assert doc["config"]["kappa"] == 0.03 and doc["config"]["cpg_params"]["tau1"] == 0.6


def test_parameters_given_at_construction_take_effect():
    c = gaitgen.Controller("vdp", "tripod", zeta=1.0, psi=2.0)
    assert c.get("zeta") == 1.0 and c.get("psi") == 2.0


def test_switch_to_the_coupled_network_keeps_the_learned_state():
    c = gaitgen.Controller("matsuoka", "transition", seed=1)
    c.step(20000)
    a, phases = c.a, c.phases
    c.switch_cpg("coupled-matsuoka")
    assert c.kind == "coupled-matsuoka" and c.a == a and np.array_equal(c.phases, phases)
    with pytest.raises(ValueError, match="dimension"):
        c.switch_cpg("vdp")


def test_evaluate_kick_and_gait():
    c = gaitgen.Controller("matsuoka", "tripod", seed=1)
    c.step(20000)
    m = c.evaluate()
    assert m["frequency_error"] < 0.01
    c.kick([0.5, 0, 0, 0])
    with pytest.raises(ValueError, match="kick"):
        c.kick([1.0])
    c.set_gait("wave")
    with pytest.raises(ValueError, match=r"set_gait 'x': expected one of tripod, transition, wave for 6 legs"):
        c.set_gait("x")


def test_bad_counts_raise():
    c = gaitgen.Controller()
    with pytest.raises(ValueError):
        c.step(0)
    with pytest.raises(ValueError):
        c.step(-3)


def test_a_four_legged_controller_is_the_one_learn_makes_with_the_same_flags(cli_json):
    c = gaitgen.Controller("matsuoka", "trot", seed=3, legs=4)
    assert c.legs == 4
    outputs, triggers = c.step(3000)
    assert outputs.shape == (3000, 4) and triggers.shape == (3000, 4)
    assert c.phases.shape == (4,) and c.centers.shape == (4, 4)
    doc = cli_json("learn", "--cpg", "matsuoka", "--legs", "4", "--gait", "trot", "--iterations", "3000", "--seed", "3")
    assert c.phases.tolist() == doc["learned"]["phases"]
    assert c.centers.tolist() == doc["learned"]["centers"]
    assert c.a == doc["learned"]["a"]
    # The leg count's default gait (trot for four legs), as `learn --legs 4` without --gait.
    assert np.array_equal(gaitgen.Controller("matsuoka", seed=3, legs=4).step(3000)[0], outputs)


def test_a_random_start_and_lost_legs_are_the_ones_learn_makes(cli_json):
    c = gaitgen.Controller("vdp", "tripod", seed=7, random_cpg_state=0.5, legs_lost=[1])
    c.step(2000)
    doc = cli_json("learn", "--cpg", "vdp", "--gait", "tripod", "--iterations", "2000", "--seed", "7",
                   "--random-cpg-state", "0.5", "--legs-lost", "1")
    assert c.centers.tolist() == doc["learned"]["centers"]
    assert c.pivot.tolist() == doc["learned"]["pivot"]
    assert c.a == doc["learned"]["a"]
    # Without random_cpg_state the same seed starts the CPG elsewhere, so the centres differ.
    fixed = gaitgen.Controller("vdp", "tripod", seed=7, legs_lost="1")
    fixed.step(2000)
    assert fixed.centers.tolist() != doc["learned"]["centers"]
    # A lost leg never lifts off; the others do.
    _, triggers = c.step(4000)
    assert not triggers[:, 1].any() and triggers[:, 0].any()


def test_gait_names_and_leg_counts_are_checked_for_the_controllers_legs(cli):
    with pytest.raises(ValueError, match=r"--legs 5: expected an even number of legs from 4 to 8"):
        gaitgen.Controller("matsuoka", legs=5)
    with pytest.raises(ValueError, match=r"--gait 'tripod': expected one of trot, walk, wave for 4 legs"):
        gaitgen.Controller("matsuoka", "tripod", legs=4)
    with pytest.raises(ValueError, match=r"--random-cpg-state -1"):
        gaitgen.Controller("matsuoka", random_cpg_state=-1)
    c = gaitgen.Controller("matsuoka", legs=4)
    with pytest.raises(ValueError, match=r"set_gait 'tripod': expected one of trot, walk, wave for 4 legs"):
        c.set_gait("tripod")
    c.set_gait("walk")
    assert c.legs == 4


def test_the_default_preset_is_robust_and_the_retired_name_default_is_refused():
    table = {r["name"]: r for r in gaitgen.parameter_ranges()}
    c = gaitgen.Controller("vdp", "tripod")
    assert c.get("trigger_dominance") == table["trigger_dominance"]["presets"]["vdp"]["robust"] > 0
    assert c.get("fallback_lift_off") == gaitgen.Controller("vdp", "tripod", preset="robust").get("fallback_lift_off")
    assert gaitgen.Controller("vdp", "tripod", preset="plain").get("trigger_dominance") == 0
    with pytest.raises(ValueError, match="the default is now 'robust', and the former default is 'plain'"):
        gaitgen.Controller("vdp", "tripod", preset="default")
    assert gaitgen.learn("matsuoka", "tripod", iterations=10)["preset"] == "robust"
