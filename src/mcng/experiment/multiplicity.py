"""Holm's correction over a family of claims judged together.

A stage that judges several claims on the same run (about twenty behavioural claims, say)
would call some of them supported by chance alone if each were judged at the level meant for
one.  Holm's step-down procedure (``statsmodels.stats.multitest.multipletests``,
``method="holm"``) keeps the chance of any false "supported" in the family at the level, and
is uniformly more powerful than Bonferroni.  A claim without a p-value (nan: too few units to
test) is not a member of the family and keeps nan.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def holm_adjusted(p_values: Sequence[float]) -> np.ndarray:
    """Holm-adjusted p-values, in the order given; nan where the raw one is nan."""
    from statsmodels.stats.multitest import multipletests

    p = np.asarray(p_values, dtype=float)
    if p.ndim != 1:
        raise ValueError(f"p_values must be one-dimensional, got shape {p.shape}")
    if np.any((p < 0) | (p > 1)):
        raise ValueError(f"p-values must lie in [0, 1], got {p[(p < 0) | (p > 1)].tolist()}")
    adjusted = np.full(p.shape, np.nan)
    members = ~np.isnan(p)
    if members.any():
        # alpha only decides multipletests' reject flags, which are not used here.
        adjusted[members] = multipletests(p[members], method="holm")[1]
    return adjusted
