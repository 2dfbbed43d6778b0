"""The kinds of net: what each is for every stage, check, table and figure that tells them apart.

:data:`NET_KINDS` is the one place that says what each kind of net is: whether it has a gas,
is the plain NG others are compared with, has a Table 1 row, needs d_GP, which shared ``gas``
settings it inherits and which settings are its own, and what its claim on the representation
says.  The config validator, the gas stage, the tables, the representation claims and the
report consult it, so a new kind is its entry here (with its rule in :mod:`mcng.learning.gas`
where the gas needs a new one, and in :data:`mcng.learning.nets.FIT_INPUTS` what its training
reads of the random walk).  Light on purpose (no numpy, no numba): the tables and the report
read it, and their stages should not rerun when a learner's code changes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

# What a net's situations are: a gas's winners, or the cells of the true geometry.
MAP_KINDS = ("gas", "perfect")
# Where a gas learns its map: on the closed set of its seed's random walk (the paper's nets),
# or from its own stream of views while it acts (mcng.learning.acting; the ``learning``
# setting).
LEARNING = ("closed", "acting")
# The family of the claims of the nets beyond the paper: adjusted apart from the paper's, and
# shown in the report's section "Beyond the paper".
BEYOND = "beyond the paper"
# The paper's premise that the representation claims test (its section 6).
_MAGNIFICATION_PREMISE = "magnification control \"emphasizes situations with a low probability\""
_UTILITY_PREMISE = ("\"A clustering according to the utility of the action in addition to the "
                    "input data seems sensible and necessary.\"")


@dataclass(frozen=True)
class NetKind:
    """What a kind of net is.

    ``gas``: it has units in sensory space (trained by ``train_gas``; Figure 2, where the units
    sit).  ``plain``: the plain NG every other gas of its size is compared with.
    ``magnification``: a Table 1 row, its winner entropy judged against the plain net.
    ``dimension``: its gas needs d_GP.  ``shared``: the ``gas`` section's settings it inherits
    beyond the schedule; ``own``: its settings that are not the gas's (its walk inputs read
    them).  ``noun``, ``premise`` and ``family``: its claim "more units on near views than the
    plain net" (how it names the net, the words it tests, the family it is adjusted in; none
    for a plain net).
    """

    gas: bool = True
    plain: bool = False
    magnification: bool = False
    dimension: bool = False
    shared: tuple[str, ...] = ()
    own: tuple[str, ...] = ()
    noun: str = ""
    premise: str = ""
    family: str = ""


# Keyed by a gas's control rule (the ``control`` setting), and by the map kind of a net that is
# no gas.
NET_KINDS: dict[str, NetKind] = {
    "none": NetKind(plain=True),
    "literal": NetKind(magnification=True, dimension=True, shared=("eps_max", "eps0"),
                       noun="controlled net", premise=_MAGNIFICATION_PREMISE,
                       family="representation"),
    "smoothed": NetKind(magnification=True, dimension=True, shared=("eps_max",),
                        noun="controlled net", premise=_MAGNIFICATION_PREMISE,
                        family="representation"),
    "utility": NetKind(shared=("eps_max",), own=("utility_gain", "utility_discount"),
                       noun="utility net", premise=_UTILITY_PREMISE, family=BEYOND),
    "perfect": NetKind(gas=False),
    # Plain or under a control rule (its ``control``), learning its map while it acts: it
    # estimates d_GP from its own views, so it reads no dimension stage.
    "acting": NetKind(shared=("eps_max", "eps0"),
                      own=("learning", "closed", "eta_min", "calibration_steps")),
}


def map_kind(settings: Mapping[str, Any]) -> str:
    """The net's map kind (``gas`` unless it sets ``map``); an unknown kind is refused."""
    kind = settings.get("map", "gas")
    if kind not in MAP_KINDS:
        raise ValueError(f"unknown map kind {kind!r}; expected one of {MAP_KINDS}")
    return kind


def has_gas(settings: Mapping[str, Any]) -> bool:
    """Whether the net is a gas (trained on the sensory vectors, with units in their space)."""
    return map_kind(settings) == "gas"


def learns_while_acting(settings: Mapping[str, Any]) -> bool:
    """Whether the net is a gas that learns its map from its own stream while it acts (not on
    the closed set of its walk); an unknown ``learning`` is refused."""
    learning = settings.get("learning", "closed")
    if learning not in LEARNING:
        raise ValueError(f"unknown learning {learning!r}; expected one of {LEARNING}")
    return has_gas(settings) and learning == "acting"


def kind_name(settings: Mapping[str, Any]) -> str:
    """The key of the net's kind in :data:`NET_KINDS`: ``acting`` for a gas that learns while
    it acts, else its control rule, or its map kind if it is no gas."""
    if learns_while_acting(settings):
        return "acting"
    return settings["control"] if has_gas(settings) else map_kind(settings)


def net_kind(settings: Mapping[str, Any]) -> NetKind:
    """The net's :class:`NetKind`; an unknown one is refused."""
    name = kind_name(settings)
    if name not in NET_KINDS:
        raise ValueError(f"unknown kind of net {name!r}; expected one of {tuple(NET_KINDS)}")
    return NET_KINDS[name]
