"""The winner entropy of a vector quantiser (the paper's eq. 4.2), in nats.

Its own module, light (numpy only), so that the tables can compute it from saved win counts
without importing the gas's compiled kernels; :mod:`mcng.learning.gas` uses and re-exports it.
"""

from __future__ import annotations

from typing import Literal

import numpy as np


def winner_entropy(
    labels_or_counts: np.ndarray,
    n_units: int,
    kind: Literal["auto", "labels", "counts"] = "auto",
) -> float:
    """Entropy H = −Σ p_i ln p_i (nats) of the winner distribution over ``n_units`` units (eq. 4.2).

    ``labels_or_counts`` is either winner indices (one per input, in ``0 … n_units−1``) or win
    counts per unit (length ``n_units``).  With ``kind="auto"`` an array of length
    ``n_units`` is taken as counts, anything else as labels; pass ``kind`` explicitly when
    there may be exactly ``n_units`` labels.  The maximum is ln(n_units).
    """
    if n_units < 1:
        raise ValueError(f"n_units must be >= 1, got {n_units}")
    values = np.asarray(labels_or_counts)
    if values.ndim != 1:
        raise ValueError(f"labels_or_counts must be 1-D, got shape {values.shape}")
    if kind == "auto":
        kind = "counts" if values.size == n_units else "labels"
    if kind == "labels":
        if values.size and (values.min() < 0 or values.max() >= n_units):
            raise ValueError(f"labels must lie in 0 … {n_units - 1}")
        counts = np.bincount(values.astype(np.int64), minlength=n_units).astype(float)
    elif kind == "counts":
        if values.size != n_units or np.any(values < 0) or not np.all(np.isfinite(values)):
            raise ValueError(f"counts must be {n_units} finite non-negative numbers")
        counts = values.astype(float)
    else:
        raise ValueError(f"kind must be 'auto', 'labels' or 'counts', got {kind!r}")
    total = counts.sum()
    if total <= 0:
        raise ValueError("winner_entropy needs at least one win")
    p = counts[counts > 0] / total
    return float(-(p * np.log(p)).sum())
