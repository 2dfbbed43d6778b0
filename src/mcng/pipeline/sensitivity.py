"""The sensitivity run: which verdicts survive the choices the paper leaves open.

The ``sensitivity:`` section (``config/sensitivity.yaml``) names axes, each with named variants;
a variant is an overlay of config keys merged onto the run's config, one axis at a time around
the default (not the product of the axes).  Where the product is the question (the contrast
over the planner, ``config/contrast.yaml``), ``sensitivity.grid`` names two axes, each one
config key with its values, and stands for every combination of them: one variant per
combination, named from its values (:func:`grid_name`: ``depth3_collision-5``), so that the
product need not be written out.  ``sensitivity.constants`` is a grid of its own, of the literal
control rule's gas constants (``config/constants.yaml``): its variants (axis :data:`CONSTANTS`)
train only the literal nets and their plain counterparts (:func:`constants_nets`) and may
change what the theory check reads, which they run under their own constants; the point at the
default's constants is the default run and has no variant.  This module

* reads the variants and checks them (:func:`sensitivity_problems`: an unknown key or a bad
  value is refused naming ``sensitivity.axes.<axis>.<variant>.<key>`` or
  ``sensitivity.grid.<variant>.<key>``; each variant's merged config passes the same validator
  as the main one; a grid variant whose generated name an axis's variant has is refused,
  naming both);
* decides which of the default's results a variant reuses (:func:`reuse_plan`): a stage's
  result is the default's when the variant's config does not differ in anything the stage
  reads (:func:`mcng.pipeline.stages.stage_reads`: the params the rules take, and the files
  they name) and every result it reads is the default's too -- the rule by which Snakemake
  reruns a job of any edited config, applied to the variant's directory; a stage whose config
  differs only in what its recorded path does not read (:func:`mcng.pipeline.stages.path_reads`:
  a reward variant's sensorimotor learning under the exploration policy) replays the default's
  path under the variant's config instead of simulating it (:class:`Reuse`); and where two
  variants compute the same result (every grid variant of one collision penalty learns the same
  sensorimotor weights), which one computes it for both (:func:`result_owners`);
* puts the default's and every variant's verdicts side by side (:func:`sensitivity_table`) and
  says per claim whether it is robust or which choices flip it (:func:`sensitivity_summary`).

It knows nothing of Snakemake; pandas is imported where a table is built, so that the workflow
can import this module when it loads.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from typing import TYPE_CHECKING, Any

from mcng.pipeline.config import (
    config_problems,
    gas_nets,
    load_schema,
    merge,
    net_settings,
    plain_counterparts,
    raise_problems,
)
from mcng.pipeline.stages import STAGE_PARAMS, UPSTREAM, Part, path_reads, stage_reads

if TYPE_CHECKING:
    import pandas as pd

# The default's own rows in the sensitivity table; no variant may be called so.
DEFAULT = "default"
# What a variant may not change, and why.
FIXED = {
    "seeds": "every variant runs the default's seeds, so that their verdicts are comparable",
    "sweep": "a variant does not sweep the number of neurons",
    "sensitivity": "a variant has no variants of its own",
    "magnification": "the theory check reads no robot data, and a variant has none of its own",
}
# The claims' sources a variant can change (the theory check's verdicts are the default's).
SOURCES = ("entropy", "behaviour", "representation")
# The columns of the sensitivity table the claims table also has, with their meaning there.
CLAIM_COLUMNS = ("verdict", "effect", "effect_low", "effect_high", "p_value")


# The key of the grid under sensitivity:, and the axis a grid variant is filed under.
GRID = "grid"
# The map of the literal control rule's constants (config/constants.yaml): a grid of gas keys
# whose variants train only the literal nets and their plain counterparts, and run the theory
# check under the literal rule with their own constants.
CONSTANTS = "constants"


@dataclass(frozen=True)
class Variant:
    """One variant: its axis, its name (a path component), its overlay and the merged config;
    a grid variant also its value on each grid axis (``coordinates``, in the grid's order)."""

    axis: str
    name: str
    overlay: Mapping[str, Any]
    config: Mapping[str, Any]
    coordinates: tuple[tuple[str, Any], ...] = ()

    @property
    def where(self) -> str:
        """The variant's key in the config, as problems name it."""
        if self.coordinates:
            return f"sensitivity.{self.axis}.{self.name}"
        return f"sensitivity.axes.{self.axis}.{self.name}"

    @property
    def setting(self) -> str:
        """The overlay in words: ``sensorimotor.depth = 3``."""
        return "; ".join(f"{key} = {value}" for key, value in _flat(self.overlay))


def _flat(mapping: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    for key, value in mapping.items():
        if isinstance(value, Mapping) and value:
            yield from _flat(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def default_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """The run's config without its ``sensitivity`` section: what every variant varies."""
    return {key: value for key, value in config.items() if key != "sensitivity"}


def axes(config: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """The ``sensitivity.axes`` mapping (empty without a sensitivity section)."""
    return dict((config.get("sensitivity") or {}).get("axes") or {})


def grid(config: Mapping[str, Any], section: str = GRID) -> dict[str, tuple[str, list[Any]]]:
    """The ``sensitivity.grid`` axes (or another product's: ``section`` :data:`CONSTANTS`;
    empty without one): per axis its config key (dotted, ``sensorimotor.depth``) and its
    values."""
    axes_ = (config.get("sensitivity") or {}).get(section) or {}
    return {axis: next(iter(keyed.items())) for axis, keyed in axes_.items() if keyed}


def value_name(value: Any) -> str:
    """A grid value as it appears in a variant's name: -5.0 as ``-5``, 0.8 as ``0.8``, None (no
    cap) as ``none``."""
    if value is None:
        return "none"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def grid_name(coordinates: Sequence[tuple[str, Any]]) -> str:
    """A grid variant's name: each axis's name and value, joined by ``_`` in the grid's order
    (``depth3_collision-5``)."""
    return "_".join(f"{axis}{value_name(value)}" for axis, value in coordinates)


def _overlay_of(key: str, value: Any) -> dict[str, Any]:
    """``sensorimotor.depth``, 3 as the overlay ``{"sensorimotor": {"depth": 3}}``."""
    overlay: Any = value
    for part in reversed(key.split(".")):
        overlay = {part: overlay}
    return overlay


def grid_variants(config: Mapping[str, Any], section: str = GRID) -> list[Variant]:
    """The grid's variants (or the constants map's: ``section`` :data:`CONSTANTS`): every
    combination of its axes' values, the first axis varying slowest."""
    axes_ = grid(config, section)
    if not axes_:
        return []  # the product of no axes would be one variant, the default
    default = default_config(config)
    found = []
    for values in itertools.product(*(values for _, values in axes_.values())):
        coordinates = tuple(zip(axes_, values, strict=True))
        overlay: dict[str, Any] = {}
        for (key, _), value in zip(axes_.values(), values, strict=True):
            overlay = merge(overlay, _overlay_of(key, value))
        merged = merge(default, overlay)
        if section == CONSTANTS:
            if merged == default:
                continue  # the map's point at the default's constants is the default run
            merged = {**merged, "nets": constants_nets(merged)}
        found.append(Variant(section, grid_name(coordinates), overlay, merged, coordinates))
    return found


def constants_nets(config: Mapping[str, Any]) -> dict[str, Any]:
    """The nets a constants variant trains: the literal nets, whose rule the constants are, and
    the plain net of each one's size (the entropy and representation tables compare each
    controlled net with it).  The smoothed nets and the perfect map are left out, so that a
    variant trains nothing the map does not show."""
    literal = [net for net in gas_nets(config)
               if net_settings(config, net)["control"] == "literal"]
    references = plain_counterparts({**config, "nets": {
        net: settings for net, settings in config["nets"].items()
        if net in literal or settings.get("control") == "none"}})
    keep = set(literal) | {references[net] for net in literal}
    return {net: settings for net, settings in config["nets"].items() if net in keep}


def grid_coordinates(config: Mapping[str, Any],
                     section: str = GRID) -> dict[str, list[tuple[str, Any]]]:
    """Every grid variant's values as ``(config key, value)`` pairs, in the grid's order."""
    keys = {axis: key for axis, (key, _) in grid(config, section).items()}
    return {variant.name: [(keys[axis], value) for axis, value in variant.coordinates]
            for variant in grid_variants(config, section)}


def variants(config: Mapping[str, Any]) -> dict[str, Variant]:
    """Every variant of the config, by name, in the config's order (axis by axis, then the
    grid's)."""
    default = default_config(config)
    found = {name: Variant(axis, name, overlay, merge(default, overlay))
             for axis, members in axes(config).items()
             for name, overlay in (members or {}).items()}
    # A generated name an axis variant (or the grid's) also has is refused (_naming_problems);
    # the first keeps it here.
    for variant in grid_variants(config) + grid_variants(config, CONSTANTS):
        found.setdefault(variant.name, variant)
    return found


def axis_variants(config: Mapping[str, Any]) -> list[Variant]:
    """The variants of the axes, one choice changed each: what the sensitivity table shows."""
    return [variant for variant in variants(config).values() if not variant.coordinates]


def _prefixed(where: str, problem: str) -> str:
    """A problem of a variant's merged config, named by the variant's key."""
    if problem.startswith("<top level>"):
        return where + problem.removeprefix("<top level>")
    return f"{where}.{problem}"


def _naming_problems(config: Mapping[str, Any]) -> list[str]:
    problems = []
    seen: dict[str, str] = {}
    for axis, members in axes(config).items():
        for name in members or {}:
            where = f"sensitivity.axes.{axis}.{name}"
            if name == DEFAULT:
                problems.append(f"{where}: '{DEFAULT}' names the default's own rows; call the "
                                "variant something else")
            elif name in seen:
                problems.append(f"{where}: the variant name is also used in axis {seen[name]!r} "
                                "(a variant's results live under data/sensitivity/<variant>/)")
            seen.setdefault(name, axis)
    problems += _grid_naming_problems(config, seen)
    if (seen or grid(config) or grid(config, CONSTANTS)) and config.get("sweep", {}).get(
            "n_units"):
        problems.append("sensitivity: cannot be combined with a neuron sweep (sweep.n_units): "
                        "every variant would retrain every size")
    return problems


def _grid_naming_problems(config: Mapping[str, Any], axis_names: Mapping[str, str]) -> list[str]:
    """A grid variant whose generated name an axis's variant has.  (The grid's own names are
    distinct path components: its values are numbers, distinct within an axis by the schema.)"""
    problems = [f"{variant.where}: the grid's generated variant name is also a variant of "
                f"sensitivity.axes.{axis_names[variant.name]}; rename the axis or its variant"
                for variant in grid_variants(config) if variant.name in axis_names]
    taken = set(axis_names) | {variant.name for variant in grid_variants(config)}
    return problems + [f"{variant.where}: the generated variant name is also a variant of "
                       "sensitivity.axes or sensitivity.grid; rename an axis"
                       for variant in grid_variants(config, CONSTANTS) if variant.name in taken]


def _variant_problems(variant: Variant, default: Mapping[str, Any],
                      schema: Mapping[str, Any], root: str) -> list[str]:
    problems = [f"{variant.where}.{key}: a variant cannot change it ({why})"
                for key, why in FIXED.items() if key in variant.overlay]
    nets = variant.overlay.get("nets")
    if isinstance(nets, Mapping):
        problems += [f"{variant.where}.nets.{net}: a variant cannot add a net (configured: "
                     f"{', '.join(default['nets'])})" for net in nets if net not in default["nets"]]
    if problems:
        return problems
    problems = [_prefixed(variant.where, problem)
                for problem in config_problems(variant.config, schema, root)]
    if problems:
        return problems
    if variant.axis == CONSTANTS:
        # The constants map's variants run the theory check under their own constants.
        return problems
    # The theory check's schedule is the gas: section's; a variant cannot have one of its own.
    for control in default["magnification"]["controls"]:
        ours = stage_reads(variant.config, "magnification_cases", control)["gas"]
        theirs = stage_reads(default, "magnification_cases", control)["gas"]
        problems += [f"{variant.where}.gas.{key}: the theory check reads it "
                     f"({FIXED['magnification']})"
                     for key in sorted(ours) if ours[key] != theirs.get(key)]
    return sorted(set(problems))


def sensitivity_problems(config: Mapping[str, Any], schema: Mapping[str, Any],
                         root: str = ".") -> list[str]:
    """Every problem of the config's variants, each named by its key under ``sensitivity``.

    Needs a config that passed :func:`mcng.pipeline.config.config_problems` itself.
    """
    problems = _naming_problems(config)
    default = default_config(config)
    for variant in variants(config).values():
        problems += _variant_problems(variant, default, schema, root)
    return problems


def validate_sensitivity(config: Mapping[str, Any], schema_path: str, root: str = ".") -> None:
    """Raise :class:`mcng.pipeline.config.ConfigError` listing every problem of the config's
    variants."""
    raise_problems(sensitivity_problems(config, load_schema(schema_path), root))


class Reuse(StrEnum):
    """What a variant does for one stage's result (:func:`reuse_plan`)."""

    # The default's result, as it is: the stage reads nothing the variant changes, nor any
    # result that does.
    REUSE = "reuse"
    # Its own result, but learned along the default's recorded path instead of simulating it:
    # the stage's reads differ only in what its path does not read
    # (mcng.pipeline.stages.REPLAYABLE),
    # and every result it reads is the default's.  The job reads the default's result too.
    REPLAY = "replay"
    # Its own result, from scratch.
    RERUN = "rerun"

    def __bool__(self) -> bool:
        # Every member is a non-empty string, so a truth test would take every state for
        # reused, silently.
        raise TypeError("compare a Reuse with Reuse.REUSE, REPLAY or RERUN, not as a boolean")


def reuse_plan(default: Mapping[str, Any],
               variant: Mapping[str, Any]) -> dict[tuple[str, Part], Reuse]:
    """For every stage (and net, or control rule) what the variant does for its result:
    :attr:`Reuse.REUSE` the default's where the stage reads the same of both configs and every
    result it reads is reused; else :attr:`Reuse.REPLAY` where the two differ only in what the
    stage's recorded path does not read (:func:`mcng.pipeline.stages.path_reads`) and every result
    it reads is reused; else :attr:`Reuse.RERUN`."""
    default, variant = copy.deepcopy(dict(default)), copy.deepcopy(dict(variant))

    @cache
    def plan(stage: str, part: Part) -> Reuse:
        if not all(plan(*upstream) is Reuse.REUSE
                   for upstream in UPSTREAM[stage](variant, part)):
            return Reuse.RERUN
        if stage_reads(default, stage, part) == stage_reads(variant, stage, part):
            return Reuse.REUSE
        if path_reads(default, stage, part) == path_reads(variant, stage, part):
            return Reuse.REPLAY
        return Reuse.RERUN

    parts: dict[str, Sequence[Part]] = {
        "magnification_cases": list(variant["magnification"]["controls"])}
    return {(stage, part): plan(stage, part)
            for stage in STAGE_PARAMS for part in parts.get(stage, [None])}


def result_owners(default: Mapping[str, Any], variants_: Sequence[Variant]
                  ) -> dict[str, dict[tuple[str, Part], str]]:
    """Per variant and stage (and part), whose result the variant reads: :data:`DEFAULT`
    where :func:`reuse_plan` reuses the default's; else the first variant (in order) whose
    stage reads the same of its config and whose every upstream result has the same owner (the
    rule of :func:`reuse_plan`, between two variants); else the variant itself.  So the grid's
    depths at one collision penalty learn that penalty's sensorimotor weights once."""
    configs = {variant.name: variant.config for variant in variants_}
    owners: dict[str, dict[tuple[str, Part], str]] = {}
    for variant in variants_:
        plan = reuse_plan(default, variant.config)
        mine: dict[tuple[str, Part], str] = {}
        for key in plan:
            _owner(key, variant, plan, mine, owners, configs)
        owners[variant.name] = mine
    return owners


def _owner(key: tuple[str, Part], variant: Variant, plan: Mapping[tuple[str, Part], Reuse],
           mine: dict[tuple[str, Part], str], earlier: Mapping[str, Mapping[tuple[str, Part], str]],
           configs: Mapping[str, Mapping[str, Any]]) -> str:
    """One entry of :func:`result_owners`, its upstream entries first (memoised in ``mine``)."""
    if key not in mine:
        stage, part = key
        upstream = {up: _owner(up, variant, plan, mine, earlier, configs)
                    for up in UPSTREAM[stage](variant.config, part)}
        mine[key] = DEFAULT if plan[key] is Reuse.REUSE else next(
            (theirs[key] for theirs in earlier.values()
             if theirs[key] != DEFAULT
             and all(theirs[up] == name for up, name in upstream.items())
             and stage_reads(configs[theirs[key]], stage, part)
             == stage_reads(variant.config, stage, part)),
            variant.name)
    return mine[key]


# ---------------------------------------------------------------------- tables


def sensitivity_table(claims: Mapping[str, pd.DataFrame],
                      variants_: Sequence[Variant]) -> pd.DataFrame:
    """Per claim (of :data:`SOURCES`, in the default's order) and variant, the verdict, the
    effect and its interval: the claims tables' own cells.  ``claims`` maps ``default`` and
    every variant's name to its claims table."""
    import pandas as pd

    default = claims[DEFAULT]
    ids = default.loc[default["source"].isin(SOURCES), "id"].tolist()
    columns = [("", DEFAULT, "")] + [(v.axis, v.name, v.setting) for v in variants_]
    frames = []
    for axis, name, setting in columns:
        table = claims[name].set_index("id")
        missing = sorted(set(ids) - set(table.index))
        if missing:
            raise ValueError(f"variant {name!r}: no verdict on claim {missing[0]!r}")
        rows = table.loc[ids, ["source", "claim", *CLAIM_COLUMNS]].reset_index()
        frames.append(rows.assign(axis=axis, variant=name, setting=setting))
    table = pd.concat(frames, ignore_index=True)
    order = {claim: i for i, claim in enumerate(ids)}
    table = table.sort_values("id", key=lambda ids_: ids_.map(order), kind="stable")
    return table[["id", "source", "claim", "axis", "variant", "setting", *CLAIM_COLUMNS]
                 ].reset_index(drop=True)


def sensitivity_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per claim of :func:`sensitivity_table`: robust (the same verdict in every variant) or
    which variants flip it, and one sentence saying so."""
    import pandas as pd

    rows = []
    for claim_id, rows_ in table.groupby("id", sort=False):
        default = rows_.loc[rows_["variant"] == DEFAULT].iloc[0]
        others = rows_.loc[rows_["variant"] != DEFAULT]
        flipped = others.loc[others["verdict"] != default["verdict"]]
        if flipped.empty:
            sentence = (f"Robust: {default['verdict']} in every variant "
                        f"({len(others)} besides the default).")
        else:
            changes = "; ".join(f"{row.verdict} with {row.setting} ({row.axis})"
                                for row in flipped.itertuples(index=False))
            sentence = f"{default['verdict'].capitalize()} by default, but {changes}."
        rows.append({"id": claim_id, "source": default["source"], "claim": default["claim"],
                     "default_verdict": default["verdict"], "n_variants": len(others),
                     "robust": flipped.empty,
                     "flipped_by": ", ".join(flipped["variant"]),
                     "flipping_axes": ", ".join(dict.fromkeys(flipped["axis"])),
                     "summary": sentence})
    return pd.DataFrame(rows)
