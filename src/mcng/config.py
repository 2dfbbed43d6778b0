"""Loading and checking the pipeline's configuration.

The configuration is validated twice over before any work starts: against the JSON schema
(types, ranges, required and unknown keys) and then for what a schema cannot say (the scenario
file exists and is a valid arena).  All problems are collected and reported together, each
with the dotted path of the offending key, so that a user fixes the file in one go.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import jsonschema
import yaml

# The NeuralGas keyword arguments a net inherits from the shared `gas` section.
GAS_SETTINGS = ("lambda_initial", "lambda_final", "eps_initial", "eps_final", "eps_max",
                "entropy_checkpoints")


class ConfigError(ValueError):
    """A configuration that cannot be run; the message lists every problem found."""


def merge(base: Mapping[str, Any], overlay: Mapping[str, Any]) -> dict[str, Any]:
    """Deep-merge ``overlay`` onto ``base`` (mappings merge key by key; other values replace)."""
    merged = copy.deepcopy(dict(base))
    for key, value in overlay.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def load_config(paths: Iterable[str | os.PathLike[str]]) -> dict[str, Any]:
    """Read YAML config files and deep-merge them in order (later files override earlier)."""
    config: dict[str, Any] = {}
    for path in paths:
        with open(path, encoding="utf-8") as handle:
            loaded = yaml.safe_load(handle) or {}
        if not isinstance(loaded, Mapping):
            raise ConfigError(f"{path}: the configuration must be a mapping of keys to values")
        config = merge(config, loaded)
    return config


def _key_path(path: Iterable[Any]) -> str:
    parts = [f"[{p}]" if isinstance(p, int) else f".{p}" for p in path]
    return "".join(parts).lstrip(".") or "<top level>"


def _describe(error: jsonschema.ValidationError) -> str:
    if error.validator == "additionalProperties" and isinstance(error.instance, Mapping):
        allowed = set(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - allowed)
        if unknown and allowed:
            where = _key_path(error.absolute_path)
            keys = ", ".join(f"{where}.{k}" if where != "<top level>" else k for k in unknown)
            return f"{keys}: unknown key (allowed: {', '.join(sorted(allowed))})"
    return f"{_key_path(error.absolute_path)}: {error.message}"


def schema_problems(config: Mapping[str, Any], schema: Mapping[str, Any]) -> list[str]:
    """Every violation of ``schema`` by ``config``, as 'dotted.key: what is wrong' lines."""
    validator_class = jsonschema.validators.validator_for(schema)
    validator = validator_class(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    return [_describe(error) for error in errors]


def semantic_problems(config: Mapping[str, Any], root: str | os.PathLike[str] = ".") -> list[str]:
    """Problems a schema cannot express: the scenario file must exist and load."""
    from mcng.scenario import ScenarioError, load_scenario

    problems = []
    scenario = config.get("scenario")
    if isinstance(scenario, str) and scenario:
        path = Path(root) / scenario
        if not path.is_file():
            problems.append(f"scenario: file not found: {scenario}")
        else:
            try:
                load_scenario(path)
            except (ScenarioError, yaml.YAMLError) as error:
                problems.append(f"scenario: {scenario} is not a valid scenario: {error}")
    return problems


def validate_config(
    config: Mapping[str, Any],
    schema_path: str | os.PathLike[str],
    root: str | os.PathLike[str] = ".",
) -> None:
    """Raise :class:`ConfigError` listing every problem of ``config``; return if it is runnable."""
    with open(schema_path, encoding="utf-8") as handle:
        schema = yaml.safe_load(handle)
    problems = schema_problems(config, schema) + semantic_problems(config, root)
    if problems:
        listing = "\n".join(f"  - {problem}" for problem in problems)
        raise ConfigError(f"invalid configuration ({len(problems)} problem(s)):\n{listing}")


def sweep_nets(config: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Every net the run trains: the configured ones, and their copies for the neuron sweep.

    A net keeps its name at its configured size; ``sweep.n_units`` adds a copy ``{net}_n{N}``
    for every other size N, so the paper's three nets stay what the claims and figures name.
    """
    nets = {name: dict(settings) for name, settings in config["nets"].items()}
    for name, settings in config["nets"].items():
        for n_units in config.get("sweep", {}).get("n_units", []):
            if n_units != settings["n_units"]:
                nets[f"{name}_n{n_units}"] = {**settings, "n_units": n_units}
    return nets


def base_net(config: Mapping[str, Any], net: str) -> str:
    """The configured net that ``net`` (a configured net or a sweep copy) derives from."""
    if net in config["nets"]:
        return net
    name, _, size = net.rpartition("_n")
    if name in config["nets"] and size.isdigit():
        return name
    raise ConfigError(f"nets.{net}: no such net (configured: {', '.join(config['nets'])})")


def net_settings(config: Mapping[str, Any], net: str) -> dict[str, Any]:
    """One net's complete settings: the shared ``gas`` section overridden by the net's own."""
    nets = sweep_nets(config)
    if net not in nets:
        raise ConfigError(f"nets.{net}: no such net (configured: {', '.join(nets)})")
    shared = {key: config["gas"][key] for key in GAS_SETTINGS}
    return merge(shared, nets[net])
