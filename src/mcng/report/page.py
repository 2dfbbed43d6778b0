"""The replication report: one self-contained HTML page, rendered from the section list.

The page is :data:`mcng.report.sections.SECTIONS` rendered through the Jinja2 templates and the
style sheet in ``templates/report/``.  Figures are embedded as base64 data URIs and the style
sheet is inline, so the page makes no request outside itself and looks the same opened from
disk or served.  Every table is the verbatim content of one CSV file under ``reports/tables/``
(its ``data-source`` attribute names the file), so the page and the tables cannot disagree.

The report decides nothing: every verdict on the page is a row of ``claims.csv`` as the
judging stages wrote it.  Here the files are read and put into the shapes the templates show.
"""

from __future__ import annotations

import base64
import csv
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import yaml
from jinja2 import Environment, FileSystemLoader, StrictUndefined
from markupsafe import Markup

from mcng.experiment.magnification import THEORY_TOLERANCE
from mcng.experiment.planner_criterion import MAX_DEPTH, chosen_depth
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, VERDICTS
from mcng.pipeline import provenance
from mcng.report.sections import (
    SECTIONS,
    Animations,
    Figure,
    Heading,
    Item,
    Section,
    Table,
    Text,
    View,
    beyond_nets,
    page_values,
    shown_items,
    shown_sections,
)

TEMPLATE_DIR = Path(__file__).resolve().parent / "templates"
# The verdicts' colours (the style sheet's classes); any other verdict is "undecided".
VERDICT_CSS = {SUPPORTED: "supported", NOT_SUPPORTED: "not-supported"}


@dataclass
class ReportInputs:
    """Everything the report shows besides the section list's files: the config, each seed's
    dimension (``dimension.json``, in the config's seed order), and the provenance's sources."""

    config: Mapping[str, Any]
    dimensions: Sequence[Mapping[str, Any]] = ()
    root: Path = Path(".")
    benchmarks: Path | None = None
    repository: Path | None = None
    scenario_description: str = ""


@dataclass(frozen=True)
class Claim:
    """One row of ``claims.csv`` as the summary shows it."""

    claim: str
    verdict: str
    evidence: str

    @property
    def css(self) -> str:
        return VERDICT_CSS.get(self.verdict, "undecided")


@dataclass(frozen=True)
class ClaimDetail:
    """One row of ``claims.csv`` as the detail view shows it: the file's strings, and of its
    other columns the non-empty ones, each with a label."""

    id: str
    heading: tuple[str, ...]  # where the claim comes from: source, section, status
    claim: str
    verdict: str
    fields: tuple[tuple[str, str], ...]

    @property
    def css(self) -> str:
        return VERDICT_CSS.get(self.verdict, "undecided")


def render_report(inputs: ReportInputs, sections: Sequence[Section] = SECTIONS) -> str:
    """The whole report page as an HTML string."""
    environment = _environment()
    values = {**page_values(inputs.config), "theory_tolerance": f"{THEORY_TOLERANCE:g}"}
    # Titles and headings are the section list's own HTML, like its paragraphs.
    resolved = [{"title": Markup(section.title),
                 "blocks": [_block(item, inputs, values, environment)
                            for item in shown_items(section, inputs.config)]}
                for section in shown_sections(inputs.config, sections)]
    return environment.get_template("page.html.j2").render(**values, sections=resolved)


def _environment() -> Environment:
    return Environment(loader=FileSystemLoader(TEMPLATE_DIR), autoescape=True,
                       undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                       keep_trailing_newline=True)


def _block(item: Item, inputs: ReportInputs, values: Mapping[str, Any],
           environment: Environment) -> dict[str, Any]:
    if isinstance(item, Heading):
        return {"kind": "heading", "text": Markup(item.text)}
    if isinstance(item, Text):
        return {"kind": "html", "html": Markup(environment.from_string(item.html).render(values))}
    if isinstance(item, Table):
        return {"kind": "table", **csv_table(inputs.root / item.path)}
    if isinstance(item, Figure):
        return {"kind": "figure", "src": data_uri(inputs.root / item.path(values)),
                "caption": caption_text(item.caption, values)}
    if isinstance(item, Animations):
        return {"kind": "animations",
                "animations": [{"net": net, "src": data_uri(inputs.root / path)}
                               for net, path in zip(values["figure_nets"], item.paths(values),
                                                    strict=True)]}
    if isinstance(item, View):
        template = environment.get_template(f"views/{item.name}.html.j2")
        return {"kind": "html",
                "html": Markup(template.render({**values, **VIEWS[item.name](inputs, values)}))}
    raise TypeError(f"not a report item: {item!r}")


def caption_text(caption: str, values: Mapping[str, Any]) -> str:
    """A caption template formatted with the page values, as plain text (escaped where used)."""
    return Environment(undefined=StrictUndefined).from_string(caption).render(values)


def data_uri(path: Path) -> str:
    """The PNG or GIF at ``path`` as a ``data:`` URI."""
    kind = {".png": "image/png", ".gif": "image/gif"}[Path(path).suffix.lower()]
    return f"data:{kind};base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def csv_table(path: Path) -> dict[str, Any]:
    """The CSV file at ``path`` as the table macro shows it: its own strings, each cell marked
    text unless it is a number or empty."""
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.reader(handle))
    body = [[{"value": value, "text": not (value == "" or _is_number(value))} for value in row]
            for row in rows[1:]]
    return {"source": Path(path).name, "caption": f"reports/tables/{Path(path).name}",
            "header": rows[0], "rows": body}


def _is_number(value: str) -> bool:
    try:
        float(value)
    except ValueError:
        return False
    return True


def _fmt(value: Any, digits: int = 4) -> str:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    return "n/a" if math.isnan(number) else f"{number:.{digits}f}"


def _read(inputs: ReportInputs, name: str) -> pd.DataFrame:
    return pd.read_csv(inputs.root / Table(name).path)


# -- the views: the values each template of templates/report/views/ shows ----------------------


def _units(count: Any, unit: Any) -> str:
    """``10 seeds`` from a claim's unit and count (empty without a count)."""
    return f"{int(float(count))} {unit}s" if str(count) != "" else ""


def claims_from_table(claims: pd.DataFrame) -> list[Claim]:
    """The rows of ``claims.csv`` (every stage's verdicts, :mod:`mcng.experiment.verdicts`) as
    shown in the summary; the verdicts are the stages', the report decides nothing."""
    out = []
    for row in claims.astype(object).where(claims.notna(), "").to_dict("records"):
        status = f" [{row['status']}]" if row.get("status") == "implied" else ""
        unit = _units(row.get("unit_count", ""), row.get("unit", ""))
        evidence = "; ".join(part for part in (str(row.get("observed", "")), unit,
                                              str(row.get("test", "")), _p_text(row),
                                              _power_text(row)) if part)
        out.append(Claim(claim=f"{row.get('claim') or row['id']}{status}",
                         verdict=str(row["verdict"]), evidence=evidence))
    return out


def _claims_summary(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    return {"claims": claims_from_table(_read(inputs, "claims"))}


def _p_text(row: Mapping[str, Any]) -> str:
    """The raw p-value and, in a family, the adjusted one the verdict is decided on."""
    if row.get("p_value", "") == "":
        return ""
    text = f"p = {float(row['p_value']):.2g}"
    if row.get("family") and row.get("p_adjusted", "") != "":
        text += (f", Holm-adjusted over the {row['family']} claims "
                 f"{float(row['p_adjusted']):.2g}")
    return text


def _power_text(row: Mapping[str, Any]) -> str:
    """For a claim left undecided: what its seeds detect and what its observed effect needs."""
    parts = []
    if row.get("detectable_effect", "") != "":
        parts.append(f"the seeds detect an effect of {_fmt(row['detectable_effect'], 3)} at "
                     f"80 % power")
    if row.get("seeds_needed", "") != "":
        seeds = float(row["seeds_needed"])
        parts.append(f"the observed effect needs {seeds:.0f} seeds" if math.isfinite(seeds)
                     else "the observed effect needs more seeds than can be run")
    return ", ".join(parts)


def claim_details(rows: Sequence[Mapping[str, str]]) -> list[ClaimDetail]:
    """The rows of ``claims.csv``, read as strings, as the detail view shows them."""
    out = []
    for row in rows:
        def cell(name: str, row: Mapping[str, str] = row) -> str:
            return row.get(name) or ""

        effect = cell("effect")
        if effect and (cell("effect_low") or cell("effect_high")):
            effect += f" [{cell('effect_low')}, {cell('effect_high')}]"
        fields = (("the paper", cell("paper")), ("test", cell("test")),
                  ("unit", _units(cell("unit_count"), cell("unit"))),
                  ("compared", " against ".join(name for name in (cell("group"),
                                                                  cell("reference")) if name)),
                  ("observed", cell("observed")), ("effect [interval]", effect),
                  ("p-value, one-sided", cell("p_value")),
                  (f"p-value, Holm-adjusted over the {cell('family')} claims"
                   if cell("family") else "", cell("p_adjusted") if cell("family") else ""),
                  ("effect detectable at 80 % power",
                   _fmt(cell("detectable_effect"), 3) if cell("detectable_effect") else ""),
                  ("seeds the observed effect needs", _seeds(cell("seeds_needed"))))
        out.append(ClaimDetail(
            id=row["id"], heading=tuple(part for part in (cell("source"), cell("section"),
                                                          cell("status")) if part),
            claim=cell("claim") or row["id"], verdict=row["verdict"],
            fields=tuple((label, value) for label, value in fields if value)))
    return out


def _seeds(value: str) -> str:
    # Written as a float column (nan where a claim is decided); a count reads as one.
    if not value:
        return ""
    number = float(value)
    return f"{number:.0f}" if math.isfinite(number) else "more than can be run"


def _claims_detail(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    path = inputs.root / Table("claims").path
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {"claims": claim_details(rows), "table": csv_table(path)}


def table1_rows(entropy: pd.DataFrame) -> list[list[str]]:
    """Table 1's cells in the paper's layout, from ``entropy.csv``."""

    def ours(mean: Any, sd: Any) -> str:
        return "" if pd.isna(mean) else f"{_fmt(mean)} ± {_fmt(sd)}"

    def theirs(paper: Any) -> str:
        return "" if pd.isna(paper) else f"{float(paper):.4f}"

    return [[str(row.n_units), str(row.steps),
             ours(row.entropy_ng_mean, row.entropy_ng_sd), theirs(row.paper_entropy_ng),
             str(row.net_controlled), str(row.control), f"{row.lambda_final:g}",
             ours(row.entropy_controlled_mean, row.entropy_controlled_sd),
             theirs(row.paper_entropy_controlled), _fmt(100 * row.capped_fraction_mean, 2),
             _fmt(row.h_max), f"{row.seeds_controlled_above} / {row.n_seeds}"]
            for row in entropy.itertuples(index=False)]


def _table1(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    return {"rows": table1_rows(_read(inputs, "entropy"))}


def _dimensions(inputs: ReportInputs, values: Mapping[str, Any]) -> dict[str, Any]:
    return {"rows": [[str(seed), _fmt(d["dimension"], 3), _fmt(2.0 / d["dimension"], 3),
                      str(d["n_points"]), f"{_fmt(d['fit_range'][0])} – {_fmt(d['fit_range'][1])}"]
                     for seed, d in zip(values["seeds"], inputs.dimensions, strict=True)]}


def _sensory_summary(inputs: ReportInputs, values: Mapping[str, Any]) -> dict[str, Any]:
    sensory = _read(inputs, "sensory")
    return {"near": _fmt(values["near"], 3),
            **{key: _fmt(sensory[key].mean(), 3)
               for key in ("near_share", "far_share", "collision_share")},
            "description": inputs.scenario_description}


def _sweep_summary(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    sweep, claims = _read(inputs, "sweep"), _read(inputs, "claims")
    return {"sizes": ", ".join(str(n) for n in sorted(sweep["n_units"].unique())),
            "answer": " ".join(claims.loc[claims["source"] == "sweep", "observed"].astype(str))}


def _sensitivity_summary(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    summary = _read(inputs, "sensitivity_summary")
    return {"claims": [{"claim": row.claim, "summary": row.summary}
                       for row in summary.itertuples(index=False)]}


def _planner_criterion(inputs: ReportInputs, values: Mapping[str, Any]) -> dict[str, Any]:
    table = _read(inputs, "planner_criterion")
    chosen = chosen_depth(table.to_dict("records"))
    last = table[table["depth"] == table["depth"].max()]
    return {"chosen": chosen, "max_depth": MAX_DEPTH, "matches": chosen == values["depth"],
            "trials": int(last["trials"].sum()), "lost": int(last["lost_starts"].sum())}


def _rate_range(rates: pd.Series) -> str:
    """``0.405–0.567`` (or one value) from collision rates."""
    low, high = rates.min(), rates.max()
    return f"{low:.3f}" if low == high else f"{low:.3f}–{high:.3f}"


def behaviour_in_words(claims: pd.DataFrame, behaviour: pd.DataFrame,
                       controls: Sequence[str]) -> dict[str, Any]:
    """What the behaviour section says before its figures: the behavioural claims by verdict
    (supported, not supported, not decidable; ids in the claims table's order) and, per
    start, each perfect-map control's collision rate beside the range of the nets'."""
    rows = claims.loc[claims["source"] == "behaviour"]
    by_verdict = {verdict: rows.loc[rows["verdict"] == verdict, "id"].tolist()
                  for verdict in VERDICTS if (rows["verdict"] == verdict).any()}
    nets = behaviour.loc[~behaviour["net"].isin(controls)]
    comparisons = []
    for control in controls:
        for side, rate in behaviour.loc[behaviour["net"] == control].set_index("side")[
                "collision_rate"].items():
            others = nets.loc[nets["side"] == side, "collision_rate"]
            if others.empty:
                continue
            place = ("above every net's" if rate > others.max() else
                     "below every net's" if rate < others.min() else "within the nets'")
            comparisons.append({"control": control, "side": side, "rate": f"{rate:.3f}",
                                "nets": _rate_range(others), "place": place})
    return {"n_claims": len(rows), "by_verdict": by_verdict, "comparisons": comparisons}


def _behaviour_summary(inputs: ReportInputs, values: Mapping[str, Any]) -> dict[str, Any]:
    nets = inputs.config.get("nets", {})
    controls = [name for name, spec in nets.items() if (spec or {}).get("map") == "perfect"]
    return {**behaviour_in_words(_read(inputs, "claims"), _read(inputs, "behaviour"), controls),
            "depth": values["depth"],
            "has_grid": bool((inputs.config.get("sensitivity") or {}).get("grid"))}


def _beyond(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    """Per net beyond the paper: where its units sit beside its plain net's, the verdict on
    its claim (the claims table's), and its collision rates beside the plain net's (the
    tables' numbers)."""
    from mcng.experiment.situations import representation_claim_id

    representation = _read(inputs, "representation").set_index("net")
    behaviour = _read(inputs, "behaviour").set_index(["net", "side"])
    # The verdict as the claims stage decided it: Holm over the family beyond the paper, whose
    # claims may come from other stages too.
    claims = _read(inputs, "claims").set_index("id")
    nets = []
    for net in beyond_nets(inputs.config):
        row = representation.loc[net]
        reference = str(row["reference"])
        plain = representation.loc[reference]
        claim = claims.loc[representation_claim_id(net, reference)]
        sides = [{"side": side,
                  **{f"{who}_{key}": _fmt(behaviour.loc[(name, side), column], 3)
                     for who, name in (("net", net), ("ref", reference))
                     for key, column in (("rate", "collision_rate"), ("low", "collision_low"),
                                         ("high", "collision_high"))}}
                 for side in ("left", "right", "safe") if (net, side) in behaviour.index
                 and (reference, side) in behaviour.index]
        nets.append({
            "net": net, "reference": reference, "seeds": int(row["seeds"]),
            "units_near": int(row["units_near"]), "units": int(row["units"]),
            "share": _fmt(row["unit_share_near"], 3),
            "ref_units_near": int(plain["units_near"]), "ref_units": int(plain["units"]),
            "ref_share": _fmt(plain["unit_share_near"], 3),
            "data_share": _fmt(row["data_share_near"], 3),
            "effect": _fmt(row["effect"], 3), "low": _fmt(row["effect_low"], 3),
            "high": _fmt(row["effect_high"], 3), "p_adjusted": _fmt(claim["p_adjusted"], 4),
            "verdict": str(claim["verdict"]),
            "clearance": _fmt(row["median_unit_clearance"], 3),
            "ref_clearance": _fmt(plain["median_unit_clearance"], 3),
            "qe_near": _fmt(row["qe_near"], 3), "ref_qe_near": _fmt(plain["qe_near"], 3),
            "qe_free": _fmt(row["qe_free"], 3), "ref_qe_free": _fmt(plain["qe_free"], 3),
            "sides": sides})
    return {"nets": nets}


def learning_curves_in_words(curves: pd.DataFrame, steps: pd.DataFrame, claims: pd.DataFrame,
                             closed: Mapping[str, str]) -> list[dict[str, Any]]:
    """Per acting net (a key of ``closed``, its value the closed-set net it is compared with):
    the median steps to reach the target of both nets and in how many seeds the acting net
    never did (``learning_steps``), its claim's verdict with the effect and the adjusted
    p-value (``claims``: the claims stage's, over the family), and the cost at the closed
    net's full life, both sides pooled: the rates, winner entropies and lived collisions of both
    nets (``learning_curves``)."""
    from mcng.experiment.learning_curves import BOTH, claim_id, median_steps_text, steps_text

    claims = claims.set_index("id")
    out = []
    for acting, reference in closed.items():
        mine = steps.loc[steps["net"] == acting]
        full_life = int(mine["full_life_steps"].max())
        at_end = curves.loc[(curves["side"] == BOTH)
                            & (curves["steps"] == full_life)].set_index("net")
        claim = claims.loc[claim_id(acting, reference)]
        cost = {f"{who}_{key}": _fmt(at_end.loc[name, column], digits)
                for who, name in (("net", acting), ("ref", reference))
                for key, column, digits in (("rate", "collision_rate", 3),
                                            ("entropy", "entropy", 3),
                                            ("lived", "lived_collisions", 1))}
        out.append({
            "net": acting, "reference": reference, "seeds": len(mine),
            "steps": median_steps_text(mine["steps_acting"], full_life),
            "ref_steps": median_steps_text(mine["steps_closed"], full_life),
            "never": int(mine["acting_censored"].astype(bool).sum()),
            "target": _fmt(mine["target"].mean(), 3), "full_life": steps_text(full_life),
            "effect": _fmt(claim["effect"], 2), "low": _fmt(claim["effect_low"], 2),
            "high": _fmt(claim["effect_high"], 2), "p_adjusted": _fmt(claim["p_adjusted"], 3),
            "verdict": str(claim["verdict"]), **cost})
    return out


def _learning_curves(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    from mcng.pipeline.config import acting_counterparts

    closed = acting_counterparts(inputs.config)
    return {"nets": learning_curves_in_words(_read(inputs, "learning_curves"),
                                             _read(inputs, "learning_steps"),
                                             _read(inputs, "claims"), closed)}


def _optional(value: float, spec: str) -> str:
    return "" if pd.isna(value) else format(value, spec)


def _provenance(inputs: ReportInputs, _values: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {
        "code_version": provenance.code_version(inputs.repository),
        "platform": provenance.platform_name(),
        "versions": provenance.package_versions(),
        "jobs": None,
        "config_text": yaml.safe_dump(dict(inputs.config), sort_keys=False,
                                      default_flow_style=None),
    }
    if inputs.benchmarks is not None and Path(inputs.benchmarks).is_dir():
        frame = provenance.benchmark_frame(Path(inputs.benchmarks))
        out["jobs"] = [{"job": row.job, "seconds": f"{row.seconds:.2f}",
                        "cpu_seconds": _optional(row.cpu_seconds, ".2f"),
                        "max_rss_mb": _optional(row.max_rss_mb, ".1f")}
                       for row in frame.itertuples(index=False)]
        out["total_seconds"] = f"{frame['seconds'].sum():.1f}"
        out["total_cpu_seconds"] = f"{frame['cpu_seconds'].sum():.1f}"
        out["largest_mb"] = f"{frame['max_rss_mb'].max():.0f}"
    return out


VIEWS: dict[str, Callable[[ReportInputs, Mapping[str, Any]], dict[str, Any]]] = {
    "claims_summary": _claims_summary,
    "claims_detail": _claims_detail,
    "table1": _table1,
    "dimensions": _dimensions,
    "sensory_summary": _sensory_summary,
    "sweep_summary": _sweep_summary,
    "sensitivity_summary": _sensitivity_summary,
    "planner_criterion": _planner_criterion,
    "behaviour_summary": _behaviour_summary,
    "beyond": _beyond,
    "learning_curves": _learning_curves,
    "provenance": _provenance,
}
