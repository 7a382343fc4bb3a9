"""Zero-shot Pareto extraction: from a frozen agent and an environment (the training layout
or another with the same spaces), the Pareto front for any preferences, without learning.
"""
from __future__ import annotations

import json
import math
import os
import threading
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _arrays, _names, capi
from ._handle import HandleOwner
from ._progress import Progress, ProgressRelay
from .agent import Agent
from .env import Env

# The library's names (mofb_enum_*), which the CLI and exported reports use too.
STRATEGIES = _names.names(capi.MOFB_ENUM_CANDIDATE_STRATEGY)
# The names of 1.0 and 1.1's Python package, still accepted.
_STRATEGY_ALIASES = {"pool": "pool_only", "pool+gaussian": "pool_plus_gaussian",
                     "pool+embedding": "pool_plus_embedding", "embedding": "embedding_only"}
WEIGHT_SCHEMES = _names.names(capi.MOFB_ENUM_WEIGHT_SCHEME)
PHASES = _names.by_value(capi.MOFB_ENUM_JOB_PHASE)
STATES = _names.by_value(capi.MOFB_ENUM_JOB_STATE)
_UTILITIES = _names.names(capi.MOFB_ENUM_UTILITY_KIND)
_FRONTS = _names.names(capi.MOFB_ENUM_FRONT_KIND)
_EXPORTS = _names.names(capi.MOFB_ENUM_EXPORT_FORMAT)

Utility = Union[str, Callable[[np.ndarray, np.ndarray], float]]

PROTOCOLS = _names.names(capi.MOFB_ENUM_JOB_PROTOCOL)
_NORMALISATIONS = _names.names(capi.MOFB_ENUM_NORMALISATION)
# 1.1's spellings, still accepted.
_PROTOCOL_ALIASES = {"whole-pool": "whole_pool"}
_NORMALISATION_ALIASES = {"all": "all_candidates"}

# Every field of mofb_job_options is an option of the same name (the struct, from the public
# header, is the table: a field added there is an option here with no edit); these are the
# fields set otherwise (the strategy argument, the flags below) ...
_NOT_OPTIONS = {"struct_size", "strategy", "flags", "this", "thisown"}
# ... and the shorter names of 1.0, still accepted.
_OPTION_ALIASES = {"gaussians": "gaussian_count", "threads": "num_threads",
                   "pool_restarts": "pool_restart_ratio", "waypoint_hop": "waypoint_max_hop"}


def _option_fields() -> Dict[str, type]:
    """The options: each field of mofb_job_options and its type (float or int), read from a
    default-constructed struct."""
    o = capi.mofb_job_options()
    return {name: type(getattr(o, name)) for name in dir(o)
            if not name.startswith("_") and name not in _NOT_OPTIONS
            and isinstance(getattr(o, name), (int, float))}


_OPTION_FIELDS = _option_fields()


def _set_option(o: Any, name: str, value: Any) -> None:
    field = _OPTION_ALIASES.get(name, name)
    if field not in _OPTION_FIELDS:
        known = sorted(list(_OPTION_FIELDS) + list(_OPTION_ALIASES) +
                       ["allow_untrained", "normalisation", "protocol", "select_discounted"])
        raise TypeError(f"unknown extraction option {name!r}; known: {known}")
    if _OPTION_FIELDS[field] is float:
        setattr(o, field, float(value))
        return
    v = _arrays.count(value, name)
    try:
        setattr(o, field, v)
    except OverflowError:
        raise ValueError(f"{name} is {v}, above the limit of its field") from None


def _set_flag(o: Any, name: str, value: Any, bit: int) -> None:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a bool, not {type(value).__name__}")
    if value:
        o.flags |= bit


def _job_options(strategy: str, options: Dict[str, Any]) -> Any:
    strategy = _STRATEGY_ALIASES.get(strategy, strategy)
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy is {strategy!r}, expected one of {list(STRATEGIES)}")
    o = capi.mofb_job_options()
    o.strategy = STRATEGIES[strategy]
    protocol = options.pop("protocol", "whole_pool")
    protocol = _PROTOCOL_ALIASES.get(protocol, protocol)
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol is {protocol!r}, expected one of {list(PROTOCOLS)}")
    # The protocol's presets first, so that the options given explicitly win.
    capi.mofb_job_options_apply_protocol(o, PROTOCOLS[protocol])
    for name, value in options.items():
        if name == "allow_untrained":
            _set_flag(o, name, value, capi.MOFB_JOB_ALLOW_UNTRAINED)
        elif name == "select_discounted":
            _set_flag(o, name, value, capi.MOFB_JOB_SELECT_DISCOUNTED)
        elif name == "normalisation":
            value = _NORMALISATION_ALIASES.get(value, value)
            if value not in _NORMALISATIONS:
                raise ValueError(f"normalisation is {value!r}, expected one of "
                                 f"{list(_NORMALISATIONS)}")
            if _NORMALISATIONS[value] == capi.MOFB_NORMALISATION_ALL_CANDIDATES:
                o.flags |= capi.MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES
        else:
            _set_option(o, name, value)
    return o


def _metrics_dict(m: Any) -> Dict[str, Any]:
    # The library's serialisation (mofb_front_metrics_json), so that the keys are the report's;
    # a metric without a value is NaN here, as in the struct.
    return {k: math.nan if v is None else v
            for k, v in json.loads(capi.mofb_front_metrics_json(m)).items()}


@dataclass(frozen=True)
class Route:
    """A composite candidate's hops before its latent: the greedy policy of latents[h] until the
    observation enters waypoints[h] or budgets[h] steps have passed, then the next hop."""

    latents: np.ndarray    # (hops, z_dim)
    waypoints: np.ndarray  # (hops, obs_dim)
    budgets: np.ndarray    # (hops,) uint64

    @property
    def hops(self) -> int:
        return int(self.budgets.shape[0])


@dataclass(frozen=True)
class ExtractionResult:
    """The results of one extraction run. Returns are undiscounted; fronts and weights are over
    `objectives`, per-weight returns (estimated, evaluated) over all of the environment's."""

    env: str
    objectives: Tuple[int, ...]
    objective_names: Tuple[str, ...]
    weights: np.ndarray                 # (num_weights, k)
    latents: np.ndarray                 # (num_weights, z_dim): the selected z per weight
    estimated: np.ndarray               # (num_weights, reward_dim)
    evaluated: np.ndarray               # (num_weights, reward_dim)
    fronts: Dict[str, np.ndarray]       # "selected", "archive": (m, k)
    metrics: Dict[str, Dict[str, Any]]  # "selected", "archive": recovered, hypervolume, ...
    hv_reference: np.ndarray            # (k,)
    reference_front: Optional[np.ndarray]  # (r, k) undiscounted, or None
    info: Dict[str, Any] = field(default_factory=dict)
    # Per weight, the hops its selection follows before its latent (docs/extraction.md,
    # "Waypoints"): None for a plain candidate, else a Route.
    routes: Tuple[Optional["Route"], ...] = ()

    @property
    def selected_front(self) -> np.ndarray:
        return self.fronts["selected"]

    @property
    def archive_front(self) -> np.ndarray:
        return self.fronts["archive"]

    @property
    def recovered(self) -> int:
        """Reference points the selected front recovers."""
        return self.metrics["selected"]["recovered"]

    def to_dict(self) -> Dict[str, Any]:
        """Plain lists and numbers, e.g. for json.dump."""
        def plain(v: Any) -> Any:
            if isinstance(v, np.ndarray):
                return v.tolist()
            if isinstance(v, dict):
                return {k: plain(x) for k, x in v.items()}
            if isinstance(v, tuple):
                return [plain(x) for x in v]
            if isinstance(v, Route):
                return {"latents": v.latents.tolist(), "waypoints": v.waypoints.tolist(),
                        "budgets": v.budgets.tolist()}
            return v
        return {k: plain(getattr(self, k)) for k in self.__dataclass_fields__}

    def __repr__(self) -> str:
        m = self.metrics["selected"]
        ref = f"{m['recovered']}/{m['reference_size']} recovered, " if m["has_reference"] else ""
        return (f"<mofb.ExtractionResult {self.env}: {len(self.weights)} weights, "
                f"{len(self.selected_front)} selected points, {ref}"
                f"hypervolume {m['hypervolume']:.4g}>")


class Job(HandleOwner):
    """An extraction job: candidates (B of visited observations, Gaussian latents, reward
    embeddings), their rollouts, and per-weight selection; see docs/extraction.md.

    Preferences (objectives, weights, utility, hypervolume reference) are late-bound: after a
    run, changing them and running again reuses the cached returns, with no environment step
    on a deterministic environment. The job keeps the agent and environment alive; while it
    exists, training or re-configuring the agent raises mofb.StateError (close the job first).

    An agent that never trained is refused (mofb.StateError) unless allow_untrained=True: the
    untrained-network control, Agent(env, seed=s) with no training, given the same candidates,
    weights and seeds as a pretrained agent, shows what pretraining itself contributes.

    normalisation="archive" (default) normalises the automatic Chebyshev utility over the ideal
    and nadir of the non-dominated candidates; "all_candidates" ("all" in 1.1) over every
    candidate's estimate (1.0).

    protocol="paper" selects as the seed paper does (docs/extraction.md): each weight from its own
    seeded random subset of 96 candidates (subset_size), with 3 estimation and 20 evaluation
    episodes (the library's preset, mofb_job_options_apply_protocol; options given explicitly
    win); pair it with the linear utility (the default). protocol="whole_pool" (default;
    "whole-pool" in 1.1) lets every weight choose from every candidate.

    strategy="adaptive" searches around each weight's best candidates until the first run has
    taken search_budget environment steps (default 100000); later runs select from the cache
    unless set_search_budget() asks for a refinement.
    """

    _kind = "job"

    def __init__(self, agent: Agent, env: Env, *, strategy: str = "pool_plus_gaussian",
                 **options: Any):
        if not isinstance(agent, Agent):
            raise TypeError(f"agent must be a mofb.Agent, not {type(agent).__name__}")
        if not isinstance(env, Env):
            raise TypeError(f"env must be a mofb.Env, not {type(env).__name__}")
        self._agent_handle = agent._live()
        self._env_handle = env._live()
        self._env_name = env.name
        self._objective_names = env.objective_names
        self._env = env
        self._reward_dim = env.reward_dim
        self._objectives: Tuple[int, ...] = tuple(range(env.reward_dim))
        self._handle = capi.mofb_job_create(self._agent_handle, self._env_handle,
                                            _job_options(strategy, options))
        self._utility_fn: Optional[Callable[..., float]] = None
        self._thread: Optional[threading.Thread] = None
        self._thread_error: Optional[BaseException] = None
        self._thread_result: Optional[ExtractionResult] = None
        self._cancel_requested = False

    # --- Preferences -------------------------------------------------------------------------

    @property
    def objectives(self) -> Tuple[int, ...]:
        """The reward indices weights and fronts refer to (None sets all)."""
        return self._objectives

    @objectives.setter
    def objectives(self, indices: Optional[Sequence[int]]) -> None:
        idx = None if indices is None else _arrays.integers(indices, "objectives", (None,), np.uint32)
        capi.mofb_job_set_objectives(self._live(), idx)
        self._objectives = tuple(range(self._reward_dim)) if idx is None else tuple(int(i) for i in idx)

    def set_weights(self, weights: Any) -> None:
        """The weights: (num_weights, k) non-negative values, k = number of objectives."""
        w = _arrays.floats(weights, "weights")
        if w.ndim == 1:
            w = w.reshape(1, -1)
        _arrays.check_shape(w, (None, self.info["num_objectives"]), "weights")
        capi.mofb_job_set_weights(self._live(), w, w.shape[0])

    def generate_weights(self, count: int, scheme: str = "auto", seed: int = 0) -> None:
        """scheme "even" (count weights, 2 objectives), "lattice" (count divisions per
        objective), "random" (count Dirichlet(1) weights from seed), or "auto": "even" for 2
        objectives, else "lattice"."""
        if scheme == "auto":
            scheme = "even" if len(self._objectives) == 2 else "lattice"
        if scheme not in WEIGHT_SCHEMES:
            raise ValueError(f"scheme is {scheme!r}, expected one of {sorted(WEIGHT_SCHEMES)}")
        capi.mofb_job_generate_weights(self._live(), WEIGHT_SCHEMES[scheme],
                                       _arrays.count(count, "count"), _arrays.count(seed, "seed"))

    def set_utility(self, utility: Utility = "linear", reference: Optional[Sequence[float]] = None) -> None:
        """"linear" (w . R), "chebyshev" (normalised automatically, or against the utopia point
        `reference`), or a callable utility(returns, weight) -> float."""
        if callable(utility):
            if reference is not None:
                raise TypeError("reference applies to the chebyshev utility only")
            capi.mofb_job_set_utility_fn(self._live(), utility)
            self._utility_fn = utility  # the C job borrows it
            return
        kinds = _UTILITIES
        if utility not in kinds:
            raise ValueError(f"utility is {utility!r}, expected one of {list(kinds)} or a callable")
        ref = None if reference is None else _arrays.floats(reference, "reference", (None,))
        capi.mofb_job_set_utility(self._live(), kinds[utility], ref)
        self._utility_fn = None

    def set_search_budget(self, env_steps: int) -> None:
        """strategy="adaptive": the environment steps the next run may take searching around
        the current weights (a refinement run); every successful run resets it to 0."""
        steps = _arrays.count(env_steps, "env_steps")
        if steps >= 1 << 64:
            raise ValueError(f"env_steps is {steps}, above the limit {(1 << 64) - 1}")
        capi.mofb_job_set_search_budget(self._live(), steps)

    def set_hv_reference(self, reference: Optional[Sequence[float]]) -> None:
        """The hypervolume reference point (None = the environment's default)."""
        ref = None if reference is None else _arrays.floats(reference, "reference", (None,))
        capi.mofb_job_set_hv_reference(self._live(), ref)

    # --- Sharding (docs/scaling.md) -------------------------------------------------------------

    def plan(self, progress: Progress = None) -> Dict[str, int]:
        """Prepares the next run's first estimation stage so that processes can split it (the
        pool's rollouts on the first call): {"candidates", "chunk_size",
        "values_per_candidate"}. Every process that made the same job gets the same plan."""
        self._require_not_started()
        with self._env._collecting_callback_errors():
            count, chunk, width = capi.mofb_job_plan(self._live(),
                                                     ProgressRelay(progress, every=None))
        return {"candidates": count, "chunk_size": chunk, "values_per_candidate": width}

    def shard_range(self, shard: int, num_shards: int) -> Tuple[int, int]:
        """(first, count) of shard `shard` of `num_shards`: whole chunks of the plan."""
        return tuple(capi.mofb_job_shard_range(
            self._live(), _arrays.count(shard, "shard"),
            _arrays.count(num_shards, "num_shards", minimum=1)))

    def evaluate_range(self, first: int, count: int, progress: Progress = None) -> None:
        """Rolls out the planned candidates [first, first + count) (whole chunks)."""
        self._require_not_started()
        with self._env._collecting_callback_errors():
            capi.mofb_job_evaluate_range(self._live(), _arrays.count(first, "first"),
                                         _arrays.count(count, "count"),
                                         ProgressRelay(progress, every=None))

    def export_range(self, first: int, count: int) -> np.ndarray:
        """The values of the planned candidates [first, first + count), one row each: the
        undiscounted returns, the discounted ones and the env steps (2 * reward_dim + 1)."""
        first, count = _arrays.count(first, "first"), _arrays.count(count, "count")
        width = 2 * self._reward_dim + 1
        return capi.mofb_job_export_range(count * width, self._live(), first,
                                          count).reshape(count, width)

    def import_range(self, first: int, values: Any) -> None:
        """Stores rows exported by another process for the planned candidates from `first`."""
        rows = _arrays.rows(values, "values", 2 * self._reward_dim + 1)
        capi.mofb_job_import_range(self._live(), _arrays.count(first, "first"), rows.shape[0],
                                   rows.ravel())

    def plan_latents(self, first: int, count: int) -> np.ndarray:
        """The latents of the planned candidates [first, first + count), one row each."""
        first, count = _arrays.count(first, "first"), _arrays.count(count, "count")
        z_dim = self.info["z_dim"]
        return capi.mofb_job_get_plan_latents(count * z_dim, self._live(), first,
                                              count).reshape(count, z_dim)

    # --- Running -----------------------------------------------------------------------------

    def run(self, progress: Progress = None) -> ExtractionResult:
        """Runs on this thread (the GIL is released meanwhile). progress(dict) gets phase, done,
        total, env_steps, elapsed_seconds; returning True cancels (CanceledError)."""
        self._require_not_started()
        with self._env._collecting_callback_errors():
            capi.mofb_job_run(self._live(), ProgressRelay(progress, every=None))
        return self.result()

    def start(self, progress: Progress = None) -> "Job":
        """Runs on a background thread; wait() returns the result or raises the run's error."""
        self._require_not_started()
        handle = self._live()
        self._cancel_requested = False

        def check_cancel(info: Dict[str, Any]) -> Any:
            # A cancel() that came before the C run started is honoured at the first report.
            return self._cancel_requested or (progress is not None and progress(info))

        relay = ProgressRelay(check_cancel, every=None)

        def body() -> None:
            try:
                with self._env._collecting_callback_errors():
                    capi.mofb_job_run(handle, relay)
                self._thread_result = self.result()
            except BaseException as error:  # handed to wait()
                self._thread_error = error

        self._thread_error = self._thread_result = None
        self._thread = threading.Thread(target=body, name="mofb-job", daemon=True)
        self._thread.start()
        return self

    def wait(self, timeout: Optional[float] = None) -> ExtractionResult:
        """Waits for start()'s run: its result, or its exception. TimeoutError on timeout."""
        if self._thread is None:
            raise capi.StateError("the job was not started")
        self._thread.join(timeout)
        if self._thread.is_alive():
            raise TimeoutError(f"the job is still running after {timeout} s")
        self._thread = None
        if self._thread_error is not None:
            error, self._thread_error = self._thread_error, None
            raise error
        return self._thread_result

    @property
    def running(self) -> bool:
        return self.state == "running"

    def cancel(self) -> None:
        """Asks a running job to stop (its run raises CanceledError). Safe from any thread."""
        self._cancel_requested = True
        capi.mofb_job_cancel(self._live())

    @property
    def progress(self) -> Dict[str, Any]:
        """A snapshot of the current or last run's progress."""
        p = capi.mofb_job_get_progress(self._live())
        return {"phase": PHASES.get(p.phase, p.phase), "done": p.done, "total": p.total,
                "env_steps": p.env_steps, "elapsed_seconds": p.elapsed_seconds}

    @property
    def state(self) -> str:
        return STATES.get(capi.mofb_job_get_info(self._live()).state, "unknown")

    @property
    def info(self) -> Dict[str, Any]:
        i = capi.mofb_job_get_info(self._live())
        return {"state": STATES.get(i.state, i.state), "reward_dim": i.reward_dim,
                "num_objectives": i.num_objectives, "num_weights": i.num_weights,
                "z_dim": i.z_dim, "num_candidates": i.num_candidates,
                "pool_observations": i.pool_observations, "total_env_steps": i.total_env_steps,
                "last_run_env_steps": i.last_run_env_steps, "last_run_seconds": i.last_run_seconds,
                "route_candidates": i.route_candidates, "obs_dim": i.obs_dim}

    # --- Results -------------------------------------------------------------------------------

    def _front(self, which: str, k: int) -> np.ndarray:
        handle = self._live()
        _, n = capi.mofb_job_get_front(0, handle, _FRONTS[which])
        points, n = capi.mofb_job_get_front(n * k, handle, _FRONTS[which])
        return points.reshape(n, k)

    def result(self) -> ExtractionResult:
        """The last successful run's results (StateError before one or while running)."""
        handle = self._live()
        i = self.info
        objectives = tuple(int(x) for x in capi.mofb_job_get_objectives(i["num_objectives"], handle))
        k, n, d, r = len(objectives), i["num_weights"], i["z_dim"], i["reward_dim"]
        weights = capi.mofb_job_get_weights(n * k, handle).reshape(n, k)
        latents, estimated, evaluated = capi.mofb_job_get_selection(n * d, n * r, n * r, handle)
        routes = tuple(self._route(w, d) for w in range(n))
        fronts = {name: self._front(name, k) for name in _FRONTS}
        metrics = {name: _metrics_dict(capi.mofb_job_get_metrics(handle, code))
                   for name, code in _FRONTS.items()}
        reference = None
        if metrics["selected"]["has_reference"]:
            reference = self._env.pareto_front(1.0, objectives) if not self._env.closed else None
        return ExtractionResult(
            env=self._env_name, objectives=objectives,
            objective_names=tuple(self._objective_names[o] for o in objectives),
            weights=weights, latents=latents.reshape(n, d), estimated=estimated.reshape(n, r),
            evaluated=evaluated.reshape(n, r), fronts=fronts, metrics=metrics,
            hv_reference=capi.mofb_job_get_hv_reference(k, handle), reference_front=reference,
            info={"num_candidates": i["num_candidates"], "pool_observations": i["pool_observations"],
                  "route_candidates": i["route_candidates"],
                  "env_steps": i["last_run_env_steps"], "seconds": i["last_run_seconds"]},
            routes=routes)

    def _route(self, weight: int, d: int) -> Optional[Route]:
        handle = self._live()
        hops = capi.mofb_job_get_route(0, 0, 0, handle, weight)[0]
        if hops == 0:
            return None
        obs_dim = self.info["obs_dim"]
        _, latents, waypoints, budgets = capi.mofb_job_get_route(
            hops * d, hops * obs_dim, hops, handle, weight)
        return Route(latents=latents.reshape(hops, d), waypoints=waypoints.reshape(hops, obs_dim),
                     budgets=budgets)

    def export(self, path: Union[str, "os.PathLike[str]"], format: str = "json") -> None:
        """Writes the last run's results atomically: "json" (everything), "csv" (per weight) or
        "html" (the front explorer, see to_html)."""
        if format not in _EXPORTS:
            raise ValueError(f"format is {format!r}, expected 'json', 'csv' or 'html'")
        capi.mofb_job_export(self._live(), os.fspath(path), _EXPORTS[format])

    def to_html(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the front explorer atomically: one self-contained page (no network) with the
        fronts, every weight's choice, preference sliders that re-select from the job's cached
        estimates as the library does, and the selectable policies' episodes."""
        self.export(path, "html")

    # --- Lifetime ------------------------------------------------------------------------------

    def _require_not_started(self) -> None:
        if self._thread is not None and self._thread.is_alive():
            raise capi.StateError("the job is running: wait() for it first")

    def close(self) -> None:
        """Cancels a background run, waits for it, and releases the job. Idempotent."""
        if self._handle is None:
            return
        if self._thread is not None:
            capi.mofb_job_cancel(self._handle)
            self._thread.join()
            self._thread = None
        self._handle = None

    def __repr__(self) -> str:
        if self._handle is None:
            return "<mofb.Job closed>"
        i = self.info
        return (f"<mofb.Job on {self._env_name!r}: {i['state']}, {i['num_objectives']} objectives, "
                f"{i['num_weights']} weights, {i['num_candidates']} cached candidates>")


def extract(agent: Agent, env: Env, *, weights: Union[int, Any, None] = None,
            scheme: str = "auto", objectives: Optional[Sequence[int]] = None,
            utility: Utility = "linear", reference: Optional[Sequence[float]] = None,
            strategy: str = "pool_plus_gaussian", progress: Progress = None,
            **options: Any) -> ExtractionResult:
    """One call: a Job on (agent, env) with these preferences, run once.

    weights: None (the default set), a count (generated with `scheme`, see
    Job.generate_weights), or an explicit (n, k) array. options are the
    Job's (pool_size, pool_episodes, gaussians, horizon, threads, seed, gamma, ...).
    """
    with Job(agent, env, strategy=strategy, **options) as job:
        if objectives is not None:
            job.objectives = objectives
        if isinstance(weights, (int, np.integer)) and not isinstance(weights, bool):
            job.generate_weights(int(weights), scheme, options.get("seed", 0))
        elif weights is not None:
            job.set_weights(weights)
        job.set_utility(utility, reference)
        return job.run(progress)
