"""Pieces of the report page."""

import numpy as np
import pandas as pd

from mcng.report import Claim, claims_from_table, claims_html, csv_table_html, table1_html
from mcng.verdicts import verdict_frame


def entropy_frame(above):
    return pd.DataFrame([{
        "n_units": 30, "steps": 117210, "net_ng": "ng", "entropy_ng_mean": 3.2,
        "entropy_ng_sd": 0.01, "net_controlled": "mcng1", "control": "literal",
        "lambda_final": 0.01, "capped_fraction_mean": 0.002, "m_mean": 0.47,
        "entropy_controlled_mean": 3.3, "entropy_controlled_sd": 0.02, "h_max": np.log(30),
        "paper_entropy_ng": 3.15502, "paper_entropy_controlled": 3.373282, "n_seeds": 5,
        "compared_with": "ng", "seeds_controlled_above": above}])


def test_csv_table_keeps_the_file_strings(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("a,b\n0.333333,x<y\n,2\n")
    page = csv_table_html(path)
    assert 'data-source="t.csv"' in page
    assert "<td>0.333333</td>" in page and "x&lt;y" in page and "<td></td>" in page


def test_table1_puts_ours_beside_the_papers():
    page = table1_html(entropy_frame(5))
    assert "3.2000 ± 0.0100" in page and "3.1550" in page and "3.3733" in page
    assert "5 / 5" in page


def test_the_summary_renders_the_stages_verdicts_without_deciding():
    claims = verdict_frame("behaviour", [
        {"id": "a", "claim": "NG passes from the left", "status": "implied",
         "verdict": "not supported", "unit": "seed", "unit_count": 10, "observed": "0.9",
         "test": "sign-flip"},
        {"id": "b", "claim": "", "verdict": "supported", "unit": "replicate", "unit_count": 3}])
    rows = claims_from_table(claims)
    assert [r.verdict for r in rows] == ["not supported", "supported"]
    assert rows[0].claim == "NG passes from the left [implied]" and rows[1].claim == "b"
    assert rows[0].evidence == "0.9; 10 seeds; sign-flip"
    page = claims_html([*rows, Claim("c", "not supported", "n")])
    assert 'class="verdict not-supported"' in page
