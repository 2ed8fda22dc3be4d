"""gaitgen.learn returns what `gaitgen learn --json` writes."""

import pytest

import gaitgen
from conftest import cli_message


def _without_wall_time(doc):
    doc = dict(doc)
    doc.pop("wall_time_s")
    return doc


@pytest.mark.parametrize("cpg,gait", [("matsuoka", "tripod"), ("vdp", "wave"), ("coupled-matsuoka", "transition")])
def test_learn_equals_the_cli_json(cli_json, cpg, gait):
    got = gaitgen.learn(cpg=cpg, gait=gait, iterations=3000, seed=7)
    want = cli_json("learn", "--cpg", cpg, "--gait", gait, "--iterations", "3000", "--seed", "7")
    assert _without_wall_time(got) == _without_wall_time(want)
    assert got["learned"]["a"] == want["learned"]["a"]


def test_learn_with_preset_parameters_ordering_zeta_and_a0(cli_json):
    got = gaitgen.learn("vdp", "tripod", iterations=2000, seed=3, preset="paper", ordering="sine", zeta=1.5, a0=0.1,
                        kappa=0.03)
    want = cli_json("learn", "--cpg", "vdp", "--gait", "tripod", "--iterations", "2000", "--seed", "3", "--preset",
                    "paper", "--ordering", "sine", "--zeta", "1.5", "--a0", "0.1", "--set", "kappa=0.03")
    assert _without_wall_time(got) == _without_wall_time(want)


def test_full_learning_run_learns_the_frequency():
    doc = gaitgen.learn("matsuoka", "transition")
    assert doc["diverged"] is False
    assert doc["metrics"]["frequency_error"] < 0.01
    assert doc["metrics"]["order_error"] < 1e-3
    assert len(doc["learned"]["phases"]) == 6
    assert len(doc["learned"]["centers"]) == 6 and len(doc["learned"]["centers"][0]) == 4


@pytest.mark.parametrize("kwargs,cli_args", [
    ({"cpg": "duffing"}, ["--cpg", "duffing"]),
    ({"gait": "gallop"}, ["--gait", "gallop"]),
    ({"preset": "fast"}, ["--preset", "fast"]),
    ({"ordering": "twisted"}, ["--ordering", "twisted"]),
    ({"seed": -1}, ["--seed", "-1"]),
    ({"seed": 2 ** 64}, ["--seed", str(2 ** 64)]),
    ({"pulse_threshold": 5}, ["--set", "pulse_threshold=5"]),
    ({"kappa": "abc"}, ["--set", "kappa=abc"]),
    ({"nosuch": 1}, ["--set", "nosuch=1"]),
    ({"zeta": 2.0}, ["--zeta", "2"]),
])
def test_bad_input_raises_value_error_with_the_cli_message(cli, kwargs, cli_args):
    with pytest.raises(ValueError) as e:
        gaitgen.learn(iterations=10, **kwargs)
    done = cli("learn", "--iterations", "10", *cli_args)
    assert str(e.value) in cli_message(done)


def test_a_bad_count_is_a_value_error():
    with pytest.raises(ValueError, match="--iterations"):
        gaitgen.learn(iterations=0)
    with pytest.raises(ValueError, match="--dt"):
        gaitgen.learn(iterations=10, dt=-1)


def test_parameter_ranges_are_the_cli_table():
    table = {r["name"]: r for r in gaitgen.parameter_ranges()}
    assert "kappa" in table and "matsuoka" in table["kappa"]["cpgs"]
    assert "zeta" in table and table["zeta"]["cpgs"] == ["vdp"]
    for r in table.values():
        assert r["lo"] <= r["hi"] and r["text"]


def test_a_random_cpg_start_equals_the_cli_json(cli_json):
    got = gaitgen.learn("matsuoka", "transition", iterations=3000, seed=7, random_cpg_state=0.5)
    want = cli_json("learn", "--cpg", "matsuoka", "--gait", "transition", "--iterations", "3000", "--seed", "7",
                     "--random-cpg-state", "0.5")
    assert got["random_cpg_state"] == 0.5
    assert _without_wall_time(got) == _without_wall_time(want)
    # A different start learns to a different state.
    assert got["learned"]["a"] != gaitgen.learn("matsuoka", "transition", iterations=3000, seed=7)["learned"]["a"]
