"""Every library default that config/config.yaml also sets is the same value, and the
library's limits are the schema's: a default or a bound that drifts from the config fails here.

The config file is the source (it is what the pipeline runs); the library's defaults are what
a user of ``mcng`` without the workflow gets, so they must not quietly say something else.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
import yaml

from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.pipeline.config import GAS_SETTINGS, RULE_SETTINGS, load_config, schema_problems
from mcng.world.camera import MIN_SIZES, CameraConfig
from mcng.world.reward import RewardConfig
from mcng.world.robot import RobotConfig

REPO = Path(__file__).resolve().parents[2]
SECTIONS = {"robot": RobotConfig, "camera": CameraConfig, "reward": RewardConfig}
# Gas settings whose library default differs from the config on purpose, and why.
GAS_DEFAULT_EXCEPTIONS = {
    # The pipeline traces the entropy for its figure; a library user asks for a trace.
    "entropy_checkpoints": 0,
}


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


@pytest.fixture(scope="module")
def schema() -> dict:
    return yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())


def defaults(cls: type) -> dict:
    return {name: parameter.default
            for name, parameter in inspect.signature(cls).parameters.items()
            if parameter.default is not inspect.Parameter.empty}


@pytest.mark.parametrize("section", list(SECTIONS))
def test_the_simulator_sections_default_to_the_config_file(config, section):
    cls = SECTIONS[section]
    assert cls().to_dict() == config[section]
    assert cls.from_dict(config[section]) == cls()


def test_the_gas_defaults_are_the_config_files(config):
    library = defaults(NeuralGas)
    keys = GAS_SETTINGS + tuple(key for keys in RULE_SETTINGS.values() for key in keys)
    for key in keys:
        expected = GAS_DEFAULT_EXCEPTIONS.get(key, config["gas"][key])
        assert library[key] == expected, key


def test_the_sensorimotor_defaults_are_the_config_files(config):
    assert defaults(SensorimotorArchitecture)["discount"] == config["sensorimotor"]["discount"]


def test_the_library_defaults_pass_the_schema(config, schema):
    library = {**config, **{section: cls().to_dict() for section, cls in SECTIONS.items()}}
    library["gas"] = {key: value for key, value in defaults(NeuralGas).items()
                      if key in config["gas"]}
    assert schema_problems(library, schema) == []


@pytest.mark.parametrize("key", list(MIN_SIZES))
def test_the_camera_and_the_schema_agree_on_the_smallest_sizes(config, schema, key):
    least = MIN_SIZES[key]
    assert schema["properties"]["camera"]["properties"][key]["minimum"] == least
    CameraConfig.from_dict({key: least})
    with pytest.raises(ValueError, match=f"camera.{key}: expected an integer >= {least}"):
        CameraConfig.from_dict({key: least - 1})
    too_small = {**config, "camera": {**config["camera"], key: least - 1}}
    assert [p for p in schema_problems(too_small, schema) if p.startswith(f"camera.{key}")]
