"""Figures 8-15: linear simulations from the worst initial conditions (section 6.4)."""

from __future__ import annotations

import numpy as np

from .bounds import _by_N
from .common import save, titled_figure


def _energy_axes(ax, ylabel: str = "transient energy E") -> None:
    ax.set_yscale("log")
    ax.set_ylim(bottom=1e-2)  # estimates start from zero; the plant from E(0) = 1
    ax.set_xlabel("t")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()


def _energy_vs_N(name: str, data: dict, stem, key: str = "E") -> None:
    fig, (ax,) = titled_figure(name)
    for N, d in _by_N(data):
        ax.plot(d["t"], d[key], label=f"N = {N}")
    _energy_axes(ax, "estimated transient energy E_est" if key == "E_est" else "transient energy E")
    save(fig, stem)


def figure8(data: dict, stem) -> None:
    """Open-loop E(t) for several N."""
    _energy_vs_N("fig08", data, stem)


def figure12(data: dict, stem) -> None:
    """LQR E(t) for several N."""
    _energy_vs_N("fig12", data, stem)


def figure14(data: dict, stem) -> None:
    """Tuned LQE estimated energy E_est(t) for several N."""
    _energy_vs_N("fig14", data, stem, key="E_est")


def _complex_signal(name: str, d: dict, values: np.ndarray, ylabel: str, stem) -> None:
    fig, (ax,) = titled_figure(name, N=int(d["attrs"]["N"]))
    ax.plot(d["t"], values.real, label="real part")
    ax.plot(d["t"], values.imag, label="imaginary part")
    ax.plot(d["t"], np.abs(values), "k--", lw=1, label="magnitude")
    ax.set_xlabel("t")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, stem)


def figure9(data: dict, stem) -> None:
    """LQR control signal at the upper wall, d v(y=1)/dt."""
    d = data["lqr"]
    _complex_signal("fig09", d, d["control"][:, 0], "U(1) = dṽ(y=1)/dt", stem)


def figure10(data: dict, stem) -> None:
    """LQR upper-wall velocity coefficient."""
    d = data["lqr"]
    _complex_signal("fig10", d, d["wall_velocity"][:, 0], "ṽ(y = 1)", stem)


def figure11(data: dict, stem) -> None:
    """Fluid depth transpired through the upper wall (time integral of its velocity)."""
    d = data["lqr"]
    _complex_signal("fig11", d, d["transpired"][:, 0], "fluid depth transpired / h", stem)


def figure13(data: dict, stem) -> None:
    """Plant energy and estimated energy for the tuned and the uniform estimator."""
    first = next(iter(data.values()))
    fig, (ax,) = titled_figure("fig13", N=int(first["attrs"]["N"]))
    ax.plot(first["t"], first["E"], "k", lw=2, label="plant E")
    for label, d in data.items():
        ax.plot(d["t"], d["E_est"], label=f"{label} estimator E_est")
    _energy_axes(ax)
    save(fig, stem)


def figure15(data: dict, stem) -> None:
    """LQG plant energy and estimated energy."""
    d = data["lqg"]
    fig, (ax,) = titled_figure("fig15", N=int(d["attrs"]["N"]))
    ax.plot(d["t"], d["E"], "k", lw=2, label="plant E")
    ax.plot(d["t"], d["E_est"], label="estimated E_est")
    _energy_axes(ax)
    save(fig, stem)
