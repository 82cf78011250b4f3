"""Tables: published against reproduced, CSV and Markdown forms."""

import math

import pytest

from poiseuille_control.energy import base_flow_energy
from poiseuille_control.tables import (
    comparison_rows,
    exceeds,
    flatten,
    to_csv,
    to_markdown,
    write_table,
)


def test_rows_follow_the_published_keys(published):
    reproduced = {"eigensystem.ol": 4896.95, "eigensystem.lqr": 848.0}
    rows = comparison_rows(published["table1"], reproduced)
    assert [r["quantity"] for r in rows][:2] == ["eigensystem.ol", "eigensystem.ol_time"]
    by_name = {r["quantity"]: r for r in rows}
    assert by_name["eigensystem.ol"]["rel_error"] == pytest.approx(0.01 / 4896.94)
    assert by_name["eigensystem.lqr"]["rel_error"] == pytest.approx(-0.81 / 848.81)
    assert math.isnan(by_name["eigensystem.ol_time"]["reproduced"])
    assert len(rows) == len(flatten(published["table1"])) == 8


def test_csv_and_markdown(tmp_path):
    rows = comparison_rows({"a": {"b": 2.0}}, {"a.b": 2.5})
    assert to_csv(rows) == "quantity,paper,reproduced,rel_error,reading\na.b,2,2.5,0.25,\n"
    assert "| `a.b` | 2 | 2.5 | +25.000 % |" in to_markdown(rows, "T")
    write_table(rows, tmp_path / "t.csv", tmp_path / "t.md", "T")
    assert (tmp_path / "t.csv").read_text().startswith("quantity,paper")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv", "t.md"]


def test_every_estimator_entry_says_it_rests_on_a_matched_reading(published):
    rows = comparison_rows(published["table2"], {})
    readings = {row["quantity"]: row["reading"] for row in rows}
    for quantity in ("ol_lqe_theta_est", "lqg_theta", "lqg_lqe_theta_est"):
        assert "matched" in readings[quantity]
    assert "matched" not in readings["ol_theta"]


def test_uncertainty_columns_and_the_exceeds_verdict():
    assert exceeds(1.0, 1.2, 0.1) == "yes" and exceeds(1.0, 1.05, 0.1) == "no"
    assert exceeds(1.0, 1.2, math.nan) == "n/a" and exceeds(math.nan, 1.2, 0.1) == "n/a"
    rows = comparison_rows({"a": 2.0, "b": 3.0},
                           {"a": 2.5, "b": 3.0}, {"a": {"grid": 0.1, "dt": 0.2, "total": 0.3}})
    assert to_csv(rows).splitlines() == [
        "quantity,paper,reproduced,rel_error,u_grid,u_dt,u_total,exceeds,reading",
        "a,2,2.5,0.25,0.1,0.2,0.3,yes,", "b,3,3,0,nan,nan,nan,n/a,"]
    md = to_markdown(rows, "T", notes="a note")
    assert "| `a` | 2 | 2.5 | +25.000 % | 0.1 | 0.2 | 0.3 | yes |" in md
    assert md.endswith("\na note\n")


def test_base_flow_energy_is_four_fifteenths():
    assert base_flow_energy() == pytest.approx(4.0 / 15.0, rel=1e-14)
