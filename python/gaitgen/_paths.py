"""Where the package finds the ``gaitgen`` command and the robot model, in a build tree and in an
installed prefix."""

import os
import shutil
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def _candidates_prefixes():
    """Folders that may hold bin/ and share/: the build tree (<build>/python/gaitgen) and an
    install prefix (<prefix>/lib/python3*/{site,dist}-packages/gaitgen)."""
    return [_HERE.parents[1], _HERE.parents[3]] if len(_HERE.parents) > 3 else [_HERE.parents[1]]


def gaitgen_binary():
    """The ``gaitgen`` executable: $GAITGEN_BINARY, the one built or installed beside this package,
    or the first on PATH. Raises FileNotFoundError naming where it looked."""
    env = os.environ.get("GAITGEN_BINARY")
    if env:
        if os.access(env, os.X_OK) and os.path.isfile(env):
            return env
        raise FileNotFoundError(f"GAITGEN_BINARY '{env}': not an executable file")
    looked = []
    for prefix in _candidates_prefixes():
        candidate = prefix / "bin" / "gaitgen"
        looked.append(str(candidate))
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    found = shutil.which("gaitgen")
    if found:
        return found
    raise FileNotFoundError("gaitgen executable not found; looked at " + ", ".join(looked) +
                            " and PATH (set GAITGEN_BINARY to its path)")


def default_urdf():
    """The robot model installed beside this package (<prefix>/share/gaitgen/models/...), or ""
    to let the library choose (its build tree's models/ or $GAITGEN_MODELS_DIR)."""
    if os.environ.get("GAITGEN_MODELS_DIR"):
        return ""
    for prefix in _candidates_prefixes():
        candidate = prefix / "share" / "gaitgen" / "models" / "phantomx" / "phantomx.urdf"
        if candidate.is_file():
            return str(candidate)
    return ""
