"""gaitgen from Python: the self-organizing CPG-RBF gait generator and its simulated hexapod.

* :func:`learn` runs one learning run and returns what ``gaitgen learn --json`` writes, as a dict.
* :class:`Controller` steps a controller in C++ and returns its leg outputs and lift-off triggers
  as NumPy arrays; its learned state (``a``, ``phases``, ``centers``, ``pivot``, ``epsilon``) is
  readable and its parameters are set by the names and ranges of ``--set``.
* :class:`Walker` walks the Bullet hexapod on the learned rhythm: ``step``, ``observe``,
  ``measures`` (what ``gaitgen walk --json`` writes) and the world's events.
* :mod:`gaitgen.env` has :class:`~gaitgen.env.GaitEnv`, an environment with Gymnasium's API whose
  action is the CPG's parameters.
* :mod:`gaitgen.robustness` runs a robustness suite and loads its results.

Bad input raises ValueError with the message the command line prints for the same value (it names
the command line's flag, e.g. ``--cpg 'x': expected one of matsuoka, vdp, coupled-matsuoka``).
NumPy is needed for the arrays; ``import gaitgen`` itself does not import it, but
:class:`Controller` and :class:`Walker` check for it when made (an interpreter without NumPy, e.g.
a pyenv one first on PATH, fails there with a message rather than at the first step).
"""

import importlib.util as _importlib_util
import json as _json
import sys as _sys

from . import _gaitgen
from ._paths import default_urdf as _default_urdf

__all__ = ["learn", "Controller", "Walker", "parameter_ranges", "isa", "__version__", "LEGS"]

__version__ = _gaitgen.version

#: Number of legs; leg index i is the paper's leg i + 1 (1, 2 front; 3, 4 hind; 5, 6 middle; even
#: indices are left legs).
LEGS = 6


def _need_numpy(what):
    """Raises ModuleNotFoundError naming the interpreter when NumPy is missing (the C++ arrays need it)."""
    if _importlib_util.find_spec("numpy") is None:
        raise ModuleNotFoundError(f"gaitgen.{what} needs NumPy, which {_sys.executable} does not have "
                                  "(install python3-numpy, or run the interpreter that has it)", name="numpy")


def isa():
    """The SIMD code path the controller step runs on this CPU ("avx512", "avx2" or "generic")."""
    return _gaitgen.isa()


def parameter_ranges():
    """Every parameter ``--set`` (and :meth:`Controller.set`) accepts, as a list of dicts with
    ``name``, ``symbol``, ``doc``, ``field``, ``lo``, ``lo_open``, ``hi``, ``hi_open``, ``unit``,
    ``text`` (the range as messages write it), ``paper`` (the paper's value, or None) and
    ``paper_note``, ``cpgs`` (the CPG kinds that have it) and ``presets`` (per CPG kind, each
    preset's value). The one registry the C++ checks use (``gaitgen parameters`` prints it)."""
    return list(_gaitgen.parameter_table())


def _seed_text(seed):
    """The seed as the command line would read it (an int, or its decimal text)."""
    if isinstance(seed, bool):
        raise ValueError(f"--seed '{seed}': expected an integer in [0, 18446744073709551615]")
    return str(seed)


def _value_text(value):
    """A parameter value as the text ``--set NAME=VALUE`` would carry (so messages match the CLI)."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    try:
        return repr(float(value))
    except (TypeError, ValueError):
        return str(value)


def _parameter_list(parameters):
    return [(str(name), _value_text(value)) for name, value in parameters.items()]


def _optional_float(value, flag):
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{flag} '{value}': expected a number") from None


_MAX_COUNT = 2**63 - 1  # what the C++ side's long holds (it checks its own, smaller, bounds)


def _count(value, flag):
    # A bool is not a count (True would be 1), as seed=True is not a seed.
    if isinstance(value, bool):
        raise ValueError(f"{flag} {value!r}: expected a positive integer, not a bool")
    if not isinstance(value, int):
        try:
            if float(value) != int(value):
                raise ValueError
            value = int(value)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"{flag} '{value}': expected a positive integer") from None
    if value > _MAX_COUNT:
        raise ValueError(f"{flag} {value}: expected a positive integer at most {_MAX_COUNT}")
    return value


def _legs_lost_text(legs_lost):
    """``legs_lost`` as ``--legs-lost`` takes it: "I,J" as given, or a list of indices joined.

    Anything else (a bare int, a bool, bytes, an index that is not an int) is a ValueError with
    the CLI's form of message, not a TypeError from joining it.
    """
    expected = "expected 'I,J' or a list of distinct leg indices"
    if legs_lost is None:
        return None
    if isinstance(legs_lost, str):
        if "\0" in legs_lost:
            raise ValueError(f"--legs-lost {legs_lost!r}: contains a NUL character; {expected}")
        return legs_lost
    if isinstance(legs_lost, (bool, int, float, bytes, bytearray)):
        raise ValueError(f"--legs-lost {legs_lost!r}: {expected}")
    try:
        items = list(legs_lost)
    except TypeError:
        raise ValueError(f"--legs-lost {legs_lost!r}: {expected}") from None
    for i in items:
        if isinstance(i, bool) or not isinstance(i, int):
            raise ValueError(f"--legs-lost {legs_lost!r}: leg {i!r} is not an integer index; {expected}")
    return ",".join(str(i) for i in items)


def _random_cpg_state(value):
    """``random_cpg_state`` as ``--random-cpg-state`` takes it: None is the default 0 (the fixed
    start); a bool is refused as ``legs=True`` is; the range is checked by the C++ side."""
    if value is None:
        return 0.0
    if isinstance(value, bool):
        raise ValueError(f"--random-cpg-state {value!r}: expected a number, not a bool")
    return _optional_float(value, "--random-cpg-state")


def learn(cpg="matsuoka", gait=None, iterations=20000, seed=1, preset="robust", *, ordering=None, zeta=None,
          a0=None, dt=0.01, random_cpg_state=0.0, legs=6, duty=None, legs_lost=None, **parameters):
    """Runs one learning run and returns the document ``gaitgen learn --json`` writes, as a dict.

    The arguments are the command's flags: ``cpg`` ("matsuoka", "vdp", "coupled-matsuoka"),
    ``gait`` ("tripod", "transition", "wave"; "trot", "walk" for four legs; default β = 1/2),
    ``legs`` (even, 4..8), ``duty`` (β in [0.5, 1) instead of a named gait), ``legs_lost``
    (indices "I,J" or a list of them, legs carrying no load), ``iterations`` (Euler steps), ``seed`` (integer in
    [0, 2^64 - 1]), ``preset`` ("robust", the default; "plain" or "paper"), ``ordering`` ("paper", "wrapped", "sine";
    default the preset's), ``zeta`` (Van der Pol only), ``a0`` (initial a), ``dt``, ``random_cpg_state`` (``--random-cpg-state``: a random CPG start
    drawn from the seed, as the robustness suite's), and any
    parameter ``--set`` accepts as a keyword (``kappa=0.05``). The keys are ``command``,
    ``version``, ``seed``, ``iterations``, ``dt``, ``preset``, ``isa``, ``config``, ``diverged``,
    ``diverged_at_step``, ``random_cpg_state``, ``learned`` (``a``, ``phases``, ``centers``, ``pivot``, ``epsilon``,
    ``s``, ``pulses``), ``metrics`` and ``wall_time_s``; a diverged run is reported in
    ``diverged``, not raised. Raises ValueError for bad input, with the CLI's message.
    """
    text = _gaitgen.learn(str(cpg), None if gait is None else str(gait), _count(iterations, "--iterations"),
                          _seed_text(seed), str(preset), ordering, _optional_float(zeta, "--zeta"),
                          _optional_float(a0, "--a0"), _optional_float(dt, "--dt"),
                          _random_cpg_state(random_cpg_state), _parameter_list(parameters),
                          _count(legs, "--legs"), _optional_float(duty, "--duty"), _legs_lost_text(legs_lost))
    return _json.loads(text)


class Controller:
    """A CPG-RBF controller stepping in C++.

    ``Controller(cpg, gait=None, seed=1, preset="robust", ordering=None, zeta=None, a0=None, dt=0.01,
    random_cpg_state=0.0, legs=6, duty=None, legs_lost=None, **parameters)`` takes the arguments of
    :func:`learn` (but no iteration count): it is the controller ``gaitgen learn`` makes, before its
    first step, so ``Controller(..., random_cpg_state=0.5)`` is the suite's random start of that
    seed. ``gait=None`` is the leg count's default (tripod for six legs, trot for four, β = 1/2
    otherwise). ``step(n)`` advances it. Every per-leg array has ``legs`` entries.
    """

    def __init__(self, cpg="matsuoka", gait=None, *, seed=1, preset="robust", ordering=None, zeta=None, a0=None,
                 dt=0.01, random_cpg_state=0.0, legs=6, duty=None, legs_lost=None, **parameters):
        _need_numpy("Controller")
        self._c = _gaitgen.Controller(str(cpg), None if gait is None else str(gait), _seed_text(seed), str(preset),
                                      ordering, _optional_float(zeta, "--zeta"), _optional_float(a0, "--a0"),
                                      _optional_float(dt, "--dt"), _parameter_list(parameters),
                                      _count(legs, "--legs"), _optional_float(duty, "--duty"),
                                      _legs_lost_text(legs_lost),
                                      _random_cpg_state(random_cpg_state))

    @property
    def legs(self):
        """The number of legs the controller drives (the length of every per-leg array)."""
        return self._c.legs

    def step(self, n=1):
        """Runs ``n`` steps in C++ and returns ``(outputs, triggers)``: NumPy arrays of shape
        ``(n, legs)``, the leg outputs φ(y; w_i) (float64, in (0, 1]) and the lift-off triggers (bool;
        a trigger marks the output peak of the step before) after each step."""
        return self._c.step(_count(n, "step n"))

    def record(self, n, every=1):
        """Runs ``n`` steps and returns a dict of NumPy arrays, one row every ``every`` steps:
        ``step``, ``a``, ``s``, ``epsilon``, ``p_sig``, ``phase_estimate``, ``pulse`` (n_rows,),
        ``phases``, ``outputs``, ``triggers`` (n_rows, legs; triggers merged since the last row),
        ``y``, ``pivot`` (n_rows, D) and ``centers`` (n_rows, legs, D)."""
        return self._c.record(_count(n, "record n"), _count(every, "record every"))

    def snapshot(self):
        """The whole learned state and the last step's signals, as a dict (see the properties)."""
        return self._c.snapshot()

    @property
    def a(self):
        """The learned frequency a (eq. 9), 1/time unit."""
        return self._c.snapshot()["a"]

    @property
    def phases(self):
        """The lift-off phases φ_i (eq. 3), rad in [0, 2π), shape (legs,)."""
        return self._c.snapshot()["phases"]

    @property
    def centers(self):
        """The leg RBF centres w_i (eq. 1), shape (legs, D), state units."""
        return self._c.snapshot()["centers"]

    @property
    def pivot(self):
        """The pivot centre w_sig (eq. 4), shape (D,)."""
        return self._c.snapshot()["pivot"]

    @property
    def epsilon(self):
        """The pivot's neighbourhood radius ε (eq. 6), state units."""
        return self._c.snapshot()["epsilon"]

    @property
    def s(self):
        """The descending variable s (eq. 8)."""
        return self._c.snapshot()["s"]

    @property
    def y(self):
        """The CPG state the RBF neurons see, shape (D,)."""
        return self._c.snapshot()["y"]

    @property
    def steps(self):
        """Steps taken since the start."""
        return self._c.snapshot()["steps"]

    @property
    def dim(self):
        """D, the dimension of the CPG state (4 Matsuoka, 2 Van der Pol)."""
        return self._c.snapshot()["dim"]

    @property
    def kind(self):
        """The CPG kind: "matsuoka", "vdp" or "coupled-matsuoka"."""
        return self._c.kind

    @property
    def dt(self):
        """The Euler step, time units."""
        return self._c.dt

    @property
    def parameter_names(self):
        """The names :meth:`set` and :meth:`get` accept for this CPG kind."""
        return list(self._c.names())

    def set(self, name, value):
        """Sets the named parameter (the names and ranges of ``--set``; e.g. ``set("kappa",
        0.05)``). Raises ValueError with the CLI's message for an unknown name or a value out of
        range, leaving the controller unchanged."""
        self._c.set(str(name), _value_text(value))

    def get(self, name):
        """The named parameter's current value. Raises ValueError for an unknown name."""
        return self._c.get(str(name))

    def switch_cpg(self, cpg):
        """Switches to another CPG kind keeping the learned state (Matsuoka ↔ coupled Matsuoka, the
        paper's perturbed scenario). Raises ValueError when the state dimensions differ."""
        self._c.switch_cpg(str(cpg))

    def set_gait(self, gait):
        """Replaces the gait pattern with a named gait of the controller's leg count (keeping its
        lost legs); the phases re-order from where they are."""
        self._c.set_gait(str(gait))

    def kick(self, delta):
        """Adds ``delta`` (D values) to the CPG state."""
        self._c.kick([float(v) for v in delta])

    def evaluate(self):
        """The learning evaluation now: the ``metrics`` of ``gaitgen learn --json`` (period
        measured, frequency error, order and timing error, peaks), as a dict. Runs a copy."""
        return _json.loads(self._c.evaluate())

    def __repr__(self):
        return f"gaitgen.Controller({self.kind!r}, steps={self.steps}, a={self.a:.6g})"


class Walker:
    """One walk of the simulated hexapod on the controller's rhythm (a fresh Bullet world).

    ``Walker(cpg, gait, seed=1, preset="robust", ordering=None, mode="learn-first",
    learn_iterations=20000, duration=60.0, cpg_time_per_second=None, friction=None, urdf=None,
    **parameters)`` takes the flags of ``gaitgen walk``; the constructor learns first (in
    "learn-first" mode) and settles the robot, as the command does before walking. ``step(n)`` then
    advances n physics steps of :attr:`physics_step` seconds.
    """

    def __init__(self, cpg="matsuoka", gait="tripod", *, seed=1, preset="robust", ordering=None, mode="learn-first",
                 learn_iterations=20000, duration=60.0, cpg_time_per_second=None, friction=None, urdf=None,
                 **parameters):
        _need_numpy("Walker")
        self._w = _gaitgen.Walker(str(cpg), str(gait), _seed_text(seed), str(preset), ordering, str(mode),
                                  _count(learn_iterations, "--learn-iterations"),
                                  _optional_float(duration, "--duration"),
                                  _optional_float(cpg_time_per_second, "--cpg-time-per-second"),
                                  _optional_float(friction, "--friction"),
                                  str(urdf) if urdf else _default_urdf(), _parameter_list(parameters))

    def step(self, n=1):
        """Advances ``n`` physics steps (fewer once the run diverged or the walk reached its
        ``duration``, as ``gaitgen walk`` ends there); returns the walking time, s."""
        return self._w.step(_count(n, "step n"))

    def observe(self):
        """The robot now, as a dict: ``time`` (s), ``position`` (3,) m and ``rpy`` (3,) rad of the
        body, ``joints`` (6, 3) rad (coxa, femur, tibia per leg), ``contacts`` (6,) bool (raw foot
        contact), ``swinging`` (6,) bool, the controller's ``a``, ``phase_estimate`` and
        ``outputs`` (6,), and ``diverged``."""
        return self._w.observe()

    def measures(self):
        """The measures so far: the document ``gaitgen walk --json`` writes (``distance_m``,
        ``fell``, ``duty_factor``, ``icr_violations``, ... and ``config``, ``measures``), a dict."""
        return _json.loads(self._w.measures())

    def push(self, force, duration):
        """Pushes the body centre with ``force`` (x, y, z in N, world frame, each within ±1e4) for
        ``duration`` seconds."""
        self._w.push([float(v) for v in force], float(duration))

    def disable_leg(self, leg):
        """Makes leg ``leg`` (0–5) go limp: its three servos apply no torque."""
        self._w.set_leg_enabled(int(leg), False)

    def enable_leg(self, leg):
        """Makes leg ``leg`` (0–5) hold and walk again."""
        self._w.set_leg_enabled(int(leg), True)

    def set_friction(self, mu):
        """Sets the ground's Coulomb friction coefficient, in (0, 10]."""
        self._w.set_friction(float(mu))

    def set_terrain(self, roughness, seed=1):
        """Replaces the ground: ``roughness`` in (0, 0.5] m gives a random heightfield from
        ``seed``, 0 a flat plane."""
        self._w.set_terrain(float(roughness), _seed_text(seed))

    def set(self, name, value):
        """Sets a controller parameter mid-walk (names and ranges of ``--set``)."""
        self._w.set(str(name), _value_text(value))

    def get(self, name):
        """A controller parameter's current value."""
        return self._w.get(str(name))

    def controller_state(self):
        """The controller's learned state and last signals (as :meth:`Controller.snapshot`)."""
        return self._w.snapshot()

    @property
    def time(self):
        """Walking time so far, s (settling and learning before it are not counted)."""
        return self._w.time

    @property
    def diverged(self):
        """Whether the simulation or the controller produced NaN or blew up."""
        return self._w.diverged

    @property
    def physics_step(self):
        """The fixed physics step, s."""
        return self._w.physics_step

    @property
    def fall_tilt(self):
        """Roll or pitch beyond which the robot counts as fallen, rad."""
        return self._w.fall_tilt

    @property
    def kind(self):
        """The CPG kind."""
        return self._w.kind

    def __repr__(self):
        return f"gaitgen.Walker({self.kind!r}, time={self.time:.2f} s)"


def __getattr__(name):
    """``gaitgen.env`` and ``gaitgen.robustness`` load on first use (env needs NumPy)."""
    if name in ("env", "robustness"):
        import importlib
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'gaitgen' has no attribute '{name}'")
