"""Forward-Backward agents: reward-free pretraining, checkpoints and policy queries."""
from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _arrays, _names, capi
from ._handle import HandleOwner
from ._progress import Progress, ProgressRelay
from .env import Env

_ENCODINGS = _names.names(capi.MOFB_ENUM_OBS_ENCODING)
_ENCODING_NAMES = {v: k for k, v in _ENCODINGS.items()}

# How often the library calls back into Python even without a progress callable, so that
# Ctrl-C stops training promptly: every 256 env steps (a few ms), every 8 offline updates.
_TRAIN_HEARTBEAT_STEPS = 256
_OFFLINE_HEARTBEAT_UPDATES = 8

PathLike = Union[str, "os.PathLike[str]"]


_KINDS = _names.by_value(capi.MOFB_ENUM_AGENT_KIND)


def _options(encoding: str, z_dim: int, f_hidden: int, b_hidden: int, seed: int,
             threads: int, actor_hidden: int = 256) -> Any:
    if encoding not in _ENCODINGS:
        raise ValueError(f"encoding is {encoding!r}, expected one of {sorted(_ENCODINGS)}")
    options = capi.mofb_agent_options()
    options.encoding = _ENCODINGS[encoding]
    options.z_dim = _arrays.count(z_dim, "z_dim", 1)
    options.f_hidden = _arrays.count(f_hidden, "f_hidden", 1)
    options.b_hidden = _arrays.count(b_hidden, "b_hidden", 1)
    options.seed = _arrays.count(seed, "seed")
    options.num_threads = _arrays.count(threads, "threads")
    options.actor_hidden = _arrays.count(actor_hidden, "actor_hidden", 1)
    return options


def param_info(kind: str = "discrete") -> List[Dict[str, Any]]:
    """The named hyperparameters of a kind of agent ("discrete" or "continuous"): name,
    default, bounds, integer, description."""
    codes = {name: code for code, name in _KINDS.items()}
    if kind not in codes:
        raise ValueError(f"kind is {kind!r}, expected 'discrete' or 'continuous'")
    result = []
    for i in range(capi.mofb_agent_kind_param_count(codes[kind])):
        p = capi.mofb_agent_kind_param_info(codes[kind], i)
        result.append({"name": p.name, "default": p.default_value, "min": p.min_value,
                       "max": p.max_value, "integer": bool(p.integer),
                       "description": p.description})
    return result


class Agent(HandleOwner):
    """A Forward-Backward agent. Pretrain it without rewards, then extract Pareto fronts from
    it (mofb.extract) for any preferences.

    Agent(env, ...) creates an untrained agent for env's spaces; Agent.load(path) reads a
    checkpoint (one written by the C API or `mofb pretrain`). Queries may run from several
    threads at once while nobody trains the agent.

    For an environment with continuous actions the agent has an actor (kind "continuous"):
    act() returns action vectors, q_values() takes the actions to score, and embed_outcomes()
    embeds transition outcomes (next observation, action, the environment's features); encoding
    does not apply (its inputs are normalised with running statistics).
    """

    _kind = "agent"

    def __init__(self, env: Env, *, encoding: str = "one_hot", z_dim: int = 100,
                 f_hidden: int = 128, b_hidden: int = 128, seed: int = 0, threads: int = 1,
                 actor_hidden: int = 256, params: Optional[Dict[str, float]] = None):
        if not isinstance(env, Env):
            raise TypeError(f"env must be a mofb.Env, not {type(env).__name__}")
        self._handle = capi.mofb_agent_create(
            env._live(),
            _options(encoding, z_dim, f_hidden, b_hidden, seed, threads, actor_hidden))
        self._set_params(params)

    @classmethod
    def _from_handle(cls, handle: Any) -> "Agent":
        agent = cls.__new__(cls)
        agent._handle = handle
        return agent

    @classmethod
    def for_spaces(cls, obs_dim: int, num_actions: int, *, obs_low: Optional[Sequence[float]] = None,
                   obs_high: Optional[Sequence[float]] = None, encoding: str = "raw",
                   z_dim: int = 100, f_hidden: int = 128, b_hidden: int = 128, seed: int = 0,
                   threads: int = 1, params: Optional[Dict[str, float]] = None) -> "Agent":
        """An untrained agent for explicit spaces, to train offline (add_transitions)."""
        d = _arrays.count(obs_dim, "obs_dim", 1)
        low = None if obs_low is None else _arrays.floats(obs_low, "obs_low", (d,))
        high = None if obs_high is None else _arrays.floats(obs_high, "obs_high", (d,))
        handle = capi.mofb_agent_create_for_spaces(
            d, _arrays.count(num_actions, "num_actions", 1), low, high,
            _options(encoding, z_dim, f_hidden, b_hidden, seed, threads))
        agent = cls._from_handle(handle)
        agent._set_params(params)
        return agent

    @classmethod
    def load(cls, path: PathLike) -> "Agent":
        """Loads a checkpoint (FileError if missing or corrupted, VersionError if newer)."""
        return cls._from_handle(capi.mofb_agent_load(os.fspath(path)))

    def save(self, path: PathLike) -> None:
        """Writes a checkpoint atomically (a crash leaves any previous file intact)."""
        capi.mofb_agent_save(self._live(), os.fspath(path))

    # --- Training ------------------------------------------------------------------------------

    def train(self, env: Env, steps: int, *, report_every: int = 0,
              progress: Progress = None) -> Dict[str, Any]:
        """Collects `steps` reward-free environment steps and trains as it goes; calling again
        continues. progress(dict) is called every report_every steps (and at the end) with
        env_steps, updates, done, total, elapsed_seconds and the loss terms; returning True
        stops early. Returns the agent's info plus "stopped"."""
        if not isinstance(env, Env):
            raise TypeError(f"env must be a mofb.Env, not {type(env).__name__}")
        relay = ProgressRelay(progress, _arrays.count(report_every, "report_every"))
        stopped = self._run_stoppable(
            relay, lambda: capi.mofb_agent_train(
                self._live(), env._live(), _arrays.count(steps, "steps"),
                relay.heartbeat(_TRAIN_HEARTBEAT_STEPS), relay))
        return {**self.info, "stopped": stopped}

    def add_transitions(self, obs: Any, actions: Any, next_obs: Any, terminals: Any) -> None:
        """Appends reward-free transitions for offline training: obs and next_obs (n, obs_dim),
        actions (n,) ints, terminals (n,) 0/1 (1 only at a true terminal state)."""
        d = self.obs_dim
        o = _arrays.rows(obs, "obs", d)
        n = o.shape[0]
        o2 = _arrays.rows(next_obs, "next_obs", d)
        _arrays.check_shape(o2, (n, d), "next_obs")
        a = _arrays.integers(actions, "actions", (n,))
        t = _arrays.integers(terminals, "terminals", (n,))
        capi.mofb_agent_add_transitions(self._live(), o, a, o2, t)

    def train_offline(self, updates: int, *, report_every: int = 0,
                      progress: Progress = None) -> Dict[str, Any]:
        """Takes `updates` gradient updates on the stored transitions."""
        relay = ProgressRelay(progress, _arrays.count(report_every, "report_every"))
        stopped = self._run_stoppable(
            relay, lambda: capi.mofb_agent_train_offline(
                self._live(), _arrays.count(updates, "updates"),
                relay.heartbeat(_OFFLINE_HEARTBEAT_UPDATES), relay))
        return {**self.info, "stopped": stopped}

    @staticmethod
    def _run_stoppable(relay: ProgressRelay, call: Callable[[], None]) -> bool:
        try:
            call()
        except capi.CanceledError:
            if not relay.stopped:
                raise
        return relay.stopped

    # --- Queries -------------------------------------------------------------------------------

    def _pairs(self, obs: Any, z: Any):
        """(obs rows, z rows, single) with z broadcast to every observation."""
        o = _arrays.floats(obs, "obs")
        single = o.ndim == 1
        o = _arrays.rows(o, "obs", self.obs_dim)
        zz = _arrays.floats(z, "z")
        if zz.ndim == 1:
            _arrays.check_shape(zz, (self.z_dim,), "z")
            zz = np.broadcast_to(zz, (o.shape[0], self.z_dim))
            zz = np.ascontiguousarray(zz)
        else:
            _arrays.check_shape(zz, (o.shape[0], self.z_dim), "z")
        return o, zz, single

    def act(self, obs: Any, z: Any) -> Union[int, np.ndarray]:
        """The greedy action of pi_z: one int for one observation, else an int32 array (n,).
        A continuous agent's: the actor's mean, (action_dim,) for one observation, else
        (n, action_dim)."""
        o, zz, single = self._pairs(obs, z)
        n = o.shape[0]
        if self.kind == "continuous":
            a_dim = self.info["action_dim"]
            actions = capi.mofb_agent_act_continuous(n * a_dim, self._live(), o, zz, n)
            actions = actions.reshape(n, a_dim)
            return actions[0] if single else actions
        actions = capi.mofb_agent_act(n, self._live(), o, zz)
        return int(actions[0]) if single else actions

    def q_values(self, obs: Any, z: Any, actions: Any = None) -> np.ndarray:
        """Q(s, ., z) = F(s, ., z)^T z: (num_actions,) for one observation, else (n, num_actions).
        A continuous agent scores the given actions instead: a float for one observation, else
        (n,)."""
        o, zz, single = self._pairs(obs, z)
        n = o.shape[0]
        if self.kind == "continuous":
            if actions is None:
                raise TypeError("a continuous agent's q_values needs the actions to score")
            a = _arrays.rows(_arrays.floats(actions, "actions"), "actions",
                             self.info["action_dim"])
            _arrays.check_shape(a, (n, self.info["action_dim"]), "actions")
            q = capi.mofb_agent_q_values_continuous(n, self._live(), o, a, zz)
            return float(q[0]) if single else q
        if actions is not None:
            raise TypeError("a discrete agent's q_values scores every action: give no actions")
        q = capi.mofb_agent_q_values(n * self.num_actions, self._live(), o, zz, n)
        q = q.reshape(n, self.num_actions)
        return q[0] if single else q

    def embed(self, obs: Any) -> np.ndarray:
        """B(obs) rescaled to norm sqrt(z_dim): the goal latent of each observation."""
        o = _arrays.floats(obs, "obs")
        single = o.ndim == 1
        o = _arrays.rows(o, "obs", self.obs_dim)
        n = o.shape[0]
        z = capi.mofb_agent_embed(n * self.z_dim, self._live(), o, n).reshape(n, self.z_dim)
        return z[0] if single else z

    def embed_outcomes(self, next_obs: Any, actions: Any, features: Any = None) -> np.ndarray:
        """A continuous agent's B(x') of transition outcomes: next observations (n, obs_dim),
        actions (n, action_dim) and the environment's outcome features (n, feature_dim; None
        when it declares none), rescaled to norm sqrt(z_dim)."""
        i = self.info
        o = _arrays.floats(next_obs, "next_obs")
        single = o.ndim == 1
        o = _arrays.rows(o, "next_obs", i["obs_dim"])
        n = o.shape[0]
        a = _arrays.rows(_arrays.floats(actions, "actions"), "actions", i["action_dim"])
        _arrays.check_shape(a, (n, i["action_dim"]), "actions")
        if features is None:
            f = np.zeros((n, 0))
        else:
            f = _arrays.rows(_arrays.floats(features, "features"), "features", i["feature_dim"])
            _arrays.check_shape(f, (n, i["feature_dim"]), "features")
        z = capi.mofb_agent_embed_outcomes(n * self.z_dim, self._live(), o, a,
                                           np.ascontiguousarray(f).reshape(-1), n)
        z = z.reshape(n, self.z_dim)
        return z[0] if single else z

    def reward_latent(self, weights: Any = None, *,
                      reward: Optional[Callable[[np.ndarray], float]] = None) -> np.ndarray:
        """The reward latent z_r for a linear reward weights . r (weights of reward_dim values)
        or for reward(next_obs) -> float, over the agent's stored transitions."""
        if (weights is None) == (reward is None):
            raise TypeError("give exactly one of weights and reward")
        if reward is not None:
            if not callable(reward):
                raise TypeError("reward must be callable")
            return capi.mofb_agent_reward_latent_fn(self.z_dim, self._live(), reward)
        w = _arrays.floats(weights, "weights", (self.info["reward_dim"],))
        return capi.mofb_agent_reward_latent(self.z_dim, self._live(), w)

    # --- Hyperparameters and description --------------------------------------------------------

    def get_param(self, name: str) -> float:
        return capi.mofb_agent_get_param(self._live(), name)

    def set_param(self, name: str, value: float) -> None:
        """Sets a named hyperparameter (see mofb.agent.param_info()); next update on."""
        capi.mofb_agent_set_param(self._live(), name, float(value))

    @property
    def params(self) -> Dict[str, float]:
        """Every named hyperparameter's current value."""
        return {p["name"]: self.get_param(p["name"]) for p in param_info(self.kind)}

    def _set_params(self, params: Optional[Dict[str, float]]) -> None:
        for name, value in (params or {}).items():
            self.set_param(name, value)

    def set_threads(self, count: int) -> None:
        """The threads the agent computes with (0 = one per CPU); results do not depend on it."""
        capi.mofb_agent_set_threads(self._live(), _arrays.count(count, "threads"))

    @property
    def info(self) -> Dict[str, Any]:
        """Dimensions, seed, encoding and training counters."""
        i = capi.mofb_agent_get_info(self._live())
        return {"kind": _KINDS.get(i.kind, i.kind), "obs_dim": i.obs_dim,
                "num_actions": i.num_actions, "action_dim": i.action_dim,
                "feature_dim": i.feature_dim, "reward_dim": i.reward_dim, "z_dim": i.z_dim,
                "f_hidden": i.f_hidden, "b_hidden": i.b_hidden, "actor_hidden": i.actor_hidden,
                "encoding": _ENCODING_NAMES.get(i.encoding, i.encoding), "seed": i.seed,
                "env_steps": i.env_steps, "updates": i.updates, "episodes": i.episodes,
                "transitions": i.transitions}

    @property
    def kind(self) -> str:
        """"discrete" (argmax over F(s, ., z)^T z) or "continuous" (an actor pi(s, z))."""
        return _KINDS[capi.mofb_agent_get_kind(self._live())]

    @property
    def obs_dim(self) -> int:
        return self.info["obs_dim"]

    @property
    def num_actions(self) -> int:
        return self.info["num_actions"]

    @property
    def z_dim(self) -> int:
        return self.info["z_dim"]

    def __repr__(self) -> str:
        if self._handle is None:
            return "<mofb.Agent closed>"
        i = self.info
        return (f"<mofb.Agent z_dim={i['z_dim']}, hidden={i['f_hidden']}/{i['b_hidden']}, "
                f"encoding={i['encoding']}, env_steps={i['env_steps']}, updates={i['updates']}>")
