"""From a net's configured settings to its situation map: a Neural Gas, or the perfect map.

A net's settings (``mcng.pipeline.config.net_settings``) name its map kind (``map``, default
``gas``).  A gas net names its control rule; the control exponent and the dimension of the
density estimate follow from the data: d_eff = d_GP and, unless the net sets ``m`` itself,
m = 2 / d_GP (the information-optimal exponent, α' = 1).  A perfect map
(:mod:`mcng.learning.perfect_map`) has no units in sensory space and no training of its own:
its situations are read from the true geometry, and it enters the sensorimotor learning and
the trials like a gas's winners.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from mcng.learning.gas import NeuralGas, information_optimal_exponent

if TYPE_CHECKING:
    from mcng.learning.sensorimotor import SituationMap

# What a net's situations are: a gas's winners, or the cells of the true geometry.
MAP_KINDS = ("gas", "perfect")


def map_kind(settings: Mapping[str, Any]) -> str:
    """The net's map kind (``gas`` unless it sets ``map``); an unknown kind is refused."""
    kind = settings.get("map", "gas")
    if kind not in MAP_KINDS:
        raise ValueError(f"unknown map kind {kind!r}; expected one of {MAP_KINDS}")
    return kind


def has_gas(settings: Mapping[str, Any]) -> bool:
    """Whether the net is a gas (trained on the sensory vectors, with units in their space)."""
    return map_kind(settings) == "gas"


def needs_dimension(settings: Mapping[str, Any]) -> bool:
    """Whether the net's gas depends on d_GP (every rule but ``none``; no perfect map)."""
    return has_gas(settings) and settings["control"] != "none"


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
    params = {key: value for key, value in settings.items() if key not in ("m", "map")}
    return NeuralGas(m=m, d_eff=d_eff, random_state=random_state, **params)


def build_situation_map(
    settings: Mapping[str, Any],
    prototypes: np.ndarray | None,
    scenario: Any,
    robot: Mapping[str, Any],
) -> SituationMap:
    """The net's :class:`~mcng.learning.sensorimotor.SituationMap`: its trained gas's winners
    (from ``prototypes``), or the perfect map of ``scenario`` for ``robot``."""
    # Here: the workflow imports this module when it loads, and only a stage needs the
    # simulator's robot (pymunk) or the architecture's module.
    from mcng.learning.perfect_map import PerfectMap
    from mcng.learning.sensorimotor import GasMap

    if has_gas(settings):
        if prototypes is None:
            raise ValueError("a gas net's situation map needs its trained prototypes")
        return GasMap(NeuralGas.from_prototypes(prototypes))
    return PerfectMap(scenario, robot, settings["turns"], settings["edges_steps"])
