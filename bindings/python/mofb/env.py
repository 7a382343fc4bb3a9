"""Multi-objective environments: libmofb's built-ins and your own Python ones.

The conventions are MO-Gymnasium's: reset() returns (observation, info), step() returns
(observation, vector_reward, terminated, truncated, info), and pareto_front(gamma) gives the
known Pareto front of a benchmark.
"""
from __future__ import annotations

import contextlib
import copy
import threading
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from . import _arrays, capi
from ._handle import HandleOwner

_OBS_MODES = {"raw": capi.MOFB_OBS_RAW, "scaled": capi.MOFB_OBS_SCALED}


def builtin_ids() -> List[str]:
    """The ids of libmofb's built-in environments: those with discrete actions, then those with
    continuous actions."""
    return [capi.mofb_env_builtin_id_all(i) for i in range(capi.mofb_env_builtin_count_all())]


def registered_ids() -> List[str]:
    """The ids that plugins registered (e.g. "mo-hopper-2d-v4" and "mo-halfcheetah-v4" when the
    MuJoCo plugin, package mofb-plugin-mujoco, is installed), in registration order. make()
    accepts them like the built-in ones."""
    return [capi.mofb_env_registered_id(i) for i in range(capi.mofb_env_registered_count())]


def make(env_id: str, *, obs_mode: str = "raw", max_steps: int = 0) -> "Env":
    """Creates a built-in environment, like gymnasium.make: "dst-convex", "dst-concave",
    "dst-mirrored", "ftn-5", "ftn-6", "ftn-7" (or the MO-Gymnasium ids, such as
    "deep-sea-treasure-v0"). obs_mode "scaled" gives coordinates in about [0, 1];
    max_steps overrides the registered step limit (0 keeps it)."""
    if not isinstance(env_id, str):
        raise TypeError(f"env_id must be a str, not {type(env_id).__name__}")
    if obs_mode not in _OBS_MODES:
        raise ValueError(f"obs_mode is {obs_mode!r}, expected one of {sorted(_OBS_MODES)}")
    options = capi.mofb_env_options()
    options.obs_mode = _OBS_MODES[obs_mode]
    options.max_steps = _arrays.count(max_steps, "max_steps")
    return Env(capi.mofb_env_create(env_id, options))


_REAL = "biuf"  # the numpy kinds a step's observation and reward may have


class _CallbackErrors:
    """The first exception that any copy of one Python environment raised. Copies may step on
    an extraction job's worker threads, where an exception has no Python caller; while a job
    runs (collecting()) the C layer leaves such exceptions here, and the job re-raises the
    first one to its caller, traceback included."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._first: Optional[BaseException] = None
        self._collectors = 0

    @property
    def collecting(self) -> bool:
        return self._collectors > 0

    def record(self, error: BaseException) -> None:
        with self._lock:
            if self._first is None:
                self._first = error

    def take(self) -> Optional[BaseException]:
        with self._lock:
            first, self._first = self._first, None
        return first

    @contextlib.contextmanager
    def collected(self) -> Iterator[None]:
        """Around a library call that may step copies on other threads: a CallbackError it
        raises is replaced by the exception a copy raised."""
        self.take()
        with self._lock:
            self._collectors += 1
        try:
            yield
        except capi.CallbackError as error:
            first = self.take()
            if first is None:
                raise
            first.add_note(f"libmofb: {error}")
            raise first from None
        finally:
            with self._lock:
                self._collectors -= 1
            self.take()


class _PythonEnvAdapter:
    """Turns a Gymnasium-style object into the methods the C callbacks call, with every value
    checked: reset(seed) -> observation, step(action) -> (obs, reward, terminated, truncated),
    and clone() -> an adapter around a deep copy. Exceptions are also recorded in `errors`,
    which every clone shares."""

    def __init__(self, env: Any, obs_dim: int, reward_dim: int,
                 errors: Optional[_CallbackErrors] = None, feature_dim: int = 0):
        self.env = env
        self.obs_dim = obs_dim
        self.reward_dim = reward_dim
        self.feature_dim = feature_dim
        self.errors = errors if errors is not None else _CallbackErrors()
        # What step_batch calls per copy: the object's own step, or for a Gymnasium object the
        # wrapped environment's step with the adapter's conversions applied to the whole batch.
        gymnasium = isinstance(env, _GymnasiumAdapter)
        self._raw_step = env.raw_step() if gymnasium else env.step
        self._finish = env.finish if gymnasium else None

    def reset(self, seed: int) -> np.ndarray:
        try:
            result = self.env.reset(seed=seed)
            if isinstance(result, tuple) and len(result) == 2 and isinstance(result[1], dict):
                result = result[0]
            return _arrays.floats(result, "reset()'s observation", (self.obs_dim,))
        except BaseException as error:
            self.errors.record(error)
            raise

    def step(self, action: Any) -> Tuple[np.ndarray, np.ndarray, bool, bool]:
        """An int, or for continuous actions a float64 array the library checked to lie in
        the declared box."""
        try:
            return self._checked(self.env.step(action))
        except BaseException as error:
            self.errors.record(error)
            raise

    def outcome_features(self) -> np.ndarray:
        try:
            return _arrays.floats(self.env.outcome_features(), "outcome_features()",
                                  (self.feature_dim,))
        except BaseException as error:
            self.errors.record(error)
            raise

    def _checked(self, result: Any) -> Tuple[np.ndarray, np.ndarray, bool, bool]:
        """One step's result, every value checked (with the error naming what is wrong)."""
        if not isinstance(result, tuple) or len(result) not in (4, 5):
            raise TypeError("step() must return (observation, reward, terminated, "
                            "truncated[, info]), not " + type(result).__name__)
        obs = _arrays.floats(result[0], "step()'s observation", (self.obs_dim,))
        reward = _arrays.floats(result[1], "step()'s reward", (self.reward_dim,))
        return obs, reward, bool(result[2]), bool(result[3])

    # The batched callbacks: the copies of one chunk in one call from C, so that the GIL and
    # the crossing into Python are paid once per chunk and step rather than once per copy.
    batched = True

    def reset_batch(self, adapters: List["_PythonEnvAdapter"], seeds: np.ndarray) -> np.ndarray:
        obs = np.empty((len(adapters), self.obs_dim))
        for i, (adapter, seed) in enumerate(zip(adapters, seeds.tolist())):
            obs[i] = adapter.reset(seed)
        return obs.ravel()

    def step_batch(self, adapters: List["_PythonEnvAdapter"],
                   actions: np.ndarray) -> Tuple[np.ndarray, ...]:
        n = len(adapters)
        try:
            results = [adapter._raw_step(action)
                       for adapter, action in zip(adapters, actions.tolist())]
            stacked = self._stacked(results, n)
            if stacked is not None:
                return stacked
            # Something is unusual (or wrong): row by row, with the checks of step().
            finish = self._finish
            rows = [self._checked(finish(r) if finish else r) for r in results]
        except BaseException as error:
            self.errors.record(error)
            raise
        obs = np.array([r[0] for r in rows]).reshape(n * self.obs_dim)
        rewards = np.array([r[1] for r in rows]).reshape(n * self.reward_dim)
        flags = np.array([(r[2], r[3]) for r in rows], dtype=np.float64).reshape(n, 2)
        return obs, rewards, flags[:, 0].copy(), flags[:, 1].copy()

    def _stacked(self, results: List[Any], n: int) -> Optional[Tuple[np.ndarray, ...]]:
        """The batch's results as four arrays in one conversion each, when every row is what
        step() accepts in its common form: a plain 4- or 5-tuple of real arrays of the right
        shapes (a Gymnasium observation of any shape with obs_dim values). None otherwise, and
        the caller checks the rows one by one. Converting the batch at once rather than each
        row halves what a batched step costs in Python."""
        try:
            width = len(results[0])
            if width not in (4, 5) or not all(type(r) is tuple and len(r) == width
                                               for r in results):
                return None
            columns = list(zip(*results))
            if width == 4 and self._finish is not None and isinstance(columns[3][0], dict):
                return None  # gym < 0.26's (obs, reward, done, info): the adapter's own rule
            obs, rewards = np.asarray(columns[0]), np.asarray(columns[1])
            if obs.dtype.kind not in _REAL or rewards.dtype.kind not in _REAL:
                return None
            if self._finish is not None:
                obs = obs.reshape(n, -1)  # the adapter flattens Box observations
            if obs.shape != (n, self.obs_dim) or rewards.shape != (n, self.reward_dim):
                return None
            terminated = np.fromiter(map(bool, columns[2]), dtype=np.float64, count=n)
            truncated = np.fromiter(map(bool, columns[3]), dtype=np.float64, count=n)
        except Exception:  # noqa: BLE001 - anything unusual goes the checked way
            return None
        return (np.ascontiguousarray(obs, dtype=np.float64).ravel(),
                np.ascontiguousarray(rewards, dtype=np.float64).ravel(), terminated, truncated)

    def clone(self) -> "_PythonEnvAdapter":
        try:
            env = copy.deepcopy(self.env)
        except BaseException as error:
            self.errors.record(error)
            raise
        return _PythonEnvAdapter(env, self.obs_dim, self.reward_dim, self.errors,
                                 self.feature_dim)


def _can_deep_copy(env: Any) -> bool:
    try:
        copy.deepcopy(env)
        return True
    except Exception:  # noqa: BLE001 - any failure means "not clonable"
        return False


def _space_of(env: Any, attribute: str) -> Any:
    """env.<attribute>, or env.unwrapped.<attribute> when the wrappers do not forward it."""
    space = getattr(env, attribute, None)
    if space is None:
        space = getattr(getattr(env, "unwrapped", None), attribute, None)
    if space is None:
        raise ValueError(f"the environment has no {attribute}")
    return space


def _max_episode_steps(env: Any) -> Optional[int]:
    """The step limit of the outermost TimeLimit wrapper, else of env.spec."""
    layer, seen = env, 0
    while layer is not None and seen < 64:
        limit = getattr(layer, "_max_episode_steps", None)
        if limit is not None:
            return int(limit)
        layer, seen = getattr(layer, "env", None), seen + 1
    spec = getattr(env, "spec", None) or getattr(getattr(env, "unwrapped", None), "spec", None)
    limit = getattr(spec, "max_episode_steps", None)
    return int(limit) if limit is not None else None


def _observation_layout(space: Any) -> Tuple[int, Any]:
    """(obs_dim, (low, high) or False) of a Box, Discrete or MultiDiscrete observation space."""
    if hasattr(space, "nvec"):  # MultiDiscrete: one integer coordinate per entry
        nvec = np.asarray(space.nvec, dtype=np.float64).ravel()
        start = np.asarray(getattr(space, "start", 0), dtype=np.float64)
        low = np.broadcast_to(start, nvec.shape).astype(np.float64)
        return len(nvec), (low, low + nvec - 1)
    if hasattr(space, "n"):  # Discrete(n, start): one coordinate
        start = float(getattr(space, "start", 0))
        return 1, (np.array([start]), np.array([start + int(space.n) - 1]))
    shape = getattr(space, "shape", None)
    if not shape:
        raise ValueError("observation_space must be a Box, Discrete or MultiDiscrete")
    dim = int(np.prod(shape))
    if hasattr(space, "low") and hasattr(space, "high"):
        low = np.broadcast_to(np.asarray(space.low, dtype=np.float64), shape).ravel()
        high = np.broadcast_to(np.asarray(space.high, dtype=np.float64), shape).ravel()
        return dim, (low, high)
    return dim, False


class _GymnasiumAdapter:
    """A Gymnasium-style environment seen through from_python's protocol: flat float
    observations, Discrete actions shifted by their start, the spaces read once."""

    def __init__(self, env: Any):
        self.env = env
        self.obs_dim, self.obs_bounds = _observation_layout(_space_of(env, "observation_space"))
        actions = _space_of(env, "action_space")
        # Discrete(n, start) actions, or a Box of continuous ones (passed back in its shape).
        self.action_bounds: Any = None
        self.action_shape: Any = None
        if hasattr(actions, "n"):
            self.num_actions = int(actions.n)
            self.action_start = int(getattr(actions, "start", 0))
        elif hasattr(actions, "low") and hasattr(actions, "high") and getattr(actions, "shape", None):
            self.num_actions = None
            self.action_start = 0
            self.action_shape = tuple(actions.shape)
            self.action_bounds = (np.asarray(actions.low, dtype=np.float64).ravel(),
                                  np.asarray(actions.high, dtype=np.float64).ravel())
        else:
            raise ValueError("action_space must be Discrete or a Box")
        rewards = _space_of(env, "reward_space")
        shape = getattr(rewards, "shape", None)
        if not shape or len(shape) != 1:
            raise ValueError("reward_space must be a Box of shape (reward_dim,)")
        self.reward_dim = int(shape[0])
        self.reward_bounds = ((rewards.low, rewards.high)
                              if hasattr(rewards, "low") and hasattr(rewards, "high") else False)
        spec = getattr(env, "spec", None) or getattr(getattr(env, "unwrapped", None), "spec", None)
        self.name = str(getattr(spec, "id", None) or type(getattr(env, "unwrapped", env)).__name__)

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        result = self.env.reset(seed=seed)
        obs = result[0] if isinstance(result, tuple) else result
        return np.asarray(obs, dtype=np.float64).ravel()

    def raw_step(self) -> Any:
        """The wrapped environment's step for library actions (before finish())."""
        step, start = self.env.step, self.action_start
        return step if start == 0 else (lambda action: step(action + start))

    def step(self, action: Any) -> Tuple[Any, ...]:
        if self.action_shape is not None:
            return self.finish(self.env.step(np.reshape(action, self.action_shape)))
        return self.finish(self.env.step(action + self.action_start))

    @staticmethod
    def finish(result: Any) -> Tuple[Any, ...]:
        """A Gymnasium step's result in from_python's form: the observation flattened, the
        4-tuple of gym < 0.26 without its info."""
        if not isinstance(result, tuple) or len(result) not in (4, 5):
            raise TypeError("step() must return (observation, reward, terminated, truncated"
                            "[, info]), not " + type(result).__name__)
        obs = np.asarray(result[0], dtype=np.float64).ravel()
        if len(result) == 4 and isinstance(result[3], dict):  # gym < 0.26: (obs, r, done, info)
            return obs, result[1], result[2], False
        return (obs,) + tuple(result[1:4])


class _PythonSpec:
    """What from_python reads from its arguments or, where they are None, from the object."""

    def __init__(self, **fields: Any) -> None:
        self.__dict__.update(fields)

    @classmethod
    def read(cls, env: Any, obs_dim: Optional[int], num_actions: Optional[int],
             reward_dim: Optional[int], max_steps: Optional[int], name: Optional[str],
             objective_names: Optional[Sequence[str]], obs_bounds: Any,
             reward_bounds: Any, action_bounds: Any = None,
             feature_names: Optional[Sequence[str]] = None) -> "_PythonSpec":
        obs = _dimension(obs_dim, env, "obs_dim", "observation_space", "obs_dim",
                         lambda s: s.shape[-1])
        action_low, action_high = _action_box(action_bounds, num_actions, env)
        actions = 0 if action_low is not None else _dimension(
            num_actions, env, "num_actions", "action_space", "num_actions", lambda s: s.n)
        features = feature_names if feature_names is not None else getattr(
            env, "feature_names", None)
        features = [] if features is None else [str(f) for f in features]
        if features and not callable(getattr(env, "outcome_features", None)):
            raise TypeError("an environment that declares feature_names needs an "
                            "outcome_features() method")
        rewards = _dimension(reward_dim, env, "reward_dim", "reward_space", "reward_dim",
                             lambda s: s.shape[-1])
        steps = max_steps if max_steps is not None else getattr(env, "max_steps", 0)
        label = name if name is not None else getattr(env, "name", type(env).__name__)
        names = objective_names if objective_names is not None else getattr(
            env, "objective_names", None)
        obs_low, obs_high = _bounds(obs_bounds, env, "observation_space", "obs_bounds", obs)
        reward_low, reward_high = _bounds(reward_bounds, env, "reward_space", "reward_bounds",
                                          rewards)
        return cls(obs_dim=obs, num_actions=actions, reward_dim=rewards,
                   max_steps=_arrays.count(steps, "max_steps"), name=str(label),
                   objective_names=None if names is None else [str(n) for n in names],
                   obs_low=obs_low, obs_high=obs_high, reward_low=reward_low,
                   reward_high=reward_high, action_low=action_low, action_high=action_high,
                   feature_names=features)


def _action_box(explicit: Any, num_actions: Optional[int], env: Any):
    """(low, high) float64 arrays of a continuous action box, or (None, None) for discrete
    actions: from `explicit` ((low, high)), else, when no num_actions is given or declared,
    from an action_space with .low / .high and no .n (a Gymnasium Box)."""
    if explicit is None:
        if num_actions is not None or hasattr(env, "num_actions"):
            return None, None
        space = getattr(env, "action_space", None)
        if space is None or hasattr(space, "n") or not (hasattr(space, "low") and
                                                        hasattr(space, "high")):
            return None, None
        explicit = (space.low, space.high)
    elif num_actions is not None:
        raise TypeError("give num_actions (discrete actions) or action_bounds (continuous), "
                        "not both")
    try:
        low, high = explicit
    except (TypeError, ValueError):
        raise TypeError("action_bounds must be (low, high)") from None
    low = np.ascontiguousarray(_arrays.floats(low, "action_bounds' low")).ravel()
    high = np.ascontiguousarray(_arrays.floats(high, "action_bounds' high")).ravel()
    if low.size == 0 or low.shape != high.shape:
        raise ValueError(f"action_bounds' low and high must hold the same number (>= 1) of "
                         f"values, not {low.size} and {high.size}")
    return low, high


def _bounds(explicit: Any, env: Any, space: str, name: str, dim: int):
    """(low, high) as float64 arrays of `dim` values, or (None, None) for no bounds: from
    `explicit` ((low, high), or False for none) or else from env.<space>.low / .high."""
    if explicit is False:
        return None, None
    if explicit is None:
        box = getattr(env, space, None)
        if box is None or not (hasattr(box, "low") and hasattr(box, "high")):
            return None, None
        explicit = (box.low, box.high)
        name = f"{space}.low/.high"
    try:
        low, high = explicit
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be (low, high) or False") from None
    # A scalar bound applies to every coordinate, as in a Gymnasium Box.
    low = np.broadcast_to(_arrays.floats(low, f"{name}'s low"), (dim,))
    high = np.broadcast_to(_arrays.floats(high, f"{name}'s high"), (dim,))
    return np.ascontiguousarray(low), np.ascontiguousarray(high)


def _dimension(explicit: Optional[int], env: Any, attribute: str, space: str, name: str,
               from_space) -> int:
    if explicit is not None:
        return _arrays.count(explicit, name, minimum=1)
    if hasattr(env, attribute):
        return _arrays.count(getattr(env, attribute), name, minimum=1)
    if hasattr(env, space):
        return _arrays.count(int(from_space(getattr(env, space))), name, minimum=1)
    raise ValueError(f"{name} is not given and the environment has neither .{attribute} nor "
                     f".{space}")


class Env(HandleOwner):
    """A multi-objective environment: continuous observations, vector rewards, and discrete
    actions (num_actions of them) or continuous ones (vectors of action_dim values in
    action_bounds; num_actions is then 0).

    Create one with mofb.make(id) or Env.from_python(obj). Use it from one thread at a time.
    """

    _kind = "environment"

    def __init__(self, handle: Any):
        if not isinstance(handle, capi.mofb_env):
            # The handle comes from mofb.make or from_python; say so rather than let SWIG
            # refuse the argument with a TypeError about its C type.
            shown = repr(handle) if isinstance(handle, str) else "'<id>'"
            raise TypeError(f"mofb.Env is not constructed directly: call mofb.make({shown}) for a "
                            "built-in or registered environment, or mofb.Env.from_python(obj) "
                            "for your own")
        self._handle = handle
        spec = capi.mofb_env_get_spec(handle)
        self.obs_dim: int = spec.obs_dim
        self.num_actions: int = spec.num_actions
        self.action_dim: int = spec.action_dim
        # Outcome features (since 1.2): values the environment reports after each step
        # (outcome_features()), which a continuous agent's B reads with the next observation.
        self.feature_dim: int = spec.feature_dim
        self.reward_dim: int = spec.reward_dim
        self.max_steps: int = spec.max_steps
        self.name: str = spec.name
        self.objective_names: Tuple[str, ...] = tuple(
            capi.mofb_env_objective_name(handle, i) for i in range(spec.reward_dim))

    @classmethod
    def from_python(cls, env: Any, *, obs_dim: Optional[int] = None,
                    num_actions: Optional[int] = None, reward_dim: Optional[int] = None,
                    max_steps: Optional[int] = None, name: Optional[str] = None,
                    objective_names: Optional[Sequence[str]] = None,
                    obs_bounds: Any = None, reward_bounds: Any = None,
                    clone: Optional[bool] = None, action_bounds: Any = None,
                    feature_names: Optional[Sequence[str]] = None) -> "Env":
        """Wraps your own environment: any object with reset(seed=...) returning an
        observation (or (observation, info)) and step(action) returning (observation,
        reward vector, terminated, truncated[, info]).

        Dimensions not given are read from the object: obs_dim / observation_space.shape[0],
        num_actions / action_space.n, reward_dim / reward_space.shape[0], max_steps (0 = no
        limit), name, objective_names. An exception raised by the object reaches whoever
        called into the library (training, an extraction), with its traceback.

        obs_bounds and reward_bounds declare the box of what the object emits, as (low, high)
        arrays; by default they are read from observation_space.low / .high and
        reward_space.low / .high where the object has them (a Gymnasium Box), and False
        declares none. Declared observation bounds let the scaled and one-hot encodings work
        (one-hot needs finite integer bounds); every observation and reward is then checked
        against them, and one outside fails the call with CallbackError.

        Continuous actions: action_bounds=(low, high) declares a box of action_dim = len(low)
        values (or it is read from an action_space with .low / .high and no .n, a Gymnasium
        Box, when num_actions is neither given nor an attribute); step() then receives float64
        arrays inside it. feature_names (or the object's feature_names attribute) declares
        outcome features, which the object's outcome_features() returns after each step: what
        its objectives depend on beyond the observation, such as a velocity, which a
        continuous agent's B reads (docs/environments.md, "Outcome features").

        clone: whether the library may copy the object with copy.deepcopy (Env.clone(), and
        extraction jobs, which then step copies in lockstep chunks with one batched network
        pass per step, on their threads); None (the default) tries one deep copy now and
        allows it if that works. Pass False for an object whose copies would share state (a
        simulator connection, say). Either way an exception a copy raises reaches the caller.
        """
        spec = _PythonSpec.read(env, obs_dim, num_actions, reward_dim, max_steps, name,
                                objective_names, obs_bounds, reward_bounds, action_bounds,
                                feature_names)
        clonable = _can_deep_copy(env) if clone is None else bool(clone)
        adapter = _PythonEnvAdapter(env, spec.obs_dim, spec.reward_dim,
                                    feature_dim=len(spec.feature_names))
        return cls._from_adapter(env, adapter, spec, clonable)

    @classmethod
    def _from_adapter(cls, env: Any, adapter: Any, spec: "_PythonSpec", clonable: bool) -> "Env":
        """The environment whose callbacks call `adapter` (see bindings/python/custom_env.i)."""
        handle = capi.mofb_py_env_create(
            adapter, spec.obs_dim, spec.num_actions, spec.reward_dim, spec.max_steps, spec.name,
            spec.objective_names, spec.obs_low, spec.obs_high, spec.reward_low, spec.reward_high,
            1 if clonable else 0, 1 if getattr(adapter, "batched", False) else 0,
            spec.action_low, spec.action_high, spec.feature_names or None)
        created = cls(handle)
        created.unwrapped = env
        created._callback_errors = adapter.errors
        created._clonable = clonable
        return created

    @property
    def has_clone(self) -> bool:
        """Whether clone() works: always for built-in environments; for a Python one when
        clone was allowed. Extraction jobs step copies of such an environment in lockstep
        chunks, else the environment itself, one candidate after another."""
        return getattr(self, "_clonable", True)

    def _collecting_callback_errors(self) -> Any:
        """A context for library calls that may step copies of a Python environment on other
        threads (see _CallbackErrors); a no-op for built-in environments."""
        errors = getattr(self, "_callback_errors", None)
        return errors.collected() if errors is not None else contextlib.nullcontext()

    @classmethod
    def from_gymnasium(cls, env: Any, *, max_steps: Optional[int] = None,
                       name: Optional[str] = None,
                       objective_names: Optional[Sequence[str]] = None,
                       clone: Optional[bool] = None) -> "Env":
        """Wraps a Gymnasium / MO-Gymnasium environment (or any object with their API: spaces
        with .shape / .n / .low / .high, reset(seed=...) -> (obs, info), step(a) -> a 4- or
        5-tuple with a reward vector). Everything is read from the object: obs_dim and the
        observation bounds from observation_space (a Box, flattened; Discrete(n) is one
        coordinate in [0, n - 1]; MultiDiscrete one per entry), num_actions from a Discrete
        action_space (its start offset applied) or the continuous action box from a Box one
        (actions are passed back in its shape), reward_dim and the reward bounds from
        reward_space, the step limit from a TimeLimit wrapper (or env.spec.max_episode_steps),
        the name from env.spec.id. Attributes the wrappers do not forward are read from
        env.unwrapped. Gymnasium itself is not needed. clone is as in from_python.
        """
        adapter = _GymnasiumAdapter(env)
        limit = _max_episode_steps(env) if max_steps is None else max_steps
        return cls.from_python(adapter, obs_dim=adapter.obs_dim,
                               num_actions=adapter.num_actions, reward_dim=adapter.reward_dim,
                               action_bounds=adapter.action_bounds,
                               max_steps=limit or 0,
                               name=name if name is not None else adapter.name,
                               objective_names=objective_names,
                               obs_bounds=adapter.obs_bounds, reward_bounds=adapter.reward_bounds,
                               clone=clone)

    # --- Episodes --------------------------------------------------------------------------

    def reset(self, seed: Optional[int] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Starts an episode: (observation, info)."""
        s = 0 if seed is None else _arrays.count(seed, "seed")
        return capi.mofb_env_reset(self.obs_dim, self._live(), s), {}

    @property
    def continuous_actions(self) -> bool:
        """True when an action is a vector of action_dim values (num_actions is then 0)."""
        return self.action_dim != 0

    def step(self, action: Any) -> Tuple[np.ndarray, np.ndarray, bool, bool, Dict[str, Any]]:
        """Applies an action - an index, or for continuous actions an array of action_dim
        values within action_bounds: (observation, reward vector, terminated, truncated, info)."""
        if self.continuous_actions:
            a = _arrays.floats(np.atleast_1d(action), "action", (self.action_dim,))
            obs, reward, terminated, truncated = capi.mofb_env_step_continuous(
                self.obs_dim, self.reward_dim, self._live(), a)
        else:
            a = _arrays.index(action, "action", self.num_actions)
            obs, reward, terminated, truncated = capi.mofb_env_step(self.obs_dim, self.reward_dim,
                                                                    self._live(), a)
        return obs, reward, bool(terminated), bool(truncated), {}

    def outcome_features(self) -> np.ndarray:
        """The outcome features of the step just taken (feature_dim values): quantities the
        objectives depend on that the observation leaves out, such as a forward velocity.
        InvalidArgumentError for an environment that declares none, StateError before a step."""
        return capi.mofb_env_outcome_features(self.feature_dim, self._live())

    @property
    def episode_steps(self) -> int:
        """Steps taken in the current episode."""
        return capi.mofb_env_episode_steps(self._live())

    # --- Description -----------------------------------------------------------------------

    @property
    def observation_bounds(self) -> Tuple[np.ndarray, np.ndarray]:
        """(low, high) of the observation box; +-inf where unbounded."""
        low, high = capi.mofb_env_obs_bounds(self.obs_dim, self.obs_dim, self._live())
        return low, high

    @property
    def reward_bounds(self) -> Tuple[np.ndarray, np.ndarray]:
        """(low, high) of the per-step reward vector."""
        low, high = capi.mofb_env_reward_bounds(self.reward_dim, self.reward_dim, self._live())
        return low, high

    @property
    def action_bounds(self) -> Tuple[np.ndarray, np.ndarray]:
        """(low, high) of a continuous action; InvalidArgumentError for discrete actions."""
        low, high = capi.mofb_env_action_bounds(self.action_dim, self.action_dim, self._live())
        return low, high

    def pareto_front(self, gamma: float = 1.0, objectives: Optional[Sequence[int]] = None,
                     nondominated: bool = True) -> np.ndarray:
        """The known Pareto front of expected returns, as MO-Gymnasium's pareto_front(gamma):
        an (n, k) array, k = len(objectives) or reward_dim. Raises NotSupportedError for a
        user-defined environment."""
        idx = None if objectives is None else _arrays.integers(objectives, "objectives", (None,),
                                                               np.uint32)
        flags = capi.MOFB_FRONT_NONDOMINATED if nondominated else 0
        dim = self.reward_dim if idx is None else len(idx)
        handle = self._live()
        _, n = capi.mofb_env_reference_front(0, handle, float(gamma), idx, flags)
        points, n = capi.mofb_env_reference_front(n * dim, handle, float(gamma), idx, flags)
        return points.reshape(n, dim)

    @property
    def has_reference_front(self) -> bool:
        try:
            capi.mofb_env_reference_front(0, self._live(), 1.0, None, 0)
            return True
        except capi.NotSupportedError:
            return False

    def clone(self) -> "Env":
        """An independent copy in its initial state: of a built-in environment, or of a Python
        one made with clone allowed (a deep copy of its object; NotSupportedError otherwise)."""
        copied = Env(capi.mofb_env_clone(self._live()))
        for inherited in ("_callback_errors", "_clonable"):
            if hasattr(self, inherited):
                setattr(copied, inherited, getattr(self, inherited))
        return copied

    def __repr__(self) -> str:
        state = " closed" if self._handle is None else ""
        actions = (f"action_dim={self.action_dim}" if self.continuous_actions
                   else f"num_actions={self.num_actions}")
        return (f"<mofb.Env {self.name!r}: obs_dim={self.obs_dim}, {actions}, "
                f"objectives={list(self.objective_names)}, max_steps={self.max_steps}{state}>")
