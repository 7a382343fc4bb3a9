"""Vectorised Python environments: one object that steps many copies with numpy.

The object holds `num_envs` independent copies (lanes) of an environment and works on any
subset of them at once:

    reset(seeds, lanes) -> obs            (m, obs_dim) for the m lanes given
    step(actions, lanes) -> (obs, rewards, terminated, truncated[, infos])
                                          (m, obs_dim), (m, reward_dim), (m,), (m,)

VectorEnv.from_python wraps it as a mofb.Env whose clones are lanes: an extraction job's
lockstep chunk of copies, and a training agent's collection_envs lanes, become one
step(actions, lanes) call per step, through the batched callbacks of the C API
(<mofb/sys/env_impl.h>), instead of one Python call per copy.
"""
from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from . import _arrays
from .env import Env, _CallbackErrors, _PythonSpec


class _Lanes:
    """The vector object and which of its lanes are in use (one per copy of the Env)."""

    def __init__(self, obj: Any, num_envs: int, obs_dim: int, reward_dim: int):
        self.obj, self.num_envs = obj, num_envs
        self.obs_dim, self.reward_dim = obs_dim, reward_dim
        self.free = list(range(num_envs - 1, -1, -1))
        self.errors = _CallbackErrors()

    def take(self) -> int:
        if not self.free:
            raise RuntimeError(
                f"every one of the vectorised environment's {self.num_envs} lanes is in use "
                f"(an extraction chunk holds up to 256 copies, plus 2; an agent training "
                f"with collection_envs = N keeps N - 1 until that parameter changes): make it "
                f"with a larger num_envs")
        return self.free.pop()

    def reset(self, seeds: Sequence[int], lanes: Sequence[int]) -> np.ndarray:
        m = len(lanes)
        result = self.obj.reset(np.asarray(seeds, dtype=np.uint64), np.asarray(lanes))
        if isinstance(result, tuple) and len(result) == 2:
            result = result[0]
        return _arrays.floats(result, "reset()'s observations", (m, self.obs_dim))

    def step(self, actions: Sequence[int], lanes: Sequence[int]) -> Tuple[np.ndarray, ...]:
        m = len(lanes)
        result = self.obj.step(np.asarray(actions, dtype=np.int64), np.asarray(lanes))
        if not isinstance(result, tuple) or len(result) not in (4, 5):
            raise TypeError("step() must return (observations, rewards, terminated, truncated"
                            "[, infos])")
        obs = _arrays.floats(result[0], "step()'s observations", (m, self.obs_dim))
        rewards = _arrays.floats(result[1], "step()'s rewards", (m, self.reward_dim))
        terminated = np.asarray(result[2], dtype=bool).reshape(m).astype(np.float64)
        truncated = np.asarray(result[3], dtype=bool).reshape(m).astype(np.float64)
        return obs, rewards, terminated, truncated


class _LaneAdapter:
    """One copy of the environment: a lane of the vector object. The C callbacks call its
    reset/step (a lone copy) or, for several copies, the first one's reset_batch/step_batch."""

    batched = True

    def __init__(self, lanes: _Lanes):
        self.lanes, self.errors = lanes, lanes.errors
        self.lane = lanes.take()

    def __del__(self) -> None:  # the C environment of this copy was destroyed
        lanes = getattr(self, "lanes", None)
        if lanes is not None and hasattr(self, "lane"):
            lanes.free.append(self.lane)

    def _recorded(self, call: Any) -> Any:
        try:
            return call()
        except BaseException as error:
            self.errors.record(error)
            raise

    def reset(self, seed: int) -> np.ndarray:
        return self._recorded(lambda: self.lanes.reset([seed], [self.lane])[0])

    def step(self, action: int) -> Tuple[Any, ...]:
        def one() -> Tuple[Any, ...]:
            obs, rewards, terminated, truncated = self.lanes.step([action], [self.lane])
            return obs[0], rewards[0], bool(terminated[0]), bool(truncated[0])
        return self._recorded(one)

    def reset_batch(self, adapters: List["_LaneAdapter"], seeds: np.ndarray) -> np.ndarray:
        return self._recorded(
            lambda: self.lanes.reset(seeds, [a.lane for a in adapters]).ravel())

    def step_batch(self, adapters: List["_LaneAdapter"], actions: np.ndarray) -> Tuple[Any, ...]:
        def batch() -> Tuple[Any, ...]:
            obs, rewards, terminated, truncated = self.lanes.step(actions,
                                                                  [a.lane for a in adapters])
            return obs.ravel(), rewards.ravel(), terminated, truncated
        return self._recorded(batch)

    def clone(self) -> "_LaneAdapter":
        return self._recorded(lambda: _LaneAdapter(self.lanes))


class VectorEnv:
    """Builds mofb.Env objects from vectorised Python environments (see the module's doc)."""

    @staticmethod
    def from_python(obj: Any, num_envs: int, *, obs_dim: Optional[int] = None,
                    num_actions: Optional[int] = None, reward_dim: Optional[int] = None,
                    max_steps: Optional[int] = None, name: Optional[str] = None,
                    objective_names: Optional[Sequence[str]] = None, obs_bounds: Any = None,
                    reward_bounds: Any = None) -> Env:
        """A mofb.Env over the `num_envs` lanes of `obj` (reset(seeds, lanes), step(actions,
        lanes); see the module's doc). Dimensions and bounds are read as Env.from_python reads
        them, from single_observation_space / single_reward_space first (Gymnasium's vector
        names). Clones take free lanes: an extraction needs num_envs >= its chunk (up to 256)
        plus 2. An exception the object raises reaches the caller with its traceback."""
        for method in ("reset", "step"):
            if not callable(getattr(obj, method, None)):
                raise TypeError(f"obj has no {method}() method: a vectorised environment needs "
                                f"reset(seeds, lanes) and step(actions, lanes)")
        lanes_needed = _arrays.count(num_envs, "num_envs", minimum=1)
        view = _SingleView(obj)
        if name is None:
            name = getattr(obj, "name", type(obj).__name__)
        spec = _PythonSpec.read(view, obs_dim, num_actions, reward_dim, max_steps, name,
                                objective_names, obs_bounds, reward_bounds)
        lanes = _Lanes(obj, lanes_needed, spec.obs_dim, spec.reward_dim)
        return Env._from_adapter(obj, _LaneAdapter(lanes), spec, clonable=True)


class _SingleView:
    """The vector object's attributes as those of one copy: its single_* spaces if it has
    them, else its own attributes."""

    def __init__(self, obj: Any):
        self._obj = obj

    def __getattr__(self, attribute: str) -> Any:
        single = getattr(self._obj, "single_" + attribute, None)
        return single if single is not None else getattr(self._obj, attribute)
