"""tools/paper-figures at reduced length: every figure and every number is produced."""

import html
import json
import os
import re
import subprocess
import sys

from conftest import PYTHON_DIR, REPO

FIGURES = range(4, 12)


def test_quick_run_writes_every_figure_number_and_verdict(tmp_path):
    out = tmp_path / "figures"
    env = dict(os.environ, GAITGEN_PYTHON_DIR=str(PYTHON_DIR))
    done = subprocess.run([sys.executable, str(REPO / "tools" / "paper-figures"), "--out", str(out), "--quick"],
                          capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 0, done.stderr
    page = (out / "index.html").read_text(encoding="utf-8")
    numbers = json.loads((out / "numbers.json").read_text(encoding="utf-8"))
    assert numbers["iterations"] == 4000
    assert [f["figure"] for f in numbers["figures"]] == list(FIGURES)
    for f in numbers["figures"]:
        n = f["figure"]
        assert f"<section id='fig{n}'>" in page
        for preset in ("robust", "paper"):
            png = out / f["files"][preset]
            assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
            assert png.stat().st_size > 10_000, png
            assert isinstance(f["verdict"][preset], bool)
        assert f"src='{f['files']['robust']}'" in page
        assert f["numbers"], n
        for label, values in f["numbers"]:
            for preset in ("robust", "paper"):
                assert values.get(preset) is not None, (n, label, preset)
            assert html.escape(label) in page, label
        section = page.split(f"<section id='fig{n}'>")[1].split("</section>")[0]
        assert len(re.findall(r">(holds|differs)<", section)) == 2, n


def test_bad_arguments_exit_2(tmp_path):
    script = str(REPO / "tools" / "paper-figures")
    done = subprocess.run([sys.executable, script, "--out", str(tmp_path / "x"), "--iterations", "10"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 2 and "--iterations 10" in done.stderr
    (tmp_path / "file").write_text("")
    done = subprocess.run([sys.executable, script, "--out", str(tmp_path / "file")], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 2 and "not a folder" in done.stderr
