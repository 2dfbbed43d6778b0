"""From a net's configured settings to a :class:`~mcng.learning.gas.NeuralGas`.

A net's settings (``mcng.pipeline.config.net_settings``) name its control rule; the control exponent
and the dimension of the density estimate follow from the data: d_eff = d_GP and, unless the
net sets ``m`` itself, m = 2 / d_GP (the information-optimal exponent, α' = 1).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mcng.learning.gas import NeuralGas, information_optimal_exponent


def needs_dimension(settings: Mapping[str, Any]) -> bool:
    """Whether the net's gas depends on d_GP (every rule but ``none``)."""
    return settings["control"] != "none"


def control_exponent(settings: Mapping[str, Any], d_gp: float | None) -> tuple[float, float | None]:
    """(m, d_eff) of the net: (0, None) without control, else (``m`` or 2 / d_GP, d_GP)."""
    if not needs_dimension(settings):
        if settings.get("m", 0.0) != 0.0:
            raise ValueError(f"m = {settings['m']!r} is set on a net with control: none")
        return 0.0, None
    if d_gp is None:
        raise ValueError(f"control {settings['control']!r} needs the dimension d_GP")
    m = settings.get("m")
    return (information_optimal_exponent(d_gp) if m is None else float(m)), float(d_gp)


def build_gas(
    settings: Mapping[str, Any],
    d_gp: float | None,
    random_state: int | np.random.Generator | None,
) -> NeuralGas:
    """The untrained gas of a net: its settings, with m and d_eff from :func:`control_exponent`."""
    m, d_eff = control_exponent(settings, d_gp)
    params = {key: value for key, value in settings.items() if key != "m"}
    return NeuralGas(m=m, d_eff=d_eff, random_state=random_state, **params)
