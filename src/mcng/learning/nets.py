"""From a net's configured settings to its situation map: a Neural Gas, or the perfect map.

A net's settings (``mcng.pipeline.config.net_settings``) name its map kind (``map``, default
``gas``; :mod:`mcng.learning.kinds` says what each kind of net is).  A gas net names its control
rule; the control exponent and the dimension of the density estimate follow from the data:
d_eff = d_GP and, unless the net sets ``m`` itself, m = 2 / d_GP (the information-optimal
exponent, α' = 1).  A gas's training may read more of the random walk than its sensory vectors
(:data:`FIT_INPUTS`: the utility net's weights).  A perfect map
(:mod:`mcng.learning.perfect_map`) has no units in sensory space and no training of its own:
its situations are read from the true geometry, and it enters the sensorimotor learning and
the trials like a gas's winners.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from mcng.learning.gas import NeuralGas, information_optimal_exponent
from mcng.learning.kinds import has_gas, kind_name, net_kind
from mcng.learning.utility import collision_utility

if TYPE_CHECKING:
    from mcng.learning.sensorimotor import SituationMap


def _utility_weights(settings: Mapping[str, Any],
                     walk: Mapping[str, np.ndarray]) -> dict[str, Any]:
    return {"sample_weight": collision_utility(walk, settings["utility_gain"],
                                               settings["utility_discount"])}


# Per kind (mcng.learning.kinds.NET_KINDS) what ``NeuralGas.fit`` takes from the seed's random
# walk besides the sensory vectors; a kind not listed takes nothing more.
FIT_INPUTS: dict[str, Callable[[Mapping[str, Any], Mapping[str, np.ndarray]], dict[str, Any]]] = {
    "utility": _utility_weights,
}


def needs_dimension(settings: Mapping[str, Any]) -> bool:
    """Whether the net's gas depends on d_GP (the magnification control rules)."""
    return net_kind(settings).dimension


def control_exponent(settings: Mapping[str, Any], d_gp: float | None) -> tuple[float, float | None]:
    """(m, d_eff) of the net: (0, None) without control, else (``m`` or 2 / d_GP, d_GP)."""
    if not needs_dimension(settings):
        if settings.get("m", 0.0) != 0.0:
            raise ValueError(f"m = {settings['m']!r} is set on a net with control: "
                             f"{settings.get('control')}")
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
    own = ("m", "map", *net_kind(settings).own)
    params = {key: value for key, value in settings.items() if key not in own}
    return NeuralGas(m=m, d_eff=d_eff, random_state=random_state, **params)


def fit_inputs(settings: Mapping[str, Any], walk: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """The keyword arguments of the net's ``NeuralGas.fit`` that come from its seed's random
    walk (the utility net's sample weights; none for the others)."""
    name = kind_name(settings)
    return FIT_INPUTS[name](settings, walk) if name in FIT_INPUTS else {}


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
