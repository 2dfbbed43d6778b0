"""Every net's situation map for a stage that learns or tries them, from the stage's files.

The sensorimotor and trial stages take every net's map (``maps``: the net's map settings,
:func:`mcng.pipeline.config.map_settings`) and the gases' files in the order of the gas nets
among them: a perfect map has no file, and is built from the scenario and the robot.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from mcng.learning.nets import build_situation_map, has_gas
from mcng.learning.sensorimotor import SituationMap
from mcng.pipeline.intermediates import GAS, load_intermediate


def situation_maps(
    maps: Mapping[str, Mapping[str, Any]],
    gas_paths: Sequence[str | os.PathLike[str]],
    scenario: Any,
    robot: Mapping[str, Any],
) -> Iterator[tuple[str, SituationMap]]:
    """(net, its situation map) in the order of ``maps``, each built when it is reached."""
    gas_nets = [net for net, settings in maps.items() if has_gas(settings)]
    if len(gas_nets) != len(gas_paths):
        raise ValueError(f"{len(gas_paths)} gas files for the {len(gas_nets)} gas nets "
                         f"{gas_nets}")
    paths = dict(zip(gas_nets, gas_paths, strict=True))
    for net, settings in maps.items():
        prototypes = load_intermediate(paths[net], GAS)["prototypes"] if net in paths else None
        yield net, build_situation_map(settings, prototypes, scenario, robot)
