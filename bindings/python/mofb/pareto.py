"""The Pareto toolkit (every objective maximised): non-dominated filtering, quality indicators
and weight generators. Point sets are (n, k) arrays; definitions in docs/metrics.md.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import _arrays, capi


def _points(value: Any, name: str, dim: int = None) -> np.ndarray:
    return _arrays.rows(value, name, dim)


def _pair(front: Any, reference: Any):
    r = _points(reference, "reference")
    f = _points(front, "front", r.shape[1])
    return f, r


def nondominated(points: Any) -> np.ndarray:
    """The non-dominated subset, duplicates removed, in input order."""
    p = _points(points, "points")
    k = p.shape[1]
    if k == 0:
        return p
    _, n = capi.mofb_pareto_filter(0, p, k)
    kept, n = capi.mofb_pareto_filter(n * k, p, k)
    return kept.reshape(n, k)


def hypervolume(points: Any, ref: Any) -> float:
    """Exact hypervolume (WFG) of the points against the reference point."""
    r = _arrays.floats(ref, "ref", (None,))
    return capi.mofb_pareto_hypervolume(_points(points, "points", len(r)), len(r), r)


def igd(front: Any, reference: Any) -> float:
    f, r = _pair(front, reference)
    return capi.mofb_pareto_igd(f, r, r.shape[1])


def igd_plus(front: Any, reference: Any) -> float:
    f, r = _pair(front, reference)
    return capi.mofb_pareto_igd_plus(f, r, r.shape[1])


def eum(front: Any, weights: Any) -> float:
    """Expected utility under linear utilities over the weights."""
    w = _points(weights, "weights")
    return capi.mofb_pareto_eum(_points(front, "front", w.shape[1]), w, w.shape[1])


def mul(front: Any, reference: Any, weights: Any) -> float:
    """Maximum utility loss against the reference under linear utilities over the weights."""
    f, r = _pair(front, reference)
    w = _points(weights, "weights", r.shape[1])
    return capi.mofb_pareto_mul(f, r, w, r.shape[1])


def sparsity(points: Any) -> float:
    p = _points(points, "points")
    return capi.mofb_pareto_sparsity(p, max(p.shape[1], 1))


def cardinality(points: Any) -> int:
    p = _points(points, "points")
    return capi.mofb_pareto_cardinality(p, max(p.shape[1], 1))


def recovered(front: Any, reference: Any, tolerance: float = 1e-4) -> int:
    """Reference points matched by a front point within `tolerance` in every objective."""
    f, r = _pair(front, reference)
    return capi.mofb_pareto_recovered(f, r, r.shape[1], float(tolerance))


def evenly_spaced_weights(count: int) -> np.ndarray:
    """(count, 2) weights (i / (count - 1), 1 - i / (count - 1))."""
    n = _arrays.count(count, "count")
    return capi.mofb_weights_evenly_spaced(2 * n, n).reshape(n, 2)


def simplex_lattice_weights(dim: int, divisions: int) -> np.ndarray:
    """The Das-Dennis lattice: every (k_1..k_dim) / divisions with sum k_i = divisions."""
    d = _arrays.count(dim, "dim", 1)
    n = capi.mofb_weights_simplex_lattice_count(d, _arrays.count(divisions, "divisions"))
    return capi.mofb_weights_simplex_lattice(n * d, d, divisions).reshape(n, d)


def random_weights(count: int, dim: int, seed: int = 0) -> np.ndarray:
    """Dirichlet(1) weights, bit-identical for a seed on every platform."""
    n, d = _arrays.count(count, "count"), _arrays.count(dim, "dim", 1)
    return capi.mofb_weights_random(n * d, n, d, _arrays.count(seed, "seed")).reshape(n, d)
