"""reports/summary.md and the README's results block, rendered from the headline tables: what
they show, that a run and its fixture render the same text, the block's replacement between
its markers, and that README.md's block is the rendering of tests/regression/default."""

from __future__ import annotations

from pathlib import Path

import pytest
from headline_data import write_run_tables

from mcng.report.headline import HeadlineError, fixture_headline, headline_tables, write_fixture
from mcng.report.summary import (
    BEGIN,
    END,
    BlockError,
    contrast_lines,
    has_block,
    main,
    read_contrast_summary,
    readme_text,
    render_readme_block,
    render_summary,
    replace_block,
)

REPO = Path(__file__).resolve().parents[2]
DEFAULT_FIXTURE = REPO / "tests" / "regression" / "default"
CONTRAST_FIXTURE = REPO / "tests" / "regression" / "contrast" / "contrast_summary.csv"
# Whether README.md must have the results block; until it has one the test below skips.
README_BLOCK_REQUIRED = True


@pytest.fixture()
def tables(tmp_path: Path) -> Path:
    return write_run_tables(tmp_path / "tables")


def test_summary_shows_table1_verdicts_and_collision_rates(tables: Path) -> None:
    text = render_summary(headline_tables(tables))
    lines = text.splitlines()
    assert lines[0] == "# Summary of the run"
    # Table 1 beside the paper's values; the paper has none for the smoothed rule.
    assert "| ng | plain NG | 117210 | 3.1178 ± 0.0179 | 3.1550 | — | — |" in lines
    assert ("| mcng1 | literal, λ_f = 0.01 | 117210 | 3.3649 ± 0.0067 | 3.3733 | 0.482 | 6.83 % |"
            in lines)
    smoothed = "| mcng1_smoothed | smoothed, λ_f = 1 | 117210 | 3.3675 ± 0.0044 | — |"
    assert any(line.startswith(smoothed) for line in lines)
    # The verdict counts, and each claim's verdict in one line.
    assert ("## Claims: 1 supported, 1 not supported, 1 not decidable at this sample size "
            "(3 in all)") in lines
    assert "- `entropy_mcng1_above_ng` (entropy): **supported**, effect 0.247" in lines
    assert ("- `ng_collides_right` (behaviour): **not decidable at this sample size**, "
            "effect 0.448") in lines
    # Collision rates per net and start, a start a net has no trials from shown as such.
    assert "| net | left start | right start |" in lines
    assert "| ng | 0.714 [0.609, 0.819], 150/210 | 0.448 [0.281, 0.624], 94/210 |" in lines
    assert "| mcng1 | — | 0.133 [0.067, 0.243], 28/210 |" in lines


def test_a_run_and_its_fixture_render_the_same(tables: Path, tmp_path: Path) -> None:
    write_fixture(headline_tables(tables), tmp_path / "fixture")
    from_fixture = fixture_headline(tmp_path / "fixture")
    assert render_summary(from_fixture) == render_summary(headline_tables(tables))
    assert render_readme_block(from_fixture) == render_readme_block(headline_tables(tables))


def test_one_seed_has_no_sd(tables: Path) -> None:
    path = tables / "entropy.csv"
    rows = path.read_text(encoding="utf-8").splitlines()
    # Blank the sds (a one-seed run writes them empty).
    header = rows[0].split(",")
    sd_columns = [header.index("entropy_ng_sd"), header.index("entropy_controlled_sd")]
    edited = [rows[0]]
    for row in rows[1:]:
        fields = row.split(",")
        for column in sd_columns:
            fields[column] = ""
        edited.append(",".join(fields))
    path.write_text("\n".join(edited) + "\n", encoding="utf-8")
    text = render_summary(headline_tables(tables))
    assert "| ng | plain NG | 117210 | 3.1178 | 3.1550 | — | — |" in text.splitlines()


def test_readme_block_has_table1_and_headline_lines(tables: Path) -> None:
    block = render_readme_block(headline_tables(tables))
    lines = block.splitlines()
    assert lines[0] == "| net | rule | steps | winner entropy (10 seeds; H_max 3.4012) | paper |"
    assert "| mcng2 | literal, λ_f = 0.01 | 390700 | 3.3747 ± 0.0081 | 3.3881 |" in lines
    assert lines[-3:] == [
        "- Verdicts on the 3 claims checked: 1 supported, 1 not supported, "
        "1 not decidable at this sample size (by source: entropy 1 supported; behaviour 1 not "
        "decidable at this sample size; magnification 1 not supported).",
        "- The behavioural claims — not decidable at this sample size: `ng_collides_right`.",
        "- Collision rate from the left / right start: ng 0.714 / 0.448; mcng1 — / 0.133."]
    assert BEGIN not in block and END not in block


def test_replace_block_rewrites_only_between_the_markers() -> None:
    text = f"# Title\n\nintro\n{BEGIN}\nold\nlines\n{END}\nafter\n"
    new = replace_block(text, "new block\n")
    assert new == f"# Title\n\nintro\n{BEGIN}\nnew block\n{END}\nafter\n"
    assert replace_block(new, "new block\n") == new
    assert replace_block(text, "no newline") == replace_block(text, "no newline\n")


@pytest.mark.parametrize("text", [
    "no markers\n",
    f"{BEGIN}\nonly the start\n",
    f"{END}\n{BEGIN}\nreversed\n",
    f"{BEGIN}\n{END}\n{BEGIN}\n{END}\n",
])
def test_replace_block_refuses_malformed_markers(text: str) -> None:
    assert not has_block(text)
    with pytest.raises(BlockError):
        replace_block(text, "x\n")


def test_readme_command_rewrites_and_checks(tables: Path, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    readme = tmp_path / "README.md"
    readme.write_text(f"# mcng\n\n{BEGIN}\nstale\n{END}\n\nmore\n", encoding="utf-8")
    assert main(["readme", str(readme), str(fixture), "--check"]) == 1
    assert "-stale" in capsys.readouterr().out
    assert main(["readme", str(readme), str(fixture)]) == 0
    text = readme.read_text(encoding="utf-8")
    assert text.startswith(f"# mcng\n\n{BEGIN}\n| net | rule |")
    assert text.endswith(f"{END}\n\nmore\n")
    assert main(["readme", str(readme), str(fixture), "--check"]) == 0
    # An edit inside the block is caught.
    readme.write_text(text.replace("3.3649", "3.3650"), encoding="utf-8")
    assert main(["readme", str(readme), str(fixture), "--check"]) == 1


def test_readme_command_errors(tables: Path, tmp_path: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    fixture = tmp_path / "fixture"
    write_fixture(headline_tables(tables), fixture)
    readme = tmp_path / "README.md"
    readme.write_text("# no block\n", encoding="utf-8")
    assert main(["readme", str(readme), str(fixture), "--check"]) == 2
    assert "README.md: needs one line <!-- results:begin -->" in capsys.readouterr().err
    assert main(["readme", str(tmp_path / "missing.md"), str(fixture)]) == 2
    assert main(["readme", str(readme), str(tmp_path / "no-fixture")]) == 2


def test_run_command_writes_the_summary(tables: Path, tmp_path: Path) -> None:
    output = tmp_path / "out" / "summary.md"
    assert main(["run", str(tables), str(output)]) == 0
    assert output.read_text(encoding="utf-8").startswith("# Summary of the run\n")


def test_readme_block_is_the_default_fixture() -> None:
    readme = REPO / "README.md"
    text = readme.read_text(encoding="utf-8")
    if not has_block(text):
        message = (f"README.md has no results block ({BEGIN} ... {END}) to compare with "
                   "tests/regression/default")
        if README_BLOCK_REQUIRED:
            pytest.fail(message)
        pytest.skip(message)
    old, new = readme_text(readme, DEFAULT_FIXTURE, CONTRAST_FIXTURE)
    assert old == new, ("README.md's results block is not the rendering of "
                        "tests/regression/default and the contrast's: run `python -m "
                        "mcng.report.summary readme README.md tests/regression/default "
                        "--contrast tests/regression/contrast/contrast_summary.csv`")


@pytest.mark.parametrize("name", ["default", "single-seed"])
def test_committed_fixtures_render(name: str) -> None:
    headline = fixture_headline(REPO / "tests" / "regression" / name)
    text = render_summary(headline)
    claims = [line for line in text.splitlines() if line.startswith("- `")]
    assert len(claims) == len(headline["claims.csv"]) > 0
    block = render_readme_block(headline)
    assert block.count("| ng | plain NG |") == 1


def test_the_contrast_lines_name_each_difference_start_and_line() -> None:
    """Guards the contrast's README lines: one bullet per difference and start, each line of
    the grid with its range and verdict, from the committed contrast summary; a summary
    without the range test's columns is refused by name."""
    rows = read_contrast_summary(CONTRAST_FIXTURE)
    text = contrast_lines(rows)
    bullets = [line for line in text.splitlines() if line.startswith("  - ")]
    assert len(bullets) == len({(r["net"], r["side"]) for r in rows})
    right = next(b for b in bullets if b.startswith("  - mcng1 − ng, right start"))
    first = next(r for r in rows if (r["net"], r["side"]) == ("mcng1", "right"))
    assert f"below zero at {first['holds_at']}" in right
    assert f"{float(first['range_difference']):+.3f}" in right
    assert right.count(first["range_verdict"]) == sum(
        (r["net"], r["side"]) == ("mcng1", "right") for r in rows)


def test_a_contrast_summary_without_the_range_test_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "contrast_summary.csv"
    path.write_text("net,reference,side\nmcng1,ng,right\n", encoding="utf-8")
    with pytest.raises(HeadlineError, match=r"missing columns .*'line_key'"):
        read_contrast_summary(path)
    with pytest.raises(HeadlineError, match="no such file"):
        read_contrast_summary(tmp_path / "none.csv")
