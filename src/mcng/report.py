"""The replication report: one self-contained HTML page.

Figures are embedded as base64 PNG data URIs and the style sheet is inline, so the page makes
no request outside itself and looks the same opened from disk or served.  Every table on the
page is the verbatim content of one CSV file under ``reports/tables/`` (its ``data-source``
attribute names the file), so the page and the tables cannot disagree.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import platform
import subprocess
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from mcng.magnification import THEORY_TOLERANCE
from mcng.verdicts import NOT_SUPPORTED, SUPPORTED

PACKAGES = ("numpy", "scipy", "pymunk", "opencv-python-headless", "pandas", "matplotlib",
            "numba", "gymnasium", "snakemake", "mcng")

STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 0 auto;
       max-width: 1150px; padding: 1.5em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc;
     margin-top: 2em; } h3 { margin-top: 1.4em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.82em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: right; }
th { background: #f2f2f2; } td.text { text-align: left; }
table[data-source="claims.csv"] td.text { min-width: 11em; max-width: 32em; }
.table-wrap { overflow-x: auto; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.88em; color: #555; }
.verdict { font-weight: 600; white-space: nowrap; }
.supported { color: #1a7f37; } .not-supported { color: #b3261e; } .undecided { color: #8a6d00; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.8em; }
.caption { color: #555; font-size: 0.9em; }
"""


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims with the replication's verdict and the numbers behind it."""

    claim: str
    verdict: str
    evidence: str


@dataclass
class ReportInputs:
    """Everything the report shows, as paths and plain values."""

    tables: Mapping[str, Path]
    figures: Mapping[str, Path]
    dimensions: Sequence[Mapping[str, Any]]
    seeds: Sequence[int]
    figure_seed: int
    config: Mapping[str, Any]
    benchmarks: Path | None = None
    repository: Path | None = None
    extra_claims: list[Claim] = field(default_factory=list)
    scenario_description: str = ""
    animations: Mapping[str, Path] = field(default_factory=dict)


def image_data_uri(path: Path) -> str:
    """The PNG at ``path`` as a ``data:`` URI."""
    return "data:image/png;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def csv_table_html(path: Path, caption: str = "") -> str:
    """The CSV file at ``path`` as an HTML table whose cells are the file's own strings."""
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    head = "".join(f"<th>{html.escape(name)}</th>" for name in header)
    lines = []
    for row in body:
        cells = []
        for value in row:
            numeric = _is_number(value)
            css = "" if numeric or value == "" else ' class="text"'
            cells.append(f"<td{css}>{html.escape(value)}</td>")
        lines.append("<tr>" + "".join(cells) + "</tr>")
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    return (f'<div class="table-wrap"><table data-source="{html.escape(Path(path).name)}">{cap}'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(lines)}</tbody></table></div>")


def _is_number(value: str) -> bool:
    try:
        float(value)
    except ValueError:
        return False
    return True


def figure_html(path: Path, caption: str) -> str:
    return (f'<figure><img src="{image_data_uri(path)}" alt="{html.escape(caption)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def verdict_html(verdict: str) -> str:
    css = {SUPPORTED: "supported", NOT_SUPPORTED: "not-supported"}.get(verdict, "undecided")
    return f'<span class="verdict {css}">{html.escape(verdict)}</span>'


def claims_from_table(claims: pd.DataFrame) -> list[Claim]:
    """The rows of ``claims.csv`` (every stage's verdicts, :mod:`mcng.verdicts`) as shown in the
    summary; the verdicts are the stages', the report decides nothing."""
    out = []
    for row in claims.astype(object).where(claims.notna(), "").to_dict("records"):
        status = f" [{row['status']}]" if row.get("status") == "implied" else ""
        unit = (f"{int(row['unit_count'])} {row['unit']}s" if row.get("unit_count") != ""
                else "")
        evidence = "; ".join(part for part in (str(row.get("observed", "")), unit,
                                              str(row.get("test", ""))) if part)
        out.append(Claim(claim=f"{row.get('claim') or row['id']}{status}",
                         verdict=str(row["verdict"]), evidence=evidence))
    return out


def world_section(inputs: ReportInputs) -> list[str]:
    """The scenario that ran, its sensory statistics, and where each net's units sit."""
    t, f = inputs.tables, inputs.figures
    sensory = pd.read_csv(t["sensory"])
    near = inputs.config.get("situations", {}).get("near", float("nan"))
    scenario = str(inputs.config.get("scenario", ""))
    return [
        "<h2>The world: sensory statistics and where the units sit</h2>",
        f"<p>Scenario <strong>{html.escape(Path(scenario).stem)}</strong> "
        f"(<code>{html.escape(scenario)}</code>). The paper's premise: statistical clusterers "
        "under-resolve rare but relevant situations, and magnification control emphasises "
        "them. Clearance is the distance from the robot's edge to the nearest wall or "
        f"obstacle; a frame is near below {_fmt(near, 3)} m. Over the seeds' random walks, "
        f"{_fmt(sensory['near_share'].mean(), 3)} of the frames are near and "
        f"{_fmt(sensory['far_share'].mean(), 3)} far from everything; "
        f"{_fmt(sensory['collision_share'].mean(), 3)} of the random steps collide.</p>",
        f"<p>{html.escape(inputs.scenario_description)}</p>" if inputs.scenario_description
        else "",
        figure_html(f["sensory_statistics"], "Left: share of random-walk frames per clearance "
                    "bin (bars) and share of each net's units (all seeds) whose frames have "
                    "their median clearance in that bin. Right: share of frames per kind of "
                    "situation (mean over seeds)."),
        csv_table_html(t["sensory"], "reports/tables/sensory.csv"),
        csv_table_html(t["clearance_histogram"], "reports/tables/clearance_histogram.csv"),
        "<p>Per net: a unit codes near views when most of the frames it wins are near; "
        "quantisation error (mean distance to the winner) on near and on free frames; the "
        "verdict on \"more units on rare views than the plain NG\" (Fisher's exact test on "
        "the units pooled over seeds, one-sided).</p>",
        csv_table_html(t["representation"], "reports/tables/representation.csv"),
        csv_table_html(t["representation_by_seed"],
                       "reports/tables/representation_by_seed.csv"),
    ]


def sweep_section(inputs: ReportInputs) -> list[str]:
    """The neuron-count sweep, when the run had one."""
    if "sweep" not in inputs.tables:
        return []
    sweep = pd.read_csv(inputs.tables["sweep"])
    claims = pd.read_csv(inputs.tables["claims"])
    answer = " ".join(claims.loc[claims["source"] == "sweep", "observed"].astype(str))
    return [
        "<h2>Sweep: the number of neurons</h2>",
        "<p>The paper blames mcNG2's collisions on too few neurons. Every net trained with "
        f"{', '.join(str(n) for n in sorted(sweep['n_units'].unique()))} neurons, through the "
        "sensorimotor stage and the trials: entropy over seeds, collision rate over all "
        "trials.</p>",
        f"<p><strong>Answer.</strong> {html.escape(answer)}</p>",
        csv_table_html(inputs.tables["sweep"], "reports/tables/sweep.csv"),
        figure_html(inputs.figures["sweep"], "Winner entropy relative to ln N and collision "
                    "rate (Wilson 95 %) against the number of neurons."),
    ]


def _fmt(value: Any, digits: int = 4) -> str:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    return "n/a" if number != number else f"{number:.{digits}f}"


def gif_data_uri(path: Path) -> str:
    """The GIF at ``path`` as a ``data:`` URI."""
    return "data:image/gif;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def animation_section(inputs: ReportInputs) -> list[str]:
    """Figure 3, alive: one animation per net of the first seed's nominal trials."""
    if not inputs.animations:
        return []
    cells = "".join(
        f'<figure><img src="{gif_data_uri(path)}" alt="Animated trials of {html.escape(net)}">'
        f"<figcaption>{html.escape(net)}</figcaption></figure>"
        for net, path in inputs.animations.items())
    return ["<h3>Figure 3, alive</h3>",
            f"<p>The nominal trials of seed {inputs.figure_seed}, step by step: the robot in "
            "the arena (left), the sensory vector it sees and the prototype of the winning "
            "assembly as the paper's octagons (dark = yellow obstacle, light = free space; "
            "'free space' marks an assembly whose front fields are light), and the "
            "evaluation signal so far (below).</p>", cells]


def claims_html(claims: Sequence[Claim]) -> str:
    rows = "".join(
        f'<tr><td class="text">{html.escape(c.claim)}</td><td class="text">'
        f"{verdict_html(c.verdict)}</td><td class=\"text\">{html.escape(c.evidence)}</td></tr>"
        for c in claims)
    return ('<div class="table-wrap"><table class="claims"><thead><tr><th>claim</th>'
            f"<th>verdict</th><th>numbers</th></tr></thead><tbody>{rows}</tbody></table></div>")


def benchmark_frame(directory: Path) -> pd.DataFrame:
    """Run time and peak memory of every job, from the rules' ``benchmark:`` files."""
    rows = []
    for path in sorted(Path(directory).rglob("*.tsv")):
        data = pd.read_csv(path, sep="\t")
        job = path.relative_to(directory).with_suffix("").as_posix()
        rows.append({"job": job, "seconds": float(data["s"].iloc[-1]),
                     "max_rss_mb": float(data["max_rss"].iloc[-1])
                     if "max_rss" in data else float("nan")})
    return pd.DataFrame(rows, columns=["job", "seconds", "max_rss_mb"])


def code_version(repository: Path | None) -> str:
    if repository is None:
        return "unknown"
    try:
        described = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"],
                                   cwd=repository, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown (git not available)"
    return described.stdout.strip() or "unknown (not a git checkout)"


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def _frame_table(frame: pd.DataFrame, css_class: str) -> str:
    buffer = io.StringIO()
    frame.to_html(buffer, index=False, classes=css_class, border=0, float_format="%.2f",
                  na_rep="")
    return f'<div class="table-wrap">{buffer.getvalue()}</div>'


def provenance_html(inputs: ReportInputs) -> str:
    versions = "".join(f"<tr><td class=\"text\">{html.escape(k)}</td><td class=\"text\">"
                       f"{html.escape(v)}</td></tr>" for k, v in package_versions().items())
    parts = [
        f"<p>Code version: <code>{html.escape(code_version(inputs.repository))}</code>; "
        f"platform {html.escape(platform.platform())}.</p>",
        '<h3>Package versions</h3><div class="table-wrap"><table class="versions"><tbody>'
        f"{versions}</tbody></table></div>",
    ]
    if inputs.benchmarks is not None and Path(inputs.benchmarks).is_dir():
        frame = benchmark_frame(Path(inputs.benchmarks))
        total = frame["seconds"].sum()
        parts.append(f"<h3>Stage run times and peak memory</h3><p>{len(frame)} jobs, "
                     f"{total:.1f} s of job time in all, largest peak memory "
                     f"{frame['max_rss_mb'].max():.0f} MB (from the rules' benchmark files; "
                     "jobs that did not rerun in the last run keep their earlier figures).</p>"
                     + _frame_table(frame, "benchmarks"))
    config_text = yaml.safe_dump(dict(inputs.config), sort_keys=False, default_flow_style=None)
    parts.append(f"<h3>Configuration</h3><pre>{html.escape(config_text)}</pre>")
    return "\n".join(parts)


def table1_html(entropy: pd.DataFrame) -> str:
    """Table 1 in the paper's layout: ours (mean ± sd over seeds) beside the paper's values."""

    def cell(mean: Any, sd: Any, paper: Any) -> str:
        ours = "" if pd.isna(mean) else f"{_fmt(mean)} ± {_fmt(sd)}"
        theirs = "" if pd.isna(paper) else f"{float(paper):.4f}"
        return f"<td>{ours}</td><td>{theirs}</td>"

    rows = "".join(
        f"<tr><td>{row.n_units}</td><td>{row.steps}</td>"
        + cell(row.entropy_ng_mean, row.entropy_ng_sd, row.paper_entropy_ng)
        + f"<td>{html.escape(row.net_controlled)}</td><td>{html.escape(row.control)}</td>"
        f"<td>{row.lambda_final:g}</td>"
        + cell(row.entropy_controlled_mean, row.entropy_controlled_sd,
               row.paper_entropy_controlled)
        + f"<td>{_fmt(100 * row.capped_fraction_mean, 2)}</td>"
        f"<td>{_fmt(row.h_max)}</td><td>{row.seeds_controlled_above} / {row.n_seeds}</td></tr>"
        for row in entropy.itertuples(index=False))
    return ('<div class="table-wrap"><table class="table1"><thead>'
            '<tr><th rowspan="2">N</th><th rowspan="2">training steps</th>'
            '<th colspan="2">entropy, usual NG</th><th rowspan="2">net</th>'
            '<th rowspan="2">control rule</th><th rowspan="2">λ_f</th>'
            '<th colspan="2">entropy, controlled NG</th><th rowspan="2">capped steps (%)</th>'
            '<th rowspan="2">H_max = ln N</th><th rowspan="2">seeds controlled &gt; NG</th></tr>'
            "<tr><th>ours</th><th>paper</th><th>ours</th><th>paper</th></tr></thead>"
            f"<tbody>{rows}</tbody></table></div>")


def dimension_html(inputs: ReportInputs) -> str:
    rows = "".join(
        f"<tr><td>{seed}</td><td>{_fmt(d['dimension'], 3)}</td>"
        f"<td>{_fmt(2.0 / d['dimension'], 3)}</td><td>{d['n_points']}</td>"
        f"<td>{_fmt(d['fit_range'][0], 4)} – {_fmt(d['fit_range'][1], 4)}</td></tr>"
        for seed, d in zip(inputs.seeds, inputs.dimensions, strict=True))
    return ('<div class="table-wrap"><table class="dimension"><thead><tr><th>seed</th>'
            "<th>d_GP</th><th>m = 2 / d_GP</th><th>points</th><th>fitted radii</th></tr>"
            f"</thead><tbody>{rows}</tbody></table></div>")


def render_report(inputs: ReportInputs) -> str:
    """The whole report page as an HTML string."""
    t, f = inputs.tables, inputs.figures
    entropy = pd.read_csv(t["entropy"])
    claims = claims_from_table(pd.read_csv(t["claims"])) + list(inputs.extra_claims)
    n_seeds = len(inputs.seeds)
    seed = inputs.figure_seed
    sections = [
        "<h1>Magnification control for the Neural Gas in a sensorimotor architecture — "
        "replication report</h1>",
        '<p class="caption">Villmann &amp; Heinze, <em>Application of Magnification Control '
        "for the Neural Gas Network in a Sensorimotor Architecture for Robot Navigation</em>, "
        f"replicated in simulation over {n_seeds} seed(s): {', '.join(map(str, inputs.seeds))}."
        f" Figures for single runs show seed {seed}, as the paper shows a single run. World: "
        f"scenario <strong>{html.escape(Path(str(inputs.config.get('scenario', ''))).stem)}"
        "</strong>.</p>",
        "<h2>Summary: the paper's claims</h2>",
        "<p>Each claim with the replication's verdict, as the table stages decided it "
        "(<code>reports/tables/claims.csv</code>). Claims marked [implied] follow from what "
        "the paper says rather than being said. The unit of every behavioural test is the "
        "seed (a seed's trials share its trained maps); where the replication disagrees with "
        "the paper, the verdict says so; that is a result.</p>",
        claims_html(claims),
        "<h2>Table 1: winner entropy</h2>",
        "<p>Entropy H = −Σ p<sub>i</sub> ln p<sub>i</sub> (nats) of the winner distribution, "
        "with p<sub>i</sub> the relative winner counts of each trained net on <strong>all "
        "sensory vectors of its seed's random walk</strong> (the set it was trained on). "
        f"Means and standard deviations over {n_seeds} seed(s); H_max = ln N. The paper's "
        "values stand beside the nets that run the paper's rule (<em>literal</em>: eq. 4.9 with "
        "one sample of Δt<sub>s</sub> and ‖v − w<sub>s</sub>‖); the <em>smoothed</em> rule is "
        "ours, beside it on the same data. NG is the plain gas of the same size; every net's "
        "λ_f is in the per-seed table.</p>",
        table1_html(entropy),
        "<h3>All columns</h3>",
        csv_table_html(t["entropy"], "reports/tables/entropy.csv"),
        "<h3>Per seed</h3>",
        csv_table_html(t["entropy_by_seed"], "reports/tables/entropy_by_seed.csv"),
        figure_html(f["entropy_traces"], "Winner entropy over training, seed "
                    f"{seed}, with H_max = ln N."),
        "<h2>Correlation dimension and the control exponent</h2>",
        "<p>The Grassberger–Procaccia dimension d_GP of the sensory vectors fixes "
        "m = 2 / d_GP, the exponent for which the controlled map is information-optimal "
        "(α' = 1).</p>",
        dimension_html(inputs),
        figure_html(f["correlation_sum"], f"Correlation sum C(r) and local slopes, seed {seed};"
                    " the fitted scaling range is highlighted."),
        "<h2>The magnification theory, measured</h2>",
        "<p>Nets trained on 1-D and 2-D inputs of known density; the measured exponent α' of "
        "ρ ∝ P<sup>α'</sup> against the theory α(m+1) with α = d/(d+2), under the paper's "
        "literal rule and our smoothed one, each with the neighbourhood schedule ending at "
        "every λ_f of the configuration, with the fraction of steps at the cap ε_max. The "
        "theory is claimed (and <code>mcng.checks --strict</code> checks it, ±"
        f"{THEORY_TOLERANCE:g}) for m = 0 under either rule and for the smoothed rule at "
        "λ_f = 1; the other rows are measurements of where a rule stands.</p>",
        csv_table_html(t["magnification"], "reports/tables/magnification.csv"),
        figure_html(f["magnification"], "Measured against theoretical magnification exponent, "
                    "the control rules side by side (columns), one series per λ_f."),
        "<h2>Figure 2: the sensory representations</h2>",
        figure_html(f["prototypes"], f"The scenario and the 30 prototypes of each net (seed "
                    f"{seed}) as octagons: one triangle per receptive field, its size the "
                    "field's size, dark = obstacle, light = free space."),
        *world_section(inputs),
        "<h2>Figure 3: behaviour</h2>",
        figure_html(f["trials"], f"Trials from the left and the right start for each net (seed "
                    f"{seed}): positions at every step, and the evaluation signal per step "
                    "below; collisions marked."),
        *animation_section(inputs),
        "<h3>The paper's single trials, counted</h3>",
        f"<p>From the nominal starts, in how many of the {n_seeds} seeds each net does what "
        "the paper's Figure 3 shows.</p>",
        csv_table_html(t["figure3_counts"], "reports/tables/figure3_counts.csv"),
        "<h3>Per seed</h3>",
        "<p>The seed is the unit of replication: its trials share its trained gas and weights."
        " Rates per net, side and seed, with Wilson 95 % intervals over the seed's trials "
        "(side <em>safe</em>: the scenario's safe starts).</p>",
        csv_table_html(t["behaviour_by_seed"], "reports/tables/behaviour_by_seed.csv"),
        "<h3>Behaviour over seeds</h3>",
        "<p>Per net and side, the mean of the per-seed rates with a bootstrap 95 % interval "
        "over seeds.</p>",
        csv_table_html(t["behaviour"], "reports/tables/behaviour.csv"),
        figure_html(f["behaviour_stats"], "Collision rates (mean over seeds) with bootstrap "
                    "95 % intervals over seeds, per net and start side."),
        "<h3>Every claim in detail</h3>",
        csv_table_html(t["claims"], "reports/tables/claims.csv"),
        *sweep_section(inputs),
        "<h2>The world and the camera</h2>",
        figure_html(f["scenario"], "The scenario from above, with the start poses."),
        figure_html(f["camera_pipeline"], "The camera pipeline for one pose: omnidirectional "
                    "image, polar panorama, blue–yellow map with the 8 receptive fields, and "
                    "the sensory vector as an octagon."),
        "<h2>Provenance</h2>",
        provenance_html(inputs),
    ]
    body = "\n".join(sections)
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            "<title>mcng replication report</title>"
            f"<style>{STYLE}</style></head><body>\n{body}\n</body></html>\n")
