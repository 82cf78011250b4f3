"""HDF5 artefacts: round trip, provenance, atomic writes."""

import h5py
import numpy as np
import pytest

from poiseuille_control.artefacts import load_model, read_h5, save_model, write_h5
from poiseuille_control.energy import energy_matrix

from .conftest import paper_model


def test_round_trip_with_provenance(tmp_path):
    path = tmp_path / "a" / "x.h5"
    write_h5(path, {"x": np.arange(3.0), "group/y": np.eye(2)}, {"r": 128.0, "N": [10, 20]})
    data, attrs = read_h5(path)
    np.testing.assert_array_equal(data["x"], np.arange(3.0))
    np.testing.assert_array_equal(data["group/y"], np.eye(2))
    assert attrs["r"] == 128.0 and attrs["N"] == "[10, 20]"
    for key in ("package_version", "git_revision", "version_numpy", "version_scipy"):
        assert key in attrs
    assert list(path.parent.iterdir()) == [path]


def test_failed_write_leaves_nothing(tmp_path):
    path = tmp_path / "bad.h5"
    with pytest.raises(TypeError):
        write_h5(path, {"ok": np.ones(2), "bad": object()})
    assert list(tmp_path.iterdir()) == []


def test_existing_artefact_survives_a_failed_rewrite(tmp_path):
    path = tmp_path / "keep.h5"
    write_h5(path, {"x": np.ones(2)})
    with pytest.raises(TypeError):
        write_h5(path, {"x": object()})
    with h5py.File(path) as f:
        np.testing.assert_array_equal(f["x"][()], np.ones(2))


def test_model_round_trip(tmp_path):
    m = paper_model(16)
    save_model(tmp_path / "m.h5", m)
    loaded = load_model(tmp_path / "m.h5")
    np.testing.assert_array_equal(loaded.A, m.A)
    np.testing.assert_array_equal(loaded.A_internal, m.A_internal)
    assert loaded.params == m.params
    data, attrs = read_h5(tmp_path / "m.h5")
    np.testing.assert_array_equal(data["Q"], energy_matrix(m))
    assert attrs["beta"] == 2.044 and attrs["N"] == 16


def test_model_round_trip_keeps_the_output_definition(tmp_path):
    from poiseuille_control.model import FlowParameters, build_model

    m = build_model(FlowParameters(0.0, 2.0, 100.0, 12), outputs="both", shear_stress=True)
    save_model(tmp_path / "m.h5", m)
    loaded = load_model(tmp_path / "m.h5")
    assert loaded.outputs == "both" and loaded.shear_stress
    np.testing.assert_array_equal(loaded.C, m.C)
