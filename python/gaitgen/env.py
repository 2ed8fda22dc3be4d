"""An environment with Gymnasium's API around the simulated hexapod, whose action is the CPG's
parameters: a learning agent perturbs or tunes the rhythm, and the CPG-RBF controller turns it
into a gait.

It follows ``gymnasium.Env`` (``reset(seed=...) -> (obs, info)``, ``step(action) -> (obs, reward,
terminated, truncated, info)``, ``observation_space``, ``action_space``) without needing Gymnasium:
when it is installed the spaces are ``gymnasium.spaces.Box`` and the class derives from
``gymnasium.Env``; otherwise :class:`Box`, a small stand-in with the same fields, describes them.
"""

import math

import numpy as np

import gaitgen

try:  # Gymnasium is optional.
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None


class Box:
    """A box in R^n (the part of ``gymnasium.spaces.Box`` this environment needs): ``low``,
    ``high`` (arrays), ``shape``, ``dtype``, ``sample()``, ``contains(x)`` and ``seed(n)``."""

    def __init__(self, low, high, dtype=np.float64):
        self.dtype = np.dtype(dtype)
        self.low = np.asarray(low, dtype=self.dtype)
        self.high = np.asarray(high, dtype=self.dtype)
        if self.low.shape != self.high.shape:
            raise ValueError(f"Box: low has shape {self.low.shape}, high {self.high.shape}; expected the same")
        self.shape = self.low.shape
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        """Seeds :meth:`sample`."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """A uniform sample (bounded axes) or a normal one (unbounded axes)."""
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        """Whether ``x`` has the box's shape and lies inside it."""
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


def _box(low, high, dtype):
    if _gym is not None:
        return _gym.spaces.Box(low=np.asarray(low, dtype=dtype), high=np.asarray(high, dtype=dtype), dtype=dtype)
    return Box(low, high, dtype)


#: The CPG parameters the action sets by default, per CPG kind.
DEFAULT_ACTION_PARAMETERS = {
    "matsuoka": ("tau1", "tau2"),
    "coupled-matsuoka": ("tau1", "tau2"),
    "vdp": ("zeta",),
}

#: Names of the observation's entries, in order.
OBSERVATION_NAMES = (
    ["height", "roll", "pitch", "heading"]
    + [f"joint{leg}_{j}" for leg in range(6) for j in ("coxa", "femur", "tibia")]
    + [f"contact{leg}" for leg in range(6)]
    + ["cos_phase", "sin_phase", "a"]
)


def _bounds(name, default, cpg):
    """The action bounds of one parameter: [default/2, 2·default] inside its valid range."""
    table = {r["name"]: r for r in gaitgen.parameter_ranges()}
    if name not in table or cpg not in table[name]["cpgs"]:
        raise ValueError(f"action parameter '{name}': not a parameter of the {cpg} CPG")
    r = table[name]
    lo, hi = (0.5 * default, 2.0 * default) if default > 0 else (2.0 * default, 0.5 * default)
    if default == 0:
        lo, hi = -1.0, 1.0
    # Keep strictly inside open bounds.
    lo = max(lo, math.nextafter(r["lo"], math.inf) if r["lo_open"] else r["lo"])
    hi = min(hi, math.nextafter(r["hi"], -math.inf) if r["hi_open"] else r["hi"])
    return lo, hi


class GaitEnv(_gym.Env if _gym is not None else object):
    """The hexapod walking on the CPG-RBF rhythm; the action sets CPG parameters.

    * action: a vector of the named parameters ``action_parameters`` (default
      :data:`DEFAULT_ACTION_PARAMETERS` for the CPG; any name ``--set`` accepts works), clipped to
      ``action_space`` — half to twice each parameter's default, inside its valid range — and
      applied before the next ``control_period`` seconds of walking;
    * observation: float64 vector of :data:`OBSERVATION_NAMES`: body height (m), roll, pitch,
      heading change (rad), 18 joint angles (rad), 6 foot contacts (0/1), cos and sin of the
      controller's phase estimate, and its learned frequency a;
    * reward: forward progress in the step, m, along the heading the walk started with (the sum
      over an episode is the walk's ``distance_m``);
    * terminated: the robot fell (or the simulation diverged); truncated: ``episode_seconds`` of
      walking have passed.

    Each ``reset`` builds a fresh world and controller and, in "learn-first" mode, learns
    ``learn_iterations`` steps standing before the first observation.
    """

    metadata = {"render_modes": []}

    def __init__(self, cpg="matsuoka", gait="tripod", *, action_parameters=None, episode_seconds=10.0,
                 control_period=0.1, seed=1, preset="robust", mode="learn-first", learn_iterations=20000,
                 **walker_options):
        self.cpg, self.gait, self.preset, self.mode = str(cpg), str(gait), str(preset), str(mode)
        self.learn_iterations = learn_iterations
        self.walker_options = dict(walker_options)
        if not (episode_seconds > 0 and math.isfinite(episode_seconds)):
            raise ValueError(f"episode_seconds {episode_seconds}: expected a finite time > 0 s")
        if not (control_period > 0 and math.isfinite(control_period)):
            raise ValueError(f"control_period {control_period}: expected a finite time > 0 s")
        self.episode_seconds = float(episode_seconds)
        self.control_period = float(control_period)
        self._seed = seed
        names = action_parameters if action_parameters is not None else DEFAULT_ACTION_PARAMETERS.get(self.cpg)
        if names is None:
            gaitgen.Controller(self.cpg, self.gait)  # raises the CLI's message for a bad CPG name
        self.action_parameters = tuple(names)
        probe = gaitgen.Controller(self.cpg, self.gait, preset=self.preset)
        self.default_action = np.array([probe.get(n) for n in self.action_parameters], dtype=np.float64)
        bounds = [_bounds(n, d, self.cpg) for n, d in zip(self.action_parameters, self.default_action)]
        self.action_space = _box([b[0] for b in bounds], [b[1] for b in bounds], np.float64)
        n_obs = len(OBSERVATION_NAMES)
        self.observation_space = _box(np.full(n_obs, -np.inf), np.full(n_obs, np.inf), np.float64)
        self.walker = None
        self._applied = None

    def _observation(self, o):
        joints = np.asarray(o["joints"], dtype=np.float64).reshape(-1)
        phase = o["phase_estimate"]
        return np.concatenate([
            [o["position"][2], o["rpy"][0], o["rpy"][1], self._heading_change(o["rpy"][2])],
            joints,
            np.asarray(o["contacts"], dtype=np.float64),
            [math.cos(phase), math.sin(phase), o["a"]],
        ])

    def _heading_change(self, yaw):
        return math.remainder(yaw - self._yaw0, 2 * math.pi)

    def reset(self, *, seed=None, options=None):
        """Starts a new walk (a fresh world; learning first in "learn-first" mode). ``seed`` seeds
        the controller's random initialisation (default: the constructor's). Returns ``(obs,
        info)``; ``info`` has ``time``, ``parameters`` and ``seed``."""
        if seed is not None:
            self._seed = seed
        if _gym is not None:
            super().reset(seed=seed)
        self.walker = gaitgen.Walker(self.cpg, self.gait, seed=self._seed, preset=self.preset, mode=self.mode,
                                     learn_iterations=self.learn_iterations, duration=self.episode_seconds,
                                     **self.walker_options)
        h = self.walker.physics_step
        # The walker steps whole physics steps: a period between them would silently be rounded.
        if abs(self.control_period / h - round(self.control_period / h)) > 1e-6 or self.control_period < h:
            raise ValueError(f"control_period {self.control_period}: expected a multiple of the physics step, {h} s")
        o = self.walker.observe()
        self._yaw0 = o["rpy"][2]
        self._forward = np.array([math.cos(self._yaw0), math.sin(self._yaw0)])
        self._position = np.asarray(o["position"], dtype=np.float64)
        self._applied = self.default_action.copy()
        return self._observation(o), self._info(o)

    def _info(self, o):
        return {"time": o["time"], "seed": self._seed,
                "parameters": dict(zip(self.action_parameters, (float(v) for v in self._applied)))}

    def step(self, action):
        """Applies ``action`` (clipped to ``action_space``) and walks ``control_period`` seconds.
        Returns ``(obs, reward, terminated, truncated, info)``; ``info`` adds ``fell``,
        ``distance_m`` and ``clipped`` (whether the action was outside the space)."""
        if self.walker is None:
            raise RuntimeError("GaitEnv.step before reset(): call reset() first")
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action: shape {a.shape}; expected {self.action_space.shape} "
                             f"(values of {', '.join(self.action_parameters)})")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action {a.tolist()}: expected finite values")
        clipped = np.clip(a, self.action_space.low, self.action_space.high)
        for i, name in enumerate(self.action_parameters):
            if clipped[i] != self._applied[i]:
                self.walker.set(name, float(clipped[i]))
                self._applied[i] = clipped[i]
        steps = max(1, round(self.control_period / self.walker.physics_step))
        self.walker.step(steps)
        o = self.walker.observe()
        position = np.asarray(o["position"], dtype=np.float64)
        reward = float(np.dot(position[:2] - self._position[:2], self._forward))
        self._position = position
        m = self.walker.measures()
        terminated = bool(m["fell"] or o["diverged"])
        truncated = bool(not terminated and o["time"] >= self.episode_seconds - 1e-9)
        info = self._info(o)
        info.update(fell=bool(m["fell"]), distance_m=m["distance_m"], clipped=bool(np.any(clipped != a)))
        return self._observation(o), reward, terminated, truncated, info

    def close(self):
        """Releases the world."""
        self.walker = None
