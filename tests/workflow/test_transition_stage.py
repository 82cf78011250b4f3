"""The transition stages: the resumable record, the table, and one tiny bisection with the DNS."""

import json
import math

import numpy as np
import pytest

from poiseuille_control.io.artefacts import read_h5, write_h5
from poiseuille_control.workflow.stages.transition import (
    COLUMNS,
    gain_stage,
    read_record,
    read_wave_design,
    threshold_stage,
    thresholds_table_stage,
    transition_figures_stage,
    write_record,
)


def _run(E0, outcome, n=3):
    from poiseuille_control.cfd.dns.transition import RunResult

    t = np.linspace(0.0, 1.0, n)
    return RunResult(E0, outcome, t, E0 * (1 + t), 2.0 + t, 12.5)


def test_the_record_round_trips_and_belongs_to_its_search_only(tmp_path):
    path = tmp_path / "records" / "ol_vortices.checkpoint.h5"
    assert read_record(path, "abc") == {}
    write_record(path, "abc", {1e-6: _run(1e-6, "laminar"), 4e-6: _run(4e-6, "turbulent", 5)})
    back = read_record(path, "abc")
    assert {E0: r.outcome for E0, r in back.items()} == {1e-6: "laminar", 4e-6: "turbulent"}
    assert back[4e-6].seconds == 12.5 and len(back[4e-6].t) == 5  # each run's history kept
    np.testing.assert_array_equal(back[4e-6].E, _run(4e-6, "turbulent", 5).E)
    assert read_record(path, "another search") == {}
    assert not list(path.parent.glob("*.tmp"))  # written via a temporary file, renamed
    path.write_bytes(b"truncated")
    assert read_record(path, "abc") == {}  # unreadable: start afresh, do not fail


def _search(tmp_path, **over):
    """threshold_stage's keywords: an open-loop vortex search on a tiny box."""
    kw = dict(output=str(tmp_path / "ol_vortices_base.h5"),
              record=str(tmp_path / "records" / "ol_vortices_base.checkpoint.h5"),
              controller="ol", disturbance="vortices", reynolds=2000.0,
              box={"Lx": 2 * np.pi, "Lz": 2 * np.pi / 2.044, "nx": 4, "ny": 24, "nz": 8},
              dt=0.05, horizon=0.5, sample_every=5, N=16, discretisation="weak", r=128.0,
              noise_fraction=0.01, seed=0,
              criterion={"turbulent_energy": 1e-2, "turbulent_time": 50.0,
                         "laminar_fraction": 0.1, "decay_fraction": 0.1},
              bracket={"E_low": 1e-7, "E_high": 1e-4, "rel_width": 0.1})
    return kw | over


def test_a_search_keeps_its_bracketing_runs_and_a_controlled_one_starts_from_it(
        tmp_path, monkeypatch):
    """With runs whose outcome is 'turbulent' above a known E0 (no DNS): the search converges
    to it, its artefact holds the bracketing runs' E(t) (what the figures draw), and an LQR
    search given the open loop's artefact starts at its bracket widened by start_margin."""
    from poiseuille_control.cfd.dns import transition

    calls = []

    def fake_run(case, E0, *args, **kwargs):
        calls.append(E0)
        return _run(E0, "turbulent" if E0 > 3e-6 else "laminar")

    monkeypatch.setattr(transition, "run_to_outcome", fake_run)
    kw = _search(tmp_path)
    threshold_stage(**kw)
    data, attrs = read_h5(kw["output"])
    assert attrs["status"] == "converged"
    assert data["E_laminar"] <= 3e-6 < data["E_turbulent"] <= 1.1 * data["E_laminar"]
    for kind in ("laminar", "turbulent"):
        assert float(data[f"{kind}/E0"]) == data[f"E_{kind}"]
        np.testing.assert_allclose(data[f"{kind}/E"], _run(data[f"E_{kind}"], kind).E)
    assert len(data["seconds"]) == len(data["E0"]) == len(calls)
    calls.clear()
    lqr = _search(tmp_path, controller="lqr", output=str(tmp_path / "lqr_vortices_base.h5"),
                  record=str(tmp_path / "records" / "lqr.checkpoint.h5"),
                  start_from=kw["output"], start_margin=1.0)
    threshold_stage(**lqr)
    assert calls[:2] == [pytest.approx(data["E_laminar"] / 2),
                         pytest.approx(data["E_turbulent"] * 2)]
    assert read_h5(lqr["output"])[1]["status"] == "converged"


def test_the_table_has_the_stated_columns_and_one_row_per_search(tmp_path):
    paths = []
    for controller, lam, turb, resolution in (("ol", 1e-6, 1.05e-6, "base"),
                                              ("lqr", 4e-6, 4.3e-6, "base"),
                                              ("lqr", 4.3e-6, 4.6e-6, "fine")):
        path = tmp_path / f"{controller}_vortices_{resolution}.h5"
        write_h5(path, {"E0": [lam, turb], "outcome": np.array([b"laminar", b"turbulent"]),
                        "E_laminar": lam, "E_turbulent": turb,
                        "E_threshold": math.sqrt(lam * turb)},
                 {"controller": controller, "disturbance": "vortices", "reynolds": 2000.0,
                  "status": "converged", "resolution": resolution})
        paths.append(str(path))
    csv, md = tmp_path / "thresholds.csv", tmp_path / "thresholds.md"
    thresholds_table_stage(paths, str(csv), str(md))
    lines = csv.read_text().splitlines()
    assert lines[0] == ",".join(COLUMNS)
    assert len(lines) == 3
    assert lines[1].startswith("ol,vortices,2000,") and lines[1].endswith(",nan")
    fine = math.sqrt(4.3e-6 * 4.6e-6)
    uncertainty = float(lines[2].split(",")[-1])
    assert uncertainty == pytest.approx(fine / math.sqrt(4e-6 * 4.3e-6) - 1, rel=1e-5)
    assert lines[2].startswith("lqr,vortices,2000,4.14729e-06,4e-06,4.3e-06,")
    assert "| lqr | vortices | 2000 |" in md.read_text()


def test_one_bisection_step_with_the_dns_writes_its_artefact_and_resumes(tmp_path,
                                                                         monkeypatch):
    pytest.importorskip("dedalus", reason="Dedalus 3 not installed (make install-dns)")
    kw = _search(tmp_path, output=str(tmp_path / "lqr_vortices.h5"),
                 record=str(tmp_path / "records" / "lqr_vortices.checkpoint.h5"),
                 controller="lqr",
                 bracket={"E_low": 1e-7, "E_high": 1e-4, "rel_width": 0.1, "max_runs": 1})
    threshold_stage(**kw)
    data, attrs = read_h5(kw["output"])
    assert attrs["status"] == "undecided" and list(data["E0"]) == [1e-7]
    assert read_record(kw["record"], "x") == {}  # another identity
    from poiseuille_control.cfd.dns import transition

    def no_run(*args, **kwargs):
        raise AssertionError("a run the record holds was run again")

    monkeypatch.setattr(transition, "run_to_outcome", no_run)
    threshold_stage(**kw)  # the same search again: the run is taken from the record
    assert read_h5(kw["output"])[1]["status"] == "undecided"
    kw["bracket"] = kw["bracket"] | {"E_low": 2e-7}  # another search: runs afresh
    with pytest.raises(AssertionError, match="run again"):
        threshold_stage(**kw)


def test_the_fine_lqg_search_starts_around_the_base_searchs_bracket(tmp_path):
    """start_from: the first run is at the base bracket's laminar end / (1 + rel_width); the
    LQG search (an estimator on the wave's wall shear) runs through the same stage."""
    pytest.importorskip("dedalus", reason="Dedalus 3 not installed (make install-dns)")
    base = tmp_path / "lqg_vortices_base.h5"
    write_h5(str(base), {"E0": np.array([2e-7, 2.2e-7]), "outcome": np.array([b"laminar",
             b"turbulent"]), "E_laminar": 2e-7, "E_turbulent": 2.2e-7,
             "E_threshold": math.sqrt(2e-7 * 2.2e-7)}, {"status": "converged"})
    kw = _search(tmp_path, output=str(tmp_path / "lqg_vortices_fine.h5"),
                 record=str(tmp_path / "records" / "lqg_vortices_fine.checkpoint.h5"),
                 controller="lqg",
                 bracket={"E_low": 1e-7, "E_high": 1e-4, "rel_width": 0.1, "max_runs": 1},
                 resolution="fine", start_from=str(base))
    threshold_stage(**kw)
    data, attrs = read_h5(kw["output"])
    assert list(data["E0"]) == [pytest.approx(2e-7 / 1.1)]
    assert attrs["controller"] == "lqg" and attrs["status"] == "undecided"
    assert "control_cutoff" not in attrs
    kw |= {"control_cutoff": {"kx": 1, "kz": 1}, "output": str(tmp_path / "cut.h5")}
    threshold_stage(**kw)  # every wave up to (1, 1) under its own LQG: a search of its own
    _, attrs = read_h5(kw["output"])
    assert json.loads(attrs["control_cutoff"]) == {"kx": 1, "kz": 1}
    kw |= {"controller": "min_growth_of", "control_cutoff": None,
           "min_growth": {"order": 6, "starts": ["lq"], "max_rounds": 2},
           "output": str(tmp_path / "mg.h5")}
    threshold_stage(**kw)  # the min-growth K on the min-growth L: each design's reason kept
    _, attrs = read_h5(kw["output"])
    assert json.loads(attrs["min_growth"])["order"] == 6
    designs = json.loads(attrs["designs"])
    assert len(designs) == 1 and designs[0].startswith("K: ") and "; L: " in designs[0]


def test_the_figures_are_drawn_from_the_searches(tmp_path, monkeypatch):
    from poiseuille_control.cfd.dns import transition

    monkeypatch.setattr(transition, "run_to_outcome", lambda case, E0, *a, **k: _run(
        E0, "turbulent" if E0 > 3e-6 else "laminar"))
    kw = _search(tmp_path)
    threshold_stage(**kw)
    csv_path, md = tmp_path / "thresholds.csv", tmp_path / "thresholds.md"
    thresholds_table_stage([kw["output"]], str(csv_path), str(md))
    transition_figures_stage([kw["output"]], str(csv_path), str(tmp_path / "energy"),
                             str(tmp_path / "bars"))
    for stem in ("energy", "bars"):
        assert (tmp_path / f"{stem}.png").stat().st_size > 0


def test_a_search_runs_on_its_gain_artefacts(tmp_path, monkeypatch):
    """gain_stage writes each wave's K (and L) once; threshold_stage(gains=...) runs on
    exactly those gains, and other gains make another search (its record is not reused)."""
    from poiseuille_control.cfd.dns import transition

    kw = _search(tmp_path, controller="lqg", disturbance="oblique",
                 box={"Lx": 2 * np.pi, "Lz": 2 * np.pi, "nx": 8, "ny": 24, "nz": 8},
                 bracket={"E_low": 1e-7, "E_high": 1e-4, "rel_width": 0.1, "max_runs": 1})
    gains = []
    for i, j in transition.wave_indices(transition.Box(2 * np.pi, 2 * np.pi, 8, 24, 8, 2000.0),
                                        "oblique"):
        gains.append(str(tmp_path / f"gains_{i}_{j}.h5"))
        gain_stage(gains[-1], "lqg", 2000.0, kw["box"], i, j, kw["N"], "weak", 128.0)
    designs = [read_wave_design(g) for g in gains]
    assert designs[0].L_complex is not None and designs[0].reason == ""
    seen = []
    monkeypatch.setattr(transition, "run_to_outcome", lambda case, E0, *a, **k: (
        seen.append(case), _run(E0, "laminar"))[1])
    threshold_stage(**kw, gains=gains)
    for (_, K), design, est in zip(seen[0].controlled, designs, seen[0].estimators,
                                       strict=True):
        np.testing.assert_array_equal(K, design.K_complex)
        np.testing.assert_array_equal(est, design.L_complex)
    np.testing.assert_array_equal(designs[1].K_complex, seen[0].extra_modes[0][1])
    write_h5(gains[0], {"K_complex": 2 * designs[0].K_complex,
                        "L_complex": designs[0].L_complex})
    threshold_stage(**kw, gains=gains)
    assert len(seen) == 2  # new gains: the record's run is not taken


@pytest.mark.slow
def test_a_search_on_two_mpi_ranks_reproduces_one(tmp_path):
    """ranks = 2: the stage reruns itself under mpiexec, rank 0 writes; the same runs, the
    same outcomes and histories as on one rank (the DNS sums its diagnostics over ranks)."""
    pytest.importorskip("dedalus", reason="Dedalus 3 not installed (make install-dns)")
    out = {}
    for ranks in (1, 2):
        kw = _search(tmp_path, controller="lqr", disturbance="oblique",
                     output=str(tmp_path / f"ranks{ranks}.h5"),
                     record=str(tmp_path / "records" / f"ranks{ranks}.checkpoint.h5"),
                     box={"Lx": 2 * np.pi, "Lz": 2 * np.pi, "nx": 8, "ny": 24, "nz": 8},
                     criterion={"turbulent_energy": 2e-5, "turbulent_time": 0.0,
                                "laminar_fraction": 0.1, "decay_fraction": 0.1},
                     bracket={"E_low": 1e-4, "E_high": 1e-3, "rel_width": 0.1,
                              "max_runs": 2})  # turbulent at once: E_low / 4 next
        threshold_stage(**kw, ranks=ranks)
        out[ranks], attrs = read_h5(kw["output"])
        assert attrs["ranks"] == ranks
        assert not list((tmp_path / "records").glob("*.json"))  # the arguments' file is gone
    np.testing.assert_array_equal(out[2]["E0"], out[1]["E0"])
    np.testing.assert_array_equal(out[2]["outcome"], out[1]["outcome"])
    assert list(out[1]["outcome"]) == [b"turbulent", b"turbulent"]
    np.testing.assert_allclose(out[2]["turbulent/E"], out[1]["turbulent/E"], rtol=1e-9)
