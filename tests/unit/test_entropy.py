"""The winner entropy, from labels and from counts."""

import math

import numpy as np
import pytest

from mcng.learning import gas
from mcng.learning.entropy import winner_entropy


def test_winner_entropy_function():
    n = 30
    assert winner_entropy(np.arange(n).repeat(4), n) == pytest.approx(math.log(n))
    assert winner_entropy(np.full(n, 7), n, kind="counts") == pytest.approx(math.log(n))
    assert winner_entropy(np.zeros(100, dtype=int), n) == 0.0
    labels = np.random.default_rng(0).integers(0, n, 1000)
    counts = np.bincount(labels, minlength=n)
    assert winner_entropy(labels, n) == pytest.approx(winner_entropy(counts, n))
    p = counts / counts.sum()
    assert winner_entropy(counts, n) == pytest.approx(-(p[p > 0] * np.log(p[p > 0])).sum())
    with pytest.raises(ValueError):
        winner_entropy(np.array([0, 30]), n)
    with pytest.raises(ValueError):
        winner_entropy(np.zeros(n), n, kind="counts")


def test_winner_entropy_of_counts_with_empty_units():
    assert winner_entropy(np.array([5, 0, 0]), 3, kind="counts") == 0.0
    assert winner_entropy(np.array([1, 1, 0, 0]), 4, kind="counts") == pytest.approx(np.log(2))
    with pytest.raises(ValueError, match="at least one win"):
        winner_entropy(np.zeros(3), 3, kind="counts")


def test_the_gas_module_serves_the_same_function():
    assert gas.winner_entropy is winner_entropy
