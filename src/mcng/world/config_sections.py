"""The simulator's config sections as frozen dataclasses: built from a mapping, checked, and
written back.

``RobotConfig``, ``CameraConfig`` and ``RewardConfig`` each stand for one section of
``config/config.yaml`` (``robot:``, ``camera:``, ``reward:``).  They are built the same way,
so that a typo in the config is refused with the section and key named rather than silently
replaced by a default: :class:`ConfigSection` gives them ``from_dict`` and ``to_dict``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, fields
from typing import Any, ClassVar, Self, TypeVar

C = TypeVar("C")


def config_from_dict(cls: type[C], values: Mapping[str, Any] | C | None, section: str) -> C:
    """Build the config dataclass ``cls`` from a config section; missing keys take defaults.

    An instance of ``cls`` is returned as is.  Unknown keys raise ``ValueError`` naming the
    key and the section, so a typo in ``config.yaml`` cannot silently fall back to a default.
    """
    if values is None:
        return cls()
    if isinstance(values, cls):
        return values
    if not isinstance(values, Mapping):
        raise ValueError(f"{section}: expected a mapping, got {type(values).__name__}")
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f"{section}: unknown key {unknown[0]!r} (expected some of "
                         f"{sorted(known)})")
    return cls(**values)


def coerce_numbers(config: Any, section: str, positive: bool = False) -> None:
    """Check that every field of the frozen dataclass ``config`` is a finite (positive) number,
    and store it as a float; a ``ValueError`` names ``section.field`` and the value."""
    wanted = "a positive finite number" if positive else "a finite number"
    for f in fields(config):
        value = getattr(config, f.name)
        if (isinstance(value, bool) or not isinstance(value, int | float)
                or not math.isfinite(value) or (positive and value <= 0)):
            raise ValueError(f"{section}.{f.name}: expected {wanted}, got {value!r}")
        object.__setattr__(config, f.name, float(value))


class ConfigSection:
    """Base of a frozen dataclass that is one section of the config, named by ``SECTION``."""

    SECTION: ClassVar[str]

    @classmethod
    def from_dict(cls, values: Mapping[str, Any] | None) -> Self:
        """From the config section (missing keys take the defaults, unknown ones are refused)."""
        return config_from_dict(cls, values, cls.SECTION)

    def to_dict(self) -> dict[str, Any]:
        """The config section this object was built from."""
        return asdict(self)  # type: ignore[call-overload]  # subclasses are dataclasses
