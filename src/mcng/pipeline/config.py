"""Loading and checking the pipeline's configuration.

The configuration is validated twice over before any work starts: against the JSON schema
(types, ranges, required and unknown keys; an ``integer`` must be written as one, so that
``n_units: 30.0`` is refused rather than reaching a stage that refuses it) and then for what
a schema cannot say: every number is finite (JSON-schema bounds let NaN through), the
simulator's sections build (the same checks the library makes when a stage builds them),
the scenario file exists and is a valid arena in which the configured robot fits at every
start, and the settings that must agree with each other do (see :func:`cross_key_problems`).
All problems are collected and reported together, each with the dotted path of the
offending key, so that a user fixes the file in one go.
"""

from __future__ import annotations

import copy
import functools
import itertools
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from mcng.common.yaml_files import load_yaml
from mcng.learning.kinds import (
    LEARNING,
    NET_KINDS,
    has_gas,
    kind_name,
    learns_while_acting,
    net_kind,
)

# The NeuralGas keyword arguments a net inherits from the shared `gas` section.
GAS_SETTINGS = ("lambda_initial", "lambda_final", "eps_initial", "eps_final",
                "entropy_checkpoints")
# Shared settings that mean something under some rules only (eps_max bounds the controlled or
# weighted local rate, eps0 scales the literal rule's): only those rules' nets inherit them, so
# an edit of one reruns only those nets, and never a plain Neural Gas.
RULE_SETTINGS = {name: kind.shared for name, kind in NET_KINDS.items() if kind.shared}
# Each rule's settings, shared or its own: a net of another rule may not set them.
_RULE_KEYS = {name: kind.shared + kind.own for name, kind in NET_KINDS.items()}
# The gas settings the theory check does not take from the gas section: every job has its
# own end of the schedule, and the cases trace no entropy.
THEORY_CHECK_OWN = ("lambda_final", "entropy_checkpoints")
# The most situations a perfect map may have: its architecture's weights are N x 3 x N arrays,
# and the random transitions and online steps should leave few of its cells unvisited.
MAX_PERFECT_SITUATIONS = 1000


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
            loaded = load_yaml(handle) or {}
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


def _is_integer(_checker: Any, instance: Any) -> bool:
    # JSON Schema counts 30.0 as an integer; the stages (range(), array shapes) do not.
    return isinstance(instance, int) and not isinstance(instance, bool)


def schema_problems(config: Mapping[str, Any], schema: Mapping[str, Any]) -> list[str]:
    """Every violation of ``schema`` by ``config``, as 'dotted.key: what is wrong' lines."""
    base = jsonschema.validators.validator_for(schema)
    strict = jsonschema.validators.extend(
        base, type_checker=base.TYPE_CHECKER.redefine("integer", _is_integer))
    validator = strict(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    return [_describe(error) for error in errors]


def non_finite_problems(value: Any, path: tuple[Any, ...] = ()) -> list[str]:
    """Every NaN or infinite number in ``value`` (nested mappings and lists), by key."""
    if isinstance(value, Mapping):
        return [p for key, item in value.items() for p in non_finite_problems(item, (*path, key))]
    if isinstance(value, list | tuple):
        return [p for i, item in enumerate(value) for p in non_finite_problems(item, (*path, i))]
    if isinstance(value, float) and not math.isfinite(value):
        return [f"{_key_path(path)}: must be a finite number, got {value}"]
    return []


def _net_problems(nets: Any) -> list[str]:
    """Settings that contradict a net's kind (its control rule, or its learning while acting)."""
    problems = []
    if not isinstance(nets, Mapping):
        return problems
    for name, settings in nets.items():
        # The rule's settings of a gas (an unknown map kind is the schema's to refuse).
        if not isinstance(settings, Mapping) or settings.get("map", "gas") != "gas":
            continue
        control = settings.get("control")
        if (control not in NET_KINDS or not NET_KINDS[control].gas
                or settings.get("learning", "closed") not in LEARNING):
            continue  # the schema's enums refuse it
        kind = kind_name(settings)
        controlled = net_kind(settings).dimension or (kind == "acting" and control != "none")
        if not controlled and "m" in settings:
            problems.append(f"nets.{name}.m: a control exponent on a net with control: "
                            f"{control} (set control: literal or smoothed, or remove m)")
        for key in sorted({key for keys in _RULE_KEYS.values() for key in keys}):
            if key in settings and key not in _RULE_KEYS[kind]:
                users = " or ".join(rule for rule, keys in _RULE_KEYS.items() if key in keys)
                # Worded without "rule ": the workflow tests read that as a planned job.
                problems.append(f"nets.{name}.{key}: only {users} nets use it (this net "
                                f"has control: {control})")
        if kind == "acting":
            problems += _acting_problems(name, settings)
            continue
        missing = [key for key in net_kind(settings).own if key not in settings]
        if missing:
            problems.append(f"nets.{name}: a net with control: {control} needs "
                            f"{', '.join(missing)}")
    return problems


def _acting_problems(name: str, settings: Mapping[str, Any]) -> list[str]:
    """A net that learns while acting: a rule a stream can learn under, its closed-set
    counterpart, and calibration views only when it is controlled."""
    from mcng.learning.acting import STREAM_CONTROLS

    control = settings["control"]
    if control not in STREAM_CONTROLS:
        return [f"nets.{name}.control: {control} needs a closed walk's weights; a net that "
                f"learns while acting has one of {', '.join(STREAM_CONTROLS)}"]
    problems = [f"nets.{name}: a net that learns while acting needs {key}"
                for key in ("closed", "eta_min") if key not in settings]
    if control == "none" and "calibration_steps" in settings:
        problems.append(f"nets.{name}.calibration_steps: a plain net calibrates no control")
    return problems


@functools.lru_cache(maxsize=8)
def _scenario_at(path: str, stamp: tuple[int, int]) -> Any:
    from mcng.world.scenario import load_scenario

    return load_scenario(path)


def _checked_scenario(path: Path) -> Any:
    """The scenario at ``path``, loaded (and its reachability checked) once per version of the
    file: a sensitivity grid's variants name the same world, and each of their configs is
    checked like the run's (a load is a quarter of a second)."""
    stat = path.stat()
    return _scenario_at(str(path.resolve()), (stat.st_mtime_ns, stat.st_size))


def semantic_problems(config: Mapping[str, Any], root: str | os.PathLike[str] = ".") -> list[str]:
    """Problems a schema cannot express: the scenario file must exist and load; a net's
    settings must fit its control rule."""
    from mcng.world.scenario import ScenarioError

    problems = _net_problems(config.get("nets"))
    scenario = config.get("scenario")
    if isinstance(scenario, str) and scenario:
        path = Path(root) / scenario
        if not path.is_file():
            problems.append(f"scenario: file not found: {scenario}")
        else:
            try:
                _checked_scenario(path)
            except (ScenarioError, yaml.YAMLError) as error:
                problems.append(f"scenario: {scenario} is not a valid scenario: {error}")
    return problems


def world_problems(config: Mapping[str, Any], root: str | os.PathLike[str] = ".") -> list[str]:
    """The simulator's sections as the stages build them, and the robot at every start.

    Needs a config that passed the schema and :func:`semantic_problems`.
    """
    from mcng.world.camera import CameraConfig
    from mcng.world.reward import RewardConfig
    from mcng.world.robot import Robot, RobotConfig

    problems = []
    for section, cls in (("robot", RobotConfig), ("camera", CameraConfig),
                         ("reward", RewardConfig)):
        try:
            cls.from_dict(config[section])
        except ValueError as error:
            problems.append(str(error))
    if problems:
        return problems
    scenario = _checked_scenario(Path(root) / config["scenario"])
    try:
        robot = Robot(scenario, config["robot"])
    except ValueError as error:
        return [str(error)]
    for key in ("starts", "safe_starts"):
        for name, pose in getattr(scenario, key).items():
            problem = robot.placement_problem(pose)
            if problem is not None:
                problems.append(f"robot.body_diameter: the robot does not fit at "
                                f"{config['scenario']} {key}[{name!r}]: {problem}")
    return problems


def cross_key_problems(config: Mapping[str, Any]) -> list[str]:
    """Settings that each pass the schema but cannot run together (among them a controlled
    net without a plain net of its size to be compared with).

    Needs a config that passed the schema.
    """
    from mcng.experiment.magnification import MIN_UNITS

    problems = []
    transitions = config["collect"]["transitions"]
    # Pairs closer than the window in time are excluded; below half the series at least a
    # quarter of all pairs remain, plenty for the correlation sums.
    window = config["dimension"]["theiler_window"]
    if window >= transitions / 2:
        problems.append(f"dimension.theiler_window: {window} must be less than half of "
                        f"collect.transitions ({transitions}), or too few pairs remain")
    # A gas initialises its prototypes on distinct random-walk points.
    for name, settings in config["nets"].items():
        if not has_gas(settings):
            problems += _perfect_map_problems(name, settings)
        elif settings["n_units"] > transitions:
            problems.append(f"nets.{name}.n_units: {settings['n_units']} is more than "
                            f"collect.transitions ({transitions}) points to start from")
    configured = list(config["nets"])
    if not any(has_gas(settings) for settings in config["nets"].values()):
        problems.append("nets: no gas among them (a perfect map alone has no Table 1, no "
                        "sensory representation and no net to be the control of)")
    # The neuron sweep names its copies {net}_n{N}: a configured net of that name would be
    # overwritten by the copy.
    for name in swept_nets(config):
        for i, n_units in enumerate(config["sweep"]["n_units"]):
            copy_name = f"{name}_n{n_units}"
            if n_units != config["nets"][name]["n_units"] and copy_name in config["nets"]:
                problems.append(f"nets.{copy_name}: the neuron sweep names its copy of {name} "
                                f"at sweep.n_units[{i}] = {n_units} so too; rename the net "
                                "or drop that size from sweep.n_units")
    situations = config["situations"]
    if situations["near"] >= situations["far"]:
        problems.append(f"situations.near: {situations['near']} must be below situations.far "
                        f"({situations['far']}): a view is near below one, in free space "
                        "beyond the other")
    edges = situations["histogram_edges"]
    if any(low >= high for low, high in itertools.pairwise(edges)):
        problems.append(f"situations.histogram_edges: must increase strictly, got {edges}")
    for i, net in enumerate(_listed_sweep_nets(config)):
        if net not in configured:
            problems.append(f"sweep.nets[{i}]: {net!r} is not a configured net (configured: "
                            f"{', '.join(configured)})")
        elif config["sweep"]["nets"] != "all" and not has_gas(config["nets"][net]):
            problems.append(f"sweep.nets[{i}]: {net!r} is a perfect map, which has no units "
                            "to sweep")
    for i, n_units in enumerate(config["sweep"]["n_units"]):
        if n_units > transitions:
            problems.append(f"sweep.n_units[{i}]: {n_units} is more than collect.transitions "
                            f"({transitions}) points to start from")
    for i, case in enumerate(config["magnification"]["cases"]):
        if case["n_units"] < MIN_UNITS[case["dim"]]:
            problems.append(f"magnification.cases[{i}].n_units: {case['n_units']} is too few in "
                            f"{case['dim']}-D; at least {MIN_UNITS[case['dim']]} are needed "
                            "to leave three interior units for the exponent's fit")
    problems += _learning_curve_problems(config)
    # The sensory statistics compare every controlled net with the plain net of its size.
    try:
        plain_counterparts(config)
    except ConfigError as error:
        problems.append(str(error))
    return problems


def _learning_curve_problems(config: Mapping[str, Any]) -> list[str]:
    """The learning curve's nets and checkpoints, and each acting net's closed counterpart:
    a net of the curve that learns on the closed set."""
    acting = acting_nets(config)
    if not acting:
        return []
    problems = []
    curve = config["learning_curve"]
    life = lifetime(config)
    for i, net in enumerate(curve["nets"]):
        if net not in config["nets"]:
            problems.append(f"learning_curve.nets[{i}]: {net!r} is not a configured net")
        elif net in acting:
            problems.append(f"learning_curve.nets[{i}]: {net!r} learns while acting; the "
                            "curve lists the closed-set nets (every acting net is on it)")
    for name in acting:
        closed = config["nets"][name].get("closed")
        if closed is not None and closed not in curve["nets"]:
            problems.append(f"nets.{name}.closed: {closed!r} is not a net of "
                            f"learning_curve.nets ({', '.join(curve['nets'])})")
        settings = acting_settings(config, name)
        calibration = settings.get("calibration_steps")
        if calibration is not None and not settings["n_units"] < calibration <= life:
            where = ("calibration_steps" if "calibration_steps" in config["nets"][name]
                     else "calibration_steps (by default dimension.max_points)")
            problems.append(f"nets.{name}.{where}: {calibration} must lie in "
                            f"{settings['n_units'] + 1} … {life}: more views than the code "
                            "book's, within the steps lived")
    largest_code_book = max(settings["n_units"] for settings in config["nets"].values()
                            if has_gas(settings))
    for i, steps in enumerate(curve["steps"]):
        if not largest_code_book <= steps <= life:
            problems.append(f"learning_curve.steps[{i}]: {steps} must lie in "
                            f"{largest_code_book} … "
                            f"{life} (the largest code book's views to the steps lived: "
                            "collect.transitions + sensorimotor.online_steps)")
    if config.get("sensitivity"):
        problems.append("sensitivity: a sensitivity run of nets that learn while acting is "
                        f"not built; remove the acting nets ({', '.join(acting)}) or the "
                        "sensitivity section")
    return problems


def _perfect_map_problems(name: str, settings: Mapping[str, Any]) -> list[str]:
    """A perfect map's bins must increase, and its cells stay few enough to be visited."""
    problems = []
    edges = settings["edges_steps"]
    if any(low >= high for low, high in itertools.pairwise(edges)):
        problems.append(f"nets.{name}.edges_steps: must increase strictly, got {edges}")
    cells = (len(edges) + 1) ** len(settings["turns"])
    if cells > MAX_PERFECT_SITUATIONS:
        problems.append(f"nets.{name}.turns: {len(settings['turns'])} directions of "
                        f"{len(edges) + 1} bins make {cells} situations, more than "
                        f"{MAX_PERFECT_SITUATIONS}; use fewer directions or bin edges")
    return problems


def config_problems(config: Mapping[str, Any], schema: Mapping[str, Any],
                    root: str | os.PathLike[str] = ".") -> list[str]:
    """Every problem of ``config``: schema, finite numbers, scenario, and then (only for a
    config whose keys and types are right) the world and the settings that must agree."""
    problems = (schema_problems(config, schema) + non_finite_problems(config)
                + semantic_problems(config, root))
    if problems:
        return problems
    return world_problems(config, root) + cross_key_problems(config)


def validate_config(
    config: Mapping[str, Any],
    schema_path: str | os.PathLike[str],
    root: str | os.PathLike[str] = ".",
) -> None:
    """Raise :class:`ConfigError` listing every problem of ``config``; return if it is runnable."""
    raise_problems(config_problems(config, load_schema(schema_path), root))


def load_schema(schema_path: str | os.PathLike[str]) -> dict[str, Any]:
    """The config's JSON schema (``workflow/schemas/config.schema.yaml``)."""
    with open(schema_path, encoding="utf-8") as handle:
        return load_yaml(handle)


def raise_problems(problems: list[str]) -> None:
    """Raise :class:`ConfigError` listing ``problems``, if there are any."""
    if problems:
        listing = "\n".join(f"  - {problem}" for problem in problems)
        raise ConfigError(f"invalid configuration ({len(problems)} problem(s)):\n{listing}")


def _listed_sweep_nets(config: Mapping[str, Any]) -> list[str]:
    listed = config.get("sweep", {}).get("nets", "all")
    return list(config["nets"]) if listed == "all" else list(listed)


def swept_nets(config: Mapping[str, Any]) -> list[str]:
    """The configured nets the neuron sweep trains at other sizes (``sweep.nets``: ``all`` or
    a list), in the order of ``nets``; never a perfect map, which has no units."""
    listed = set(_listed_sweep_nets(config))
    return [name for name, settings in config["nets"].items()
            if name in listed and has_gas(settings)]


def sweep_nets(config: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Every net the run trains: the configured ones, and their copies for the neuron sweep.

    A net keeps its name at its configured size; ``sweep.n_units`` adds a copy ``{net}_n{N}``
    of every net of ``sweep.nets`` for every other size N, so the paper's nets stay what the
    claims and figures name.
    """
    nets = {name: dict(settings) for name, settings in config["nets"].items()}
    for name in swept_nets(config):
        settings = config["nets"][name]
        for n_units in config.get("sweep", {}).get("n_units", []):
            if n_units != settings["n_units"]:
                nets[f"{name}_n{n_units}"] = {**settings, "n_units": n_units}
    return nets


def acting_nets(config: Mapping[str, Any]) -> list[str]:
    """The configured nets that learn their map while they act (``learning: acting``)."""
    return [net for net, settings in config["nets"].items() if learns_while_acting(settings)]


def acting_counterparts(config: Mapping[str, Any]) -> dict[str, str]:
    """Each acting net with the closed-set net it is compared with (its ``closed``)."""
    return {net: config["nets"][net]["closed"] for net in acting_nets(config)}


def acting_settings(config: Mapping[str, Any], net: str) -> dict[str, Any]:
    """An acting net's settings (:func:`net_settings`); a controlled one calibrates on as many
    views as the dimension stage estimates d_GP from (``dimension.max_points``) unless it sets
    ``calibration_steps``."""
    settings = net_settings(config, net)
    if settings["control"] != "none":
        settings.setdefault("calibration_steps", config["dimension"]["max_points"])
    return settings


def closed_set_nets(config: Mapping[str, Any]) -> list[str]:
    """Every trained net (:func:`sweep_nets`) but the acting ones: the nets whose map and
    weights are learned on the seed's random walk and its online steps."""
    acting = set(acting_nets(config))
    return [net for net in sweep_nets(config) if net not in acting]


def closed_gas_nets(config: Mapping[str, Any]) -> list[str]:
    """The gases the gas stage trains: :func:`closed_set_nets` that are gases."""
    nets = sweep_nets(config)
    return [net for net in closed_set_nets(config) if has_gas(nets[net])]


def lifetime(config: Mapping[str, Any]) -> int:
    """The environment steps a net has lived at its trials: the random walk's and the online
    steps (an acting net lives as many)."""
    return int(config["collect"]["transitions"] + config["sensorimotor"]["online_steps"])


def curve_checkpoints(config: Mapping[str, Any]) -> list[int]:
    """The steps lived at which the learning curve tries every net: the configured ones, the
    end of the random walk (a closed set is complete) and the whole life."""
    return sorted({*map(int, config["learning_curve"]["steps"]),
                   int(config["collect"]["transitions"]), lifetime(config)})


def gas_nets(config: Mapping[str, Any], with_sweep: bool = True) -> list[str]:
    """The trained nets that are gases (:func:`sweep_nets` less the perfect maps): the nets of
    the gas stages and of the tables of the sensory representation (Table 1, where the units
    sit), which a map without units in sensory space has no place in.  Without the sweep's
    copies: the configured gases, which the figures of the gases show."""
    nets = sweep_nets(config) if with_sweep else config["nets"]
    return [net for net, settings in nets.items() if has_gas(settings)]


def map_settings(config: Mapping[str, Any], net: str) -> dict[str, Any]:
    """What the sensorimotor learning and the trials read of a net's map: its kind, and a
    perfect map's settings (a gas's are in its trained file)."""
    settings = net_settings(config, net)
    return settings if not has_gas(settings) else {"map": "gas"}


def base_net(config: Mapping[str, Any], net: str) -> str:
    """The configured net that ``net`` (a configured net or a sweep copy) derives from."""
    if net in config["nets"]:
        return net
    name, _, size = net.rpartition("_n")
    if name in config["nets"] and size.isdigit():
        return name
    raise ConfigError(f"nets.{net}: no such net (configured: {', '.join(config['nets'])})")


def net_settings(config: Mapping[str, Any], net: str) -> dict[str, Any]:
    """One net's complete settings: the shared ``gas`` section overridden by the net's own (a
    perfect map's are its own: it has no gas)."""
    nets = sweep_nets(config)
    if net not in nets:
        raise ConfigError(f"nets.{net}: no such net (configured: {', '.join(nets)})")
    if not has_gas(nets[net]):
        return dict(nets[net])
    keys = GAS_SETTINGS + net_kind(nets[net]).shared
    shared = {key: config["gas"][key] for key in keys if key in config["gas"]}
    return merge(shared, nets[net])


def theory_check_gas_settings(config: Mapping[str, Any], control: str) -> dict[str, Any]:
    """The ``gas`` settings a theory-check job under ``control`` trains with: the robot nets'
    schedule but its end, and that rule's own settings (so that an edit of ``eps0`` reruns
    only the literal rule's cases)."""
    keys = [key for key in GAS_SETTINGS if key not in THEORY_CHECK_OWN]
    keys += RULE_SETTINGS.get(control, ())
    return {key: config["gas"][key] for key in keys if key in config["gas"]}


def plain_counterparts(config: Mapping[str, Any]) -> dict[str, str | None]:
    """Every trained gas mapped to the plain (uncontrolled) net of its size it is compared
    with; None for a plain net.  A controlled (or utility) net without a plain net of its size
    is refused."""
    nets = {net: net_settings(config, net) for net in gas_nets(config)}
    plain = {}
    for net, settings in nets.items():
        if net_kind(settings).plain:
            plain.setdefault(settings["n_units"], net)
    out: dict[str, str | None] = {}
    for net, settings in nets.items():
        if net_kind(settings).plain:
            out[net] = None
        elif settings["n_units"] in plain:
            out[net] = plain[settings["n_units"]]
        elif net in config["nets"]:
            raise ConfigError(f"nets.{net}: no plain net with n_units = {settings['n_units']} "
                              "to compare it with")
        else:
            raise ConfigError(f"sweep.nets: {base_net(config, net)} is sized to "
                              f"{settings['n_units']} neurons but no plain net is; list a plain "
                              "net too, to compare it with")
    return out


def online_learning_settings(config: Mapping[str, Any]) -> dict[str, Any]:
    """The ``sensorimotor`` settings the online learning reads.

    The anticipation depth steers only the ``reactive`` policy; the default ``exploration``
    (the least-tried command) never reads it, so a depth edit reruns the trials alone.
    """
    settings = dict(config["sensorimotor"])
    if settings["policy"] != "reactive":
        settings.pop("depth")
    return settings
