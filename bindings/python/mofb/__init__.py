"""libmofb for Python: zero-shot multi-objective reinforcement learning with Forward-Backward
agents.

    import mofb
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env)
    agent.train(env, 20_000)                         # reward-free pretraining
    result = mofb.extract(agent, mofb.make("dst-concave"), weights=121, utility="chebyshev")
    result.selected_front, result.metrics["selected"]["recovered"]

Modules: mofb.env (Env, make), mofb.agent (Agent), mofb.extract (Job, extract,
ExtractionResult), mofb.pareto (indicators, weights), mofb.plot (figures), mofb.errors.
Every call into the library releases the GIL.
"""
from . import capi
from .agent import Agent, param_info
from .env import Env, builtin_ids, make, registered_ids
from .errors import (CallbackError, CanceledError, Error, FileError, InternalError,
                     InvalidArgumentError, NotFoundError, NotSupportedError, OutOfMemoryError,
                     RangeError, StateError, VersionError)
from .extract import ExtractionResult, Job, Route, extract
from .vector_env import VectorEnv
from . import pareto

__version__: str = capi.mofb_version_string()

__all__ = ["Agent", "Env", "VectorEnv", "Job", "ExtractionResult", "Route", "extract", "make", "builtin_ids", "registered_ids",
           "param_info", "pareto", "capi", "Error", "InvalidArgumentError", "OutOfMemoryError",
           "RangeError", "StateError", "VersionError", "NotSupportedError", "FileError",
           "CallbackError", "CanceledError", "InternalError", "NotFoundError", "__version__"]
