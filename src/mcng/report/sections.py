"""What the report shows, section by section: every figure, table and view declared once.

:data:`SECTIONS` is the page in order.  Each item names what it shows once: a table of
``reports/tables/`` by its name, a figure by its file under ``reports/figures/`` with its
caption, a view (a rendering of its own, a template under ``templates/report/views/``) by its
name and the tables it reads.  Both the page (:mod:`mcng.report.page`) and the report rule's inputs
(``workflow/rules/report.smk``, through :func:`report_inputs`) read this list, so a figure added
here is waited for, embedded and captioned without being named anywhere else.

Captions and paragraphs are Jinja templates of the values of :func:`page_values`, which come
from the config (``{{ seed }}``, ``{{ n_units }}``, ``{{ n_fields }}``, ...), so that no text
states a number the config may change.

A figure drawn from the tables needs no stage of its own: give its entry ``draw`` (the
function, as ``"module:function"``; it takes the named tables as data frames, in order, and
returns a ``matplotlib.figure.Figure``) and ``tables``, and the ``table_figure`` rule draws it.
Adding one is a function in ``mcng/report/figures/`` and an entry here.

Light on purpose (no pandas, matplotlib or Jinja): the workflow imports it when it loads.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from mcng.learning.kinds import BEYOND, net_kind
from mcng.pipeline.config import acting_nets, gas_nets

TABLES_DIR = "reports/tables"
FIGURES_DIR = "reports/figures"


@dataclass(frozen=True)
class Heading:
    """A sub-heading within a section (HTML, like a section's title)."""

    text: str


@dataclass(frozen=True)
class Text:
    """A paragraph: HTML, a Jinja template of the page values."""

    html: str


@dataclass(frozen=True)
class Table:
    """A CSV file of ``reports/tables/`` shown cell for cell (its strings, not re-formatted)."""

    name: str

    @property
    def path(self) -> str:
        return f"{TABLES_DIR}/{self.name}.csv"


@dataclass(frozen=True)
class Figure:
    """A PNG of ``reports/figures/`` (``file`` may hold ``{seed}``, the figure seed) with its
    caption (a Jinja template of the page values).  With ``draw`` the ``table_figure`` rule
    draws it from ``tables``; without, the stage that writes the file does."""

    file: str
    caption: str
    draw: str | None = None
    tables: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        """The file's name without its suffix: the ``table_figure`` rule's wildcard."""
        return self.file.rsplit("/", 1)[-1].removesuffix(".png")

    def path(self, values: Mapping[str, Any]) -> str:
        return f"{FIGURES_DIR}/{self.file.format(seed=values['seed'])}"

    @property
    def table_paths(self) -> list[str]:
        """The CSV files ``draw`` takes, in order."""
        return [Table(name).path for name in self.tables]


@dataclass(frozen=True)
class Animations:
    """Figure 3, alive: one GIF per configured gas (beside its winning prototypes),
    ``reports/figures/trial_{net}.gif``."""

    def paths(self, values: Mapping[str, Any]) -> list[str]:
        return [f"{FIGURES_DIR}/trial_{net}.gif" for net in values["figure_nets"]]


@dataclass(frozen=True)
class View:
    """A rendering of its own (``templates/report/views/{name}.html.j2``, its values from
    :mod:`mcng.report.page`), reading the tables named."""

    name: str
    tables: tuple[str, ...] = ()


@dataclass(frozen=True)
class Part:
    """Items of a section shown only when ``shown`` holds for the run's config (a section
    that gathers several subjects, each present in some runs only)."""

    items: tuple[Heading | Text | Table | Figure | Animations | View, ...]
    shown: Callable[[Mapping[str, Any]], bool]


Item = Heading | Text | Table | Figure | Animations | View | Part


def _always(_config: Mapping[str, Any]) -> bool:
    return True


def _has_sweep(config: Mapping[str, Any]) -> bool:
    return bool(config.get("sweep", {}).get("n_units"))


def _has_sensitivity(config: Mapping[str, Any]) -> bool:
    # Any variant at all (mcng.pipeline.sensitivity; not imported: this module stays light).
    axes = (config.get("sensitivity") or {}).get("axes") or {}
    return any(axes.values())


def _has_grid(config: Mapping[str, Any]) -> bool:
    # The contrast over the planner (config/contrast.yaml).
    return bool((config.get("sensitivity") or {}).get("grid"))


def _has_no_grid(config: Mapping[str, Any]) -> bool:
    # The default run's report says how to add the contrast.
    return not _has_grid(config)


def beyond_nets(config: Mapping[str, Any]) -> list[str]:
    """The configured nets beyond the paper (their kind's claims are of the family
    :data:`mcng.learning.nets.BEYOND`: the utility net of ``config/beyond.yaml``)."""
    return [net for net, settings in config["nets"].items()
            if net_kind(settings).family == BEYOND]


def _has_utility(config: Mapping[str, Any]) -> bool:
    return bool(beyond_nets(config))


def _has_acting(config: Mapping[str, Any]) -> bool:
    # Nets that learn their map while acting (learning: acting).
    return bool(acting_nets(config))


def _has_beyond(config: Mapping[str, Any]) -> bool:
    return _has_utility(config) or _has_acting(config)


def _has_constants(config: Mapping[str, Any]) -> bool:
    # The map of the literal rule's constants (config/constants.yaml).
    return bool((config.get("sensitivity") or {}).get("constants"))


def _has_no_constants(config: Mapping[str, Any]) -> bool:
    # The default run's report says how to add the map.
    return not _has_constants(config)


@dataclass(frozen=True)
class Section:
    """A section of the page: its title, its items in order, and when it is shown."""

    title: str
    items: tuple[Item, ...]
    shown: Callable[[Mapping[str, Any]], bool] = field(default=_always)


SECTIONS: tuple[Section, ...] = (
    Section("Summary: the paper's claims", (
        Text("<p>Each claim with the replication's verdict, as the table stages decided it "
             "(<code>reports/tables/claims.csv</code>). Claims marked [implied] follow from what "
             "the paper says rather than being said. The unit of every behavioural test is the "
             "seed (a seed's trials share its trained maps); where the replication disagrees "
             "with the paper, the verdict says so; that is a result.</p>"
             "<p>How a verdict is reached: each claim's one-sided p-value (the exact sign-flip "
             "test over seeds) is Holm-adjusted over its family, the claims its stage judges "
             "together (the behavioural claims; Table 1's entropy claims; the representation "
             "claims, each a family of its own), and <em>supported</em> needs the adjusted "
             "p-value below 2.5 %; both p-values are shown. Intervals over seeds are BCa "
             "bootstrap intervals at Hesterberg's expanded level (98.3 % at ten seeds for a "
             "nominal 95 %): a percentile interval covers the true mean in only about 90 % of "
             "replications at ten seeds. <em>Not supported</em> needs that interval to exclude "
             "every effect of at least the claim's margin. For a claim left <em>not "
             "decidable</em>, the effect its seeds detect at 80 % power and the seeds its "
             "observed effect would need (the t-test's power as an approximation, at "
             "Bonferroni's level over the family; <code>config/power.yaml</code> runs that many "
             "seeds).</p>"),
        View("claims_summary", tables=("claims",)),
    )),
    Section("Table 1: winner entropy", (
        Text("<p>Entropy H = −Σ p<sub>i</sub> ln p<sub>i</sub> (nats) of the winner "
             "distribution, with p<sub>i</sub> the relative winner counts of each trained net "
             "on <strong>all sensory vectors of its seed's random walk</strong> (the set it was "
             "trained on). Means and standard deviations over {{ n_seeds }} seed(s); H_max = "
             "ln N. The paper's values stand beside the nets that run the paper's rule "
             "(<em>literal</em>: eq. 4.9 with one sample of Δt<sub>s</sub> and ‖v − "
             "w<sub>s</sub>‖); the <em>smoothed</em> rule is ours, beside it on the same data. "
             "NG is the plain gas of the same size; every net's λ_f is in the per-seed "
             "table.</p>"),
        View("table1", tables=("entropy",)),
        Heading("All columns"),
        Table("entropy"),
        Heading("Per seed"),
        Table("entropy_by_seed"),
        Figure("entropy_traces.png",
               "Winner entropy over training, seed {{ seed }}, with H_max = ln N."),
    )),
    Section("Correlation dimension and the control exponent", (
        Text("<p>The Grassberger–Procaccia dimension d_GP of the sensory vectors fixes "
             "m = 2 / d_GP, the exponent for which the controlled map is information-optimal "
             "(α' = 1).</p>"),
        View("dimensions"),
        Figure("seed{seed}/correlation_sum.png",
               "Correlation sum C(r) and local slopes, seed {{ seed }}; the fitted scaling "
               "range is highlighted."),
    )),
    Section("The magnification theory, measured", (
        Text("<p>Nets trained on 1-D and 2-D inputs of known density; the measured exponent α' "
             "of ρ ∝ P<sup>α'</sup> against the theory α(m+1) with α = d/(d+2), under the "
             "paper's literal rule and our smoothed one, each with the neighbourhood schedule "
             "ending at every λ_f of the configuration, with the fraction of steps at the cap "
             "ε_max. The theory is claimed (and <code>mcng.report.checks --strict</code> checks "
             "it, ±{{ theory_tolerance }}) for m = 0 under either rule and for the smoothed "
             "rule at λ_f = 1; the other rows are measurements of where a rule stands.</p>"),
        Table("magnification"),
        Figure("magnification.png",
               "Measured against theoretical magnification exponent, the control rules side by "
               "side (columns), one series per λ_f.",
               draw="mcng.report.figures.gas:figure_magnification", tables=("magnification",)),
    )),
    Section("Figure 2: the sensory representations", (
        Figure("prototypes.png",
               "The scenario and the {{ n_units }} prototypes of each net (seed {{ seed }}) as "
               "octagons: one triangle per receptive field, its size the field's size, dark = "
               "obstacle, light = free space."),
    )),
    Section("The world: sensory statistics and where the units sit", (
        View("sensory_summary", tables=("sensory",)),
        Figure("sensory_statistics.png",
               "Left: share of random-walk frames per clearance bin (bars) and share of each "
               "net's units (all seeds) whose frames have their median clearance in that bin. "
               "Right: share of frames per kind of situation (mean over seeds)."),
        Table("sensory"),
        Table("clearance_histogram"),
        Text("<p>Per net: a unit codes near views when most of the frames it wins are near; "
             "quantisation error (mean distance to the winner) on near and on free frames; the "
             "verdict on \"more units on rare views than the plain NG\" (per seed the "
             "difference of the two nets' shares of units on near views, a seed's units being "
             "trained together; the exact sign-flip test over seeds, one-sided).</p>"),
        Table("representation"),
        Table("representation_by_seed"),
    )),
    Section("The planner's depth, fixed before any net is judged", (
        View("planner_criterion", tables=("planner_criterion",)),
        Table("planner_criterion"),
    )),
    Section("Figure 3: behaviour", (
        View("behaviour_summary", tables=("claims", "behaviour")),
        Figure("trials.png",
               "Trials from the left and the right start for each net (seed {{ seed }}): "
               "positions at every step, and the evaluation signal per step below; collisions "
               "marked."),
        Heading("Figure 3, alive"),
        Text("<p>The nominal trials of seed {{ seed }}, step by step: the robot in the arena "
             "(left), the sensory vector it sees and the prototype of the winning assembly as "
             "the paper's octagons (dark = yellow obstacle, light = free space; 'free space' "
             "marks an assembly whose front fields are light), and the evaluation signal so far "
             "(below).</p>"),
        Animations(),
        Heading("The paper's single trials, counted"),
        Text("<p>From the nominal starts, in how many of the {{ n_seeds }} seeds each net does "
             "what the paper's Figure 3 shows.</p>"),
        Table("figure3_counts"),
        Heading("Per seed"),
        Text("<p>The seed is the unit of replication: its trials share its trained gas and "
             "weights. Rates per net, side and seed, with Wilson 95 % intervals over the seed's "
             "trials (side <em>safe</em>: the scenario's safe starts, each trial long enough "
             "that driving straight collides).</p>"),
        Table("behaviour_by_seed"),
        Heading("Behaviour over seeds"),
        Text("<p>Per net and side, the mean of the per-seed rates with a 95 % interval over "
             "seeds (BCa bootstrap at the expanded level).</p>"),
        Table("behaviour"),
        Figure("behaviour_stats.png",
               "Collision rates (mean over seeds) with 95 % intervals over seeds (expanded BCa "
               "bootstrap), per net and start side.",
               draw="mcng.report.figures.behaviour:figure_behaviour_stats", tables=("behaviour",)),
        Heading("Every claim in detail"),
        View("claims_detail", tables=("claims",)),
    )),
    Section("Sweep: the number of neurons", (
        View("sweep_summary", tables=("sweep", "claims")),
        Table("sweep"),
        Figure("sweep.png",
               "Winner entropy relative to ln N (mean ± sd over seeds) and collision rate (the "
               "mean of the per-seed rates, bootstrap 95 % interval over seeds) against the "
               "number of neurons.",
               draw="mcng.report.figures.sweep:figure_sweep", tables=("sweep",)),
    ), shown=_has_sweep),
    Section("Sensitivity: the choices the paper leaves open", (
        Text("<p>Each variant changes one choice the paper does not state (an overlay of the "
             "config, <code>config/sensitivity.yaml</code>) and reruns only what reads it; "
             "every claim the robot's data decide is judged again, as in the default run. The "
             "control rule's form needs no variant: the literal and smoothed nets run side by "
             "side in every run. The theory check reads no robot data and is not varied.</p>"),
        View("sensitivity_summary", tables=("sensitivity_summary",)),
        Figure("sensitivity.png",
               "Every claim's verdict in the default run and in each variant (one choice "
               "changed); × marks a verdict that differs from the default's.",
               draw="mcng.report.figures.sensitivity:figure_sensitivity", tables=("sensitivity",)),
        Table("sensitivity"),
    ), shown=_has_sensitivity),
    Section("The contrast over the planner", (
        Text("<p>The paper's claim is a difference between nets: mcNG1 passes where NG, turning "
             "late, collides, and the controlled maps collide less. Our planner has settings the "
             "paper does not fix, so the difference is shown over a grid of them "
             "(<code>sensitivity.grid</code>, <code>config/contrast.yaml</code>): per start, the "
             "seed-paired difference in collision rate of each controlled net and NG (the mean "
             "over {{ n_seeds }} seeds of the per-seed differences, with its 95 % interval over "
             "seeds; below zero the controlled net collides less). Each setting reruns only its "
             "trials, or replays the default's online steps under its own reward.</p>"),
        Heading("Where the claim holds"),
        Text("<p>Per difference, start and penalty: the settings at which the difference is "
             "below zero with its interval excluding zero, and those at which it is above zero "
             "so (the controlled net collides more), each point read on its own; the settings "
             "still supported after Holm's correction over the line's points; and the test of "
             "the question the grid asks, whether the claim holds over the planner's range: "
             "each seed's difference averaged over every setting of the line, tested once per "
             "line and Holm-adjusted over all the lines (<code>docs/method.md</code>, <em>The "
             "contrast over the planner</em>).</p>"),
        Table("contrast_summary"),
        Figure("contrast.png",
               "The seed-paired difference in collision rate (controlled net less NG) against "
               "the grid's first axis, one panel per start, one line per difference and penalty, "
               "the 95 % interval over seeds shaded; below the zero line the controlled net "
               "collides less.",
               draw="mcng.report.figures.contrast:figure_contrast", tables=("contrast",)),
        Table("contrast"),
    ), shown=_has_grid),
    Section("The contrast over the planner", (
        Text("<p>Whether mcNG1 (mcNG2) collides less than NG depends on the planner's own "
             "settings. This run has no grid of them; <code>snakemake -j2 --configfile "
             "config/contrast.yaml</code> adds the seed-paired differences over the "
             "anticipation depth 1 … 12 and two collision penalties, with the range of depths "
             "at which each is below zero (<code>docs/method.md</code>, <em>The contrast over "
             "the planner</em>).</p>"),
    ), shown=_has_no_grid),
    Section("Beyond the paper", (
        Part((
            Text("<p>The paper leaves open \"a clustering according to the utility of the "
                 "action in addition to the input data\" (its section 6). The utility net is a "
                 "Neural Gas on the same random walk whose local learning rate is weighted by "
                 "the nearness of the walk's next collision (<code>config/beyond.yaml</code>; "
                 "<code>docs/method.md</code>, <em>Clustering by utility</em>). Where its units "
                 "sit is in the clearance figure and the representation table above; its claim "
                 "is judged like the paper's, in the family of the claims beyond the paper.</p>"),
            View("beyond", tables=("representation", "behaviour", "claims")),
        ), shown=_has_utility),
        Part((
            Heading("Learning while acting"),
            Text("<p>The paper's other open problem: with the controlled NG trained on a closed "
                 "data set, \"behavior may be generated only after a great number of learning "
                 "steps\" (its section 6). An acting net learns its map from the robot's own "
                 "stream while its sensorimotor weights are learned in the same loop, with no "
                 "closed set (<code>docs/method.md</code>, <em>Learning while acting</em>); each "
                 "is compared with the closed-set net its config names. Every net is frozen at "
                 "the same checkpoints of the environment steps the robot has lived and tried "
                 "from both starts; the claim \"learning while acting reaches the closed-set "
                 "net's collision rate in fewer environment steps\" is judged per seed on the "
                 "steps each needs to come within 0.1 of the closed net's rate at its full life "
                 "(<code>docs/method.md</code>, <em>The learning curves and their claim</em>), in "
                 "the family of the claims beyond the paper.</p>"),
            View("learning_curves", tables=("learning_curves", "learning_steps", "claims")),
            Figure("learning_curves.png",
                   "Collision rate from each start (top; the mean over seeds of the per-seed "
                   "rates, the 95 % interval over seeds shaded) and winner entropy (bottom) "
                   "against the environment steps lived, log scale; acting nets dashed in the "
                   "colour of their closed-set net; the dotted line is where the closed set "
                   "(the random walk) is complete.",
                   draw="mcng.report.figures.learning_curves:figure_learning_curves",
                   tables=("learning_curves",)),
            Heading("Steps to reach, per seed"),
            Table("learning_steps"),
            Heading("The curves"),
            Table("learning_curves"),
        ), shown=_has_acting),
    ), shown=_has_beyond),
    Section("The constants of eq. 4.9, mapped", (
        Text("<p>Eq. 4.9 as the paper writes it has two constants the paper does not give: "
             "ε₀ (ours: <code>gas.eps0</code>, a factor on the calibrated ε(t) / B₀^m) and a "
             "cap on the local rate (<code>gas.eps_max</code>; none is the equation as "
             "written). The map (<code>sensitivity.constants</code>, "
             "<code>config/constants.yaml</code>) runs the literal rule at every combination of "
             "their values and of the neighbourhood's end λ_f: on the theory check's known "
             "densities (α' against α(m+1), the entropy, the steps at the cap) and on the "
             "robot's data over {{ n_seeds }} seeds (the literal nets' entropy beside Table 1, "
             "the capped fraction, where the units sit, the entropy as training goes on). A "
             "point trains only the literal nets and their plain net and runs no sensorimotor "
             "learning or trials.</p>"),
        Table("constants_summary"),
        Figure("constants.png",
               "Top: α' of the literal rule on the known densities (mean ± sd over replicates) "
               "against eps0, one panel per case, one colour per cap, solid λ_f = 0.01, dashed "
               "the other end; the grey line is α(m+1), the band its tolerance. Bottom: the "
               "literal nets' winner entropy on the robot's data (mean ± sd over seeds), the "
               "paper's Table 1 value dotted; the last panel the capped fraction against the "
               "error |α' − α(m+1)|.",
               draw="mcng.report.figures.constants:figure_constants",
               tables=("constants_theory", "constants_robot")),
        Table("constants_theory"),
        Table("constants_robot"),
    ), shown=_has_constants),
    Section("The constants of eq. 4.9, mapped", (
        Text("<p>The literal rule's constants ε₀ (<code>gas.eps0</code>) and the cap "
             "(<code>gas.eps_max</code>) are ours, not the paper's. This run has no map of "
             "them; <code>snakemake -j2 --configfile config/constants.yaml</code> adds one "
             "over eps0, eps_max (with no cap) and λ_f on the known densities and the robot's "
             "data, with the answers in words (<code>docs/method.md</code>, <em>The constants "
             "of eq. 4.9, mapped</em>).</p>"),
    ), shown=_has_no_constants),
    Section("The world and the camera", (
        Figure("scenario.png", "The scenario from above, with the start poses."),
        Figure("camera_pipeline.png",
               "The camera pipeline for one pose: omnidirectional image, polar panorama, "
               "blue–yellow map with the {{ n_fields }} receptive fields, and the sensory vector "
               "as an octagon."),
    )),
    Section("Provenance", (View("provenance"),)),
)


def page_values(config: Mapping[str, Any]) -> dict[str, Any]:
    """The values captions and paragraphs are formatted with, from the config (the page adds
    the constants it states, such as the theory check's tolerance)."""
    seeds = [int(seed) for seed in config["seeds"]]
    scenario = str(config["scenario"])
    # The gases among the configured nets: a perfect map has no units, and no prototype to
    # show beside its trials.
    gases = gas_nets(config, with_sweep=False)
    sizes = sorted({int(config["nets"][net]["n_units"]) for net in gases})
    return {
        "seeds": seeds,
        "n_seeds": len(seeds),
        "seed": seeds[0],
        "figure_nets": gases,
        "scenario": scenario,
        "scenario_name": scenario.rsplit("/", 1)[-1].removesuffix(".yaml"),
        "n_units": " or ".join(str(size) for size in sizes),
        "n_fields": len(config["camera"]["receptive_fields"]),
        "near": config["situations"]["near"],
        "depth": int(config["sensorimotor"]["depth"]),
    }


def shown_items(section: Section, config: Mapping[str, Any] | None = None) -> list[Item]:
    """The section's items with its parts unfolded: those ``config`` shows, or every part's
    without a config (what any run may draw)."""
    items: list[Item] = []
    for item in section.items:
        if isinstance(item, Part):
            if config is None or item.shown(config):
                items.extend(item.items)
        else:
            items.append(item)
    return items


def shown_sections(config: Mapping[str, Any],
                   sections: Sequence[Section] = SECTIONS) -> list[Section]:
    """The sections the run's config shows (the sweep's only with a sweep)."""
    return [section for section in sections if section.shown(config)]


def report_inputs(config: Mapping[str, Any],
                  sections: Sequence[Section] = SECTIONS) -> dict[str, list[str]]:
    """Every file the page embeds, as the report rule's named inputs: ``tables`` (each CSV a
    table or a view reads), ``figures`` and ``animations``, in page order, without repeats."""
    values = page_values(config)
    tables: dict[str, None] = {}
    figures: dict[str, None] = {}
    animations: dict[str, None] = {}
    for section in shown_sections(config, sections):
        for item in shown_items(section, config):
            if isinstance(item, Table):
                tables[item.path] = None
            elif isinstance(item, View):
                tables.update(dict.fromkeys(Table(name).path for name in item.tables))
            elif isinstance(item, Figure):
                figures[item.path(values)] = None
            elif isinstance(item, Animations):
                animations.update(dict.fromkeys(item.paths(values)))
    return {"tables": list(tables), "figures": list(figures), "animations": list(animations)}


def table_figures(sections: Sequence[Section] = SECTIONS) -> dict[str, Figure]:
    """Every figure the ``table_figure`` rule draws, by its name (``behaviour_stats``)."""
    drawn = [item for section in sections for item in shown_items(section)
             if isinstance(item, Figure) and item.draw is not None]
    names = [figure.name for figure in drawn]
    if len(set(names)) != len(names) or any("{" in figure.file for figure in drawn):
        raise ValueError(f"figures drawn from tables need distinct plain file names: {names}")
    return {figure.name: figure for figure in drawn}
