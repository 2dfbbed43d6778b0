"""The one table of verdicts: every stage's claims in one schema, merged into ``claims.csv``.

A stage that judges one of the paper's claims (entropy, magnification, behaviour, the sweep)
writes its rows with :func:`verdict_frame`; the ``claims`` stage concatenates the stages'
files with :func:`merge_verdicts`.  The report only renders the merged table.  A new source of
verdicts is one more file in the ``claims`` rule's input.

The words of a verdict and of a claim's status are defined here and nowhere else.  pandas is
imported where a frame is built, so that :mod:`mcng.experiment.claims` (read when the workflow
loads)
stays light.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

SUPPORTED = "supported"
NOT_SUPPORTED = "not supported"
UNDECIDABLE = "not decidable at this sample size"
# Every verdict a claim can get (mcng.report.checks refuses a claims table with any other).
VERDICTS = (SUPPORTED, NOT_SUPPORTED, UNDECIDABLE)
# stated: the paper says it; implied: it follows from what the paper says.
STATUSES = ("stated", "implied")

VERDICT_COLUMNS = (
    "source",      # the stage that judged it: entropy, magnification, behaviour, sweep, ...
    "id",          # short name, unique over all sources
    "section",     # where the paper says it
    "status",      # stated (the paper says it) or implied (follows from what it says)
    "claim",       # the claim in words
    "paper",       # what the paper reports
    "test",        # how it was judged
    "unit",        # the unit of replication of the test (seed, case, ...)
    "unit_count",  # how many units the test had
    "group",
    "reference",
    "observed",    # the numbers behind the verdict, in words
    "effect",
    "effect_low",
    "effect_high",
    "p_value",     # one-sided, raw
    "family",      # the claims Holm's correction runs over (empty: a family of one)
    "p_adjusted",  # p_value Holm-adjusted over the family; the verdict is decided on it
    "verdict",
    "detectable_effect",  # for a "not decidable": the effect the units detect at 80 % power
    "seeds_needed",       # ... and the units the observed effect would need (mcng.experiment.power)
)


def verdict_frame(source: str, rows: Iterable[Mapping[str, Any]]) -> pd.DataFrame:
    """Rows of one source in the common column order; unknown keys are an error."""
    import pandas as pd

    records = []
    for row in rows:
        unknown = sorted(set(row) - set(VERDICT_COLUMNS))
        if unknown:
            raise ValueError(f"verdict row {row.get('id')!r}: unknown column {unknown[0]!r}")
        if row.get("status", "stated") not in STATUSES:
            raise ValueError(f"verdict row {row.get('id')!r}: status must be one of "
                             f"{STATUSES}, got {row['status']!r}")
        # A stage that judges one claim at a time is its own family: nothing to adjust.
        records.append({"status": "stated", "family": "",
                        "p_adjusted": row.get("p_value", math.nan), **row, "source": source})
    return pd.DataFrame(records, columns=list(VERDICT_COLUMNS))


# A verdict row judged again at another p-value: (row, p_adjusted) -> verdict.
Judge = Callable[[Mapping[str, Any], float], str]


def merge_verdicts(frames: Sequence[pd.DataFrame],
                   judges: Mapping[str, Judge] | None = None) -> pd.DataFrame:
    """The sources' verdicts in the given order; an id used twice is an error.

    A family whose claims come from more than one source (the claims beyond the paper: the
    utility net's representation claim and the acting nets' learning-curve claims) is
    Holm-adjusted again here over all its rows, as if one stage had judged them together; each
    source adjusted only over its own.  Holm over more claims never lowers a p-value, so only a
    "supported" can change; the rows whose adjusted p-value changed are judged again by their
    source's judge in ``judges`` (the rule a verdict follows beyond its p-value, the margin
    and interval, is the source's).  A shared family with a source that has no judge is refused
    rather than left adjusted over part of it.
    """
    import pandas as pd

    from mcng.experiment.multiplicity import holm_adjusted

    merged = pd.concat([f.reindex(columns=list(VERDICT_COLUMNS)) for f in frames],
                       ignore_index=True)
    twice = merged["id"][merged["id"].duplicated()].tolist()
    if twice:
        raise ValueError(f"claim id {twice[0]!r} appears in more than one verdict row")
    families = merged["family"].fillna("")
    for family in families[families != ""].unique():
        rows = merged.index[families == family]
        sources = merged.loc[rows, "source"].unique()
        if len(sources) < 2:
            continue
        unjudged = sorted(set(sources) - set(judges or {}))
        if unjudged:
            raise ValueError(f"family {family!r} spans sources {sorted(sources)}; no judge "
                             f"for {unjudged[0]!r} to decide its verdicts at the family's "
                             f"p-values")
        adjusted = holm_adjusted(merged.loc[rows, "p_value"].to_numpy(float))
        for index, p_adjusted in zip(rows, adjusted, strict=True):
            before = float(merged.at[index, "p_adjusted"])
            if math.isnan(p_adjusted) or p_adjusted == before:
                continue
            row = merged.loc[index].to_dict()
            merged.at[index, "p_adjusted"] = p_adjusted
            merged.at[index, "verdict"] = judges[row["source"]](row, float(p_adjusted))
    return merged
