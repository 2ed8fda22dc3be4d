"""gaitgen.robustness: run a suite through the gaitgen command and load its results."""

import json

import pytest

from gaitgen import robustness

SUITE = """suite: python-test
description: Two short controller runs for the Python binding's test.
time_limit_s: 60
defaults:
  dt: 0.01
  seeds: {first: 1, count: 2}
scenarios:
  - name: matsuoka-tripod
    cpg: matsuoka
    gait: tripod
    duration: 250
"""


def test_run_and_load_results(tmp_path):
    suite = tmp_path / "suite.yaml"
    suite.write_text(SUITE)
    out = tmp_path / "report"
    done = robustness.run(suite, out, jobs=2)
    assert done.exit_code in (0, 1)
    assert (out / "report.html").is_file()
    assert len(done.runs) == 2
    assert {r["seed"] for r in done.runs} == {1, 2}
    again = robustness.load_results(out)
    assert again == done.results
    assert again["format"] == robustness.RESULTS_FORMAT


def test_a_bad_suite_raises_value_error_with_the_command_message(tmp_path, cli):
    suite = tmp_path / "bad.yaml"
    suite.write_text(SUITE.replace("cpg: matsuoka", "cpg: duffing"))
    with pytest.raises(ValueError) as e:
        robustness.run(suite, tmp_path / "out", jobs=1)
    assert "duffing" in str(e.value)
    direct = cli("robustness", "--suite", str(suite), "--out", str(tmp_path / "out2"))
    assert direct.returncode == 2 and str(e.value) in direct.stderr
    assert not (tmp_path / "out").exists()


def test_jobs_must_be_a_positive_integer(tmp_path):
    with pytest.raises(ValueError, match="--jobs"):
        robustness.run(None, tmp_path / "o", jobs=0)


def test_load_results_rejects_what_is_not_a_report(tmp_path):
    with pytest.raises(FileNotFoundError):
        robustness.load_results(tmp_path)
    (tmp_path / "results.json").write_text("[1, 2]")
    with pytest.raises(ValueError, match="expected a JSON object"):
        robustness.load_results(tmp_path)
    (tmp_path / "results.json").write_text(json.dumps({"format": "other/2", "runs": []}))
    with pytest.raises(ValueError, match="format"):
        robustness.load_results(tmp_path)
    (tmp_path / "results.json").write_text("{not json")
    with pytest.raises(ValueError, match="not JSON"):
        robustness.load_results(tmp_path)
