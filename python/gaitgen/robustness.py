"""The robustness suite from Python: :func:`run` runs ``gaitgen robustness`` (the same binary, from
an argument vector, never a shell) and :func:`load_results` reads a report folder's
``results.json``.

The suite runner forks one child per run with a time limit; running it as its own process keeps
that machinery (signals, process groups, staging of ``--out``) exactly as the command line has it.
"""

import json
import os
import subprocess
from dataclasses import dataclass, field

from ._paths import gaitgen_binary

#: The ``format`` a results.json must declare.
RESULTS_FORMAT = "gaitgen-robustness/1"


@dataclass
class SuiteRun:
    """What :func:`run` returns: the command's ``exit_code`` (0: every check passed; see the
    README for the others), the report folder ``out``, its ``results`` (as :func:`load_results`
    reads them), and the command's ``stdout`` and ``stderr``."""

    exit_code: int
    out: str
    results: dict = field(repr=False)
    stdout: str = field(repr=False, default="")
    stderr: str = field(repr=False, default="")

    @property
    def runs(self):
        """The list of runs in the results."""
        return self.results.get("runs", [])


def _command(suite, out, jobs, shard, force, binary):
    if not isinstance(jobs, int) or isinstance(jobs, bool) or jobs < 1:
        raise ValueError(f"--jobs '{jobs}': expected a positive integer")
    argv = [binary or gaitgen_binary(), "robustness"]
    if suite is not None:
        argv += ["--suite", os.fspath(suite)]
    argv += ["--out", os.fspath(out), "--jobs", str(jobs)]
    if shard is not None:
        argv += ["--shard", str(shard)]
    if force:
        argv.append("--force")
    return argv


def run(suite, out, jobs=1, *, shard=None, force=False, binary=None, timeout=None):
    """Runs the suite file ``suite`` (None: the default suite) into the report folder ``out``
    with ``jobs`` parallel runs, as ``gaitgen robustness --suite SUITE --out OUT --jobs N``.

    ``shard`` ("I/N") runs one shard; ``force`` replaces a folder that is not a gaitgen report;
    ``binary`` names the ``gaitgen`` executable (default: the one beside this package, or
    $GAITGEN_BINARY). Returns a :class:`SuiteRun`. Raises ValueError with the command's message
    when it rejects its input (exit 2: a bad suite file, a bad ``out``), and RuntimeError when it
    writes no report (interrupted, crashed).
    """
    argv = _command(suite, out, jobs, shard, force, binary)
    done = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, check=False)
    if done.returncode == 2:
        raise ValueError(done.stderr.strip() or f"gaitgen robustness exited 2 ({argv})")
    results_path = os.path.join(os.fspath(out), "results.json")
    if not os.path.isfile(results_path):
        raise RuntimeError(f"gaitgen robustness exited {done.returncode} and wrote no {results_path}: "
                           f"{done.stderr.strip()}")
    return SuiteRun(done.returncode, os.fspath(out), load_results(out), done.stdout, done.stderr)


def load_results(directory):
    """Reads ``DIRECTORY/results.json`` of a robustness report and returns it as a dict (``format``,
    ``runs``, ...). Raises FileNotFoundError when it is missing and ValueError, naming the file
    and the problem, when it is not a gaitgen results document. Only that one file is read; no
    path inside it is followed."""
    path = os.path.join(os.fspath(directory), "results.json")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no results.json (expected a gaitgen robustness report folder)")
    with open(path, encoding="utf-8") as f:
        try:
            doc = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not JSON ({e})") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: expected a JSON object, got {type(doc).__name__}")
    if doc.get("format") != RESULTS_FORMAT:
        raise ValueError(f"{path}: format: '{doc.get('format')}'; expected '{RESULTS_FORMAT}'")
    if not isinstance(doc.get("runs"), list):
        raise ValueError(f"{path}: runs: expected a list")
    return doc
