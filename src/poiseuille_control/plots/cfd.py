"""Figures 16-19: non-linear (finite-volume) against linear energy histories (section 6.7)."""

from __future__ import annotations

import numpy as np

from .common import save, titled_figure


def _nonlinear_vs_linear(name: str, data: dict, stem, states: bool = False) -> None:
    run, linear = data["run"], data["linear"]
    E_start = float(run["E_mesh"][0])
    fig, (ax,) = titled_figure(name)
    ax.plot(run["t"], run["E_mesh"], "k", lw=2, label="non-linear E (mesh integration, eq. 9)")
    ax.plot(linear["t"], E_start * linear["E"], "C0--", label="linear simulation E")
    if states and "E_states" in run:
        ax.plot(run["t"], run["E_states"], "C2:", label="non-linear XᵀQX (projected states)")
    if "E_est" in run:
        ax.plot(run["t"], run["E_est"], "C3", label="non-linear estimated E_est")
    if "E_est" in linear:
        ax.plot(linear["t"], E_start * linear["E_est"], "C1--", label="linear estimated E_est")
    if str(run["attrs"].get("status")) == "unstable":
        ax.axvline(float(run["t"][-1]), color="0.4", ls=":", lw=1,
                   label="unstable: run stopped")
    ax.set_yscale("log")
    finite = run["E_mesh"][np.isfinite(run["E_mesh"])]
    ax.set_ylim(bottom=max(finite.min() * 0.1, 1e-14))
    ax.set_xlabel("t")
    ax.set_ylabel("transient energy E")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, stem)


def figure16(data: dict, stem) -> None:
    """Open loop (with LQE observing) from 10^4 E_0."""
    _nonlinear_vs_linear("fig16", data, stem)


def figure17(data: dict, stem) -> None:
    """LQR from 10^4 E_0, with the energy of the projected states."""
    _nonlinear_vs_linear("fig17", data, stem, states=True)


def figure18(data: dict, stem) -> None:
    """LQG from 10^4 E_0."""
    _nonlinear_vs_linear("fig18", data, stem)


def figure19(data: dict, stem) -> None:
    """LQG from 5625 E_0."""
    _nonlinear_vs_linear("fig19", data, stem)
