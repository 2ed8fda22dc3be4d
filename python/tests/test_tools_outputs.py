"""The output rules of the Python tools (tools/paper-figures, lib/world/tools/gait_diagram.py):
bad input exits 2 with the flag named; an input, a link or a folder is never replaced."""

import os
import subprocess
import sys

from conftest import PYTHON_DIR, REPO

DIAGRAM = REPO / "lib" / "world" / "tools" / "gait_diagram.py"
FIGURES = REPO / "tools" / "paper-figures"


def _trace(path):
    """A minimal walk trace: the columns gait_diagram needs, 0..12 s."""
    header = "t,x,y," + ",".join(f"contact{i}" for i in range(1, 7))
    rows = [f"{k / 100:.2f},{k / 1000:.3f},0," + ",".join("1" if (k // 50 + i) % 2 else "0" for i in range(6))
            for k in range(1, 1201)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def _diagram(*args):
    return subprocess.run([sys.executable, str(DIAGRAM), *map(str, args)], capture_output=True, text=True, check=False)


def _figures(*args):
    env = dict(os.environ, GAITGEN_PYTHON_DIR=str(PYTHON_DIR))
    return subprocess.run([sys.executable, str(FIGURES), *map(str, args)], capture_output=True, text=True, env=env,
                          check=False)


def test_gait_diagram_refuses_its_input_links_and_folders(tmp_path):
    trace = _trace(tmp_path / "walk.csv")
    before = trace.read_bytes()
    done = _diagram(trace, trace, "--from", 10, "--to", 11)
    assert done.returncode == 2 and "input" in done.stderr, done.stderr
    assert trace.read_bytes() == before
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    (tmp_path / "link.svg").symlink_to(victim)
    (tmp_path / "dangling.svg").symlink_to(tmp_path / "nowhere")
    (tmp_path / "folder.svg").mkdir()
    for out in ("link.svg", "dangling.svg", "folder.svg"):
        done = _diagram(trace, tmp_path / out)
        assert done.returncode == 2, (out, done.stderr)
        assert "Traceback" not in done.stderr, done.stderr
    assert victim.read_text() == "keep"
    assert not (tmp_path / "nowhere").exists()


def test_gait_diagram_usage_errors_exit_2_and_name_the_value(tmp_path):
    trace = _trace(tmp_path / "walk.csv")
    done = _diagram(trace, tmp_path / "o.svg", "--from", "nan")
    assert done.returncode == 2 and "--from nan" in done.stderr, done.stderr
    done = _diagram(tmp_path / "missing.csv", tmp_path / "o.svg")
    assert done.returncode == 2 and "missing.csv" in done.stderr, done.stderr
    done = _diagram(trace, tmp_path / "o.svg", "--from", 10, "--to", 11)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "o.svg").read_text().startswith("<svg")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.svg", "walk.csv"]  # no temporary left


def test_paper_figures_refuses_bad_out_and_values_before_running(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    linked = tmp_path / "figsym"
    linked.mkdir()
    (linked / "numbers.json").symlink_to(victim)
    (tmp_path / "afile").write_text("x")
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    cases = [(["--out", linked, "--quick"], "numbers.json"),
             (["--out", "", "--quick"], "--out"),
             (["--out", tmp_path / "dangling", "--quick"], "--out"),
             (["--out", tmp_path / "afile" / "sub", "--quick"], "--out"),
             (["--out", tmp_path / "a", "--iterations", "0"], "--iterations 0"),
             (["--out", tmp_path / "b", "--seed", str(2**64)], "--seed")]
    for args, named in cases:
        done = _figures(*args)
        assert done.returncode == 2, (args, done.stderr)
        assert named in done.stderr and "Traceback" not in done.stderr, (args, done.stderr)
    assert victim.read_text() == "keep"
    assert not (tmp_path / "b").exists() and not (tmp_path / "nowhere").exists()


def test_bench_refuses_zero_repeats():
    env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR))
    done = subprocess.run([sys.executable, str(REPO / "python" / "bench" / "bench_step.py"), "--repeats", "0"],
                          capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 2 and "--repeats 0" in done.stderr and "Traceback" not in done.stderr, done.stderr


def test_a_missing_numpy_is_reported_when_the_controller_is_made():
    # sys.modules["numpy"] = None makes NumPy unimportable, as in an interpreter without it.
    code = ("import sys; sys.modules['numpy'] = None; import gaitgen\n"
            "try:\n    gaitgen.Controller()\nexcept ModuleNotFoundError as e:\n    print('refused:', e)\n")
    env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 0, done.stderr
    assert "refused: gaitgen.Controller needs NumPy" in done.stdout, done.stdout
