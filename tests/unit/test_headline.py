"""The headline fixture: write then check agrees; a changed verdict, an entropy changed beyond the
written precision, a missing row each fail with the difference named; the committed fixtures
have every headline table and column."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest
from headline_data import write_run_tables

from mcng.report import headline
from mcng.report.headline import (
    HeadlineError,
    check,
    fixture_headline,
    headline_tables,
    main,
    read_fixture,
    write_fixture,
)

REGRESSION = Path(__file__).resolve().parents[1] / "regression"


@pytest.fixture()
def tables(tmp_path: Path) -> Path:
    """A run's tables (three of them, the columns the headline reads and some it does not)."""
    return write_run_tables(tmp_path / "tables")


def _edit(path: Path, key: dict[str, str], column: str, value: str) -> None:
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    hits = [row for row in rows if all(row[k] == v for k, v in key.items())]
    assert hits, f"no row {key} in {path}"
    for row in hits:
        row[column] = value
    with open(path, "w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def _drop(path: Path, key: dict[str, str]) -> None:
    with open(path, encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    kept = [row for row in rows if not all(row[k] == v for k, v in key.items())]
    assert len(kept) < len(rows)
    with open(path, "w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(kept)


def test_extracts_table1_in_long_form(tables: Path) -> None:
    entropy = headline_tables(tables)["entropy.csv"]
    assert [row["net"] for row in entropy] == ["ng", "mcng1", "mcng1_smoothed", "mcng2"]
    ng, mcng1 = entropy[0], entropy[1]
    assert ng["entropy_mean"] == pytest.approx(3.11779)
    assert ng["paper_entropy"] == pytest.approx(3.15502)
    assert ng["m"] is None and ng["capped_fraction"] is None
    assert mcng1["m"] == pytest.approx(0.481721)
    assert mcng1["paper_entropy"] == pytest.approx(3.37328)
    assert entropy[2]["paper_entropy"] is None  # the paper has no value for the smoothed rule


def test_fixture_text_is_fixed_decimals(tables: Path, tmp_path: Path) -> None:
    write_fixture(headline_tables(tables), tmp_path / "fixture")
    text = (tmp_path / "fixture" / "entropy.csv").read_text(encoding="utf-8").splitlines()
    assert text[0] == ("net,control,lambda_final,steps,n_seeds,entropy_mean,entropy_sd,"
                       "paper_entropy,h_max,m,capped_fraction")
    assert text[1] == "ng,,,117210,10,3.1178,0.0179,3.1550,3.4012,,"
    assert text[2] == "mcng1,literal,0.01,117210,10,3.3649,0.0067,3.3733,3.4012,0.482,0.0683"
    claims = (tmp_path / "fixture" / "claims.csv").read_text(encoding="utf-8").splitlines()
    assert claims[2] == "ng_collides_right,behaviour,not decidable at this sample size,0.448,57"


def test_write_then_check_passes(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    assert check(tables, fixture) == []
    assert main(["check", str(tables), str(fixture)]) == 0


def test_write_is_stable(tables: Path, tmp_path: Path) -> None:
    write_fixture(headline_tables(tables), tmp_path / "a")
    write_fixture(headline_tables(tables), tmp_path / "b")
    for name in ("entropy.csv", "claims.csv", "behaviour.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_a_changed_verdict_fails(tables: Path, tmp_path: Path,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _edit(tables / "claims.csv", {"id": "ng_collides_right"}, "verdict", "supported")
    differences = check(tables, fixture)
    assert [(d.table, d.row, d.column) for d in differences] == [
        ("claims.csv", "id=ng_collides_right", "verdict")]
    assert "'not decidable at this sample size'" in str(differences[0])
    assert main(["check", str(tables), str(fixture)]) == 1
    out = capsys.readouterr().out
    assert "claims.csv, row id=ng_collides_right, column verdict" in out


def test_an_entropy_changed_beyond_the_written_precision_fails(tables: Path,
                                                               tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _edit(tables / "entropy.csv", {"net_controlled": "mcng1"}, "entropy_controlled_mean",
          "3.36512")
    differences = check(tables, fixture)
    assert [(d.table, d.row, d.column) for d in differences] == [
        ("entropy.csv", "net=mcng1", "entropy_mean")]
    assert "fixture 3.3649, run 3.3651" in str(differences[0])


def test_a_change_within_the_written_precision_passes(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _edit(tables / "entropy.csv", {"net_controlled": "mcng1"}, "entropy_controlled_mean",
          "3.36494")
    _edit(tables / "behaviour.csv", {"net": "ng", "side": "left"}, "collision_rate", "0.71401")
    assert check(tables, fixture) == []


def test_numbers_are_compared_at_the_precision_the_fixture_writes(tables: Path,
                                                                  tmp_path: Path) -> None:
    # A fixture edited to fewer decimals is compared at those decimals.
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _edit(fixture / "entropy.csv", {"net": "mcng1"}, "entropy_mean", "3.36")
    assert check(tables, fixture) == []
    _edit(fixture / "entropy.csv", {"net": "mcng1"}, "entropy_mean", "3.37")
    assert [(d.row, d.column) for d in check(tables, fixture)] == [("net=mcng1", "entropy_mean")]


def test_a_missing_row_fails(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _drop(tables / "behaviour.csv", {"net": "mcng1", "side": "right"})
    differences = check(tables, fixture)
    assert [(d.table, d.row, d.column) for d in differences] == [
        ("behaviour.csv", "net=mcng1, side=right", None)]
    assert "missing from the run" in str(differences[0])


def test_an_extra_row_and_an_emptied_value_fail(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _drop(fixture / "claims.csv", {"id": "entropy_mcng1_above_ng"})
    _edit(tables / "behaviour.csv", {"net": "ng", "side": "left"}, "collision_high", "")
    found = {(d.table, d.row, d.column) for d in check(tables, fixture)}
    assert found == {("claims.csv", "id=entropy_mcng1_above_ng", None),
                     ("behaviour.csv", "net=ng, side=left", "collision_high")}


def test_every_difference_is_listed(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    _edit(tables / "claims.csv", {"id": "ng_collides_right"}, "verdict", "supported")
    _edit(tables / "entropy.csv", {"net_controlled": "mcng2"}, "m_mean", "0.5")
    _drop(tables / "behaviour.csv", {"net": "ng", "side": "right"})
    found = {(d.table, d.row, d.column) for d in check(tables, fixture)}
    assert found == {("claims.csv", "id=ng_collides_right", "verdict"),
                     ("entropy.csv", "net=mcng2", "m"),
                     ("behaviour.csv", "net=ng, side=right", None)}


def test_unreadable_inputs_are_errors_not_differences(tables: Path, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    (tables / "claims.csv").unlink()
    with pytest.raises(HeadlineError, match=r"claims\.csv: no such file"):
        check(tables, fixture)
    assert main(["check", str(tables), str(fixture)]) == 2
    assert "claims.csv: no such file" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "nowhere"), str(fixture)]) == 2
    shutil.copy(fixture / "claims.csv", tables / "claims.csv")
    shutil.copy(fixture / "entropy.csv", tables / "entropy.csv")  # long form, not the run's
    with pytest.raises(HeadlineError, match="missing columns"):
        headline_tables(tables)


def test_fixture_reads_back_as_headline(tables: Path, tmp_path: Path) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    again = tmp_path / "again"
    write_fixture(fixture_headline(fixture), again)
    for name in ("entropy.csv", "claims.csv", "behaviour.csv"):
        assert (again / name).read_bytes() == (fixture / name).read_bytes()


@pytest.mark.parametrize("name", ["default", "single-seed"])
def test_committed_fixtures_are_complete(name: str) -> None:
    fixture = read_fixture(REGRESSION / name)
    for spec in headline.TABLES:
        rows = fixture[spec.name]
        assert rows, f"{name}/{spec.name} has no rows"
        assert list(rows[0]) == spec.column_names
    verdicts = {row["verdict"] for row in fixture["claims.csv"]}
    assert verdicts <= {"supported", "not supported", "not decidable at this sample size"}
