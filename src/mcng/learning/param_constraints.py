"""Declared constraints on an estimator's parameters, as scikit-learn's
``_parameter_constraints`` are: a table from parameter name to what it may be, checked in one
place, each refusal naming the parameter, what it must be, and the value it got.

Only what :class:`mcng.learning.gas.NeuralGas` needs: numbers in an interval (whole numbers or
finite reals, optionally None), one of a few options, and a random state.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Integral, Real
from typing import Any, Literal, Protocol

import numpy as np


class Constraint(Protocol):
    def accepts(self, value: Any) -> bool: ...

    def describe(self) -> str: ...


@dataclass(frozen=True)
class Interval:
    """A finite number (a whole one with ``integer``) between ``low`` and ``high`` (None: no
    bound), ``closed`` at the ends named; ``none`` also accepts None; ``why`` is said after."""

    low: float | None
    high: float | None
    closed: Literal["left", "right", "both", "neither"] = "left"
    integer: bool = False
    none: bool = False
    why: str = ""

    def accepts(self, value: Any) -> bool:
        if value is None:
            return self.none
        kind = Integral if self.integer else Real
        if isinstance(value, bool) or not isinstance(value, kind) or not math.isfinite(value):
            return False
        if self.low is not None:
            if value < self.low or (value == self.low and self.closed in ("right", "neither")):
                return False
        if self.high is not None:
            if value > self.high or (value == self.high and self.closed in ("left", "neither")):
                return False
        return True

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a finite number"
        low_closed = self.closed in ("left", "both")
        high_closed = self.closed in ("right", "both")
        if self.low is not None and self.high is not None:
            bounds = (f" in {'[' if low_closed else '('}{self.low:g}, "
                      f"{self.high:g}{']' if high_closed else ')'}")
        elif self.low is not None:
            bounds = f" {'>=' if low_closed else '>'} {self.low:g}"
        elif self.high is not None:
            bounds = f" {'<=' if high_closed else '<'} {self.high:g}"
        else:
            bounds = ""
        text = ("None or " if self.none else "") + kind + bounds
        return f"{text} ({self.why})" if self.why else text


@dataclass(frozen=True)
class OneOf:
    """One of ``options``."""

    options: tuple[Any, ...]

    def accepts(self, value: Any) -> bool:
        return any(value == option for option in self.options)

    def describe(self) -> str:
        return "one of " + ", ".join(str(option) for option in self.options)


@dataclass(frozen=True)
class RandomState:
    """What ``numpy.random.default_rng`` takes as a seed: None, an integer >= 0, a Generator,
    a BitGenerator or a SeedSequence."""

    def accepts(self, value: Any) -> bool:
        if value is None or isinstance(value, np.random.Generator | np.random.BitGenerator
                                       | np.random.SeedSequence):
            return True
        return isinstance(value, Integral) and not isinstance(value, bool) and value >= 0

    def describe(self) -> str:
        return "None, an integer >= 0 or a numpy.random.Generator"


def check_params(constraints: Mapping[str, Constraint], params: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` for the first parameter (in table order) its constraint refuses."""
    for name, constraint in constraints.items():
        value = params[name]
        if not constraint.accepts(value):
            raise ValueError(f"{name} must be {constraint.describe()}, got {value!r}")
