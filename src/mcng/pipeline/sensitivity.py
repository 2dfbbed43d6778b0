"""The sensitivity run: which verdicts survive the choices the paper leaves open.

The ``sensitivity:`` section (``config/sensitivity.yaml``) names axes, each with named variants;
a variant is an overlay of config keys merged onto the run's config, one axis at a time around
the default (not the product of the axes).  This module

* reads the variants and checks them (:func:`sensitivity_problems`: an unknown key or a bad
  value is refused naming ``sensitivity.axes.<axis>.<variant>.<key>``; each variant's merged
  config passes the same validator as the main one);
* decides which of the default's results a variant reuses (:func:`reuse_plan`): a stage's
  result is the default's when the variant's config does not differ in anything the stage
  reads (:func:`mcng.pipeline.stages.stage_reads`: the params the rules take, and the files
  they name) and every result it reads is the default's too -- the rule by which Snakemake
  reruns a job of any edited config, applied to the variant's directory; a stage whose config
  differs only in what its recorded path does not read (:func:`mcng.pipeline.stages.path_reads`:
  a reward variant's sensorimotor learning under the exploration policy) replays the default's
  path under the variant's config instead of simulating it (:class:`Reuse`);
* puts the default's and every variant's verdicts side by side (:func:`sensitivity_table`) and
  says per claim whether it is robust or which choices flip it (:func:`sensitivity_summary`).

It knows nothing of Snakemake; pandas is imported where a table is built, so that the workflow
can import this module when it loads.
"""

from __future__ import annotations

import copy
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from typing import TYPE_CHECKING, Any

from mcng.pipeline.config import config_problems, load_schema, merge, raise_problems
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


@dataclass(frozen=True)
class Variant:
    """One variant: its axis, its name (a path component), its overlay and the merged config."""

    axis: str
    name: str
    overlay: Mapping[str, Any]
    config: Mapping[str, Any]

    @property
    def where(self) -> str:
        """The variant's key in the config, as problems name it."""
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


def variants(config: Mapping[str, Any]) -> dict[str, Variant]:
    """Every variant of the config, by name, in the config's order (axis by axis)."""
    default = default_config(config)
    return {name: Variant(axis, name, overlay, merge(default, overlay))
            for axis, members in axes(config).items()
            for name, overlay in (members or {}).items()}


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
    if seen and config.get("sweep", {}).get("n_units"):
        problems.append("sensitivity: cannot be combined with a neuron sweep (sweep.n_units): "
                        "every variant would retrain every size")
    return problems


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
