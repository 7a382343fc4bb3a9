"""The Pareto toolkit from Python, against hand-computed values."""
import numpy as np
import pytest

import mofb
from mofb import pareto

POINTS = np.array([[1.0, 3.0], [2.0, 2.0], [3.0, 1.0], [1.0, 1.0], [2.0, 2.0]])


def test_nondominated_filter():
    assert pareto.nondominated(POINTS).tolist() == [[1, 3], [2, 2], [3, 1]]
    assert pareto.cardinality(POINTS) == 3


def test_hypervolume_and_distances():
    assert pareto.hypervolume(POINTS, [0, 0]) == pytest.approx(6.0)
    ref = [[1.0, 3.0], [3.0, 1.0]]
    assert pareto.igd([[1.0, 3.0]], ref) == pytest.approx((0 + np.hypot(2, 2)) / 2)
    assert pareto.igd_plus([[3.0, 3.0]], ref) == 0.0
    assert pareto.recovered(POINTS, ref) == 2
    w = [[1.0, 0.0], [0.0, 1.0]]
    assert pareto.eum(POINTS, w) == pytest.approx(3.0)
    assert pareto.mul([[2.0, 2.0]], ref, w) == pytest.approx(1.0)
    assert pareto.sparsity(pareto.nondominated(POINTS)) == pytest.approx(2.0)


def test_weights():
    assert pareto.evenly_spaced_weights(3).tolist() == [[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]]
    lattice = pareto.simplex_lattice_weights(3, 2)
    assert lattice.shape == (6, 3) and np.all(lattice.sum(axis=1) == 1.0)
    r = pareto.random_weights(4, 3, seed=7)
    assert np.array_equal(r, pareto.random_weights(4, 3, seed=7))
    assert not np.array_equal(r, pareto.random_weights(4, 3, seed=8))


def test_errors():
    with pytest.raises(ValueError, match="points has shape"):
        pareto.hypervolume(POINTS, [0, 0, 0])
    with pytest.raises(mofb.InvalidArgumentError, match="NaN|finite"):
        pareto.hypervolume([[np.nan, 1.0]], [0, 0])
    with pytest.raises(TypeError):
        pareto.nondominated([["a", "b"]])
    with pytest.raises(ValueError, match="front has shape"):
        pareto.igd(np.ones((2, 3)), np.ones((2, 2)))
    with pytest.raises(mofb.InvalidArgumentError, match="num_weights must be >= 2"):
        pareto.evenly_spaced_weights(1)


def test_low_level_helper_checks_whole_rows():
    with pytest.raises(mofb.RangeError, match="points holds 5 values, not a whole number of rows of 2"):
        mofb.capi.mofb_pareto_hypervolume(np.ones(5), 2, [0.0, 0.0])
